// `otl replay --synth`: the drive generated in memory equals the one `otl synth` writes, frame
// by frame (clouds, labels, detections, poses) and end to end (the same model, checkpoint,
// samples, tracks and metrics); its options; the prequential series and --no-tree-replacement.
#include <cstring>
#include <string>
#include <vector>

#include "otl/replay/replay.hpp"
#include "otl/replay/source.hpp"
#include "test_replay_support.hpp"

using otl::report::Json;
using namespace otl::test::replay;

namespace {

constexpr int kFrames = 20;
// Domain knobs away from their defaults, so the test also shows they reach both paths alike.
const std::vector<std::string> kDrive = {"--agents", "cars=10,pedestrians=8,cyclists=5,parked=4", "--azimuth-step",
                                         "0.34", "--object-scale", "1.1", "--intensity-scale", "0.8"};

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

/// The drive on disk, written by `otl synth --seed 7 --frames 20 kDrive`.
std::string written_drive(const TempDir& dir) {
  const std::string out = dir / "drive";
  REQUIRE(otl::cli::run_synth(with({"--out", out, "--seed", "7", "--frames", std::to_string(kFrames), "--quiet"},
                                   kDrive)) == 0);
  return out;
}

otl::replay::ReplayOptions synth_options(const std::vector<std::string>& extra = {}) {
  otl::replay::ReplayOptions o;
  std::string error;
  const bool parsed = otl::replay::parse_replay_options(
      with(with({"--synth", "7", "--frames", std::to_string(kFrames)}, kDrive), extra), o, error);
  INFO(error);
  REQUIRE(parsed);
  return o;
}

bool same_box(const otl::Box2& a, const otl::Box2& b) {
  return a.x1 == b.x1 && a.y1 == b.y1 && a.x2 == b.x2 && a.y2 == b.y2;
}

void check_same_frame(const otl::replay::SourceFrame& disk, const otl::replay::SourceFrame& memory) {
  const otl::kitti::Frame& a = disk.frame;
  const otl::kitti::Frame& b = memory.frame;
  INFO("frame " << a.index);
  CHECK(a.index == b.index);
  CHECK(a.timestamp_s == b.timestamp_s);
  CHECK(a.has_labels == b.has_labels);
  REQUIRE(disk.points.size() == memory.points.size());
  CHECK(std::memcmp(disk.points.data(), memory.points.data(), disk.points.size() * sizeof(disk.points[0])) == 0);
  REQUIRE(a.labels.size() == b.labels.size());
  for (std::size_t i = 0; i < a.labels.size(); ++i) {
    const otl::kitti::Label& p = a.labels[i];
    const otl::kitti::Label& q = b.labels[i];
    CHECK(p.track_id == q.track_id);
    CHECK(p.type == q.type);
    CHECK(p.truncated == q.truncated);
    CHECK(p.occluded == q.occluded);
    CHECK(p.alpha == q.alpha);
    CHECK(same_box(p.box2, q.box2));
    CHECK(p.dimensions == q.dimensions);
    CHECK(p.location == q.location);
    CHECK(p.rotation_y == q.rotation_y);
  }
  REQUIRE(a.detections.size() == b.detections.size());
  for (std::size_t i = 0; i < a.detections.size(); ++i) {
    CHECK(a.detections[i].cls == b.detections[i].cls);
    CHECK(same_box(a.detections[i].box, b.detections[i].box));
    CHECK(a.detections[i].score == b.detections[i].score);
  }
  REQUIRE(a.oxts.has_value());
  REQUIRE(b.oxts.has_value());
  CHECK(a.oxts->values == b.oxts->values);
  REQUIRE(disk.pose.has_value());
  REQUIRE(memory.pose.has_value());
  CHECK(disk.pose->matrix() == memory.pose->matrix());
  CHECK(a.calibration->velo_to_cam == b.calibration->velo_to_cam);
  CHECK(a.calibration->projection[2] == b.calibration->projection[2]);
}

/// metrics.json without what differs between two runs of the same frames: timings, the
/// process's memory and where the frames came from.
Json comparable(const Json& all) {
  const Json j = without_peak_rss(all);
  Json out = Json::object();
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string& key = j.key_at(i);
    if (key != "timing_ms" && key != "source") out.set(key, j.value_at(i));
  }
  return out;
}

}  // namespace

