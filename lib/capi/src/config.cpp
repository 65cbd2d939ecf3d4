// otl_config <-> otl::pipeline::PipelineConfig, and the status names.

#include <cstddef>
#include <cstdint>

#include "capi_internal.hpp"
#include "otl/core/version.hpp"
#include "otl/features/feature_layout.hpp"
#include "otl/label/classes.hpp"

namespace otl::capi {
namespace {

// The C API's numbers are the library's: a renumbering there must fail here, not in a field.
static_assert(OTL_OK == static_cast<int>(Status::ok) && OTL_CAPACITY_EXCEEDED == static_cast<int>(Status::capacity_exceeded) &&
                  OTL_INVALID_ARGUMENT == static_cast<int>(Status::invalid_argument) &&
                  OTL_INVALID_CONFIG == static_cast<int>(Status::invalid_config) &&
                  OTL_NOT_INITIALIZED == static_cast<int>(Status::not_initialized) &&
                  OTL_NON_FINITE_INPUT == static_cast<int>(Status::non_finite_input) &&
                  OTL_OUT_OF_BOUNDS == static_cast<int>(Status::out_of_bounds) &&
                  OTL_TRUNCATED == static_cast<int>(Status::truncated) &&
                  OTL_BAD_MAGIC == static_cast<int>(Status::bad_magic) &&
                  OTL_UNSUPPORTED_VERSION == static_cast<int>(Status::unsupported_version) &&
                  OTL_CHECKSUM_MISMATCH == static_cast<int>(Status::checksum_mismatch) &&
                  OTL_CORRUPT_DATA == static_cast<int>(Status::corrupt_data) &&
                  OTL_TIME_NOT_INCREASING == static_cast<int>(Status::time_not_increasing) &&
                  OTL_NUMERICAL_FAILURE == static_cast<int>(Status::numerical_failure) &&
                  OTL_EMPTY_INPUT == static_cast<int>(Status::empty_input) &&
                  OTL_NOT_FOUND == static_cast<int>(Status::not_found),
              "otl_status must mirror otl::Status");
static_assert(OTL_CLASS_COUNT == label::kClassCount && OTL_CLASS_UNKNOWN == label::kUnknownClass &&
                  OTL_FEATURE_COUNT == features::kFeatureCount,
              "otl.h class and feature counts must match the library");
static_assert(OTL_FRAME_REFUSED == pipeline::kFrameRefused && OTL_FRAME_POINTS_CAPPED == pipeline::kFramePointsCapped &&
                  OTL_FRAME_NON_FINITE_POINTS == pipeline::kFrameNonFinitePoints &&
                  OTL_FRAME_BAD_CAMERA == pipeline::kFrameBadCamera &&
                  OTL_FRAME_LEARN_REJECTED == pipeline::kFrameLearnRejected && pipeline::kFrameFlagCount == 14,
              "OTL_FRAME_* must mirror otl::pipeline::FrameFlag");

}  // namespace

Status to_pipeline_config(const otl_config& cfg, pipeline::PipelineConfig& out) noexcept {
  if (cfg.wiring < OTL_WIRING_FULL || cfg.wiring > OTL_WIRING_VOLUMETRIC_ONLY || cfg.learn_mode < OTL_LEARN_IN_STEP ||
      cfg.learn_mode > OTL_LEARN_DEFERRED || cfg.balance < OTL_BALANCE_NONE || cfg.balance > OTL_BALANCE_ADAPTIVE ||
      cfg.max_strided_points > cfg.max_input_points) {
    return Status::invalid_config;
  }
  pipeline::PipelineConfig c = pipeline::PipelineConfig::paper();
  c.preprocess.max_input_points = cfg.max_input_points;
  c.preprocess.max_voxels = cfg.max_voxels;
  c.preprocess.min_range_m = cfg.min_range_m;
  c.preprocess.max_range_m = cfg.max_range_m;
  c.preprocess.voxel_leaf_m = cfg.voxel_leaf_m;
  c.preprocess.z_min_m = cfg.z_min_m;
  c.preprocess.z_max_m = cfg.z_max_m;
  c.preprocess.remove_ground = cfg.remove_ground;
  c.preprocess.ground_distance_m = cfg.ground_distance_m;
  c.cluster.tolerance_m = cfg.cluster_tolerance_m;
  c.cluster.min_points = cfg.min_cluster_points;
  c.cluster.max_points = cfg.max_cluster_points;
  c.cluster.max_input_points = cfg.max_clustered_points;
  c.cluster.max_clusters = cfg.max_clusters;
  c.annotator.max_clusters = cfg.max_clusters;
  c.annotator.min_detection_score = cfg.min_detection_score;
  c.annotator.max_detections = cfg.max_detections;
  c.annotator.max_candidates = cfg.max_candidates;
  c.tracker.max_tracks = cfg.max_tracks;
  c.discriminator.max_tracks = cfg.max_tracks;
  c.tracker.max_measurements = cfg.max_measurements;
  c.tracker.max_dt_s = cfg.max_frame_gap_s;
  c.discriminator.track_probability_min = cfg.track_probability_min;
  c.discriminator.max_pending_per_track = cfg.max_pending_per_track;
  c.discriminator.max_samples_per_frame = cfg.max_samples_per_frame;
  c.selection.balance = static_cast<label::Balance>(cfg.balance);
  c.forest.num_trees = cfg.num_trees;
  c.forest.max_depth = cfg.max_depth;
  c.forest.num_random_tests = cfg.num_random_tests;
  c.forest.counter_threshold = cfg.counter_threshold;
  c.forest.memory_budget_bytes = cfg.memory_budget_bytes;
  c.forest.replacement_interval_samples = cfg.replacement_interval_samples;
  c.forest.replacement_max_oob_error = cfg.replacement_max_oob_error;
  c.forest.seed = cfg.seed;
  c.wiring = static_cast<pipeline::Wiring>(cfg.wiring);
  c.learn_mode = static_cast<pipeline::LearnMode>(cfg.learn_mode);
  if (c.validate() != Status::ok) return Status::invalid_config;
  out = c;
  return Status::ok;
}

void from_pipeline_config(const pipeline::PipelineConfig& c, otl_config& out) noexcept {
  out = otl_config{};
  out.max_input_points = c.preprocess.max_input_points;
  out.max_voxels = c.preprocess.max_voxels;
  out.max_strided_points = 0;
  out.min_range_m = c.preprocess.min_range_m;
  out.max_range_m = c.preprocess.max_range_m;
  out.voxel_leaf_m = c.preprocess.voxel_leaf_m;
  out.z_min_m = c.preprocess.z_min_m;
  out.z_max_m = c.preprocess.z_max_m;
  out.remove_ground = c.preprocess.remove_ground;
  out.ground_distance_m = c.preprocess.ground_distance_m;
  out.cluster_tolerance_m = c.cluster.tolerance_m;
  out.min_cluster_points = c.cluster.min_points;
  out.max_cluster_points = c.cluster.max_points;
  out.max_clustered_points = c.cluster.max_input_points;
  out.max_clusters = c.cluster.max_clusters;
  out.min_detection_score = c.annotator.min_detection_score;
  out.max_detections = c.annotator.max_detections;
  out.max_candidates = c.annotator.max_candidates;
  out.max_tracks = static_cast<std::uint32_t>(c.tracker.max_tracks);
  out.max_measurements = static_cast<std::uint32_t>(c.tracker.max_measurements);
  out.max_frame_gap_s = c.tracker.max_dt_s;
  out.track_probability_min = c.discriminator.track_probability_min;
  out.max_pending_per_track = c.discriminator.max_pending_per_track;
  out.max_samples_per_frame = c.discriminator.max_samples_per_frame;
  out.balance = static_cast<std::int32_t>(c.selection.balance);
  out.num_trees = c.forest.num_trees;
  out.max_depth = c.forest.max_depth;
  out.num_random_tests = c.forest.num_random_tests;
  out.counter_threshold = c.forest.counter_threshold;
  out.memory_budget_bytes = c.forest.memory_budget_bytes;
  out.replacement_interval_samples = c.forest.replacement_interval_samples;
  out.replacement_max_oob_error = c.forest.replacement_max_oob_error;
  out.seed = c.forest.seed;
  out.wiring = static_cast<std::int32_t>(c.wiring);
  out.learn_mode = static_cast<std::int32_t>(c.learn_mode);
}

}  // namespace otl::capi

