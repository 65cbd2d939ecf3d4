#pragma once
// The compact inference model: what an ECU flashes.  Read in place from a byte span: open()
// validates every field once (sizes, CRC-32, feature indices, the exact pre-order tree
// structure, which rules out cycles and sharing, and the depth bound), after which predict()
// walks the bytes directly.  Nothing is copied or allocated.  Byte layout:
// docs/model-format.md.

#include <cstddef>
#include <cstdint>

#include "otl/core/span.hpp"
#include "otl/core/status.hpp"
#include "otl/orf/format_version.hpp"
#include "otl/orf/orf_limits.hpp"

namespace otl::orf {

constexpr std::uint32_t kCompactModelMagic = 0x4D4C544FU;  // "OTLM" in file order
/// Format written: 2, format 1 with the writer's release stamp (format_version.hpp) after the
/// version field.  Format 1 is read as well.  docs/model-format.md.
constexpr std::uint16_t kCompactModelVersion = 2;
constexpr std::size_t kCompactModelHeaderBytes = 32;
constexpr std::size_t kCompactModelV1HeaderBytes = 24;

/// Shape of one tree inside a compact model.
struct CompactTreeShape {
  std::uint32_t node_count = 0;
  std::uint32_t leaf_count = 0;
  std::uint32_t depth = 0;  ///< deepest leaf
};

class CompactModel;
namespace detail {
/// open() with the CRC check optional: for tests that prove the structural checks alone
/// keep every read in bounds.  Never use it on data from outside.
Status open_compact_model(ConstByteSpan bytes, bool verify_checksum, CompactModel& model) noexcept;
}  // namespace detail

class CompactModel {
 public:
  /// Validates bytes and keeps a view of them (the caller keeps them alive and unchanged).
  /// Reads formats 1 and 2.  truncated, bad_magic, unsupported_version, checksum_mismatch,
  /// corrupt_data; on any failure the model is closed.
  Status open(ConstByteSpan bytes) noexcept { return detail::open_compact_model(bytes, true, *this); }
  bool is_open() const noexcept { return open_; }

  std::uint32_t num_classes() const noexcept { return num_classes_; }
  std::uint32_t num_features() const noexcept { return num_features_; }
  std::uint32_t num_trees() const noexcept { return num_trees_; }
  std::uint32_t projection_features() const noexcept { return projection_; }
  std::uint32_t total_nodes() const noexcept { return total_nodes_; }
  std::uint32_t total_leaves() const noexcept { return total_leaves_; }
  std::size_t size_bytes() const noexcept { return bytes_.size(); }
  /// The bytes opened (empty for a closed model).
  ConstByteSpan bytes() const noexcept { return bytes_; }
  /// The file's format version (1 or 2).
  std::uint16_t format_version() const noexcept { return format_version_; }
  /// The otl release that wrote the file (its stamp); 0.0.0 for format 1, which records none.
  Release writer_release() const noexcept { return writer_; }
  /// content_fingerprint() of the bytes: the same for format 1 and 2 of one forest.
  std::uint32_t fingerprint() const noexcept { return open_ ? content_fingerprint(bytes_) : 0U; }
  /// Bytes of one node record (4 + 2 P) and of one leaf payload (2 K).
  std::size_t node_record_bytes() const noexcept { return 4U + 2U * projection_; }
  std::size_t leaf_record_bytes() const noexcept { return 2U * num_classes_; }

  /// Soft vote over the quantized leaf distributions; label = argmax, ties to the lower id.
  /// invalid_argument (size), non_finite_input, not_initialized (closed model).
  Status predict(Span<const float> features, Span<float> distribution, std::uint32_t& label) const noexcept;

  /// Nodes, leaves and depth of tree t (zeros for t out of range or a closed model).
  CompactTreeShape tree_shape(std::size_t tree) const noexcept;
  /// Adds the number of leaves at each depth d of tree t to histogram[d] (depths beyond
  /// histogram.size() are added to the last entry).
  Status add_depth_histogram(std::size_t tree, Span<std::uint32_t> histogram) const noexcept;

 private:
  friend Status detail::open_compact_model(ConstByteSpan, bool, CompactModel&) noexcept;

  ConstByteSpan bytes_{};
  bool open_ = false;
  std::uint32_t num_classes_ = 0;
  std::uint32_t num_features_ = 0;
  std::uint32_t num_trees_ = 0;
  std::uint32_t projection_ = 0;
  std::uint32_t total_nodes_ = 0;
  std::uint32_t total_leaves_ = 0;
  std::uint16_t format_version_ = 0;
  Release writer_{};
};

}  // namespace otl::orf
