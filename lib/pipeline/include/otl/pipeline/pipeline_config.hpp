#pragma once
// Configuration of the whole per-frame system: one struct made of the module configs
// (each with the paper's defaults) plus the pipeline's own switches.  docs/design/pipeline.md.

#include <cstdint>

#include "otl/cluster/config.hpp"
#include "otl/core/status.hpp"
#include "otl/features/feature_config.hpp"
#include "otl/label/annotator.hpp"
#include "otl/label/discriminator.hpp"
#include "otl/label/sample_selector.hpp"
#include "otl/label/size_template.hpp"
#include "otl/orf/forest_config.hpp"
#include "otl/track/tracker_config.hpp"

namespace otl::pipeline {

/// Where the training labels come from (the paper's Fig. 5 ablations).
enum class Wiring : std::uint8_t {
  full,             ///< annotator -> tracker -> discriminator: a confident track labels all its samples (paper)
  no_tracker,       ///< each frame's IoU-annotated clusters are learned directly (what the released code does)
  volumetric_only,  ///< no camera: clusters labelled by their size alone (label::classify_by_size)
};
const char* to_string(Wiring wiring) noexcept;

/// When the forest learns the samples a frame produced.
enum class LearnMode : std::uint8_t {
  in_step,   ///< inside step()
  deferred,  ///< in learn(), which an ECU schedules in another time slot, before the next step()
};

struct PipelineConfig {
  bool preprocess_enabled = true;  ///< false: the clusterer sees the raw frame (non-finite points still dropped)
  cluster::PreprocessConfig preprocess;
  cluster::ClusterConfig cluster;
  bool volumetric_enabled = true;
  cluster::VolumetricConfig volumetric;
  label::AnnotatorConfig annotator;
  track::TrackerConfig tracker;
  label::DiscriminatorConfig discriminator;
  label::SampleSelectorConfig selection;
  label::SizeTemplateConfig size_templates;
  features::FeatureConfig features;
  orf::ForestConfig forest;
  Wiring wiring = Wiring::full;
  LearnMode learn_mode = LearnMode::in_step;

  /// Every module config valid, and the shared sizes consistent: the discriminator's track
  /// table and feature width match the tracker and the forest, the annotator and the
  /// features cover the clusterer's max_clusters, the forest has label::kClassCount classes.
  Status validate() const noexcept;

  /// The paper's parameters (docs/design/pipeline.md) with every capacity consistent.
  static PipelineConfig paper() noexcept;
  /// The released research code's behaviour where it differs (reference matching, the
  /// fixed 1/16, 1/2, 1 undersampling, the direct wiring, volumetric height 0.1 m).
  static PipelineConfig reference() noexcept;
  /// An ECU budget: the paper's algorithm with Pipeline::required_bytes <= 16 MiB
  /// (docs/benchmarks.md § memory): a smaller forest pool and capacities sized for a KITTI
  /// HDL-64 sweep (~120 k points) rather than the compile-time maxima.
  static PipelineConfig ecu() noexcept;
};

}  // namespace otl::pipeline
