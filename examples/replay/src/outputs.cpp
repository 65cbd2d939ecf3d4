// The replay's report: metrics.json, SVG charts, index.html (docs/replay.md lists every file).

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "otl/replay/resume_state.hpp"
#include "otl/report/html.hpp"
#include "otl/report/summary.hpp"
#include "otl/report/svg.hpp"
#include "frame_exports.hpp"
#include "run_state.hpp"

namespace otl::replay::detail {
namespace {

/// An integer count in [0, 2^53] (what a window's fields and the confusion counts are).
bool is_count(const report::Json* v) {
  if (v == nullptr || !v->is_number()) return false;
  const double d = v->as_double();
  return d >= 0.0 && d <= 9007199254740992.0 && d == std::floor(d);
}

const std::vector<std::string>& class_names() {
  static const std::vector<std::string> names{"car", "pedestrian", "cyclist"};
  return names;
}

report::Json timing_json(const RunSummary& s) {
  report::Json j = report::Json::object();
  for (std::size_t st = 0; st < pipeline::StageTimes::kCount; ++st) {
    j.set(pipeline::stage_name(st), report::timing_json(s.stage_times[st]));
  }
  return j;
}

std::string fixed(double v, int digits = 3) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.*f", digits, v);
  return b;
}

/// Held-out macro-F1 (solid) and accuracy (dashed) of every comparator, and the prequential
/// scores, against the training frames processed: the one x axis both forests share (each
/// learns its own number of samples from the same frames; the legend gives the totals).
report::LineChart learning_chart(const RunSummary& s) {
  report::LineChart chart;
  chart.title = "Scores against training frames processed";
  chart.x_label = "training frames processed";
  chart.y_label = "score";
  chart.fixed_y_range = true;
  chart.width_px = 720;
  const std::string learned_n = std::to_string(s.curve.empty() ? 0 : s.curve.back().samples);
  const std::string teacher_n = std::to_string(s.curve.empty() ? 0 : s.curve.back().teacher_samples);
  struct Measure {
    std::string name;
    int colour;
    double CurvePoint::*macro_f1;
    double CurvePoint::*accuracy;
  };
  const Measure measures[] = {
      {"learned, held-out (" + learned_n + " samples)", 0, &CurvePoint::macro_f1, &CurvePoint::accuracy},
      {"gt_balanced_teacher, held-out (" + teacher_n + " samples)", 2, &CurvePoint::teacher_macro_f1,
       &CurvePoint::teacher_accuracy},
      {"learned, prequential (training clusters, before learning)", 1, &CurvePoint::prequential_macro_f1,
       &CurvePoint::prequential_accuracy}};
  for (const Measure& m : measures) {
    report::ChartSeries f1{m.name + ": macro-F1", {}, {}, m.colour, false};
    report::ChartSeries acc{m.name + ": accuracy", {}, {}, m.colour, true};
    for (const CurvePoint& c : s.curve) {
      f1.x.push_back(static_cast<double>(c.frames));
      f1.y.push_back(c.*m.macro_f1);
      acc.x.push_back(static_cast<double>(c.frames));
      acc.y.push_back(c.*m.accuracy);
    }
    chart.series.push_back(f1);
    chart.series.push_back(acc);
  }
  if (s.majority_class >= 0 && !s.curve.empty()) {  // a constant: the class is the training majority
    const std::vector<double> x{static_cast<double>(s.curve.front().frames), static_cast<double>(s.curve.back().frames)};
    chart.series.push_back(report::ChartSeries{"majority (always " + class_names()[static_cast<std::size_t>(s.majority_class)] +
                                                   "), held-out: macro-F1",
                                               x, std::vector<double>(2, report::macro_f1_present(s.majority)), 7, false});
  }
  return chart;
}

std::string counts_text(const std::array<std::uint64_t, label::kClassCount>& n) {
  return std::to_string(n[0]) + ", " + std::to_string(n[1]) + ", " + std::to_string(n[2]);
}

std::string held_out_text(const RunSummary& s) {
  std::string out = std::to_string(s.eval_rows) + " ground-truth clusters of " + std::to_string(s.eval_frames) +
                    " frames (";
  for (std::uint32_t k = 0; k < label::kClassCount; ++k) {
    out += (k > 0 ? ", " : "") + class_names()[k] + " " + std::to_string(s.learned.truth_count(k));
  }
  const std::string absent = report::absent_classes(s.learned);
  return out + ")" + (absent.empty() ? "" : "; absent, left out of macro-F1: " + absent);
}

/// The comparators side by side: what each scores on the same held-out clusters.
void add_comparators(report::HtmlReport& html, const RunSummary& s, const PerfectCamera& pc) {
  struct Row {
    std::string name;
    const report::ConfusionMatrix* m;
    std::string samples;
  };
  std::vector<Row> rows{{"learned (camera-taught)", &s.learned, counts_text(s.samples_learned)},
                        {"gt_balanced_teacher", &s.teacher, counts_text(s.teacher_samples_learned)}};
  if (pc.ran) rows.push_back({"perfect_camera", &pc.run.learned, counts_text(pc.run.samples_learned)});
  rows.push_back({std::string("majority (always ") +
                      (s.majority_class >= 0 ? class_names()[static_cast<std::size_t>(s.majority_class)] : "-") + ")",
                  &s.majority, "-"});
  std::vector<std::string> names;
  std::vector<std::vector<std::string>> cells;
  for (const Row& r : rows) {
    names.push_back(r.name);
    std::vector<std::string> line{r.samples, fixed(report::accuracy(*r.m)), fixed(report::macro_f1_present(*r.m))};
    for (std::uint32_t k = 0; k < label::kClassCount; ++k) {
      line.push_back(r.m->truth_count(k) == 0 ? "absent" : fixed(report::class_scores(*r.m, k).f1));
    }
    cells.push_back(line);
  }
  html.add_matrix("Comparators on the held-out clusters: " + held_out_text(s), "comparator",
                  {"samples learned (car, ped., cyc.)", "accuracy", "macro-F1 (present classes)", "car F1",
                   "pedestrian F1", "cyclist F1"},
                  names, cells);
  const double bound = report::macro_f1_present(s.teacher);
  if (bound > 0.0) {
    html.add_paragraph("learned / gt_balanced_teacher macro-F1 = " + fixed(report::macro_f1_present(s.learned) / bound) +
                       ". gt_balanced_teacher: the same candidate clusters, sample selection, class balance and forest, "
                       "taught by ground truth instead of the camera (the fair upper bound of what the camera could "
                       "teach). perfect_camera: the whole pipeline with the ground-truth 2D boxes as the camera's "
                       "detections. majority: the most frequent class of the training ground truth for every cluster.");
  }
}

void add_scores(report::HtmlReport& html, const RunSummary& s) {
  std::vector<std::pair<std::string, std::string>> rows;
  rows.emplace_back("frames learned from", std::to_string(s.frames));
  rows.emplace_back("frames skipped (unreadable)", std::to_string(s.frames_skipped));
  rows.emplace_back("held out", held_out_text(s));
  rows.emplace_back("samples learned (car, pedestrian, cyclist)", counts_text(s.samples_learned));
  rows.emplace_back("forest: trees replaced / splits refused (full pool) / samples lost",
                    std::to_string(s.trees_replaced) + " / " + std::to_string(s.splits_refused) + " / " +
                        std::to_string(s.forest_samples_lost + s.pipeline_samples_lost));
  rows.emplace_back("pipeline memory (Pipeline::required_bytes)", std::to_string(s.required_bytes) + " bytes");
  rows.emplace_back("learned classifier: accuracy / macro-F1",
                    fixed(report::accuracy(s.learned)) + " / " + fixed(report::macro_f1_present(s.learned)));
  rows.emplace_back("gt_balanced_teacher: accuracy / macro-F1",
                    fixed(report::accuracy(s.teacher)) + " / " + fixed(report::macro_f1_present(s.teacher)));
  rows.emplace_back("majority baseline: accuracy / macro-F1",
                    fixed(report::accuracy(s.majority)) + " / " + fixed(report::macro_f1_present(s.majority)));
  rows.emplace_back("prequential (predicted before learned): accuracy / macro-F1",
                    fixed(report::accuracy(s.prequential)) + " / " + fixed(report::macro_f1_present(s.prequential)));
  html.add_key_values("Scores (held-out: ground-truth-matched clusters of frames never learned from)", rows);
  std::vector<std::vector<std::string>> quality;
  for (std::uint32_t k = 0; k < label::kClassCount; ++k) {
    const report::ClassScores c = s.pseudo_labels.scores(k);
    const bool labelled = s.pseudo_labels.labelled(k) > 0;
    quality.push_back({std::to_string(s.pseudo_labels.labelled(k)), std::to_string(c.support),
                       labelled ? fixed(c.precision) : "-", c.support > 0 ? fixed(c.recall) : "-"});
  }
  html.add_matrix("Pseudo-labels produced by the Label Generator, against ground truth", "class",
                  {"labelled", "truth", "precision", "recall"}, class_names(), quality);
}

report::Json class_counts_json(const std::array<std::uint64_t, label::kClassCount>& n) {
  report::Json j = report::Json::object();
  for (std::uint32_t k = 0; k < label::kClassCount; ++k) j.set(class_names()[k], n[k]);
  return j;
}

report::Json teacher_json(const RunSummary& s) {
  report::Json teacher = report::comparator_json(s.teacher);
  teacher.set("samples_learned", s.teacher_samples);
  teacher.set("samples_learned_per_class", class_counts_json(s.teacher_samples_learned));
  teacher.set("samples_offered_per_class", class_counts_json(s.teacher_offered));
  return teacher;
}

report::Json majority_json(const RunSummary& s) {
  report::Json j = report::comparator_json(s.majority);
  j.set("class", s.majority_class >= 0 ? report::Json(class_names()[static_cast<std::size_t>(s.majority_class)])
                                       : report::Json(nullptr));
  j.set("training_truth_per_class", class_counts_json(s.train_truth));
  return j;
}

std::string size_text(std::uintmax_t bytes) {
  char b[32];
  if (bytes < 1024U) {
    std::snprintf(b, sizeof(b), "%ju B", bytes);
  } else if (bytes < 1024U * 1024U) {
    std::snprintf(b, sizeof(b), "%.1f kB", static_cast<double>(bytes) / 1024.0);
  } else {
    std::snprintf(b, sizeof(b), "%.1f MB", static_cast<double>(bytes) / (1024.0 * 1024.0));
  }
  return b;
}

bool starts_with(const std::string& s, const std::string& prefix) { return s.compare(0, prefix.size(), prefix) == 0; }

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// What a file of the output directory holds (docs/replay.md "Output"), by its path there.
std::string describe_output(const std::string& path) {
  const std::string name = std::filesystem::path(path).filename().string();
  const std::string dir = std::filesystem::path(path).parent_path().string();
  if (dir == detail::kObjectExportDir) return "KITTI object results (label_2 layout) of each training frame, for the KITTI object devkit";
  if (dir == detail::kTrackingExportDir) return "KITTI tracking results of the sequence (tracks.txt), for the KITTI tracking devkit";
  if (dir == detail::kCloudExportDir) return "the clusters' points with their predicted class, ASCII PCD v0.7 (pcl_viewer)";
  std::string owner;
  if (starts_with(dir, "comparators/perfect_camera")) owner = "perfect_camera: ";
  if (starts_with(dir, "ablation/")) owner = "ablation " + dir.substr(9) + ": ";
  if (name == "model.otl") return owner + "compact inference model (what an ECU flashes)";
  if (name == "checkpoint.otl") return owner + "the forest's learning state (continue with --model-in)";
  if (name == "teacher.otl") return owner + "checkpoint of the gt_balanced_teacher forest";
  if (name == "resume.state") return owner + "progress and checkpoints for --resume";
  if (name == "samples.libsvm") return owner + "every learned sample (otl orf-curve / orf-predict read it)";
  if (name == "tracks.txt") return owner + "KITTI tracking results of the output tracks";
  if (name == "metrics.json") return owner + "every number of this page, machine-readable";
  if (name == "learning_curve.svg") return "scores against training frames (picture above)";
  if (starts_with(name, "confusion_")) return "confusion matrix (picture above)";
  if (starts_with(name, "bev_")) return "bird's-eye view (pictures above)";
  return owner + "output file";
}

/// Every file under out (index.html aside), as links; a folder holding more than a few
/// files (one a frame) is one row linking its first file.
std::vector<report::HtmlReport::Link> output_links(const std::string& out) {
  namespace fs = std::filesystem;
  std::map<std::string, std::vector<std::pair<std::string, std::uintmax_t>>> by_dir;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(out, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code e;
    if (!it->is_regular_file(e)) continue;
    const std::string rel = fs::relative(it->path(), out, e).generic_string();
    if (e || rel == "index.html" || rel == "comparators/perfect_camera/index.html") continue;
    by_dir[fs::path(rel).parent_path().generic_string()].emplace_back(rel, it->file_size(e));
  }
  constexpr std::size_t kListedPerFolder = 8;
  std::vector<report::HtmlReport::Link> links;
  for (auto& [dir, files] : by_dir) {
    std::sort(files.begin(), files.end());
    if (files.size() <= kListedPerFolder || dir.empty()) {
      for (const auto& [rel, size] : files) links.push_back({rel, describe_output(rel), size_text(size)});
      continue;
    }
    std::uintmax_t total = 0;
    for (const auto& f : files) total += f.second;
    links.push_back({files.front().first,
                     describe_output(files.front().first) + "; " + std::to_string(files.size()) + " files, " +
                         fs::path(files.front().first).filename().string() + " .. " +
                         fs::path(files.back().first).filename().string() + " in " + dir + "/",
                     size_text(total)});
  }
  return links;
}

/// The bird's-eye views in out: this run's and, after --resume, those drawn before the
/// checkpoint (they are not redrawn), in frame order.
std::vector<std::string> bev_pictures(const std::string& out, const std::vector<std::string>& drawn) {
  std::vector<std::string> pictures = drawn;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(out, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (starts_with(name, "bev_") && ends_with(name, ".png")) pictures.push_back(name);
  }
  std::sort(pictures.begin(), pictures.end());
  pictures.erase(std::unique(pictures.begin(), pictures.end()), pictures.end());
  return pictures;
}

std::string source_text(const report::Json& source, const char* key) {
  const report::Json* v = source.find(key);
  return v != nullptr && v->is_string() ? v->as_string() : "?";
}

}  // namespace

