#include <catch2/catch.hpp>

#include "otl/kitti/detections.hpp"
#include "test_kitti_support.hpp"

using otl::kitti::DetectionClass;
using otl::kitti::DetectionFormat;
using otl::kitti::test::check_error;
using otl::kitti::test::ScratchDir;

namespace {

std::size_t count_of(const otl::kitti::DetectionsByFrame& detections, DetectionClass cls) {
  return otl::kitti::count_by_class(detections)[static_cast<std::size_t>(cls)];
}

std::size_t total(const otl::kitti::DetectionsByFrame& detections) {
  std::size_t n = 0;
  for (const auto& entry : detections) n += entry.second.size();
  return n;
}

}  // namespace

TEST_CASE("detections: PointRCNN files of tracking 0000", "[kitti][detections][data]") {
  OTL_KITTI_DATA_OR_SKIP(data);
  const std::string dir = data + "/detections/tracking/training/";
  const std::pair<const char*, DetectionClass> files[] = {
      {"pointrcnn_Car", DetectionClass::car}, {"pointrcnn_Pedestrian", DetectionClass::pedestrian},
      {"pointrcnn_Cyclist", DetectionClass::cyclist}};
  const std::size_t expected[] = {267, 121, 47};
  bool negative_score = false;
  for (std::size_t i = 0; i < 3; ++i) {
    auto detections = otl::kitti::read_detections(dir + files[i].first + "/0000.txt", DetectionFormat::pointrcnn);
    REQUIRE(detections.ok());
    CHECK(total(detections.value()) == expected[i]);
    CHECK(count_of(detections.value(), files[i].second) == expected[i]);
    CHECK(detections.value().begin()->first >= 100);
    CHECK(detections.value().rbegin()->first <= 129);
    for (const auto& entry : detections.value()) {
      for (const auto& d : entry.second) negative_score = negative_score || d.score < 0.0F;
    }
  }
  CHECK(negative_score);  // raw logits are kept, not clamped
}

TEST_CASE("detections: YOLOv8 files of tracking 0000 (COCO ids)", "[kitti][detections][data]") {
  OTL_KITTI_DATA_OR_SKIP(data);
  for (const char* detector : {"yolov8s_coco", "yolov8s_coco_filtered"}) {
    auto text = otl::kitti::read_detections(data + "/detections/tracking/training/" + detector + "/0000.txt",
                                            DetectionFormat::yolov8);
    REQUIRE(text.ok());
    CHECK(total(text.value()) == 163);
    CHECK(count_of(text.value(), DetectionClass::car) == 129);
    CHECK(count_of(text.value(), DetectionClass::pedestrian) == 34);
  }
}

TEST_CASE("detections: formats are guessed from the first line", "[kitti][detections]") {
  DetectionFormat format = DetectionFormat::kitti;
  CHECK(otl::kitti::guess_detection_format("100,-1,1,2,3,4,0.7,2\n", format));
  CHECK(format == DetectionFormat::yolov8);
  CHECK(otl::kitti::guess_detection_format("\r\n100,2,1,2,3,4,7.4,1,1,1,1,1,1,1,1\r\n", format));
  CHECK(format == DetectionFormat::pointrcnn);
  CHECK(otl::kitti::guess_detection_format("Car 0 0 0 1 2 3 4 1 1 1 1 1 1 0 0.9\n", format));
  CHECK(format == DetectionFormat::kitti);
  CHECK_FALSE(otl::kitti::guess_detection_format("", format));
  CHECK_FALSE(otl::kitti::guess_detection_format("1,2,3\n", format));
  CHECK(otl::kitti::parse_detection_format("pointrcnn", format));
  CHECK(format == DetectionFormat::pointrcnn);
  CHECK_FALSE(otl::kitti::parse_detection_format("rrc", format));
}

