// `otl replay` end to end on a small synthetic drive: every output file exists and is valid,
// the metrics are present and consistent with each other and with the files, --ablation puts
// the three wirings side by side, and --frames A:B selects frames A <= n < B.
#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "otl/core/arena.hpp"
#include "otl/kitti/labels.hpp"
#include "otl/orf/compact_model.hpp"
#include "otl/pipeline/pipeline.hpp"
#include "otl/orf/forest.hpp"
#include "otl/replay/replay.hpp"
#include "otl/report/html.hpp"
#include "test_replay_support.hpp"

using otl::report::Json;
using namespace otl::test::replay;

namespace {

const char* const kClasses[] = {"car", "pedestrian", "cyclist"};

std::vector<std::uint8_t> read_bytes(const std::string& path) {
  const std::string text = read_text(path);
  return std::vector<std::uint8_t>(text.begin(), text.end());
}


void check_unit(double v, const std::string& what) {
  INFO(what << " = " << v);
  CHECK(v >= 0.0);
  CHECK(v <= 1.0);
}

/// A square confusion matrix of non-negative integers; returns its rows.
std::vector<std::vector<std::uint64_t>> matrix_of(const Json& m, std::size_t n) {
  REQUIRE(m.is_array());
  REQUIRE(m.size() == n);
  std::vector<std::vector<std::uint64_t>> rows(n, std::vector<std::uint64_t>(n));
  for (std::size_t r = 0; r < n; ++r) {
    REQUIRE(m.at(r).size() == n);
    for (std::size_t c = 0; c < n; ++c) rows[r][c] = m.at(r).at(c).as_uint();
  }
  return rows;
}

/// accuracy, macro-F1 and samples recomputed from the confusion matrix (the oracle).
void check_evaluation(const Json& e, std::uint64_t expected_samples) {
  const auto m = matrix_of(at(e, "confusion"), 3);
  std::uint64_t total = 0, correct = 0, present = 0;
  double f1_sum = 0.0, f1_present_sum = 0.0;
  for (std::size_t k = 0; k < 3; ++k) {
    std::uint64_t truth = 0, predicted = 0;
    for (std::size_t j = 0; j < 3; ++j) {
      truth += m[k][j];
      predicted += m[j][k];
      total += m[k][j];
    }
    correct += m[k][k];
    const double p = predicted == 0 ? 0.0 : static_cast<double>(m[k][k]) / static_cast<double>(predicted);
    const double r = truth == 0 ? 0.0 : static_cast<double>(m[k][k]) / static_cast<double>(truth);
    const double f1 = p + r == 0.0 ? 0.0 : 2.0 * p * r / (p + r);
    f1_sum += f1;
    if (truth > 0) {
      f1_present_sum += f1;
      ++present;
    }
  }
  CHECK(total == expected_samples);
  CHECK(at(e, "samples").as_uint() == total);
  REQUIRE(total > 0);
  CHECK(num(e, "accuracy") == Approx(static_cast<double>(correct) / static_cast<double>(total)));
  // macro-F1 over the classes present in the held-out set; the all-class mean beside it.
  CHECK(num(e, "macro_f1") == Approx(present == 0 ? 0.0 : f1_present_sum / static_cast<double>(present)));
  CHECK(num(e, "macro_f1_all_classes") == Approx(f1_sum / 3.0));
  CHECK(at(e, "classes_present").size() == present);
  CHECK(at(e, "classes_absent").size() == 3 - present);
  check_unit(num(e, "accuracy"), "accuracy");
  check_unit(num(e, "macro_f1"), "macro_f1");
}

/// Pseudo-label precision / recall per class against their (K+1)x(K+1) confusion matrix
/// (the last row and column: no ground-truth class / no pseudo-label).
void check_pseudo_labels(const Json& q) {
  const auto m = matrix_of(at(q, "confusion"), 4);
  for (std::size_t k = 0; k < 3; ++k) {
    const std::string name = kClasses[k];
    std::uint64_t labelled = 0, truth = 0;
    for (std::size_t j = 0; j < 4; ++j) {
      labelled += m[j][k];
      truth += m[k][j];
    }
    CHECK(at(q, "labelled." + name).as_uint() == labelled);
    CHECK(at(q, "unlabelled_truth." + name).as_uint() == m[k][3]);
    const double precision = labelled == 0 ? 0.0 : static_cast<double>(m[k][k]) / static_cast<double>(labelled);
    const double recall = truth == 0 ? 0.0 : static_cast<double>(m[k][k]) / static_cast<double>(truth);
    CHECK(num(q, "precision." + name) == Approx(precision));
    CHECK(num(q, "recall." + name) == Approx(recall));
    check_unit(num(q, "precision." + name), "precision " + name);
    check_unit(num(q, "recall." + name), "recall " + name);
  }
}

/// One samples.libsvm line: "label 1:v ... 61:v # frame F cluster C track T truth X".
/// Returns the label; frame receives F.
std::uint32_t check_sample_line(const std::string& line, int& frame) {
  INFO(line.substr(0, 120));
  const std::size_t hash = line.find(" # ");
  REQUIRE(hash != std::string::npos);
  const std::vector<std::string> f = fields_of(line.substr(0, hash));
  REQUIRE(f.size() == 62);
  const long label = std::stol(f[0]);
  REQUIRE(label >= 0);
  REQUIRE(label < 3);
  for (std::size_t k = 1; k < f.size(); ++k) CHECK(f[k].rfind(std::to_string(k) + ":", 0) == 0);
  const std::vector<std::string> comment = fields_of(line.substr(hash + 3));
  REQUIRE(comment.size() >= 8);
  CHECK(comment[0] == "frame");
  CHECK(comment[2] == "cluster");
  CHECK(comment[4] == "track");
  CHECK(comment[6] == "truth");
  frame = std::stoi(comment[1]);
  return static_cast<std::uint32_t>(label);
}

/// Every frame number of samples.libsvm and tracks.txt lies in [first, end).
void check_frames_within(const std::string& out, int first, int end) {
  for (const std::string& line : lines_of(read_text(out + "/samples.libsvm"))) {
    int frame = -1;
    (void)check_sample_line(line, frame);
    CHECK(frame >= first);
    CHECK(frame < end);
  }
  for (const std::string& line : lines_of(read_text(out + "/tracks.txt"))) {
    const int frame = std::stoi(fields_of(line).at(0));
    CHECK(frame >= first);
    CHECK(frame < end);
  }
}

void check_model_and_checkpoint(const std::string& out) {
  const std::vector<std::uint8_t> model_bytes = read_bytes(out + "/model.otl");
  otl::orf::CompactModel model;
  REQUIRE(model.open(otl::ConstByteSpan(model_bytes.data(), model_bytes.size())) == otl::Status::ok);
  CHECK(model.num_classes() == 3);
  CHECK(model.num_features() == 61);

  // checkpoint.otl restores into a forest of the replay's configuration, and that forest's
  // compact model is model.otl byte for byte.
  const otl::orf::ForestConfig config = otl::replay::replay_pipeline_config(otl::pipeline::Wiring::full, 2021).forest;
  std::vector<unsigned char> buffer(otl::orf::Forest::required_bytes(config));
  otl::Arena arena(buffer.data(), buffer.size());
  auto forest = std::make_unique<otl::orf::Forest>();
  REQUIRE(forest->init(config, arena) == otl::Status::ok);
  const std::vector<std::uint8_t> checkpoint = read_bytes(out + "/checkpoint.otl");
  REQUIRE(forest->restore_checkpoint(otl::ConstByteSpan(checkpoint.data(), checkpoint.size())) == otl::Status::ok);
  std::vector<std::uint8_t> rewritten(forest->compact_model_bytes());
  std::size_t written = 0;
  REQUIRE(forest->write_compact_model(otl::ByteSpan(rewritten.data(), rewritten.size()), written) == otl::Status::ok);
  rewritten.resize(written);
  CHECK(rewritten == model_bytes);
}

/// tracks.txt: KITTI tracking results, 18 fields a line, classes the forest learns.
void check_tracks(const std::string& out) {
  const std::string text = read_text(out + "/tracks.txt");
  const std::vector<std::string> lines = lines_of(text);
  REQUIRE(!lines.empty());
  for (const std::string& line : lines) {
    INFO(line);
    CHECK(fields_of(line).size() == 18);
  }
  auto parsed = otl::kitti::parse_tracking_labels(text, "tracks.txt");
  INFO((parsed ? std::string() : parsed.error().message));
  REQUIRE(parsed);
  REQUIRE(parsed.value().size() == lines.size());
  for (const otl::kitti::Label& l : parsed.value()) {
    CHECK(l.has_score);
    check_unit(static_cast<double>(l.score), "track score");
    CHECK(l.track_id > 0);
    CHECK((l.type == otl::kitti::ObjectType::car || l.type == otl::kitti::ObjectType::pedestrian ||
           l.type == otl::kitti::ObjectType::cyclist));
  }
}

/// metrics.json "comparators": every one scored on the same held-out clusters; the majority
/// baseline predicts one class; the perfect camera ran as a whole replay of its own.
void check_comparators(const Json& metrics, std::uint64_t held_out) {
  const Json& c = at(metrics, "comparators");
  for (const char* name : {"learned", "gt_balanced_teacher", "perfect_camera", "majority"}) {
    INFO(name);
    check_evaluation(at(c, name), held_out);
  }
  CHECK(at(c, "learned").find("samples_learned_per_class") != nullptr);
  const std::string majority = at(c, "majority.class").as_string();
  const auto m = matrix_of(at(c, "majority.confusion"), 3);
  for (std::size_t k = 0; k < 3; ++k) {
    for (std::size_t j = 0; j < 3; ++j) {
      if (kClasses[j] != majority) CHECK(m[k][j] == 0);
    }
  }
  // The majority class is the most frequent class of the training ground truth.
  const Json& train = at(c, "majority.training_truth_per_class");
  for (const char* k : kClasses) CHECK(at(train, k).as_uint() <= at(train, majority).as_uint());
  CHECK(num(c, "learned_over_gt_balanced_teacher") ==
        Approx(num(c, "learned.macro_f1") / num(c, "gt_balanced_teacher.macro_f1")));
  CHECK(at(c, "perfect_camera.samples_learned_per_class.car").as_uint() > 0);
  CHECK(at(metrics, "warnings").size() == 0);
}

}  // namespace

