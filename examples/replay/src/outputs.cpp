// The replay's report: metrics.json, SVG charts, index.html (docs/replay.md lists every file).

#include <algorithm>
#include <cmath>

#include "otl/report/html.hpp"
#include "otl/report/summary.hpp"
#include "otl/report/svg.hpp"
#include "run_state.hpp"

namespace otl::replay::detail {
namespace {

const std::vector<std::string>& class_names() {
  static const std::vector<std::string> names{"car", "pedestrian", "cyclist"};
  return names;
}

report::Json timing_json(const RunSummary& s) {
  report::Json j = report::Json::object();
  for (std::size_t st = 0; st < pipeline::StageTimes::kCount; ++st) {
    j.set(pipeline::stage_name(st), report::timing_json(s.stage_ms[st]));
  }
  return j;
}

std::string fixed(double v, int digits = 3) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.*f", digits, v);
  return b;
}

report::LineChart learning_chart(const RunSummary& s) {
  report::LineChart chart;
  chart.title = "Held-out scores against samples learned";
  chart.x_label = "samples learned";
  chart.y_label = "score";
  chart.fixed_y_range = true;
  chart.width_px = 960;  // room for the legend
  report::ChartSeries f1{"learned: macro-F1", {}, {}}, acc{"learned: accuracy", {}, {}},
      tf1{"ground-truth teacher: macro-F1", {}, {}}, tacc{"ground-truth teacher: accuracy", {}, {}};
  for (const CurvePoint& c : s.curve) {
    f1.x.push_back(static_cast<double>(c.samples));
    f1.y.push_back(c.macro_f1);
    acc.x.push_back(static_cast<double>(c.samples));
    acc.y.push_back(c.accuracy);
    tf1.x.push_back(static_cast<double>(c.teacher_samples));
    tf1.y.push_back(c.teacher_macro_f1);
    tacc.x.push_back(static_cast<double>(c.teacher_samples));
    tacc.y.push_back(c.teacher_accuracy);
  }
  chart.series = {f1, acc, tf1, tacc};
  return chart;
}

void add_scores(report::HtmlReport& html, const RunSummary& s) {
  std::vector<std::pair<std::string, std::string>> rows;
  rows.emplace_back("frames learned from", std::to_string(s.frames));
  rows.emplace_back("frames skipped (unreadable)", std::to_string(s.frames_skipped));
  rows.emplace_back("held-out frames / ground-truth clusters", std::to_string(s.eval_frames) + " / " +
                                                                 std::to_string(s.eval_rows));
  rows.emplace_back("samples learned (car, pedestrian, cyclist)",
                    std::to_string(s.samples_learned[0]) + ", " + std::to_string(s.samples_learned[1]) + ", " +
                        std::to_string(s.samples_learned[2]));
  rows.emplace_back("learned classifier: accuracy / macro-F1",
                    fixed(report::accuracy(s.learned)) + " / " + fixed(report::macro_f1(s.learned)));
  rows.emplace_back("ground-truth teacher: accuracy / macro-F1",
                    fixed(report::accuracy(s.teacher)) + " / " + fixed(report::macro_f1(s.teacher)));
  rows.emplace_back("prequential (predicted before learned): accuracy / macro-F1",
                    fixed(report::accuracy(s.prequential)) + " / " + fixed(report::macro_f1(s.prequential)));
  html.add_key_values("Scores (held-out: ground-truth-matched clusters of frames never learned from)", rows);
  std::vector<std::vector<std::string>> quality;
  for (std::uint32_t k = 0; k < label::kClassCount; ++k) {
    const report::ClassScores c = s.pseudo_labels.scores(k);
    quality.push_back({std::to_string(s.pseudo_labels.labelled(k)), std::to_string(c.support), fixed(c.precision),
                       fixed(c.recall)});
  }
  html.add_matrix("Pseudo-labels produced by the Label Generator, against ground truth", "class",
                  {"labelled", "truth", "precision", "recall"}, class_names(), quality);
}

}  // namespace