report::Json comparators_json(const RunSummary& main, const PerfectCamera& perfect_camera) {
  report::Json j = report::Json::object();
  report::Json learned = report::comparator_json(main.learned);
  learned.set("samples_learned_per_class", class_counts_json(main.samples_learned));
  j.set("learned", learned);
  j.set("gt_balanced_teacher", teacher_json(main));
  if (perfect_camera.ran) {
    report::Json pc = report::comparator_json(perfect_camera.run.learned);
    pc.set("samples_learned_per_class", class_counts_json(perfect_camera.run.samples_learned));
    pc.set("pseudo_labels", report::pseudo_label_json(perfect_camera.run.pseudo_labels));
    j.set("perfect_camera", pc);
  } else {
    j.set("perfect_camera", nullptr);
  }
  j.set("majority", majority_json(main));
  const double bound = report::macro_f1_present(main.teacher);
  j.set("learned_over_gt_balanced_teacher",
        bound > 0.0 ? report::Json(report::macro_f1_present(main.learned) / bound) : report::Json(nullptr));
  return j;
}

report::Json window_json(const PrequentialWindow& w) {
  report::Json j = report::Json::object();
  j.set("first_frame", w.first_frame).set("end_frame", w.end_frame).set("clusters", w.scores.total());
  j.set("accuracy", report::accuracy(w.scores)).set("macro_f1", report::macro_f1_present(w.scores));
  report::Json rows = report::Json::array();
  for (const auto& row : w.scores.rows()) rows.push(report::Json::array_of(row));
  j.set("confusion", rows);
  j.set("samples_learned", w.samples_learned).set("nodes", w.nodes).set("trees_replaced", w.trees_replaced);
  j.set("splits_refused", w.splits_refused).set("samples_lost", w.samples_lost).set("peak_rss_kb", w.peak_rss_kb);
  return j;
}