TEST_CASE("replay e2e: a synthetic drive gives valid files and consistent metrics", "[replay]") {
  TempDir tmp("e2e");
  const std::string out = tmp / "out";
  REQUIRE(replay({drive_dir(), "--out", out, "--checkpoint-every", "8", "--pictures", "3"}) == 0);

  for (const char* name : {"model.otl", "checkpoint.otl", "samples.libsvm", "tracks.txt", "metrics.json",
                           "index.html", "learning_curve.svg", "confusion_learned.svg", "confusion_teacher.svg"}) {
    INFO(name);
    CHECK(fs::is_regular_file(fs::path(out) / name));
  }
  const Json metrics = read_json(out + "/metrics.json");
  CHECK(at(metrics, "frames").as_uint() == kTrainFrames);
  CHECK(at(metrics, "frames_skipped").as_uint() == 0);
  CHECK(at(metrics, "held_out.frames").as_uint() == kHeldOutFrames);
  CHECK(at(metrics, "source.ground_truth").as_bool());
  CHECK(at(metrics, "peak_rss_kb").as_int() > 0);

  // samples.libsvm holds exactly the learned samples, per class.
  std::array<std::uint64_t, 3> per_class{};
  std::uint64_t learned = 0;
  for (const std::string& line : lines_of(read_text(out + "/samples.libsvm"))) {
    int frame = -1;
    ++per_class[check_sample_line(line, frame)];
    CHECK(frame >= 0);
    CHECK(frame < kTrainFrames);
  }
  for (std::size_t k = 0; k < 3; ++k) {
    INFO(kClasses[k]);
    CHECK(at(metrics, std::string("samples_learned.") + kClasses[k]).as_uint() == per_class[k]);
    learned += per_class[k];
  }
  CHECK(per_class[0] > 0);  // the drive has cars and pedestrians enough to learn both
  CHECK(per_class[1] > 0);

  check_pseudo_labels(at(metrics, "pseudo_labels"));
  const std::uint64_t held_out = at(metrics, "held_out.clusters").as_uint();
  check_evaluation(at(metrics, "learned"), held_out);
  check_evaluation(at(metrics, "gt_balanced_teacher"), held_out);
  CHECK(at(metrics, "gt_balanced_teacher.samples_learned").as_uint() > 0);
  check_comparators(metrics, held_out);

  // The forest's life and the pipeline's memory: nothing lost on a clean drive.
  CHECK(at(metrics, "forest.samples_lost").as_uint() == 0);
  CHECK(at(metrics, "forest.pipeline_samples_lost").as_uint() == 0);
  CHECK(at(metrics, "forest").find("trees_replaced") != nullptr);
  CHECK(at(metrics, "forest").find("splits_refused") != nullptr);
  CHECK(at(metrics, "memory.required_bytes").as_uint() ==
        otl::pipeline::Pipeline::required_bytes(otl::replay::replay_pipeline_config(otl::pipeline::Wiring::full, 2021)));
  const Json& timing = at(metrics, "timing_ms");
  for (const char* stage : {"preprocess", "cluster", "describe", "predict", "annotate", "track", "discriminate",
                            "learn", "total"}) {
    INFO(stage);
    const Json& t = at(timing, stage);
    CHECK(at(t, "count").as_uint() == kTrainFrames);
    CHECK(num(t, "median") >= 0.0);
    CHECK(num(t, "p99") >= num(t, "median"));
  }
  CHECK(num(timing, "total.median") >= num(timing, "preprocess.median"));

  // Every processed frame has one status; the drive is clean.
  std::uint64_t statuses = 0;
  const Json& counts = at(metrics, "status_counts");
  for (std::size_t i = 0; i < counts.size(); ++i) {
    if (counts.key_at(i).rfind("status_", 0) == 0) statuses += counts.value_at(i).as_uint();
  }
  CHECK(statuses == kTrainFrames);
  CHECK(at(counts, "status_ok").as_uint() == kTrainFrames);
  CHECK(counts.find("frames_skipped") == nullptr);

  check_model_and_checkpoint(out);
  check_tracks(out);

  // The HTML shows the pictures, and every file it references exists.
  CHECK(otl::report::missing_references(out + "/index.html").empty());
  const std::string html = read_text(out + "/index.html");
  std::size_t pictures = 0;
  for (const auto& entry : fs::directory_iterator(out)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("bev_", 0) != 0) continue;
    ++pictures;
    CHECK(html.find(name) != std::string::npos);
  }
  CHECK(pictures == 3);
  CHECK(html.find("learning_curve.svg") != std::string::npos);
  CHECK(learned > 0);

  // samples.libsvm is a LIBSVM file `otl orf-predict` reads (the trailing comments included).
  CHECK(otl::cli::run_orf_predict({"--model", out + "/model.otl", out + "/samples.libsvm"}) == 0);
}

