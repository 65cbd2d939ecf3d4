// `otl replay` on bad inputs: a missing and a corrupt frame mid-sequence (skipped with a
// warning, counted, the run goes on), detections for frames that do not exist (ignored), a
// hostile --model-in (a clear "file: ..." message, exit 1), --frames bounds, unknown options
// and directories that are not KITTI.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "otl/core/arena.hpp"
#include "otl/core/crc32.hpp"
#include "otl/core/random.hpp"
#include "otl/pipeline/pipeline.hpp"
#include "otl/replay/replay.hpp"
#include "command.hpp"
#include "test_replay_support.hpp"

using otl::report::Json;
using namespace otl::test::replay;

namespace {

std::string frame_file(const std::string& drive, int frame) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06d.bin", frame);
  return drive + "/velodyne/0000/" + name;
}

/// The checkpoint of a replay pipeline that has learned nothing (a valid --model-in).
std::string fresh_checkpoint() {
  const otl::pipeline::PipelineConfig config =
      otl::replay::replay_pipeline_config(otl::pipeline::Wiring::full, 2021);
  std::vector<unsigned char> buffer(otl::pipeline::Pipeline::required_bytes(config));
  otl::Arena arena(buffer.data(), buffer.size());
  auto pipeline = std::make_unique<otl::pipeline::Pipeline>();
  REQUIRE(pipeline->init(config, arena) == otl::Status::ok);
  std::string bytes(pipeline->checkpoint_bytes(), '\0');
  std::size_t written = 0;
  REQUIRE(pipeline->write_checkpoint(
              otl::ByteSpan(reinterpret_cast<std::uint8_t*>(&bytes[0]), bytes.size()), written) == otl::Status::ok);
  bytes.resize(written);
  return bytes;
}

std::string random_bytes(std::size_t n, std::uint64_t seed) {
  otl::Pcg32 rng(seed, 7);
  std::string out(n, '\0');
  for (char& c : out) c = static_cast<char>(rng.next_u32() & 0xFFU);
  return out;
}

}  // namespace

TEST_CASE("replay inputs: a missing and a corrupt frame are skipped, counted, and the run goes on", "[replay]") {
  TempDir tmp("bad_frames");
  const std::string drive = copy_drive(tmp);
  fs::remove(frame_file(drive, 10));
  const std::string cloud = read_text(frame_file(drive, 15));
  REQUIRE(cloud.size() > 1000);
  write_text(frame_file(drive, 15), cloud.substr(0, 1000));  // 62.5 points: not a multiple of 16 bytes

  const std::string out = tmp / "out";
  const Captured r = replay_captured({drive, "--out", out, "--pictures", "0"});
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(r.err.find("no cloud file for frame 10 (frame skipped)") != std::string::npos);
  CHECK(r.err.find(frame_file(drive, 15) + ": size 1000 bytes is not a multiple of 16") != std::string::npos);

  // 39 frames on disk: 8 held out, 31 positions learned from, one of them unreadable.
  const Json metrics = read_json(out + "/metrics.json");
  CHECK(at(metrics, "frames").as_uint() == 31);
  CHECK(at(metrics, "frames_skipped").as_uint() == 2);
  CHECK(at(metrics, "status_counts.frames_skipped").as_uint() == 2);
  CHECK(at(metrics, "status_counts.frames_missing").as_uint() == 1);
  CHECK(at(metrics, "status_counts.status_ok").as_uint() == 30);
  CHECK(at(metrics, "samples_learned.car").as_uint() > 0);
  for (const std::string& line : lines_of(read_text(out + "/tracks.txt"))) {
    const int frame = std::stoi(fields_of(line).at(0));
    CHECK(frame != 10);
    CHECK(frame != 15);
  }
}

TEST_CASE("replay inputs: detections for frames that do not exist are ignored", "[replay]") {
  TempDir tmp("ghost_detections");
  const std::string drive = copy_drive(tmp);
  const std::string yolo = drive + "/detections/yolo_coco/0000.txt";
  const std::string kitti = drive + "/detections/kitti_2d/0000.txt";
  write_text(yolo, read_text(yolo) + "9999,-1,100,150,300,250,0.95,2\n40,-1,10,10,50,90,0.9,0\n");
  write_text(kitti, read_text(kitti) +
                        "9999 -1 Car -1 -1 -10 100 150 300 250 -1 -1 -1 -1000 -1000 -1000 -10 0.95\n");

  // The same replay of the intact drive, detector by detector, learns the same bytes.
  const std::string clean = tmp / "clean";
  const std::string ghost = tmp / "ghost";
  for (const char* detector : {"yolo_coco", "kitti_2d"}) {
    INFO(detector);
    const std::string file = std::string("/detections/") + detector + "/0000.txt";
    const std::vector<std::string> options = {"--frames", "0:20", "--pictures", "0", "--force", "--detections"};
    std::vector<std::string> args = {drive_dir(), "--out", clean};
    args.insert(args.end(), options.begin(), options.end());
    args.push_back(drive_dir() + file);
    REQUIRE(replay(args) == 0);
    args = {drive, "--out", ghost};
    args.insert(args.end(), options.begin(), options.end());
    args.push_back(drive + file);
    REQUIRE(replay(args) == 0);
    CHECK(read_text(ghost + "/model.otl") == read_text(clean + "/model.otl"));
    CHECK(read_text(ghost + "/samples.libsvm") == read_text(clean + "/samples.libsvm"));
    CHECK(at(read_json(ghost + "/metrics.json"), "samples_learned.car").as_uint() > 0);
  }
}

