// `otl dataset` (examples/otl/cmd_dataset.cpp) run in-process: a generated drive end to end
// (every row checked against the cluster step, the descriptor and the ground-truth matching
// done here independently), --frames, a bad label file (file:line on stderr, exit 1) and the
// usage errors.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "cluster_frame.hpp"
#include "command.hpp"
#include "otl/features/extractor.hpp"
#include "otl/features/feature_layout.hpp"
#include "otl/kitti/ground_truth.hpp"
#include "otl/kitti/sequence.hpp"
#include "test_kitti_support.hpp"

namespace {

using otl::cli::kExitFailure;
using otl::cli::kExitOk;
using otl::cli::kExitUsage;
using otl::cli::run_dataset;
using otl::features::kFeatureCount;
using otl::kitti::test::ScratchDir;

/// The whole file ("" when it cannot be read).
std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// Redirects file descriptor 2 into a file until finish().
class StderrCapture {
 public:
  explicit StderrCapture(std::string path) : path_(std::move(path)) {
    std::fflush(stderr);
    saved_ = dup(2);
    const int fd = open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 2);
    close(fd);
  }
  ~StderrCapture() { restore(); }
  StderrCapture(const StderrCapture&) = delete;
  StderrCapture& operator=(const StderrCapture&) = delete;
  std::string finish() {
    restore();
    return read_text(path_);
  }

 private:
  void restore() {
    if (saved_ < 0) return;
    std::fflush(stderr);
    dup2(saved_, 2);
    close(saved_);
    saved_ = -1;
  }
  std::string path_;
  int saved_ = -1;
};

/// A parsed row "class 1:v1 ... 61:v61"; layout_ok false when the indices or label are off.
struct Row {
  int label = -1;
  std::vector<float> values;
  bool layout_ok = false;
};

std::vector<Row> parse_rows(const std::string& text) {
  std::vector<Row> rows;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream tokens(line);
    Row row;
    tokens >> row.label;
    std::string token;
    std::size_t index = 0;
    row.layout_ok = row.label >= 0 && row.label <= 2;
    while (tokens >> token) {
      ++index;
      const std::size_t colon = token.find(':');
      row.layout_ok = row.layout_ok && colon != std::string::npos && token.substr(0, colon) == std::to_string(index);
      row.values.push_back(std::strtof(token.c_str() + colon + 1, nullptr));
    }
    row.layout_ok = row.layout_ok && index == kFeatureCount;
    rows.push_back(row);
  }
  return rows;
}

/// The rows otl dataset should write for frames first..last of a tracking-layout dir, built
/// here from the same public steps (cluster step, extract_batch, match_clusters_to_labels).
/// The rows of frames first <= n < end, computed here frame by frame.
std::vector<Row> expected_rows(const std::string& dir, int first, int end) {
  std::vector<Row> rows;
  auto sequence = otl::kitti::open_tracking_sequence(dir, "0000");
  REQUIRE(sequence.ok());
  for (const otl::kitti::Frame& f : sequence.value().frames) {
    if (f.index < first || f.index >= end) continue;
    otl::cli::ClusterFrameOptions options;
    options.frame = f.cloud_path;
    otl::cli::ClusteredFrame c;
    REQUIRE(otl::cli::cluster_frame("test", options, 1, c) == kExitOk);
    const std::size_t n = c.cluster_count();
    std::vector<float> values(n * kFeatureCount);
    std::vector<otl::Status> status(n);
    const otl::PointView points(c.points.data(), c.points.size());
    otl::features::extract_batch(otl::features::FeatureConfig{}, points,
                                 otl::Span<const std::uint32_t>(c.indices.data(), c.indices.size()),
                                 otl::Span<const std::uint32_t>(c.offsets.data(), c.offsets.size()),
                                 otl::Vec3f::Zero(), otl::Span<float>(values.data(), values.size()),
                                 otl::Span<otl::Status>(status.data(), status.size()));
    const auto truth = otl::kitti::match_clusters_to_labels(points, c.offsets, c.indices, f.labels, *f.calibration);
    for (std::size_t k = 0; k < n; ++k) {
      if (truth[k].class_id < 0 || status[k] != otl::Status::ok) continue;
      Row row;
      row.label = truth[k].class_id;
      row.values.assign(values.begin() + static_cast<std::ptrdiff_t>(k * kFeatureCount),
                        values.begin() + static_cast<std::ptrdiff_t>((k + 1) * kFeatureCount));
      rows.push_back(row);
    }
  }
  return rows;
}

