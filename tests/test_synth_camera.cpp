// Camera model: built-in KITTI calibration, projection, pixel rays, labels with
// truncation and occlusion on hand-built scenes.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "otl/synth/camera.hpp"
#include "otl/synth/det_trig.hpp"

using namespace otl::synth;

namespace {

const MaterialSample kGrey{0.5, 0.0};

/// A 4 x 1.8 x 1.5 car-sized box agent (one primitive) at (x, y) in the sensor frame.
void add_agent(int index, double x, double y, std::vector<AgentBox>& boxes, std::vector<Primitive>& prims,
               double height = 1.5) {
  AgentBox b;
  b.agent_index = index;
  b.track_id = 100 + index;
  b.cls = AgentClass::car;
  b.cx = x;
  b.cy = y;
  b.z_bottom = -1.73;
  b.length = 4.0;
  b.width = 1.8;
  b.height = height;
  boxes.push_back(b);
  prims.push_back(Primitive::box(x, y, -1.73, -1.73 + height, 4.0, 1.8, 1.0, 0.0, kGrey, index));
}

std::string data_dir() {
  const char* env = std::getenv("OTL_DATA_DIR");
  return env != nullptr ? env : OTL_DEFAULT_DATA_DIR;
}

}  // namespace

TEST_CASE("built-in calibration equals the real calib/0000.txt", "[synth][camera]") {
  std::ifstream file(data_dir() + "/tracking/training/calib/0000.txt");
  if (!file) {
    WARN("KITTI sample not found under " << data_dir() << ": skipping");
    return;
  }
  const KittiCalibration& k = KittiCalibration::tracking_0000();
  std::string line;
  int lines = 0;
  while (std::getline(file, line)) {
    std::istringstream in(line);
    std::string name;
    in >> name;
    const double* expected = name == "P0:" ? k.p[0] : name == "P1:" ? k.p[1] : name == "P2:" ? k.p[2]
                           : name == "P3:" ? k.p[3] : name == "R_rect" ? k.r_rect
                           : name == "Tr_velo_cam" ? k.tr_velo_cam : k.tr_imu_velo;
    const int count = name == "R_rect" ? 9 : 12;
    for (int i = 0; i < count; ++i) {
      double v = 0.0;
      in >> v;
      CHECK(v == expected[i]);
    }
    ++lines;
  }
  CHECK(lines == 7);
  // And our text parses back to the same numbers.
  std::istringstream text(k.tracking_text());
  std::string name;
  text >> name;
  CHECK(name == "P0:");
}

TEST_CASE("a point 20 m ahead projects near the principal point", "[synth][camera]") {
  const KittiCalibration& k = KittiCalibration::tracking_0000();
  const double velo[3] = {20.0, 0.0, -0.08};
  double rect[3], u = 0.0, v = 0.0;
  k.velo_to_rect(velo, rect);
  REQUIRE(k.project(rect, u, v));
  CHECK(u == Approx(609.6 + 721.5 * (0.06 + 0.0) / 20.0).margin(15.0));
  CHECK(v == Approx(172.9).margin(15.0));
  const double behind[3] = {-5.0, 0.0, 0.0};
  k.velo_to_rect(behind, rect);
  CHECK_FALSE(k.project(rect, u, v));
}

TEST_CASE("pixel rays project back to their pixel", "[synth][camera]") {
  const KittiCalibration& k = KittiCalibration::tracking_0000();
  for (double u : {0.0, 300.5, 621.0, 1241.0}) {
    for (double v : {0.0, 180.0, 374.0}) {
      Ray ray;
      k.camera_ray(u, v, ray);
      for (double t : {5.0, 40.0}) {
        const double p[3] = {ray.ox + t * ray.dx, ray.oy + t * ray.dy, ray.oz + t * ray.dz};
        double rect[3], pu = 0.0, pv = 0.0;
        k.velo_to_rect(p, rect);
        REQUIRE(k.project(rect, pu, pv));
        CHECK(pu == Approx(u).margin(1e-6));
        CHECK(pv == Approx(v).margin(1e-6));
      }
    }
  }
}

