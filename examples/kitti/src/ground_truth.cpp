#include "otl/kitti/ground_truth.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace otl::kitti {
namespace {

/// A label's velodyne box with a conservative axis-aligned square around its footprint, so
/// most points are rejected without box_contains' trigonometry.
struct PreparedBox {
  otl::Box3 box;
  float reach_m = 0.0F;  ///< >= half the footprint diagonal
  bool usable = false;   ///< a 3D box with positive size (DontCare has none)
};

PreparedBox prepare_box(const Label& label, const Calibration& calib) {
  PreparedBox p;
  if (label.type == ObjectType::dont_care) return p;
  p.box = label_box_velodyne(label, calib);
  const otl::Vec3f& s = p.box.size;
  p.usable = s.x() > 0.0F && s.y() > 0.0F && s.z() > 0.0F && std::isfinite(p.box.center.x()) &&
             std::isfinite(p.box.center.y()) && std::isfinite(p.box.center.z());
  // (l + w) / 2 >= sqrt(l^2 + w^2) / 2; the margin covers rounding in box_contains.
  p.reach_m = 0.5F * (s.x() + s.y()) + 1e-3F;
  return p;
}

bool contains(const PreparedBox& p, const PointXYZI& q) {
  if (!p.usable) return false;
  if (!(std::fabs(q.x - p.box.center.x()) <= p.reach_m && std::fabs(q.y - p.box.center.y()) <= p.reach_m)) {
    return false;
  }
  return box_contains(p.box, otl::Vec3f(q.x, q.y, q.z));
}

/// Which boxes each point lies in, as compressed rows: point i is in boxes
/// box_of[start[i] .. start[i + 1]); box_points[b] counts box b's points.
struct BoxMembership {
  std::vector<std::uint32_t> start;
  std::vector<std::uint32_t> box_of;
  std::vector<std::uint32_t> box_points;
};

BoxMembership find_box_members(otl::PointView points, const std::vector<PreparedBox>& boxes) {
  BoxMembership m;
  m.start.reserve(points.size() + 1);
  m.start.push_back(0);
  m.box_points.assign(boxes.size(), 0);
  for (const PointXYZI& q : points) {
    for (std::size_t b = 0; b < boxes.size(); ++b) {
      if (!contains(boxes[b], q)) continue;
      m.box_of.push_back(static_cast<std::uint32_t>(b));
      ++m.box_points[b];
    }
    m.start.push_back(static_cast<std::uint32_t>(m.box_of.size()));
  }
  return m;
}

}  // namespace

std::int32_t learning_class(ObjectType type) noexcept {
  switch (type) {
    case ObjectType::car:
    case ObjectType::van:
      return 0;
    case ObjectType::pedestrian:
    case ObjectType::person_sitting:
      return 1;
    case ObjectType::cyclist:
      return 2;
    case ObjectType::truck:
    case ObjectType::tram:
    case ObjectType::misc:
    case ObjectType::dont_care:
      break;
  }
  return -1;
}

std::vector<ClusterTruth> match_clusters_to_labels(otl::PointView points, const std::vector<std::uint32_t>& offsets,
                                                   const std::vector<std::uint32_t>& indices,
                                                   const std::vector<Label>& labels, const Calibration& calib,
                                                   float min_box_fraction) {
  const std::size_t cluster_count = offsets.empty() ? 0 : offsets.size() - 1;
  std::vector<ClusterTruth> truth(cluster_count);
  if (cluster_count == 0 || labels.empty()) return truth;

  std::vector<PreparedBox> boxes;
  boxes.reserve(labels.size());
  for (const Label& label : labels) boxes.push_back(prepare_box(label, calib));
  const BoxMembership members = find_box_members(points, boxes);

  // held[k * B + b]: points of cluster k inside box b.
  const std::size_t box_count = boxes.size();
  std::vector<std::uint32_t> held(cluster_count * box_count, 0);
  for (std::size_t k = 0; k < cluster_count; ++k) {
    const std::size_t end = std::min<std::size_t>(offsets[k + 1], indices.size());
    for (std::size_t j = offsets[k]; j < end; ++j) {
      const std::uint32_t i = indices[j];
      if (i >= points.size()) continue;
      for (std::uint32_t m = members.start[i]; m < members.start[i + 1]; ++m) ++held[k * box_count + members.box_of[m]];
    }
  }

  for (std::size_t k = 0; k < cluster_count; ++k) {
    int best = -1;
    for (std::size_t b = 0; b < box_count; ++b) {
      const std::uint32_t n = held[k * box_count + b];
      const bool enough = n > 0 && static_cast<double>(n) >= static_cast<double>(min_box_fraction) *
                                                                 static_cast<double>(members.box_points[b]);
      // Strictly more points replaces the best, so ties keep the lower label index.
      if (enough && (best < 0 || n > held[k * box_count + static_cast<std::size_t>(best)])) best = static_cast<int>(b);
    }
    if (best < 0) continue;
    const auto b = static_cast<std::size_t>(best);
    ClusterTruth& t = truth[k];
    t.label = best;
    t.class_id = learning_class(labels[b].type);
    t.ignored_object = t.class_id < 0;
    t.box_fraction = static_cast<float>(static_cast<double>(held[k * box_count + b]) /
                                        static_cast<double>(members.box_points[b]));
  }
  return truth;
}

}  // namespace otl::kitti
