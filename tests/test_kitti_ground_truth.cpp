// otl::kitti ground-truth matching (examples/kitti/include/otl/kitti/ground_truth.hpp):
// hand-made boxes and clusters at the rule's edges, a brute-force oracle on random scenes,
// and sanity on the shared real frames clustered by the `otl cluster` step (skipped without
// the data).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "cluster_frame.hpp"
#include "otl/core/random.hpp"
#include "otl/kitti/ground_truth.hpp"
#include "otl/kitti/sequence.hpp"
#include "test_kitti_support.hpp"

namespace {

using otl::Box3;
using otl::PointXYZI;
using otl::Vec3f;
using otl::kitti::Calibration;
using otl::kitti::ClusterTruth;
using otl::kitti::Label;
using otl::kitti::ObjectType;

/// Velodyne x forward, y left, z up -> camera x right, y down, z forward; R_rect = I.
Calibration nominal_calibration() {
  Calibration c;
  c.velo_to_cam << 0, -1, 0, 0, 0, 0, -1, 0, 1, 0, 0, 0, 0, 0, 0, 1;
  return c;
}

/// A label of the given type whose velodyne box is centred at (x, y, 0), 2 x 2 x 2 m, yaw 0.
Label box_label(ObjectType type, float x, float y, const Calibration& calib) {
  Box3 box;
  box.center = Vec3f(x, y, 0.0F);
  box.size = Vec3f(2.0F, 2.0F, 2.0F);
  Label label;
  label.type = type;
  otl::kitti::set_label_box_from_velodyne(box, calib, label);
  return label;
}

/// KITTI's DontCare line: no 3D box (-1 sizes, -1000 location).
Label dont_care_label() {
  Label label;
  label.type = ObjectType::dont_care;
  label.dimensions = Eigen::Vector3d(-1, -1, -1);
  label.location = Eigen::Vector3d(-1000, -1000, -1000);
  return label;
}

/// A scene under construction: points and clusters in compressed rows.
struct Scene {
  std::vector<PointXYZI> points;
  std::vector<std::uint32_t> offsets{0};
  std::vector<std::uint32_t> indices;

  /// n points near (x, y, 0) (inside a 2 m box there), returned as their indices.
  std::vector<std::uint32_t> add_points(float x, float y, int n) {
    std::vector<std::uint32_t> added;
    for (int i = 0; i < n; ++i) {
      added.push_back(static_cast<std::uint32_t>(points.size()));
      points.push_back(PointXYZI{x - 0.9F + 0.017F * static_cast<float>(i % 100), y + 0.001F * static_cast<float>(i),
                                 0.1F, 0.5F});
    }
    return added;
  }
  void add_cluster(const std::vector<std::uint32_t>& members) {
    indices.insert(indices.end(), members.begin(), members.end());
    offsets.push_back(static_cast<std::uint32_t>(indices.size()));
  }
  std::vector<ClusterTruth> match(const std::vector<Label>& labels, const Calibration& calib) const {
    return otl::kitti::match_clusters_to_labels(otl::PointView(points.data(), points.size()), offsets, indices, labels,
                                                calib);
  }
};

std::vector<std::uint32_t> slice(const std::vector<std::uint32_t>& v, std::size_t from, std::size_t to) {
  return std::vector<std::uint32_t>(v.begin() + static_cast<std::ptrdiff_t>(from),
                                    v.begin() + static_cast<std::ptrdiff_t>(to));
}

}  // namespace

TEST_CASE("ground truth: learning classes", "[kitti][ground_truth]") {
  using otl::kitti::learning_class;
  CHECK(learning_class(ObjectType::car) == 0);
  CHECK(learning_class(ObjectType::van) == 0);
  CHECK(learning_class(ObjectType::pedestrian) == 1);
  CHECK(learning_class(ObjectType::person_sitting) == 1);
  CHECK(learning_class(ObjectType::cyclist) == 2);
  CHECK(learning_class(ObjectType::truck) == -1);
  CHECK(learning_class(ObjectType::tram) == -1);
  CHECK(learning_class(ObjectType::misc) == -1);
  CHECK(learning_class(ObjectType::dont_care) == -1);
}

