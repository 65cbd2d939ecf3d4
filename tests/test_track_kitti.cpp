// Real data: KITTI tracking training sequence 0000, frames 100-129, measurements = the
// label_02 box centres in the velodyne frame ("gt-centres").  Every ground-truth track that
// lasts >= 10 frames must keep one tracker id for >= 80 % of its frames.
//
// TEST-ONLY conversion: the label -> velodyne transform and the oxts -> pose conversion below
// are written here from the KITTI devkit conventions because examples/kitti had not landed on
// main when this test was written; switch to otl::kitti once it has.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "test_track_support.hpp"

using namespace otl::track;
using otl::track::test::TrackerHarness;

namespace {

using Mat3d = Eigen::Matrix3d;
using Vec3d = Eigen::Vector3d;

struct GtObject {
  int frame = 0;
  int track_id = 0;
  Vec3d centre_velo = Vec3d::Zero();
  double yaw_velo = 0.0;
};

std::string data_dir() {
  const char* env = std::getenv("OTL_DATA_DIR");
  return env != nullptr ? std::string(env) : std::string(OTL_DEFAULT_DATA_DIR);
}

bool read_values(const std::string& path, const std::string& key, std::vector<double>& out) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    std::string name;
    ss >> name;
    if (name != key && name != key + ":") continue;
    out.clear();
    double v = 0.0;
    while (ss >> v) out.push_back(v);
    return true;
  }
  return false;
}

/// velo -> cam rotation/translation and the rectification (tracking calib layout).
struct Calib {
  Mat3d r_rect = Mat3d::Identity();
  Mat3d r_velo_cam = Mat3d::Identity();
  Vec3d t_velo_cam = Vec3d::Zero();
  Mat3d r_imu_velo = Mat3d::Identity();
  Vec3d t_imu_velo = Vec3d::Zero();

  Vec3d rect_to_velo(const Vec3d& p_rect) const {
    const Vec3d p_cam = r_rect.inverse() * p_rect;
    return r_velo_cam.transpose() * (p_cam - t_velo_cam);
  }
};

bool read_calib(const std::string& path, Calib& c) {
  std::vector<double> rect, velo, imu;
  if (!read_values(path, "R_rect", rect) || !read_values(path, "Tr_velo_cam", velo) ||
      !read_values(path, "Tr_imu_velo", imu) || rect.size() != 9 || velo.size() != 12 || imu.size() != 12) {
    return false;
  }
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) {
      c.r_rect(r, k) = rect[static_cast<std::size_t>(3 * r + k)];
      c.r_velo_cam(r, k) = velo[static_cast<std::size_t>(4 * r + k)];
      c.r_imu_velo(r, k) = imu[static_cast<std::size_t>(4 * r + k)];
    }
    c.t_velo_cam(r) = velo[static_cast<std::size_t>(4 * r + 3)];
    c.t_imu_velo(r) = imu[static_cast<std::size_t>(4 * r + 3)];
  }
  return true;
}

/// label_02 rows with a track id (DontCare skipped); box centre = location - (0, h/2, 0) in
/// the rectified camera frame (location is the bottom centre, camera y points down).
std::vector<GtObject> read_labels(const std::string& path, const Calib& calib) {
  std::vector<GtObject> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    GtObject o;
    std::string type;
    double trunc, occl, alpha, x1, y1, x2, y2, h, w, l, x, y, z, ry;
    if (!(ss >> o.frame >> o.track_id >> type >> trunc >> occl >> alpha >> x1 >> y1 >> x2 >> y2 >> h >> w >> l >> x >>
          y >> z >> ry)) {
      continue;
    }
    if (o.track_id < 0 || type == "DontCare") continue;
    o.centre_velo = calib.rect_to_velo(Vec3d(x, y - h / 2.0, z));
    o.yaw_velo = -ry - 3.14159265358979323846 / 2.0;
    out.push_back(o);
  }
  return out;
}

