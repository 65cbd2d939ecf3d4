// Annotator: matching rule, per-class thresholds, score filter, the reference's integer IoU,
// every cap, bad input and the zero-allocation steady state.

#include <catch2/catch.hpp>

#include <limits>
#include <vector>

#include "otl/label/annotator.hpp"
#include "otl/test/alloc_counter.hpp"
#include "test_label_support.hpp"

using namespace otl;
using namespace otl::label;
using otl::label::test::AnnotatorFixture;
using otl::label::test::cluster_with_box;
using otl::label::test::cube;
using otl::label::test::detection;
using otl::label::test::pinhole;
using otl::label::test::rect;

namespace {

struct Frame {
  std::vector<cluster::Cluster> clusters;
  std::vector<Detection2D> detections;
  std::vector<Annotation> out;

  Status run(Annotator& annotator, const CameraModel& camera = pinhole()) {
    out.assign(clusters.size(), Annotation{});
    return annotator.annotate(Span<const cluster::Cluster>(clusters.data(), clusters.size()),
                              Span<const Detection2D>(detections.data(), detections.size()), camera,
                              Span<Annotation>(out.data(), out.size()));
  }
};

Box2 projected(const Box3& box) {
  Box2 r;
  REQUIRE(project_box(box, pinhole(), 0.1F, r));
  return r;
}

/// The sub-rectangle of r keeping its height and the left fraction of its width: IoU = fraction.
Box2 left_part(const Box2& r, float fraction) { return rect(r.x1, r.y1, r.x1 + fraction * r.width(), r.y2); }

}  // namespace

TEST_CASE("annotator config validation and presets", "[label][annotator]") {
  CHECK(AnnotatorConfig{}.validate() == Status::ok);
  const AnnotatorConfig ref = AnnotatorConfig::reference_preset();
  CHECK(ref.validate() == Status::ok);
  CHECK(ref.iou_threshold[kCarClass] == 0.5F);
  CHECK(ref.box_source == BoxSource::reference_axis_aligned);
  CHECK(ref.iou == IouArithmetic::reference_integer);
  AnnotatorConfig bad;
  bad.iou_threshold[1] = 0.0F;
  CHECK(bad.validate() == Status::invalid_config);
  bad = AnnotatorConfig{};
  bad.min_detection_score = std::numeric_limits<float>::quiet_NaN();
  CHECK(bad.validate() == Status::invalid_config);
  bad = AnnotatorConfig{};
  bad.max_candidates = 0;
  CHECK(bad.validate() == Status::invalid_config);
  bad = AnnotatorConfig{};
  bad.near_plane_m = -1.0F;
  CHECK(bad.validate() == Status::invalid_config);

  Annotator annotator;
  Arena empty;
  CHECK(annotator.init(AnnotatorConfig{}, empty) == Status::capacity_exceeded);
  CHECK_FALSE(annotator.initialized());
  Frame f;
  f.clusters.push_back(cluster_with_box(cube(10, 0, 0, 2)));
  CHECK(f.run(annotator) == Status::not_initialized);
}

TEST_CASE("a cluster matched by the detection on its rectangle gets its class, score and IoU", "[label][annotator]") {
  AnnotatorFixture fx;
  REQUIRE(fx.status == Status::ok);
  Frame f;
  f.clusters.push_back(cluster_with_box(cube(10, 0, 0, 2)));
  f.detections.push_back(detection(projected(f.clusters[0].box), kCarClass, 0.9F));
  REQUIRE(f.run(fx.annotator) == Status::ok);
  CHECK(f.out[0].class_id == kCarClass);
  CHECK(f.out[0].detection_score == 0.9F);
  CHECK(f.out[0].iou == Approx(1.0F));
  CHECK(f.out[0].detection == 0);
  CHECK(f.out[0].in_image);
  CHECK(fx.annotator.stats().matches == 1);
  CHECK(fx.annotator.stats().detections_used == 1);
  CHECK(fx.annotator.stats().clusters_in_image == 1);
}