TEST_CASE("replay e2e: --ablation puts the three wirings side by side", "[replay]") {
  TempDir tmp("ablation");
  const std::string out = tmp / "out";
  REQUIRE(replay({drive_dir(), "--out", out, "--ablation", "--pictures", "0"}) == 0);
  const Json metrics = read_json(out + "/metrics.json");
  const Json& ablation = at(metrics, "ablation");
  REQUIRE(ablation.size() == 3);
  CHECK(ablation.key_at(0) == "full");
  CHECK(ablation.key_at(1) == "no-tracker");
  CHECK(ablation.key_at(2) == "volumetric-only");
  for (std::size_t i = 0; i < ablation.size(); ++i) {
    const Json& run = ablation.value_at(i);
    INFO(ablation.key_at(i));
    CHECK(at(run, "wiring").as_string() == ablation.key_at(i));
    CHECK(at(run, "frames").as_uint() == kTrainFrames);
    check_pseudo_labels(at(run, "pseudo_labels"));
    check_evaluation(at(run, "learned"), at(metrics, "held_out.clusters").as_uint());
    check_evaluation(at(run, "gt_balanced_teacher"), at(metrics, "held_out.clusters").as_uint());
    if (i > 0) CHECK(fs::is_regular_file(fs::path(out) / "ablation" / ablation.key_at(i) / "model.otl"));
  }
  // The main run is the full wiring's entry.
  CHECK(at(ablation, "full.samples_learned") == at(metrics, "samples_learned"));
  CHECK(at(ablation, "full.learned") == at(metrics, "learned"));
  // The main run's teacher is the full wiring's (the teacher follows each wiring's candidates).
  CHECK(at(ablation, "full.gt_balanced_teacher") == at(metrics, "gt_balanced_teacher"));
  CHECK(otl::report::missing_references(out + "/index.html").empty());
}

