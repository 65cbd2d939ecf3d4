// `otl replay`'s teachers and comparators (issue 14): --detections CLASS=FILE and detector
// families, the warnings (and --strict) of a run the camera taught nothing, the held-out
// protocols (--eval-frames time blocks, KITTI object frames), and every comparator written
// for the real sequence with several detector files at once (SKIPs without the data).
#include <string>
#include <vector>

#include "otl/replay/replay.hpp"
#include "test_kitti_support.hpp"
#include "test_replay_support.hpp"

using otl::report::Json;
using namespace otl::test::replay;

namespace {

const char* const kComparators[] = {"learned", "gt_balanced_teacher", "perfect_camera", "majority"};

/// Every comparator scored the same held-out clusters.
void check_same_held_out(const Json& metrics) {
  const std::uint64_t held_out = at(metrics, "held_out.clusters").as_uint();
  REQUIRE(held_out > 0);
  for (const char* name : kComparators) {
    INFO(name);
    CHECK(at(at(metrics, "comparators"), std::string(name) + ".samples").as_uint() == held_out);
  }
}

std::string detections_file(const std::string& data, const char* detector) {
  return data + "/detections/tracking/training/" + detector + "/0000.txt";
}

}  // namespace

TEST_CASE("replay teachers: --detections [CLASS=]FILE, --detector, --eval-frames parse", "[replay]") {
  otl::replay::ReplayOptions o;
  std::string error;
  REQUIRE(otl::replay::parse_replay_options(
      {"d", "--detections", "car=a/rrc_Car.txt", "--detections", "Pedestrian=b.txt", "--detections", "dir/x=y.txt",
       "--eval-frames", "100:130", "--strict"},
      o, error));
  REQUIRE(o.source.detections.size() == 3);
  CHECK(o.source.detections[0].cls == "car");
  CHECK(o.source.detections[0].path == "a/rrc_Car.txt");
  CHECK(o.source.detections[1].cls == "Pedestrian");
  CHECK(o.source.detections[2].cls.empty());  // a '/' before '=': a path, not a class
  CHECK(o.source.detections[2].path == "dir/x=y.txt");
  CHECK(o.has_eval_frames);
  CHECK(o.eval_first_frame == 100);
  CHECK(o.eval_end_frame == 130);
  CHECK(o.strict);
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"d", "--detections", "truck=a.txt"}, {"d", "--detections", "car="},
        {"d", "--detector", "rrc", "--detections", "a.txt"}, {"d", "--eval-frames", "9:3"},
        {"d", "--eval-frames", "1:3", "--eval-split", "0.5"}, {"d", "--format", "rrc"}}) {
    otl::replay::ReplayOptions unused;
    INFO(bad[1] << " " << bad[2]);
    CHECK_FALSE(otl::replay::parse_replay_options(bad, unused, error));
    CHECK(replay(bad) == 2);
  }
  otl::replay::ReplayOptions yolo;
  CHECK(otl::replay::parse_replay_options({"d", "--format", "yolov8"}, yolo, error));
}

