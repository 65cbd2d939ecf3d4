// otl cluster: cluster one velodyne frame with otl::cluster and report counts and timings.
// Other tools parse its RESULT line and its --labels-out file; keep both exactly as
// documented in the usage text (commands.cpp) and docs/design/cluster.md.  The crop,
// clustering and rank order live in cluster_frame.cpp (shared with otl features).

#include <cstdint>
#include <cstdio>
#include <string>

#include "cluster_frame.hpp"
#include "command.hpp"

namespace otl::cli {
namespace {

struct ClusterOptions {
  ClusterFrameOptions frame;
  std::string labels_out;
  int repeat = 1;
};

/// Parses args into options; returns -1 on success or the exit code of a usage error.
int parse(const Args& args, ClusterOptions& o) {
  ParsedArgs p;
  const int usage = parse_or_report(spec_of("cluster"), args, p);
  if (usage >= 0) return usage;
  read_cluster_flags(p, o.frame);
  o.labels_out = p.text("--labels-out");
  o.repeat = static_cast<int>(p.integer("--repeat"));
  return check_cluster_flags("cluster", o.frame);
}

void print_histogram(const ClusteredFrame& frame) {
  static const std::uint32_t kEdges[] = {10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000, 25000};
  constexpr std::size_t kBins = sizeof(kEdges) / sizeof(kEdges[0]) + 1;
  std::size_t counts[kBins] = {};
  for (std::size_t r = 0; r < frame.cluster_count(); ++r) {
    std::size_t b = 0;
    while (b + 1 < kBins && frame.cluster_size(r) >= kEdges[b]) ++b;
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

}  // namespace

int run_cluster(const Args& args) {
  ClusterOptions o;
  const int usage = parse(args, o);
  if (usage >= 0) return usage;
  ClusteredFrame frame;
  const int failure = cluster_frame("cluster", o.frame, o.repeat, frame);
  if (failure != kExitOk) return failure;

  const ClusterFrameOptions& f = o.frame;
  const cluster::ClusterStats& s = frame.stats;
  char mode[64];
  std::snprintf(mode, sizeof mode, "tolerance %g m", static_cast<double>(f.config.tolerance_m));
  std::printf("frame %s: %zu points (%zu non-finite)\n", f.frame.c_str(), frame.input_points, frame.non_finite);
  std::printf("%s: %zu points to cluster%s\n", f.paper ? "preprocess paper" : (f.crop ? "crop" : "no crop"),
              frame.points.size(),
              frame.prepare_status == Status::ok
                  ? ""
                  : (std::string(" (") + to_string(frame.prepare_status) + ")").c_str());
  std::printf("method %s, %s, min %u, max %u points: %zu clusters (%u components; dropped %u small, %u large, "
              "%u over capacity, %u volumetric; %u merges)%s%s\n",
              f.config.method == cluster::Method::kdtree ? "kdtree" : "grid", f.config.use_rings ? "rings" : mode,
              f.config.min_points, f.config.max_points, frame.cluster_count(), s.components, s.small_clusters,
              s.large_clusters, s.capacity_clusters, s.volumetric_dropped, s.merges,
              frame.cluster_status == Status::ok ? "" : ", status ",
              frame.cluster_status == Status::ok ? "" : to_string(frame.cluster_status));
  print_histogram(frame);
  std::printf("median of %d run(s): preprocessing %.3f ms, clustering %.3f ms\n", o.repeat, frame.prepare_ms,
              frame.cluster_ms);
  if (!o.labels_out.empty() && !write_labels(o.labels_out, frame.labels)) return kExitFailure;
  std::printf("RESULT clusters=%zu points_in=%zu cluster_ms=%.3f\n", frame.cluster_count(), frame.points.size(),
              frame.cluster_ms);
  return kExitOk;
}

}  // namespace otl::cli