TEST_CASE("detections: KITTI results layouts map classes and skip DontCare", "[kitti][detections]") {
  const std::string object = "Car 0 0 0 10 20 30 40 1 1 1 1 1 1 0 0.9\r\n"
                             "Van 0 0 0 10 20 30 40 1 1 1 1 1 1 0 0.8  \n"
                             "Person_sitting 0 0 0 1 2 3 4 1 1 1 1 1 1 0 0.5\n"
                             "DontCare -1 -1 -10 1 2 3 4 -1 -1 -1 -1000 -1000 -1000 -10 0\n";
  auto per_frame = otl::kitti::parse_detections(object, "000007.txt", DetectionFormat::kitti, 7);
  REQUIRE(per_frame.ok());
  REQUIRE(per_frame.value().size() == 1);
  const auto& frame = per_frame.value().at(7);
  REQUIRE(frame.size() == 3);
  CHECK(frame[0].cls == DetectionClass::car);
  CHECK(frame[0].box.y2 == 40.0F);
  CHECK(frame[0].score == 0.9F);
  CHECK(frame[1].cls == DetectionClass::other);
  CHECK(frame[2].cls == DetectionClass::pedestrian);
  auto tracking = otl::kitti::parse_detections("3 1 Cyclist 0 0 0 1 2 3 4 1 1 1 1 1 1 0 2.5\n", "t.txt",
                                               DetectionFormat::kitti);
  REQUIRE(tracking.ok());
  CHECK(tracking.value().at(3).front().cls == DetectionClass::cyclist);
}

TEST_CASE("detections: COCO ids and PointRCNN classes", "[kitti][detections]") {
  auto yolo = otl::kitti::parse_detections("5,-1,1,2,3,4,0.7,0\n5,-1,1,2,3,4,0.7,1\n6,-1,1,2,3,4,0.7,7\n", "y.txt",
                                           DetectionFormat::yolov8);
  REQUIRE(yolo.ok());
  CHECK(yolo.value().at(5)[0].cls == DetectionClass::pedestrian);
  CHECK(yolo.value().at(5)[1].cls == DetectionClass::cyclist);
  CHECK(yolo.value().at(6)[0].cls == DetectionClass::other);
  auto rcnn = otl::kitti::parse_detections("1, 3, 1, 2, 3, 4, -0.5, 1,1,1,1,1,1,1,1  \r\n", "p.txt",
                                           DetectionFormat::pointrcnn);
  REQUIRE(rcnn.ok());
  CHECK(rcnn.value().at(1)[0].cls == DetectionClass::cyclist);
  CHECK(rcnn.value().at(1)[0].score == -0.5F);
}

TEST_CASE("detections: malformed files name the file and the line", "[kitti][detections]") {
  struct Malformed {
    const char* text;
    DetectionFormat format;
    std::size_t line;
    const char* what;
  };
  const char* good = "100,2,1,2,3,4,7.4,1,1,1,1,1,1,1,1\n";
  const Malformed cases[] = {
      {"100,7,1,2,3,4,7.4,1,1,1,1,1,1,1,1\n", DetectionFormat::pointrcnn, 2, "unknown PointRCNN class 7"},
      {"\r\n100,2,1,2\n", DetectionFormat::pointrcnn, 3, "4 fields, expected 15"},
      {"100,-1,1,two,3,4,0.7,2\n", DetectionFormat::yolov8, 2, "column 4 (bbox): 'two' is not a finite number"},
      {"100,-1,1,2,3,4,0.7,-2\n", DetectionFormat::yolov8, 2, "unknown COCO class -2"},
      {"Car 0 0 0 10 20 30 40 1 1 1 1 1 1 0\n", DetectionFormat::kitti, 2, "missing score column"},
  };
  ScratchDir dir;
  for (const Malformed& bad : cases) {
    // The first line is valid in its format, so the error must be on the line given.
    const std::string first = bad.format == DetectionFormat::kitti      ? "Car 0 0 0 1 2 3 4 1 1 1 1 1 1 0 0.5\n"
                              : bad.format == DetectionFormat::yolov8 ? "100,-1,1,2,3,4,0.7,2\n"
                                                                      : good;
    const std::string path = dir.write("bad.txt", first + bad.text);
    auto d = otl::kitti::read_detections(path, bad.format);
    REQUIRE_FALSE(d.ok());
    check_error(d.error(), path, bad.line, bad.what);
  }
  auto empty = otl::kitti::read_detections(dir.write("e.txt", ""), DetectionFormat::yolov8);
  REQUIRE(empty.ok());
  CHECK(empty.value().empty());
}