/// A 4-frame generated drive in dir (written once per process).
const std::string& synth_drive() {
  static const ScratchDir dir;
  static const bool written = otl::cli::run_synth({"--out", dir.path(), "--frames", "4", "--seed", "11", "--quiet"}) ==
                              kExitOk;
  REQUIRE(written);
  return dir.path();
}

void check_rows_equal(const std::vector<Row>& got, const std::vector<Row>& want) {
  REQUIRE(got.size() == want.size());
  for (std::size_t r = 0; r < got.size(); ++r) {
    INFO("row " << r);
    CHECK(got[r].layout_ok);
    CHECK(got[r].label == want[r].label);
    CHECK(got[r].values == want[r].values);  // %.9g reads back as the same float
  }
}

using Command = int (*)(const otl::cli::Args&);

/// Runs an otl command in-process and checks its exit code and that its stderr contains `said`.
void check_run(const std::string& stderr_path, Command command, const otl::cli::Args& args, int want,
               const char* said) {
  StderrCapture capture(stderr_path);
  const int code = command(args);
  const std::string message = capture.finish();
  INFO("stderr: " << message);
  CHECK(code == want);
  CHECK(message.find(said) != std::string::npos);
}

}  // namespace

TEST_CASE("otl dataset: a generated drive end to end", "[cli][dataset]") {
  const std::string& drive = synth_drive();
  ScratchDir out;
  const std::string all = out.path() + "/all.libsvm";
  REQUIRE(run_dataset({drive, "--out", all}) == kExitOk);
  const std::vector<Row> rows = parse_rows(read_text(all));
  CHECK(rows.size() >= 10);
  check_rows_equal(rows, expected_rows(drive, 0, 1000));

  // --frames A:B is half-open (A <= n < B, as everywhere in otl) and the per-frame files
  // concatenate to the whole.
  std::string joined;
  for (int f = 0; f < 4; ++f) {
    const std::string one = out.path() + "/f" + std::to_string(f) + ".libsvm";
    const std::string range = std::to_string(f) + ":" + std::to_string(f + 1);
    REQUIRE(run_dataset({drive, "--sequence=0000", "--frames", range, "--out", one}) == kExitOk);
    joined += read_text(one);
  }
  CHECK(joined == read_text(all));
  const std::string middle = out.path() + "/middle.libsvm";
  REQUIRE(run_dataset({drive, "--frames", "1:3", "--out", middle}) == kExitOk);
  check_rows_equal(parse_rows(read_text(middle)), expected_rows(drive, 1, 3));
  // The old spellings (--synth DIR, --tracking DIR) still work and give the same rows.
  const std::string old_spelling = out.path() + "/old.libsvm";
  REQUIRE(run_dataset({"--synth", drive, "--frames", "1:3", "--out", old_spelling}) == kExitOk);
  CHECK(read_text(old_spelling) == read_text(middle));
  REQUIRE(run_dataset({"--tracking", drive, "--frames", "1:3", "--out", old_spelling}) == kExitOk);
  CHECK(read_text(old_spelling) == read_text(middle));

  // The cluster flags reach the cluster step: a larger minimum size can only drop rows.
  const std::string big = out.path() + "/big.libsvm";
  REQUIRE(run_dataset({drive, "--min-points", "200", "--out", big}) == kExitOk);
  CHECK(parse_rows(read_text(big)).size() < rows.size());
  // The reference convention changes the descriptor, not which clusters are matched.
  const std::string reference = out.path() + "/reference.libsvm";
  REQUIRE(run_dataset({drive, "--convention=reference", "--out", reference}) == kExitOk);
  const std::vector<Row> reference_rows = parse_rows(read_text(reference));
  REQUIRE(reference_rows.size() == rows.size());
  bool differs = false;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    CHECK(reference_rows[r].label == rows[r].label);
    differs = differs || reference_rows[r].values != rows[r].values;
  }
  CHECK(differs);
}

