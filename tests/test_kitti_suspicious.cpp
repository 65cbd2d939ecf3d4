// kitti::suspicious_* (issue 17 item 3): the warnings every `otl` command that reads input
// shares.  Each kind of suspicious input is built by hand on a sequence that gives no
// warning, and the warning that names it is checked; the real data gives none.
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "otl/kitti/sequence.hpp"
#include "otl/kitti/suspicious.hpp"
#include "test_kitti_support.hpp"

using namespace otl::kitti;

namespace {

Calibration good_calibration() {
  Calibration c;
  c.projection[2] << 721.5, 0, 609.6, 44.9, 0, 721.5, 172.9, 0.2, 0, 0, 1, 0.003;
  return c;
}

/// Three frames at 10 Hz with one sound label each, no oxts, no cloud files on disk.
Sequence clean_sequence(const Calibration& calibration = good_calibration()) {
  Sequence seq;
  seq.path = "drive";
  const auto shared = std::make_shared<const Calibration>(calibration);
  for (int i = 0; i < 3; ++i) {
    Frame f;
    f.index = i;
    f.timestamp_s = 0.1 * i;
    f.cloud_path = "drive/absent.bin";
    f.calibration = shared;
    Label l;
    l.type = ObjectType::car;
    l.dimensions = Eigen::Vector3d(1.5, 1.7, 4.0);
    f.labels.push_back(l);
    Detection d;
    d.frame = i;
    d.box = otl::Box2{100.0F, 150.0F, 200.0F, 250.0F};
    f.detections.push_back(d);
    seq.frames.push_back(f);
  }
  return seq;
}

bool has(const std::vector<std::string>& warnings, const std::string& part) {
  for (const std::string& w : warnings) {
    if (w.find(part) != std::string::npos) return true;
  }
  return false;
}

}  // namespace

TEST_CASE("suspicious: a sound sequence gives no warning", "[kitti][suspicious]") {
  CHECK(suspicious_sequence(clean_sequence()).empty());
}

TEST_CASE("suspicious: label boxes of size <= 0 or > 30 m", "[kitti][suspicious]") {
  for (const Eigen::Vector3d& size : {Eigen::Vector3d(-1.5, 1.7, 4.0), Eigen::Vector3d(0.0, 1.7, 4.0),
                                     Eigen::Vector3d(1.5, 1.7, 31.0), Eigen::Vector3d(1.5, 1e30, 4.0)}) {
    Sequence seq = clean_sequence();
    seq.frames[1].labels[0].dimensions = size;
    const auto w = suspicious_sequence(seq);
    REQUIRE(w.size() == 1);
    CHECK(w[0] == "drive: 1 labelled boxes have a size <= 0 or > 30 m (they match no cluster)");
  }
  Sequence seq = clean_sequence();
  seq.frames[1].labels[0].type = ObjectType::dont_care;  // DontCare boxes are -1 sized by design
  seq.frames[1].labels[0].dimensions = Eigen::Vector3d(-1, -1, -1);
  CHECK(suspicious_sequence(seq).empty());
}

TEST_CASE("suspicious: detection boxes inverted or absurd", "[kitti][suspicious]") {
  for (const otl::Box2& box : {otl::Box2{300.0F, 150.0F, 200.0F, 250.0F}, otl::Box2{100.0F, 250.0F, 200.0F, 150.0F},
                              otl::Box2{-1e30F, 150.0F, 200.0F, 250.0F}, otl::Box2{100.0F, 150.0F, 2e5F, 250.0F}}) {
    Sequence seq = clean_sequence();
    seq.frames[2].detections[0].box = box;
    CHECK(has(suspicious_sequence(seq), "drive: 1 detections have x1 > x2, y1 > y2 or a corner beyond 1e5 px"));
    DetectionsByFrame file;
    file[2].push_back(seq.frames[2].detections[0]);
    const auto alone = suspicious_detections(file, "det.txt", {0, 1, 2});
    REQUIRE(alone.size() == 1);
    CHECK(alone[0].rfind("det.txt: 1 detections have x1 > x2", 0) == 0);
  }
}

namespace {
Detection car_detection(int frame) {
  Detection d;
  d.frame = frame;
  d.cls = DetectionClass::car;
  d.box = otl::Box2{1, 2, 3, 4};
  d.score = 0.9F;
  return d;
}
}  // namespace

