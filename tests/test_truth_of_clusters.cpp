// otl::replay::truth_of_clusters: which clusters have ground truth (KITTI labels cover the
// camera's view minus DontCare regions; fragments of a labelled object are not background).

#include <catch2/catch.hpp>

#include <memory>
#include <vector>

#include "otl/kitti/labels.hpp"
#include "otl/kitti/sequence.hpp"
#include "otl/replay/evaluation.hpp"

namespace {

/// KITTI axes (camera z = velodyne x), f = 700 px, principal point (621, 187.5).
std::shared_ptr<otl::kitti::Calibration> pinhole() {
  auto c = std::make_shared<otl::kitti::Calibration>();
  c->projection[2] << 700, 0, 621, 0, 0, 700, 187.5, 0, 0, 0, 1, 0;
  c->has_projection[2] = true;
  c->velo_to_cam << 0, -1, 0, 0, 0, 0, -1, 0, 1, 0, 0, 0, 0, 0, 0, 1;
  return c;
}

otl::Box3 box_at(float x, float y) {
  otl::Box3 b;
  b.center = otl::Vec3f(x, y, -0.9F);
  b.size = otl::Vec3f(4.0F, 1.8F, 1.5F);
  return b;
}

/// n points spread through the box's inner half (all inside it).
void fill(const otl::Box3& b, int n, std::vector<otl::PointXYZI>& points, std::vector<std::uint32_t>& members) {
  for (int i = 0; i < n; ++i) {
    const float u = static_cast<float>(i % 10) / 10.0F - 0.45F, v = static_cast<float>(i / 10 % 10) / 10.0F - 0.45F;
    members.push_back(static_cast<std::uint32_t>(points.size()));
    points.push_back({b.center.x() + u * 0.5F * b.size.x(), b.center.y() + v * 0.5F * b.size.y(), b.center.z(), 0.3F});
  }
}

}  // namespace

TEST_CASE("truth of clusters: matched, fragment, behind the camera, background, DontCare", "[replay][truth]") {
  otl::kitti::Frame frame;
  frame.calibration = pinhole();
  frame.has_labels = true;
  for (const otl::Box3& b : {box_at(10.0F, 0.0F), box_at(15.0F, 4.0F)}) {
    otl::kitti::Label car;
    car.type = otl::kitti::ObjectType::car;
    otl::kitti::set_label_box_from_velodyne(b, *frame.calibration, car);
    frame.labels.push_back(car);
  }
  std::vector<otl::PointXYZI> points;
  std::vector<std::vector<std::uint32_t>> clusters(6);
  fill(box_at(10.0F, 0.0F), 100, points, clusters[0]);  // the whole first car
  std::vector<std::uint32_t> second;
  fill(box_at(15.0F, 4.0F), 100, points, second);
  clusters[1].assign(second.begin(), second.begin() + 40);  // 40 % of the second car: a fragment
  clusters[2].assign(second.begin() + 40, second.end());    // 60 %: the second car
  fill(box_at(-10.0F, 0.0F), 30, points, clusters[3]);      // behind the camera
  fill(box_at(25.0F, -3.0F), 30, points, clusters[4]);      // in view, no box: background
  fill(box_at(25.0F, 6.0F), 30, points, clusters[5]);       // in view, inside a DontCare region
  otl::kitti::Label dont_care;
  dont_care.type = otl::kitti::ObjectType::dont_care;
  const otl::Projection projection = frame.calibration->velo_to_image();
  otl::Vec2f px;
  REQUIRE(projection.project(box_at(25.0F, 6.0F).center, px));
  dont_care.box2 = otl::Box2{px.x() - 80.0F, px.y() - 60.0F, px.x() + 80.0F, px.y() + 60.0F};
  frame.labels.push_back(dont_care);

  std::vector<std::uint32_t> offsets{0}, indices;
  for (const auto& c : clusters) {
    indices.insert(indices.end(), c.begin(), c.end());
    offsets.push_back(static_cast<std::uint32_t>(indices.size()));
  }
  const auto truths = otl::replay::truth_of_clusters(otl::PointView(points.data(), points.size()), offsets, indices,
                                                     frame);
  REQUIRE(truths.size() == 6);
  std::uint32_t cls = 0;
  CHECK(otl::replay::truth_class(truths[0], cls));
  CHECK(cls == 0U);
  CHECK_FALSE(otl::replay::truth_class(truths[1], cls));  // fragment: ignored
  CHECK(otl::replay::truth_class(truths[2], cls));
  CHECK(cls == 0U);
  CHECK_FALSE(otl::replay::truth_class(truths[3], cls));  // no ground truth behind the camera
  CHECK(otl::replay::truth_class(truths[4], cls));
  CHECK(cls == otl::report::kUnlabelled);                 // background
  CHECK_FALSE(otl::replay::truth_class(truths[5], cls));  // DontCare

  frame.has_labels = false;
  CHECK(otl::replay::truth_of_clusters(otl::PointView(points.data(), points.size()), offsets, indices, frame).empty());
}
