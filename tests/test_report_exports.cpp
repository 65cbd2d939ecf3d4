// `otl replay`'s exports (issue 19 item 5) read back by readers written here from the
// formats' public descriptions, not with the code that wrote them: KITTI object results
// (label_2 layout, the object devkit), KITTI tracking results (the tracking devkit), clusters
// as ASCII PCD v0.7 (PCL); the report's links and its interrupted notice; `otl view` on a
// synthetic frame and its bad inputs.

#include <catch2/catch.hpp>

#include <signal.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <thread>

#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#include <stb_image.h>

#include "otl/kitti/velodyne.hpp"
#include "otl/report/html.hpp"
#include "test_replay_support.hpp"

namespace {

using namespace otl::test::replay;

const std::set<std::string> kTypes{"Car", "Pedestrian", "Cyclist"};

double number(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  INFO("'" << text << "' is not a number");
  REQUIRE((end != text.c_str() && *end == '\0'));
  return v;
}

long integer(const std::string& text) {
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  INFO("'" << text << "' is not an integer");
  REQUIRE((end != text.c_str() && *end == '\0'));
  return v;
}

/// The 16 columns of a KITTI object result, checked against the devkit's readme: type,
/// truncated, occluded (-1: unknown to a LiDAR classifier), alpha and rotation_y in
/// [-pi, pi], the 2D box inside the 1242 x 375 image, dimensions > 0, the location in
/// front of the camera, a score; alpha = rotation_y - atan2(x, z).
void check_object_columns(const std::vector<std::string>& c, std::size_t first) {
  REQUIRE(c.size() == first + 16);
  CHECK(kTypes.count(c[first]) == 1);
  CHECK(number(c[first + 1]) == -1.0);
  CHECK(integer(c[first + 2]) == -1);
  const double alpha = number(c[first + 3]);
  const double x1 = number(c[first + 4]), y1 = number(c[first + 5]), x2 = number(c[first + 6]), y2 = number(c[first + 7]);
  const double h = number(c[first + 8]), w = number(c[first + 9]), l = number(c[first + 10]);
  const double x = number(c[first + 11]), z = number(c[first + 13]);
  const double ry = number(c[first + 14]), score = number(c[first + 15]);
  CHECK(std::fabs(alpha) <= M_PI + 1e-6);
  CHECK(std::fabs(ry) <= M_PI + 1e-6);
  CHECK((0.0 <= x1 && x1 <= x2 && x2 <= 1242.0));
  CHECK((0.0 <= y1 && y1 <= y2 && y2 <= 375.0));
  CHECK((h > 0.0 && w > 0.0 && l > 0.0));
  CHECK(z > 0.0);
  CHECK((score >= 0.0 && score <= 1.0));
  CHECK(std::fabs(std::remainder(alpha - (ry - std::atan2(x, z)), 2.0 * M_PI)) < 1e-4);
}

struct Pcd {
  std::map<std::string, std::string> header;  // key -> the rest of the line
  std::vector<std::vector<std::string>> rows;
};

/// An ASCII PCD file: '#' comments, the header keys up to DATA, then one row a point.
Pcd read_pcd(const std::string& text) {
  Pcd pcd;
  bool data = false;
  for (const std::string& line : lines_of(text)) {
    if (line.empty() || line[0] == '#') continue;
    if (!data) {
      const std::size_t space = line.find(' ');
      const std::string key = line.substr(0, space);
      pcd.header[key] = space == std::string::npos ? "" : line.substr(space + 1);
      data = key == "DATA";
      continue;
    }
    pcd.rows.push_back(fields_of(line));
  }
  return pcd;
}

struct Run {
  TempDir dir;
  std::string out;
  int code = -1;
  explicit Run(const std::string& name, std::vector<std::string> extra = {}) : dir(name), out(dir / "out") {
    std::vector<std::string> args{drive_dir(), "--out", out, "--no-comparators", "--pictures", "2"};
    args.insert(args.end(), extra.begin(), extra.end());
    code = replay(args);
  }
};

}  // namespace