TEST_CASE("replay e2e: --frames A:B learns from frames A <= n < B only", "[replay]") {
  TempDir tmp("frames");
  const std::string out = tmp / "out";
  // 5:15 -> frames 5..14, the last 2 held out.
  REQUIRE(replay({drive_dir(), "--out", out, "--frames", "5:15", "--pictures", "0"}) == 0);
  Json metrics = read_json(out + "/metrics.json");
  CHECK(at(metrics, "source.train_frames").as_uint() == 8);
  CHECK(at(metrics, "source.eval_frames").as_uint() == 2);
  CHECK(at(metrics, "frames").as_uint() == 8);
  CHECK(at(metrics, "held_out.frames").as_uint() == 2);
  check_frames_within(out, 5, 13);

  // An end past the drive clips to its last frame: 30..39, 8 learned from.
  const std::string tail = tmp / "tail";
  REQUIRE(replay({drive_dir(), "--out", tail, "--frames", "30:100000", "--pictures", "0"}) == 0);
  metrics = read_json(tail + "/metrics.json");
  CHECK(at(metrics, "source.train_frames").as_uint() == 8);
  CHECK(at(metrics, "source.eval_frames").as_uint() == 2);
  check_frames_within(tail, 30, 38);
}

// Run by the ctest fixture otl_replay_drive before the other cases (hidden from discovery).
TEST_CASE("replay fixture: write the synthetic drive", "[.][replay_fixture]") {
  REQUIRE(write_drive(OTL_REPLAY_DRIVE_DIR));
  CHECK(fs::exists(fs::path(OTL_REPLAY_DRIVE_DIR) / "velodyne" / "0000" / "000039.bin"));
}