TEST_CASE("two clusters competing for one detection: the better overlap wins, whatever the order",
          "[label][annotator]") {
  AnnotatorFixture fx;
  for (int order = 0; order < 2; ++order) {
    Frame f;
    const Box3 exact = cube(10, 0, 0, 2);
    const Box3 shifted = cube(10, -0.4F, 0, 2);
    f.clusters.push_back(cluster_with_box(order == 0 ? exact : shifted));
    f.clusters.push_back(cluster_with_box(order == 0 ? shifted : exact));
    f.detections.push_back(detection(projected(exact), kPedestrianClass, 0.8F));
    REQUIRE(iou(projected(shifted), projected(exact)) > 0.5F);  // both are candidates
    REQUIRE(f.run(fx.annotator) == Status::ok);
    const std::size_t winner = order == 0 ? 0 : 1;
    CHECK(f.out[winner].class_id == kPedestrianClass);
    CHECK(f.out[1 - winner].class_id == kUnknownClass);
    CHECK(f.out[1 - winner].detection == -1);
    CHECK(fx.annotator.stats().candidates == 2);
    CHECK(fx.annotator.stats().matches == 1);
  }
}

TEST_CASE("global greedy matching: a cluster that loses its best detection takes its next free one",
          "[label][annotator]") {
  // c1 sits exactly on d0; c0 overlaps d0 (IoU a) a little more than its own d1 (IoU b < a).
  // Per-cluster matching (the reference) would give d0 to c1 and leave c0 unknown.
  AnnotatorFixture fx;
  Frame f;
  f.clusters.push_back(cluster_with_box(cube(10, -0.3F, 0, 2)));  // c0
  f.clusters.push_back(cluster_with_box(cube(10, 0, 0, 2)));      // c1
  const Box2 r0 = projected(f.clusters[0].box);
  const Box2 r1 = projected(f.clusters[1].box);
  const Box2 d1_box = rect(r0.x1 + 0.2F * r0.width(), r0.y1, r0.x2 + 0.2F * r0.width(), r0.y2);
  f.detections.push_back(detection(r1, kCyclistClass, 0.9F));      // d0
  f.detections.push_back(detection(d1_box, kCyclistClass, 0.9F));  // d1
  const float a = iou(r0, r1);
  const float b = iou(r0, d1_box);
  REQUIRE(a > b);
  REQUIRE(b >= 0.5F);
  REQUIRE(iou(r1, d1_box) < 0.5F);
  REQUIRE(f.run(fx.annotator) == Status::ok);
  CHECK(f.out[1].detection == 0);
  CHECK(f.out[0].detection == 1);
  CHECK(f.out[0].iou == Approx(b));
}

TEST_CASE("exact ties go to the lower cluster index", "[label][annotator]") {
  AnnotatorFixture fx;
  Frame f;
  f.clusters.push_back(cluster_with_box(cube(10, 0, 0, 2)));
  f.clusters.push_back(cluster_with_box(cube(10, 0, 0, 2)));
  f.detections.push_back(detection(projected(f.clusters[0].box), kCarClass, 0.9F));
  REQUIRE(f.run(fx.annotator) == Status::ok);
  CHECK(f.out[0].class_id == kCarClass);
  CHECK(f.out[1].class_id == kUnknownClass);
}

TEST_CASE("per-class IoU thresholds: IoU 0.6 labels a pedestrian, not a car", "[label][annotator]") {
  AnnotatorFixture fx;  // paper thresholds {0.7, 0.5, 0.5}
  for (std::int32_t cls : {kCarClass, kPedestrianClass, kCyclistClass}) {
    Frame f;
    f.clusters.push_back(cluster_with_box(cube(10, 0, 0, 2)));
    f.detections.push_back(detection(left_part(projected(f.clusters[0].box), 0.6F), cls, 0.9F));
    REQUIRE(f.run(fx.annotator) == Status::ok);
    INFO("class " << class_name(cls));
    CHECK(f.out[0].class_id == (cls == kCarClass ? kUnknownClass : cls));
    if (cls != kCarClass) CHECK(f.out[0].iou == Approx(0.6F).margin(1e-4));
  }
  // At exactly the threshold the pair matches (IoU >= threshold), just below it does not.
  Frame f;
  f.clusters.push_back(cluster_with_box(cube(10, 0, 0, 2)));
  f.detections.push_back(detection(left_part(projected(f.clusters[0].box), 0.705F), kCarClass, 0.9F));
  REQUIRE(f.run(fx.annotator) == Status::ok);
  CHECK(f.out[0].class_id == kCarClass);
  f.detections[0] = detection(left_part(projected(f.clusters[0].box), 0.695F), kCarClass, 0.9F);
  REQUIRE(f.run(fx.annotator) == Status::ok);
  CHECK(f.out[0].class_id == kUnknownClass);
}

