#include "otl/replay/evaluation.hpp"

#include <algorithm>

#include "otl/kitti/label_input.hpp"
#include "otl/label/camera.hpp"

namespace otl::replay {
namespace {

constexpr float kNearPlaneM = 0.1F;

/// At least half of the box lies inside one DontCare region.
bool in_dont_care(const Box2& box, const std::vector<kitti::Label>& labels) {
  for (const kitti::Label& l : labels) {
    if (l.type != kitti::ObjectType::dont_care) continue;
    if (intersection(box, l.box2).area() >= 0.5F * box.area()) return true;
  }
  return false;
}

/// At least half of the cluster's points lie inside one labelled box: a piece of an object
/// (e.g. the visible part of an occluded car) that holds less than half of that box's points.
/// It is not the object, but not background either.
bool is_fragment(PointView points, Span<const std::uint32_t> members, const kitti::Frame& frame) {
  for (const kitti::Label& l : frame.labels) {
    if (l.type == kitti::ObjectType::dont_care) continue;
    const Box3 box = kitti::label_box_velodyne(l, *frame.calibration);
    std::size_t inside = 0;
    for (const std::uint32_t k : members) {
      const PointXYZI& q = points[k];
      inside += kitti::box_contains(box, Vec3f(q.x, q.y, q.z)) ? 1U : 0U;
    }
    if (2 * inside >= members.size() && inside > 0) return true;
  }
  return false;
}

}  // namespace

std::vector<kitti::ClusterTruth> truth_of_clusters(PointView points, const std::vector<std::uint32_t>& offsets,
                                                   const std::vector<std::uint32_t>& indices,
                                                   const kitti::Frame& frame) {
  if (!frame.has_labels) return {};
  std::vector<kitti::ClusterTruth> truths =
      kitti::match_clusters_to_labels(points, offsets, indices, frame.labels, *frame.calibration);
  // KITTI annotates what the camera sees, minus DontCare regions: elsewhere a cluster has
  // no ground truth, which is not the same as being background.  The cluster's image
  // footprint is the bounding box of its projected points (tighter than its 3D box's).
  const Projection projection = frame.calibration->velo_to_image();
  const Box2 image{0.0F, 0.0F, kitti::kImageWidthPx, kitti::kImageHeightPx};
  for (std::size_t i = 0; i < truths.size(); ++i) {
    if (truths[i].label >= 0) continue;
    const Span<const std::uint32_t> members(indices.data() + offsets[i], offsets[i + 1] - offsets[i]);
    Box2 footprint{1e9F, 1e9F, -1e9F, -1e9F};
    for (const std::uint32_t k : members) {
      if (k >= points.size()) continue;
      const PointXYZI& q = points[k];
      Vec2f px;
      if (!projection.project(Vec3f(q.x, q.y, q.z), px, kNearPlaneM)) continue;
      footprint = Box2{std::min(footprint.x1, px.x()), std::min(footprint.y1, px.y()), std::max(footprint.x2, px.x()),
                       std::max(footprint.y2, px.y())};
    }
    const Box2 visible = intersection(footprint, image);
    if (visible.area() <= 0.0F || in_dont_care(visible, frame.labels) || is_fragment(points, members, frame)) {
      truths[i].ignored_object = true;
    }
  }
  return truths;
}

std::vector<kitti::ClusterTruth> truth_of_step(const pipeline::Pipeline& pipeline, const kitti::Frame& frame) {
  if (!frame.has_labels) return {};
  std::vector<std::uint32_t> offsets{0};
  std::vector<std::uint32_t> indices;
  for (std::size_t i = 0; i < pipeline.clusters().size(); ++i) {
    const Span<const std::uint32_t> members = pipeline.cluster_indices(i);
    indices.insert(indices.end(), members.begin(), members.end());
    offsets.push_back(static_cast<std::uint32_t>(indices.size()));
  }
  return truth_of_clusters(pipeline.cloud(), offsets, indices, frame);
}

bool truth_class(const kitti::ClusterTruth& truth, std::uint32_t& class_id) noexcept {
  if (truth.ignored_object) return false;
  class_id = truth.class_id < 0 ? report::kUnlabelled : static_cast<std::uint32_t>(truth.class_id);
  return true;
}

void PseudoLabelScorer::add_frame(std::uint32_t frame, const std::vector<kitti::ClusterTruth>& truths) {
  for (std::size_t c = 0; c < truths.size(); ++c) {
    std::uint32_t cls = 0;
    if (!truth_class(truths[c], cls)) continue;
    entries_[Key{frame, static_cast<std::uint32_t>(c)}].truth = cls;
  }
}

void PseudoLabelScorer::add_samples(const label::SampleBatch& samples) {
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const label::SampleInfo& info = samples.info(i);
    const auto it = entries_.find(Key{info.frame, info.cluster});
    if (it == entries_.end()) {
      if (info.frame < settled_before_) {
        ++late_samples_;  // its cluster may have had ground truth: it cannot be told any more
      } else {
        ++samples_without_truth_;  // frame without labels, or an ignored object
      }
      continue;
    }
    it->second.pseudo_label = static_cast<std::uint32_t>(info.label);
  }
}

void PseudoLabelScorer::score(const Entry& entry, report::PseudoLabelQuality& into) {
  if (entry.truth == report::kUnlabelled && entry.pseudo_label == report::kUnlabelled) return;  // background
  into.add(entry.truth, entry.pseudo_label);
}

void PseudoLabelScorer::settle_before(std::uint32_t frame) {
  // Entries are ordered by frame: the settled ones are a prefix.
  auto it = entries_.begin();
  for (; it != entries_.end() && it->first.first < frame; ++it) score(it->second, settled_);
  entries_.erase(entries_.begin(), it);
  settled_before_ = std::max(settled_before_, frame);
}

bool PseudoLabelScorer::truth(std::uint32_t frame, std::uint32_t cluster, std::uint32_t& class_id) const {
  const auto it = entries_.find(Key{frame, cluster});
  if (it == entries_.end()) return false;
  class_id = it->second.truth;
  return true;
}

report::PseudoLabelQuality PseudoLabelScorer::quality() const {
  report::PseudoLabelQuality q = settled_;
  for (const auto& [key, entry] : entries_) score(entry, q);
  return q;
}

void collect_labelled_rows(const pipeline::Pipeline& pipeline, const std::vector<kitti::ClusterTruth>& truths,
                           std::vector<LabelledRow>& out) {
  for (std::size_t c = 0; c < truths.size() && c < pipeline.clusters().size(); ++c) {
    std::uint32_t cls = 0;
    if (!truth_class(truths[c], cls) || cls == report::kUnlabelled) continue;
    if (pipeline.clusters()[c].descriptor_status != Status::ok) continue;
    const Span<const float> f = pipeline.features(c);
    out.push_back(LabelledRow{std::vector<float>(f.begin(), f.end()), cls});
  }
}

report::ConfusionMatrix score_forest(const orf::Forest& forest, const std::vector<LabelledRow>& rows) {
  report::ConfusionMatrix m(forest.config().num_classes);
  std::vector<float> distribution(forest.config().num_classes);
  for (const LabelledRow& row : rows) {
    std::uint32_t predicted = 0;
    const Status s = forest.predict(Span<const float>(row.features.data(), row.features.size()),
                                    Span<float>(distribution.data(), distribution.size()), predicted);
    m.add(row.class_id, s == Status::ok ? predicted : report::kUnlabelled);
  }
  return m;
}

}  // namespace otl::replay
