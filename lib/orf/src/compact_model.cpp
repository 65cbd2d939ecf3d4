#include "otl/orf/compact_model.hpp"

#include <cmath>

#include "little_endian.hpp"
#include "otl/core/crc32.hpp"
#include "otl/orf/forest.hpp"
#include "tree.hpp"

namespace otl::orf {
namespace {

constexpr std::uint32_t kLeafFlag = 0x8000U;
constexpr std::uint32_t kQuantOne = 65535U;  // leaf probabilities are stored as q / 65535

/// Byte offsets of the sections (docs/model-format.md), in 64 bits so hostile counts
/// cannot overflow.
struct Layout {
  std::uint64_t record_bytes;
  std::uint64_t leaf_bytes;
  std::uint64_t features_at;
  std::uint64_t trees_at;
  std::uint64_t nodes_at;
  std::uint64_t leaves_at;
  std::uint64_t crc_at;
  std::uint64_t total;
};

Layout layout_of(std::uint64_t header, std::uint64_t k, std::uint64_t p, std::uint64_t f, std::uint64_t t,
                 std::uint64_t nodes, std::uint64_t leaves) noexcept {
  Layout l{};
  l.record_bytes = 4U + 2U * p;
  l.leaf_bytes = 2U * k;
  l.features_at = header;
  l.trees_at = l.features_at + 8U * f;
  l.nodes_at = l.trees_at + 4U * t;
  l.leaves_at = l.nodes_at + l.record_bytes * nodes;
  l.crc_at = l.leaves_at + l.leaf_bytes * leaves;
  l.total = l.crc_at + 4U;
  return l;
}

std::uint16_t quantize(std::uint32_t count, std::uint32_t total) noexcept {
  const std::uint64_t q = (static_cast<std::uint64_t>(count) * kQuantOne + total / 2U) / total;
  return static_cast<std::uint16_t>(q);
}

/// One entry of the pre-order walks: a node and its depth.
struct WalkEntry {
  std::uint32_t node;
  std::uint32_t depth;
};
constexpr std::size_t kWalkStack = kMaxDepth + 2;

/// Everything the structure walk needs about one tree of a model.
struct TreeBytes {
  const std::uint8_t* nodes;
  std::uint32_t node_count;
  std::uint32_t leaf_count;
  std::uint32_t num_features;
  std::uint32_t projection;
};

bool split_record_valid(const std::uint8_t* record, const TreeBytes& tree) noexcept {
  const std::uint8_t* features = record + 4;
  const std::uint8_t* weights = features + tree.projection;
  for (std::uint32_t j = 0; j < tree.projection; ++j) {
    if (features[j] >= tree.num_features) return false;
    for (std::uint32_t i = 0; i < j; ++i) {
      if (features[i] == features[j]) return false;
    }
    const auto w = static_cast<std::int8_t>(weights[j]);
    if (w == 0 || w < -detail::kWeightMax) return false;
  }
  return true;
}

bool leaf_record_valid(const std::uint8_t* record, std::uint32_t expected_leaf, std::uint64_t record_bytes) noexcept {
  if ((detail::load_u16(record) & ~kLeafFlag) != expected_leaf) return false;
  for (std::uint64_t i = 2; i < record_bytes; ++i) {
    if (record[i] != 0U) return false;  // unused fields of a leaf are zero
  }
  return true;
}

/// Checks that the records are exactly a pre-order binary tree (every node visited once,
/// in index order, so no cycle, no sharing, nothing unreachable) within the depth bound;
/// adds leaf depths to histogram when given.
Status walk_tree(const TreeBytes& tree, std::uint32_t* histogram, std::size_t histogram_size,
                 std::uint32_t& max_depth) noexcept {
  const std::uint64_t record_bytes = 4U + 2U * tree.projection;
  WalkEntry stack[kWalkStack];
  std::size_t top = 0;
  stack[top++] = WalkEntry{0, 0};
  std::uint32_t expected = 0;
  std::uint32_t leaves = 0;
  max_depth = 0;
  while (top > 0) {
    const WalkEntry e = stack[--top];
    if (e.node != expected || expected >= tree.node_count) return Status::corrupt_data;
    ++expected;
    const std::uint8_t* record = tree.nodes + record_bytes * e.node;
    const std::uint32_t link = detail::load_u16(record);
    if ((link & kLeafFlag) != 0U) {
      if (!leaf_record_valid(record, leaves, record_bytes)) return Status::corrupt_data;
      ++leaves;
      if (e.depth > max_depth) max_depth = e.depth;
      if (histogram != nullptr) ++histogram[e.depth < histogram_size ? e.depth : histogram_size - 1];
      continue;
    }
    if (e.depth >= kMaxDepth || top + 2 > kWalkStack || !split_record_valid(record, tree)) return Status::corrupt_data;
    stack[top++] = WalkEntry{link, e.depth + 1};
    stack[top++] = WalkEntry{e.node + 1, e.depth + 1};
  }
  return expected == tree.node_count && leaves == tree.leaf_count ? Status::ok : Status::corrupt_data;
}

std::size_t header_bytes_of(std::uint16_t version) noexcept {
  return header_bytes(ModelFileKind::compact_model, version);
}

/// The header fields after the magic, version and (format 2) release stamp: at format 1's
/// offsets from `fields`, which is the header start moved by the stamp's size.
struct HeaderFields {
  const std::uint8_t* fields;
  std::uint32_t num_classes() const noexcept { return fields[6]; }
  std::uint32_t projection() const noexcept { return fields[7]; }
  std::uint32_t num_features() const noexcept { return detail::load_u16(fields + 8); }
  std::uint32_t num_trees() const noexcept { return detail::load_u16(fields + 10); }
  std::uint32_t total_nodes() const noexcept { return detail::load_u32(fields + 12); }
  std::uint32_t total_leaves() const noexcept { return detail::load_u32(fields + 16); }
  std::uint32_t declared_size() const noexcept { return detail::load_u32(fields + 20); }
};

HeaderFields header_fields(const std::uint8_t* p, std::uint16_t version) noexcept {
  return HeaderFields{p + (header_bytes_of(version) - kCompactModelV1HeaderBytes)};
}

Status check_header(ConstByteSpan bytes, Layout& layout, std::uint16_t& version, Release& writer) noexcept {
  const std::uint8_t* p = bytes.data();
  if (bytes.size() < kCompactModelV1HeaderBytes + 4U) return Status::truncated;
  if (detail::load_u32(p) != kCompactModelMagic) return Status::bad_magic;
  version = detail::load_u16(p + 4);
  if (version != 1U && version != kCompactModelVersion) return Status::unsupported_version;
  if (bytes.size() < header_bytes_of(version) + 4U) return Status::truncated;
  const HeaderFields h = header_fields(p, version);
  const std::uint32_t declared = h.declared_size();
  if (declared > bytes.size()) return Status::truncated;
  if (declared < bytes.size()) return Status::corrupt_data;
  if (stamps_release(ModelFileKind::compact_model, version) && read_release_stamp(bytes, writer) != Status::ok) {
    return Status::corrupt_data;
  }
  const std::uint32_t k = h.num_classes();
  const std::uint32_t proj = h.projection();
  const std::uint32_t f = h.num_features();
  const std::uint32_t t = h.num_trees();
  if (k < 2 || k > kMaxClasses || proj < 1 || proj > kMaxProjectionFeatures || f < proj || f > kMaxFeatures ||
      t < 1 || t > kMaxTrees) {
    return Status::corrupt_data;
  }
  layout = layout_of(header_bytes_of(version), k, proj, f, t, h.total_nodes(), h.total_leaves());
  return layout.total == declared ? Status::ok : Status::corrupt_data;
}

bool feature_table_valid(const std::uint8_t* table, std::uint32_t num_features) noexcept {
  for (std::uint32_t f = 0; f < num_features; ++f) {
    const float offset = detail::load_f32(table + 8U * f);
    const float scale = detail::load_f32(table + 8U * f + 4U);
    if (!std::isfinite(offset) || !std::isfinite(scale) || scale < 0.0F) return false;
  }
  return true;
}

/// Each leaf's K frequencies sum to one within the writer's rounding: q_k is
/// floor(count_k * 65535 / total + h) with h in [1/2 - 1/(2 total), 1/2] (an empty leaf:
/// total = K, count_k = 1), so each is within 1/2 + 1/(2 total) <= 1 of its exact share and
/// 65535 - K < Σ q_k <= 65535 + K / 2.  Anything else is no distribution the forest wrote.
bool leaf_payloads_valid(const std::uint8_t* leaves, std::uint64_t count, std::uint32_t num_classes) noexcept {
  for (std::uint64_t leaf = 0; leaf < count; ++leaf) {
    const std::uint8_t* payload = leaves + 2U * num_classes * leaf;
    std::uint32_t sum = 0;
    for (std::uint32_t k = 0; k < num_classes; ++k) sum += detail::load_u16(payload + 2U * k);
    if (sum + num_classes <= kQuantOne || sum > kQuantOne + num_classes / 2U) return false;
  }
  return true;
}

}  // namespace

namespace detail {

Status open_compact_model(ConstByteSpan bytes, bool verify_checksum, CompactModel& model) noexcept {
  model = CompactModel{};
  Layout layout{};
  CompactModel candidate;
  const Status header = check_header(bytes, layout, candidate.format_version_, candidate.writer_);
  if (header != Status::ok) return header;
  const std::uint8_t* p = bytes.data();
  if (verify_checksum && crc32(bytes.first(static_cast<std::size_t>(layout.crc_at))) != load_u32(p + layout.crc_at)) {
    return Status::checksum_mismatch;
  }
  const HeaderFields h = header_fields(p, candidate.format_version_);
  candidate.num_classes_ = h.num_classes();
  candidate.projection_ = h.projection();
  candidate.num_features_ = h.num_features();
  candidate.num_trees_ = h.num_trees();
  candidate.total_nodes_ = h.total_nodes();
  candidate.total_leaves_ = h.total_leaves();
  if (!feature_table_valid(p + layout.features_at, candidate.num_features_)) return Status::corrupt_data;
  std::uint64_t first_node = 0;
  std::uint64_t first_leaf = 0;
  for (std::uint32_t t = 0; t < candidate.num_trees_; ++t) {
    const std::uint32_t nodes = load_u16(p + layout.trees_at + 4U * t);
    const std::uint32_t leaves = load_u16(p + layout.trees_at + 4U * t + 2U);
    if (nodes < 1 || nodes > kMaxNodesPerTree || leaves != (nodes + 1U) / 2U ||
        first_node + nodes > candidate.total_nodes_ || first_leaf + leaves > candidate.total_leaves_) {
      return Status::corrupt_data;
    }
    const TreeBytes tree{p + layout.nodes_at + layout.record_bytes * first_node, nodes, leaves,
                         candidate.num_features_, candidate.projection_};
    std::uint32_t depth = 0;
    const Status walked = walk_tree(tree, nullptr, 0, depth);
    if (walked != Status::ok) return walked;
    first_node += nodes;
    first_leaf += leaves;
  }
  if (first_node != candidate.total_nodes_ || first_leaf != candidate.total_leaves_) return Status::corrupt_data;
  if (!leaf_payloads_valid(p + layout.leaves_at, candidate.total_leaves_, candidate.num_classes_)) {
    return Status::corrupt_data;
  }
  candidate.bytes_ = bytes;
  candidate.open_ = true;
  model = candidate;
  return Status::ok;
}

}  // namespace detail

namespace {

constexpr std::size_t kTreeBatch = 8;

/// The trees of one lockstep batch: first record and first leaf payload of each.
struct TreeBatch {
  const std::uint8_t* nodes[kTreeBatch];
  const std::uint8_t* leaves[kTreeBatch];
};

/// Walks the batch's trees in lockstep to their leaves and returns each leaf's link.
/// Branch-free steps: a tree at its leaf stays there (a leaf record's other fields are
/// zero, validated by open(), so evaluating it reads feature 0 and changes nothing).  kP is
/// the projection when known at compile time (the paper's 2), 0 for `projection`.
template <std::uint32_t kP>
void walk_batch(const TreeBatch& batch, std::uint32_t projection, const float* scaled,
                std::uint32_t* links) noexcept {
  const std::uint32_t p_count = kP != 0 ? kP : projection;
  const std::size_t record_bytes = 4U + 2U * static_cast<std::size_t>(p_count);
  std::uint32_t node[kTreeBatch] = {};
  for (std::size_t step = 0; step <= kMaxDepth; ++step) {
    std::uint32_t splits = 0;
    for (std::size_t g = 0; g < kTreeBatch; ++g) {
      const std::uint8_t* record = batch.nodes[g] + record_bytes * node[g];
      const std::uint32_t link = detail::load_u16(record);
      float sum = 0.0F;
      if (kP == 2) {
        sum = detail::weight_value(static_cast<std::int8_t>(record[6])) * scaled[record[4]] +
              detail::weight_value(static_cast<std::int8_t>(record[7])) * scaled[record[5]];
      } else {
        for (std::uint32_t j = 0; j < p_count; ++j) {
          sum += detail::weight_value(static_cast<std::int8_t>(record[4U + p_count + j])) * scaled[record[4U + j]];
        }
      }
      const auto threshold = static_cast<std::int16_t>(detail::load_u16(record + 2));
      const std::uint32_t next = sum > detail::threshold_value(threshold) ? link : node[g] + 1U;
      const std::uint32_t split = (link & kLeafFlag) == 0U ? 1U : 0U;
      node[g] = split != 0U ? next : node[g];
      links[g] = link;
      splits += split;
    }
    if (splits == 0) return;
  }
}

}  // namespace

Status CompactModel::predict(Span<const float> features, Span<float> distribution, std::uint32_t& label) const noexcept {
  if (!open_) return Status::not_initialized;
  if (features.size() != num_features_ || distribution.size() < num_classes_) return Status::invalid_argument;
  for (float v : features) {
    if (!std::isfinite(v)) return Status::non_finite_input;
  }
  const Layout l = layout_of(header_bytes_of(format_version_), num_classes_, projection_, num_features_, num_trees_,
                             total_nodes_, total_leaves_);
  const std::uint8_t* p = bytes_.data();
  float scaled[kMaxFeatures];
  for (std::uint32_t f = 0; f < num_features_; ++f) {
    const std::uint8_t* entry = p + l.features_at + 8U * f;
    scaled[f] = (features[f] - detail::load_f32(entry)) * detail::load_f32(entry + 4);
  }
  std::uint32_t votes[kMaxClasses] = {};
  const std::uint8_t* tree_nodes = p + l.nodes_at;
  const std::uint8_t* tree_leaves = p + l.leaves_at;
  for (std::uint32_t t = 0; t < num_trees_; t += kTreeBatch) {
    const std::size_t count = num_trees_ - t < kTreeBatch ? num_trees_ - t : kTreeBatch;
    TreeBatch batch{};
    for (std::size_t g = 0; g < kTreeBatch; ++g) {  // slots past the last tree repeat the batch's first
      batch.nodes[g] = g < count ? tree_nodes : batch.nodes[0];
      batch.leaves[g] = g < count ? tree_leaves : batch.leaves[0];
      if (g >= count) continue;
      const std::uint8_t* tree_entry = p + l.trees_at + 4U * (t + g);
      tree_nodes += l.record_bytes * detail::load_u16(tree_entry);
      tree_leaves += l.leaf_bytes * detail::load_u16(tree_entry + 2);
    }
    std::uint32_t links[kTreeBatch];
    if (projection_ == 2) {
      walk_batch<2>(batch, projection_, scaled, links);
    } else {
      walk_batch<0>(batch, projection_, scaled, links);
    }
    for (std::size_t g = 0; g < count; ++g) {
      const std::uint8_t* leaf = batch.leaves[g] + l.leaf_bytes * (links[g] & ~kLeafFlag);
      for (std::uint32_t k = 0; k < num_classes_; ++k) votes[k] += detail::load_u16(leaf + 2U * k);
    }
  }
  const float scale = 1.0F / (static_cast<float>(num_trees_) * static_cast<float>(kQuantOne));
  for (std::uint32_t k = 0; k < num_classes_; ++k) distribution[k] = static_cast<float>(votes[k]) * scale;
  label = detail::first_argmax(votes, num_classes_);
  return Status::ok;
}

CompactTreeShape CompactModel::tree_shape(std::size_t tree) const noexcept {
  CompactTreeShape shape;
  if (!open_ || tree >= num_trees_) return shape;
  const Layout l = layout_of(header_bytes_of(format_version_), num_classes_, projection_, num_features_, num_trees_,
                             total_nodes_, total_leaves_);
  std::uint64_t first = 0;
  for (std::size_t t = 0; t < tree; ++t) first += detail::load_u16(bytes_.data() + l.trees_at + 4U * t);
  const std::uint8_t* entry = bytes_.data() + l.trees_at + 4U * tree;
  shape.node_count = detail::load_u16(entry);
  shape.leaf_count = detail::load_u16(entry + 2);
  const TreeBytes bytes{bytes_.data() + l.nodes_at + l.record_bytes * first, shape.node_count, shape.leaf_count,
                        num_features_, projection_};
  (void)walk_tree(bytes, nullptr, 0, shape.depth);
  return shape;
}

Status CompactModel::add_depth_histogram(std::size_t tree, Span<std::uint32_t> histogram) const noexcept {
  if (!open_) return Status::not_initialized;
  if (tree >= num_trees_ || histogram.empty()) return Status::invalid_argument;
  const Layout l = layout_of(header_bytes_of(format_version_), num_classes_, projection_, num_features_, num_trees_,
                             total_nodes_, total_leaves_);
  std::uint64_t first = 0;
  for (std::size_t t = 0; t < tree; ++t) first += detail::load_u16(bytes_.data() + l.trees_at + 4U * t);
  const std::uint8_t* entry = bytes_.data() + l.trees_at + 4U * tree;
  const TreeBytes bytes{bytes_.data() + l.nodes_at + l.record_bytes * first, detail::load_u16(entry),
                        detail::load_u16(entry + 2), num_features_, projection_};
  std::uint32_t depth = 0;
  return walk_tree(bytes, histogram.data(), histogram.size(), depth);
}

// ---- writer ---------------------------------------------------------------------------

namespace {

struct WriteCursor {
  std::uint8_t* nodes;   // this tree's first record
  std::uint8_t* leaves;  // this tree's first leaf payload
  std::uint64_t record_bytes;
  std::uint64_t leaf_bytes;
};

void write_leaf(const detail::Tree& tree, const detail::Node& node, std::uint32_t num_classes, std::uint8_t* out) noexcept {
  const detail::LeafHead& head = tree.leaves[node.child];
  const std::uint32_t total = head.counter + head.parent_counter;
  const std::uint32_t* counts = tree.label_counts + static_cast<std::size_t>(node.child) * num_classes;
  for (std::uint32_t k = 0; k < num_classes; ++k) {
    const std::uint16_t q = total == 0 ? quantize(1, num_classes) : quantize(counts[k], total);
    detail::store_u16(out + 2U * k, q);
  }
}

void write_split(const detail::Node& node, std::uint32_t projection, std::uint8_t* record) noexcept {
  detail::store_u16(record + 2, static_cast<std::uint16_t>(node.test.threshold));
  for (std::uint32_t j = 0; j < projection; ++j) {
    record[4U + j] = static_cast<std::uint8_t>(node.test.feature[j]);
    record[4U + projection + j] = static_cast<std::uint8_t>(node.test.weight[j]);
  }
}

/// Writes one tree in pre-order: left child next, right child's index patched into the
/// parent's link once the left subtree is written.
void write_tree(const detail::Tree& tree, const ForestConfig& c, const WriteCursor& out) noexcept {
  struct Pending {
    std::uint32_t node;
    std::uint8_t* patch;  // the parent's link field when this is a right child
  };
  Pending stack[kWalkStack];
  std::size_t top = 0;
  stack[top++] = Pending{0, nullptr};
  std::uint32_t index = 0;
  std::uint32_t leaf_index = 0;
  while (top > 0) {
    const Pending e = stack[--top];
    std::uint8_t* record = out.nodes + out.record_bytes * index;
    for (std::uint64_t i = 0; i < out.record_bytes; ++i) record[i] = 0;
    if (e.patch != nullptr) detail::store_u16(e.patch, index);
    const detail::Node& node = tree.nodes[e.node];
    if (node.is_leaf != 0) {
      detail::store_u16(record, kLeafFlag | leaf_index);
      write_leaf(tree, node, c.num_classes, out.leaves + out.leaf_bytes * leaf_index);
      ++leaf_index;
    } else {
      write_split(node, c.num_projection_features, record);
      stack[top++] = Pending{node.child + 1U, record};
      stack[top++] = Pending{node.child, nullptr};
    }
    ++index;
  }
}

std::uint64_t total_nodes(const detail::Tree* trees, std::size_t count) noexcept {
  std::uint64_t n = 0;
  for (std::size_t t = 0; t < count; ++t) n += trees[t].node_count;
  return n;
}

Layout forest_layout(const ForestConfig& c, const detail::Tree* trees) noexcept {
  const std::uint64_t nodes = total_nodes(trees, c.num_trees);
  return layout_of(kCompactModelHeaderBytes, c.num_classes, c.num_projection_features, c.num_features, c.num_trees, nodes, (nodes + c.num_trees) / 2U);
}

}  // namespace

std::size_t Forest::compact_model_bytes() const noexcept {
  return initialized_ ? static_cast<std::size_t>(forest_layout(config_, trees_).total) : 0U;
}

Status Forest::write_compact_model(ByteSpan out, std::size_t& written) const noexcept {
  written = 0;
  if (!initialized_) return Status::not_initialized;
  const Layout l = forest_layout(config_, trees_);
  if (out.size() < l.total) return Status::out_of_bounds;
  std::uint8_t* p = out.data();
  const std::uint64_t nodes = total_nodes(trees_, config_.num_trees);
  detail::store_u32(p, kCompactModelMagic);
  detail::store_u16(p + 4, kCompactModelVersion);
  write_release_stamp(p);
  std::uint8_t* h = p + (kCompactModelHeaderBytes - kCompactModelV1HeaderBytes);  // format 1's offsets from here
  h[6] = static_cast<std::uint8_t>(config_.num_classes);
  h[7] = static_cast<std::uint8_t>(config_.num_projection_features);
  detail::store_u16(h + 8, config_.num_features);
  detail::store_u16(h + 10, config_.num_trees);
  detail::store_u32(h + 12, static_cast<std::uint32_t>(nodes));
  detail::store_u32(h + 16, static_cast<std::uint32_t>((nodes + config_.num_trees) / 2U));
  detail::store_u32(h + 20, static_cast<std::uint32_t>(l.total));
  for (std::uint32_t f = 0; f < config_.num_features; ++f) {
    detail::store_f32(p + l.features_at + 8U * f, offset_[f]);
    detail::store_f32(p + l.features_at + 8U * f + 4U, scale_[f]);
  }
  WriteCursor cursor{p + l.nodes_at, p + l.leaves_at, l.record_bytes, l.leaf_bytes};
  for (std::uint32_t t = 0; t < config_.num_trees; ++t) {
    const detail::Tree& tree = trees_[t];
    detail::store_u16(p + l.trees_at + 4U * t, tree.node_count);
    detail::store_u16(p + l.trees_at + 4U * t + 2U, tree.leaf_count);
    write_tree(tree, config_, cursor);
    cursor.nodes += l.record_bytes * tree.node_count;
    cursor.leaves += l.leaf_bytes * tree.leaf_count;
  }
  detail::store_u32(p + l.crc_at, crc32(ConstByteSpan(p, static_cast<std::size_t>(l.crc_at))));
  written = static_cast<std::size_t>(l.total);
  return Status::ok;
}

}  // namespace otl::orf