TEST_CASE("ground truth: exactly 50 % matches, 49 % does not", "[kitti][ground_truth]") {
  const Calibration calib = nominal_calibration();
  Scene s;
  const auto car = s.add_points(10.0F, 0.0F, 10);
  const auto ped = s.add_points(20.0F, 5.0F, 100);
  s.add_cluster(slice(car, 0, 5));    // 5 of 10: exactly half
  s.add_cluster(slice(ped, 0, 49));   // 49 of 100
  s.add_cluster(slice(ped, 49, 51));  // 2 of 100
  // ped[51..100) stay unclustered: they still count as the box's points.
  const std::vector<Label> labels = {box_label(ObjectType::car, 10.0F, 0.0F, calib),
                                     box_label(ObjectType::pedestrian, 20.0F, 5.0F, calib)};
  const auto truth = s.match(labels, calib);
  REQUIRE(truth.size() == 3);
  CHECK(truth[0].label == 0);
  CHECK(truth[0].class_id == 0);
  CHECK(truth[0].box_fraction == 0.5F);
  CHECK_FALSE(truth[0].ignored_object);
  CHECK(truth[1].label == -1);
  CHECK(truth[1].class_id == -1);
  CHECK(truth[1].box_fraction == 0.0F);
  CHECK(truth[2].label == -1);
  // The 50 % rule is parameterised: at 0.485 the 49-point cluster matches (0.49F itself is
  // 0.4900000095, above 49 / 100).
  const auto loose = otl::kitti::match_clusters_to_labels(otl::PointView(s.points.data(), s.points.size()), s.offsets,
                                                          s.indices, labels, calib, 0.485F);
  CHECK(loose[1].label == 1);
  CHECK(loose[1].class_id == 1);
  CHECK(loose[1].box_fraction == Approx(0.49));
}

TEST_CASE("ground truth: one cluster over two boxes takes the one it holds most of", "[kitti][ground_truth]") {
  const Calibration calib = nominal_calibration();
  Scene s;
  const auto a = s.add_points(10.0F, 0.0F, 10);
  const auto b = s.add_points(10.0F, 3.0F, 20);
  const auto c = s.add_points(30.0F, 0.0F, 8);
  const auto d = s.add_points(30.0F, 3.0F, 8);
  std::vector<std::uint32_t> ab = a;
  ab.insert(ab.end(), b.begin(), b.end());
  std::vector<std::uint32_t> cd = d;  // members in any order
  cd.insert(cd.end(), c.begin(), c.end());
  s.add_cluster(ab);
  s.add_cluster(cd);
  const std::vector<Label> labels = {
      box_label(ObjectType::car, 10.0F, 0.0F, calib), box_label(ObjectType::cyclist, 10.0F, 3.0F, calib),
      box_label(ObjectType::pedestrian, 30.0F, 0.0F, calib), box_label(ObjectType::car, 30.0F, 3.0F, calib)};
  const auto truth = s.match(labels, calib);
  REQUIRE(truth.size() == 2);
  CHECK(truth[0].label == 1);  // 20 points of box 1 > 10 of box 0
  CHECK(truth[0].class_id == 2);
  CHECK(truth[0].box_fraction == 1.0F);
  CHECK(truth[1].label == 2);  // 8 = 8: the lower label index
  CHECK(truth[1].class_id == 1);
}

TEST_CASE("ground truth: a box split between two clusters", "[kitti][ground_truth]") {
  const Calibration calib = nominal_calibration();
  const std::vector<Label> labels = {box_label(ObjectType::van, 10.0F, 0.0F, calib)};
  Scene uneven;
  const auto p = uneven.add_points(10.0F, 0.0F, 10);
  uneven.add_cluster(slice(p, 0, 4));
  uneven.add_cluster(slice(p, 4, 10));
  const auto truth = uneven.match(labels, calib);
  REQUIRE(truth.size() == 2);
  CHECK(truth[0].label == -1);
  CHECK(truth[1].label == 0);
  CHECK(truth[1].class_id == 0);  // Van -> car
  CHECK(truth[1].box_fraction == 0.6F);
  // Exactly in half: both clusters hold 50 %, both take the box (documented).
  Scene halves;
  const auto q = halves.add_points(10.0F, 0.0F, 10);
  halves.add_cluster(slice(q, 0, 5));
  halves.add_cluster(slice(q, 5, 10));
  const auto both = halves.match(labels, calib);
  CHECK(both[0].label == 0);
  CHECK(both[1].label == 0);
}