report::Json summary_json(const RunSummary& s) {
  report::Json j = report::Json::object();
  j.set("wiring", pipeline::to_string(s.wiring)).set("frames", s.frames).set("frames_skipped", s.frames_skipped);
  j.set("interrupted", s.interrupted);
  report::Json learned_counts = report::Json::object();
  for (std::uint32_t k = 0; k < label::kClassCount; ++k) learned_counts.set(class_names()[k], s.samples_learned[k]);
  j.set("samples_learned", learned_counts);
  j.set("pseudo_labels", report::pseudo_label_json(s.pseudo_labels));
  j.set("learned", report::evaluation_json(s.learned));
  report::Json teacher = report::evaluation_json(s.teacher);
  teacher.set("samples_learned", s.teacher_samples);
  j.set("ground_truth_teacher", teacher);
  j.set("prequential", report::evaluation_json(s.prequential));
  j.set("held_out", report::Json::object().set("frames", s.eval_frames).set("clusters", s.eval_rows));
  report::Json curve = report::Json::array();
  for (const CurvePoint& c : s.curve) {
    report::Json p = report::Json::object();
    p.set("frames", c.frames).set("samples", c.samples).set("accuracy", c.accuracy).set("macro_f1", c.macro_f1);
    p.set("teacher_samples", c.teacher_samples).set("teacher_accuracy", c.teacher_accuracy);
    p.set("teacher_macro_f1", c.teacher_macro_f1);
    curve.push(p);
  }
  j.set("learning_curve", curve);
  j.set("timing_ms", timing_json(s));
  report::Json counts = report::Json::object();
  for (const auto& [name, n] : s.status_counts) counts.set(name, n);
  j.set("status_counts", counts);
  return j;
}

bool write_report(const std::string& out, const std::string& title, const report::Json& source,
                  const RunSummary& main, const std::vector<RunSummary>& ablation, long peak_rss_kb,
                  std::string& error) {
  report::Json metrics = summary_json(main);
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
      report::confusion_svg(main.teacher, class_names(), "Ground-truth teacher (held-out)");
  if (!write_text(join(out, "metrics.json"), report::to_json(metrics), error) ||
      !write_text(join(out, "learning_curve.svg"), curve_svg, error) ||
      !write_text(join(out, "confusion_learned.svg"), learned_svg, error) ||
      !write_text(join(out, "confusion_teacher.svg"), teacher_svg, error)) {
    return false;
  }
  report::HtmlReport html(title);
  std::vector<std::pair<std::string, std::string>> src;
  for (std::size_t i = 0; i < source.size(); ++i) {
    const report::Json& v = source.value_at(i);
    src.emplace_back(source.key_at(i), v.is_string() ? v.as_string() : report::to_json(v));
  }
  src.emplace_back("peak RSS", std::to_string(peak_rss_kb) + " kB");
  html.add_key_values("Run", src);
  add_scores(html, main);
  html.add_image("Learning curve (held-out), paper Fig. 4 style", "learning_curve.svg");
  html.add_image("Confusion matrix of the learned classifier", "confusion_learned.svg");
  html.add_image("Confusion matrix of the ground-truth teacher (ORF alone)", "confusion_teacher.svg");
  if (!ablation.empty()) {
    std::vector<std::string> names;
    std::vector<std::vector<std::string>> rows;
    for (const RunSummary& s : ablation) {
      names.push_back(pipeline::to_string(s.wiring));
      rows.push_back({std::to_string(s.samples_learned[0] + s.samples_learned[1] + s.samples_learned[2]),
                      fixed(s.pseudo_labels.scores(0).precision), fixed(s.pseudo_labels.scores(0).recall),
                      fixed(report::accuracy(s.learned)), fixed(report::macro_f1(s.learned))});
    }
    html.add_matrix("Wirings side by side (paper Fig. 5)", "wiring",
                    {"samples learned", "car pseudo-label precision", "car pseudo-label recall", "accuracy",
                     "macro-F1"},
                    names, rows);
  }
  report::add_confusion_table(html, "Learned classifier on the held-out clusters (rows truth, columns predicted)",
                              main.learned);
  report::add_confusion_table(html, "Ground-truth teacher on the held-out clusters", main.teacher);
  std::vector<std::vector<std::string>> timing;
  std::vector<std::string> stages;
  for (std::size_t st = 0; st < pipeline::StageTimes::kCount; ++st) {
    stages.push_back(pipeline::stage_name(st));
    timing.push_back({fixed(report::percentile(main.stage_ms[st], 0.5)), fixed(report::percentile(main.stage_ms[st], 0.99))});
  }
  html.add_matrix("Time per frame, ms (file reading excluded)", "stage", {"median", "p99"}, stages, timing);
  for (const std::string& picture : main.pictures) html.add_image("Bird's-eye view " + picture, picture);
  return write_text(join(out, "index.html"), html.html(), error);
}

}  // namespace otl::replay::detail