TEST_CASE("suspicious: detections or labels of frames that do not exist", "[kitti][suspicious]") {
  DetectionsByFrame file;
  file[0].push_back(car_detection(0));
  file[77].push_back(car_detection(77));
  file[77].push_back(car_detection(77));
  const auto w = suspicious_detections(file, "det.txt", {0, 1, 2});
  REQUIRE(w.size() == 1);
  CHECK(w[0].rfind("det.txt: 2 detections for frames the sequence does not hold", 0) == 0);
  CHECK(suspicious_detections(file, "det.txt", {}).empty());  // no frames known: not checked

  Sequence seq = clean_sequence();
  seq.labels_without_frame = 4;
  CHECK(has(suspicious_sequence(seq), "drive: 4 ground-truth labels for frames that have no cloud file"));
}

TEST_CASE("suspicious: degenerate calibration (all-zero P2 or Tr_velo_cam)", "[kitti][suspicious]") {
  Calibration zero_p2 = good_calibration();
  zero_p2.projection[2].setZero();
  CHECK(has(suspicious_sequence(clean_sequence(zero_p2)), "degenerate calibration (P2 determinant 0"));
  Calibration zero_tr = good_calibration();
  zero_tr.velo_to_cam.setZero();
  CHECK(has(suspicious_sequence(clean_sequence(zero_tr)), "Tr_velo_cam rotation determinant 0"));
}

TEST_CASE("suspicious: frame times that go back or stand", "[kitti][suspicious]") {
  Sequence seq = clean_sequence();
  seq.frames[2].timestamp_s = 0.05;
  CHECK(has(suspicious_sequence(seq), "drive: frame 2 is at 0.050000 s, not after frame 1 (0.100000 s)"));
  seq.frames[2].timestamp_s = 0.1;
  CHECK(has(suspicious_sequence(seq), "time goes back or stands"));
}

TEST_CASE("suspicious: an oxts file shorter than the frames", "[kitti][suspicious]") {
  Sequence seq = clean_sequence();
  seq.oxts.resize(2);  // frames 0..2, records 0..1
  CHECK(frame_poses(seq).empty());
  CHECK(has(suspicious_sequence(seq), "drive: the oxts file has 2 records but the frames go to 2: ego motion is off"));
}

TEST_CASE("suspicious: empty and non-finite clouds", "[kitti][suspicious]") {
  PointCloud cloud;
  auto w = suspicious_cloud(cloud, "f.bin");
  REQUIRE(w.size() == 1);
  CHECK(w[0] == "f.bin: the cloud is empty (0 points)");
  cloud.points.resize(10);
  cloud.non_finite = 3;
  w = suspicious_cloud(cloud, "f.bin");
  REQUIRE(w.size() == 1);
  CHECK(w[0] == "f.bin: 3 of 10 points have a NaN or infinite field (not clustered)");
}

TEST_CASE("suspicious: the real tracking sequences and raw drive give no warning", "[kitti][suspicious][real]") {
  OTL_KITTI_DATA_OR_SKIP(data);
  const std::string training = data + "/tracking/training";
  for (const auto& entry : std::filesystem::directory_iterator(training + "/velodyne")) {
    const std::string name = entry.path().filename().string();
    const auto seq = open_tracking_sequence(training, name);
    REQUIRE(seq.ok());
    INFO(name);
    CHECK(suspicious_sequence(seq.value()).empty());
  }
  for (const auto& date : std::filesystem::directory_iterator(data + "/raw")) {
    for (const auto& drive : std::filesystem::directory_iterator(date.path())) {
      if (!drive.is_directory()) continue;
      const auto seq = open_raw_drive(drive.path().string());
      REQUIRE(seq.ok());
      INFO(drive.path().string());
      CHECK(suspicious_sequence(seq.value()).empty());
    }
  }
}

TEST_CASE("suspicious: report_suspicious fails only when strict and warned", "[kitti][suspicious]") {
  CHECK(report_suspicious("test", {}, true));
  CHECK(report_suspicious("test", {"x: something"}, false));
  CHECK_FALSE(report_suspicious("test", {"x: something"}, true));
}

TEST_CASE("suspicious: tracking labels repeating a frame and track id name the file and both lines", "[kitti][suspicious]") {
  Sequence seq = clean_sequence();
  for (Frame& f : seq.frames) {
    f.labels_path = "drive/label_02/0000.txt";
    f.labels[0].frame = f.index;
    f.labels[0].track_id = 5;  // one track through the frames: sound
    f.labels[0].line = static_cast<std::size_t>(f.index + 1);
  }
  CHECK(suspicious_sequence(seq).empty());
  Label twice = seq.frames[1].labels[0];
  twice.line = 9;
  seq.frames[1].labels.push_back(twice);
  Label dont_care = twice;  // DontCare regions carry no track: never a repeat
  dont_care.type = ObjectType::dont_care;
  dont_care.track_id = -1;
  seq.frames[1].labels.push_back(dont_care);
  seq.frames[1].labels.push_back(dont_care);
  const auto w = suspicious_sequence(seq);
  REQUIRE(w.size() == 1);
  CHECK(w[0] == "drive/label_02/0000.txt:9: frame 1 track id 5 is also on line 2 (1 labels repeat a (frame, track id): "
                "one object labelled twice, or two files joined)");
}