TEST_CASE("otl dataset: a bad label file is reported as file:line", "[cli][dataset]") {
  const std::string& drive = synth_drive();
  ScratchDir dir;
  std::filesystem::copy(drive + "/velodyne", dir.path() + "/velodyne", std::filesystem::copy_options::recursive);
  std::filesystem::copy(drive + "/calib", dir.path() + "/calib", std::filesystem::copy_options::recursive);
  const std::string good = read_text(drive + "/label_02/0000.txt");
  const std::string first_line = good.substr(0, good.find('\n') + 1);
  const std::string labels = dir.write("label_02/0000.txt", first_line + "1 7 Bus 0 0 0 1 2 3 4 1 1 1 0 0 9 0\n");
  const std::string out = dir.path() + "/rows.libsvm";
  StderrCapture capture(dir.path() + "/stderr.txt");
  const int code = run_dataset({dir.path(), "--out", out});
  const std::string message = capture.finish();
  CHECK(code == kExitFailure);
  INFO("stderr: " << message);
  CHECK(message.rfind(labels + ":2: ", 0) == 0);
  CHECK(message.find("unknown object type 'Bus'") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(out));

  // No label file at all: the frames have no ground truth.
  std::filesystem::remove(labels);
  StderrCapture capture2(dir.path() + "/stderr2.txt");
  CHECK(run_dataset({dir.path(), "--out", out}) == kExitFailure);
  CHECK(capture2.finish().find("frame 0 has no ground-truth labels") != std::string::npos);
}

TEST_CASE("otl dataset: usage errors and failures", "[cli][dataset]") {
  const std::string& drive = synth_drive();
  ScratchDir dir;
  const std::string out = dir.path() + "/rows.libsvm";
  CHECK(run_dataset({}) == kExitUsage);
  CHECK(run_dataset({"--synth", drive}) == kExitUsage);                                   // no --out
  CHECK(run_dataset({"--out", out}) == kExitUsage);                                       // no input
  CHECK(run_dataset({drive, drive, "--out", out}) == kExitUsage);                         // two inputs
  CHECK(run_dataset({drive, "--out", out, "--layout", "raw"}) == kExitUsage);             // not a dataset layout
  CHECK(run_dataset({"--synth", drive, "--object", drive, "--out", out}) == kExitUsage);  // two sources
  CHECK(run_dataset({"--synth", drive, "--out", out, "frame.bin"}) == kExitUsage);        // positional
  CHECK(run_dataset({"--synth", drive, "--out", out, "--bogus"}) == kExitUsage);
  CHECK(run_dataset({"--synth", drive, "--out", out, "--convention", "pca"}) == kExitUsage);
  CHECK(run_dataset({"--synth", drive, "--out", out, "--frames", "5:3"}) == kExitUsage);
  CHECK(run_dataset({"--synth", drive, "--out", out, "--frames", "3"}) == kExitUsage);
  CHECK(run_dataset({"--synth", drive, "--out", out, "--frames", "-1:3"}) == kExitUsage);
  CHECK(run_dataset({"--synth", drive, "--out", out, "--tolerance", "0"}) == kExitUsage);
  CHECK(run_dataset({"--synth", drive, "--out", out, "--labels-out", "l.bin"}) == kExitUsage);  // cluster's only
  CHECK(run_dataset({"--synth", drive, "--out", out, "--frames", "50:60"}) == kExitFailure);    // no such frames
  CHECK(run_dataset({drive, "--out", out, "--frames", "2:2"}) == kExitFailure);                 // empty range
  CHECK(run_dataset({drive, "--out", out, "--sequence", "0001"}) == kExitFailure);              // no such sequence
  CHECK(run_dataset({"--synth", dir.path() + "/missing", "--out", out}) == kExitFailure);
  CHECK(run_dataset({"--object", drive, "--out", out}) == kExitFailure);  // not an object layout
  CHECK(run_dataset({"--synth", drive, "--out", dir.path() + "/no/such/dir/rows.libsvm"}) == kExitFailure);
  CHECK_FALSE(std::filesystem::exists(out));
}