TEST_CASE("ground truth: DontCare, ignored classes, empty boxes and no clusters", "[kitti][ground_truth]") {
  const Calibration calib = nominal_calibration();
  Scene s;
  const auto truck = s.add_points(10.0F, 0.0F, 12);
  const auto car = s.add_points(20.0F, 0.0F, 12);
  const auto stray = s.add_points(40.0F, 0.0F, 12);
  s.add_cluster(truck);
  s.add_cluster(car);
  s.add_cluster(stray);
  s.add_cluster({});  // an empty cluster is legal and matches nothing
  const std::vector<Label> labels = {
      dont_care_label(), box_label(ObjectType::truck, 10.0F, 0.0F, calib), dont_care_label(),
      box_label(ObjectType::car, 20.0F, 0.0F, calib),
      box_label(ObjectType::pedestrian, -30.0F, 0.0F, calib)};  // holds no point
  const auto truth = s.match(labels, calib);
  REQUIRE(truth.size() == 4);
  CHECK(truth[0].label == 1);  // indices refer to the labels vector, DontCare lines included
  CHECK(truth[0].class_id == -1);
  CHECK(truth[0].ignored_object);
  CHECK(truth[1].label == 3);
  CHECK(truth[1].class_id == 0);
  CHECK_FALSE(truth[1].ignored_object);
  CHECK(truth[2].label == -1);  // a DontCare region would not have covered it anyway
  CHECK_FALSE(truth[2].ignored_object);
  CHECK(truth[3].label == -1);
  // A DontCare line whose numbers happen to describe a box still matches nothing.
  Label fake = box_label(ObjectType::car, 40.0F, 0.0F, calib);
  fake.type = ObjectType::dont_care;
  CHECK(s.match({fake}, calib)[2].label == -1);
  // No labels, no clusters, empty offsets.
  CHECK(s.match({}, calib).size() == 4);
  CHECK(s.match({}, calib)[0].label == -1);
  const std::vector<std::uint32_t> none;
  CHECK(otl::kitti::match_clusters_to_labels(otl::PointView(s.points.data(), s.points.size()), none, none, labels,
                                             calib)
            .empty());
  // Indices outside the cloud are ignored rather than read.
  Scene bad = s;
  bad.indices[0] = 1000000;
  CHECK(bad.match(labels, calib)[0].label == 1);  // 11 of 12 still >= 50 %
}

TEST_CASE("ground truth: random scenes against a brute-force oracle", "[kitti][ground_truth]") {
  const Calibration calib = nominal_calibration();
  otl::Pcg32 rng(2024, 7);
  for (int trial = 0; trial < 40; ++trial) {
    // Overlapping yawed boxes, points in and around them, random clusters (some points in none).
    std::vector<Label> labels;
    std::vector<Box3> boxes;
    const int box_count = 1 + rng.uniform_int(0, 5);
    for (int b = 0; b < box_count; ++b) {
      Box3 box;
      box.center = Vec3f(rng.uniform_float(-4.0F, 4.0F), rng.uniform_float(-4.0F, 4.0F), 0.0F);
      box.size = Vec3f(rng.uniform_float(0.5F, 5.0F), rng.uniform_float(0.5F, 3.0F), rng.uniform_float(1.0F, 2.0F));
      box.yaw_rad = rng.uniform_float(-3.0F, 3.0F);
      Label label;
      label.type = static_cast<ObjectType>(rng.uniform_int(0, 7));
      otl::kitti::set_label_box_from_velodyne(box, calib, label);
      labels.push_back(label);
      boxes.push_back(otl::kitti::label_box_velodyne(label, calib));
    }
    Scene s;
    const int point_count = rng.uniform_int(50, 400);
    for (int i = 0; i < point_count; ++i) {
      s.points.push_back(PointXYZI{rng.uniform_float(-6.0F, 6.0F), rng.uniform_float(-6.0F, 6.0F),
                                   rng.uniform_float(-1.2F, 1.2F), 0.0F});
    }
    const int cluster_count = rng.uniform_int(1, 6);
    std::vector<std::vector<std::uint32_t>> clusters(static_cast<std::size_t>(cluster_count));
    for (int i = 0; i < point_count; ++i) {
      const int k = rng.uniform_int(-1, cluster_count - 1);
      if (k >= 0) clusters[static_cast<std::size_t>(k)].push_back(static_cast<std::uint32_t>(i));
    }
    for (const auto& c : clusters) s.add_cluster(c);
    const auto truth = s.match(labels, calib);
    REQUIRE(truth.size() == clusters.size());
    for (std::size_t k = 0; k < clusters.size(); ++k) {
      int best = -1;
      std::size_t best_held = 0, best_total = 0;
      for (std::size_t b = 0; b < boxes.size(); ++b) {
        std::size_t total = 0, held = 0;
        for (const PointXYZI& p : s.points) total += otl::kitti::box_contains(boxes[b], Vec3f(p.x, p.y, p.z)) ? 1U : 0U;
        for (const std::uint32_t i : clusters[k]) {
          const PointXYZI& p = s.points[i];
          held += otl::kitti::box_contains(boxes[b], Vec3f(p.x, p.y, p.z)) ? 1U : 0U;
        }
        if (held > 0 && 2 * held >= total && held > best_held) {
          best = static_cast<int>(b);
          best_held = held;
          best_total = total;
        }
      }
      INFO("trial " << trial << " cluster " << k);
      CHECK(truth[k].label == best);
      if (best >= 0) {
        CHECK(truth[k].class_id == otl::kitti::learning_class(labels[static_cast<std::size_t>(best)].type));
        CHECK(truth[k].ignored_object == (truth[k].class_id < 0));
        CHECK(truth[k].box_fraction == Approx(static_cast<double>(best_held) / static_cast<double>(best_total)));
      }
    }
  }
}

