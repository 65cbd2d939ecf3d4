#pragma once
// What one replay run accumulates (internal to otl::replay): scores, curves, timings, text
// outputs, and the summary the report is made from.

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "otl/pipeline/pipeline.hpp"
#include "otl/posix/file.hpp"
#include "otl/replay/evaluation.hpp"
#include "otl/report/json.hpp"
#include "otl/report/metrics.hpp"

namespace otl::replay::detail {

inline std::string join(const std::string& dir, const std::string& name) {
  return (std::filesystem::path(dir) / name).string();
}

/// Atomic (ports/posix write_file_atomic); false with "path: reason" in error.
inline bool write_text(const std::string& path, const std::string& text, std::string& error) {
  return posix::write_file_atomic(path, text.data(), text.size(), error);
}

/// One point of the held-out learning curve.
struct CurvePoint {
  std::uint64_t frames = 0;
  std::uint64_t samples = 0;          ///< learned by the pipeline's forest
  std::uint64_t teacher_samples = 0;  ///< learned by the ground-truth-taught forest
  double accuracy = 0.0;
  double macro_f1 = 0.0;
  double teacher_accuracy = 0.0;
  double teacher_macro_f1 = 0.0;
};

/// Everything a run produced that the report shows.
struct RunSummary {
  pipeline::Wiring wiring = pipeline::Wiring::full;
  std::uint64_t frames = 0;          ///< training frames processed
  std::uint64_t frames_skipped = 0;  ///< unreadable clouds
  std::uint64_t eval_frames = 0;
  std::uint64_t eval_rows = 0;       ///< held-out ground-truth-matched clusters
  std::array<std::uint64_t, label::kClassCount> samples_learned{};
  std::uint64_t teacher_samples = 0;
  report::PseudoLabelQuality pseudo_labels;
  report::ConfusionMatrix learned{label::kClassCount};
  report::ConfusionMatrix teacher{label::kClassCount};
  report::ConfusionMatrix prequential{label::kClassCount};
  std::vector<CurvePoint> curve;
  std::map<std::string, std::uint64_t> status_counts;
  std::array<std::vector<double>, pipeline::StageTimes::kCount> stage_ms;
  std::vector<std::string> pictures;  ///< BEV PNGs, relative to the output directory
  bool interrupted = false;
  bool has_truth = false;
};

/// The summary as metrics.json's per-run part.
report::Json summary_json(const RunSummary& s);

/// metrics.json, the SVG charts and index.html of the main run (+ the ablation runs).
bool write_report(const std::string& out_dir, const std::string& title, const report::Json& source,
                  const RunSummary& main, const std::vector<RunSummary>& ablation, long peak_rss_kb,
                  std::string& error);

}  // namespace otl::replay::detail