TEST_CASE("replay exports: KITTI object results, one file a training frame, read back", "[report][export]") {
  const Run run("export_object");
  REQUIRE(run.code == 0);
  const fs::path dir = fs::path(run.out) / "export/kitti_object/data";
  std::size_t files = 0;
  std::size_t lines = 0;
  std::map<std::string, std::size_t> per_type;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    REQUIRE(name.size() == 10);  // NNNNNN.txt, the devkit's names
    CHECK(name.substr(6) == ".txt");
    CHECK(integer(name.substr(0, 6)) < kDriveFrames - kHeldOutFrames);  // training frames only
    ++files;
    for (const std::string& line : lines_of(read_text(entry.path().string()))) {
      const std::vector<std::string> c = fields_of(line);
      check_object_columns(c, 0);
      ++per_type[c[0]];
      ++lines;
    }
  }
  CHECK(files == static_cast<std::size_t>(kTrainFrames));
  CHECK(lines > 50);
  CHECK(per_type["Car"] > 0);
}

TEST_CASE("replay exports: KITTI tracking results and cluster PCD files read back", "[report][export]") {
  const Run run("export_tracking");
  REQUIRE(run.code == 0);
  const std::string tracking = read_text(run.out + "/export/kitti_tracking/data/0000.txt");
  CHECK(tracking == read_text(run.out + "/tracks.txt"));
  std::set<long> ids;
  long previous_frame = -1;
  for (const std::string& line : lines_of(tracking)) {
    const std::vector<std::string> c = fields_of(line);
    REQUIRE(c.size() == 18);  // frame, track id, then the 16 object result columns
    const long frame = integer(c[0]);
    CHECK((frame >= 0 && frame < kTrainFrames));
    CHECK(frame >= previous_frame);  // the devkit reads the frames in order
    previous_frame = frame;
    ids.insert(integer(c[1]));
    // The image box of a track outside the camera's view is -1 -1 -1 -1 (documented);
    // those in view follow the object rules.
    if (number(c[6]) >= 0.0) check_object_columns(c, 2);
  }
  CHECK(ids.size() > 5);
  CHECK(*ids.begin() >= 0);

  std::size_t clouds = 0;
  for (const auto& entry : fs::directory_iterator(run.out + "/export/clusters")) {
    ++clouds;
    CHECK(entry.path().extension() == ".pcd");
    CHECK(fs::exists(fs::path(run.out) / ("bev_" + entry.path().stem().string() + ".png")));  // a pictured frame
    const Pcd pcd = read_pcd(read_text(entry.path().string()));
    CHECK(pcd.header.at("VERSION") == "0.7");
    CHECK(pcd.header.at("FIELDS") == "x y z intensity label cluster");
    CHECK(pcd.header.at("SIZE") == "4 4 4 4 4 4");
    CHECK(pcd.header.at("TYPE") == "F F F F I I");
    CHECK(pcd.header.at("COUNT") == "1 1 1 1 1 1");
    CHECK(pcd.header.at("HEIGHT") == "1");
    CHECK(pcd.header.at("VIEWPOINT") == "0 0 0 1 0 0 0");
    CHECK(pcd.header.at("DATA") == "ascii");
    const long points = integer(pcd.header.at("POINTS"));
    CHECK(integer(pcd.header.at("WIDTH")) == points);
    REQUIRE(pcd.rows.size() == static_cast<std::size_t>(points));
    CHECK(points > 100);
    std::set<long> labels;
    std::set<long> clusters;
    for (const std::vector<std::string>& row : pcd.rows) {
      REQUIRE(row.size() == 6);
      for (std::size_t k = 0; k < 4; ++k) CHECK(std::isfinite(number(row[k])));
      CHECK(std::hypot(number(row[0]), number(row[1])) < 120.0);  // metres around the sensor
      labels.insert(integer(row[4]));
      clusters.insert(integer(row[5]));
    }
    CHECK(*labels.begin() >= -1);
    CHECK(*labels.rbegin() <= 2);
    CHECK(*clusters.begin() >= 0);
    CHECK(clusters.size() > 3);
  }
  CHECK(clouds == 2);  // --pictures 2
}

