#pragma once
// Pipeline: the paper's system in one call per LiDAR frame,
//   Segmentor -> Descriptor -> Annotator -> Tracker -> Discriminator -> selection -> ORF,
// with the learned classifier's prediction for every cluster and track.  Configured once,
// every buffer taken from one Arena at init(); step() allocates nothing.
// docs/design/pipeline.md.
//
//   std::vector<unsigned char> buffer(Pipeline::required_bytes(config));   // a static array on the ECU
//   Arena arena(buffer.data(), buffer.size());
//   Pipeline pipeline;  pipeline.init(config, arena, posix::monotonic_time_us);
//   per frame: Frame f{points, t_s, index, &pose, detections, &camera};  pipeline.step(f);
//              read pipeline.result();  (deferred mode: pipeline.learn() before the next step)

#include <cstddef>
#include <cstdint>

#include "otl/cluster/cluster_set.hpp"
#include "otl/cluster/clusterer.hpp"
#include "otl/cluster/preprocess.hpp"
#include "otl/core/arena.hpp"
#include "otl/core/geometry.hpp"
#include "otl/core/span.hpp"
#include "otl/core/static_vector.hpp"
#include "otl/core/status.hpp"
#include "otl/features/feature_layout.hpp"
#include "otl/label/annotator.hpp"
#include "otl/label/camera.hpp"
#include "otl/label/classes.hpp"
#include "otl/label/discriminator.hpp"
#include "otl/label/sample_selector.hpp"
#include "otl/orf/forest.hpp"
#include "otl/pipeline/pipeline_config.hpp"
#include "otl/track/tracker.hpp"