TEST_CASE("detections with score <= 0.5 are ignored", "[label][annotator]") {
  AnnotatorFixture fx;
  Frame f;
  f.clusters.push_back(cluster_with_box(cube(10, 0, 0, 2)));
  f.detections.push_back(detection(projected(f.clusters[0].box), kCarClass, 0.5F));
  f.detections.push_back(detection(projected(f.clusters[0].box), kPedestrianClass, 0.3F));
  REQUIRE(f.run(fx.annotator) == Status::ok);
  CHECK(f.out[0].class_id == kUnknownClass);
  CHECK(fx.annotator.stats().detections_below_score == 2);
  CHECK(fx.annotator.stats().detections_used == 0);
  f.detections[0].score = 0.51F;
  REQUIRE(f.run(fx.annotator) == Status::ok);
  CHECK(f.out[0].class_id == kCarClass);
}

TEST_CASE("clusters behind the camera or outside the image get no label", "[label][annotator]") {
  AnnotatorFixture fx;
  Frame f;
  f.clusters.push_back(cluster_with_box(cube(-10, 0, 0, 2)));   // behind
  f.clusters.push_back(cluster_with_box(cube(10, -20, 0, 2)));  // right of the image
  f.clusters.push_back(cluster_with_box(cube(10, 0, 0, 2)));
  // A detection covering the whole image would match anything projected into it.
  f.detections.push_back(detection(rect(0, 0, 100, 100), kCarClass, 0.9F));
  f.detections.push_back(detection(projected(f.clusters[2].box), kCarClass, 0.9F));
  REQUIRE(f.run(fx.annotator) == Status::ok);
  CHECK(f.out[0].visibility == BoxVisibility::behind_camera);
  CHECK(f.out[1].visibility == BoxVisibility::outside_image);
  CHECK_FALSE(f.out[0].in_image);
  CHECK(f.out[0].class_id == kUnknownClass);
  CHECK(f.out[1].class_id == kUnknownClass);
  CHECK(f.out[2].class_id == kCarClass);
  CHECK(fx.annotator.stats().clusters_behind_camera == 1);
  CHECK(fx.annotator.stats().clusters_outside_image == 1);
  CHECK(fx.annotator.stats().clusters_in_image == 1);
}

TEST_CASE("the reference's integer IoU on hand-made boxes (docs/design/label.md)", "[label][annotator]") {
  // Truncated: projected (10, 20)-(30, 40), detection (15, 25)-(35, 45): inter 15 x 15 = 225,
  // A_p = int(20.2) * int(20.3) = 400, A_d = 20 * 20 = 400: 225 / 575.
  CHECK(reference_integer_iou(rect(10.7F, 20.2F, 30.9F, 40.5F), rect(15.5F, 25.9F, 35.2F, 45.1F)) ==
        Approx(225.0 / 575.0).epsilon(1e-6));
  // Negative coordinates truncate toward zero: int(-5.7) = -5, int(-8.9) = -8.
  // inter = (4 - -5) * 10 = 90, A_p = int(15.7) * 10 = 150, A_d = 12 * 10 = 120: 90 / 180.
  CHECK(reference_integer_iou(rect(-5.7F, 0.0F, 10.0F, 10.0F), rect(-8.9F, 0.0F, 4.5F, 10.0F)) ==
        Approx(0.5).epsilon(1e-6));
  // Overlap narrower than a pixel after truncation: no intersection.
  CHECK(reference_integer_iou(rect(0.0F, 0.0F, 10.9F, 10.0F), rect(10.1F, 0.0F, 20.0F, 10.0F)) == 0.0F);
  // Continuous IoU of the first pair differs (the truncation matters).
  CHECK(iou(rect(10.7F, 20.2F, 30.9F, 40.5F), rect(15.5F, 25.9F, 35.2F, 45.1F)) != Approx(225.0 / 575.0));
}

