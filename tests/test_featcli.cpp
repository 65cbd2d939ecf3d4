// `otl features` (examples/otl/cmd_features.cpp) run in-process next to `otl cluster`: one row
// per kept cluster in the rank order of `otl cluster --labels-out`, the exact CSV header and
// LIBSVM layout, exit codes, and finite values on a real frame (skipped without the data).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cluster_frame.hpp"
#include "command.hpp"
#include "otl/features/feature_layout.hpp"
#include "test_kitti_support.hpp"

namespace {

using otl::cli::Args;
using otl::features::kFeatureCount;
using otl::kitti::test::ScratchDir;

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, separator)) parts.push_back(part);
  return parts;
}

/// The whole token as a double; false when it is not a number.
bool parse_number(const std::string& token, double& value) {
  char* end = nullptr;
  value = std::strtod(token.c_str(), &end);
  return !token.empty() && *end == '\0';
}

std::vector<std::int32_t> read_labels(const std::string& path) {
  const std::string bytes = read_text(path);
  std::vector<std::int32_t> labels(bytes.size() / 4);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    std::uint32_t u = 0;
    for (int b = 0; b < 4; ++b) {
      u |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[4 * i + static_cast<std::size_t>(b)]))
           << (8 * b);
    }
    labels[i] = static_cast<std::int32_t>(u);
  }
  return labels;
}

/// A parsed feature file: one row of kFeatureCount values per cluster.
struct Rows {
  std::vector<std::vector<double>> values;
  bool layout_ok = true;  ///< every row had the expected columns / indices and label
};

/// CSV: header rank,f1,...,f61 (checked by the caller), then "r,v1,...,v61" with r = row number.
Rows parse_csv(const std::string& text) {
  Rows rows;
  const std::vector<std::string> lines = split(text, '\n');
  for (std::size_t l = 1; l < lines.size(); ++l) {
    const std::vector<std::string> fields = split(lines[l], ',');
    double rank = -1.0;
    if (fields.size() != kFeatureCount + 1 || !parse_number(fields[0], rank) ||
        rank != static_cast<double>(l - 1)) {
      rows.layout_ok = false;
      continue;
    }
    std::vector<double> values(kFeatureCount);
    for (std::size_t j = 0; j < kFeatureCount; ++j) rows.layout_ok &= parse_number(fields[j + 1], values[j]);
    rows.values.push_back(values);
  }
  return rows;
}

/// LIBSVM: "-1 1:v1 2:v2 ... 61:v61".
Rows parse_libsvm(const std::string& text) {
  Rows rows;
  for (const std::string& line : split(text, '\n')) {
    const std::vector<std::string> tokens = split(line, ' ');
    if (tokens.size() != kFeatureCount + 1 || tokens[0] != "-1") {
      rows.layout_ok = false;
      continue;
    }
    std::vector<double> values(kFeatureCount);
    for (std::size_t j = 0; j < kFeatureCount; ++j) {
      const std::string prefix = std::to_string(j + 1) + ":";
      const std::string& token = tokens[j + 1];
      rows.layout_ok &= token.compare(0, prefix.size(), prefix) == 0 &&
                        parse_number(token.substr(prefix.size()), values[j]);
    }
    rows.values.push_back(values);
  }
  return rows;
}

std::string expected_header() {
  std::string header = "rank";
  for (std::size_t j = 1; j <= kFeatureCount; ++j) header += ",f" + std::to_string(j);
  return header;
}

