// The shared step of `otl cluster` and `otl features` (cluster_frame.hpp).  The output of
// `otl cluster` (its RESULT line and --labels-out bytes) depends on every line here: keep it
// exactly as documented in docs/design/cluster.md.

#include "cluster_frame.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "otl/cluster/clusterer.hpp"
#include "otl/cluster/preprocess.hpp"
#include "otl/cluster/volumetric.hpp"
#include "otl/core/arena.hpp"
#include "otl/kitti/suspicious.hpp"
#include "otl/kitti/velodyne.hpp"
#include "otl/posix/file.hpp"

namespace otl::cli {
namespace {

bool parse_float(const std::string& text, float& out) {
  char* end = nullptr;
  const float v = std::strtof(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !std::isfinite(v)) return false;
  out = v;
  return true;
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

/// The points handed to the clusterer and, for each input point, the point it became
/// (with the paper chain several input points share one voxel point) or kRemoved.
struct Prepared {
  std::vector<PointXYZI> points;
  std::vector<std::uint32_t> origin;
};

/// The crop, or the paper preprocessing chain with its arena.
class Preparation {
 public:
  explicit Preparation(const ClusterFrameOptions& o) : o_(o) {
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
  const ClusterFrameOptions& o_;
  std::size_t bytes_ = 0;
  std::unique_ptr<unsigned char[]> buffer_;
  std::unique_ptr<Arena> arena_;
  cluster::Preprocessor pre_;
  BoundedVector<PointXYZI> out_;
};

/// Fills the rank-ordered clusters and per-input-point labels of out from the clusterer's
/// set: kept clusters ordered by their smallest input point index.
void rank_clusters(const Prepared& p, const cluster::ClusterSet& set, ClusteredFrame& out) {
  std::vector<std::int32_t> cluster_of_point(p.points.size(), -1);
  for (std::size_t k = 0; k < set.size(); ++k) {
    for (const std::uint32_t i : set.indices(set[k])) cluster_of_point[i] = static_cast<std::int32_t>(k);
  }
  const std::size_t input_points = p.origin.size();
  std::vector<std::uint32_t> smallest(set.size(), 0xFFFFFFFFU);
  for (std::size_t i = 0; i < input_points; ++i) {
    if (p.origin[i] == cluster::kRemoved || cluster_of_point[p.origin[i]] < 0) continue;
    auto& s = smallest[static_cast<std::size_t>(cluster_of_point[p.origin[i]])];
    s = std::min(s, static_cast<std::uint32_t>(i));
  }
  std::vector<std::size_t> order(set.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return smallest[a] < smallest[b]; });
  std::vector<std::int32_t> rank(set.size());
  out.offsets.assign(1, 0);
  out.indices.clear();
  out.first_input_index.clear();
  for (std::size_t r = 0; r < order.size(); ++r) {
    rank[order[r]] = static_cast<std::int32_t>(r);
    const Span<const std::uint32_t> members = set.indices(set[order[r]]);
    out.indices.insert(out.indices.end(), members.begin(), members.end());
    out.offsets.push_back(static_cast<std::uint32_t>(out.indices.size()));
    out.first_input_index.push_back(smallest[order[r]]);
  }
  out.labels.assign(input_points, -1);
  for (std::size_t i = 0; i < input_points; ++i) {
    if (p.origin[i] != cluster::kRemoved && cluster_of_point[p.origin[i]] >= 0) {
      out.labels[i] = rank[static_cast<std::size_t>(cluster_of_point[p.origin[i]])];
    }
  }
}

}  // namespace

bool parse_count(const std::string& text, long lo, long hi, long& out) {
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (end == text.c_str() || *end != '\0' || v < lo || v > hi) return false;
  out = v;
  return true;
}

void read_cluster_flags(const ParsedArgs& p, ClusterFrameOptions& o) {
  if (!p.inputs.empty()) o.frame = p.inputs.front();
  o.config.method = p.text("--method") == "kdtree" ? cluster::Method::kdtree : cluster::Method::grid;
  o.config.use_rings = p.has("--rings");
  o.config.min_points = static_cast<std::uint32_t>(p.integer("--min-points"));
  o.config.max_points = static_cast<std::uint32_t>(p.integer("--max-points"));
  // Read as floats from the text, exactly as before the table (the cluster fingerprints).
  parse_float(p.text("--tolerance"), o.config.tolerance_m);
  parse_float(p.text("--z-min"), o.z_min_m);
  parse_float(p.text("--max-range"), o.max_range_m);
  o.crop = !p.has("--no-crop");
  o.paper = p.text("--preprocess") == "paper";
  o.volumetric = p.has("--volumetric");
  o.strict = p.has("--strict");
}

int check_cluster_flags(const char* command_name, const ClusterFrameOptions& o) {
  if (o.config.method == cluster::Method::kdtree && !cluster::kdtree_available()) {
    return usage_error(command_name, "--method kdtree: this build has no KD-tree (OTL_ENABLE_KDTREE=OFF)");
  }
  if (o.config.validate() != Status::ok) {
    return usage_error(command_name,
                       "invalid clustering parameters (tolerance in [0.001, 100] m, min-points <= max-points)");
  }
  return -1;
}

int cluster_frame(const char* command_name, const ClusterFrameOptions& o, int repeat, ClusteredFrame& out) {
  auto cloud = kitti::read_velodyne(o.frame);
  if (!cloud) {
    std::fprintf(stderr, "%s\n", cloud.error().message.c_str());
    return kExitFailure;
  }
  if (!kitti::report_suspicious(command_name, kitti::suspicious_cloud(cloud.value(), o.frame), o.strict)) {
    return kExitFailure;
  }
  const std::vector<PointXYZI>& input = cloud.value().points;
  out.input_points = input.size();
  out.non_finite = cloud.value().non_finite;

  const std::size_t bytes = cluster::Clusterer::required_bytes(o.config) +
                            cluster::ClusterSet::required_bytes(o.config.max_clusters, o.config.max_input_points);
  std::unique_ptr<unsigned char[]> buffer(new unsigned char[bytes]);
  Arena arena(buffer.get(), bytes);
  cluster::Clusterer clusterer;
  cluster::ClusterSet set;
  if (clusterer.init(o.config, arena) != Status::ok ||
      set.init(arena, o.config.max_clusters, o.config.max_input_points) != Status::ok) {
    std::fprintf(stderr, "otl %s: clusterer initialisation failed\n", command_name);
    return kExitFailure;
  }
  Preparation preparation(o);
  Prepared prepared;
  std::vector<double> prepare_ms, cluster_ms;
  for (int r = 0; r < repeat; ++r) {
    prepare_ms.push_back(time_ms([&] { out.prepare_status = preparation.run(input, prepared); }));
    cluster_ms.push_back(time_ms([&] {
      out.cluster_status = clusterer.cluster(PointView(prepared.points.data(), prepared.points.size()), set);
      if (o.volumetric) cluster::apply_volumetric_filter(cluster::VolumetricConfig{}, set);
    }));
  }
  out.prepare_ms = median_ms(prepare_ms);
  out.cluster_ms = median_ms(cluster_ms);
  out.stats = set.stats();
  rank_clusters(prepared, set, out);
  out.points = std::move(prepared.points);
  return kExitOk;
}

bool write_labels(const std::string& path, const std::vector<std::int32_t>& labels) {
  std::vector<std::uint8_t> bytes(4 * labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const auto u = static_cast<std::uint32_t>(labels[i]);
    for (int b = 0; b < 4; ++b) bytes[4 * i + static_cast<std::size_t>(b)] = static_cast<std::uint8_t>(u >> (8 * b));
  }
  std::string error;
  if (!posix::write_file_atomic(path, bytes.data(), bytes.size(), error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return false;
  }
  return true;
}

}  // namespace otl::cli