/// Velodyne -> world pose of every oxts line (KITTI devkit: Mercator + roll/pitch/yaw),
/// relative to the pose of frame `origin`, so world coordinates stay small.
std::vector<otl::RigidTransform> read_poses(const std::string& path, const Calib& calib, int origin) {
  std::vector<Eigen::Matrix4d> imu_world;
  std::ifstream in(path);
  std::string line;
  double scale = 0.0;
  const double er = 6378137.0;
  const double deg = 3.14159265358979323846 / 180.0;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    double lat, lon, alt, roll, pitch, yaw;
    if (!(ss >> lat >> lon >> alt >> roll >> pitch >> yaw)) break;
    if (imu_world.empty()) scale = std::cos(lat * deg);
    Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
    t(0, 3) = scale * lon * deg * er;
    t(1, 3) = scale * er * std::log(std::tan((90.0 + lat) * deg / 2.0));
    t(2, 3) = alt;
    t.topLeftCorner<3, 3>() = (Eigen::AngleAxisd(yaw, Vec3d::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3d::UnitY()) *
                               Eigen::AngleAxisd(roll, Vec3d::UnitX()))
                                  .toRotationMatrix();
    imu_world.push_back(t);
  }
  Eigen::Matrix4d imu_from_velo = Eigen::Matrix4d::Identity();  // inverse of Tr_imu_velo (imu -> velo)
  imu_from_velo.topLeftCorner<3, 3>() = calib.r_imu_velo.transpose();
  imu_from_velo.topRightCorner<3, 1>() = -calib.r_imu_velo.transpose() * calib.t_imu_velo;
  std::vector<otl::RigidTransform> poses;
  if (static_cast<int>(imu_world.size()) <= origin) return poses;
  const Eigen::Matrix4d origin_inv = (imu_world[static_cast<std::size_t>(origin)] * imu_from_velo).inverse();
  for (const Eigen::Matrix4d& t : imu_world) {
    const Eigen::Matrix4d velo_world = origin_inv * t * imu_from_velo;
    otl::RigidTransform pose;
    pose.rotation = velo_world.topLeftCorner<3, 3>().cast<float>();
    pose.translation = velo_world.topRightCorner<3, 1>().cast<float>();
    poses.push_back(pose);
  }
  return poses;
}

struct Continuity {
  int frames = 0;
  int majority = 0;
};

/// Runs frames [first, last] and returns per GT track: frames present, frames associated
/// with its most frequent tracker id.
std::map<int, Continuity> run_sequence(const std::vector<GtObject>& gt, int first, int last,
                                       const std::vector<otl::RigidTransform>* poses) {
  TrackerHarness h;
  std::map<int, std::map<std::uint32_t, int>> ids_of;
  std::map<int, int> frames_of;
  for (int f = first; f <= last; ++f) {
    std::vector<Measurement> meas;
    for (const GtObject& o : gt) {
      if (o.frame != f) continue;
      Measurement m = otl::track::test::measurement(static_cast<float>(o.centre_velo.x()),
                                                    static_cast<float>(o.centre_velo.y()),
                                                    static_cast<std::uint32_t>(o.track_id));
      m.z_m = static_cast<float>(o.centre_velo.z());
      m.box.yaw_rad = static_cast<float>(o.yaw_velo);
      meas.push_back(m);
      ++frames_of[o.track_id];
    }
    const otl::RigidTransform* pose = poses != nullptr ? &(*poses)[static_cast<std::size_t>(f)] : nullptr;
    REQUIRE(h.step(0.1 * f, static_cast<std::uint32_t>(f), meas, pose) == otl::Status::ok);
    for (const Track* t : h.alive()) {
      if (t->history.size() == 0 || t->history.back().frame != static_cast<std::uint32_t>(f)) continue;
      ++ids_of[static_cast<int>(t->history.back().measurement_index)][t->id];
    }
  }
  std::map<int, Continuity> out;
  for (const auto& kv : frames_of) {
    Continuity c;
    c.frames = kv.second;
    for (const auto& id : ids_of[kv.first]) c.majority = std::max(c.majority, id.second);
    out[kv.first] = c;
  }
  return out;
}

void check_continuity(const std::map<int, Continuity>& result, const char* mode) {
  int long_tracks = 0;
  for (const auto& kv : result) {
    if (kv.second.frames < 10) continue;
    ++long_tracks;
    const double fraction = static_cast<double>(kv.second.majority) / kv.second.frames;
    WARN(mode << ": GT track " << kv.first << " frames " << kv.second.frames << ", one id for " << fraction * 100.0
              << " %");
    CHECK(fraction >= 0.8);
  }
  CHECK(long_tracks >= 5);  // 0, 1, 3, 5, 6, 9 in frames 100..129
}

}  // namespace

TEST_CASE("KITTI tracking 0000 frames 100-129, gt-centres: long tracks keep one id", "[track][kitti]") {
  const std::string dir = data_dir() + "/tracking/training";
  Calib calib;
  if (!read_calib(dir + "/calib/0000.txt", calib)) {
    WARN("SKIPPED: KITTI tracking sample not found under " << dir << " (set OTL_DATA_DIR)");
    return;
  }
  const std::vector<GtObject> gt = read_labels(dir + "/label_02/0000.txt", calib);
  REQUIRE(gt.size() > 100);
  SECTION("sensor frame (reference: no ego compensation)") {
    check_continuity(run_sequence(gt, 100, 129, nullptr), "sensor frame");
  }
  SECTION("world frame from the oxts ego pose") {
    const std::vector<otl::RigidTransform> poses = read_poses(dir + "/oxts/0000.txt", calib, 100);
    REQUIRE(poses.size() >= 130);
    check_continuity(run_sequence(gt, 100, 129, &poses), "world frame");
  }
}