Args with(Args args, const Args& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

/// Points of each non-negative label, by label.
std::map<std::int32_t, std::size_t> label_counts(const std::vector<std::int32_t>& labels) {
  std::map<std::int32_t, std::size_t> counts;
  for (const std::int32_t label : labels) {
    if (label >= 0) ++counts[label];
  }
  return counts;
}

/// Runs otl cluster --labels-out with the crop/cluster flags and otl features --csv and --libsvm
/// with the same flags plus feature_flags on frame and checks the rows against the labels.  When each clustered point is one input point (no
/// paper preprocessing) f1 of row r must equal the number of points labelled r.
void check_rows_follow_labels(const std::string& frame, const Args& flags, const Args& feature_flags,
                              const std::string& dir, bool one_point_per_input_point) {
  const std::string labels_path = dir + "/labels.bin", csv_path = dir + "/rows.csv",
                    libsvm_path = dir + "/rows.libsvm";
  REQUIRE(otl::cli::run_cluster(with({frame, "--labels-out", labels_path}, flags)) == otl::cli::kExitOk);
  REQUIRE(otl::cli::run_features(with(with({frame, "--csv", csv_path}, flags), feature_flags)) == otl::cli::kExitOk);
  REQUIRE(otl::cli::run_features(with(with({frame, "--libsvm", libsvm_path}, flags), feature_flags)) == otl::cli::kExitOk);

  const std::vector<std::int32_t> labels = read_labels(labels_path);
  const std::map<std::int32_t, std::size_t> counts = label_counts(labels);
  // The kept clusters of the shared step with the same flags.
  otl::cli::ClusterFrameOptions options;
  otl::cli::ParsedArgs parsed;
  REQUIRE(otl::cli::parse_or_report(otl::cli::spec_of("features"), with({frame}, flags), parsed) == -1);
  otl::cli::read_cluster_flags(parsed, options);
  REQUIRE(otl::cli::check_cluster_flags("features", options) == -1);
  otl::cli::ClusteredFrame clustered;
  REQUIRE(otl::cli::cluster_frame("features", options, 1, clustered) == otl::cli::kExitOk);
  CHECK(clustered.labels == labels);
  CHECK(clustered.cluster_count() == counts.size());
  const std::string csv_text = read_text(csv_path);
  REQUIRE(csv_text.substr(0, csv_text.find('\n')) == expected_header());
  const Rows csv = parse_csv(csv_text);
  const Rows libsvm = parse_libsvm(read_text(libsvm_path));
  CHECK(csv.layout_ok);
  CHECK(libsvm.layout_ok);
  REQUIRE(!counts.empty());
  // Labels are exactly 0..K-1, K = the number of rows of either file.
  CHECK(counts.begin()->first == 0);
  CHECK(counts.rbegin()->first == static_cast<std::int32_t>(counts.size()) - 1);
  REQUIRE(csv.values.size() == counts.size());
  REQUIRE(libsvm.values.size() == counts.size());
  CHECK(csv.values == libsvm.values);
  for (std::size_t r = 0; r < csv.values.size(); ++r) {
    INFO("rank " << r);
    for (const double v : csv.values[r]) CHECK(std::isfinite(v));
    if (one_point_per_input_point) {
      CHECK(csv.values[r][otl::features::kIndexNumPoints] ==
            static_cast<double>(counts.at(static_cast<std::int32_t>(r))));
    }
  }
}

/// Writes a KITTI velodyne file (x, y, z, intensity as little-endian float32).
std::string write_frame(const ScratchDir& dir, const std::vector<otl::PointXYZI>& points) {
  std::string bytes(points.size() * 16, '\0');
  for (std::size_t i = 0; i < points.size(); ++i) {
    const float v[4] = {points[i].x, points[i].y, points[i].z, points[i].intensity};
    std::memcpy(&bytes[16 * i], v, sizeof v);  // the test hosts are little-endian
  }
  return dir.write("frame.bin", bytes);
}

}  // namespace

TEST_CASE("otl features: usage errors exit 2, an unreadable frame exits 1", "[featcli]") {
  CHECK(otl::cli::run_features({}) == otl::cli::kExitUsage);
  CHECK(otl::cli::run_features({"--bogus", "x.bin"}) == otl::cli::kExitUsage);
  CHECK(otl::cli::run_features({"a.bin", "b.bin"}) == otl::cli::kExitUsage);
  CHECK(otl::cli::run_features({"x.bin", "--convention", "pca"}) == otl::cli::kExitUsage);
  CHECK(otl::cli::run_features({"x.bin", "--convention"}) == otl::cli::kExitUsage);
  CHECK(otl::cli::run_features({"x.bin", "--csv", "a.csv", "--libsvm", "b.libsvm"}) == otl::cli::kExitUsage);
  CHECK(otl::cli::run_features({"x.bin", "--tolerance", "0"}) == otl::cli::kExitUsage);
  CHECK(otl::cli::run_features({"x.bin", "--labels-out", "l.bin"}) == otl::cli::kExitUsage);  // cluster's only
  CHECK(otl::cli::run_features({"/nonexistent/000000.bin"}) == otl::cli::kExitFailure);
  ScratchDir dir;
  const std::string frame = dir.write("frame.bin", std::string(16 * 20, '\0'));
  CHECK(otl::cli::run_features({frame, "--csv", dir.path() + "/no/such/dir/rows.csv"}) == otl::cli::kExitFailure);
}

