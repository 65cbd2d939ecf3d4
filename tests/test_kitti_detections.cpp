#include <catch2/catch.hpp>

#include <fstream>
#include <iterator>
#include <set>
#include <string>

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

/// Non-empty lines of a file: one detection each in the comma formats.
std::size_t line_count(const std::string& path) {
  std::ifstream file(path);
  std::size_t n = 0;
  for (std::string line; std::getline(file, line);) n += line.empty() ? 0U : 1U;
  return n;
}

/// Every frame of detections is a shipped sweep of tracking 0000.
void check_frames_shipped(const std::string& data, const otl::kitti::DetectionsByFrame& detections) {
  const std::set<int> shipped = otl::kitti::test::velodyne_frames(data + "/tracking/training/velodyne/0000");
  for (const auto& entry : detections) {
    INFO("frame " << entry.first);
    CHECK(shipped.count(entry.first) == 1);
  }
}

}  // namespace

TEST_CASE("detections: PointRCNN files of tracking 0000", "[kitti][detections][data]") {
  OTL_KITTI_DATA_OR_SKIP(data);
  const std::string dir = data + "/detections/tracking/training/";
  const std::pair<const char*, DetectionClass> files[] = {
      {"pointrcnn_Car", DetectionClass::car}, {"pointrcnn_Pedestrian", DetectionClass::pedestrian},
      {"pointrcnn_Cyclist", DetectionClass::cyclist}};
  bool negative_score = false;
  for (std::size_t i = 0; i < 3; ++i) {
    const std::string path = dir + files[i].first + "/0000.txt";
    auto detections = otl::kitti::read_detections(path, DetectionFormat::pointrcnn);
    REQUIRE(detections.ok());
    const std::size_t expected = line_count(path);
    CHECK(expected > 0);
    CHECK(total(detections.value()) == expected);
    CHECK(count_of(detections.value(), files[i].second) == expected);
    check_frames_shipped(data, detections.value());
    for (const auto& entry : detections.value()) {
      for (const auto& d : entry.second) negative_score = negative_score || d.score < 0.0F;
    }
  }
  CHECK(negative_score);  // raw logits are kept, not clamped
}

TEST_CASE("detections: KITTI-trained 2d camera detectors (RRC, YOLOX) of tracking 0000", "[kitti][detections][data]") {
  OTL_KITTI_DATA_OR_SKIP(data);
  const std::string dir = data + "/detections/tracking/training/";
  for (const char* detector : {"rrc_Car", "rrc_Pedestrian", "yolox_Car", "yolox_Pedestrian"}) {
    INFO(detector);
    const std::string path = dir + detector + "/0000.txt";
    DetectionFormat format = DetectionFormat::kitti;
    std::ifstream file(path);
    const std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
    REQUIRE(otl::kitti::guess_detection_format(text, format));
    CHECK(format == DetectionFormat::one_class_2d);
    DetectionClass cls = DetectionClass::other;
    REQUIRE(otl::kitti::class_of_detector_name(detector, cls));
    auto detections = otl::kitti::read_detections(path, format, 0, cls);
    REQUIRE(detections.ok());
    CHECK(total(detections.value()) == line_count(path));
    CHECK(count_of(detections.value(), cls) == line_count(path));
    check_frames_shipped(data, detections.value());
    for (const auto& entry : detections.value()) {
      for (const auto& d : entry.second) {
        CHECK(d.score >= 0.0F);  // probabilities, unlike PointRCNN's logits
        CHECK(d.score <= 1.0F);
        CHECK(d.box.x1 < d.box.x2);
      }
    }
  }
}

TEST_CASE("detections: the 2d one-class format, its class from the caller", "[kitti][detections]") {
  auto parsed = otl::kitti::parse_detections("7,10.5,20,30,40.25,0.9\r\n\n8, 1, 2, 3, 4, 0.4  \n", "rrc.txt",
                                             DetectionFormat::one_class_2d, 0, DetectionClass::pedestrian);
  REQUIRE(parsed.ok());
  REQUIRE(parsed.value().size() == 2);
  const auto& d = parsed.value().at(7).front();
  CHECK(d.cls == DetectionClass::pedestrian);
  CHECK(d.box.x1 == 10.5F);
  CHECK(d.box.y2 == 40.25F);
  CHECK(d.score == 0.9F);
  CHECK(parsed.value().at(8).front().score == 0.4F);
  // Without a class the file cannot be read: it does not name one.
  auto no_class = otl::kitti::parse_detections("7,1,2,3,4,0.9\n", "rrc.txt", DetectionFormat::one_class_2d);
  REQUIRE_FALSE(no_class.ok());
  check_error(no_class.error(), "rrc.txt", 0, "CLASS=FILE");
  // A wrong field count names the line and every comma format's count.
  auto wrong = otl::kitti::parse_detections("7,1,2,3,4,0.9\n7,1,2,3,4,0.9,2\n", "rrc.txt",
                                            DetectionFormat::one_class_2d, 0, DetectionClass::car);
  REQUIRE_FALSE(wrong.ok());
  check_error(wrong.error(), "rrc.txt", 2, "7 fields, expected 6 (2d)");
  CHECK(wrong.error().message.find("8 (yolov8") != std::string::npos);
  CHECK(wrong.error().message.find("15 (pointrcnn") != std::string::npos);
  DetectionFormat format = DetectionFormat::kitti;
  CHECK(otl::kitti::guess_detection_format("20,286.4,174.7,409.6,269.9,0.65\n", format));
  CHECK(format == DetectionFormat::one_class_2d);
  CHECK(otl::kitti::parse_detection_format("2d", format));
  CHECK(format == DetectionFormat::one_class_2d);
  CHECK(otl::kitti::parse_detection_format("yolo", format));
  CHECK(format == DetectionFormat::yolov8);
}

TEST_CASE("detections: detector folder names give class and family", "[kitti][detections]") {
  DetectionClass cls = DetectionClass::other;
  CHECK(otl::kitti::class_of_detector_name("rrc_Car", cls));
  CHECK(cls == DetectionClass::car);
  CHECK(otl::kitti::class_of_detector_name("yolox_Pedestrian", cls));
  CHECK(cls == DetectionClass::pedestrian);
  CHECK(otl::kitti::class_of_detector_name("pointrcnn_cyclist", cls));
  CHECK(cls == DetectionClass::cyclist);
  CHECK_FALSE(otl::kitti::class_of_detector_name("yolov8s_coco_filtered", cls));
  CHECK_FALSE(otl::kitti::class_of_detector_name("kitti_2d", cls));
  CHECK(otl::kitti::detector_family("rrc_Car") == "rrc");
  CHECK(otl::kitti::detector_family("pointrcnn_Cyclist") == "pointrcnn");
  CHECK(otl::kitti::detector_family("yolov8s_coco_filtered") == "yolov8s_coco_filtered");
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
