// otl features: the 61-float descriptor (otl::features) of every kept cluster of one
// velodyne frame, one row per cluster in the rank order of `otl cluster --labels-out`.

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "cluster_frame.hpp"
#include "command.hpp"
#include "otl/features/extractor.hpp"
#include "otl/features/feature_layout.hpp"
#include "otl/posix/file.hpp"

namespace otl::cli {
namespace {

enum class Format { summary, csv, libsvm };

struct FeaturesOptions {
  ClusterFrameOptions frame;
  features::FeatureConfig config;
  Format format = Format::summary;
  std::string out;
};

/// Parses args into options; returns -1 on success or the exit code of a usage error.
int parse(const Args& args, FeaturesOptions& o) {
  ParsedArgs p;
  const int usage = parse_or_report(spec_of("features"), args, p);
  if (usage >= 0) return usage;
  read_cluster_flags(p, o.frame);
  o.config.convention = p.text("--convention") == "paper" ? features::Convention::paper : features::Convention::reference;
  if (p.has("--csv") && p.has("--libsvm")) return usage_error("features", "--csv and --libsvm exclude each other");
  if (p.has("--csv") || p.has("--libsvm")) {
    o.format = p.has("--csv") ? Format::csv : Format::libsvm;
    o.out = p.text(p.has("--csv") ? "--csv" : "--libsvm");
  }
  return check_cluster_flags("features", o.frame);
}

/// Nine significant digits: the text reads back as the same float (-0 is written as 0).
void append_value(std::string& text, float v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", v == 0.0F ? 0.0 : static_cast<double>(v));
  text += buffer;
}

/// CSV with the header rank,f1,...,f61, or LIBSVM rows "-1 1:v ... 61:v" (label unknown).
std::string format_rows(Format format, const std::vector<float>& rows, std::size_t count) {
  std::string text;
  if (format == Format::csv) {
    text += "rank";
    for (std::size_t j = 0; j < features::kFeatureCount; ++j) text += ",f" + std::to_string(j + 1);
    text += '\n';
  }
  for (std::size_t r = 0; r < count; ++r) {
    text += format == Format::csv ? std::to_string(r) : std::string("-1");
    for (std::size_t j = 0; j < features::kFeatureCount; ++j) {
      text += format == Format::csv ? "," : " " + std::to_string(features::libsvm_index(j)) + ":";
      append_value(text, rows[r * features::kFeatureCount + j]);
    }
    text += '\n';
  }
  return text;
}

}  // namespace

int run_features(const Args& args) {
  FeaturesOptions o;
  const int usage = parse(args, o);
  if (usage >= 0) return usage;
  ClusteredFrame frame;
  const int failure = cluster_frame("features", o.frame, 1, frame);
  if (failure != kExitOk) return failure;

  const std::size_t count = frame.cluster_count();
  std::vector<float> rows(count * features::kFeatureCount, 0.0F);
  std::vector<Status> row_status(count, Status::ok);
  const auto start = std::chrono::steady_clock::now();
  const features::BatchSummary summary = features::extract_batch(
      o.config, PointView(frame.points.data(), frame.points.size()),
      Span<const std::uint32_t>(frame.indices.data(), frame.indices.size()),
      Span<const std::uint32_t>(frame.offsets.data(), frame.offsets.size()), Vec3f::Zero(),
      Span<float>(rows.data(), rows.size()), Span<Status>(row_status.data(), row_status.size()));
  const double extract_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (summary.status != Status::ok) {
    std::fprintf(stderr, "otl features: extraction failed: %s\n", to_string(summary.status));
    return kExitFailure;
  }
  if (summary.described != count) {
    std::fprintf(stderr, "otl features: %zu of %zu clusters not described (their rows are zeros)\n",
                 count - summary.described, count);
  }
  if (o.format != Format::summary) {
    const std::string text = format_rows(o.format, rows, count);
    std::string error;
    if (!posix::write_file_atomic(o.out, text.data(), text.size(), error)) {
      std::fprintf(stderr, "%s\n", error.c_str());
      return kExitFailure;
    }
  }
  std::printf("frame %s: %zu points, %zu to cluster, %zu clusters\n", o.frame.frame.c_str(), frame.input_points,
              frame.points.size(), count);
  std::printf("features (%s convention): %zu described, %zu too few points, %zu rejected; %.3f ms\n",
              features::to_string(o.config.convention), summary.described, summary.too_few_points, summary.rejected,
              extract_ms);
  if (o.format != Format::summary) {
    std::printf("wrote %zu %s rows to %s\n", count, o.format == Format::csv ? "CSV" : "LIBSVM", o.out.c_str());
  }
  std::printf("RESULT clusters=%zu described=%zu\n", count, summary.described);
  return kExitOk;
}

}  // namespace otl::cli
