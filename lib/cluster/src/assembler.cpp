#include "otl/cluster/detail/assembler.hpp"

#include <cmath>

#include "otl/cluster/detail/cluster_geometry.hpp"

namespace otl::cluster::detail {
namespace {

// label_piece_ markers for components that produce no piece.
constexpr std::uint32_t kSmall = 0xFFFFFFFEU;
constexpr std::uint32_t kLarge = 0xFFFFFFFDU;
constexpr std::uint32_t kOverCapacity = 0xFFFFFFFCU;
constexpr std::uint32_t kNoOutput = 0xFFFFFFFFU;

/// Calls run(label, begin, end) for each maximal run of equal labels, kNoLabel runs skipped.
/// Consecutive points mostly share a component (scan order), and per-run bookkeeping spares
/// the per-point store-to-load dependency on one counter.
template <class Run>
void for_each_run(const std::uint32_t* labels, std::uint32_t n, Run&& run) noexcept {
  std::uint32_t begin = 0;
  while (begin < n) {
    const std::uint32_t label = labels[begin];
    std::uint32_t end = begin + 1;
    while (end < n && labels[end] == label) ++end;
    if (label != kNoLabel) run(label, begin, end);
    begin = end;
  }
}

}  // namespace

std::uint32_t begin_frame(PointView points, const ClusterConfig& config, ClusterSet& out) noexcept {
  out.clear();
  ClusterStats& stats = out.mutable_stats();
  const std::size_t size = points.size();
  const std::size_t used = size < config.max_input_points ? size : config.max_input_points;
  stats.input_points = static_cast<std::uint32_t>(size > 0xFFFFFFFFU ? 0xFFFFFFFFU : size);
  stats.over_capacity_points = stats.input_points - static_cast<std::uint32_t>(used);
  return static_cast<std::uint32_t>(used);
}

Status frame_status(const ClusterStats& stats, Status assembled) noexcept {
  Status s = assembled;
  if (stats.input_points == 0) s = more_severe(s, Status::empty_input);
  if (stats.over_capacity_points > 0) s = more_severe(s, Status::capacity_exceeded);
  if (stats.out_of_range_points > 0) s = more_severe(s, Status::out_of_bounds);
  if (stats.non_finite_points > 0) s = more_severe(s, Status::non_finite_input);
  return s;
}

float ring_tolerance(const ClusterConfig& config, std::uint32_t ring) noexcept {
  return config.use_rings ? config.ring_tolerances_m[ring] : config.tolerance_m;
}

std::size_t Assembler::required_bytes(const ClusterConfig& config) noexcept {
  Assembler probe;
  return bytes_taken_by([&](Arena& arena) { return probe.init(config, arena); });
}

Status Assembler::init(const ClusterConfig& config, Arena& arena) noexcept {
  initialized_ = false;
  config_ = config;
  const std::size_t n = config.max_input_points;
  const std::size_t k = config.max_clusters;
  label_size_ = arena.allocate<std::uint32_t>(n);
  label_piece_ = arena.allocate<std::uint32_t>(n);
  component_first_ = arena.allocate<std::uint32_t>(n);
  piece_parent_ = arena.allocate<std::uint32_t>(k);
  piece_count_ = arena.allocate<std::uint32_t>(k);
  piece_first_ = arena.allocate<std::uint32_t>(k);
  group_n_ = arena.allocate<std::uint32_t>(k);
  piece_output_ = arena.allocate<std::uint32_t>(k);
  cursor_ = arena.allocate<std::uint32_t>(k);
  piece_cx_ = arena.allocate<float>(k);
  piece_cy_ = arena.allocate<float>(k);
  group_sx_ = arena.allocate<float>(k);
  group_sy_ = arena.allocate<float>(k);
  scratch_.points = arena.allocate<Vec2f>(GeometryScratch::points_for(n));
  scratch_.keys = arena.allocate<std::uint64_t>(GeometryScratch::keys_for(n));
  if (arena.is_counting()) return Status::ok;  // required_bytes(): storage counted, nothing to set up
  if (label_size_ == nullptr || label_piece_ == nullptr || component_first_ == nullptr || piece_parent_ == nullptr || piece_count_ == nullptr ||
      piece_first_ == nullptr || group_n_ == nullptr || piece_output_ == nullptr || cursor_ == nullptr ||
      piece_cx_ == nullptr || piece_cy_ == nullptr || group_sx_ == nullptr || group_sy_ == nullptr ||
      scratch_.points == nullptr || scratch_.keys == nullptr) {
    return Status::capacity_exceeded;
  }
  initialized_ = true;
  return Status::ok;
}

void Assembler::classify_components(const std::uint32_t* labels, std::uint32_t n, std::uint32_t label_count,
                                    ClusterStats& stats) noexcept {
  for (std::uint32_t label = 0; label < label_count; ++label) label_size_[label] = 0;
  component_total_ = 0;
  for_each_run(labels, n, [&](std::uint32_t label, std::uint32_t begin, std::uint32_t end) {
    if (label_size_[label] == 0) component_first_[component_total_++] = begin;
    label_size_[label] += end - begin;
  });
  piece_total_ = 0;
  // Components in order of their first point number the pieces by smallest point index.
  for (std::uint32_t k = 0; k < component_total_; ++k) {
    const std::uint32_t i = component_first_[k];
    const std::uint32_t label = labels[i];
    const std::uint32_t size = label_size_[label];
    ++stats.components;
    if (size < config_.min_points) {
      label_piece_[label] = kSmall;
      ++stats.small_clusters;
      stats.small_cluster_points += size;
    } else if (size > config_.max_points) {
      label_piece_[label] = kLarge;
      ++stats.large_clusters;
      stats.large_cluster_points += size;
    } else if (piece_total_ == config_.max_clusters) {
      label_piece_[label] = kOverCapacity;
      ++stats.capacity_clusters;
      stats.capacity_cluster_points += size;
    } else {
      const std::uint32_t piece = piece_total_++;
      label_piece_[label] = piece;
      piece_parent_[piece] = piece;
      piece_count_[piece] = size;
      piece_first_[piece] = i;
    }
  }
}

std::uint32_t Assembler::find_piece(std::uint32_t piece) noexcept {
  while (piece_parent_[piece] != piece) {
    piece_parent_[piece] = piece_parent_[piece_parent_[piece]];  // path halving
    piece = piece_parent_[piece];
  }
  return piece;
}

void Assembler::piece_centroids(PointView points, const std::uint32_t* labels, std::uint32_t n) noexcept {
  for (std::uint32_t p = 0; p < piece_total_; ++p) group_sx_[p] = group_sy_[p] = 0.0F;
  // Sums relative to the piece's first point keep float precision far from the sensor.
  for_each_run(labels, n, [&](std::uint32_t label, std::uint32_t begin, std::uint32_t end) {
    const std::uint32_t piece = label_piece_[label];
    if (piece >= kOverCapacity) return;
    const PointXYZI& ref = points[piece_first_[piece]];
    float sx = group_sx_[piece], sy = group_sy_[piece];  // the same additions, in the same order
    for (std::uint32_t i = begin; i < end; ++i) {
      sx += points[i].x - ref.x;
      sy += points[i].y - ref.y;
    }
    group_sx_[piece] = sx;
    group_sy_[piece] = sy;
  });
  for (std::uint32_t p = 0; p < piece_total_; ++p) {
    const PointXYZI& ref = points[piece_first_[p]];
    const float inv = 1.0F / static_cast<float>(piece_count_[p]);
    piece_cx_[p] = ref.x + group_sx_[p] * inv;
    piece_cy_[p] = ref.y + group_sy_[p] * inv;
  }
}

void Assembler::merge_pass(ClusterStats& stats) noexcept {
  // Groups at the start of the pass are compared on their centroids at that moment
  // (stored at the root); unions found in the pass take effect for the next pass.
  const float limit = config_.merge_distance_m * config_.merge_distance_m;
  std::uint32_t* roots = cursor_;  // scratch for this pass
  std::uint32_t root_count = 0;
  for (std::uint32_t p = 0; p < piece_total_; ++p) {
    if (piece_parent_[p] == p) roots[root_count++] = p;
  }
  for (std::uint32_t a = 0; a < root_count; ++a) {
    for (std::uint32_t b = a + 1; b < root_count; ++b) {
      const float dx = piece_cx_[roots[a]] - piece_cx_[roots[b]];
      const float dy = piece_cy_[roots[a]] - piece_cy_[roots[b]];
      if (!(dx * dx + dy * dy <= limit)) continue;
      const std::uint32_t ra = find_piece(roots[a]);
      const std::uint32_t rb = find_piece(roots[b]);
      if (ra == rb) continue;
      piece_parent_[ra < rb ? rb : ra] = ra < rb ? ra : rb;
      ++stats.merges;
    }
  }
  // New centroid of each merged group: the point-weighted mean of its old groups.
  for (std::uint32_t r = 0; r < root_count; ++r) {
    const std::uint32_t root = find_piece(roots[r]);
    group_sx_[root] = group_sy_[root] = 0.0F;
    group_n_[root] = 0;
  }
  for (std::uint32_t r = 0; r < root_count; ++r) {
    const std::uint32_t old_root = roots[r];
    const std::uint32_t root = find_piece(old_root);
    const float weight = static_cast<float>(piece_count_[old_root]);
    group_sx_[root] += (piece_cx_[old_root] - piece_cx_[root]) * weight;
    group_sy_[root] += (piece_cy_[old_root] - piece_cy_[root]) * weight;
    group_n_[root] += piece_count_[old_root];
  }
  for (std::uint32_t r = 0; r < root_count; ++r) {
    const std::uint32_t root = roots[r];
    if (find_piece(root) != root) continue;
    const float inv = 1.0F / static_cast<float>(group_n_[root]);
    piece_cx_[root] += group_sx_[root] * inv;
    piece_cy_[root] += group_sy_[root] * inv;
    piece_count_[root] = group_n_[root];
  }
}

Status Assembler::emit(PointView points, const std::uint32_t* labels, std::uint32_t n, ClusterSet& out) noexcept {
  ClusterStats& stats = out.mutable_stats();
  VectorRef<Cluster>& clusters = out.mutable_clusters();
  VectorRef<std::uint32_t>& indices = out.mutable_indices();
  Status status = Status::ok;
  std::uint32_t total = 0;
  for (std::uint32_t p = 0; p < piece_total_; ++p) piece_output_[p] = kNoOutput;
  // Pieces in id order meet each group first at its smallest point index.
  for (std::uint32_t p = 0; p < piece_total_; ++p) {
    const std::uint32_t root = find_piece(p);
    if (root != p) continue;
    const std::uint32_t count = piece_count_[root];
    if (clusters.full() || indices.capacity() - total < count) {
      ++stats.capacity_clusters;
      stats.capacity_cluster_points += count;
      status = Status::capacity_exceeded;
      continue;
    }
    piece_output_[root] = static_cast<std::uint32_t>(clusters.size());
    cursor_[clusters.size()] = total;
    Cluster c;
    c.first = total;
    c.count = count;
    clusters.push_back(c);
    total += count;
  }
  for (std::uint32_t p = 0; p < piece_total_; ++p) piece_output_[p] = piece_output_[find_piece(p)];
  // From here on label_piece_ maps a label straight to its output cluster.
  for (std::uint32_t k = 0; k < component_total_; ++k) {
    const std::uint32_t label = labels[component_first_[k]];
    const std::uint32_t piece = label_piece_[label];
    label_piece_[label] = piece >= kOverCapacity ? kNoOutput : piece_output_[piece];
  }
  indices.resize(total);
  std::uint32_t* const index = indices.data();  // cursors stay inside [0, total) by construction
  for_each_run(labels, n, [&](std::uint32_t label, std::uint32_t begin, std::uint32_t end) {
    const std::uint32_t output = label_piece_[label];
    if (output == kNoOutput) return;
    std::uint32_t* const at = index + cursor_[output];
    for (std::uint32_t i = begin; i < end; ++i) at[i - begin] = i;
    cursor_[output] += end - begin;
  });
  for (std::size_t k = 0; k < clusters.size(); ++k) {
    Cluster& c = clusters[k];
    describe_cluster(points, out.indices(c), scratch_, c);
  }
  stats.clustered_points = total;
  return status;
}

Status Assembler::assemble(PointView points, const std::uint32_t* labels, std::uint32_t n, std::uint32_t label_count,
                           ClusterSet& out) noexcept {
  if (!initialized_) return Status::not_initialized;
  ClusterStats& stats = out.mutable_stats();
  classify_components(labels, n, label_count, stats);
  if (config_.use_rings && config_.merge_passes > 0 && piece_total_ > 1) {
    piece_centroids(points, labels, n);
    for (std::uint32_t pass = 0; pass < config_.merge_passes; ++pass) merge_pass(stats);
  }
  const Status status = emit(points, labels, n, out);
  return stats.capacity_clusters > 0 ? Status::capacity_exceeded : status;
}

}  // namespace otl::cluster::detail