namespace otl::pipeline {

/// A monotonic clock in microseconds (ports/posix: posix::monotonic_time_us); nullptr: no timings.
using ClockUs = std::uint64_t (*)();

/// One LiDAR frame and what arrived with it.  Views only: nothing is kept after step().
struct Frame {
  PointView points;            ///< the sweep, sensor (velodyne) frame
  double timestamp_s = 0.0;    ///< should increase (the tracker's fault rules apply: docs/design/track.md)
  std::uint32_t index = 0;     ///< caller's frame number, echoed in outputs and samples
  const RigidTransform* sensor_to_world = nullptr;  ///< ego pose; nullptr tracks in the sensor frame
  Span<const label::Detection2D> detections;        ///< the camera detector's boxes of this frame
  const label::CameraModel* camera = nullptr;        ///< nullptr: no camera this frame (nothing annotated)
};

/// Per-stage wall time of one step(), microseconds (0 without a clock).
struct StageTimes {
  enum Stage : std::uint8_t { preprocess, cluster, describe, predict, annotate, track, discriminate, learn, total,
                              kCount };
  std::uint32_t us[kCount] = {};
};
const char* stage_name(std::size_t stage) noexcept;

/// Condition bits of one step (stable positions; status() is the most severe).
enum FrameFlag : std::uint32_t {
  kFrameRefused = 1U << 0,            ///< NaN time or pose, repeated or backward timestamp: nothing done (status says why)
  kFrameEmpty = 1U << 1,              ///< no points (tracks coast)
  kFramePointsCapped = 1U << 2,       ///< more points than max_input_points: the rest ignored
  kFrameNonFinitePoints = 1U << 3,    ///< NaN/Inf points dropped (counted by the preprocessor / clusterer)
  kFrameClusterCap = 1U << 4,         ///< max_clusters or the index capacity hit
  kFrameDescriptorRejected = 1U << 5, ///< some clusters could not be described (counted)
  kFrameAnnotatorCap = 1U << 6,       ///< detections or candidate pairs beyond the annotator's caps
  kFrameBadDetections = 1U << 7,      ///< malformed detections skipped (counted by the annotator)
  kFrameBadCamera = 1U << 8,          ///< the camera model failed validate(): nothing annotated
  /// The tracker re-anchored its clock on this (processed) frame: a gap beyond its max_dt_s
  /// (tracks past their coasting budget closed with their pending samples, the rest coasted
  /// across and kept) or the first frame after a backward clock jump.  track_report() says
  /// which (track::kFaultTimeGap, kFaultClockBack) and counts.  Named kFrameTrackerRefused
  /// while the tracker refused gaps and the pipeline reset it.
  kFrameTrackerGap = 1U << 9,
  kFrameTrackerFault = 1U << 10,      ///< a tracker cap, dropped measurement or numerical fault (track_report().faults)
  kFrameSampleCap = 1U << 11,         ///< the discriminator's track table or the per-frame batch was full
  kFrameUnlearnedDropped = 1U << 12,  ///< deferred mode: learn() was not called, last frame's samples lost
  kFrameLearnRejected = 1U << 13,     ///< the forest refused a sample (bad input; counted in its stats), never a full pool
};
/// The last FrameFlag: kept beside the enum so the table below is checked against it.
constexpr FrameFlag kLastFrameFlag = kFrameLearnRejected;

/// One row per FrameFlag bit, in bit order: the flag and its stable name (host tools print
/// and count flags by these names).
struct FrameFlagInfo {
  FrameFlag flag;
  const char* name;
};
inline constexpr FrameFlagInfo kFrameFlagTable[] = {
    {kFrameRefused, "refused"},
    {kFrameEmpty, "empty"},
    {kFramePointsCapped, "points_capped"},
    {kFrameNonFinitePoints, "non_finite_points"},
    {kFrameClusterCap, "cluster_cap"},
    {kFrameDescriptorRejected, "descriptor_rejected"},
    {kFrameAnnotatorCap, "annotator_cap"},
    {kFrameBadDetections, "bad_detections"},
    {kFrameBadCamera, "bad_camera"},
    {kFrameTrackerGap, "tracker_gap"},
    {kFrameTrackerFault, "tracker_fault"},
    {kFrameSampleCap, "sample_cap"},
    {kFrameUnlearnedDropped, "unlearned_dropped"},
    {kFrameLearnRejected, "learn_rejected"},
};
/// Number of FrameFlag bits (RunCounters::flag_counts has one counter per bit).
constexpr std::size_t kFrameFlagCount = sizeof(kFrameFlagTable) / sizeof(kFrameFlagTable[0]);

namespace detail {
constexpr bool frame_flag_table_in_bit_order() noexcept {
  for (std::size_t i = 0; i < kFrameFlagCount; ++i) {
    if (kFrameFlagTable[i].flag != (1U << i)) return false;
  }
  return kFrameFlagTable[kFrameFlagCount - 1].flag == kLastFrameFlag;
}
}  // namespace detail
static_assert(detail::frame_flag_table_in_bit_order(), "kFrameFlagTable: one row per FrameFlag bit, in bit order");

/// The stable name of FrameFlag bit `bit` ("tracker_gap"), "unknown" beyond the table.
constexpr const char* frame_flag_name(std::size_t bit) noexcept {
  return bit < kFrameFlagCount ? kFrameFlagTable[bit].name : "unknown";
}

/// One kept cluster of the frame.
struct ClusterOutput {
  cluster::Cluster cluster;             ///< box, centroid, point range (points: Pipeline::cluster_indices)
  label::Annotation annotation;         ///< what the camera said (unknown when no camera / no match)
  std::uint32_t track_id = 0;           ///< the track it was associated with this frame, 0 none
  std::int32_t size_class = label::kUnknownClass;  ///< volumetric-only wiring: the size template's class
  Status descriptor_status = Status::not_initialized;  ///< ok: features(i) holds its descriptor
  std::int32_t predicted_class = label::kUnknownClass; ///< learned classifier (unknown before the first sample)
  float confidence = 0.0F;              ///< its probability of predicted_class
  float distribution[label::kClassCount] = {};
};

/// One output track of the frame (tracking frame coordinates).
struct TrackOutput {
  track::TrackOutput track;           ///< id, position, yaw, speed, phase, model
  std::int32_t cluster = -1;          ///< index into clusters() of its measurement this frame, -1 coasting
  std::int32_t accepted_class = label::kUnknownClass;  ///< the discriminator's class once P passed
  float probability = 0.0F;           ///< the discriminator's P of its leading class
  std::int32_t predicted_class = label::kUnknownClass; ///< learned classifier, mean over the track's clusters
  float confidence = 0.0F;
};

/// Counters over the whole run (since init()).
struct RunCounters {
  std::uint64_t frames = 0;
  std::uint64_t frames_refused = 0;
  std::uint64_t clusters = 0;
  std::uint64_t samples_emitted = 0;  ///< training samples the label source produced
  std::uint64_t samples_kept = 0;     ///< of them, kept by the class balance
  std::uint64_t samples_learned[label::kClassCount] = {};
  std::uint64_t samples_lost = 0;     ///< over a cap, refused by the forest, or not learned in deferred mode
  std::uint64_t splits_refused = 0;   ///< the forest's split attempts refused by a full pool (samples still learned)
  std::uint64_t trees_replaced = 0;   ///< the forest's trees discarded and regrown
  std::uint64_t flag_counts[kFrameFlagCount] = {};  ///< frames with each FrameFlag bit (bit i -> index i)
};

class Pipeline {
 public:
  Pipeline() noexcept = default;
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  /// Arena bytes init() takes for config (the forest is most of it).
  static std::size_t required_bytes(const PipelineConfig& config) noexcept;

