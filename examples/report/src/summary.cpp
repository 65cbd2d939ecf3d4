#include "otl/report/summary.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdio>

namespace otl::report {

namespace {

std::string fixed4(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4f", v);
  return buffer;
}

/// class_name() for the paper's classes, "class K" beyond them (keys must stay distinct).
std::string key_of(std::uint32_t k) { return k < kPaperClasses ? class_name(k) : "class " + std::to_string(k); }

Json confusion_rows(const ConfusionMatrix& m) {
  Json rows = Json::array();
  for (const std::vector<std::uint64_t>& row : m.rows()) rows.push(Json::array_of(row));
  return rows;
}

}  // namespace

Json evaluation_json(const ConfusionMatrix& m) {
  Json per_class = Json::object();
  for (std::uint32_t k = 0; k < m.classes(); ++k) {
    const ClassScores s = class_scores(m, k);
    per_class.set(key_of(k), Json::object()
                                     .set("precision", s.precision)
                                     .set("recall", s.recall)
                                     .set("f1", s.f1)
                                     .set("support", s.support));
  }
  return Json::object()
      .set("samples", m.total())
      .set("accuracy", accuracy(m))
      .set("macro_f1", macro_f1(m))
      .set("per_class", per_class)
      .set("confusion", confusion_rows(m));
}

Json comparator_json(const ConfusionMatrix& m) {
  Json present = Json::array();
  Json absent = Json::array();
  for (std::uint32_t k = 0; k < m.classes(); ++k) (m.truth_count(k) > 0 ? present : absent).push(Json(key_of(k)));
  Json j = evaluation_json(m);
  j.set("macro_f1", macro_f1_present(m)).set("macro_f1_all_classes", macro_f1(m));
  return j.set("classes_present", present).set("classes_absent", absent);
}

std::string absent_classes(const ConfusionMatrix& m) {
  std::string out;
  for (std::uint32_t k = 0; k < m.classes(); ++k) {
    if (m.truth_count(k) == 0) out += (out.empty() ? "" : ", ") + key_of(k);
  }
  return out;
}

Json pseudo_label_json(const PseudoLabelQuality& q) {
  Json precision = Json::object();
  Json recall = Json::object();
  Json labelled = Json::object();
  Json unlabelled = Json::object();
  for (std::uint32_t k = 0; k < q.classes(); ++k) {
    const ClassScores s = q.scores(k);
    precision.set(key_of(k), s.precision);
    recall.set(key_of(k), s.recall);
    labelled.set(key_of(k), q.labelled(k));
    unlabelled.set(key_of(k), q.unlabelled_truth(k));
  }
  return Json::object()
      .set("precision", precision)
      .set("recall", recall)
      .set("labelled", labelled)
      .set("unlabelled_truth", unlabelled)
      .set("confusion", confusion_rows(q.matrix()));
}

std::size_t DurationHistogram::bucket_of(std::uint32_t us) noexcept {
  if (us < kExactBelowUs) return us;
  std::uint32_t octave = 7;  // us >= 2^7: the octave [2^octave, 2^(octave + 1))
  while (octave < 31 && (us >> (octave + 1)) != 0) ++octave;
  const std::uint32_t sub = (us >> (octave - 7)) - kExactBelowUs;  // 0 .. 127
  return kExactBelowUs + static_cast<std::size_t>(octave - 7) * kExactBelowUs + sub;
}

std::uint32_t DurationHistogram::lower_edge_us(std::size_t bucket) noexcept {
  if (bucket < kExactBelowUs) return static_cast<std::uint32_t>(bucket);
  const auto shift = static_cast<std::uint32_t>((bucket - kExactBelowUs) / kExactBelowUs);
  const auto sub = static_cast<std::uint32_t>((bucket - kExactBelowUs) % kExactBelowUs);
  return (kExactBelowUs + sub) << shift;
}

std::uint32_t DurationHistogram::width_us(std::size_t bucket) noexcept {
  if (bucket < kExactBelowUs) return 1;
  return 1U << static_cast<std::uint32_t>((bucket - kExactBelowUs) / kExactBelowUs);
}

void DurationHistogram::add(std::uint32_t us) {
  if (counts_.empty()) counts_.assign(kBuckets, 0);
  ++counts_[bucket_of(us)];
  min_us_ = count_ == 0 ? us : std::min(min_us_, us);
  max_us_ = count_ == 0 ? us : std::max(max_us_, us);
  ++count_;
}

double DurationHistogram::quantile_ms(double q) const noexcept {
  if (count_ == 0 || !(q >= 0.0 && q <= 1.0)) return std::numeric_limits<double>::quiet_NaN();
  // Nearest rank: the smallest duration with at least q of the durations at or below it.
  const double rank = std::max(1.0, std::ceil(q * static_cast<double>(count_)));
  std::uint64_t below = 0;
  std::size_t b = 0;
  for (; b + 1 < counts_.size(); ++b) {
    below += counts_[b];
    if (static_cast<double>(below) >= rank) break;
  }
  const double middle = lower_edge_us(b) + 0.5 * static_cast<double>(width_us(b) - 1);
  return std::min(std::max(middle, static_cast<double>(min_us_)), static_cast<double>(max_us_)) / 1000.0;
}

double DurationHistogram::max_ms() const noexcept {
  return count_ == 0 ? std::numeric_limits<double>::quiet_NaN() : static_cast<double>(max_us_) / 1000.0;
}

Json timing_json(const DurationHistogram& durations) {
  return Json::object()
      .set("count", durations.count())
      .set("median", durations.quantile_ms(0.5))
      .set("p99", durations.quantile_ms(0.99))
      .set("max", durations.max_ms());
}

void add_confusion_table(HtmlReport& report, const std::string& caption, const ConfusionMatrix& m) {
  std::vector<std::string> names;
  std::vector<std::vector<std::string>> cells;
  for (std::uint32_t k = 0; k < m.classes(); ++k) {
    names.push_back(key_of(k));
    std::vector<std::string> row;
    for (std::uint32_t j = 0; j < m.classes(); ++j) row.push_back(std::to_string(m.count(k, j)));
    cells.push_back(row);
  }
  const std::string absent = absent_classes(m);
  report.add_matrix(caption + " (accuracy " + fixed4(accuracy(m)) + ", macro-F1 over the classes present " +
                        fixed4(macro_f1_present(m)) + (absent.empty() ? "" : "; absent: " + absent) + ")",
                    "true \\ predicted", names, names, cells);
}

}  // namespace otl::report