TEST_CASE("replay inputs: a hostile --model-in is a clear file error, exit 1", "[replay]") {
  TempDir tmp("model_in");
  const std::string good = fresh_checkpoint();
  std::string flipped = good;
  flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 0x10);
  const std::vector<std::pair<std::string, std::string>> hostile = {
      {"random.otl", random_bytes(4096, 1)},
      {"truncated.otl", good.substr(0, good.size() / 2)},
      {"header_only.otl", good.substr(0, 16)},
      {"flipped.otl", flipped},
      {"empty.otl", std::string()},
  };
  const std::string out = tmp / "out";
  for (const auto& [name, bytes] : hostile) {
    const std::string path = tmp / name;
    write_text(path, bytes);
    const Captured r = replay_captured({drive_dir(), "--out", out, "--frames", "0:2", "--model-in", path});
    INFO(name << ": " << r.err);
    CHECK(r.code == 1);
    CHECK(r.err.find(path + ": ") != std::string::npos);
    CHECK_FALSE(fs::exists(out + "/model.otl"));
  }
  const Captured missing = replay_captured({drive_dir(), "--out", out, "--model-in", tmp / "absent.otl"});
  CHECK(missing.code == 1);
  CHECK(missing.err.find(tmp / "absent.otl") != std::string::npos);
  // A checkpoint of a format this build does not read names the writer and what this one reads.
  std::string future = good;
  future[4] = 99;
  future[5] = 0;
  const std::uint32_t crc = otl::crc32(otl::ConstByteSpan(reinterpret_cast<const std::uint8_t*>(future.data()), future.size() - 4));
  for (std::size_t b = 0; b < 4; ++b) future[future.size() - 4 + b] = static_cast<char>((crc >> (8 * b)) & 0xFFU);
  write_text(tmp / "future.otl", future);
  const Captured newer = replay_captured({drive_dir(), "--out", out, "--frames", "0:2", "--model-in", tmp / "future.otl"});
  INFO(newer.err);
  CHECK(newer.code == 1);
  CHECK(newer.err.find("checkpoint format 99 was written by an otl newer than this one") != std::string::npos);
  // A text file is not a checkpoint.
  const Captured wrong_kind = replay_captured({drive_dir(), "--out", out, "--model-in", drive_dir() + "/scene.json"});
  CHECK(wrong_kind.code == 1);

  // The control: the intact checkpoint is accepted.
  write_text(tmp / "good.otl", good);
  CHECK(replay({drive_dir(), "--out", out, "--frames", "0:2", "--pictures", "0", "--model-in", tmp / "good.otl"}) == 0);
  CHECK(fs::exists(out + "/model.otl"));
}

TEST_CASE("replay inputs: --config paper|ecu picks the pipeline preset", "[replay]") {
  std::string error;
  otl::replay::ReplayOptions plain;
  REQUIRE(otl::replay::parse_replay_options({"d"}, plain, error));
  CHECK_FALSE(plain.ecu_config);
  otl::replay::ReplayOptions o;
  REQUIRE(otl::replay::parse_replay_options({"d", "--config", "ecu"}, o, error));
  CHECK(o.ecu_config);
  const otl::pipeline::PipelineConfig ecu = otl::replay::replay_pipeline_config(otl::pipeline::Wiring::full, 2021, true);
  CHECK(otl::pipeline::Pipeline::required_bytes(ecu) <= std::size_t{16} << 20);
  CHECK(ecu.forest.seed == 2021);
  otl::replay::ReplayOptions p;
  REQUIRE(otl::replay::parse_replay_options({"d", "--config", "paper"}, p, error));
  CHECK_FALSE(p.ecu_config);
  otl::replay::ReplayOptions bad;
  CHECK_FALSE(otl::replay::parse_replay_options({"d", "--config", "tiny"}, bad, error));
  CHECK(error == "bad value 'tiny' for --config");
}