TEST_CASE("replay --synth: every frame equals the one otl synth writes and the readers load", "[replay][synth]") {
  TempDir tmp("synth_frames");
  const std::string dir = written_drive(tmp);
  const otl::replay::ReplayOptions o = synth_options();
  auto disk = otl::replay::open_source(dir, otl::replay::SourceOptions{});
  auto memory = otl::replay::open_synthetic_source(o.synth_config, o.source);
  REQUIRE(disk);
  REQUIRE(memory);
  REQUIRE(otl::replay::frame_count(disk.value()) == kFrames);
  REQUIRE(otl::replay::frame_count(memory.value()) == kFrames);
  CHECK(memory.value().detector == disk.value().detector);  // the family discovery picks on disk
  CHECK(disk.value().warnings.empty());
  std::string error;
  otl::replay::SourceFrame a, b;
  for (std::size_t i = 0; i < kFrames; ++i) {
    REQUIRE(otl::replay::load_source_frame(disk.value(), i, a, error));
    REQUIRE(otl::replay::load_source_frame(memory.value(), i, b, error));
    check_same_frame(a, b);
  }
  // Out of order (a held-out block first, then from the start): the same frames again.
  for (const std::size_t i : {17U, 3U, 4U, 19U, 0U}) {
    REQUIRE(otl::replay::load_source_frame(disk.value(), i, a, error));
    REQUIRE(otl::replay::load_source_frame(memory.value(), i, b, error));
    check_same_frame(a, b);
  }
  // The perfect_camera comparator's source: ground-truth boxes as detections, both ways.
  otl::replay::Source gt_disk = disk.value(), gt_memory = memory.value();
  gt_disk.ground_truth_teacher = gt_memory.ground_truth_teacher = true;
  REQUIRE(otl::replay::load_source_frame(gt_disk, 9, a, error));
  REQUIRE(otl::replay::load_source_frame(gt_memory, 9, b, error));
  CHECK(a.frame.detections.size() == a.frame.labels.size());
  check_same_frame(a, b);
}

TEST_CASE("replay --synth end to end: the model, samples, tracks and metrics of the written drive",
          "[replay][synth]") {
  TempDir tmp("synth_run");
  const std::string dir = written_drive(tmp);
  const std::vector<std::string> common = {"--pictures", "1", "--prequential-window", "5"};
  REQUIRE(replay_captured(with({dir, "--out", tmp / "disk"}, common)).code == 0);
  REQUIRE(replay_captured(with(with(with({"--synth", "7", "--frames", std::to_string(kFrames)}, kDrive), common),
                               {"--out", tmp / "memory"}))
              .code == 0);
  for (const char* file : {"model.otl", "checkpoint.otl", "teacher.otl", "samples.libsvm", "tracks.txt"}) {
    INFO(file);
    const std::string one = read_text(tmp / ("disk/" + std::string(file)));
    CHECK_FALSE(one.empty());
    CHECK(one == read_text(tmp / ("memory/" + std::string(file))));
  }
  const Json disk = read_json(tmp / "disk/metrics.json");
  const Json memory = read_json(tmp / "memory/metrics.json");
  CHECK(otl::report::to_json(comparable(disk)) == otl::report::to_json(comparable(memory)));
  CHECK(at(memory, "source.synth.seed").as_uint() == 7);
  CHECK(at(memory, "source.synth.object_scale").as_double() == 1.1);
  CHECK(at(memory, "source.ego_poses").as_bool());
  CHECK(at(memory, "comparators.perfect_camera.macro_f1").as_double() ==
        at(disk, "comparators.perfect_camera.macro_f1").as_double());

  // The prequential series: windows of 5 training frames (16 of the 20 learn, 4 are held out),
  // whose confusion matrices add up to the run's prequential matrix.
  const Json& windows = at(memory, "prequential_windows");
  REQUIRE(windows.size() == 4);
  std::vector<std::vector<std::uint64_t>> sum(3, std::vector<std::uint64_t>(3, 0));
  std::uint64_t previous_end = 0, previous_samples = 0;
  for (std::size_t w = 0; w < windows.size(); ++w) {
    const Json& window = windows.at(w);
    CHECK(at(window, "first_frame").as_uint() == previous_end);
    CHECK(at(window, "end_frame").as_uint() == std::min<std::uint64_t>(previous_end + 5, 16));
    previous_end = at(window, "end_frame").as_uint();
    CHECK(at(window, "samples_learned").as_uint() >= previous_samples);
    previous_samples = at(window, "samples_learned").as_uint();
    CHECK(num(window, "nodes") >= 100);  // at least the roots of the trees
    CHECK(num(window, "samples_lost") == 0);
    CHECK(num(window, "peak_rss_kb") > 0);
    for (std::size_t r = 0; r < 3; ++r) {
      for (std::size_t c = 0; c < 3; ++c) sum[r][c] += at(window, "confusion").at(r).at(c).as_uint();
    }
  }
  CHECK(previous_samples > 0);  // the forest learned along the way
  const Json& whole = at(memory, "prequential.confusion");
  for (std::size_t r = 0; r < 3; ++r) {
    for (std::size_t c = 0; c < 3; ++c) CHECK(sum[r][c] == whole.at(r).at(c).as_uint());
  }
}

