#include "otl/cluster/kdtree_clusterer.hpp"

namespace otl::cluster {

std::size_t KdTreeClusterer::required_bytes(const ClusterConfig& config) noexcept {
  KdTreeClusterer probe;
  return bytes_taken_by([&](Arena& arena) { return probe.init(config, arena); });
}

Status KdTreeClusterer::init(const ClusterConfig& config, Arena& arena) noexcept {
  initialized_ = false;
  if (!kdtree_available() || config.validate() != Status::ok) return Status::invalid_config;
  config_ = config;
  const std::size_t n = config.max_input_points;
  const Status status = assembler_.init(config, arena);
  if (status != Status::ok) return status;
  labels_ = arena.allocate<std::uint32_t>(n);
  ring_order_ = arena.allocate<std::uint32_t>(n);
  local_label_ = arena.allocate<std::uint32_t>(n);
  xy_ = arena.allocate<float>(2 * n);
  scratch_.queue = arena.allocate<std::uint32_t>(n);
  scratch_.found = arena.allocate<std::uint32_t>(n);
  scratch_.covered = arena.allocate<std::uint8_t>(n);
  if (arena.is_counting()) return Status::ok;  // required_bytes(): storage counted, nothing to set up
  if (labels_ == nullptr || ring_order_ == nullptr || local_label_ == nullptr || xy_ == nullptr ||
      scratch_.queue == nullptr || scratch_.found == nullptr || scratch_.covered == nullptr) {
    return Status::capacity_exceeded;
  }
  initialized_ = true;
  return Status::ok;
}

Status KdTreeClusterer::cluster(PointView points, ClusterSet& out) noexcept {
  if (!initialized_) return Status::not_initialized;
  if (!out.initialized()) return Status::invalid_argument;
  const std::uint32_t n = detail::begin_frame(points, config_, out);
  ClusterStats& stats = out.mutable_stats();
  reported_points_ = 0;
  // Group the admitted points by ring (ascending index inside each ring).
  std::uint32_t ring_begin[kRingCount + 1] = {};
  for (std::uint32_t i = 0; i < n; ++i) {
    // labels_ holds the ring of each admitted point until the components overwrite it.
    labels_[i] = detail::kNoLabel;
    if (!detail::admit(points[i], config_, stats)) continue;
    labels_[i] = detail::ring_of(points[i], config_);
    ++ring_begin[labels_[i] + 1];
  }
  for (std::size_t r = 0; r < kRingCount; ++r) ring_begin[r + 1] += ring_begin[r];
  std::uint32_t cursor[kRingCount];
  for (std::size_t r = 0; r < kRingCount; ++r) cursor[r] = ring_begin[r];
  for (std::uint32_t i = 0; i < n; ++i) {
    if (labels_[i] == detail::kNoLabel) continue;
    const std::uint32_t k = cursor[labels_[i]]++;
    ring_order_[k] = i;
    xy_[2 * k] = points[i].x;
    xy_[2 * k + 1] = points[i].y;
  }
  for (std::uint32_t r = 0; r < kRingCount; ++r) {
    const std::uint32_t begin = ring_begin[r];
    const std::uint32_t count = ring_begin[r + 1] - begin;
    if (count == 0) continue;
    const Status status = detail::kdtree_components(xy_ + 2 * static_cast<std::size_t>(begin), count,
                                                    detail::ring_tolerance(config_, r), scratch_, local_label_ + begin,
                                                    reported_points_);
    if (status != Status::ok) {
      out.clear();
      out.set_status(status);
      return status;
    }
    // Labels unique across rings: offset by the ring's first entry.
    for (std::uint32_t k = begin; k < begin + count; ++k) labels_[ring_order_[k]] = begin + local_label_[k];
  }
  const Status status = detail::frame_status(stats, assembler_.assemble(points, labels_, n, n, out));
  out.set_status(status);
  return status;
}

}  // namespace otl::cluster