TEST_CASE("replay inputs: --frames parses A:B, an empty range exits 1, a malformed one 2", "[replay]") {
  otl::replay::ReplayOptions o;
  std::string error;
  REQUIRE(otl::replay::parse_replay_options({"d", "--frames", "5:15"}, o, error));
  CHECK(o.has_frames);
  CHECK(o.first_frame == 5);
  CHECK(o.end_frame == 15);

  for (const char* bad : {"abc", "5", "5:", ":5", "-1:3", "7:3", "1:2:3", "1.5:3", "1:3x"}) {
    INFO(bad);
    otl::replay::ReplayOptions unused;
    CHECK_FALSE(otl::replay::parse_replay_options({"d", "--frames", bad}, unused, error));
    CHECK(error == std::string("bad value '") + bad + "' for --frames");
    CHECK(replay({drive_dir(), "--frames", bad}) == 2);
  }
  TempDir tmp("frames_bounds");
  for (const char* empty : {"5:5", "40:50", "1000:2000"}) {
    INFO(empty);
    const Captured r = replay_captured({drive_dir(), "--out", tmp / "out", "--frames", empty});
    CHECK(r.code == 1);
    CHECK(r.err.find("no frames to learn from (--frames " + std::string(empty) + ")") != std::string::npos);
    CHECK(r.err.find("the frames present are 0..") != std::string::npos);  // what would have worked
  }
  // A held-out block outside the drive is an error naming the frames present, not a run
  // scored on nothing.
  const Captured held = replay_captured({drive_dir(), "--out", tmp / "held", "--eval-frames", "1000:2000"});
  CHECK(held.code == 1);
  CHECK(held.err.find("--eval-frames 1000:2000 holds no frame; the frames present are 0..") != std::string::npos);
}

TEST_CASE("replay inputs: unknown options exit 2, a directory that is not KITTI exits 1 naming it", "[replay]") {
  Captured r = replay_captured({drive_dir(), "--bogus"});
  CHECK(r.code == 2);
  CHECK(r.err.find("unknown flag --bogus") != std::string::npos);
  CHECK(replay({}) == 2);
  CHECK(replay({drive_dir(), "--wiring", "sideways"}) == 2);
  CHECK(replay({drive_dir(), "--checkpoint-every"}) == 2);
  CHECK(replay({drive_dir(), drive_dir()}) == 2);

  TempDir tmp("not_kitti");
  write_text(tmp / "notes.txt", "not a drive\n");
  r = replay_captured({tmp.str(), "--out", tmp / "out"});
  CHECK(r.code == 1);
  CHECK(r.err.find(tmp.str()) != std::string::npos);
  r = replay_captured({tmp / "absent", "--out", tmp / "out"});
  CHECK(r.code == 1);
  CHECK(r.err.find(tmp / "absent") != std::string::npos);
  // A tracking layout without the asked-for sequence.
  r = replay_captured({drive_dir(), "--out", tmp / "out", "--sequence", "0007"});
  CHECK(r.code == 1);
  CHECK(r.err.find(drive_dir()) != std::string::npos);
}

TEST_CASE("replay inputs: suspicious input is said (warnings), and --strict fails on it", "[replay]") {
  TempDir tmp("suspicious");
  const std::string drive = copy_drive(tmp);
  // An empty cloud file (a hard link of the shared drive: replace, do not truncate it).
  fs::remove(frame_file(drive, 3));
  write_text(frame_file(drive, 3), "");
  // Labels of a frame whose cloud is gone; a box with a negative size.
  fs::remove(frame_file(drive, 8));
  std::string labels = read_text(drive + "/label_02/0000.txt");
  fs::remove(drive + "/label_02/0000.txt");
  labels += "5 99 Car 0 0 0 100 150 300 250 -1.5 1.8 4.2 1 1.7 10 0\n";
  write_text(drive + "/label_02/0000.txt", labels);
  // Detections for a frame the drive does not hold.
  const std::string yolo = drive + "/detections/yolo_coco/0000.txt";
  const std::string detections = read_text(yolo);
  fs::remove(yolo);
  write_text(yolo, detections + "9999,-1,100,150,300,250,0.95,2\n");

  const std::string out = tmp / "out";
  Captured r = replay_captured({drive, "--out", out, "--frames", "0:12", "--pictures", "0", "--no-comparators"});
  INFO(r.err);
  CHECK(r.code == 0);
  for (const char* what : {"1 cloud files are empty (0 points)", "ground-truth labels for frames that have no cloud file",
                           "1 labelled boxes have a size <= 0 or > 30 m",
                           "6 detections for frames the sequence does not hold"}) {  // frame 8 + 9999
    INFO(what);
    CHECK(r.err.find(std::string("warning: ") + drive) != std::string::npos);
    CHECK(r.err.find(what) != std::string::npos);
  }
  CHECK(at(read_json(out + "/metrics.json"), "warnings").size() == 4);
  r = replay_captured({drive, "--out", out, "--force", "--frames", "0:12", "--pictures", "0", "--no-comparators",
                       "--strict"});
  CHECK(r.code == 1);

  // A calibration whose P2 is all zero: nothing can project into the camera.
  const std::string calib_path = drive + "/calib/0000.txt";
  std::string calib = read_text(calib_path);
  const std::size_t p2 = calib.find("P2:");
  REQUIRE(p2 != std::string::npos);
  const std::size_t eol = calib.find('\n', p2);
  calib.replace(p2, eol - p2, "P2: 0 0 0 0 0 0 0 0 0 0 0 0");
  fs::remove(calib_path);
  write_text(calib_path, calib);
  r = replay_captured({drive, "--out", out, "--force", "--frames", "0:12", "--pictures", "0", "--no-comparators"});
  CHECK(r.err.find("degenerate calibration (P2 determinant 0") != std::string::npos);
}

