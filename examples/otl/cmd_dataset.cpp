// otl dataset: a labelled LIBSVM stream from the clusters of KITTI(-format) frames.  Every
// frame goes through the `otl cluster` step (cluster_frame.hpp), the 61-float descriptor
// (otl::features::extract_batch) and the ground-truth matching (otl::kitti ground_truth.hpp);
// each cluster matched to a car, pedestrian or cyclist box becomes one row "class 1:v .. 61:v".

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "cluster_frame.hpp"
#include "command.hpp"
#include "otl/features/extractor.hpp"
#include "otl/features/feature_layout.hpp"
#include "otl/kitti/ground_truth.hpp"
#include "otl/kitti/suspicious.hpp"
#include "otl/kitti/dataset.hpp"
#include "otl/kitti/sequence.hpp"
#include "otl/posix/file.hpp"

namespace otl::cli {
namespace {

constexpr const char* kName = "dataset";

struct DatasetOptions {
  ClusterFrameOptions frame;
  features::FeatureConfig features;
  bool object = false;  ///< a KITTI object training dir (else the tracking layout: KITTI or otl synth)
  std::string dir;
  std::string sequence = "0000";
  std::string out;
  bool has_frames = false;  ///< --frames A:B: frames A <= n < B
  long long first_frame = 0;
  long long end_frame = 0;
};

/// --layout auto: an object training dir has label_2/ (a tracking one label_02/).
bool looks_like_object_dir(const std::string& dir) {
  std::error_code ec;
  return std::filesystem::is_directory(dir + "/label_2", ec) && !std::filesystem::is_directory(dir + "/label_02", ec);
}

/// Parses args into o; returns -1 when usable, else the exit code of the reported usage error.
int parse(const Args& args, DatasetOptions& o) {
  ParsedArgs p;
  const int usage = parse_or_report(spec_of(kName), args, p);
  if (usage >= 0) return usage;
  read_cluster_flags(p, o.frame);
  o.dir = p.inputs.front();
  const std::string layout = p.text("--layout");
  o.object = layout == "object" || (layout == "auto" && looks_like_object_dir(o.dir));
  o.sequence = p.text("--sequence");
  o.out = p.text("--out");
  o.has_frames = p.range("--frames", o.first_frame, o.end_frame);
  o.features.convention = p.text("--convention") == "paper" ? features::Convention::paper : features::Convention::reference;
  if (o.out.empty()) return usage_error(kName, "missing --out FILE.libsvm");
  return check_cluster_flags(kName, o.frame);
}

/// What the command did, per frame summed.
struct Counts {
  std::size_t frames = 0;
  std::size_t clusters = 0;
  std::size_t rows[kitti::kLearningClassCount] = {0, 0, 0};
  std::size_t ignored = 0;        ///< matched a Truck/Tram/Misc box
  std::size_t unmatched = 0;      ///< no box
  std::size_t not_described = 0;  ///< matched to a class, but the descriptor refused the cluster

