#include "otl/report/metrics.hpp"

#include <cstdint>

namespace otl::report {

const char* class_name(std::uint32_t class_id) noexcept {
  // Ids beyond int32 (kUnlabelled among them) are no class; core names the rest.
  return otl::class_name(class_id <= static_cast<std::uint32_t>(INT32_MAX) ? static_cast<std::int32_t>(class_id)
                                                                          : kUnknownClass);
}

ConfusionMatrix::ConfusionMatrix(std::size_t classes) : classes_(classes), counts_(classes * classes, 0) {}

void ConfusionMatrix::add(std::uint32_t truth, std::uint32_t predicted, std::uint64_t count) noexcept {
  if (truth >= classes_ || predicted >= classes_) {
    rejected_ += count;
    return;
  }
  counts_[truth * classes_ + predicted] += count;
}

void ConfusionMatrix::merge(const ConfusionMatrix& other) noexcept {
  if (other.classes_ != classes_) {
    rejected_ += other.total() + other.rejected_;
    return;
  }
  for (std::size_t i = 0; i < counts_.size(); ++i) counts_[i] += other.counts_[i];
  rejected_ += other.rejected_;
}

std::uint64_t ConfusionMatrix::count(std::uint32_t truth, std::uint32_t predicted) const noexcept {
  return truth < classes_ && predicted < classes_ ? counts_[truth * classes_ + predicted] : 0;
}

std::uint64_t ConfusionMatrix::truth_count(std::uint32_t k) const noexcept {
  std::uint64_t sum = 0;
  for (std::uint32_t j = 0; j < classes_; ++j) sum += count(k, j);
  return sum;
}

std::uint64_t ConfusionMatrix::predicted_count(std::uint32_t k) const noexcept {
  std::uint64_t sum = 0;
  for (std::uint32_t j = 0; j < classes_; ++j) sum += count(j, k);
  return sum;
}

std::uint64_t ConfusionMatrix::correct() const noexcept {
  std::uint64_t sum = 0;
  for (std::uint32_t k = 0; k < classes_; ++k) sum += count(k, k);
  return sum;
}

std::uint64_t ConfusionMatrix::total() const noexcept {
  std::uint64_t sum = 0;
  for (std::uint64_t c : counts_) sum += c;
  return sum;
}

std::vector<std::vector<std::uint64_t>> ConfusionMatrix::rows() const {
  std::vector<std::vector<std::uint64_t>> out(classes_);
  for (std::size_t r = 0; r < classes_; ++r) {
    out[r].assign(counts_.begin() + static_cast<std::ptrdiff_t>(r * classes_),
                  counts_.begin() + static_cast<std::ptrdiff_t>((r + 1) * classes_));
  }
  return out;
}

namespace {

double ratio(std::uint64_t numerator, std::uint64_t denominator) noexcept {
  return denominator == 0 ? 0.0 : static_cast<double>(numerator) / static_cast<double>(denominator);
}

ClassScores scores_from(std::uint64_t true_positives, std::uint64_t predicted, std::uint64_t truth) noexcept {
  ClassScores s;
  s.precision = ratio(true_positives, predicted);
  s.recall = ratio(true_positives, truth);
  s.f1 = s.precision + s.recall > 0.0 ? 2.0 * s.precision * s.recall / (s.precision + s.recall) : 0.0;
  s.support = truth;
  return s;
}

}  // namespace

double accuracy(const ConfusionMatrix& m) noexcept { return ratio(m.correct(), m.total()); }

ClassScores class_scores(const ConfusionMatrix& m, std::uint32_t k) noexcept {
  return scores_from(m.count(k, k), m.predicted_count(k), m.truth_count(k));
}

double macro_f1(const ConfusionMatrix& m) noexcept {
  if (m.classes() == 0) return 0.0;
  double sum = 0.0;  // summed in class order, then divided: orf-curve's published numbers depend on it
  for (std::uint32_t k = 0; k < m.classes(); ++k) sum += class_scores(m, k).f1;
  return sum / static_cast<double>(m.classes());
}

double macro_f1_present(const ConfusionMatrix& m) noexcept {
  double sum = 0.0;
  std::uint32_t present = 0;
  for (std::uint32_t k = 0; k < m.classes(); ++k) {
    const ClassScores s = class_scores(m, k);
    if (s.support == 0) continue;
    sum += s.f1;
    ++present;
  }
  return present == 0 ? 0.0 : sum / static_cast<double>(present);
}

PseudoLabelQuality::PseudoLabelQuality(std::size_t classes) : classes_(classes), matrix_(classes + 1) {}

std::uint32_t PseudoLabelQuality::index(std::uint32_t class_id) const noexcept {
  if (class_id == kUnlabelled) return static_cast<std::uint32_t>(classes_);
  return class_id < classes_ ? class_id : kUnlabelled;  // kUnlabelled is out of range: rejected
}

void PseudoLabelQuality::add(std::uint32_t truth, std::uint32_t pseudo_label, std::uint64_t count) noexcept {
  matrix_.add(index(truth), index(pseudo_label), count);
}

std::uint64_t PseudoLabelQuality::labelled(std::uint32_t k) const noexcept {
  return k < classes_ ? matrix_.predicted_count(k) : 0;
}

std::uint64_t PseudoLabelQuality::unlabelled_truth(std::uint32_t k) const noexcept {
  return k < classes_ ? matrix_.count(k, static_cast<std::uint32_t>(classes_)) : 0;
}

ClassScores PseudoLabelQuality::scores(std::uint32_t k) const noexcept {
  if (k >= classes_) return ClassScores{};
  return scores_from(matrix_.count(k, k), matrix_.predicted_count(k), matrix_.truth_count(k));
}

}  // namespace otl::report