// Issue 17 item 3: a tracking label file repeating a (frame, track id) and a label with an
// inverted 2D box are said by otl replay, info and dataset with file:line (--strict: exit 1);
// a KITTI object results file given as a sequence's detections is refused, saying what it is.
TEST_CASE("replay inputs: repeated frame and track id labels and inverted label boxes warn and a 16-column detection file is refused", "[replay]") {
  TempDir tmp("suspicious_labels");
  const std::string drive = copy_drive(tmp);
  const std::string label_path = drive + "/label_02/0000.txt";
  std::string labels = read_text(label_path);
  const std::vector<std::string> lines = lines_of(labels);
  REQUIRE(lines.size() > 3);
  fs::remove(label_path);  // a hard link of the shared drive: replace, do not edit it
  labels += lines[1] + "\n";                                               // line n + 1 repeats line 2
  labels += "5 99 Car 0 0 0 300 150 200 250 1.5 1.8 4.2 1 1.7 10 0\n";  // x1 > x2
  write_text(label_path, labels);
  const std::vector<std::string> f1 = fields_of(lines[1]);
  const std::string repeat = label_path + ":" + std::to_string(lines.size() + 1) + ": frame " + f1[0] + " track id " +
                             f1[1] + " is also on line 2";
  const std::string inverted = label_path + ":" + std::to_string(lines.size() + 2) +
                               ": 1 labels have a 2D box with x1 > x2, y1 > y2 or a corner beyond 1e5 px";
  const std::string out = tmp / "out";
  const std::vector<std::string> run = {drive, "--out", out, "--frames", "0:10", "--pictures", "0", "--no-comparators"};
  Captured r = replay_captured(run);
  INFO(r.err);
  CHECK(r.code == 0);
  CHECK(r.err.find("warning: " + repeat) != std::string::npos);
  CHECK(r.err.find("warning: " + inverted) != std::string::npos);
  std::vector<std::string> strict = run;
  strict.insert(strict.end(), {"--force", "--strict"});
  r = replay_captured(strict);
  CHECK(r.code == 1);
  CHECK(r.err.find(repeat) != std::string::npos);
  const auto command_says = [&](int (*command)(const otl::cli::Args&), const otl::cli::Args& args, int code) {
    std::fflush(nullptr);
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {  // stderr into a file: what the command says
      if (std::freopen((tmp / "command_stderr.txt").c_str(), "w", stderr) == nullptr) ::_exit(99);
      std::fclose(stdout);
      const int exit_code = command(args);
      std::fflush(nullptr);
      ::_exit(exit_code);
    }
    int status = 0;
    REQUIRE(::waitpid(pid, &status, 0) == pid);
    CHECK(WEXITSTATUS(status) == code);
    const std::string said = read_text(tmp / "command_stderr.txt");
    INFO(said);
    CHECK(said.find(repeat) != std::string::npos);
    CHECK(said.find(inverted) != std::string::npos);
  };
  command_says(otl::cli::run_info, {drive}, 0);
  command_says(otl::cli::run_info, {drive, "--strict"}, 1);
  command_says(otl::cli::run_dataset, {"--tracking", drive, "--out", tmp / "rows.libsvm", "--strict"}, 1);
  CHECK_FALSE(fs::exists(tmp / "rows.libsvm"));

  // KITTI object results (16 columns) as the sequence's detection file.
  std::string results;
  for (std::size_t i = 0; i < 4; ++i) results += lines[i].substr(lines[i].find(' ', lines[i].find(' ') + 1) + 1) + " 0.9\n";
  write_text(tmp / "object_results.txt", results);
  std::vector<std::string> given = run;
  given.insert(given.end(), {"--force", "--detections", tmp / "object_results.txt"});
  r = replay_captured(given);
  CHECK(r.code == 1);
  CHECK(r.err.find(tmp / "object_results.txt" + ":1: 16 columns: looks like a KITTI object results file") !=
        std::string::npos);
}