  /// Validates config (invalid_config) and takes every buffer from arena
  /// (capacity_exceeded when it is too small); clock may be nullptr.
  Status init(const PipelineConfig& config, Arena& arena, ClockUs clock = nullptr) noexcept;
  bool initialized() const noexcept { return initialized_; }
  const PipelineConfig& config() const noexcept { return config_; }

  /// Runs one frame.  Refused (nothing changes but the tracker's memory of the refused
  /// timestamp, kFrameRefused): not_initialized, non_finite_input (timestamp or pose),
  /// time_not_increasing (repeated or backward timestamp: that frame only, as the tracker).
  /// Otherwise the frame is processed — also after a time gap or a backward clock jump,
  /// flagged kFrameTrackerGap, not an error — and the status is the most severe condition
  /// met (capacity_exceeded, non_finite_input, numerical_failure ...), with the details in
  /// flags(); ok when none.
  Status step(const Frame& frame) noexcept;

  /// Forgets the stream: every track, the tracker's clock (the next frame is a first frame),
  /// the discriminator's tracks and pending samples (counted as discarded), the per-track
  /// votes and the last step's track outputs.  Keeps what was learned (forest, class
  /// balance), the run counters and, in deferred mode, the last step's samples for learn().
  void reset() noexcept;

  /// Deferred mode: learns the samples of the last step (no-op in in_step mode or when
  /// already learned).  Returns ok, or the first refusal of the forest (counted).
  Status learn() noexcept;

  /// false: samples are still produced, selected and reported but not learned (a resumed
  /// host replays earlier frames this way to rebuild tracker and discriminator state).
  void set_learning_enabled(bool enabled) noexcept { learning_enabled_ = enabled; }
  bool learning_enabled() const noexcept { return learning_enabled_; }

  // ---- results of the last step (valid until the next step) ----
  Status status() const noexcept { return status_; }
  std::uint32_t flags() const noexcept { return flags_; }
  std::uint32_t frame_index() const noexcept { return frame_index_; }
  /// The points the clusters index into (the preprocessed cloud, or the input view).
  PointView cloud() const noexcept { return cloud_; }
  Span<const ClusterOutput> clusters() const noexcept { return clusters_.span(); }
  Span<const std::uint32_t> cluster_indices(std::size_t cluster) const noexcept;
  /// Descriptor of cluster i (valid when clusters()[i].descriptor_status == ok).
  Span<const float> features(std::size_t cluster) const noexcept;
  Span<const TrackOutput> tracks() const noexcept { return tracks_.span(); }
  /// The training samples of this frame after the class balance (learned in step or learn()).
  const label::SampleBatch& samples() const noexcept { return kept_; }
  /// Every sample the label source produced this frame, before the class balance (what the
  /// pseudo-label quality is scored on).
  const label::SampleBatch& emitted_samples() const noexcept { return emitted_; }
  const StageTimes& times() const noexcept { return times_; }
  const cluster::PreprocessStats& preprocess_stats() const noexcept { return preprocessor_.stats(); }
  const cluster::ClusterStats& cluster_stats() const noexcept { return cluster_set_.stats(); }
  const track::FrameReport& track_report() const noexcept { return track_report_; }
  /// The discriminator's counters since init() (pending windows, accepted tracks...).
  const label::DiscriminatorStats& discriminator_stats() const noexcept { return discriminator_.stats(); }
  /// The earliest frame a later step can still emit a sample of: the discriminator's oldest
  /// pending sample (Discriminator::oldest_pending_frame); false when none waits, and then a
  /// later step emits samples of its own frame only (also in the wirings without tracker).
  bool oldest_pending_frame(std::uint32_t& frame) const noexcept { return discriminator_.oldest_pending_frame(frame); }
  /// The annotator's counters of this frame (matches, detections used or refused...).
  const label::AnnotatorStats& annotator_stats() const noexcept { return annotator_.stats(); }
  const RunCounters& counters() const noexcept { return counters_; }

