// Real data, a real gap: `otl track` (run in-process through otl_cli, default tracker, sensor
// frame) on KITTI tracking 0000 frames 20-129 with the PointRCNN Car detections, from a copy of
// the sequence directory whose velodyne .bin files 50-79 are left out.  KITTI time is frame
// index x 0.1 s, so the tracker sees one 3.1 s gap (issue 16: before the fix every frame after
// it was refused and the pre-gap tracks were written for ever).
//
// Scored on its results file: per frame, the ground-truth Car and Van objects (the detector's
// class and the one the KITTI devkit's car evaluation calls its neighbour) and the output boxes
// are paired by bird's-eye centre distance <= 2 m in the velodyne frame (last frame's pair
// first, then greedily by distance, as otl track's CLEAR-MOT counts).  A ground-truth frame is
// evaluated where the devkit evaluates it: truncation 0 and occlusion <= 2 (a van leaving the
// image is truncated, and PointRCNN's camera-view detections stop).  Every ground-truth track
// with >= 10 evaluated frames after the gap must be paired with one output id in >= 80 % of
// them.  Which tracks those are comes from label_02, not from this file.  SKIPs without data.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "command.hpp"
#include "otl/kitti/calibration.hpp"
#include "otl/kitti/labels.hpp"
#include "test_kitti_support.hpp"

namespace fs = std::filesystem;

namespace {

constexpr int kGapBegin = 50;  ///< first frame left out
constexpr int kGapEnd = 80;    ///< first frame after the gap
constexpr int kMinFrames = 10;
constexpr double kMinFraction = 0.8;
constexpr float kMatchM = 2.0F;

struct Object {
  int id = 0;             ///< GT track id or output track id
  otl::Vec2f xy;          ///< bird's-eye centre, velodyne frame
  bool evaluated = true;  ///< ground truth: the devkit would evaluate this frame of it
};
using ByFrame = std::map<int, std::vector<Object>>;

/// The tracking training directory without velodyne/0000/0000{50..79}.bin (symbolic links
/// to the shared files, nothing copied).
void link_sequence_without_gap(const std::string& training, const std::string& out) {
  for (const char* dir : {"calib", "label_02", "oxts"}) {
    fs::create_directories(fs::path(out) / dir);
    fs::create_symlink(fs::path(training) / dir / "0000.txt", fs::path(out) / dir / "0000.txt");
  }
  const fs::path clouds = fs::path(out) / "velodyne" / "0000";
  fs::create_directories(clouds);
  for (const fs::directory_entry& e : fs::directory_iterator(fs::path(training) / "velodyne" / "0000")) {
    const int frame = std::stoi(e.path().stem().string());
    if (frame < kGapBegin || frame >= kGapEnd) fs::create_symlink(e.path(), clouds / e.path().filename());
  }
}

ByFrame by_frame(const std::vector<otl::kitti::Label>& labels, const otl::kitti::Calibration& calib,
                 bool (*keep)(const otl::kitti::Label&)) {
  ByFrame out;
  for (const otl::kitti::Label& l : labels) {
    if (!keep(l)) continue;
    const bool evaluated = l.truncated <= 0.0F && l.occluded <= 2;  // devkit max_truncation 0, max_occlusion 2
    out[l.frame].push_back(Object{l.track_id, otl::kitti::label_box_velodyne(l, calib).center.head<2>(), evaluated});
  }
  return out;
}

bool detector_class(const otl::kitti::Label& l) {
  return l.type == otl::kitti::ObjectType::car || l.type == otl::kitti::ObjectType::van;
}
bool any_output(const otl::kitti::Label&) { return true; }

/// GT id -> output id it was paired with, for one frame (see the file comment).
std::map<int, int> pair_frame(const std::vector<Object>& truth, const std::vector<Object>& out,
                              const std::map<int, int>& previous) {
  std::map<int, int> now;
  std::set<std::size_t> used_t, used_o;
  const auto d = [&](std::size_t t, std::size_t o) { return (truth[t].xy - out[o].xy).norm(); };
  const auto pair = [&](std::size_t t, std::size_t o) {
    used_t.insert(t);
    used_o.insert(o);
    now[truth[t].id] = out[o].id;
  };
  for (std::size_t t = 0; t < truth.size(); ++t) {
    const auto prev = previous.find(truth[t].id);
    for (std::size_t o = 0; prev != previous.end() && o < out.size(); ++o) {
      if (out[o].id == prev->second && !used_t.count(t) && !used_o.count(o) && d(t, o) <= kMatchM) pair(t, o);
    }
  }
  std::vector<std::pair<float, std::pair<std::size_t, std::size_t>>> candidates;
  for (std::size_t t = 0; t < truth.size(); ++t) {
    for (std::size_t o = 0; o < out.size(); ++o) {
      if (d(t, o) <= kMatchM) candidates.push_back({d(t, o), {t, o}});
    }
  }
  std::sort(candidates.begin(), candidates.end());
  for (const auto& c : candidates) {
    if (!used_t.count(c.second.first) && !used_o.count(c.second.second)) pair(c.second.first, c.second.second);
  }
  return now;
}

}  // namespace

