#pragma once
// Test support for the cluster tests: an O(n^2) brute-force clusterer with the documented
// semantics (written independently of lib/cluster), a harness that owns the arena and the
// output of a clusterer, and partition helpers.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <numeric>
#include <vector>

#include "otl/cluster/clusterer.hpp"
#include "otl/cluster/preprocess.hpp"
#include "otl/core/geometry.hpp"
#include "otl/core/random.hpp"

namespace otl::cluster::oracle {

using Partition = std::vector<std::vector<std::uint32_t>>;

/// Clusters as index lists, in output order.
inline Partition partition_of(const ClusterSet& set) {
  Partition out;
  for (const Cluster& c : set.clusters()) {
    const auto idx = set.indices(c);
    out.emplace_back(idx.begin(), idx.end());
  }
  return out;
}

struct DisjointSets {
  std::vector<std::uint32_t> parent;
  explicit DisjointSets(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0U); }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  bool unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    parent[std::max(a, b)] = std::min(a, b);
    return true;
  }
};

/// The specification, by brute force: admission, rings, float predicate over all pairs,
/// connected components, size filter, cluster cap, ring merge (double centroids), order by
/// smallest index.
inline Partition brute_force(const std::vector<PointXYZI>& points, const ClusterConfig& config) {
  const std::size_t n = std::min<std::size_t>(points.size(), config.max_input_points);
  std::vector<bool> admitted(n);
  std::vector<std::uint32_t> ring(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const PointXYZI& p = points[i];
    const float m = config.max_abs_coordinate_m;
    admitted[i] = std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::fabs(p.x) <= m &&
                  std::fabs(p.y) <= m && std::fabs(p.z) <= m;
    if (admitted[i] && config.use_rings) {
      const float r = std::sqrt(p.x * p.x + p.y * p.y);
      while (ring[i] < 4 && r >= config.ring_limits_m[ring[i]]) ++ring[i];
    }
  }
  DisjointSets sets(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!admitted[i]) continue;
    const float tol = config.use_rings ? config.ring_tolerances_m[ring[i]] : config.tolerance_m;
    const float tol2 = tol * tol;
    for (std::size_t j = i + 1; j < n; ++j) {
      if (!admitted[j] || ring[j] != ring[i]) continue;
      const float dx = points[i].x - points[j].x;
      const float dy = points[i].y - points[j].y;
      if (dx * dx + dy * dy < tol2) sets.unite(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
    }
  }
  // Components in order of their smallest index; size filter; cap.
  std::vector<std::vector<std::uint32_t>> components(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    if (admitted[i]) components[sets.find(i)].push_back(i);
  }
  Partition pieces;
  for (std::uint32_t i = 0; i < n; ++i) {
    const auto& c = components[i];
    if (c.empty() || c.size() < config.min_points || c.size() > config.max_points) continue;
    if (pieces.size() == config.max_clusters) continue;
    pieces.push_back(c);
  }
  if (!config.use_rings || config.merge_passes == 0) return pieces;
  // Centroid merge: connected components of "centroid distance <= merge distance", passes
  // repeated on the merged groups.
  std::vector<std::vector<std::uint32_t>> groups = pieces;
  const double limit = static_cast<double>(config.merge_distance_m) * static_cast<double>(config.merge_distance_m);
  for (std::uint32_t pass = 0; pass < config.merge_passes; ++pass) {
    std::vector<double> cx(groups.size()), cy(groups.size());
    for (std::size_t g = 0; g < groups.size(); ++g) {
      for (const std::uint32_t i : groups[g]) {
        cx[g] += static_cast<double>(points[i].x);
        cy[g] += static_cast<double>(points[i].y);
      }
      cx[g] /= static_cast<double>(groups[g].size());
      cy[g] /= static_cast<double>(groups[g].size());
    }
    DisjointSets merge(groups.size());
    for (std::size_t a = 0; a < groups.size(); ++a) {
      for (std::size_t b = a + 1; b < groups.size(); ++b) {
        const double dx = cx[a] - cx[b], dy = cy[a] - cy[b];
        if (dx * dx + dy * dy <= limit) merge.unite(static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b));
      }
    }
    std::vector<std::vector<std::uint32_t>> merged(groups.size());
    for (std::uint32_t g = 0; g < groups.size(); ++g) {
      auto& target = merged[merge.find(g)];
      target.insert(target.end(), groups[g].begin(), groups[g].end());
    }
    groups.clear();
    for (auto& g : merged) {
      if (g.empty()) continue;
      std::sort(g.begin(), g.end());
      groups.push_back(g);
    }
    std::sort(groups.begin(), groups.end(), [](const auto& a, const auto& b) { return a.front() < b.front(); });
  }
  return groups;
}

/// A clusterer of the given method with its arena and output.
struct Harness {
  std::unique_ptr<unsigned char[]> buffer;  // uninitialised: the clusterer defines what it reads
  std::unique_ptr<Arena> arena;
  Clusterer clusterer;
  ClusterSet set;
  Status init_status = Status::not_initialized;

  explicit Harness(const ClusterConfig& config, std::size_t out_clusters = 0, std::size_t out_indices = 0) {
    const std::size_t k = out_clusters > 0 ? out_clusters : config.max_clusters;
    const std::size_t m = out_indices > 0 ? out_indices : config.max_input_points;
    const std::size_t bytes = Clusterer::required_bytes(config) + ClusterSet::required_bytes(k, m);
    buffer.reset(new unsigned char[bytes]);
    arena = std::make_unique<Arena>(buffer.get(), bytes);
    init_status = clusterer.init(config, *arena);
    if (init_status == Status::ok) init_status = set.init(*arena, k, m);
  }
  Status run(const std::vector<PointXYZI>& points) {
    return clusterer.cluster(PointView(points.data(), points.size()), set);
  }
};

/// A preprocessor with its arena, output cloud and origin map.
struct PreprocessHarness {
  std::unique_ptr<unsigned char[]> buffer;
  std::unique_ptr<Arena> arena;
  Preprocessor pre;
  BoundedVector<PointXYZI> out;
  std::vector<std::uint32_t> origin;
  Status init_status = Status::not_initialized;

  explicit PreprocessHarness(const PreprocessConfig& config) {
    const std::size_t bytes =
        Preprocessor::required_bytes(config) + Arena::bytes_for<PointXYZI>(config.max_input_points);
    buffer.reset(new unsigned char[bytes]);
    arena = std::make_unique<Arena>(buffer.get(), bytes);
    init_status = pre.init(config, *arena);
    if (init_status == Status::ok) init_status = out.init(*arena, config.max_input_points);
  }
  Status run(const std::vector<PointXYZI>& in) {
    origin.assign(in.size(), 0);
    return pre.run(PointView(in.data(), in.size()), out, Span<std::uint32_t>(origin.data(), origin.size()));
  }
  std::vector<PointXYZI> output() const { return std::vector<PointXYZI>(out.begin(), out.end()); }
};

inline ClusterConfig with_method(ClusterConfig config, Method method) {
  config.method = method;
  return config;
}

inline std::vector<PointXYZI> uniform_cloud(std::uint64_t seed, std::size_t n, float half_extent) {
  Pcg32 rng(seed);
  std::vector<PointXYZI> points(n);
  for (auto& p : points) {
    p = PointXYZI{rng.uniform_float(-half_extent, half_extent), rng.uniform_float(-half_extent, half_extent),
                  rng.uniform_float(-2.0F, 0.0F), rng.uniform_float()};
  }
  return points;
}

}  // namespace otl::cluster::oracle