TEST_CASE("replay report: every output linked, version and commit shown, no missing file", "[report][export]") {
  const Run run("export_links");
  REQUIRE(run.code == 0);
  const std::string index = run.out + "/index.html";
  CHECK(otl::report::missing_references(index).empty());
  const std::vector<std::string> refs = otl::report::referenced_files(read_text(index));
  const std::set<std::string> linked(refs.begin(), refs.end());
  for (const char* file : {"metrics.json", "model.otl", "checkpoint.otl", "teacher.otl", "resume.state", "samples.libsvm",
                           "tracks.txt", "learning_curve.svg", "export/kitti_tracking/data/0000.txt",
                           "export/kitti_object/data/000000.txt"}) {
    INFO(file);
    CHECK(linked.count(file) == 1);
  }
  for (const auto& entry : fs::directory_iterator(run.out + "/export/clusters")) {
    CHECK(linked.count("export/clusters/" + entry.path().filename().string()) == 1);
  }
  const std::string html = read_text(index);
  otl::report::Json metrics;
  std::string error;
  REQUIRE(otl::report::parse_json(read_text(run.out + "/metrics.json"), metrics, error));
  const std::string version = metrics.find("source")->find("otl_version")->as_string();
  const std::string commit = metrics.find("source")->find("otl_commit")->as_string();
  CHECK(html.find("written by otl " + version + " (commit " + commit + ")") != std::string::npos);
  CHECK(html.find("class=\"notice\">Interrupted") == std::string::npos);
  CHECK(metrics.find("interrupted_after_frame")->is_null());
  // The prequential curve is drawn, and its last point is the run's prequential score.
  const otl::report::Json& curve = *metrics.find("learning_curve");
  REQUIRE(curve.size() > 0);
  const otl::report::Json& last = curve.at(curve.size() - 1);
  CHECK(last.find("prequential_macro_f1")->as_double() ==
        Approx(metrics.find("prequential")->find("macro_f1")->as_double()));
  CHECK(read_text(run.out + "/learning_curve.svg").find("prequential") != std::string::npos);
}

TEST_CASE("replay report: a run stopped by Ctrl-C says where it stopped", "[report][export]") {
  TempDir dir("export_interrupted");
  const std::string out = dir / "out";
  // SIGINT once the first checkpoint exists: the run stops after the frame it is on.
  std::atomic<bool> done{false};
  std::thread interrupter([&] {
    while (!done && !fs::exists(out + "/checkpoint.otl")) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (!done) ::kill(::getpid(), SIGINT);
  });
  const int code = replay({drive_dir(), "--out", out, "--no-comparators", "--pictures", "0", "--checkpoint-every", "1"});
  done = true;
  interrupter.join();
  if (code == 0) {
    WARN("SKIPPED: the run finished before the interrupt arrived (a heavily loaded machine)");
    return;
  }
  REQUIRE(code == 130);
  otl::report::Json metrics;
  std::string error;
  REQUIRE(otl::report::parse_json(read_text(out + "/metrics.json"), metrics, error));
  CHECK(metrics.find("interrupted")->as_bool());
  const long frame = static_cast<long>(metrics.find("interrupted_after_frame")->as_int());
  const std::uint64_t frames = metrics.find("frames")->as_uint();
  CHECK(frames < static_cast<std::uint64_t>(kTrainFrames));
  CHECK(frame == static_cast<long>(frames) - 1);  // the drive's frames are numbered from 0
  const std::string html = read_text(out + "/index.html");
  CHECK(html.find("class=\"notice\">Interrupted at frame " + std::to_string(frame) + ": " + std::to_string(frames) +
                  " of " + std::to_string(kTrainFrames) + " training frames processed") != std::string::npos);
  CHECK(html.find("otl replay --resume " + out) != std::string::npos);
}