TEST_CASE("KITTI 0000 without frames 50-79, otl track on PointRCNN cars: every long car track after the gap keeps one id",
          "[track][kitti][faults]") {
  const std::string data = otl::kitti::test::data_dir();
  if (data.empty()) {
    WARN("SKIPPED: real KITTI data not found ($OTL_DATA_DIR, " OTL_DEFAULT_DATA_DIR ")");
    return;
  }
  const std::string training = data + "/tracking/training";
  const std::string detections = data + "/detections/tracking/training/pointrcnn_Car/0000.txt";
  if (!fs::is_regular_file(training + "/label_02/0000.txt") || !fs::is_regular_file(detections)) {
    WARN("SKIPPED: KITTI tracking 0000 labels or PointRCNN Car detections not found under " << data);
    return;
  }
  auto calib = otl::kitti::read_calibration(training + "/calib/0000.txt");
  REQUIRE(calib.ok());
  auto labels = otl::kitti::read_tracking_labels(training + "/label_02/0000.txt");
  REQUIRE(labels.ok());
  const ByFrame truth = by_frame(labels.value(), calib.value(), detector_class);
  REQUIRE(truth.count(kGapBegin - 1) == 1);
  REQUIRE(truth.count(kGapEnd) == 1);

  otl::kitti::test::ScratchDir scratch;
  const std::string dir = scratch.path() + "/training";
  link_sequence_without_gap(training, dir);
  const std::string results = scratch.path() + "/results.txt";
  REQUIRE(otl::cli::run_track({"--kitti-tracking", dir, "--measurements", "detections", "--detections", detections,
                               "--format", "pointrcnn", "--out", results}) == otl::cli::kExitOk);
  auto written = otl::kitti::read_tracking_labels(results);
  REQUIRE(written.ok());
  const ByFrame output = by_frame(written.value(), calib.value(), any_output);
  CHECK(output.count(kGapEnd) == 1);  // tracking resumes on the first frame after the gap
  for (int f = kGapBegin; f < kGapEnd; ++f) CHECK(output.count(f) == 0);

  // Which ids held the gap's last frame, and per GT track after the gap: evaluated frames and
  // how many of them were paired with each output id.
  std::set<int> ids_before;
  for (const Object& o : output.at(kGapBegin - 1)) ids_before.insert(o.id);
  std::map<int, int> frames_of;
  std::map<int, std::map<int, int>> paired;
  std::map<int, int> previous;
  for (const auto& kv : truth) {
    if (kv.first < kGapEnd) continue;
    const auto out = output.find(kv.first);
    const std::map<int, int> now = pair_frame(kv.second, out == output.end() ? std::vector<Object>{} : out->second,
                                              previous);
    for (const Object& t : kv.second) {
      if (!t.evaluated) continue;
      ++frames_of[t.id];
      const auto p = now.find(t.id);
      if (p != now.end()) ++paired[t.id][p->second];
    }
    for (const auto& p : now) CHECK(ids_before.count(p.second) == 0);  // nothing frozen from before the gap
    previous = now;
  }
  int long_tracks = 0;
  for (const auto& kv : frames_of) {
    if (kv.second < kMinFrames) continue;
    ++long_tracks;
    int majority = 0;
    for (const auto& id : paired[kv.first]) majority = std::max(majority, id.second);
    const double fraction = static_cast<double>(majority) / kv.second;
    WARN("GT track " << kv.first << ": " << kv.second << " evaluated frames after the gap, one id for "
                     << fraction * 100.0 << " %");
    CHECK(fraction >= kMinFraction);
  }
  CHECK(long_tracks >= 1);
}
