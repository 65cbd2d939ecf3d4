#pragma once
// The step `otl cluster` defines and other commands reuse (issue 3's contract): the crop /
// cluster flags, reading one velodyne frame, the crop or the paper preprocessing chain,
// clustering, the optional volumetric filter, and the rank order of the kept clusters
// (ordered by their smallest input point index, as in `otl cluster --labels-out`).

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "args.hpp"
#include "command.hpp"
#include "otl/cluster/cluster_set.hpp"
#include "otl/cluster/config.hpp"
#include "otl/core/geometry.hpp"
#include "otl/core/status.hpp"

namespace otl::cli {

/// FRAME.bin and the flags [--method grid|kdtree] [--tolerance 0.5] [--rings] [--min-points 10]
/// [--max-points 25000] [--z-min -1.5] [--max-range 50] [--no-crop] [--preprocess none|paper]
/// [--volumetric] [--strict], with the command defaults of `otl cluster`.
struct ClusterFrameOptions {
  ClusterFrameOptions() {
    config.min_points = 10;
    config.max_points = 25000;
  }
  std::string frame;
  cluster::ClusterConfig config;
  float z_min_m = -1.5F;
  float max_range_m = 50.0F;
  bool crop = true;
  bool paper = false;  ///< --preprocess paper: the full chain instead of the crop
  bool volumetric = false;
  bool strict = false;  ///< --strict: suspicious input (kitti::suspicious_cloud ...) exits 1
};

/// Reads the shared crop / cluster flags (the cluster_flags() group of the command's table)
/// and the one input FRAME.bin from p.
void read_cluster_flags(const ParsedArgs& p, ClusterFrameOptions& o);

/// After all arguments: the KD-tree built in, the parameters valid.  Returns -1 when the
/// options are usable, else the exit code of the reported usage error.
int check_cluster_flags(const char* command_name, const ClusterFrameOptions& o);

/// text as an integer in [lo, hi] (whole string, base 10).
bool parse_count(const std::string& text, long lo, long hi, long& out);

/// One frame after the shared step.  Cluster r (rank r, 0-based) of the kept clusters,
/// ordered by smallest input point index, is points[indices[offsets[r] .. offsets[r + 1])].
struct ClusteredFrame {
  std::size_t input_points = 0;       ///< points in FRAME.bin
  std::size_t non_finite = 0;         ///< of them with a NaN/Inf value
  std::vector<PointXYZI> points;      ///< the points handed to the clusterer
  Status prepare_status = Status::ok;  ///< of the crop / preprocessing
  Status cluster_status = Status::ok;  ///< of the clustering
  cluster::ClusterStats stats;         ///< the clusterer's and volumetric filter's counters
  std::vector<std::uint32_t> offsets;  ///< cluster count + 1 entries
  std::vector<std::uint32_t> indices;  ///< into points, ascending within a cluster
  std::vector<std::uint32_t> first_input_index;  ///< per rank: the smallest input point index
  std::vector<std::int32_t> labels;  ///< per input point: -1 or the rank of its cluster (--labels-out)
  double prepare_ms = 0.0;           ///< median over the runs
  double cluster_ms = 0.0;           ///< median over the runs, volumetric filter included

  std::size_t cluster_count() const { return first_input_index.size(); }
  std::size_t cluster_size(std::size_t rank) const { return offsets[rank + 1] - offsets[rank]; }
};

/// Reads o.frame and runs the shared step `repeat` times (timings are medians; the result
/// is the last run's).  kExitOk, or kExitFailure with the reason on stderr.
int cluster_frame(const char* command_name, const ClusterFrameOptions& o, int repeat, ClusteredFrame& out);

/// Writes labels as little-endian int32, atomically.  False with the reason on stderr.
bool write_labels(const std::string& path, const std::vector<std::int32_t>& labels);

}  // namespace otl::cli
