#pragma once
// Classification metrics of issues 5 and 8 (docs/report.md): confusion matrix, accuracy,
// per-class precision / recall / F1 and macro-F1, and the quality of pseudo-labels where
// "no label" is an outcome of its own.  Host code (std::vector); counts are exact integers,
// ratios are double.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "otl/core/classes.hpp"

namespace otl::report {

/// core's class ids (otl/core/classes.hpp) as the unsigned row / column indices of the
/// matrices below; defined from core's, never apart from them.
constexpr std::uint32_t kCar = static_cast<std::uint32_t>(kCarClass);
constexpr std::uint32_t kPedestrian = static_cast<std::uint32_t>(kPedestrianClass);
constexpr std::uint32_t kCyclist = static_cast<std::uint32_t>(kCyclistClass);
constexpr std::uint32_t kPaperClasses = static_cast<std::uint32_t>(kClassCount);
/// "No class" (core's kUnknownClass) as an index: a cluster without a pseudo-label, or
/// without a matched ground-truth box.  Out of range of every matrix, so never a class.
constexpr std::uint32_t kUnlabelled = 0xFFFFFFFFU;

/// core's class_name() for an unsigned id: "car", "pedestrian", "cyclist"; "unknown" for
/// kUnlabelled and every other id.
const char* class_name(std::uint32_t class_id) noexcept;

/// K x K counts, [truth][predicted].  add() with a class outside 0..K-1 counts nothing and
/// is counted in rejected(), so bad ids are visible instead of silently dropped.
class ConfusionMatrix {
 public:
  explicit ConfusionMatrix(std::size_t classes = kPaperClasses);

  std::size_t classes() const noexcept { return classes_; }
  void add(std::uint32_t truth, std::uint32_t predicted, std::uint64_t count = 1) noexcept;
  /// Adds every count of other (same K; otherwise everything of other goes to rejected()).
  void merge(const ConfusionMatrix& other) noexcept;

  std::uint64_t count(std::uint32_t truth, std::uint32_t predicted) const noexcept;
  std::uint64_t truth_count(std::uint32_t k) const noexcept;      ///< row sum
  std::uint64_t predicted_count(std::uint32_t k) const noexcept;  ///< column sum
  std::uint64_t correct() const noexcept;                         ///< trace
  std::uint64_t total() const noexcept;
  std::uint64_t rejected() const noexcept { return rejected_; }
  /// Rows as nested vectors ([truth][predicted]), for printing and JSON.
  std::vector<std::vector<std::uint64_t>> rows() const;

 private:
  std::size_t classes_;
  std::vector<std::uint64_t> counts_;  // row-major
  std::uint64_t rejected_ = 0;
};

struct ClassScores {
  double precision = 0.0;  ///< TP / predicted as k; 0 when nothing was predicted as k
  double recall = 0.0;     ///< TP / truly k; 0 when no sample is truly k
  double f1 = 0.0;         ///< 2PR / (P + R); 0 when P + R = 0
  std::uint64_t support = 0;  ///< samples truly k
};

/// correct / total; 0 for an empty matrix.
double accuracy(const ConfusionMatrix& m) noexcept;
/// Precision, recall, F1 of class k (zeros where undefined, see ClassScores).
ClassScores class_scores(const ConfusionMatrix& m, std::uint32_t k) noexcept;
/// Mean of F1 over all K classes (a class never seen nor predicted contributes 0).
double macro_f1(const ConfusionMatrix& m) noexcept;
/// Mean of F1 over the classes present in the truth (support > 0): a class absent from the
/// evaluation set neither adds a 0 nor hides errors (predictions of it still lower the
/// present classes' recall).  0 for an empty matrix.
double macro_f1_present(const ConfusionMatrix& m) noexcept;

/// Quality of the Label Generator's pseudo-labels against ground truth.  Internally a
/// (K+1) x (K+1) confusion matrix whose last row / column is kUnlabelled:
///  precision_k = labelled k and truly k / labelled k (given labels only; a label on a
///                cluster without ground truth is a false positive),
///  recall_k    = labelled k and truly k / truly k (an unlabelled cluster of class k is a miss).
class PseudoLabelQuality {
 public:
  explicit PseudoLabelQuality(std::size_t classes = kPaperClasses);

  /// truth or pseudo_label may be kUnlabelled; other ids >= K are rejected (counted).
  void add(std::uint32_t truth, std::uint32_t pseudo_label, std::uint64_t count = 1) noexcept;

  std::size_t classes() const noexcept { return classes_; }
  ClassScores scores(std::uint32_t k) const noexcept;
  std::uint64_t labelled(std::uint32_t k) const noexcept;    ///< pseudo-labels k given
  std::uint64_t unlabelled_truth(std::uint32_t k) const noexcept;  ///< truly k, no label given
  std::uint64_t rejected() const noexcept { return matrix_.rejected(); }
  /// The (K+1) x (K+1) counts, index K = unlabelled.
  const ConfusionMatrix& matrix() const noexcept { return matrix_; }

 private:
  std::uint32_t index(std::uint32_t class_id) const noexcept;
  std::size_t classes_;
  ConfusionMatrix matrix_;
};

}  // namespace otl::report
