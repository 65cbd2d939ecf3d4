#pragma once
// Discriminator: accumulates each track's annotations as class evidence and turns a track's
// samples into training samples once the track is confidently one class (paper eq. 3-5,
// docs/design/label.md, the reference's quirks fixed (Q13); issue 9 "Discriminator").
//
// Evidence.  For a track and class c, S_c = sum over the track's samples annotated c of
//   l(s) = ln(clamp(s / (1 - s), 1 / max_sample_odds, max_sample_odds)),
// where s is the sample's detection score (Evidence::detection_score, the paper's p) or its
// IoU (Evidence::iou, the reference's score); S_c is clamped to [-max_log_odds,
// max_log_odds] after every addition, so any number of samples neither overflows nor gives
// NaN.  P_c = 1 / (1 + e^-S_c) (= odds / (1 + odds)).  The track's class is the c with the
// largest S_c (ties -> lower id), accepted when its P_c > track_probability_min.  Unknown
// observations add no evidence.  ln and e^ are det_log/det_exp: decisions are bit-identical
// on every platform.
//
// Samples.  observe() copies the sample's features in.  While the track is not accepted, the
// sample waits in the track's bounded pending buffer (a full buffer drops its oldest,
// counted).  As soon as the track is accepted, every pending sample (oldest first, delayed =
// true) and then the current sample are emitted into the caller's SampleBatch with the
// accepted class; later samples of an accepted track are emitted at once.  Each sample is
// emitted at most once.  If the batch is full, the samples that did not fit stay pending (in
// order) and go out on the track's next observe().  A retired track's pending samples are
// discarded (counted).  If a later sample makes another class the winner, later samples
// carry the new class (counted in label_changes); emitted samples are never revised.

#include <cstddef>
#include <cstdint>

#include "otl/core/arena.hpp"
#include "otl/core/span.hpp"
#include "otl/core/static_vector.hpp"
#include "otl/core/status.hpp"
#include "otl/label/annotator.hpp"
#include "otl/label/classes.hpp"

namespace otl::label {

/// Which number of an annotation is the evidence p of eq. 3-5.
enum class Evidence : std::uint8_t {
  detection_score,  ///< the matched detection's confidence (the paper's p), default
  iou,              ///< the IoU of the match (the reference's score)
};

/// Compile-time ceilings for the runtime caps (validate() rejects more).
constexpr std::uint32_t kMaxDiscriminatorTracks = 1U << 14;
constexpr std::uint32_t kMaxPendingPerTrack = 1U << 10;
constexpr std::uint32_t kMaxFeatureCount = 1U << 12;
constexpr std::uint32_t kMaxSamplesPerFrame = 1U << 16;

struct DiscriminatorConfig {
  /// A track is accepted when P of its class > this; the paper's 0.7.  [0.5, 1).
  float track_probability_min = 0.7F;
  Evidence evidence = Evidence::detection_score;
  /// Each sample's odds are clamped to [1 / this, this]; the reference's 10.  > 1, finite.
  float max_sample_odds = 10.0F;
  /// Each class's log-odds sum is clamped to [-this, this].  (0, 700].
  float max_log_odds = 50.0F;
  /// Tracks followed at once; a new track beyond this is dropped (counted).  1 .. kMaxDiscriminatorTracks.
  std::uint32_t max_tracks = 128;
  /// Samples a not-yet-accepted track keeps; the oldest is dropped beyond this (counted in
  /// pending_dropped).  1 .. kMaxPendingPerTrack.  64 = 6.4 s at 10 Hz: a track confirmed late
  /// (a cyclist followed before it enters the camera's view) still gives all its samples.
  std::uint32_t max_pending_per_track = 64;
  /// Floats per sample (features::kFeatureCount = 61).  1 .. kMaxFeatureCount.
  std::uint32_t feature_count = 61;
  /// Capacity of the SampleBatch this discriminator is meant to fill per frame (see
  /// SampleBatch::init(Arena&, const DiscriminatorConfig&)).  1 .. kMaxSamplesPerFrame.
  std::uint32_t max_samples_per_frame = 256;
  /// A class is accepted only once this many of the track's samples carried evidence for it
  /// (in addition to P > track_probability_min).  1 = the paper's rule: one confident
  /// detection can label a whole track.  1 .. kMaxPendingPerTrack.
  std::uint32_t min_evidence_samples = 1;

