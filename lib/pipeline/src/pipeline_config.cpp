#include "otl/features/feature_layout.hpp"
#include "otl/label/classes.hpp"
#include "otl/pipeline/pipeline_config.hpp"

namespace otl::pipeline {

const char* to_string(Wiring wiring) noexcept {
  switch (wiring) {
    case Wiring::full: return "full";
    case Wiring::no_tracker: return "no-tracker";
    case Wiring::volumetric_only: return "volumetric-only";
  }
  return "?";
}

Status PipelineConfig::validate() const noexcept {
  const Status modules[] = {preprocess.validate(),     cluster.validate(),   volumetric.validate(),
                            annotator.validate(),      tracker.validate(),   discriminator.validate(),
                            selection.validate(),      size_templates.validate(), features.validate(),
                            forest.validate()};
  for (const Status s : modules) {
    if (s != Status::ok) return Status::invalid_config;
  }
  const bool wiring_known = wiring == Wiring::full || wiring == Wiring::no_tracker || wiring == Wiring::volumetric_only;
  const bool mode_known = learn_mode == LearnMode::in_step || learn_mode == LearnMode::deferred;
  // The sizes the stages hand each other must agree: every kept cluster can be annotated,
  // described and become a measurement; every track has a discriminator entry; samples are
  // descriptor rows the forest accepts.  The clusterer's point capacity need not cover the
  // preprocessor's: the cloud it gets is a data-dependent fraction of the sweep (after the
  // voxel grid, z clip and ground removal), and a larger one is clustered up to the capacity
  // and flagged kFramePointsCapped (ecu() relies on it).
  const bool consistent =
      forest.num_features == features::kFeatureCount && forest.num_classes == label::kClassCount &&
      discriminator.feature_count == forest.num_features && discriminator.max_tracks >= tracker.max_tracks &&
      annotator.max_clusters >= cluster.max_clusters;
  return wiring_known && mode_known && consistent ? Status::ok : Status::invalid_config;
}

PipelineConfig PipelineConfig::paper() noexcept { return PipelineConfig{}; }

PipelineConfig PipelineConfig::ecu() noexcept {
  // Pipeline::required_bytes(ecu()) <= 16 MiB (tested; docs/benchmarks.md § memory), every
  // algorithm parameter as paper().  The input holds a whole KITTI HDL-64 sweep (124 Ki points;
  // the sweeps of tracking 0000 and of otl synth drives have <= 124 919); what is sized down
  // is what follows the voxel grid, by what a sweep leaves: 45-63 k voxels of 0.1 m (cap
  // 72 Ki), 9-22 k points after the z clip and the ground removal for the clusterer (cap
  // 32 Ki, KITTI 0000's largest is 25 982; a larger cloud is clustered up to it and flagged
  // kFramePointsCapped), 512 clusters, and the forest's pool: 1.5 MiB (1 115 leaf slots)
  // instead of 32 MiB; the 300-frame synthetic drive grows 1 044 leaves, a longer drive fills
  // it and then refuses splits (counted) and relies on tree replacement to regrow.
  PipelineConfig c;
  c.preprocess.max_input_points = 124U * 1024U;
  c.preprocess.max_voxels = 72U * 1024U;
  c.cluster.max_input_points = 32U * 1024U;
  c.cluster.max_clusters = 512;
  c.annotator.max_clusters = 512;
  c.forest.memory_budget_bytes = std::uint64_t{3} << 19;
  return c;
}

PipelineConfig PipelineConfig::reference() noexcept {
  PipelineConfig c;
  c.annotator = label::AnnotatorConfig::reference_preset();
  c.volumetric.min_height_m = 0.1F;
  c.selection = label::SampleSelectorConfig::reference_preset();
  c.discriminator.evidence = label::Evidence::iou;
  c.wiring = Wiring::no_tracker;
  return c;
}

}  // namespace otl::pipeline
