#include "otl/replay/teacher.hpp"

#include <algorithm>

#include "otl/replay/evaluation.hpp"

namespace otl::replay {

GroundTruthTeacher::GroundTruthTeacher(const pipeline::PipelineConfig& config)
    : wiring_(config.wiring),
      max_pending_(config.discriminator.max_pending_per_track),
      forest_(std::make_unique<posix::ArenaOwned<orf::Forest>>(config.forest)) {
  status_ = forest_->status;
  if (status_ == Status::ok) status_ = selector_.init(config.selection);
}

std::int32_t GroundTruthTeacher::leading_class(const TrackTruth& t) noexcept {
  const auto best = static_cast<std::size_t>(std::max_element(t.votes.begin(), t.votes.end()) - t.votes.begin());
  if (t.votes[best] == 0 || best == kBackground) return label::kUnknownClass;
  return static_cast<std::int32_t>(best);
}

void GroundTruthTeacher::offer(std::int32_t class_id, Span<const float> features, bool learn) {
  ++offered_[static_cast<std::size_t>(class_id)];
  if (!selector_.keep(class_id)) return;
  selector_.count_learned(class_id);
  if (learn) forest().update(features, static_cast<std::uint32_t>(class_id));
}

void GroundTruthTeacher::retire_stale(std::uint32_t frame) {
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    it = frame - it->second.last_frame > kRetireAfterFrames ? tracks_.erase(it) : std::next(it);
  }
}

void GroundTruthTeacher::observe(const pipeline::Pipeline& pipeline, const std::vector<kitti::ClusterTruth>& truths,
                                 bool learn) {
  if (status_ != Status::ok) return;
  const auto clusters = pipeline.clusters();
  const bool tracked = wiring_ == pipeline::Wiring::full;
  for (std::size_t c = 0; c < clusters.size() && c < truths.size(); ++c) {
    const pipeline::ClusterOutput& out = clusters[c];
    if (out.descriptor_status != Status::ok || (tracked && out.track_id == 0)) continue;
    std::uint32_t truth = 0;
    const bool known = truth_class(truths[c], truth);
    const Span<const float> features = pipeline.features(c);
    if (!tracked) {
      if (known && truth != report::kUnlabelled) offer(static_cast<std::int32_t>(truth), features, learn);
      continue;
    }
    TrackTruth& track = tracks_[out.track_id];
    track.last_frame = pipeline.frame_index();
    if (known) {
      const std::int32_t before = leading_class(track);
      ++track.votes[truth == report::kUnlabelled ? kBackground : truth];
      const std::int32_t now = leading_class(track);
      if (before == label::kUnknownClass && now != label::kUnknownClass) {
        for (const std::vector<float>& f : track.pending) offer(now, Span<const float>(f.data(), f.size()), learn);
        track.pending.clear();
      }
      if (truth != report::kUnlabelled) offer(static_cast<std::int32_t>(truth), features, learn);
      continue;
    }
    const std::int32_t cls = leading_class(track);
    if (cls != label::kUnknownClass) {
      offer(cls, features, learn);
      continue;
    }
    if (track.pending.size() >= max_pending_) {
      track.pending.pop_front();
      ++pending_dropped_;
    }
    track.pending.emplace_back(features.begin(), features.end());
  }
  if (tracked) retire_stale(pipeline.frame_index());
}

}  // namespace otl::replay