TEST_CASE("the reference preset projects the centroid-centred axis-aligned box with integer IoU",
          "[label][annotator]") {
  AnnotatorFixture fx(AnnotatorConfig::reference_preset());
  REQUIRE(fx.status == Status::ok);
  Frame f;
  cluster::Cluster c = cluster_with_box(otl::label::test::make_box(Vec3f(10, 0, 0), Vec3f(2, 2, 2), 0.5F));
  c.centroid = Vec3f(10, 0.5F, 0);  // the points are not centred in their box
  f.clusters.push_back(c);
  Box2 reference_rect;
  REQUIRE(project_reference_box(c.centroid, c.box.size, pinhole(), 0.1F, reference_rect));
  f.detections.push_back(detection(reference_rect, kCarClass, 0.9F));
  REQUIRE(f.run(fx.annotator) == Status::ok);
  CHECK(f.out[0].class_id == kCarClass);
  CHECK(f.out[0].image_box.x1 == reference_rect.x1);
  CHECK(f.out[0].iou == Approx(reference_integer_iou(reference_rect, reference_rect)));
  // The default (oriented box) sees a different rectangle for the same cluster.
  AnnotatorFixture oriented;
  REQUIRE(f.run(oriented.annotator) == Status::ok);
  CHECK(f.out[0].image_box.x1 != reference_rect.x1);
}

TEST_CASE("every annotator cap is hit, counted and reported", "[label][annotator]") {
  SECTION("clusters beyond max_clusters are left unknown") {
    AnnotatorConfig config;
    config.max_clusters = 2;
    AnnotatorFixture fx(config);
    Frame f;
    for (int i = 0; i < 3; ++i) f.clusters.push_back(cluster_with_box(cube(10, 0, 0, 2)));
    f.detections.push_back(detection(projected(f.clusters[0].box), kCarClass, 0.9F));
    f.detections.push_back(detection(projected(f.clusters[0].box), kCarClass, 0.8F));
    CHECK(f.run(fx.annotator) == Status::capacity_exceeded);
    CHECK(fx.annotator.stats().clusters_over_capacity == 1);
    CHECK(f.out[0].class_id == kCarClass);
    CHECK(f.out[1].class_id == kCarClass);
    CHECK(f.out[2].class_id == kUnknownClass);
    CHECK_FALSE(f.out[2].in_image);
  }
  SECTION("detections beyond max_detections are not looked at") {
    AnnotatorConfig config;
    config.max_detections = 2;
    AnnotatorFixture fx(config);
    Frame f;
    f.clusters.push_back(cluster_with_box(cube(10, 0, 0, 2)));
    f.detections.push_back(detection(projected(f.clusters[0].box), kCarClass, 0.3F));
    f.detections.push_back(detection(projected(f.clusters[0].box), kCarClass, 0.3F));
    f.detections.push_back(detection(projected(f.clusters[0].box), kCarClass, 0.9F));
    CHECK(f.run(fx.annotator) == Status::capacity_exceeded);
    CHECK(fx.annotator.stats().detections_over_capacity == 1);
    CHECK(f.out[0].class_id == kUnknownClass);
  }
  SECTION("candidate pairs beyond max_candidates are dropped before matching") {
    AnnotatorConfig config;
    config.max_candidates = 2;
    AnnotatorFixture fx(config);
    Frame f;
    f.clusters.push_back(cluster_with_box(cube(10, 0, 0, 2)));
    f.clusters.push_back(cluster_with_box(cube(10, 0, 0, 2)));
    f.detections.push_back(detection(projected(f.clusters[0].box), kCarClass, 0.9F));
    f.detections.push_back(detection(projected(f.clusters[0].box), kCarClass, 0.8F));
    CHECK(f.run(fx.annotator) == Status::capacity_exceeded);  // 4 pairs, 2 kept (cluster 0's)
    CHECK(fx.annotator.stats().candidates == 2);
    CHECK(fx.annotator.stats().candidates_dropped == 2);
    CHECK(f.out[0].class_id == kCarClass);
    CHECK(f.out[1].class_id == kUnknownClass);
  }
}