  std::size_t total_rows() const { return rows[0] + rows[1] + rows[2]; }
};

/// Nine significant digits: the text reads back as the same float (-0 is written as 0).
void append_row(std::string& text, std::int32_t class_id, const float* values) {
  char buffer[40];
  text += std::to_string(class_id);
  for (std::size_t j = 0; j < features::kFeatureCount; ++j) {
    const float v = values[j];
    std::snprintf(buffer, sizeof buffer, " %zu:%.9g", features::libsvm_index(j), v == 0.0F ? 0.0 : static_cast<double>(v));
    text += buffer;
  }
  text += '\n';
}

/// Clusters, describes and matches one frame, appending its rows.  kExitOk or kExitFailure.
int add_frame(const DatasetOptions& o, const kitti::Frame& f, std::string& text, Counts& counts) {
  ClusterFrameOptions options = o.frame;
  options.frame = f.cloud_path;
  ClusteredFrame clustered;
  if (cluster_frame(kName, options, 1, clustered) != kExitOk) return kExitFailure;
  const std::size_t count = clustered.cluster_count();
  std::vector<float> rows(count * features::kFeatureCount, 0.0F);
  std::vector<Status> row_status(count, Status::ok);
  const PointView points(clustered.points.data(), clustered.points.size());
  const features::BatchSummary summary = features::extract_batch(
      o.features, points, Span<const std::uint32_t>(clustered.indices.data(), clustered.indices.size()),
      Span<const std::uint32_t>(clustered.offsets.data(), clustered.offsets.size()), Vec3f::Zero(),
      Span<float>(rows.data(), rows.size()), Span<Status>(row_status.data(), row_status.size()));
  if (summary.status != Status::ok) {
    std::fprintf(stderr, "%s: descriptor extraction failed: %s\n", f.cloud_path.c_str(), to_string(summary.status));
    return kExitFailure;
  }
  const std::vector<kitti::ClusterTruth> truth =
      kitti::match_clusters_to_labels(points, clustered.offsets, clustered.indices, f.labels, *f.calibration);
  for (std::size_t k = 0; k < count; ++k) {
    const kitti::ClusterTruth& t = truth[k];
    if (t.ignored_object) {
      ++counts.ignored;
    } else if (t.class_id < 0) {
      ++counts.unmatched;
    } else if (row_status[k] != Status::ok) {
      ++counts.not_described;
    } else {
      append_row(text, t.class_id, &rows[k * features::kFeatureCount]);
      ++counts.rows[t.class_id];
    }
  }
  ++counts.frames;
  counts.clusters += count;
  return kExitOk;
}

kitti::Expected<kitti::Sequence> open_source(const DatasetOptions& o) {
  if (o.object) return kitti::open_object_benchmark(o.dir);
  auto training = kitti::find_tracking_sequence(o.dir, o.sequence);  // a KITTI root too, as replay
  if (!training) return training.error();
  return kitti::open_tracking_sequence(training.value(), o.sequence);  // synth drives use the tracking layout
}

void print_counts(const DatasetOptions& o, const Counts& c) {
  std::printf("%zu frames, %zu clusters: %zu rows (car %zu, pedestrian %zu, cyclist %zu); skipped %zu unmatched, "
              "%zu on ignored boxes (Truck/Tram/Misc), %zu not described\n",
              c.frames, c.clusters, c.total_rows(), c.rows[0], c.rows[1], c.rows[2], c.unmatched, c.ignored,
              c.not_described);
  std::printf("wrote %s (%s convention)\n", o.out.c_str(), features::to_string(o.features.convention));
  std::printf("RESULT frames=%zu rows=%zu car=%zu pedestrian=%zu cyclist=%zu\n", c.frames, c.total_rows(), c.rows[0],
              c.rows[1], c.rows[2]);
}

}  // namespace

int run_dataset(const Args& args) {
  DatasetOptions o;
  const int usage = parse(args, o);
  if (usage >= 0) return usage;
  const auto sequence = open_source(o);
  if (!sequence) {
    std::fprintf(stderr, "%s\n", sequence.error().message.c_str());
    return kExitFailure;
  }
  if (!kitti::report_suspicious(kName, kitti::suspicious_sequence(sequence.value()), o.frame.strict)) return kExitFailure;
  std::string text;
  Counts counts;
  for (const kitti::Frame& f : sequence.value().frames) {
    if (o.has_frames && (f.index < o.first_frame || f.index >= o.end_frame)) continue;
    if (!f.has_labels) {
      std::fprintf(stderr, "%s: frame %d has no ground-truth labels\n", o.dir.c_str(), f.index);
      return kExitFailure;
    }
    if (add_frame(o, f, text, counts) != kExitOk) return kExitFailure;
  }
  if (sequence.value().frames.empty()) {
    std::fprintf(stderr, "%s: no velodyne frames\n", o.dir.c_str());
    return kExitFailure;
  }
  if (counts.frames == 0) {
    const std::vector<kitti::Frame>& frames = sequence.value().frames;
    std::fprintf(stderr, "%s: --frames %lld:%lld selects no frame; the frames present are %d..%d (--frames %d:%d)\n",
                 o.dir.c_str(), o.first_frame, o.end_frame, frames.front().index, frames.back().index,
                 frames.front().index, frames.back().index + 1);
    return kExitFailure;
  }
  std::string error;
  if (!posix::write_file_atomic(o.out, text.data(), text.size(), error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return kExitFailure;
  }
  print_counts(o, counts);
  return kExitOk;
}

}  // namespace otl::cli
