// Real KITTI frames: grid and KD-tree give identical partitions, and clusters cover the
// ground-truth objects (labels converted to velodyne boxes by otl::kitti).  Skips
// (WARN "SKIPPED: ...") without the data directory.
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "otl/cluster/preprocess.hpp"
#include "otl/kitti/labels.hpp"
#include "otl/kitti/velodyne.hpp"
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
  auto cloud = kitti::read_velodyne(path);
  REQUIRE(cloud.ok());
  return cloud.take().points;
}

/// Velodyne boxes of the frame's labels of the four evaluated classes.
std::vector<Box3> object_boxes(const std::string& label_path, const std::string& calib_path, int tracking_frame) {
  const auto calib = kitti::read_calibration(calib_path);
  REQUIRE(calib.ok());
  const auto labels = tracking_frame >= 0 ? kitti::read_tracking_labels(label_path) : kitti::read_object_labels(label_path);
  REQUIRE(labels.ok());
  std::vector<Box3> boxes;
  for (const kitti::Label& l : labels.value()) {
    if (tracking_frame >= 0 && l.frame != tracking_frame) continue;
    if (l.type != kitti::ObjectType::car && l.type != kitti::ObjectType::van &&
        l.type != kitti::ObjectType::pedestrian && l.type != kitti::ObjectType::cyclist) {
      continue;
    }
    boxes.push_back(kitti::label_box_velodyne(l, calib.value()));
  }
  return boxes;
}

struct Frame {
  std::string name, velodyne, calib, labels;
  int tracking_frame;
};

/// The object frames and tracking 0000 frames first..last, every step-th.
std::vector<Frame> frames(const std::string& root, int step = 7) {
  std::vector<Frame> out;
  for (const char* id : {"000000", "000001", "000002"}) {
    const std::string o = root + "/object/training/";
    out.push_back(Frame{std::string("object ") + id, o + "velodyne/" + id + ".bin", o + "calib/" + id + ".txt",
                        o + "label_2/" + id + ".txt", -1});
  }
  for (int f = 100; f <= 129; f += step) {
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
  oracle::PreprocessHarness pre(PreprocessConfig::paper());
  REQUIRE(pre.init_status == Status::ok);
  pre.run(raw);
  return pre.output();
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
  for (const Frame& f : frames(data_dir(), 1)) {
    const auto points = paper_preprocess(read_velodyne(f.velodyne));
    oracle::Harness h(config);
    REQUIRE(h.run(points) == Status::ok);
    std::vector<int> cluster_of(points.size(), -1);
    for (std::size_t k = 0; k < h.set.size(); ++k) {
      for (const auto i : h.set.indices(h.set[k])) cluster_of[i] = static_cast<int>(k);
    }
    for (const Box3& box : object_boxes(f.labels, f.calib, f.tracking_frame)) {
      std::vector<int> counts(h.set.size(), 0);
      int in_box = 0;
      for (std::size_t i = 0; i < points.size(); ++i) {
        if (!kitti::box_contains(box, Vec3f(points[i].x, points[i].y, points[i].z))) continue;
        ++in_box;
        if (cluster_of[i] >= 0) ++counts[static_cast<std::size_t>(cluster_of[i])];
      }
      if (in_box < 50) continue;
      int best = 0;
      for (const int c : counts) best = std::max(best, c);
      ++boxes;
      covered += 2 * best >= in_box ? 1 : 0;
      if (2 * best < in_box) WARN(f.name << ": box with " << in_box << " points, best cluster " << best);
    }
  }
  const double share = boxes > 0 ? static_cast<double>(covered) / boxes : 0.0;
  WARN("GT overlap: " << covered << " of " << boxes << " boxes (" << 100.0 * share << " %) have one cluster holding >= 50 %");
  CHECK(boxes >= 20);
  CHECK(share >= 0.9);
}