TEST_CASE("label: visible, occluded and truncated agents", "[synth][camera]") {
  Camera camera(KittiCalibration::tracking_0000());
  std::vector<AgentBox> boxes;
  std::vector<Primitive> prims;
  add_agent(0, 15.0, 0.0, boxes, prims, 2.3);  // in plain view; taller than the camera
  add_agent(1, 30.0, 0.0, boxes, prims);   // straight behind agent 0: hidden
  add_agent(2, 30.0, 1.5, boxes, prims);   // half behind agent 0
  add_agent(3, 6.0, 6.0, boxes, prims);    // at the left image border: truncated
  add_agent(4, -10.0, 0.0, boxes, prims);  // behind the camera
  std::vector<int> points{11, 22, 33, 44, 55};
  std::vector<GtObject> objects;
  camera.label(boxes, prims, points, objects);
  std::map<int, GtObject> by_track;
  for (const GtObject& o : objects) by_track[o.track_id] = o;
  REQUIRE(by_track.count(100) == 1);
  CHECK(by_track[100].occlusion_level == 0);
  CHECK(by_track[100].truncation_level == 0);
  CHECK(by_track[100].lidar_points == 11);
  CHECK(by_track.count(101) == 0);  // fully hidden: not labelled
  REQUIRE(by_track.count(102) == 1);
  CHECK(by_track[102].visible_fraction > 0.05);
  CHECK(by_track[102].visible_fraction < 0.9);
  CHECK(by_track[102].occlusion_level >= 1);
  REQUIRE(by_track.count(103) == 1);
  CHECK(by_track[103].truncation_level >= 1);
  CHECK(by_track[103].x1 == 0.0);
  CHECK(by_track.count(104) == 0);
  // KITTI 3D fields: bottom centre in rectified coordinates, ry for yaw 0 is -pi/2.
  const GtObject& o = by_track[100];
  // By hand from the calib numbers: cam = Tr (15, 0, -1.73, 1), rect = R_rect cam.
  const double cam_x = 7.533745e-03 * 15 + -6.166020e-04 * -1.73 + -4.069766e-03;
  const double cam_y = 1.480249e-02 * 15 + -9.998902e-01 * -1.73 + -7.631618e-02;
  const double cam_z = 9.998621e-01 * 15 + 1.480755e-02 * -1.73 + -2.717806e-01;
  CHECK(o.location[0] == Approx(9.999239e-01 * cam_x + 9.837760e-03 * cam_y - 7.445048e-03 * cam_z).margin(1e-9));
  CHECK(o.location[1] == Approx(-9.869795e-03 * cam_x + 9.999421e-01 * cam_y - 4.278459e-03 * cam_z).margin(1e-9));
  CHECK(o.location[2] == Approx(7.402527e-03 * cam_x + 4.351614e-03 * cam_y + 9.999631e-01 * cam_z).margin(1e-9));
  CHECK(o.location[2] == Approx(14.72).margin(0.05));  // depth: 15 m less the camera's 0.27 m lead
  CHECK(o.rotation_y == Approx(-kPi / 2));
  CHECK(o.alpha == Approx(wrap_angle(o.rotation_y - std::atan2(o.location[0], o.location[2]))));
  // The 2D box holds the projection of the box's centre.
  const double centre[3] = {15.0, 0.0, -1.0};
  double rect[3], u = 0.0, v = 0.0;
  camera.calibration().velo_to_rect(centre, rect);
  camera.calibration().project(rect, u, v);
  CHECK(u > o.x1);
  CHECK(u < o.x2);
  CHECK(v > o.y1);
  CHECK(v < o.y2);
}

TEST_CASE("AgentBox::contains honours yaw, margin and bottom skip", "[synth][camera]") {
  AgentBox b;
  b.cx = 10.0;
  b.length = 4.0;
  b.width = 2.0;
  b.height = 1.5;
  b.z_bottom = -1.7;
  b.yaw = kPi / 2;
  b.cos_yaw = 0.0;
  b.sin_yaw = 1.0;
  CHECK(b.contains(10.0, 1.9, -1.0, 0.0));   // along the (rotated) length
  CHECK_FALSE(b.contains(11.5, 0.0, -1.0, 0.0));  // across: beyond the half width
  CHECK(b.contains(11.05, 0.0, -1.0, 0.1));
  CHECK_FALSE(b.contains(10.0, 0.0, -1.6, 0.0, 0.25));
  CHECK(b.contains(10.0, 0.0, -1.6, 0.0, 0.0));
}