namespace {

/// One frame of the shared data: its cloud and the labels to match against.
struct RealFrame {
  std::string cloud;
  std::vector<Label> labels;
  std::shared_ptr<const Calibration> calib;
};

std::vector<RealFrame> shared_frames(const std::string& data) {
  std::vector<RealFrame> frames;
  auto tracking = otl::kitti::open_tracking_sequence(data + "/tracking/training", "0000");
  REQUIRE(tracking.ok());
  for (const auto& f : tracking.value().frames) frames.push_back({f.cloud_path, f.labels, f.calibration});
  auto object = otl::kitti::open_object_benchmark(data + "/object/training");
  REQUIRE(object.ok());
  for (const auto& f : object.value().frames) frames.push_back({f.cloud_path, f.labels, f.calibration});
  return frames;
}

}  // namespace

TEST_CASE("ground truth: the shared real frames clustered by the otl cluster step", "[kitti][ground_truth][data]") {
  OTL_KITTI_DATA_OR_SKIP(data);
  const std::vector<RealFrame> frames = shared_frames(data);
  // Every shipped tracking 0000 sweep (20..129 today) and the object frames 000000..000002, 000134.
  CHECK(frames.size() == otl::kitti::test::velodyne_frames(data + "/tracking/training/velodyne/0000").size() + 4);
  int big_cars = 0, big_cars_matched = 0, matched[3] = {0, 0, 0}, ignored = 0;
  for (const RealFrame& f : frames) {
    otl::cli::ClusterFrameOptions options;
    options.frame = f.cloud;
    otl::cli::ClusteredFrame clustered;
    REQUIRE(otl::cli::cluster_frame("test", options, 1, clustered) == otl::cli::kExitOk);
    const otl::PointView points(clustered.points.data(), clustered.points.size());
    const auto truth =
        otl::kitti::match_clusters_to_labels(points, clustered.offsets, clustered.indices, f.labels, *f.calib);
    REQUIRE(truth.size() == clustered.cluster_count());
    std::vector<std::vector<float>> fractions_of_box(f.labels.size());
    for (const ClusterTruth& t : truth) {
      if (t.label < 0) continue;
      REQUIRE(static_cast<std::size_t>(t.label) < f.labels.size());
      CHECK(t.box_fraction >= 0.5F);
      CHECK(t.box_fraction <= 1.0F);
      fractions_of_box[static_cast<std::size_t>(t.label)].push_back(t.box_fraction);
      if (t.ignored_object) ++ignored;
      else ++matched[t.class_id];
    }
    for (std::size_t b = 0; b < f.labels.size(); ++b) {
      // Two clusters on one box only when it is split exactly in half.
      INFO(f.cloud << " label " << b);
      CHECK((fractions_of_box[b].size() <= 1 ||
             (fractions_of_box[b].size() == 2 && fractions_of_box[b][0] == 0.5F && fractions_of_box[b][1] == 0.5F)));
      if (f.labels[b].type != ObjectType::car) continue;
      const Box3 box = otl::kitti::label_box_velodyne(f.labels[b], *f.calib);
      std::size_t inside = 0;
      for (const PointXYZI& p : clustered.points) inside += otl::kitti::box_contains(box, Vec3f(p.x, p.y, p.z)) ? 1U : 0U;
      if (inside < 20) continue;
      ++big_cars;
      big_cars_matched += fractions_of_box[b].empty() ? 0 : 1;
    }
  }
  WARN("matched clusters: car " << matched[0] << ", pedestrian " << matched[1] << ", cyclist " << matched[2]
                                << ", ignored " << ignored << "; Car boxes with >= 20 points: " << big_cars_matched
                                << " of " << big_cars << " matched");
  CHECK(big_cars >= 20);
  CHECK(big_cars_matched >= big_cars * 8 / 10);
  CHECK(matched[0] > 0);
  CHECK(matched[1] > 0);
}
