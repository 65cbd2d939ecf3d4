// otl cluster: cluster one velodyne frame with otl::cluster and report counts and timings.
// Other tools parse its RESULT line and its --labels-out file; keep both exactly as
// documented in the usage text (commands.cpp) and docs/design/cluster.md.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "otl/cluster/clusterer.hpp"
#include "otl/cluster/preprocess.hpp"
#include "otl/cluster/volumetric.hpp"
#include "otl/kitti/velodyne.hpp"
#include "otl/posix/file.hpp"

namespace otl::cli {
namespace {

struct ClusterOptions {
  std::string frame;
  cluster::ClusterConfig config;
  float z_min_m = -1.5F;
  float max_range_m = 50.0F;
  bool crop = true;
  bool paper = false;
  bool volumetric = false;
  std::string labels_out;
  int repeat = 1;
};

bool parse_float(const std::string& text, float& out) {
  char* end = nullptr;
  const float v = std::strtof(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !std::isfinite(v)) return false;
  out = v;
  return true;
}

bool parse_count(const std::string& text, long lo, long hi, long& out) {
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (end == text.c_str() || *end != '\0' || v < lo || v > hi) return false;
  out = v;
  return true;
}

/// Parses args into options; returns -1 on success or the exit code of a usage error.
int parse(const Args& args, ClusterOptions& o) {
  o.config.min_points = 10;
  o.config.max_points = 25000;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const bool has_value = i + 1 < args.size();
    const std::string value = has_value ? args[i + 1] : std::string();
    long n = 0;
    float f = 0.0F;
    const auto need = [&](bool ok) { return ok ? -1 : usage_error("cluster", "bad or missing value for " + a); };
    int err = -1;
    if (a == "--method") {
      err = need(has_value && (value == "grid" || value == "kdtree"));
      o.config.method = value == "kdtree" ? cluster::Method::kdtree : cluster::Method::grid;
    } else if (a == "--tolerance") {
      err = need(has_value && parse_float(value, f));
      o.config.tolerance_m = f;
    } else if (a == "--min-points") {
      err = need(has_value && parse_count(value, 1, 0x7FFFFFFF, n));
      o.config.min_points = static_cast<std::uint32_t>(n);
    } else if (a == "--max-points") {
      err = need(has_value && parse_count(value, 1, 0x7FFFFFFF, n));
      o.config.max_points = static_cast<std::uint32_t>(n);
    } else if (a == "--z-min") {
      err = need(has_value && parse_float(value, f));
      o.z_min_m = f;
    } else if (a == "--max-range") {
      err = need(has_value && parse_float(value, f) && f > 0.0F);
      o.max_range_m = f;
    } else if (a == "--preprocess") {
      err = need(has_value && (value == "none" || value == "paper"));
      o.paper = value == "paper";
    } else if (a == "--labels-out") {
      err = need(has_value && !value.empty());
      o.labels_out = value;
    } else if (a == "--repeat") {
      err = need(has_value && parse_count(value, 1, 100000, n));
      o.repeat = static_cast<int>(n);
    } else if (a == "--rings" || a == "--no-crop" || a == "--volumetric") {
      o.config.use_rings = o.config.use_rings || a == "--rings";
      o.crop = o.crop && a != "--no-crop";
      o.volumetric = o.volumetric || a == "--volumetric";
      continue;
    } else if (a.size() > 1 && a[0] == '-') {
      return usage_error("cluster", "unknown option " + a);
    } else {
      if (!o.frame.empty()) return usage_error("cluster", "expected one FRAME.bin");
      o.frame = a;
      continue;
    }
    if (err >= 0) return err;
    ++i;  // consumed the value
  }
  if (o.frame.empty()) return usage_error("cluster", "expected one FRAME.bin");
  if (o.config.method == cluster::Method::kdtree && !cluster::kdtree_available()) {
    return usage_error("cluster", "--method kdtree: this build has no KD-tree (OTL_ENABLE_KDTREE=OFF)");
  }
  if (o.config.validate() != Status::ok) {
    return usage_error("cluster", "invalid clustering parameters (tolerance in [0.001, 100] m, min-points <= max-points)");
  }
  return -1;
}

double median_ms(std::vector<double> ms) {
  std::sort(ms.begin(), ms.end());
  return ms.empty() ? 0.0 : ms[ms.size() / 2];
}

template <class Fn>
double time_ms(Fn&& fn) {
  const auto start = std::chrono::steady_clock::now();
  fn();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

/// The points handed to the clusterer and, for each, the input point it stands for; with
/// the paper chain origin maps every input point to its output point (or kRemoved).
struct Prepared {
  std::vector<PointXYZI> points;
  std::vector<std::uint32_t> origin;  // per input point: index in points, or kRemoved
};

class Preparation {
 public:
  explicit Preparation(const ClusterOptions& o) : o_(o) {
    if (!o.paper) return;
    const cluster::PreprocessConfig config = cluster::PreprocessConfig::paper();
    bytes_ = cluster::Preprocessor::required_bytes(config) + Arena::bytes_for<PointXYZI>(config.max_input_points);
    buffer_.reset(new unsigned char[bytes_]);
    arena_ = std::make_unique<Arena>(buffer_.get(), bytes_);
    pre_.init(config, *arena_);
    out_.init(*arena_, config.max_input_points);
  }

  Status run(const std::vector<PointXYZI>& in, Prepared& p) {
    p.origin.assign(in.size(), cluster::kRemoved);
    p.points.clear();
    if (o_.paper) {
      const Status s = pre_.run(PointView(in.data(), in.size()), out_, Span<std::uint32_t>(p.origin.data(), p.origin.size()));
      p.points.assign(out_.begin(), out_.end());
      return s;
    }
    const float r2 = o_.max_range_m * o_.max_range_m;
    for (std::size_t i = 0; i < in.size(); ++i) {
      const PointXYZI& q = in[i];
      if (o_.crop && !(is_finite(q) && q.z >= o_.z_min_m && !(q.x * q.x + q.y * q.y > r2))) continue;
      p.origin[i] = static_cast<std::uint32_t>(p.points.size());
      p.points.push_back(q);
    }
    return Status::ok;
  }

 private:
  const ClusterOptions& o_;
  std::size_t bytes_ = 0;
  std::unique_ptr<unsigned char[]> buffer_;
  std::unique_ptr<Arena> arena_;
  cluster::Preprocessor pre_;
  BoundedVector<PointXYZI> out_;
};

void print_histogram(const cluster::ClusterSet& set) {
  static const std::uint32_t kEdges[] = {10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000, 25000};
  constexpr std::size_t kBins = sizeof(kEdges) / sizeof(kEdges[0]) + 1;
  std::size_t counts[kBins] = {};
  for (const cluster::Cluster& c : set.clusters()) {
    std::size_t b = 0;
    while (b + 1 < kBins && c.count >= kEdges[b]) ++b;
    ++counts[b];
  }
  std::printf("cluster sizes (points):\n");
  for (std::size_t b = 0; b < kBins; ++b) {
    if (counts[b] == 0) continue;
    if (b == 0) std::printf("  %8s < %-6u %zu\n", "", kEdges[0], counts[b]);
    else if (b + 1 == kBins) std::printf("  %8s >= %-5u %zu\n", "", kEdges[b - 1], counts[b]);
    else std::printf("  %6u .. %-6u %zu\n", kEdges[b - 1], kEdges[b] - 1, counts[b]);
  }
}

/// One int32 per input point: -1, or the rank of its cluster among the kept clusters ordered
/// by their smallest input point index.
bool write_labels(const std::string& path, const Prepared& p, const cluster::ClusterSet& set, std::size_t input_points) {
  std::vector<std::int32_t> cluster_of_point(p.points.size(), -1);
  for (std::size_t k = 0; k < set.size(); ++k) {
    for (const std::uint32_t i : set.indices(set[k])) cluster_of_point[i] = static_cast<std::int32_t>(k);
  }
  std::vector<std::uint32_t> smallest(set.size(), 0xFFFFFFFFU);
  for (std::size_t i = 0; i < input_points; ++i) {
    if (p.origin[i] == cluster::kRemoved || cluster_of_point[p.origin[i]] < 0) continue;
    auto& s = smallest[static_cast<std::size_t>(cluster_of_point[p.origin[i]])];
    s = std::min(s, static_cast<std::uint32_t>(i));
  }
  std::vector<std::size_t> order(set.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return smallest[a] < smallest[b]; });
  std::vector<std::int32_t> rank(set.size());
  for (std::size_t r = 0; r < order.size(); ++r) rank[order[r]] = static_cast<std::int32_t>(r);
  std::vector<std::uint8_t> bytes(4 * input_points);
  for (std::size_t i = 0; i < input_points; ++i) {
    std::int32_t label = -1;
    if (p.origin[i] != cluster::kRemoved && cluster_of_point[p.origin[i]] >= 0) {
      label = rank[static_cast<std::size_t>(cluster_of_point[p.origin[i]])];
    }
    const auto u = static_cast<std::uint32_t>(label);
    for (int b = 0; b < 4; ++b) bytes[4 * i + static_cast<std::size_t>(b)] = static_cast<std::uint8_t>(u >> (8 * b));
  }
  std::string error;
  if (!posix::write_file_atomic(path, bytes.data(), bytes.size(), error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return false;
  }
  return true;
}

}  // namespace

int run_cluster(const Args& args) {
  ClusterOptions o;
  const int usage = parse(args, o);
  if (usage >= 0) return usage;
  auto cloud = kitti::read_velodyne(o.frame);
  if (!cloud) {
    std::fprintf(stderr, "%s\n", cloud.error().message.c_str());
    return kExitFailure;
  }
  const std::vector<PointXYZI>& input = cloud.value().points;

  const std::size_t bytes = cluster::Clusterer::required_bytes(o.config) +
                            cluster::ClusterSet::required_bytes(o.config.max_clusters, o.config.max_input_points);
  std::unique_ptr<unsigned char[]> buffer(new unsigned char[bytes]);
  Arena arena(buffer.get(), bytes);
  cluster::Clusterer clusterer;
  cluster::ClusterSet set;
  if (clusterer.init(o.config, arena) != Status::ok ||
      set.init(arena, o.config.max_clusters, o.config.max_input_points) != Status::ok) {
    std::fprintf(stderr, "otl cluster: clusterer initialisation failed\n");
    return kExitFailure;
  }
  Preparation preparation(o);
  Prepared prepared;
  std::vector<double> prepare_ms, cluster_ms;
  Status prepare_status = Status::ok, cluster_status = Status::ok;
  for (int r = 0; r < o.repeat; ++r) {
    prepare_ms.push_back(time_ms([&] { prepare_status = preparation.run(input, prepared); }));
    cluster_ms.push_back(time_ms([&] {
      cluster_status = clusterer.cluster(PointView(prepared.points.data(), prepared.points.size()), set);
      if (o.volumetric) cluster::apply_volumetric_filter(cluster::VolumetricConfig{}, set);
    }));
  }
  const cluster::ClusterStats& s = set.stats();
  char mode[64];
  std::snprintf(mode, sizeof mode, "tolerance %g m", static_cast<double>(o.config.tolerance_m));
  std::printf("frame %s: %zu points (%zu non-finite)\n", o.frame.c_str(), input.size(), cloud.value().non_finite);
  std::printf("%s: %zu points to cluster%s\n", o.paper ? "preprocess paper" : (o.crop ? "crop" : "no crop"),
              prepared.points.size(), prepare_status == Status::ok ? "" : (std::string(" (") + to_string(prepare_status) + ")").c_str());
  std::printf("method %s, %s, min %u, max %u points: %zu clusters (%u components; dropped %u small, %u large, "
              "%u over capacity, %u volumetric; %u merges)%s%s\n",
              o.config.method == cluster::Method::kdtree ? "kdtree" : "grid",
              o.config.use_rings ? "rings" : mode,
              o.config.min_points, o.config.max_points, set.size(), s.components, s.small_clusters, s.large_clusters,
              s.capacity_clusters, s.volumetric_dropped, s.merges, cluster_status == Status::ok ? "" : ", status ",
              cluster_status == Status::ok ? "" : to_string(cluster_status));
  print_histogram(set);
  std::printf("median of %d run(s): preprocessing %.3f ms, clustering %.3f ms\n", o.repeat, median_ms(prepare_ms),
              median_ms(cluster_ms));
  if (!o.labels_out.empty() && !write_labels(o.labels_out, prepared, set, input.size())) return kExitFailure;
  std::printf("RESULT clusters=%zu points_in=%zu cluster_ms=%.3f\n", set.size(), prepared.points.size(),
              median_ms(cluster_ms));
  return kExitOk;
}

}  // namespace otl::cli