extern "C" {

const char* otl_status_string(int status) {
  switch (status) {
    case OTL_NULL_POINTER: return "null_pointer";
    case OTL_BUFFER_TOO_SMALL: return "buffer_too_small";
    case OTL_MISALIGNED: return "misaligned";
    default: break;
  }
  if (status < OTL_OK || status > OTL_NOT_FOUND) return "unknown_status";
  return otl::to_string(static_cast<otl::Status>(status));
}

const char* otl_version(void) { return otl::kVersion; }

otl_status otl_config_paper(otl_config* cfg) {
  if (cfg == nullptr) return OTL_NULL_POINTER;
  otl::capi::from_pipeline_config(otl::pipeline::PipelineConfig::paper(), *cfg);
  return OTL_OK;
}

otl_status otl_config_ecu(otl_config* cfg) {
  if (cfg == nullptr) return OTL_NULL_POINTER;
  otl::capi::from_pipeline_config(otl::pipeline::PipelineConfig::ecu(), *cfg);
  return OTL_OK;
}

otl_status otl_config_validate(const otl_config* cfg) {
  if (cfg == nullptr) return OTL_NULL_POINTER;
  otl::pipeline::PipelineConfig c;
  return otl::capi::to_c(otl::capi::to_pipeline_config(*cfg, c));
}

}  // extern "C"
