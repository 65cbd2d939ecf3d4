#pragma once
// The gt_balanced_teacher comparator of `otl replay` (docs/replay.md, "Comparators"): a forest
// taught by ground truth under the camera-taught forest's own rules, so the ratio
// learned / gt_balanced_teacher measures what the camera's labels cost, nothing else.
//
// Same candidates: the clusters the Label Generator would label (with the tracker: the
// clusters associated with a track; without it: every described cluster).  Same track rule
// ("all the samples of a track become learnable", out-of-camera ones included): a track's
// ground-truth class is the leading class among its clusters that have ground truth
// (background counts as a class that labels nothing); a candidate with ground truth of its
// own is labelled with it, one without (outside the image, DontCare, a fragment) with its
// track's leading class, and waits in a pending window of the discriminator's size
// (max_pending_per_track, oldest dropped) until its track has one.  Same class balance
// (a SampleSelector with the pipeline's selection config and seed) and the same forest
// configuration.

#include <array>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <vector>

#include "otl/kitti/ground_truth.hpp"
#include "otl/label/sample_selector.hpp"
#include "otl/orf/forest.hpp"
#include "otl/pipeline/pipeline.hpp"
#include "otl/posix/arena_owned.hpp"

namespace otl::replay {

class GroundTruthTeacher {
 public:
  explicit GroundTruthTeacher(const pipeline::PipelineConfig& config);

  /// ok when the forest and the selector initialised.
  Status status() const noexcept { return status_; }

  /// One frame of the pipeline (after its step) with the truths of its clusters.  learn
  /// false (a resumed run's replayed frames) runs the selection and the balance but leaves
  /// the forest alone, as the pipeline does.
  void observe(const pipeline::Pipeline& pipeline, const std::vector<kitti::ClusterTruth>& truths, bool learn);

  orf::Forest& forest() noexcept { return forest_->object; }
  const orf::Forest& forest() const noexcept { return forest_->object; }
  /// Samples offered to the class balance (before it), per class.
  const std::array<std::uint64_t, label::kClassCount>& offered() const noexcept { return offered_; }
  /// Samples the class balance kept for learning, per class.
  std::uint64_t kept(std::size_t class_id) const noexcept { return selector_.learned(static_cast<std::int32_t>(class_id)); }
  /// Candidates dropped from a full pending window.
  std::uint64_t pending_dropped() const noexcept { return pending_dropped_; }

 private:
  static constexpr std::size_t kBackground = label::kClassCount;  // vote index of "truly no object"
  struct TrackTruth {
    std::array<std::uint32_t, label::kClassCount + 1> votes{};
    std::deque<std::vector<float>> pending;
    std::uint32_t last_frame = 0;  ///< the last frame a cluster of the track was seen
  };
  /// The track's leading class, or kUnknownClass (no vote yet, or background leads).
  static std::int32_t leading_class(const TrackTruth& t) noexcept;
  void offer(std::int32_t class_id, Span<const float> features, bool learn);
  /// Forgets tracks not seen for kRetireAfterFrames (track ids are not reused: a stale entry
  /// only costs memory, so the bound is generous rather than exact).
  void retire_stale(std::uint32_t frame);
  static constexpr std::uint32_t kRetireAfterFrames = 100;

  pipeline::Wiring wiring_;
  std::uint32_t max_pending_;
  std::unique_ptr<posix::ArenaOwned<orf::Forest>> forest_;
  label::SampleSelector selector_;
  std::map<std::uint32_t, TrackTruth> tracks_;
  std::array<std::uint64_t, label::kClassCount> offered_{};
  std::uint64_t pending_dropped_ = 0;
  Status status_ = Status::not_initialized;
};

}  // namespace otl::replay
