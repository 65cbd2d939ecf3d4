#pragma once
// Scoring a replay against KITTI ground truth (issue 8's rule: a cluster holding >= 50 % of a
// ground-truth box's points is that box's object; Car/Van -> car, Pedestrian/Person_sitting
// -> pedestrian, Cyclist -> cyclist, other classes ignored).

#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "otl/kitti/ground_truth.hpp"
#include "otl/kitti/sequence.hpp"
#include "otl/label/discriminator.hpp"
#include "otl/pipeline/pipeline.hpp"
#include "otl/report/metrics.hpp"

namespace otl::replay {

/// Ground truth of every cluster of the pipeline's last step (empty without labels).  KITTI
/// labels cover the camera's field of view only: an unmatched cluster none of whose points
/// projects into the image, or whose image footprint (the bounding box of its projected
/// points, clipped to the image) lies at least half inside a DontCare region (the KITTI
/// devkit's rule for detections), has no ground truth (ignored_object), rather than being
/// background.  So has a fragment: an unmatched cluster at least half of whose points lie in
/// one labelled box (the visible piece of an occluded object), which is neither that object
/// nor background.
std::vector<kitti::ClusterTruth> truth_of_step(const pipeline::Pipeline& pipeline, const kitti::Frame& frame);

/// The same for clusters in compressed rows (cluster k = points[indices[offsets[k] ..
/// offsets[k + 1])]), as kitti::match_clusters_to_labels takes them.
std::vector<kitti::ClusterTruth> truth_of_clusters(PointView points, const std::vector<std::uint32_t>& offsets,
                                                   const std::vector<std::uint32_t>& indices,
                                                   const kitti::Frame& frame);

/// report::kUnlabelled for background, the class otherwise; ignored objects -> false.
bool truth_class(const kitti::ClusterTruth& truth, std::uint32_t& class_id) noexcept;

/// Quality of the Label Generator's output.  Every (frame, cluster) with ground truth counts
/// once; a sample emitted for it (possibly frames later, from a track's pending buffer) is
/// its pseudo-label; a cluster of a learned class that never got one is a miss.  The clusters
/// of frames no sample can name any more are folded into totals (settle_before()), so its
/// memory is that of the frames still open, not of the drive.
class PseudoLabelScorer {
 public:
  /// The truths of one frame's clusters (call once per frame, before its samples).
  void add_frame(std::uint32_t frame, const std::vector<kitti::ClusterTruth>& truths);
  /// Samples the label source emitted (before the class balance).
  void add_samples(const label::SampleBatch& samples);
  /// Scores the clusters of every frame before `frame` for good and forgets them: the caller
  /// knows that no later sample names those frames (the replay passes
  /// Pipeline::oldest_pending_frame(), or the next frame when nothing is pending).  A
  /// sample that names a settled frame all the same is counted in late_samples(), not scored.
  void settle_before(std::uint32_t frame);
  /// The quality so far (clusters without a sample yet count as unlabelled).
  report::PseudoLabelQuality quality() const;
  std::uint64_t samples_without_truth() const noexcept { return samples_without_truth_; }
  /// Samples of a frame already settled (0 unless settle_before() was told a wrong frame).
  std::uint64_t late_samples() const noexcept { return late_samples_; }
  /// Clusters of the frames not settled yet (what the scorer holds).
  std::size_t open_clusters() const noexcept { return entries_.size(); }
  /// The ground-truth class of a cluster given to add_frame (report::kUnlabelled for
  /// background); false when it has none (no labels, ignored object, never added) or its
  /// frame is settled.
  bool truth(std::uint32_t frame, std::uint32_t cluster, std::uint32_t& class_id) const;

 private:
  using Key = std::pair<std::uint32_t, std::uint32_t>;  // frame, cluster
  struct Entry {
    std::uint32_t truth = report::kUnlabelled;
    std::uint32_t pseudo_label = report::kUnlabelled;
  };
  /// The entry's count in quality() (a background cluster without a label counts nowhere).
  static void score(const Entry& entry, report::PseudoLabelQuality& into);
  std::map<Key, Entry> entries_;
  report::PseudoLabelQuality settled_;  ///< the entries of the settled frames
  std::uint32_t settled_before_ = 0;    ///< frames before this are settled
  std::uint64_t samples_without_truth_ = 0;
  std::uint64_t late_samples_ = 0;
};

/// A labelled descriptor (a held-out cluster, or a training cluster for the teacher).
struct LabelledRow {
  std::vector<float> features;
  std::uint32_t class_id = 0;
};

/// Appends the ground-truth-matched, described clusters of the pipeline's last step.
void collect_labelled_rows(const pipeline::Pipeline& pipeline, const std::vector<kitti::ClusterTruth>& truths,
                           std::vector<LabelledRow>& out);

/// The forest's confusion matrix on rows (rows it refuses are counted as rejected).
report::ConfusionMatrix score_forest(const orf::Forest& forest, const std::vector<LabelledRow>& rows);

}  // namespace otl::replay