TEST_CASE("replay teachers: a run the camera taught nothing warns, --strict makes it fail", "[replay]") {
  TempDir tmp("no_teacher");
  const std::string drive = copy_drive(tmp);
  fs::remove_all(drive + "/detections");
  const std::string out = tmp / "out";
  Captured r = replay_captured({drive, "--out", out, "--frames", "0:12", "--pictures", "0", "--no-comparators"});
  INFO(r.err);
  CHECK(r.code == 0);
  CHECK(r.err.find("warning: no detections file was found or given") != std::string::npos);
  CHECK(r.err.find("warning: nothing was learned (0 detections used, 0 tracks accepted)") != std::string::npos);
  const Json metrics = read_json(out + "/metrics.json");
  CHECK(at(metrics, "warnings").size() == 2);
  CHECK(read_text(out + "/index.html").find("Warning: nothing was learned") != std::string::npos);
  r = replay_captured({drive, "--out", out, "--frames", "0:12", "--pictures", "0", "--no-comparators", "--strict",
                       "--force"});
  CHECK(r.code == 1);
  CHECK(r.err.find("--strict: 2 warning(s)") != std::string::npos);

  // Detections that all fall below the annotator's score threshold: used 0, same warning.
  const std::string low = tmp / "low.txt";
  std::string lines;
  for (int f = 0; f < 12; ++f) lines += std::to_string(f) + ",100,150,300,250,0.1\n";
  write_text(low, lines);
  r = replay_captured({drive, "--out", out, "--frames", "0:12", "--pictures", "0", "--no-comparators", "--strict",
                       "--force", "--detections", "car=" + low});
  CHECK(r.code == 1);
  CHECK(r.err.find("detections: " + low + " (2d, car): 12 used") != std::string::npos);
  CHECK(r.err.find("warning: no camera detection was used") != std::string::npos);

  // A 2d file names no class: refused, saying how to give one.
  r = replay_captured({drive, "--out", out, "--force", "--detections", low});
  CHECK(r.code == 1);
  CHECK(r.err.find("--detections CLASS=" + low) != std::string::npos);
  // A detector family that is not there lists the ones that are.
  r = replay_captured({drive_dir(), "--out", out, "--force", "--detector", "rrc"});
  CHECK(r.code == 1);
  CHECK(r.err.find("--detector rrc: no such detector next to sequence 0000 (found: ") != std::string::npos);
  CHECK(r.err.find("yolo_coco") != std::string::npos);
}

TEST_CASE("replay teachers: the real sequence with RRC cars and pedestrians and PointRCNN cyclists", "[replay][data][heavy]") {
  OTL_KITTI_DATA_OR_SKIP(data);
  TempDir tmp("real_teachers");
  const std::string out = tmp / "out";
  const Captured r = replay_captured({data, "--out", out, "--pictures", "0", "--detections",
                                      "car=" + detections_file(data, "rrc_Car"), "--detections",
                                      "pedestrian=" + detections_file(data, "rrc_Pedestrian"), "--detections",
                                      "cyclist=" + detections_file(data, "pointrcnn_Cyclist")});
  INFO(r.err);
  REQUIRE(r.code == 0);
  const Json metrics = read_json(out + "/metrics.json");
  const Json& files = at(metrics, "source.detections");
  REQUIRE(files.size() == 3);
  for (std::size_t i = 0; i < files.size(); ++i) {
    CHECK(at(files.at(i), "used").as_uint() > 0);
    CHECK(at(files.at(i), "no_frame").as_uint() == 0);
    CHECK(r.err.find("detections: " + at(files.at(i), "path").as_string()) != std::string::npos);
  }
  CHECK(at(files.at(2), "format").as_string() == "pointrcnn");
  CHECK(at(files.at(2), "class").as_string() == "cyclist");
  CHECK(at(files.at(2), "other_class").as_uint() == 0);
  check_same_held_out(metrics);
  const Json& c = at(metrics, "comparators");
  // Tracking 0000 (20..129) holds cars and one cyclist, no pedestrian: macro-F1 is over car
  // and cyclist, and says so.
  CHECK(at(metrics, "held_out.classes_absent").size() == 1);
  CHECK(at(metrics, "held_out.classes_absent").at(0).as_string() == "pedestrian");
  CHECK(at(c, "majority.class").as_string() == "car");
  // Learning beats the constant answer; the cyclist was taught (PointRCNN's file).
  CHECK(num(c, "learned.macro_f1") > num(c, "majority.macro_f1") + 0.2);
  CHECK(at(c, "learned.samples_learned_per_class.cyclist").as_uint() > 0);
  CHECK(at(c, "gt_balanced_teacher.samples_learned_per_class.cyclist").as_uint() > 0);
  CHECK(at(metrics, "warnings").size() == 0);
  CHECK(fs::is_regular_file(out + "/comparators/perfect_camera/model.otl"));
  CHECK(read_text(out + "/index.html").find("gt_balanced_teacher") != std::string::npos);
}