TEST_CASE("annotator bad input: NaN clusters and detections, malformed detections, short output",
          "[label][annotator]") {
  AnnotatorFixture fx;
  Frame f;
  f.clusters.push_back(cluster_with_box(cube(10, 0, 0, 2)));
  f.clusters.push_back(cluster_with_box(cube(10, 0, 0, 2)));
  f.clusters[0].box.center.x() = std::numeric_limits<float>::quiet_NaN();
  const Box2 good = projected(cube(10, 0, 0, 2));
  f.detections.push_back(detection(good, kCarClass, std::numeric_limits<float>::quiet_NaN()));
  f.detections.push_back(detection(rect(good.x1, good.y1, std::numeric_limits<float>::infinity(), good.y2),
                                   kCarClass, 0.9F));
  f.detections.push_back(detection(good, 3, 0.9F));                                // class out of range
  f.detections.push_back(detection(rect(good.x2, good.y1, good.x1, good.y2), kCarClass, 0.9F));  // x2 < x1
  f.detections.push_back(detection(rect(good.x1, good.y1, good.x1, good.y2), kCarClass, 0.9F));  // empty
  f.detections.push_back(detection(good, kCarClass, 0.9F));
  CHECK(f.run(fx.annotator) == Status::non_finite_input);
  CHECK(fx.annotator.stats().clusters_non_finite == 1);
  CHECK(fx.annotator.stats().detections_malformed == 5);
  CHECK(fx.annotator.stats().detections_non_finite == 2);
  CHECK(f.out[0].class_id == kUnknownClass);
  CHECK(f.out[0].visibility == BoxVisibility::non_finite);
  CHECK(f.out[1].class_id == kCarClass);
  CHECK(f.out[1].detection == 5);

  // Finite but malformed detections alone: counted, status ok.
  f.clusters[0].box.center.x() = 10.0F;
  f.detections.erase(f.detections.begin(), f.detections.begin() + 2);
  CHECK(f.run(fx.annotator) == Status::ok);
  CHECK(fx.annotator.stats().detections_malformed == 3);

  // Output shorter than the clusters: refused, nothing written.
  std::vector<Annotation> shorter(1);
  shorter[0].class_id = 42;
  CHECK(fx.annotator.annotate(Span<const cluster::Cluster>(f.clusters.data(), 2),
                              Span<const Detection2D>(f.detections.data(), f.detections.size()), pinhole(),
                              Span<Annotation>(shorter.data(), 1)) == Status::invalid_argument);
  CHECK(shorter[0].class_id == 42);
  // A camera that fails validate(): refused.
  CameraModel broken = pinhole();
  broken.projection(2, 2) = 0.0F;
  CHECK(f.run(fx.annotator, broken) == Status::invalid_argument);
}

TEST_CASE("annotate allocates nothing after init", "[label][annotator][alloc]") {
  OTL_SKIP_WITHOUT_ALLOC_COUNTING();
  AnnotatorFixture fx;
  Frame f;
  for (int i = 0; i < 20; ++i) {
    const auto x = static_cast<float>(i);
    f.clusters.push_back(cluster_with_box(cube(10.0F + 0.5F * x, 0.3F * x - 3.0F, 0, 2)));
  }
  for (std::size_t i = 0; i < 10; ++i) {
    f.detections.push_back(detection(projected(f.clusters[2 * i].box), static_cast<std::int32_t>(i % 3), 0.9F));
  }
  f.out.assign(f.clusters.size(), Annotation{});
  const Span<const cluster::Cluster> clusters(f.clusters.data(), f.clusters.size());
  const Span<const Detection2D> detections(f.detections.data(), f.detections.size());
  const Span<Annotation> out(f.out.data(), f.out.size());
  const CameraModel camera = pinhole();
  Status status = Status::ok;
  otl::test::AllocRegion region;
  for (int k = 0; k < 100; ++k) status = fx.annotator.annotate(clusters, detections, camera, out);
  const std::size_t allocations = region.allocations();
  CHECK(allocations == 0);
  CHECK(status == Status::ok);
  CHECK(fx.annotator.stats().matches >= 5);
}