TEST_CASE("otl features: rows follow the rank order of otl cluster --labels-out (hand-made frame)", "[featcli]") {
  // Three clumps far apart; in file order the 20-point clump starts first, then the 12-point
  // one, then the 30-point one, with the clumps' points interleaved afterwards: ranks 0, 1, 2
  // must hold 20, 12 and 30 points whatever order the clusterer emits them in.
  const std::size_t sizes[3] = {20, 12, 30};
  const float centre_x[3] = {10.0F, 0.0F, -10.0F};  // file order is the reverse of x order
  const float centre_y[3] = {0.0F, 10.0F, 0.0F};
  std::vector<otl::PointXYZI> points;
  std::size_t emitted[3] = {0, 0, 0};
  const std::size_t pattern[] = {0, 1, 2, 2, 1, 0, 2};
  for (std::size_t step = 0; points.size() < 62; ++step) {
    const std::size_t c = pattern[step % (sizeof(pattern) / sizeof(pattern[0]))];
    if (emitted[c] == sizes[c]) continue;
    const std::size_t k = emitted[c]++;
    otl::PointXYZI p;
    p.x = centre_x[c] + 0.05F * static_cast<float>(k % 5);
    p.y = centre_y[c] + 0.05F * static_cast<float>(k / 5 % 3);
    p.z = -1.0F + 0.1F * static_cast<float>(k % 7);
    p.intensity = 0.01F * static_cast<float>(k);
    points.push_back(p);
  }
  ScratchDir dir;
  const std::string frame = write_frame(dir, points);

  otl::cli::ClusterFrameOptions options;
  options.frame = frame;
  otl::cli::ClusteredFrame clustered;
  REQUIRE(otl::cli::cluster_frame("features", options, 1, clustered) == otl::cli::kExitOk);
  REQUIRE(clustered.cluster_count() == 3);
  for (std::size_t r = 0; r < 3; ++r) {
    CHECK(clustered.cluster_size(r) == sizes[r]);
    CHECK(clustered.first_input_index[r] == r);
    CHECK(clustered.labels[clustered.first_input_index[r]] == static_cast<std::int32_t>(r));
  }
  check_rows_follow_labels(frame, {}, {}, dir.path(), true);
  check_rows_follow_labels(frame, {"--method", "kdtree"}, {"--convention", "reference"}, dir.path(), true);
}

TEST_CASE("otl features: one row per kept cluster on the otl write-sample frame", "[featcli]") {
  ScratchDir dir;
  REQUIRE(otl::cli::run_write_sample({dir.path() + "/sample"}) == otl::cli::kExitOk);
  const std::string frame = dir.path() + "/sample/velodyne/0000/000000.bin";
  check_rows_follow_labels(frame, {"--z-min", "-10"}, {}, dir.path(), true);
  check_rows_follow_labels(frame, {"--z-min", "-10"}, {"--convention", "reference"}, dir.path(), true);
}

TEST_CASE("otl features: a cluster below the descriptor's 5 points gets a row of zeros", "[featcli]") {
  // A 4-point clump (kept with --min-points 3) and a 10-point one.
  std::vector<otl::PointXYZI> points;
  for (std::size_t k = 0; k < 14; ++k) {
    otl::PointXYZI p;
    const bool small = k < 4;
    p.x = (small ? 5.0F : -5.0F) + 0.05F * static_cast<float>(k % 3);
    p.y = 0.07F * static_cast<float>(k % 2);
    p.z = -1.0F + 0.1F * static_cast<float>(k);
    p.intensity = 0.5F;
    points.push_back(p);
  }
  ScratchDir dir;
  const std::string frame = write_frame(dir, points);
  const std::string csv_path = dir.path() + "/rows.csv";
  REQUIRE(otl::cli::run_features({frame, "--min-points", "3", "--csv", csv_path}) == otl::cli::kExitOk);
  const Rows rows = parse_csv(read_text(csv_path));
  CHECK(rows.layout_ok);
  REQUIRE(rows.values.size() == 2);
  CHECK(rows.values[0] == std::vector<double>(kFeatureCount, 0.0));
  CHECK(rows.values[1][otl::features::kIndexNumPoints] == 10.0);
}

TEST_CASE("otl features: real frame 0000/000100, every value finite, rows follow the labels", "[featcli]") {
  OTL_KITTI_DATA_OR_SKIP(data);
  const std::string frame = data + "/tracking/training/velodyne/0000/000100.bin";
  ScratchDir dir;
  const Args paper_chain = {"--preprocess", "paper", "--rings", "--volumetric"};
  for (const char* convention : {"paper", "reference"}) {
    INFO("convention " << convention);
    check_rows_follow_labels(frame, {}, {"--convention", convention}, dir.path(), true);
    check_rows_follow_labels(frame, paper_chain, {"--convention", convention}, dir.path(), false);
  }
}
