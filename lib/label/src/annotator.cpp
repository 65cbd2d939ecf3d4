#include "otl/label/annotator.hpp"

#include <algorithm>
#include <cmath>

namespace otl::label {
namespace {

bool in_range(float v, float lo, float hi) noexcept { return std::isfinite(v) && v >= lo && v <= hi; }

/// Truncation toward zero, as the reference's int(double) casts (saturated for huge values).
int truncate(float v) noexcept {
  constexpr float kLimit = 2.0e9F;
  if (!(v < kLimit)) return static_cast<int>(kLimit);
  if (!(v > -kLimit)) return -static_cast<int>(kLimit);
  return static_cast<int>(v);
}

bool detection_finite(const Detection2D& d) noexcept {
  return std::isfinite(d.score) && std::isfinite(d.box.x1) && std::isfinite(d.box.y1) && std::isfinite(d.box.x2) &&
         std::isfinite(d.box.y2);
}

bool detection_well_formed(const Detection2D& d) noexcept {
  return std::isfinite(d.score) && is_known_class(d.class_id) && d.box.valid() && d.box.area() > 0.0F;
}

Box3 projected_box(const cluster::Cluster& c, BoxSource source) noexcept {
  return source == BoxSource::oriented ? c.box : reference_box(c.centroid, c.box.size);
}

}  // namespace

Status AnnotatorConfig::validate() const noexcept {
  if (!in_range(min_detection_score, 0.0F, 1.0F) || !(min_detection_score < 1.0F)) return Status::invalid_config;
  for (float t : iou_threshold) {
    if (!in_range(t, 0.0F, 1.0F) || !(t > 0.0F)) return Status::invalid_config;
  }
  if (box_source != BoxSource::oriented && box_source != BoxSource::reference_axis_aligned) return Status::invalid_config;
  if (iou != IouArithmetic::continuous && iou != IouArithmetic::reference_integer) return Status::invalid_config;
  if (!in_range(near_plane_m, 0.0F, 100.0F) || !(near_plane_m > 0.0F)) return Status::invalid_config;
  if (max_clusters == 0 || max_clusters > kMaxAnnotatorClusters) return Status::invalid_config;
  if (max_detections == 0 || max_detections > kMaxAnnotatorDetections) return Status::invalid_config;
  if (max_candidates == 0 || max_candidates > kMaxAnnotatorCandidates) return Status::invalid_config;
  return Status::ok;
}

AnnotatorConfig AnnotatorConfig::reference_preset() noexcept {
  AnnotatorConfig config;
  for (float& t : config.iou_threshold) t = 0.5F;
  config.box_source = BoxSource::reference_axis_aligned;
  config.iou = IouArithmetic::reference_integer;
  return config;
}

float reference_integer_iou(const Box2& projected, const Box2& detection) noexcept {
  if (!projected.valid() || !detection.valid()) return 0.0F;
  const int du0 = truncate(detection.x1);
  const int dv0 = truncate(detection.y1);
  const int du1 = truncate(detection.x2);
  const int dv1 = truncate(detection.y2);
  const int x0 = std::max(truncate(projected.x1), du0);
  const int y0 = std::max(truncate(projected.y1), dv0);
  const int x1 = std::min(truncate(projected.x2), du1);
  const int y1 = std::min(truncate(projected.y2), dv1);
  // 64-bit products: the coordinates are saturated at 2e9, their differences at 4e9.
  const std::int64_t inter = std::int64_t{std::max(x1 - x0, 0)} * std::int64_t{std::max(y1 - y0, 0)};
  if (inter <= 0) return 0.0F;
  const std::int64_t area_p = std::llabs(std::int64_t{truncate(projected.x2 - projected.x1)} *
                                         std::int64_t{truncate(projected.y2 - projected.y1)});
  const std::int64_t area_d = std::llabs((std::int64_t{du1} - du0) * (std::int64_t{dv1} - dv0));
  const std::int64_t uni = area_p + area_d - inter;
  if (uni <= 0) return 0.0F;
  return static_cast<float>(static_cast<double>(inter) / static_cast<double>(uni));
}

std::size_t Annotator::required_bytes(const AnnotatorConfig& config) noexcept {
  Annotator probe;
  return bytes_taken_by([&](Arena& arena) { return probe.init(config, arena); });
}

Status Annotator::init(const AnnotatorConfig& config, Arena& arena) noexcept {
  initialized_ = false;
  const Status valid = config.validate();
  if (valid != Status::ok) return valid;
  if (candidates_.init(arena, config.max_candidates) != Status::ok ||
      usable_.init(arena, config.max_detections) != Status::ok ||
      detection_taken_.init(arena, config.max_detections) != Status::ok) {
    return Status::capacity_exceeded;
  }
  if (arena.is_counting()) return Status::ok;  // required_bytes(): storage counted, nothing to set up
  config_ = config;
  stats_ = AnnotatorStats{};
  initialized_ = true;
  return Status::ok;
}

Status Annotator::annotate(Span<const cluster::Cluster> clusters, Span<const Detection2D> detections,
                           const CameraModel& camera, Span<Annotation> out) noexcept {
  if (!initialized_) return Status::not_initialized;
  if (out.size() < clusters.size() || camera.validate() != Status::ok) return Status::invalid_argument;
  stats_ = AnnotatorStats{};
  project_clusters(clusters, camera, out);
  select_detections(detections);
  collect_candidates(std::min<std::size_t>(clusters.size(), config_.max_clusters), detections, out);
  match(detections, out);

  if (stats_.clusters_non_finite > 0 || stats_.detections_non_finite > 0) return Status::non_finite_input;
  if (stats_.clusters_over_capacity > 0 || stats_.detections_over_capacity > 0 || stats_.candidates_dropped > 0) {
    return Status::capacity_exceeded;
  }
  return Status::ok;
}

void Annotator::project_clusters(Span<const cluster::Cluster> clusters, const CameraModel& camera,
                                 Span<Annotation> out) noexcept {
  for (std::size_t i = 0; i < clusters.size(); ++i) {
    Annotation& a = out[i];
    a = Annotation{};
    if (i >= config_.max_clusters) {
      ++stats_.clusters_over_capacity;
      continue;
    }
    a.visibility = project_box_visibility(projected_box(clusters[i], config_.box_source), camera,
                                          config_.near_plane_m, a.image_box);
    a.in_image = a.visibility == BoxVisibility::in_image;
    switch (a.visibility) {
      case BoxVisibility::in_image:
        ++stats_.clusters_in_image;
        break;
      case BoxVisibility::behind_camera:
        ++stats_.clusters_behind_camera;
        break;
      case BoxVisibility::outside_image:
        ++stats_.clusters_outside_image;
        break;
      case BoxVisibility::non_finite:
        ++stats_.clusters_non_finite;
        break;
    }
    if (!a.in_image) a.image_box = Box2{};
  }
}

void Annotator::select_detections(Span<const Detection2D> detections) noexcept {
  usable_.clear();
  detection_taken_.clear();
  for (std::size_t j = 0; j < detections.size(); ++j) {
    if (j >= config_.max_detections) {
      ++stats_.detections_over_capacity;
      continue;
    }
    (void)detection_taken_.push_back(0);
    const Detection2D& d = detections[j];
    if (!detection_well_formed(d)) {
      ++stats_.detections_malformed;
      if (!detection_finite(d)) ++stats_.detections_non_finite;
    } else if (!(d.score > config_.min_detection_score)) {
      ++stats_.detections_below_score;
    } else {
      ++stats_.detections_used;
      (void)usable_.push_back(static_cast<std::uint32_t>(j));
    }
  }
}

float Annotator::pair_iou(const Box2& projected, const Box2& detection) const noexcept {
  return config_.iou == IouArithmetic::reference_integer ? reference_integer_iou(projected, detection)
                                                         : iou(projected, detection);
}

void Annotator::collect_candidates(std::size_t cluster_count, Span<const Detection2D> detections,
                                   Span<const Annotation> out) noexcept {
  candidates_.clear();
  for (std::size_t i = 0; i < cluster_count; ++i) {
    if (!out[i].in_image) continue;
    for (std::uint32_t j : usable_) {
      const Detection2D& d = detections[j];
      const float overlap = pair_iou(out[i].image_box, d.box);
      if (!(overlap > 0.0F) || !(overlap >= config_.iou_threshold[d.class_id])) continue;
      if (candidates_.push_back(Candidate{static_cast<std::uint32_t>(i), j, overlap}) != Status::ok) {
        ++stats_.candidates_dropped;
      }
    }
  }
  stats_.candidates = static_cast<std::uint32_t>(candidates_.size());
}

void Annotator::match(Span<const Detection2D> detections, Span<Annotation> out) noexcept {
  // A total order (IoU desc, cluster asc, detection asc): the greedy result is unique.
  std::sort(candidates_.begin(), candidates_.end(), [](const Candidate& a, const Candidate& b) {
    if (a.iou != b.iou) return a.iou > b.iou;
    if (a.cluster != b.cluster) return a.cluster < b.cluster;
    return a.detection < b.detection;
  });
  for (const Candidate& c : candidates_) {
    Annotation& a = out[c.cluster];
    if (a.class_id != kUnknownClass || detection_taken_[c.detection] != 0) continue;
    const Detection2D& d = detections[c.detection];
    detection_taken_[c.detection] = 1;
    a.class_id = d.class_id;
    a.detection_score = d.score;
    a.iou = c.iou;
    a.detection = static_cast<std::int32_t>(c.detection);
    ++stats_.matches;
  }
}

}  // namespace otl::label