namespace {

struct ViewRun {
  int code = -1;
  std::string err;
};

ViewRun view(const std::vector<std::string>& args) {
  std::fflush(stderr);
  TempDir capture("view_stderr");
  const std::string path = capture / "stderr.txt";
  const int saved = ::dup(2);
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  ::dup2(fd, 2);
  ::close(fd);
  ViewRun r;
  r.code = otl::cli::run_view(args);
  std::fflush(stderr);
  ::dup2(saved, 2);
  ::close(saved);
  r.err = read_text(path);
  return r;
}

}  // namespace

TEST_CASE("otl view: a synthetic frame with labels becomes a valid PNG", "[report][export]") {
  TempDir dir("view");
  const std::string drive = drive_dir();
  const std::string frame = drive + "/velodyne/0000/000005.bin";
  const std::string png = dir / "frame.png";
  REQUIRE(view({frame, "--calib", drive + "/calib/0000.txt", "--labels", drive + "/label_02/0000.txt", "--out", png})
              .code == 0);
  int w = 0;
  int h = 0;
  int channels = 0;
  unsigned char* pixels = stbi_load(png.c_str(), &w, &h, &channels, 3);
  REQUIRE(pixels != nullptr);
  CHECK(w == 800);
  CHECK(h == 800);
  std::size_t lit = 0;         // brighter than the dark background
  std::size_t coloured = 0;    // a class colour: the labels' boxes
  for (int i = 0; i < w * h; ++i) {
    const unsigned char* p = pixels + 3 * i;
    lit += p[0] + p[1] + p[2] > 120 ? 1U : 0U;
    coloured += (p[2] > 200 && p[0] < 100) ? 1U : 0U;  // car blue
  }
  stbi_image_free(pixels);
  CHECK(lit > 2000);
  CHECK(coloured > 50);
  // Without calibration: the points only; FRAME.png beside the working directory's files.
  const std::string bare = dir / "bare.png";
  CHECK(view({frame, "--out", bare}).code == 0);
  CHECK(fs::file_size(bare) > 1000);
}

TEST_CASE("otl view: bad input is one clear error and a non-zero exit", "[report][export]") {
  TempDir dir("view_bad");
  const std::string drive = drive_dir();
  const std::string frame = drive + "/velodyne/0000/000005.bin";
  const std::string png = dir / "x.png";
  ViewRun r = view({dir / "missing.bin", "--out", png});
  CHECK(r.code == 1);
  CHECK(r.err.find(dir / "missing.bin") != std::string::npos);
  const std::string odd = dir / "odd.bin";
  write_text(odd, "1234567");  // not a multiple of 16 bytes
  r = view({odd, "--out", png});
  CHECK(r.code == 1);
  CHECK(r.err.find(odd + ":") != std::string::npos);
  const std::string bad_labels = dir / "labels.txt";
  write_text(bad_labels, "Car 0 0 0 1 2 3\n");
  r = view({frame, "--calib", drive + "/calib/0000.txt", "--labels", bad_labels, "--out", png});
  CHECK(r.code == 1);
  CHECK(r.err.find(bad_labels + ":1:") != std::string::npos);
  r = view({frame, "--calib", dir / "nocalib.txt", "--labels", bad_labels, "--out", png});
  CHECK(r.code == 1);
  CHECK(r.err.find(dir / "nocalib.txt") != std::string::npos);
  r = view({frame, "--labels", bad_labels});
  CHECK(r.code == 2);
  CHECK(r.err.find("need --calib") != std::string::npos);
  CHECK(view({frame, "--shade", "rainbow"}).code == 2);
  CHECK(view({frame, "--bogus", "1"}).code == 2);
  CHECK(view({}).code == 2);
  r = view({frame, "--out", dir / "no/such/dir/x.png"});
  CHECK(r.code == 1);
  CHECK(r.err.find(dir / "no/such/dir/x.png") != std::string::npos);
  CHECK_FALSE(fs::exists(png));
}