  /// invalid_config for a field outside the range given with it.
  Status validate() const noexcept;
};

/// Where a training sample came from and what it is.
struct SampleInfo {
  std::uint32_t track_id = 0;
  std::uint32_t frame = 0;              ///< the frame its cluster was seen in (observe()'s frame)
  std::uint32_t cluster = 0;            ///< its cluster index in that frame (observe()'s cluster)
  std::int32_t label = kUnknownClass;   ///< the accepted class
  float probability = 0.0F;             ///< P of that class when the sample was emitted
  bool delayed = false;                 ///< it waited in the pending buffer (emitted in a later call)
};

/// Caller-owned output rows: sample infos plus their features, capacity fixed at init().
class SampleBatch {
 public:
  SampleBatch() noexcept = default;
  SampleBatch(const SampleBatch&) = delete;
  SampleBatch& operator=(const SampleBatch&) = delete;

  static std::size_t required_bytes(std::uint32_t capacity, std::uint32_t feature_count) noexcept;
  static std::size_t required_bytes(const DiscriminatorConfig& config) noexcept {
    return required_bytes(config.max_samples_per_frame, config.feature_count);
  }
  /// invalid_argument for a zero capacity or feature count, capacity_exceeded when the arena is too small.
  Status init(Arena& arena, std::uint32_t capacity, std::uint32_t feature_count) noexcept;
  Status init(Arena& arena, const DiscriminatorConfig& config) noexcept {
    return init(arena, config.max_samples_per_frame, config.feature_count);
  }

  /// Empties the batch and resets dropped().
  void clear() noexcept;
  /// Appends one row; capacity_exceeded (counted in dropped()) when full, invalid_argument
  /// when features.size() != feature_count().
  Status push(const SampleInfo& info, Span<const float> features) noexcept;

  std::size_t size() const noexcept { return infos_.size(); }
  std::size_t capacity() const noexcept { return infos_.capacity(); }
  bool full() const noexcept { return infos_.full(); }
  std::uint32_t feature_count() const noexcept { return feature_count_; }
  bool initialized() const noexcept { return feature_count_ != 0; }
  /// Features of row i (feature_count() floats).
  Span<const float> features(std::size_t i) const noexcept;
  const SampleInfo& info(std::size_t i) const noexcept { return infos_[i]; }
  /// Rows refused because the batch was full since the last clear().  The discriminator
  /// keeps such samples pending and emits them later, so this is not a loss there.
  std::size_t dropped() const noexcept { return infos_.dropped(); }

 private:
  BoundedVector<SampleInfo> infos_;
  BoundedVector<float> features_;
  std::uint32_t feature_count_ = 0;
};

/// Cumulative counters since init() / reset().
struct DiscriminatorStats {
  std::uint64_t observations = 0;        ///< observe() calls that were not refused
  std::uint64_t evidence_samples = 0;    ///< observations that added evidence
  std::uint64_t unknown_samples = 0;     ///< observations annotated kUnknownClass (no evidence, still pended/emitted)
  std::uint64_t invalid_evidence = 0;    ///< known class but evidence score NaN/Inf or outside [0, 1]: no evidence added
  std::uint64_t non_finite_features = 0; ///< observations refused: a feature was NaN/Inf
  std::uint64_t emitted = 0;             ///< samples written to a batch
  std::uint64_t emitted_delayed = 0;     ///< of which came out of a pending buffer
  std::uint64_t deferred = 0;            ///< times a sample stayed pending because the batch was full
  std::uint64_t pending_dropped = 0;     ///< oldest pending samples dropped by a full buffer
  std::uint64_t pending_discarded = 0;   ///< pending samples of retired tracks
  std::uint64_t track_table_full = 0;    ///< observations of new tracks dropped: no free slot
  std::uint64_t tracks_accepted = 0;     ///< tracks that became accepted (once per track)
  std::uint64_t label_changes = 0;       ///< accepted tracks whose winning class changed later
  std::uint64_t tracks_retired = 0;
};

class Discriminator {
 public:
  Discriminator() noexcept = default;
  Discriminator(const Discriminator&) = delete;
  Discriminator& operator=(const Discriminator&) = delete;

  /// Arena bytes init() takes for config.
  static std::size_t required_bytes(const DiscriminatorConfig& config) noexcept;
  /// Validates config (invalid_config) and takes all storage from arena (capacity_exceeded
  /// when too small); on failure the discriminator stays uninitialised.
  Status init(const DiscriminatorConfig& config, Arena& arena) noexcept;
  /// Forgets every track and counter (storage kept).
  void reset() noexcept;

