#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "otl/kitti/labels.hpp"
#include "otl/kitti/velodyne.hpp"
#include "test_kitti_support.hpp"

using otl::kitti::Label;
using otl::kitti::ObjectType;
using otl::kitti::test::check_error;
using otl::kitti::test::ScratchDir;

namespace {

std::map<ObjectType, int> count_types(const std::vector<Label>& labels) {
  std::map<ObjectType, int> counts;
  for (const Label& label : labels) ++counts[label.type];
  return counts;
}

std::size_t points_in(const otl::Box3& box, const std::vector<otl::PointXYZI>& points) {
  return static_cast<std::size_t>(std::count_if(points.begin(), points.end(), [&box](const otl::PointXYZI& p) {
    return otl::kitti::box_contains(box, otl::Vec3f(p.x, p.y, p.z));
  }));
}

/// Nominal KITTI axes: camera x = -velo y, camera y = -velo z, camera z = velo x.
otl::kitti::Calibration nominal_calibration() {
  otl::kitti::Calibration c;
  c.velo_to_cam << 0, -1, 0, 0, 0, 0, -1, 0, 1, 0, 0, 0, 0, 0, 0, 1;
  return c;
}

const char* kObjectLine = "Car 0.00 0 1.85 387.63 181.54 423.81 203.12 1.67 1.87 3.69 -16.53 2.39 58.49 1.57";

}  // namespace

TEST_CASE("labels: object frames of the real data", "[kitti][labels][data]") {
  OTL_KITTI_DATA_OR_SKIP(data);
  const std::string dir = data + "/object/training/label_2/";
  auto frame0 = otl::kitti::read_object_labels(dir + "000000.txt");
  REQUIRE(frame0.ok());
  REQUIRE(frame0.value().size() == 1);
  CHECK(frame0.value()[0].type == ObjectType::pedestrian);
  auto frame1 = otl::kitti::read_object_labels(dir + "000001.txt");
  REQUIRE(frame1.ok());
  auto types1 = count_types(frame1.value());
  CHECK(types1[ObjectType::truck] == 1);
  CHECK(types1[ObjectType::car] == 1);
  CHECK(types1[ObjectType::cyclist] == 1);
  CHECK(types1[ObjectType::dont_care] >= 1);
  auto frame2 = otl::kitti::read_object_labels(dir + "000002.txt");
  REQUIRE(frame2.ok());
  auto types2 = count_types(frame2.value());
  CHECK(types2[ObjectType::misc] == 1);
  CHECK(types2[ObjectType::car] >= 1);
  auto frame134 = otl::kitti::read_object_labels(dir + "000134.txt");
  REQUIRE(frame134.ok());
  const auto dont_care = std::count_if(frame134.value().begin(), frame134.value().end(),
                                       [](const Label& l) { return l.dont_care(); });
  CHECK(frame134.value().size() == 17);
  CHECK(dont_care == 2);
}

TEST_CASE("labels: tracking 0000 labels every shipped sweep, 11 track ids", "[kitti][labels][data]") {
  OTL_KITTI_DATA_OR_SKIP(data);
  auto labels = otl::kitti::read_tracking_labels(data + "/tracking/training/label_02/0000.txt");
  REQUIRE(labels.ok());
  std::set<int> frames;
  std::set<int> track_ids;
  std::set<ObjectType> types;
  for (const Label& label : labels.value()) {
    frames.insert(label.frame);
    if (label.dont_care()) {
      CHECK(label.track_id == -1);
    } else {
      track_ids.insert(label.track_id);
      types.insert(label.type);
    }
  }
  // The data README: labels trimmed to the shipped sweeps (frames 20..129 today).
  CHECK(frames == otl::kitti::test::velodyne_frames(data + "/tracking/training/velodyne/0000"));
  CHECK(track_ids.size() == 11);
  CHECK(types == std::set<ObjectType>{ObjectType::car, ObjectType::van, ObjectType::cyclist});
}

