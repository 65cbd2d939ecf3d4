// Pipeline::step(): one frame through every stage.  The order of the stages and what each
// one owns is docs/design/pipeline.md's data-flow section.

#include "otl/pipeline/pipeline.hpp"

#include "otl/cluster/volumetric.hpp"
#include "otl/features/extractor.hpp"
#include "otl/label/size_template.hpp"

namespace otl::pipeline {
namespace {

constexpr std::size_t kK = label::kClassCount;
constexpr std::uint32_t kNoSlot = 0xFFFFFFFFU;

std::size_t argmax(const float* v, std::size_t n) noexcept {
  std::size_t best = 0;
  for (std::size_t i = 1; i < n; ++i) {
    if (v[i] > v[best]) best = i;
  }
  return best;
}

}  // namespace

const char* stage_name(std::size_t stage) noexcept {
  static const char* const kNames[StageTimes::kCount] = {"preprocess", "cluster", "describe", "predict", "annotate",
                                                         "track", "discriminate", "learn", "total"};
  return stage < StageTimes::kCount ? kNames[stage] : "?";
}

std::size_t Pipeline::required_bytes(const PipelineConfig& c) noexcept {
  Pipeline probe;
  return bytes_taken_by([&](Arena& arena) { return probe.init(c, arena, nullptr); });
}

Status Pipeline::init(const PipelineConfig& config, Arena& arena, ClockUs clock) noexcept {
  initialized_ = false;
  if (config.validate() != Status::ok) return Status::invalid_config;
  config_ = config;
  clock_ = clock;
  const std::size_t f = config.forest.num_features;
  const std::size_t clusters = config.cluster.max_clusters;
  const std::size_t tracks = config.tracker.max_tracks;
  const std::uint32_t batch = config.discriminator.max_samples_per_frame;
  const Status parts[] = {
      preprocessor_.init(config.preprocess, arena),
      clusterer_.init(config.cluster, arena),
      cluster_set_.init(arena, clusters, config.cluster.max_input_points),
      annotator_.init(config.annotator, arena),
      tracker_.init(config.tracker, arena),
      discriminator_.init(config.discriminator, arena),
      selector_.init(config.selection),
      forest_.init(config.forest, arena),
      emitted_.init(arena, batch, config.forest.num_features),
      kept_.init(arena, batch, config.forest.num_features),
      points_.init(arena, config.preprocess.max_input_points),
      clusters_.init(arena, clusters),
      feature_rows_.init(arena, clusters * f),
      annotations_.init(arena, clusters),
      measurements_.init(arena, clusters),
      live_tracks_.init(arena, tracks),
      tracks_.init(arena, tracks),
      live_ids_.init(arena, tracks),
      slot_votes_.init(arena, tracks * kK),
      cluster_slots_.init(arena, clusters),
  };
  for (const Status s : parts) {
    if (s != Status::ok) return s == Status::invalid_config ? s : Status::capacity_exceeded;
  }
  if (arena.is_counting()) return Status::ok;  // required_bytes(): storage counted, nothing to set up
  feature_rows_.resize(clusters * f);
  slot_votes_.resize(tracks * kK);
  kept_learned_ = true;
  learning_enabled_ = true;
  counters_ = RunCounters{};
  status_ = Status::ok;
  initialized_ = true;
  return Status::ok;
}

std::uint32_t Pipeline::now_us() const noexcept {
  return clock_ == nullptr ? 0U : static_cast<std::uint32_t>(clock_());
}

void Pipeline::lap(StageTimes::Stage stage, std::uint32_t& since) noexcept {
  const std::uint32_t now = now_us();
  times_.us[stage] = now - since;
  since = now;
}

void Pipeline::raise(std::uint32_t flag, Status status) noexcept {
  flags_ |= flag;
  status_ = more_severe(status_, status);
}

Status Pipeline::check_frame(const Frame& frame) noexcept {
  // The tracker owns the clock: it refuses exactly the frames its step() would refuse (and
  // remembers a backward timestamp), before any other stage has run.
  return tracker_.screen_time(frame.timestamp_s, frame.sensor_to_world, track_report_);
}

void Pipeline::reset() noexcept {
  if (!initialized_) return;
  tracker_.reset();
  live_ids_.clear();
  discriminator_.retire_absent(live_ids_.span());  // ids are never reused: slot votes restart by themselves
  live_tracks_.clear();
  tracks_.clear();
}

Status Pipeline::step(const Frame& frame) noexcept {
  if (!initialized_) return Status::not_initialized;
  flags_ = 0;
  status_ = Status::ok;
  times_ = StageTimes{};
  const Status refused = check_frame(frame);
  if (refused != Status::ok) {
    flags_ = kFrameRefused;
    status_ = refused;
    ++counters_.frames_refused;
    ++counters_.flag_counts[0];
    return status_;
  }
  if (!kept_learned_ && learning_enabled_) {
    counters_.samples_lost += kept_.size();
    raise(kFrameUnlearnedDropped, Status::ok);
  }
  frame_index_ = frame.index;
  ++counters_.frames;
  emitted_.clear();
  kept_.clear();
  kept_learned_ = false;

  const std::uint32_t start = now_us();
  std::uint32_t since = start;
  segment(frame, since);
  describe_and_predict(since);
  annotate(frame);
  lap(StageTimes::annotate, since);
  run_tracker(frame);
  lap(StageTimes::track, since);
  if (config_.wiring == Wiring::full) {
    discriminate(frame);
  } else {
    label_clusters_directly(frame);
  }
  select_samples();
  predict_tracks();
  lap(StageTimes::discriminate, since);
  if (config_.learn_mode == LearnMode::in_step) learn_kept();
  lap(StageTimes::learn, since);
  times_.us[StageTimes::total] = now_us() - start;
  finish_frame();
  return status_;
}

Status Pipeline::learn() noexcept {
  if (!initialized_) return Status::not_initialized;
  if (kept_learned_) return Status::ok;
  const std::uint32_t since = now_us();
  const Status s = learn_kept();
  times_.us[StageTimes::learn] = now_us() - since;
  return s;
}

void Pipeline::segment(const Frame& frame, std::uint32_t& since) noexcept {
  if (frame.points.empty()) raise(kFrameEmpty, Status::ok);
  if (config_.preprocess_enabled) {
    const Status s = preprocessor_.run(frame.points, points_, Span<std::uint32_t>());
    const cluster::PreprocessStats& ps = preprocessor_.stats();
    if (ps.over_capacity_points > 0) raise(kFramePointsCapped, Status::capacity_exceeded);
    if (ps.non_finite_points > 0) raise(kFrameNonFinitePoints, Status::ok);
    if (s != Status::ok && s != Status::empty_input && s != Status::capacity_exceeded) raise(0, s);
    cloud_ = PointView(points_.data(), points_.size());
  } else {
    cloud_ = frame.points;
  }
  lap(StageTimes::preprocess, since);

  clusters_.clear();
  const Status s = clusterer_.cluster(cloud_, cluster_set_);
  const cluster::ClusterStats& cs = cluster_set_.stats();
  if (cs.over_capacity_points > 0) raise(kFramePointsCapped, Status::capacity_exceeded);
  if (cs.non_finite_points > 0) raise(kFrameNonFinitePoints, Status::ok);
  if (cs.capacity_clusters > 0) raise(kFrameClusterCap, Status::capacity_exceeded);
  if (s != Status::ok && s != Status::empty_input && s != Status::capacity_exceeded &&
      s != Status::non_finite_input) {
    raise(0, s);
  }
  if (config_.volumetric_enabled) cluster::apply_volumetric_filter(config_.volumetric, cluster_set_);
  for (const cluster::Cluster& c : cluster_set_.clusters()) {
    ClusterOutput out;
    out.cluster = c;
    clusters_.push_back(out);  // capacities equal: cannot fail
  }
  counters_.clusters += clusters_.size();
  lap(StageTimes::cluster, since);
}

Span<const std::uint32_t> Pipeline::cluster_indices(std::size_t cluster) const noexcept {
  if (cluster >= clusters_.size()) return {};
  return cluster_set_.indices(clusters_[cluster].cluster);
}

Span<const float> Pipeline::features(std::size_t cluster) const noexcept {
  const std::size_t f = config_.forest.num_features;
  if (cluster >= clusters_.size()) return {};
  return Span<const float>(feature_rows_.data() + cluster * f, f);
}

void Pipeline::describe_and_predict(std::uint32_t& since) noexcept {
  const std::size_t f = config_.forest.num_features;
  for (std::size_t i = 0; i < clusters_.size(); ++i) {
    ClusterOutput& c = clusters_[i];
    Span<float> row(feature_rows_.data() + i * f, f);
    c.descriptor_status = features::extract(config_.features, cloud_, cluster_set_.indices(c.cluster),
                                            Vec3f::Zero(), row);
    if (c.descriptor_status != Status::ok) raise(kFrameDescriptorRejected, Status::ok);
  }
  lap(StageTimes::describe, since);
  if (forest_.stats().samples_learned > 0) {
    for (std::size_t i = 0; i < clusters_.size(); ++i) {
      ClusterOutput& c = clusters_[i];
      if (c.descriptor_status != Status::ok) continue;
      std::uint32_t label = 0;
      if (forest_.predict(features(i), Span<float>(c.distribution, kK), label) != Status::ok) continue;
      c.predicted_class = static_cast<std::int32_t>(label);
      c.confidence = c.distribution[label];
    }
  }
  lap(StageTimes::predict, since);
}

void Pipeline::annotate(const Frame& frame) noexcept {
  annotations_.clear();
  annotations_.resize(clusters_.size());
  if (config_.wiring == Wiring::volumetric_only || frame.camera == nullptr) return;
  if (frame.camera->validate() != Status::ok) {
    raise(kFrameBadCamera, Status::invalid_argument);
    return;
  }
  const Status s = annotator_.annotate(cluster_set_.clusters(), frame.detections, *frame.camera,
                                       annotations_.span());
  const label::AnnotatorStats& stats = annotator_.stats();  // of this call
  if (stats.detections_malformed > 0) raise(kFrameBadDetections, Status::ok);
  if (s == Status::capacity_exceeded) raise(kFrameAnnotatorCap, s);
  for (std::size_t i = 0; i < clusters_.size(); ++i) clusters_[i].annotation = annotations_[i];
}

void Pipeline::run_tracker(const Frame& frame) noexcept {
  measurements_.clear();
  for (std::size_t i = 0; i < clusters_.size(); ++i) {
    const ClusterOutput& c = clusters_[i];
    track::Measurement m;
    m.x_m = c.cluster.centroid.x();
    m.y_m = c.cluster.centroid.y();
    m.z_m = c.cluster.centroid.z();
    m.box = c.cluster.box;
    m.annotator_class = c.annotation.class_id;
    m.annotator_score = c.annotation.class_id == label::kUnknownClass ? 1.0F : c.annotation.iou;
    m.index = static_cast<std::uint32_t>(i);
    measurements_.push_back(m);
  }
  // The tracker's frame number (its history) is the pipeline's own step count: unique even
  // when the caller's frame indices repeat.
  const auto step_number = static_cast<std::uint32_t>(counters_.frames);
  const track::FrameInput input{frame.timestamp_s, step_number, measurements_.span(), frame.sensor_to_world};
  // Gaps and clock jumps are the tracker's (its fault rules); tracks it closes lose their
  // pending samples in discriminate() (retire_absent), survivors keep theirs.
  const Status s = tracker_.step(input, track_report_);
  if ((track_report_.faults & track::kFaultClockReanchored) != 0U) raise(kFrameTrackerGap, Status::ok);
  if ((track_report_.faults & ~track::kFaultClockReanchored) != 0U) raise(kFrameTrackerFault, s);
  // Every live track (max_tracks fit): the discriminator follows tentative tracks too.
  if (tracker_.collect_live(live_tracks_) != Status::ok) raise(kFrameTrackerFault, Status::capacity_exceeded);
  live_ids_.clear();
  cluster_slots_.clear();
  cluster_slots_.resize(clusters_.size());
  for (std::uint32_t& slot : cluster_slots_) slot = kNoSlot;
  for (const track::TrackOutput& t : live_tracks_) {
    live_ids_.push_back(t.id);
    if (t.spawned) {  // a new track in its slot: its learned-class vote starts empty
      for (std::size_t k = 0; k < kK; ++k) slot_votes_[t.slot * kK + k] = 0.0F;
    }
    if (t.measurement >= clusters_.size()) continue;  // coasted (track::kNoMeasurement)
    clusters_[t.measurement].track_id = t.id;
    cluster_slots_[t.measurement] = t.slot;
  }
}

void Pipeline::discriminate(const Frame& frame) noexcept {
  const label::DiscriminatorStats before = discriminator_.stats();
  for (std::size_t i = 0; i < clusters_.size(); ++i) {
    const ClusterOutput& c = clusters_[i];
    if (c.track_id == 0 || c.descriptor_status != Status::ok) continue;
    discriminator_.observe(c.track_id, frame.index, static_cast<std::uint32_t>(i), c.annotation, features(i),
                           emitted_);
  }
  discriminator_.retire_absent(live_ids_.span());
  // A long-unconfirmed track's pending window sliding (oldest dropped) is the designed
  // bound, counted in discriminator().stats().pending_dropped, not flagged; a full track
  // table or batch is a capacity problem.
  const label::DiscriminatorStats& after = discriminator_.stats();
  if (after.track_table_full > before.track_table_full || after.deferred > before.deferred) {
    raise(kFrameSampleCap, Status::capacity_exceeded);
  }
}

void Pipeline::label_clusters_directly(const Frame& frame) noexcept {
  for (std::size_t i = 0; i < clusters_.size(); ++i) {
    ClusterOutput& c = clusters_[i];
    std::int32_t cls = c.annotation.class_id;
    float probability = c.annotation.detection_score;
    if (config_.wiring == Wiring::volumetric_only) {
      c.size_class = label::classify_by_size(c.cluster.box, config_.size_templates);
      cls = c.size_class;
      probability = 1.0F;
    }
    if (cls == label::kUnknownClass || c.descriptor_status != Status::ok) continue;
    label::SampleInfo info;
    info.track_id = c.track_id;
    info.frame = frame.index;
    info.cluster = static_cast<std::uint32_t>(i);
    info.label = cls;
    info.probability = probability;
    if (emitted_.push(info, features(i)) != Status::ok) raise(kFrameSampleCap, Status::capacity_exceeded);
  }
}

void Pipeline::select_samples() noexcept {
  counters_.samples_emitted += emitted_.size();
  if (emitted_.dropped() > 0) counters_.samples_lost += emitted_.dropped();
  for (std::size_t i = 0; i < emitted_.size(); ++i) {
    const label::SampleInfo& info = emitted_.info(i);
    if (!selector_.keep(info.label)) continue;
    selector_.count_learned(info.label);
    kept_.push(info, emitted_.features(i));  // same capacity as emitted_: cannot fail
    ++counters_.samples_kept;
  }
}

void Pipeline::predict_tracks() noexcept {
  // Per-slot vote: the sum of the learned distributions of the clusters the track was
  // associated with (emptied in run_tracker when a track spawns in the slot).
  for (std::size_t i = 0; i < clusters_.size(); ++i) {
    const ClusterOutput& c = clusters_[i];
    if (cluster_slots_[i] == kNoSlot || c.predicted_class == label::kUnknownClass) continue;
    float* votes = slot_votes_.data() + cluster_slots_[i] * kK;
    for (std::size_t k = 0; k < kK; ++k) votes[k] += c.distribution[k];
  }
  tracks_.clear();
  for (const track::TrackOutput& out : live_tracks_) {
    if (!out.is_output) continue;
    TrackOutput t;
    t.track = out;
    t.cluster = out.measurement == track::kNoMeasurement ? -1 : static_cast<std::int32_t>(out.measurement);
    for (std::int32_t k = 0; k < static_cast<std::int32_t>(kK); ++k) {
      const float p = discriminator_.probability(out.id, k);
      if (p > t.probability) {
        t.probability = p;
        t.accepted_class = p > config_.discriminator.track_probability_min ? k : label::kUnknownClass;
      }
    }
    const float* votes = slot_votes_.data() + out.slot * kK;
    float sum = 0.0F;
    for (std::size_t k = 0; k < kK; ++k) sum += votes[k];
    if (sum > 0.0F) {
      const std::size_t best = argmax(votes, kK);
      t.predicted_class = static_cast<std::int32_t>(best);
      t.confidence = votes[best] / sum;
    }
    tracks_.push_back(t);
  }
}

Status Pipeline::learn_kept() noexcept {
  kept_learned_ = true;
  if (!learning_enabled_) return Status::ok;
  Status first = Status::ok;
  for (std::size_t i = 0; i < kept_.size(); ++i) {
    const label::SampleInfo& info = kept_.info(i);
    // ok also when a full pool refused a split: the sample was learned (the forest counts
    // the refusal in splits_refused); only a refused sample is lost.
    const Status s = forest_.update(kept_.features(i), static_cast<std::uint32_t>(info.label));
    if (s == Status::ok) {
      ++counters_.samples_learned[info.label];
      continue;
    }
    if (first == Status::ok) first = s;
    ++counters_.samples_lost;
    raise(kFrameLearnRejected, Status::ok);
  }
  counters_.splits_refused = forest_.stats().splits_refused;
  counters_.trees_replaced = forest_.stats().trees_replaced;
  return first;
}

void Pipeline::finish_frame() noexcept {
  for (std::size_t bit = 0; bit < kFrameFlagCount; ++bit) {
    if ((flags_ >> bit) & 1U) ++counters_.flag_counts[bit];
  }
}

Status Pipeline::restore_checkpoint(ConstByteSpan checkpoint) noexcept {
  if (!initialized_) return Status::not_initialized;
  orf::ForestConfig saved;
  const Status s = orf::Forest::read_checkpoint_config(checkpoint, saved);
  if (s != Status::ok) return s;
  if (saved.num_features != config_.forest.num_features || saved.num_classes != config_.forest.num_classes) {
    return Status::invalid_config;
  }
  return forest_.restore_checkpoint(checkpoint);
}

}  // namespace otl::pipeline