bool window_from_json(const report::Json& j, PrequentialWindow& w) {
  if (!j.is_object()) return false;
  const char* const keys[] = {"first_frame", "end_frame", "samples_learned", "nodes", "trees_replaced",
                              "splits_refused", "samples_lost", "peak_rss_kb"};
  std::uint64_t* const fields[] = {&w.first_frame, &w.end_frame, &w.samples_learned, &w.nodes,
                                   &w.trees_replaced, &w.splits_refused, &w.samples_lost, &w.peak_rss_kb};
  for (std::size_t i = 0; i < sizeof(keys) / sizeof(keys[0]); ++i) {
    const report::Json* v = j.find(keys[i]);
    if (!is_count(v)) return false;
    *fields[i] = count_value(*v);
  }
  const report::Json* rows = j.find("confusion");
  if (rows == nullptr || !rows->is_array() || rows->size() != label::kClassCount) return false;
  w.scores = report::ConfusionMatrix(label::kClassCount);
  for (std::size_t t = 0; t < rows->size(); ++t) {
    const report::Json& row = rows->at(t);
    if (!row.is_array() || row.size() != label::kClassCount) return false;
    for (std::size_t k = 0; k < row.size(); ++k) {
      if (!is_count(&row.at(k))) return false;
      w.scores.add(static_cast<std::uint32_t>(t), static_cast<std::uint32_t>(k), count_value(row.at(k)));
    }
  }
  return true;
}

