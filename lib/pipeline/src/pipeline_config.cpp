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
  // descriptor rows the forest accepts.
  const bool consistent =
      forest.num_features == features::kFeatureCount && forest.num_classes == label::kClassCount &&
      discriminator.feature_count == forest.num_features && discriminator.max_tracks >= tracker.max_tracks &&
      annotator.max_clusters >= cluster.max_clusters &&
      (!preprocess_enabled || preprocess.max_input_points <= cluster.max_input_points);
  return wiring_known && mode_known && consistent ? Status::ok : Status::invalid_config;
}

PipelineConfig PipelineConfig::paper() noexcept { return PipelineConfig{}; }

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