TEST_CASE("replay teachers: time blocks of the real sequence and the object frames as held-out sets", "[replay][data][heavy]") {
  OTL_KITTI_DATA_OR_SKIP(data);
  TempDir tmp("real_protocols");
  const std::set<int> shipped = otl::kitti::test::velodyne_frames(data + "/tracking/training/velodyne/0000");
  const std::string block = tmp / "block";
  REQUIRE(replay({data, "--out", block, "--pictures", "0", "--no-comparators", "--eval-frames", "100:130"}) == 0);
  Json metrics = read_json(block + "/metrics.json");
  const auto before = static_cast<std::uint64_t>(std::count_if(shipped.begin(), shipped.end(), [](int f) { return f < 100; }));
  CHECK(at(metrics, "source.train_frames").as_uint() == before);
  CHECK(at(metrics, "source.eval_frames").as_uint() == shipped.size() - before);
  CHECK(at(metrics, "held_out.frames").as_uint() == shipped.size() - before);
  for (const std::string& line : lines_of(read_text(block + "/samples.libsvm"))) {
    const std::size_t at_frame = line.find("# frame ");
    REQUIRE(at_frame != std::string::npos);
    CHECK(std::stoi(line.substr(at_frame + 8)) < 100);  // nothing learned from the held-out block
  }
  // RRC names no cyclist: the held-out cyclist's F1 is 0 by construction, and the run says so.
  REQUIRE(at(metrics, "notes").size() == 1);
  CHECK(at(metrics, "notes").at(0).as_string().find("no cyclist sample was learned (teacher: rrc)") == 0);
  CHECK(at(metrics, "warnings").size() == 0);

  const std::string object = tmp / "object";
  REQUIRE(replay({data, "--out", object, "--pictures", "0", "--no-comparators", "--frames", "100:130", "--eval",
                  data + "/object/training"}) == 0);
  metrics = read_json(object + "/metrics.json");
  CHECK(at(metrics, "held_out.frames").as_uint() == 4);  // 000000..000002 and 000134
  CHECK(at(metrics, "held_out.clusters").as_uint() > 0);
  CHECK(at(metrics, "held_out.classes_absent").size() == 0);  // the object frames hold all three classes
}

TEST_CASE("replay teachers: two deleted oxts lines of the real sequence are said, the intact file is not", "[replay][data]") {
  OTL_KITTI_DATA_OR_SKIP(data);
  otl::replay::SourceOptions options;
  auto intact = otl::replay::open_source(data, options);
  REQUIRE(intact.ok());
  for (const std::string& w : intact.value().warnings) CHECK(w.find("oxts") == std::string::npos);

  TempDir tmp("oxts_lines");
  const std::string copy = tmp / "tracking";
  // A copy of the directory tree whose files are links to the shared (read-only) data.
  for (const auto& e : fs::recursive_directory_iterator(data + "/tracking")) {
    const fs::path target = fs::path(copy) / fs::relative(e.path(), data + "/tracking");
    if (e.is_directory()) {
      fs::create_directories(target);
    } else {
      fs::create_symlink(e.path(), target);
    }
  }
  const std::string oxts = copy + "/training/oxts/0000.txt";
  std::vector<std::string> lines = lines_of(read_text(oxts));
  REQUIRE(lines.size() > 80);
  lines.erase(lines.begin() + 59, lines.begin() + 61);  // the records of frames 59 and 60
  fs::remove(oxts);
  std::string text;
  for (const std::string& l : lines) text += l + "\n";
  write_text(oxts, text);
  auto damaged = otl::replay::open_source(copy + "/training", options);
  REQUIRE(damaged.ok());
  bool said = false;
  for (const std::string& w : damaged.value().warnings) {
    said = said || w.find("the oxts poses of frames 58 and 59 are") != std::string::npos;
  }
  CHECK(said);
}