// Issue 17 item 3: the commands that read input say what is suspicious (warnings through
// kitti::suspicious_*), and --strict makes it exit 1.
TEST_CASE("otl dataset, info, cluster, features, track: suspicious input warns, --strict exits 1", "[cli][dataset][strict]") {
  const std::string& drive = synth_drive();
  ScratchDir dir;
  std::filesystem::copy(drive, dir.path(), std::filesystem::copy_options::recursive);
  // An empty frame (dataset, info: a sequence warning; cluster, features: a cloud warning).
  const std::string empty_frame = dir.path() + "/velodyne/0000/000002.bin";
  std::filesystem::remove(empty_frame);
  dir.write("velodyne/0000/000002.bin", "");
  const std::string out = dir.path() + "/rows.libsvm";
  const auto run = [&](Command command, const otl::cli::Args& args, int want, const char* said) {
    check_run(dir.path() + "/stderr.txt", command, args, want, said);
  };
  run(run_dataset, {"--tracking", dir.path(), "--out", out}, kExitOk, "cloud files are empty (0 points)");
  std::filesystem::remove(out);
  run(run_dataset, {"--tracking", dir.path(), "--out", out, "--strict"}, kExitFailure, "otl dataset: --strict: ");
  CHECK_FALSE(std::filesystem::exists(out));
  run(otl::cli::run_info, {dir.path()}, kExitOk, "cloud files are empty (0 points)");
  run(otl::cli::run_info, {dir.path(), "--strict"}, kExitFailure, "otl info: --strict: 1 warning(s)");
  run(otl::cli::run_cluster, {empty_frame}, kExitOk, "the cloud is empty (0 points)");
  run(otl::cli::run_cluster, {empty_frame, "--strict"}, kExitFailure, "otl cluster: --strict: ");
  run(otl::cli::run_features, {empty_frame, "--strict"}, kExitFailure, "otl features: --strict: ");
  run(otl::cli::run_track, {"--kitti-tracking", dir.path()}, kExitOk, "cloud files are empty (0 points)");
  run(otl::cli::run_track, {"--kitti-tracking", dir.path(), "--strict"}, kExitFailure, "otl track: --strict: 1 warning(s)");
  // Sound input: --strict changes nothing.
  run(otl::cli::run_info, {drive, "--strict"}, kExitOk, "");
  run(otl::cli::run_cluster, {drive + "/velodyne/0000/000000.bin", "--strict"}, kExitOk, "");
}

// Issue 19 item 1: track and dataset take the directories replay takes (a KITTI root too), and a
// sequence that is not there is answered with the ones that are.
TEST_CASE("otl dataset and otl track: a KITTI root as input, a missing sequence names those present", "[cli][dataset]") {
  const std::string& drive = synth_drive();
  ScratchDir dir;
  const std::string root = dir.path() + "/kitti";
  std::filesystem::create_directories(root + "/tracking");
  std::filesystem::copy(drive, root + "/tracking/training", std::filesystem::copy_options::recursive);
  const std::string out = dir.path() + "/rows.libsvm";
  const auto run = [&](Command command, const otl::cli::Args& args, int want, const char* said) {
    check_run(dir.path() + "/stderr.txt", command, args, want, said);
  };
  run(run_dataset, {root, "--out", out, "--quiet"}, kExitOk, "");
  CHECK(read_text(out) == [&] {
    const std::string direct = dir.path() + "/direct.libsvm";
    REQUIRE(run_dataset({drive, "--out", direct, "--quiet"}) == kExitOk);
    return read_text(direct);
  }());
  const std::string present = ": no tracking sequence 0001 found; present: tracking --sequence 0000";
  run(run_dataset, {root, "--out", dir.path() + "/none.libsvm", "--sequence", "0001"}, kExitFailure, present.c_str());
  run(otl::cli::run_track, {root, "--sequence", "0001"}, kExitFailure, present.c_str());
  run(otl::cli::run_track, {root, "--out", dir.path() + "/tracks.txt", "--quiet"}, kExitOk, "");
  CHECK(std::filesystem::file_size(dir.path() + "/tracks.txt") > 0);
}
