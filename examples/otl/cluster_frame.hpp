#pragma once
// The step `otl cluster` defines and other commands reuse (issue 3's contract): the crop /
// cluster flags, reading one velodyne frame, the crop or the paper preprocessing chain,
// clustering, the optional volumetric filter, and the rank order of the kept clusters
// (ordered by their smallest input point index, as in `otl cluster --labels-out`).

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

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

/// What parse_cluster_flag did with args[i].
enum class FlagParse {
  taken,      ///< a shared flag (i now points at its value if it has one) or FRAME.bin
  not_mine,   ///< an option the caller must handle (or reject)
  bad_value,  ///< usage error already reported; exit_code holds kExitUsage
};

/// Offers args[i] to the shared parser.  A non-option argument is FRAME.bin (a second one is
/// a usage error).  Usage errors are reported as `otl <command_name>: ...`.
FlagParse parse_cluster_flag(const char* command_name, const Args& args, std::size_t& i, ClusterFrameOptions& o,
                             int& exit_code);

/// After all arguments: FRAME.bin given, the KD-tree built in, the parameters valid.
/// Returns -1 when the options are usable, else the exit code of the reported usage error.
int check_cluster_flags(const char* command_name, const ClusterFrameOptions& o);

/// Parses a command line of FRAME.bin, the shared flags (into frame) and the command's own
/// options: own(i) handles args[i] (advancing i past a value it takes) and returns -1, or the
/// exit code of a usage error it reported (unknown options included).  Returns -1 when the
/// command line is usable, else the exit code.
template <class OwnOption>
int parse_command_line(const char* command_name, const Args& args, ClusterFrameOptions& frame, OwnOption&& own) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    int exit_code = -1;
    const FlagParse shared = parse_cluster_flag(command_name, args, i, frame, exit_code);
    if (shared == FlagParse::not_mine) exit_code = own(i);
    if (exit_code >= 0) return exit_code;
  }
  return check_cluster_flags(command_name, frame);
}

/// args[i + 1] as the value of option args[i]: true and i advanced on success.
bool take_value(const Args& args, std::size_t& i, std::string& value);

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