report::Json summary_json(const RunSummary& s) {
  report::Json j = report::Json::object();
  j.set("wiring", pipeline::to_string(s.wiring)).set("frames", s.frames).set("frames_skipped", s.frames_skipped);
  j.set("interrupted", s.interrupted);
  j.set("interrupted_after_frame", s.interrupted && s.last_frame >= 0 ? report::Json(s.last_frame) : report::Json(nullptr));
  report::Json learned_counts = report::Json::object();
  for (std::uint32_t k = 0; k < label::kClassCount; ++k) learned_counts.set(class_names()[k], s.samples_learned[k]);
  j.set("samples_learned", learned_counts);
  j.set("pseudo_labels", report::pseudo_label_json(s.pseudo_labels));
  const report::Json learned = report::comparator_json(s.learned);
  j.set("learned", learned);
  j.set("gt_balanced_teacher", teacher_json(s));
  j.set("majority", majority_json(s));
  j.set("prequential", report::comparator_json(s.prequential));
  report::Json windows = report::Json::array();
  for (const PrequentialWindow& w : s.prequential_windows) windows.push(window_json(w));
  j.set("prequential_windows", windows);
  report::Json per_class = report::Json::object();
  for (std::uint32_t k = 0; k < label::kClassCount; ++k) per_class.set(class_names()[k], s.learned.truth_count(k));
  j.set("held_out", report::Json::object()
                        .set("frames", s.eval_frames)
                        .set("clusters", s.eval_rows)
                        .set("per_class", per_class)
                        .set("classes_absent", *learned.find("classes_absent")));
  report::Json curve = report::Json::array();
  for (const CurvePoint& c : s.curve) {
    report::Json p = report::Json::object();
    p.set("frames", c.frames).set("samples", c.samples).set("accuracy", c.accuracy).set("macro_f1", c.macro_f1);
    p.set("teacher_samples", c.teacher_samples).set("teacher_accuracy", c.teacher_accuracy);
    p.set("teacher_macro_f1", c.teacher_macro_f1);
    p.set("prequential_accuracy", c.prequential_accuracy).set("prequential_macro_f1", c.prequential_macro_f1);
    curve.push(p);
  }
  j.set("learning_curve", curve);
  j.set("timing_ms", timing_json(s));
  j.set("forest", report::Json::object()
                      .set("trees_replaced", s.trees_replaced)
                      .set("splits_refused", s.splits_refused)
                      .set("samples_lost", s.forest_samples_lost)
                      .set("pipeline_samples_lost", s.pipeline_samples_lost));
  j.set("memory", report::Json::object().set("required_bytes", s.required_bytes));
  report::Json counts = report::Json::object();
  for (const auto& [name, n] : s.status_counts) counts.set(name, n);
  j.set("status_counts", counts);
  return j;
}

