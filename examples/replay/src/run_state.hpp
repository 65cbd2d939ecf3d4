#pragma once
// What one replay run accumulates (internal to otl::replay): scores, curves, timings, text
// outputs, and the summary the report is made from.

#include <array>
#include <cmath>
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
#include "otl/report/summary.hpp"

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
  std::uint64_t teacher_samples = 0;  ///< learned by the gt_balanced_teacher forest
  double accuracy = 0.0;
  double macro_f1 = 0.0;
  double teacher_accuracy = 0.0;
  double teacher_macro_f1 = 0.0;
  /// Prequential scores so far (each training cluster predicted before it was learned);
  /// NaN before the first prediction, and in a state written before they were kept.
  double prequential_accuracy = std::nan("");
  double prequential_macro_f1 = std::nan("");
};

/// One window of the prequential series: the frames [first_frame, end_frame) of the run,
/// each cluster predicted before the frame was learned from.
struct PrequentialWindow {
  std::uint64_t first_frame = 0;      ///< frames processed before the window
  std::uint64_t end_frame = 0;
  report::ConfusionMatrix scores{label::kClassCount};
  std::uint64_t samples_learned = 0;  ///< the forest's total at the window's end
  std::uint64_t nodes = 0;            ///< split and leaf nodes of all trees at the end
  std::uint64_t trees_replaced = 0;   ///< totals at the end
  std::uint64_t splits_refused = 0;
  std::uint64_t samples_lost = 0;     ///< forest + pipeline
  std::uint64_t peak_rss_kb = 0;      ///< of the process so far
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
  std::array<std::uint64_t, label::kClassCount> teacher_samples_learned{};  ///< gt_balanced_teacher, per class
  std::array<std::uint64_t, label::kClassCount> teacher_offered{};          ///< before its class balance
  /// Ground-truth-matched training clusters per class (the majority baseline's class).
  std::array<std::uint64_t, label::kClassCount> train_truth{};
  report::PseudoLabelQuality pseudo_labels;
  report::ConfusionMatrix learned{label::kClassCount};
  report::ConfusionMatrix teacher{label::kClassCount};   ///< gt_balanced_teacher on the held-out clusters
  report::ConfusionMatrix majority{label::kClassCount};  ///< the training majority class for every held-out cluster
  std::int32_t majority_class = -1;                      ///< -1: no training ground truth
  report::ConfusionMatrix prequential{label::kClassCount};
  std::vector<PrequentialWindow> prequential_windows;  ///< finished windows (the last may be short)
  std::vector<CurvePoint> curve;
  std::map<std::string, std::uint64_t> status_counts;
  /// Per pipeline stage, the step's durations (fixed memory whatever the drive's length).
  std::array<report::DurationHistogram, pipeline::StageTimes::kCount> stage_times;
  std::vector<std::string> pictures;  ///< BEV PNGs, relative to the output directory
  bool interrupted = false;
  std::uint64_t train_frames = 0;  ///< training frames the run was to process
  std::int64_t last_frame = -1;    ///< number of the last frame processed (-1: none)
  bool has_truth = false;
  /// The learned forest's life (metrics.json "forest") and the pipeline's arena ("memory").
  std::uint64_t trees_replaced = 0;
  std::uint64_t splits_refused = 0;
  std::uint64_t forest_samples_lost = 0;   ///< refused by the forest (bad input), never a full pool
  std::uint64_t pipeline_samples_lost = 0; ///< over a cap or not learned (RunCounters::samples_lost)
  std::uint64_t required_bytes = 0;        ///< Pipeline::required_bytes of the configuration
};

/// The perfect_camera comparator: the whole pipeline taught by the ground-truth 2D boxes.
struct PerfectCamera {
  bool ran = false;
  RunSummary run;
};

/// Everything the report of one `otl replay` shows beside the main run.
struct ReportInputs {
  std::vector<RunSummary> ablation;
  PerfectCamera perfect_camera;
  std::vector<std::string> warnings;  ///< said on stderr too ("no detections were used" ...)
  /// Facts that explain a score without failing --strict (a held-out class never taught ...).
  std::vector<std::string> notes;
  std::string detections;             ///< describe_detection_files() of the main run
};

/// A window as metrics.json writes it (and resume.state keeps it).
report::Json window_json(const PrequentialWindow& w);
/// Back from window_json(); false on a malformed entry.
bool window_from_json(const report::Json& j, PrequentialWindow& w);

/// The summary as metrics.json's per-run part.
report::Json summary_json(const RunSummary& s);

/// metrics.json, the SVG charts and index.html of the main run (+ the ablation runs).
bool write_report(const std::string& out_dir, const std::string& title, const report::Json& source,
                  const RunSummary& main, const ReportInputs& extra, long peak_rss_kb, std::string& error);

/// The comparators of a run on its held-out clusters (metrics.json "comparators").
report::Json comparators_json(const RunSummary& main, const PerfectCamera& perfect_camera);

}  // namespace otl::replay::detail