TEST_CASE("replay --synth options: bad command lines are refused with a reason", "[replay][synth]") {
  const auto refused = [](const std::vector<std::string>& args) {
    otl::replay::ReplayOptions o;
    std::string error;
    const bool parsed = otl::replay::parse_replay_options(args, o, error);
    CHECK_FALSE(parsed);
    return error;
  };
  CHECK(refused({"--synth", "7"}).find("--frames N") != std::string::npos);
  CHECK(refused({"--synth", "7", "--frames", "10", "some/dir"}).find("no DIR") != std::string::npos);
  CHECK(refused({"--synth", "x", "--frames", "10"}).find("--synth") != std::string::npos);
  CHECK(refused({"d", "--object-scale", "1.2"}).find("needs --synth SEED") != std::string::npos);
  CHECK(refused({"--synth", "7", "--frames", "10", "--object-scale", "9"}).find("scene.object_scale") !=
        std::string::npos);
  CHECK(refused({"--synth", "7", "--frames", "10", "--detector", "rrc"}).find("paper, perfect or none") !=
        std::string::npos);
  CHECK(refused({"--synth", "7", "--frames", "10", "--prequential-window", "0"}).find("--prequential-window") !=
        std::string::npos);
  // A DIR option with --synth: refused when the source opens.
  const otl::replay::ReplayOptions o = [] {
    otl::replay::ReplayOptions parsed;
    std::string error;
    REQUIRE(otl::replay::parse_replay_options({"--synth", "7", "--frames", "10", "--format", "kitti"}, parsed, error));
    return parsed;
  }();
  auto opened = otl::replay::open_synthetic_source(o.synth_config, o.source);
  REQUIRE_FALSE(opened);
  CHECK(opened.error().message.find("--format") != std::string::npos);
  TempDir tmp("synth_bad");
  const Captured run = replay_captured({"--synth", "7", "--frames", "5", "--layout", "raw", "--out", tmp / "o"});
  CHECK(run.code == 1);
  CHECK(run.err.find("do not apply") != std::string::npos);
}

TEST_CASE("replay --synth --frames A:B, --detector none, --no-tree-replacement", "[replay][synth]") {
  otl::replay::ReplayOptions o;
  std::string error;
  REQUIRE(otl::replay::parse_replay_options({"--synth", "3", "--frames", "5:12", "--detector", "none",
                                             "--no-tree-replacement", "--no-plaza"},
                                            o, error));
  CHECK(o.synth_config.frames == 12);  // the drive ends where the range does
  CHECK(o.first_frame == 5);
  CHECK(o.synth_config.detector.mode == otl::synth::DetectorConfig::Mode::none);
  CHECK_FALSE(o.synth_config.scene.plaza);
  CHECK(o.source.detector.empty());
  CHECK(otl::replay::replay_pipeline_config(o).forest.replacement_interval_samples == 0);
  o.tree_replacement = true;
  CHECK(otl::replay::replay_pipeline_config(o).forest.replacement_interval_samples ==
        otl::replay::replay_pipeline_config(otl::pipeline::Wiring::full, o.seed).forest.replacement_interval_samples);
  auto source = otl::replay::open_synthetic_source(o.synth_config, o.source);
  REQUIRE(source);
  CHECK(source.value().detection_files.empty());
  otl::replay::SourceFrame f;
  REQUIRE(otl::replay::load_source_frame(source.value(), 6, f, error));
  CHECK(f.frame.index == 6);
  CHECK(f.frame.detections.empty());
  CHECK_FALSE(f.frame.labels.empty());
  // --frames N is the drive's length: with --synth only.
  REQUIRE(otl::replay::parse_replay_options({"--frames", "30", "--synth", "3"}, o, error));
  CHECK(o.first_frame == 0);
  CHECK(o.end_frame == 30);
  CHECK(o.synth_config.frames == 30);
  otl::replay::ReplayOptions fresh;
  CHECK_FALSE(otl::replay::parse_replay_options({"d", "--frames", "30"}, fresh, error));
  CHECK(error == "bad value '30' for --frames");
  CHECK_FALSE(otl::replay::parse_replay_options({"--synth", "3", "--frames", "0"}, o, error));
}