TEST_CASE("labels: every tracking 0000 box converted to the velodyne frame contains points", "[kitti][labels][data]") {
  OTL_KITTI_DATA_OR_SKIP(data);
  const std::string root = data + "/tracking/training/";
  auto labels = otl::kitti::read_tracking_labels(root + "label_02/0000.txt");
  auto calib = otl::kitti::read_calibration(root + "calib/0000.txt");
  REQUIRE(labels.ok());
  REQUIRE(calib.ok());
  std::map<int, otl::kitti::PointCloud> clouds;
  std::vector<std::size_t> counts;
  std::vector<std::size_t> readme_window;
  for (const Label& label : labels.value()) {
    if (label.dont_care()) continue;
    if (clouds.count(label.frame) == 0) {
      char name[32];
      std::snprintf(name, sizeof(name), "velodyne/0000/%06d.bin", label.frame);
      auto cloud = otl::kitti::read_velodyne(root + name);
      REQUIRE(cloud.ok());
      clouds[label.frame] = cloud.take();
    }
    const otl::Box3 box = otl::kitti::label_box_velodyne(label, calib.value());
    const std::size_t inside = points_in(box, clouds[label.frame].points);
    INFO("frame " << label.frame << " track " << label.track_id);
    CHECK(inside > 0);
    counts.push_back(inside);
    if (label.frame >= 100) readme_window.push_back(inside);
  }
  const auto boxes = std::count_if(labels.value().begin(), labels.value().end(),
                                   [](const Label& l) { return !l.dont_care(); });
  REQUIRE(counts.size() == static_cast<std::size_t>(boxes));
  // The data README measured a median of ~206 points per box over frames 100..129 (the
  // boxes of the earlier frames are nearer: ~384 over 20..129).
  REQUIRE(!readme_window.empty());
  std::sort(readme_window.begin(), readme_window.end());
  CHECK(readme_window[readme_window.size() / 2] > 150);
  CHECK(readme_window[readme_window.size() / 2] < 260);
}

TEST_CASE("labels: object boxes contain points (000000 pedestrian ~376)", "[kitti][labels][data]") {
  OTL_KITTI_DATA_OR_SKIP(data);
  const std::string root = data + "/object/training/";
  for (const char* id : {"000000", "000001", "000002", "000134"}) {
    auto labels = otl::kitti::read_object_labels(root + "label_2/" + id + ".txt");
    auto calib = otl::kitti::read_calibration(root + "calib/" + id + ".txt");
    auto cloud = otl::kitti::read_velodyne(root + (std::string(id) == "000134" ? "velodyne_reduced/" : "velodyne/") + id + ".bin");
    REQUIRE(labels.ok());
    REQUIRE(calib.ok());
    REQUIRE(cloud.ok());
    for (const Label& label : labels.value()) {
      if (label.dont_care()) continue;
      const std::size_t inside = points_in(otl::kitti::label_box_velodyne(label, calib.value()), cloud.value().points);
      INFO("frame " << id << " line " << label.line);
      CHECK(inside > 0);
      if (std::string(id) == "000000") CHECK(std::abs(static_cast<double>(inside) - 376.0) < 376.0 * 0.05);
    }
  }
}

TEST_CASE("labels: box conversion formula and its inverse", "[kitti][labels]") {
  const otl::kitti::Calibration nominal = nominal_calibration();
  Label label;
  label.dimensions = Eigen::Vector3d(1.5, 1.8, 4.0);  // h, w, l
  label.location = Eigen::Vector3d(2.0, 1.7, 10.0);   // bottom centre, camera
  label.rotation_y = 0.3;
  const otl::Box3 box = otl::kitti::label_box_velodyne(label, nominal);
  CHECK(box.center.isApprox(otl::Vec3f(10.0F, -2.0F, -0.95F), 1e-5F));  // z = -(1.7 - 1.5 / 2)
  CHECK(box.size.isApprox(otl::Vec3f(4.0F, 1.8F, 1.5F)));
  CHECK(box.yaw_rad == Approx(-0.3 - 3.14159265358979323846 / 2.0).margin(1e-6));
  Label back;
  otl::kitti::set_label_box_from_velodyne(box, nominal, back);
  CHECK(back.location.isApprox(label.location, 1e-5));
  CHECK(back.dimensions.isApprox(label.dimensions, 1e-6));
  CHECK(back.rotation_y == Approx(0.3).margin(1e-6));
  CHECK(otl::kitti::box_contains(box, otl::Vec3f(10.0F, -2.0F, -0.95F)));
  CHECK_FALSE(otl::kitti::box_contains(box, otl::Vec3f(10.0F, -2.0F, 0.0F)));
}

