#include "otl/label/discriminator.hpp"

#include <algorithm>
#include <cmath>

#include "otl/core/det_math.hpp"

namespace otl::label {
namespace {

bool all_finite(Span<const float> values) noexcept {
  for (float v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

float clamp(float v, float limit) noexcept { return v < -limit ? -limit : (v > limit ? limit : v); }

/// 1 / (1 + e^-s), with det_exp so the acceptance test is the same on every platform.
float sigmoid(float s) noexcept { return static_cast<float>(1.0 / (1.0 + det_exp(-static_cast<double>(s)))); }

bool contains(Span<const std::uint32_t> ids, std::uint32_t id) noexcept {
  return std::find(ids.begin(), ids.end(), id) != ids.end();
}

}  // namespace

Status DiscriminatorConfig::validate() const noexcept {
  if (!std::isfinite(track_probability_min) || track_probability_min < 0.5F || !(track_probability_min < 1.0F)) {
    return Status::invalid_config;
  }
  if (evidence != Evidence::detection_score && evidence != Evidence::iou) return Status::invalid_config;
  if (!std::isfinite(max_sample_odds) || !(max_sample_odds > 1.0F)) return Status::invalid_config;
  if (!std::isfinite(max_log_odds) || !(max_log_odds > 0.0F) || max_log_odds > 700.0F) return Status::invalid_config;
  if (max_tracks == 0 || max_tracks > kMaxDiscriminatorTracks) return Status::invalid_config;
  if (max_pending_per_track == 0 || max_pending_per_track > kMaxPendingPerTrack) return Status::invalid_config;
  if (feature_count == 0 || feature_count > kMaxFeatureCount) return Status::invalid_config;
  if (max_samples_per_frame == 0 || max_samples_per_frame > kMaxSamplesPerFrame) return Status::invalid_config;
  if (min_evidence_samples == 0 || min_evidence_samples > kMaxPendingPerTrack) return Status::invalid_config;
  return Status::ok;
}

std::size_t Discriminator::required_bytes(const DiscriminatorConfig& config) noexcept {
  Discriminator probe;
  return bytes_taken_by([&](Arena& arena) { return probe.init(config, arena); });
}

Status Discriminator::init(const DiscriminatorConfig& config, Arena& arena) noexcept {
  initialized_ = false;
  const Status valid = config.validate();
  if (valid != Status::ok) return valid;
  const std::size_t pending = std::size_t{config.max_tracks} * config.max_pending_per_track;
  if (tracks_.init(arena, config.max_tracks) != Status::ok || pending_.init(arena, pending) != Status::ok ||
      pending_features_.init(arena, pending * config.feature_count) != Status::ok) {
    return Status::capacity_exceeded;
  }
  if (arena.is_counting()) return Status::ok;  // required_bytes(): storage counted, nothing to set up
  if (tracks_.resize(tracks_.capacity()) != Status::ok || pending_.resize(pending_.capacity()) != Status::ok ||
      pending_features_.resize(pending_features_.capacity()) != Status::ok) {
    return Status::capacity_exceeded;
  }
  config_ = config;
  sample_log_odds_max_ = static_cast<float>(det_log(static_cast<double>(config.max_sample_odds)));
  initialized_ = true;
  reset();
  return Status::ok;
}

void Discriminator::reset() noexcept {
  for (TrackState& t : tracks_) t = TrackState{};
  tracked_ = 0;
  stats_ = DiscriminatorStats{};
}

Discriminator::TrackState* Discriminator::find(std::uint32_t track_id) noexcept {
  for (TrackState& t : tracks_) {
    if (t.in_use && t.id == track_id) return &t;
  }
  return nullptr;
}

const Discriminator::TrackState* Discriminator::find(std::uint32_t track_id) const noexcept {
  for (const TrackState& t : tracks_) {
    if (t.in_use && t.id == track_id) return &t;
  }
  return nullptr;
}

Discriminator::TrackState* Discriminator::find_or_add(std::uint32_t track_id) noexcept {
  TrackState* free_slot = nullptr;
  for (TrackState& t : tracks_) {
    if (t.in_use && t.id == track_id) return &t;
    if (!t.in_use && free_slot == nullptr) free_slot = &t;
  }
  if (free_slot == nullptr) return nullptr;
  *free_slot = TrackState{};
  free_slot->id = track_id;
  free_slot->in_use = true;
  ++tracked_;
  return free_slot;
}

std::size_t Discriminator::slot_of(const TrackState& track) const noexcept {
  return static_cast<std::size_t>(&track - tracks_.data());
}

float* Discriminator::pending_features(std::size_t slot, std::uint32_t ring_index) noexcept {
  const std::size_t row = slot * config_.max_pending_per_track + ring_index;
  return pending_features_.data() + row * config_.feature_count;
}

bool Discriminator::add_evidence(TrackState& track, const Annotation& annotation) noexcept {
  const float s = config_.evidence == Evidence::iou ? annotation.iou : annotation.detection_score;
  if (!std::isfinite(s) || s < 0.0F || s > 1.0F) return false;
  // ln(s / (1 - s)); s = 1 or 0 gives +-inf, which the clamp turns into +-ln(max_sample_odds).
  const double l = det_log(static_cast<double>(s)) - det_log(1.0 - static_cast<double>(s));
  const float sample = clamp(static_cast<float>(l), sample_log_odds_max_);
  float& sum = track.log_odds[annotation.class_id];
  sum = clamp(sum + sample, config_.max_log_odds);
  ++track.evidence_count[annotation.class_id];
  return true;
}

void Discriminator::decide(TrackState& track) noexcept {
  std::size_t best = 0;
  for (std::size_t c = 1; c < kClassCount; ++c) {
    if (track.log_odds[c] > track.log_odds[best]) best = c;  // ties keep the lower id
  }
  const float p = sigmoid(track.log_odds[best]);
  if (!(p > config_.track_probability_min) || track.evidence_count[best] < config_.min_evidence_samples) {
    track.accepted_class = kUnknownClass;
    return;
  }
  const auto winner = static_cast<std::int32_t>(best);
  if (!track.ever_accepted) {
    track.ever_accepted = true;
    ++stats_.tracks_accepted;
  } else if (winner != track.last_label) {
    ++stats_.label_changes;
  }
  track.accepted_class = winner;
  track.last_label = winner;
  track.accepted_probability = p;
}

bool Discriminator::pend(TrackState& track, std::uint32_t frame, std::uint32_t cluster,
                         Span<const float> features) noexcept {
  bool dropped = false;
  if (track.pending_count == config_.max_pending_per_track) {
    track.pending_head = (track.pending_head + 1) % config_.max_pending_per_track;
    --track.pending_count;
    ++stats_.pending_dropped;
    dropped = true;
  }
  const std::uint32_t ring_index = (track.pending_head + track.pending_count) % config_.max_pending_per_track;
  const std::size_t slot = slot_of(track);
  pending_[slot * config_.max_pending_per_track + ring_index] = PendingSample{frame, cluster};
  std::copy(features.begin(), features.end(), pending_features(slot, ring_index));
  ++track.pending_count;
  return !dropped;
}

bool Discriminator::flush_pending(TrackState& track, SampleBatch& out) noexcept {
  const std::size_t slot = slot_of(track);
  while (track.pending_count > 0) {
    const PendingSample& sample = pending_[slot * config_.max_pending_per_track + track.pending_head];
    const SampleInfo info{track.id, sample.frame, sample.cluster, track.accepted_class, track.accepted_probability,
                          true};
    const Span<const float> features(pending_features(slot, track.pending_head), config_.feature_count);
    if (out.push(info, features) != Status::ok) return false;
    track.pending_head = (track.pending_head + 1) % config_.max_pending_per_track;
    --track.pending_count;
    ++stats_.emitted;
    ++stats_.emitted_delayed;
  }
  return true;
}

Status Discriminator::observe(std::uint32_t track_id, std::uint32_t frame, std::uint32_t cluster,
                              const Annotation& annotation, Span<const float> features, SampleBatch& out) noexcept {
  if (!initialized_) return Status::not_initialized;
  if (features.size() != config_.feature_count || !out.initialized() || out.feature_count() != config_.feature_count) {
    return Status::invalid_argument;
  }
  if (!all_finite(features)) {
    ++stats_.non_finite_features;
    return Status::non_finite_input;
  }
  TrackState* track = find_or_add(track_id);
  if (track == nullptr) {
    ++stats_.track_table_full;
    return Status::capacity_exceeded;
  }
  ++stats_.observations;
  Status status = Status::ok;
  bool non_finite = false;
  if (annotation.class_id == kUnknownClass) {
    ++stats_.unknown_samples;
  } else if (is_known_class(annotation.class_id) && add_evidence(*track, annotation)) {
    ++stats_.evidence_samples;
  } else {
    ++stats_.invalid_evidence;
    const float s = config_.evidence == Evidence::iou ? annotation.iou : annotation.detection_score;
    non_finite = !std::isfinite(s);
  }
  decide(*track);

  bool emitted = false;
  if (track->accepted_class != kUnknownClass && flush_pending(*track, out)) {
    const SampleInfo info{track_id, frame, cluster, track->accepted_class, track->accepted_probability, false};
    emitted = out.push(info, features) == Status::ok;
    if (emitted) ++stats_.emitted;
  }
  if (!emitted) {
    if (track->accepted_class != kUnknownClass) {
      ++stats_.deferred;
      status = Status::capacity_exceeded;
    }
    if (!pend(*track, frame, cluster, features)) status = Status::capacity_exceeded;
  }
  return non_finite ? Status::non_finite_input : status;
}

void Discriminator::release(TrackState& track) noexcept {
  stats_.pending_discarded += track.pending_count;
  ++stats_.tracks_retired;
  track = TrackState{};
  --tracked_;
}

void Discriminator::retire_absent(Span<const std::uint32_t> live_track_ids) noexcept {
  for (TrackState& t : tracks_) {
    if (t.in_use && !contains(live_track_ids, t.id)) release(t);
  }
}

void Discriminator::retire(std::uint32_t track_id) noexcept {
  TrackState* t = find(track_id);
  if (t != nullptr) release(*t);
}

float Discriminator::log_odds(std::uint32_t track_id, std::int32_t class_id) const noexcept {
  const TrackState* t = find(track_id);
  if (t == nullptr || !is_known_class(class_id)) return 0.0F;
  return t->log_odds[class_id];
}

float Discriminator::probability(std::uint32_t track_id, std::int32_t class_id) const noexcept {
  const TrackState* t = find(track_id);
  if (t == nullptr || !is_known_class(class_id)) return 0.0F;
  return sigmoid(t->log_odds[class_id]);
}

std::int32_t Discriminator::track_class(std::uint32_t track_id) const noexcept {
  const TrackState* t = find(track_id);
  return t == nullptr ? kUnknownClass : t->accepted_class;
}

std::size_t Discriminator::pending(std::uint32_t track_id) const noexcept {
  const TrackState* t = find(track_id);
  return t == nullptr ? 0 : t->pending_count;
}

bool Discriminator::oldest_pending_frame(std::uint32_t& frame) const noexcept {
  bool any = false;
  for (const TrackState& t : tracks_) {
    if (!t.in_use) continue;
    const std::size_t row = slot_of(t) * config_.max_pending_per_track;
    for (std::uint32_t k = 0; k < t.pending_count; ++k) {
      const std::uint32_t f = pending_[row + (t.pending_head + k) % config_.max_pending_per_track].frame;
      if (!any || f < frame) frame = f;
      any = true;
    }
  }
  return any;
}

}  // namespace otl::label
