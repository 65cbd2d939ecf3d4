// `otl track` beyond the tracker: the AB3DMOT baseline (examples/otl/ab3dmot_baseline.cpp,
// analytic cases: GIoU-3D, birth / min_hits / max_age, orientation correction), PointRCNN
// files read through the one range-checked parser (kitti::parse_detections; bad input is an
// error with file:line, never a cast of 1e12 to int), and the ego default on the real
// sequence (oxts poses present -> the world frame; SKIPs without data).
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "ab3dmot_baseline.hpp"
#include "command.hpp"
#include "otl/kitti/detections.hpp"
#include "otl/kitti/labels.hpp"
#include "test_kitti_support.hpp"

using otl::cli::ab3dmot::Detection;
using otl::cli::ab3dmot::giou_3d;
using otl::cli::ab3dmot::Output;
using otl::cli::ab3dmot::Tracker;
using otl::kitti::DetectionFormat;

namespace {

otl::Box3 box(float x, float y, float z, float l, float w, float h, float yaw = 0.0F) {
  otl::Box3 b;
  b.center = otl::Vec3f(x, y, z);
  b.size = otl::Vec3f(l, w, h);
  b.yaw_rad = yaw;
  return b;
}

std::string read_all(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

TEST_CASE("GIoU-3D of boxes, by hand", "[track][ab3dmot]") {
  const otl::Box3 unit = box(0, 0, 0, 1, 1, 1);
  CHECK(giou_3d(unit, unit) == Approx(1.0));
  // Touching along x: I = 0, U = 2, enclosing 2 x 1 x 1 = 2 -> 0.
  CHECK(giou_3d(unit, box(1, 0, 0, 1, 1, 1)) == Approx(0.0).margin(1e-9));
  // 1 m apart: I = 0, U = 2, enclosing 3 -> -1/3.
  CHECK(giou_3d(unit, box(2, 0, 0, 1, 1, 1)) == Approx(-1.0 / 3.0));
  // Half overlap along x: I = 0.5, U = 1.5, enclosing 1.5 -> 1/3.
  CHECK(giou_3d(unit, box(0.5F, 0, 0, 1, 1, 1)) == Approx(1.0 / 3.0));
  // Stacked with a 1 m vertical gap: enclosing height 3 -> -1/3.
  CHECK(giou_3d(unit, box(0, 0, 2, 1, 1, 1)) == Approx(-1.0 / 3.0));
  // Turned by 90 deg: the same square, 1.  Turned by 45 deg: the intersection is the regular
  // octagon of area 2 (sqrt 2 - 1), the union 2 minus it, and the convex hull of both squares
  // is the octagon through their 8 corners, of area 8 * (1/2) * (sqrt 2 / 2) * (1/2) = sqrt 2.
  CHECK(giou_3d(unit, box(0, 0, 0, 1, 1, 1, 1.5707963F)) == Approx(1.0).margin(1e-6));
  const double inter = 2.0 * (std::sqrt(2.0) - 1.0);
  const double uni = 2.0 - inter;
  const double hull = std::sqrt(2.0);
  CHECK(giou_3d(unit, box(0, 0, 0, 1, 1, 1, 0.7853982F)) == Approx(inter / uni - (hull - uni) / hull).margin(1e-6));
  CHECK(giou_3d(unit, box(0, 0, 0, 1, 1, 1, 0.7853982F)) == Approx(giou_3d(box(0, 0, 0, 1, 1, 1, 0.7853982F), unit)));
}

TEST_CASE("AB3DMOT baseline: min_hits, max_age, the start rule, one id per object", "[track][ab3dmot]") {
  Tracker t;
  std::vector<Output> out;
  const auto det = [](float x, float score = 5.0F) { return Detection{box(x, 0, 0.8F, 4, 1.8F, 1.5F), score}; };
  // Frames 1-3: the start rule outputs every track (frame_count <= min_hits).
  for (int k = 0; k < 3; ++k) {
    t.step({det(0.5F * static_cast<float>(k))}, out);
    REQUIRE(out.size() == 1);
    CHECK(out[0].id == 1);
  }
  // A second object appears on frame 4: hidden until its 3rd association (frame 6).
  for (int k = 3; k < 8; ++k) {
    t.step({det(0.5F * static_cast<float>(k)), det(30.0F)}, out);
    CHECK(out.size() == (k < 5 ? 1U : 2U));
  }
  // One miss: still output (predicted, time_since_update 1 < max_age 2) with the last score;
  // the second miss kills it.
  t.step({det(30.0F, 7.0F)}, out);
  REQUIRE(out.size() == 2);
  for (const Output& o : out) {
    if (o.id == 1) {
      CHECK(o.box.center.x() == Approx(4.0F).margin(0.05F));  // constant velocity 0.5 m / frame
      CHECK(o.score == 5.0F);
    } else {
      CHECK(o.score == 7.0F);
    }
  }
  t.step({det(30.0F)}, out);
  REQUIRE(out.size() == 1);
  CHECK(out[0].id == 2);
  CHECK(t.live_tracks() == 1);
  // Detections with no overlap (GIoU < -0.2) start new tracks.
  t.step({det(30.0F), det(60.0F)}, out);
  CHECK(t.live_tracks() == 2);
}

TEST_CASE("AB3DMOT baseline: orientation correction turns the state to the detection's side", "[track][ab3dmot]") {
  // Without the correction the filter would average 0.1 and 0.1 + pi towards pi / 2; with it
  // the innovation is the acute angle and the state follows the detection's side (so the
  // baseline's output heading flips with the detector's, unlike otl::track's).
  Tracker t;
  std::vector<Output> out;
  for (int k = 0; k < 12; ++k) {
    const float yaw = (k % 2 == 0) ? 0.1F : 0.1F + 3.14159265F;  // the detector flips the heading
    t.step({Detection{box(10, 5, 0.8F, 4, 1.8F, 1.5F, yaw), 5.0F}}, out);
    REQUIRE(out.size() == 1);
    CHECK(std::fabs(std::remainder(out[0].box.yaw_rad - yaw, 6.2831853F)) < 1e-3F);
  }
}

TEST_CASE("PointRCNN files: 3D boxes parsed, bad input is file:line and an error", "[track][kitti][input]") {
  auto ok = otl::kitti::parse_detections("20,2,283.6,178.1,409.7,281.4,7.53,2.01,1.77,4.18,-6.19,2.15,16.53,-2.16,-1.80\n",
                                         "p.txt", DetectionFormat::pointrcnn);
  REQUIRE(ok.ok());
  const otl::kitti::Detection& d = ok.value().at(20).at(0);
  CHECK(d.has_box3d);
  CHECK(d.box3d.height_m == Approx(2.01));
  CHECK(d.box3d.length_m == Approx(4.18));
  CHECK(d.box3d.z_m == Approx(16.53));
  CHECK(d.box3d.rotation_y_rad == Approx(-2.16));
  const std::pair<const char*, const char*> bad[] = {
      {"20,1e12,1,2,3,4,5,2,1.8,4,0,1,10,0,0\n", "p.txt:1: column 2 (class)"},
      {"1e20,2,1,2,3,4,5,2,1.8,4,0,1,10,0,0\n", "p.txt:1: column 1 (frame)"},
      {"20,2,1,2,3,4,5,2,1.8,4,0,1,10,0,0\n20,7,1,2,3,4,5,2,1.8,4,0,1,10,0,0\n", "p.txt:2: unknown PointRCNN class 7"},
      {"20,2,1,2,3,4,5,-2,1.8,4,0,1,10,0,0\n", "p.txt:1: 3D box dimensions must be > 0"},
      {"20,2,1,2,3,4,5,2,1.8,4,0,1,nan,0,0\n", "p.txt:1: column 13"},
      {"20,2,1,2,3,4,5,2,1.8,4,0,1,10,0,x\n", "p.txt:1: column 15"},
      {"20,2,1,2,3,4,5,2,1.8,4,0,1,10,0\n", "p.txt:1: 14 fields, expected 15"},
  };
  for (const auto& [text, message] : bad) {
    INFO(text);
    auto parsed = otl::kitti::parse_detections(text, "p.txt", DetectionFormat::pointrcnn);
    REQUIRE_FALSE(parsed.ok());
    CHECK_THAT(parsed.error().message, Catch::Contains(message));
  }
}

TEST_CASE("otl track: a bad PointRCNN file fails the run, --ego auto is the oxts world frame", "[track][kitti][data]") {
  OTL_KITTI_DATA_OR_SKIP(data);
  const std::string training = data + "/tracking/training";
  const std::string detections = data + "/detections/tracking/training/pointrcnn_Car/0000.txt";
  otl::kitti::test::ScratchDir scratch;
  const std::string bad = scratch.path() + "/bad.txt";
  std::ofstream(bad) << "20,1e12,1,2,3,4,5,2,1.8,4,0,1,10,0,0\n";
  CHECK(otl::cli::run_track({"--kitti-tracking", training, "--measurements", "detections", "--detections", bad,
                             "--format", "pointrcnn", "--no-sweep"}) == otl::cli::kExitFailure);
  const auto run = [&](const std::vector<std::string>& extra, const std::string& out) {
    std::vector<std::string> args = {"--kitti-tracking", training, "--measurements", "detections", "--detections",
                                     detections, "--format", "pointrcnn", "--no-sweep", "--out", out};
    args.insert(args.end(), extra.begin(), extra.end());
    REQUIRE(otl::cli::run_track(args) == otl::cli::kExitOk);
    return read_all(out);
  };
  const std::string by_default = run({}, scratch.path() + "/default.txt");
  const std::string oxts = run({"--ego", "oxts"}, scratch.path() + "/oxts.txt");
  const std::string none = run({"--ego", "none"}, scratch.path() + "/none.txt");
  CHECK(!by_default.empty());
  CHECK(by_default == oxts);
  CHECK(by_default != none);
  // z survives the world frame and the way back: every output near a labelled car or van
  // (bird's-eye centre <= 1 m) has its box bottom within 0.5 m of the label's (camera y; the
  // old output set z = 0 in the world frame, i.e. at the sensor's height, ~0.9 m above a car's centre).
  auto written = otl::kitti::parse_tracking_labels(by_default, "default.txt");
  auto labels = otl::kitti::read_tracking_labels(training + "/label_02/0000.txt");
  REQUIRE(written.ok());
  REQUIRE(labels.ok());
  std::size_t compared = 0;
  for (const otl::kitti::Label& o : written.value()) {
    for (const otl::kitti::Label& g : labels.value()) {
      if (g.frame != o.frame || g.dont_care()) continue;
      if (std::hypot(g.location.x() - o.location.x(), g.location.z() - o.location.z()) > 1.0) continue;
      ++compared;
      CHECK(std::fabs(g.location.y() - o.location.y()) < 0.5);
    }
  }
  CHECK(compared > 100);
  // The baseline runs on the same input and writes results too.
  CHECK(!run({"--tracker", "ab3dmot"}, scratch.path() + "/ab3dmot.txt").empty());
}
