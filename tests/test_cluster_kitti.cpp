// Real KITTI frames: grid and KD-tree give identical partitions, and clusters cover the
// ground-truth objects.  Skips (WARN "SKIPPED: ...") without the data directory.
//
// TEST-ONLY KITTI handling: the velodyne reader and the label -> velodyne box test below
// are a minimal stand-in for examples/kitti (not yet on main when this was written):
// a point p_velo is inside a label box iff, with p_rect = R0_rect (Tr_velo_to_cam p_velo)
// and d = p_rect - (x, y, z) (bottom centre), u = R_y(ry)^T d satisfies |u_x| <= l/2,
// |u_z| <= w/2, -h <= u_y <= 0 (camera y points down).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "otl/cluster/preprocess.hpp"
#include "test_cluster_oracle.hpp"

using namespace otl;
using namespace otl::cluster;

namespace {

std::string data_dir() {
  const char* env = std::getenv("OTL_DATA_DIR");
  return env != nullptr ? std::string(env) : std::string(OTL_DEFAULT_DATA_DIR);
}

bool exists(const std::string& path) { return std::ifstream(path).good(); }

std::vector<PointXYZI> read_velodyne(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  std::vector<PointXYZI> points(bytes.size() / sizeof(PointXYZI));
  std::memcpy(points.data(), bytes.data(), points.size() * sizeof(PointXYZI));
  return points;
}

struct Calib {  // test-only
  double r0[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  double tr[12] = {};
};

Calib read_calib(const std::string& path) {
  Calib c;
  std::ifstream file(path);
  std::string line;
  while (std::getline(file, line)) {
    std::istringstream in(line);
    std::string key;
    in >> key;
    if (!key.empty() && key.back() == ':') key.pop_back();
    if (key == "R0_rect" || key == "R_rect") {
      for (double& v : c.r0) in >> v;
    } else if (key == "Tr_velo_to_cam" || key == "Tr_velo_cam") {
      for (double& v : c.tr) in >> v;
    }
  }
  return c;
}

struct LabelBox {  // test-only
  std::string type;
  double h, w, l, x, y, z, ry;
};

/// Labels of one frame; tracking files carry "frame track_id" first.
std::vector<LabelBox> read_labels(const std::string& path, int tracking_frame) {
  std::vector<LabelBox> boxes;
  std::ifstream file(path);
  std::string line;
  while (std::getline(file, line)) {
    std::istringstream in(line);
    if (tracking_frame >= 0) {
      int frame = 0, track = 0;
      in >> frame >> track;
      if (frame != tracking_frame) continue;
    }
    LabelBox b;
    double skip = 0;
    in >> b.type;
    for (int k = 0; k < 7; ++k) in >> skip;  // truncated occluded alpha x1 y1 x2 y2
    in >> b.h >> b.w >> b.l >> b.x >> b.y >> b.z >> b.ry;
    boxes.push_back(b);
  }
  return boxes;
}

bool inside(const Calib& c, const LabelBox& b, const PointXYZI& p) {
  const double v[3] = {p.x, p.y, p.z};
  double cam[3], rect[3];
  for (int r = 0; r < 3; ++r) cam[r] = c.tr[4 * r] * v[0] + c.tr[4 * r + 1] * v[1] + c.tr[4 * r + 2] * v[2] + c.tr[4 * r + 3];
  for (int r = 0; r < 3; ++r) rect[r] = c.r0[3 * r] * cam[0] + c.r0[3 * r + 1] * cam[1] + c.r0[3 * r + 2] * cam[2];
  const double dx = rect[0] - b.x, dy = rect[1] - b.y, dz = rect[2] - b.z;
  const double cs = std::cos(b.ry), sn = std::sin(b.ry);
  const double ux = cs * dx - sn * dz, uz = sn * dx + cs * dz;
  return std::fabs(ux) <= 0.5 * b.l && std::fabs(uz) <= 0.5 * b.w && dy <= 0.0 && dy >= -b.h;
}

struct Frame {
  std::string name, velodyne, calib, labels;
  int tracking_frame;
};

std::vector<Frame> frames(const std::string& root) {
  std::vector<Frame> out;
  for (const char* id : {"000000", "000001", "000002"}) {
    const std::string o = root + "/object/training/";
    out.push_back(Frame{std::string("object ") + id, o + "velodyne/" + id + ".bin", o + "calib/" + id + ".txt",
                        o + "label_2/" + id + ".txt", -1});
  }
  for (const int f : {100, 107, 114, 121, 129}) {
    char id[16];
    std::snprintf(id, sizeof id, "%06d", f);
    const std::string t = root + "/tracking/training/";
    out.push_back(Frame{std::string("tracking 0000/") + id, t + "velodyne/0000/" + id + ".bin", t + "calib/0000.txt",
                        t + "label_02/0000.txt", f});
  }
  return out;
}

/// The `otl cluster` default crop: finite, z >= z_min, x*x + y*y <= max_range^2.
std::vector<PointXYZI> command_crop(const std::vector<PointXYZI>& in, float z_min, float max_range) {
  std::vector<PointXYZI> out;
  for (const auto& p : in) {
    if (is_finite(p) && p.z >= z_min && p.x * p.x + p.y * p.y <= max_range * max_range) out.push_back(p);
  }
  return out;
}

bool have_data() {
  if (exists(data_dir() + "/object/training/velodyne/000000.bin")) return true;
  WARN("SKIPPED: KITTI sample not found at " << data_dir() << " (set OTL_DATA_DIR)");
  return false;
}

std::vector<PointXYZI> paper_preprocess(const std::vector<PointXYZI>& raw) {
  const PreprocessConfig config = PreprocessConfig::paper();
  std::vector<unsigned char> buffer(Preprocessor::required_bytes(config) +
                                    Arena::bytes_for<PointXYZI>(config.max_input_points));
  Arena arena(buffer.data(), buffer.size());
  Preprocessor pre;
  BoundedVector<PointXYZI> out;
  REQUIRE(pre.init(config, arena) == Status::ok);
  REQUIRE(out.init(arena, config.max_input_points) == Status::ok);
  pre.run(PointView(raw.data(), raw.size()), out, Span<std::uint32_t>());
  return std::vector<PointXYZI>(out.begin(), out.end());
}

}  // namespace

TEST_CASE("KITTI frames: grid and KD-tree partitions are identical", "[cluster][kitti]") {
  if (!have_data()) return;
  if (!kdtree_available()) {
    WARN("SKIPPED: KD-tree method not built (OTL_ENABLE_KDTREE=OFF)");
    return;
  }
  ClusterConfig command;  // the `otl cluster` defaults
  command.min_points = 10;
  command.max_points = 25000;
  ClusterConfig rings;
  rings.use_rings = true;
  // Every frame after the paper preprocessing (both modes); the raw `otl cluster` crop
  // (54k-83k points, large dense clusters: slow for the KD-tree, slower under qemu) on two.
  for (const Frame& f : frames(data_dir())) {
    const auto raw = read_velodyne(f.velodyne);
    REQUIRE(raw.size() > 100000);
    std::vector<std::vector<PointXYZI>> clouds{paper_preprocess(raw)};
    if (f.name == "object 000000" || f.name == "tracking 0000/000100") clouds.push_back(command_crop(raw, -1.5F, 50.0F));
    for (const auto& cloud : clouds) {
      for (const ClusterConfig& config : {command, rings}) {
        oracle::Harness grid(oracle::with_method(config, Method::grid));
        oracle::Harness kdtree(oracle::with_method(config, Method::kdtree));
        REQUIRE(grid.run(cloud) == Status::ok);
        REQUIRE(kdtree.run(cloud) == Status::ok);
        INFO(f.name << ", " << cloud.size() << " points, rings " << config.use_rings);
        CHECK(grid.set.size() > 5);
        CHECK(oracle::partition_of(grid.set) == oracle::partition_of(kdtree.set));
      }
    }
  }
}

TEST_CASE("KITTI frames: one cluster holds >= 50% of each labelled object", "[cluster][kitti]") {
  if (!have_data()) return;
  ClusterConfig config;
  config.use_rings = true;
  int boxes = 0, covered = 0;
  for (const Frame& f : frames(data_dir())) {
    const auto points = paper_preprocess(read_velodyne(f.velodyne));
    const Calib calib = read_calib(f.calib);
    oracle::Harness h(config);
    REQUIRE(h.run(points) == Status::ok);
    std::vector<int> cluster_of(points.size(), -1);
    for (std::size_t k = 0; k < h.set.size(); ++k) {
      for (const auto i : h.set.indices(h.set[k])) cluster_of[i] = static_cast<int>(k);
    }
    for (const LabelBox& b : read_labels(f.labels, f.tracking_frame)) {
      if (b.type != "Car" && b.type != "Van" && b.type != "Pedestrian" && b.type != "Cyclist") continue;
      std::vector<int> counts(h.set.size(), 0);
      int in_box = 0;
      for (std::size_t i = 0; i < points.size(); ++i) {
        if (!inside(calib, b, points[i])) continue;
        ++in_box;
        if (cluster_of[i] >= 0) ++counts[static_cast<std::size_t>(cluster_of[i])];
      }
      if (in_box < 50) continue;
      int best = 0;
      for (const int c : counts) best = std::max(best, c);
      ++boxes;
      covered += 2 * best >= in_box ? 1 : 0;
      if (2 * best < in_box) WARN(f.name << ": " << b.type << " box with " << in_box << " points, best cluster " << best);
    }
  }
  const double share = boxes > 0 ? static_cast<double>(covered) / boxes : 0.0;
  WARN("GT overlap: " << covered << " of " << boxes << " boxes (" << 100.0 * share << " %) have one cluster holding >= 50 %");
  CHECK(boxes >= 20);
  CHECK(share >= 0.9);
}