  // ---- the learned classifier ----
  const orf::Forest& forest() const noexcept { return forest_; }
  const label::SampleSelector& selector() const noexcept { return selector_; }
  std::size_t compact_model_bytes() const noexcept { return forest_.compact_model_bytes(); }
  Status write_compact_model(ByteSpan out, std::size_t& written) const noexcept {
    return forest_.write_compact_model(out, written);
  }
  /// The forest's checkpoint (its whole learning state).  Tracker and discriminator state
  /// are rebuilt by replaying the frames with learning disabled (docs/design/pipeline.md).
  std::size_t checkpoint_bytes() const noexcept { return forest_.checkpoint_bytes(); }
  Status write_checkpoint(ByteSpan out, std::size_t& written) const noexcept {
    return forest_.write_checkpoint(out, written);
  }
  /// Restores the forest from a checkpoint of a forest with this pipeline's forest config
  /// (invalid_config otherwise; the forest's own checks for damaged bytes).
  Status restore_checkpoint(ConstByteSpan checkpoint) noexcept;

 private:
  std::uint32_t now_us() const noexcept;
  void lap(StageTimes::Stage stage, std::uint32_t& since) noexcept;
  Status check_frame(const Frame& frame) noexcept;
  void raise(std::uint32_t flag, Status status) noexcept;
  void segment(const Frame& frame, std::uint32_t& since) noexcept;
  void describe_and_predict(std::uint32_t& since) noexcept;
  void annotate(const Frame& frame) noexcept;
  void run_tracker(const Frame& frame) noexcept;
  void discriminate(const Frame& frame) noexcept;
  void label_clusters_directly(const Frame& frame) noexcept;
  void select_samples() noexcept;
  void predict_tracks() noexcept;
  Status learn_kept() noexcept;
  void finish_frame() noexcept;

  PipelineConfig config_{};
  ClockUs clock_ = nullptr;
  bool initialized_ = false;
  bool learning_enabled_ = true;
  bool kept_learned_ = true;

  cluster::Preprocessor preprocessor_;
  cluster::Clusterer clusterer_;
  cluster::ClusterSet cluster_set_;
  label::Annotator annotator_;
  track::Tracker tracker_;
  label::Discriminator discriminator_;
  label::SampleSelector selector_;
  orf::Forest forest_;

  BoundedVector<PointXYZI> points_;          ///< preprocessed cloud
  PointView cloud_;
  BoundedVector<ClusterOutput> clusters_;
  BoundedVector<float> feature_rows_;        ///< max_clusters x F
  BoundedVector<label::Annotation> annotations_;
  BoundedVector<track::Measurement> measurements_;
  BoundedVector<track::TrackOutput> live_tracks_;  ///< every live track after this step (the tracker's view)
  BoundedVector<TrackOutput> tracks_;
  BoundedVector<std::uint32_t> live_ids_;
  /// Per tracker slot: the sum of its track's clusters' predicted distributions (emptied
  /// when a track spawns in the slot).
  BoundedVector<float> slot_votes_;
  BoundedVector<std::uint32_t> cluster_slots_;  ///< per cluster: the tracker slot associated with it, or none
  label::SampleBatch emitted_;               ///< the label source's samples of this frame
  label::SampleBatch kept_;                  ///< after the class balance

  Status status_ = Status::not_initialized;
  std::uint32_t flags_ = 0;
  std::uint32_t frame_index_ = 0;
  track::FrameReport track_report_{};
  StageTimes times_{};
  RunCounters counters_{};
};

}  // namespace otl::pipeline