bool write_report(const std::string& out, const std::string& title, const report::Json& source,
                  const RunSummary& main, const ReportInputs& extra, long peak_rss_kb, std::string& error) {
  const std::vector<RunSummary>& ablation = extra.ablation;
  report::Json metrics = summary_json(main);
  metrics.set("comparators", comparators_json(main, extra.perfect_camera));
  metrics.set("warnings", report::Json::array_of(extra.warnings));
  metrics.set("notes", report::Json::array_of(extra.notes));
  metrics.set("source", source);
  metrics.set("peak_rss_kb", static_cast<std::int64_t>(peak_rss_kb));
  if (!ablation.empty()) {
    report::Json a = report::Json::object();
    for (const RunSummary& s : ablation) a.set(pipeline::to_string(s.wiring), summary_json(s));
    metrics.set("ablation", a);
  }
  const std::string curve_svg = report::line_chart_svg(learning_chart(main));
  const std::string learned_svg = report::confusion_svg(main.learned, class_names(), "Learned classifier (held-out)");
  const std::string teacher_svg =
      report::confusion_svg(main.teacher, class_names(), "gt_balanced_teacher (held-out)");
  if (!write_text(join(out, "metrics.json"), report::to_json(metrics), error) ||
      !write_text(join(out, "learning_curve.svg"), curve_svg, error) ||
      !write_text(join(out, "confusion_learned.svg"), learned_svg, error) ||
      !write_text(join(out, "confusion_teacher.svg"), teacher_svg, error)) {
    return false;
  }
  report::HtmlReport html(title);
  html.set_subtitle("written by otl " + source_text(source, "otl_version") + " (commit " +
                    source_text(source, "otl_commit") + ")");
  if (main.interrupted) {
    html.add_notice((main.last_frame >= 0 ? "Interrupted at frame " + std::to_string(main.last_frame)
                                          : std::string("Interrupted before the first frame")) +
                    ": " + std::to_string(main.frames) + " of " + std::to_string(main.train_frames) +
                    " training frames processed, so every score below is of that part only. Continue with: otl "
                    "replay --resume " + out);
  }
  std::vector<std::pair<std::string, std::string>> src;
  for (std::size_t i = 0; i < source.size(); ++i) {
    const report::Json& v = source.value_at(i);
    // The detector files as the lines the run printed, not as JSON.
    const bool files = source.key_at(i) == "detections" && !extra.detections.empty();
    src.emplace_back(source.key_at(i), files ? extra.detections : v.is_string() ? v.as_string() : report::to_json(v));
  }
  src.emplace_back("peak RSS", std::to_string(peak_rss_kb) + " kB");
  html.add_key_values("Run", src);
  for (const std::string& w : extra.warnings) html.add_notice("Warning: " + w);
  for (const std::string& n : extra.notes) html.add_paragraph("Note: " + n);
  add_comparators(html, main, extra.perfect_camera);
  add_scores(html, main);
  html.add_image("Learning curve (paper Fig. 4 style): held-out macro-F1 (solid) and accuracy (dashed) of the learned "
                 "forest and the gt_balanced_teacher, the prequential scores of the learned forest, and the majority "
                 "baseline, against the training frames processed",
                 "learning_curve.svg");
  html.add_image("Confusion matrix of the learned classifier", "confusion_learned.svg");
  html.add_image("Confusion matrix of the gt_balanced_teacher", "confusion_teacher.svg");
  if (!ablation.empty()) {
    std::vector<std::string> names;
    std::vector<std::vector<std::string>> rows;
    for (const RunSummary& s : ablation) {
      names.push_back(pipeline::to_string(s.wiring));
      rows.push_back({std::to_string(s.samples_learned[0] + s.samples_learned[1] + s.samples_learned[2]),
                      fixed(s.pseudo_labels.scores(0).precision), fixed(s.pseudo_labels.scores(0).recall),
                      fixed(report::accuracy(s.learned)), fixed(report::macro_f1_present(s.learned)),
                      fixed(report::macro_f1_present(s.teacher))});
    }
    html.add_matrix("Wirings side by side (paper Fig. 5)", "wiring",
                    {"samples learned", "car pseudo-label precision", "car pseudo-label recall", "accuracy",
                     "macro-F1", "gt_balanced_teacher macro-F1"},
                    names, rows);
  }
  report::add_confusion_table(html, "Learned classifier on the held-out clusters (rows truth, columns predicted)",
                              main.learned);
  report::add_confusion_table(html, "gt_balanced_teacher on the held-out clusters", main.teacher);
  std::vector<std::vector<std::string>> timing;
  std::vector<std::string> stages;
  for (std::size_t st = 0; st < pipeline::StageTimes::kCount; ++st) {
    stages.push_back(pipeline::stage_name(st));
    timing.push_back({fixed(main.stage_times[st].quantile_ms(0.5)), fixed(main.stage_times[st].quantile_ms(0.99))});
  }
  html.add_matrix("Time per frame, ms (file reading excluded)", "stage", {"median", "p99"}, stages, timing);
  for (const std::string& picture : bev_pictures(out, main.pictures)) {
    html.add_image("Bird's-eye view " + picture +
                       " (legend inside; solid boxes: predicted class, dashed: ground truth, fill: camera pseudo-label)",
                   picture);
  }
  html.add_links("Files of this run (docs/replay.md)", output_links(out));
  return write_text(join(out, "index.html"), html.html(), error);
}

}  // namespace otl::replay::detail
