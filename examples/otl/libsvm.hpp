#pragma once
// LIBSVM sample files: what `otl replay` writes (samples.libsvm) and `otl orf-train`,
// `orf-predict` and `orf-curve` read.  Host code.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "otl/core/span.hpp"

namespace otl::cli {

/// Labelled samples, row-major.
struct Dataset {
  std::uint32_t num_features = 0;
  std::vector<float> rows;
  std::vector<std::uint32_t> labels;
  std::size_t size() const { return labels.size(); }
  Span<const float> row(std::size_t i) const { return Span<const float>(rows.data() + i * num_features, num_features); }
};

/// Parses "label idx:value ... [# comment]" lines (labels 0..classes-1, indices 1..features,
/// values finite, missing = 0; `otl replay` ends each sample with "# frame F cluster C ...";
/// blank and '#' lines are skipped).  False with "name:line: what is wrong" in error, or
/// "name: no samples" for a file without one.
bool parse_libsvm(std::string_view text, const std::string& name, std::uint32_t features, std::uint32_t classes,
                  Dataset& out, std::string& error);

/// The text parse_libsvm() reads back exactly (values printed with 6 decimals).
std::string to_libsvm(const Dataset& d);

}  // namespace otl::cli