TEST_CASE("suspicious: label 2D boxes inverted or absurd or NaN name the file and the first line", "[kitti][suspicious]") {
  for (const otl::Box2& box : {otl::Box2{300.0F, 150.0F, 200.0F, 250.0F}, otl::Box2{100.0F, 250.0F, 200.0F, 150.0F},
                              otl::Box2{-1e30F, 150.0F, 200.0F, 250.0F}, otl::Box2{100.0F, 150.0F, 2e6F, 250.0F},
                              otl::Box2{100.0F, std::nanf(""), 200.0F, 250.0F}}) {
    Sequence seq = clean_sequence();
    for (Frame& f : seq.frames) f.labels_path = "object/label_2/00000" + std::to_string(f.index) + ".txt";
    seq.frames[0].labels[0].box2 = otl::Box2{100.0F, 150.0F, 200.0F, 250.0F};
    seq.frames[2].labels[0].box2 = box;
    seq.frames[2].labels[0].line = 4;
    const auto w = suspicious_sequence(seq);
    REQUIRE(w.size() == 1);
    CHECK(w[0] == "object/label_2/000002.txt:4: 1 labels have a 2D box with x1 > x2, y1 > y2 or a corner beyond 1e5 px "
                  "(the first on this line)");
  }
}

TEST_CASE("suspicious: a label or detection file of the other KITTI layout says what it looks like", "[kitti][suspicious]") {
  const std::string object_line = "Car 0.00 0 -1.57 100.0 150.0 200.0 250.0 1.5 1.7 4.0 1.0 1.7 10.0 0.0";
  const std::string tracking_line = "3 7 " + object_line;
  // A label_2 file (15 or 16 columns) read as label_02, and the reverse: refused at line 1.
  for (const std::string& line : {object_line, object_line + " 0.9"}) {
    const auto read = parse_tracking_labels(line + "\n", "label_02/0000.txt");
    REQUIRE_FALSE(read.ok());
    CHECK(read.error().message.find("label_02/0000.txt:1: ") == 0);
    CHECK(read.error().message.find("looks like a KITTI object label_2 file (") != std::string::npos);
    CHECK(read.error().message.find("a tracking label file has 17 (18 with a score)") != std::string::npos);
  }
  const auto as_object = parse_object_labels(tracking_line + "\n", "label_2/000000.txt");
  REQUIRE_FALSE(as_object.ok());
  CHECK(as_object.error().message ==
        "label_2/000000.txt:1: 17 columns, expected 15 or 16: looks like a KITTI tracking label_02 file (17 columns: "
        "frame and track id first); an object label_2 file has 15 (16 with a score)");
  // Another count names no layout.
  const auto short_line = parse_tracking_labels("1 2 Car 0 0\n", "t.txt");
  REQUIRE_FALSE(short_line.ok());
  CHECK(short_line.error().message == "t.txt:1: 5 columns, expected 17 or 18");

  // A KITTI object results file (16 columns, no frame number) given as a sequence's detection
  // file: every detection would land on one frame; refused, saying what it looks like.  As one
  // frame's file it is read as before.
  const std::string results = object_line + " 0.9\n";
  const auto whole = parse_detections(results, "det/0000.txt", DetectionFormat::kitti, kWholeSequence);
  REQUIRE_FALSE(whole.ok());
  CHECK(whole.error().message ==
        "det/0000.txt:1: 16 columns: looks like a KITTI object results file (label_2 layout, one frame's, no frame "
        "number); a sequence's KITTI detection file holds tracking results: 18 columns (frame track_id type ... score)");
  const auto labels17 = parse_detections(tracking_line + "\n", "det/0000.txt", DetectionFormat::kitti, kWholeSequence);
  REQUIRE_FALSE(labels17.ok());
  CHECK(labels17.error().message.find("17 columns: looks like KITTI tracking labels (no score column)") != std::string::npos);
  const auto one_frame = parse_detections(results, "det/000004.txt", DetectionFormat::kitti, 4);
  REQUIRE(one_frame.ok());
  CHECK(one_frame.value().at(4).size() == 1);
  const auto sequence = parse_detections(tracking_line + " 0.9\n", "det/0000.txt", DetectionFormat::kitti, kWholeSequence);
  REQUIRE(sequence.ok());
  CHECK(sequence.value().at(3).size() == 1);
}
