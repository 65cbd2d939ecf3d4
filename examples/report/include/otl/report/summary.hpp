#pragma once
// Glue between the metrics and the outputs, so the replay writes the same numbers to
// metrics.json and index.html without formatting them twice.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "otl/report/html.hpp"
#include "otl/report/json.hpp"
#include "otl/report/metrics.hpp"

namespace otl::report {

/// {"samples", "accuracy", "macro_f1", "per_class": {name: {"precision", "recall", "f1",
/// "support"}}, "confusion": [[...]]} (names from class_name(), "class K" for K >= 3).
Json evaluation_json(const ConfusionMatrix& m);

/// A comparator's scores on a held-out set: evaluation_json(m) whose "macro_f1" is
/// macro_f1_present(m), plus "macro_f1_all_classes" (macro_f1(m)), "classes_present" and
/// "classes_absent" (names of the classes without support).
Json comparator_json(const ConfusionMatrix& m);
/// The names of the classes without support in m, ", "-joined ("" when all are present).
std::string absent_classes(const ConfusionMatrix& m);

/// {"precision": {name: p}, "recall": {name: r}, "labelled": {name: n},
/// "unlabelled_truth": {name: n}, "confusion": (K+1) x (K+1), last index = none}.
Json pseudo_label_json(const PseudoLabelQuality& q);

/// Durations in whole microseconds, counted in fixed buckets so that a drive of any length
/// takes the same memory (26 KiB once the first duration is added): one bucket per
/// microsecond below 128 us, then 128 buckets an octave up to 2^32 us, each narrower than
/// 1/128 (0.8 %) of its lower edge.  Quantiles are read from the buckets: exact below 128 us,
/// within 0.4 % above (the bucket's middle); count and max are exact.
class DurationHistogram {
 public:
  void add(std::uint32_t us);
  std::uint64_t count() const noexcept { return count_; }
  /// Nearest-rank quantile (q in [0, 1]: the smallest bucket with at least q of the durations
  /// at or below it), in milliseconds, clamped to [min, max] of the durations; NaN when
  /// empty or q is outside [0, 1].
  double quantile_ms(double q) const noexcept;
  /// The largest duration, exact; NaN when empty.
  double max_ms() const noexcept;

  static constexpr std::uint32_t kExactBelowUs = 128;  ///< one bucket per us below this
  static constexpr std::size_t kBuckets = kExactBelowUs + (32 - 7) * kExactBelowUs;
  static std::size_t bucket_of(std::uint32_t us) noexcept;
  static std::uint32_t lower_edge_us(std::size_t bucket) noexcept;
  static std::uint32_t width_us(std::size_t bucket) noexcept;

 private:
  std::vector<std::uint64_t> counts_;  ///< kBuckets once anything was added
  std::uint64_t count_ = 0;
  std::uint32_t min_us_ = 0;
  std::uint32_t max_us_ = 0;
};

/// {"count", "median", "p99", "max"} of durations in milliseconds (median and p99 from the
/// histogram's buckets, see DurationHistogram).
Json timing_json(const DurationHistogram& durations);

/// The confusion matrix as an HTML table with class names, plus accuracy and macro-F1.
void add_confusion_table(HtmlReport& report, const std::string& caption, const ConfusionMatrix& m);

}  // namespace otl::report