TEST_CASE("labels: object layout with score, tracking layout, CRLF and trailing spaces", "[kitti][labels]") {
  auto object = otl::kitti::parse_object_labels(std::string(kObjectLine) + " 0.93  \r\n\r\nDontCare -1 -1 -10 1 2 3 4 -1 -1 -1 -1000 -1000 -1000 -10\r\n", "l.txt");
  REQUIRE(object.ok());
  REQUIRE(object.value().size() == 2);
  CHECK(object.value()[0].has_score);
  CHECK(object.value()[0].score == 0.93F);
  CHECK(object.value()[0].box2.x2 == 423.81F);
  CHECK(object.value()[0].location.z() == 58.49);
  CHECK(object.value()[1].dont_care());
  CHECK(object.value()[1].line == 3);
  auto tracking = otl::kitti::parse_tracking_labels(std::string("7 3 ") + kObjectLine + "\n", "t.txt");
  REQUIRE(tracking.ok());
  CHECK(tracking.value()[0].frame == 7);
  CHECK(tracking.value()[0].track_id == 3);
  CHECK_FALSE(tracking.value()[0].has_score);
  auto empty = otl::kitti::parse_object_labels("", "empty.txt");
  REQUIRE(empty.ok());
  CHECK(empty.value().empty());
}

TEST_CASE("labels: malformed files name the file and the line", "[kitti][labels]") {
  ScratchDir dir;
  const std::string good = std::string(kObjectLine) + "\n";
  SECTION("unknown class name") {
    const std::string path = dir.write("bus.txt", good + "Bus 0.00 0 1.85 387.63 181.54 423.81 203.12 1.67 1.87 3.69 -16.53 2.39 58.49 1.57\n");
    auto labels = otl::kitti::read_object_labels(path);
    REQUIRE_FALSE(labels.ok());
    check_error(labels.error(), path, 2, "unknown object type 'Bus'");
  }
  SECTION("wrong column count") {
    const std::string path = dir.write("short.txt", good + "\n" + "Car 0.00 0 1.85 387.63 181.54\n");
    auto labels = otl::kitti::read_object_labels(path);
    REQUIRE_FALSE(labels.ok());
    check_error(labels.error(), path, 3, "6 columns, expected 15 or 16");
  }
  SECTION("non-numeric token") {
    const std::string path = dir.write("nan.txt", "Car 0.00 0 1.85 387.63 181.54 423.81 203.12 1.67 1.87 3.69 x 2.39 58.49 1.57\n");
    auto labels = otl::kitti::read_object_labels(path);
    REQUIRE_FALSE(labels.ok());
    check_error(labels.error(), path, 1, "column 12 (location): 'x' is not a finite number");
  }
  SECTION("tracking: non-integer frame and negative frame") {
    const std::string path = dir.write("frame.txt", "1.5 0 " + good);
    auto labels = otl::kitti::read_tracking_labels(path);
    REQUIRE_FALSE(labels.ok());
    check_error(labels.error(), path, 1, "column 1 (frame): '1.5' is not a finite number");
    const std::string negative = dir.write("negative.txt", "\r\n-3 0 " + good);
    labels = otl::kitti::read_tracking_labels(negative);
    REQUIRE_FALSE(labels.ok());
    check_error(labels.error(), negative, 2, "negative frame -3");
  }
  SECTION("a very long line is reported, shortened") {
    const std::string path = dir.write("long.txt", std::string(100000, 'A') + " 0 0 0 0 0 0 0 0 0 0 0 0 0 0\n");
    auto labels = otl::kitti::read_object_labels(path);
    REQUIRE_FALSE(labels.ok());
    check_error(labels.error(), path, 1, "unknown object type 'AAAA");
    CHECK(labels.error().message.size() < 200);
  }
}
