#pragma once
// Glue between the metrics and the outputs, so the replay writes the same numbers to
// metrics.json and index.html without formatting them twice.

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

/// Nearest-rank percentile (q in [0, 1]) of values (NaN dropped); NaN when none is left.
double percentile(std::vector<double> values, double q);

/// {"count", "median", "p99", "max"} of durations in milliseconds.
Json timing_json(const std::vector<double>& durations_ms);

/// The confusion matrix as an HTML table with class names, plus accuracy and macro-F1.
void add_confusion_table(HtmlReport& report, const std::string& caption, const ConfusionMatrix& m);

}  // namespace otl::report