  /// One sample of track track_id: the cluster cluster of frame frame, its annotation and its
  /// features (feature_count floats, copied).  Emits into out whatever the track's state
  /// allows (see the header comment).  Refused (nothing changes): not_initialized,
  /// invalid_argument (features.size() or out.feature_count() != feature_count, or out not
  /// initialised), non_finite_input (a feature is NaN/Inf: counted, no evidence, not kept).
  /// Otherwise: non_finite_input (NaN/Inf evidence score: counted in invalid_evidence, the
  /// sample is kept without evidence; a score outside [0, 1] or a class id other than
  /// kUnknownClass / 0..kClassCount-1 is handled the same way but only counted), capacity_exceeded (track table full: observation dropped; pending buffer full:
  /// oldest dropped; batch full: samples deferred), ok.  Allocation-free; O(max_tracks +
  /// pending * feature_count).
  Status observe(std::uint32_t track_id, std::uint32_t frame, std::uint32_t cluster, const Annotation& annotation,
                 Span<const float> features, SampleBatch& out) noexcept;

  /// Forgets every track whose id is not in live_track_ids (its pending samples are
  /// discarded and counted).  O(max_tracks * live_track_ids.size()).
  void retire_absent(Span<const std::uint32_t> live_track_ids) noexcept;
  /// Forgets one track (no-op for an unknown id).
  void retire(std::uint32_t track_id) noexcept;

  /// P_c of a followed track (0.5 before any evidence for c); 0 for an unknown track or class.
  float probability(std::uint32_t track_id, std::int32_t class_id) const noexcept;
  /// S_c (clamped log-odds sum); 0 for an unknown track or class.
  float log_odds(std::uint32_t track_id, std::int32_t class_id) const noexcept;
  /// The accepted class of a followed track, kUnknownClass when not (yet) accepted or unknown.
  std::int32_t track_class(std::uint32_t track_id) const noexcept;
  /// Samples waiting in a track's pending buffer (0 for an unknown track).
  std::size_t pending(std::uint32_t track_id) const noexcept;
  /// The smallest frame (observe()'s frame) of the samples waiting in any pending buffer;
  /// false when none waits.  A later observe() emits only pending samples and the one it is
  /// given, so a caller that gives frames in order knows no sample of an earlier frame can
  /// come any more.  O(max_tracks * max_pending_per_track).
  bool oldest_pending_frame(std::uint32_t& frame) const noexcept;
  /// Tracks currently followed.
  std::size_t tracked() const noexcept { return tracked_; }

  const DiscriminatorStats& stats() const noexcept { return stats_; }
  const DiscriminatorConfig& config() const noexcept { return config_; }
  bool initialized() const noexcept { return initialized_; }

 private:
  struct TrackState {
    std::uint32_t id = 0;
    bool in_use = false;
    bool ever_accepted = false;
    std::int32_t accepted_class = kUnknownClass;  ///< current decision (kUnknownClass: not accepted now)
    std::int32_t last_label = kUnknownClass;      ///< last accepted class, for label_changes
    float accepted_probability = 0.0F;            ///< P of accepted_class
    float log_odds[kClassCount] = {0.0F, 0.0F, 0.0F};
    std::uint32_t evidence_count[kClassCount] = {0U, 0U, 0U};  ///< samples that added evidence for each class
    std::uint32_t pending_head = 0;   ///< ring index of the oldest pending sample
    std::uint32_t pending_count = 0;
  };
  struct PendingSample {
    std::uint32_t frame = 0;
    std::uint32_t cluster = 0;
  };

  TrackState* find(std::uint32_t track_id) noexcept;
  const TrackState* find(std::uint32_t track_id) const noexcept;
  TrackState* find_or_add(std::uint32_t track_id) noexcept;
  std::size_t slot_of(const TrackState& track) const noexcept;
  bool add_evidence(TrackState& track, const Annotation& annotation) noexcept;
  void decide(TrackState& track) noexcept;
  /// Appends a sample; false when the buffer was full and its oldest sample was dropped.
  bool pend(TrackState& track, std::uint32_t frame, std::uint32_t cluster, Span<const float> features) noexcept;
  /// Emits the pending samples oldest first; false when the batch filled up first.
  bool flush_pending(TrackState& track, SampleBatch& out) noexcept;
  float* pending_features(std::size_t slot, std::uint32_t ring_index) noexcept;
  void release(TrackState& track) noexcept;

  DiscriminatorConfig config_{};
  DiscriminatorStats stats_{};
  BoundedVector<TrackState> tracks_;
  BoundedVector<PendingSample> pending_;        ///< max_tracks * max_pending_per_track
  BoundedVector<float> pending_features_;       ///< ... * feature_count
  float sample_log_odds_max_ = 0.0F;            ///< ln(max_sample_odds)
  std::size_t tracked_ = 0;
  bool initialized_ = false;
};

}  // namespace otl::label
