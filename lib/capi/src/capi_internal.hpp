#pragma once
// What the C API's translation units share: the C <-> C++ config and status mapping, and the
// handle layouts (both live at the start of a caller buffer, identified by a magic word).

#include <cstdint>

#include "otl/core/geometry.hpp"
#include "otl/core/status.hpp"
#include "otl/label/annotator.hpp"
#include "otl/orf/compact_model.hpp"
#include "otl/otl.h"
#include "otl/pipeline/pipeline.hpp"
#include "otl/pipeline/pipeline_config.hpp"

struct otl_pipeline {
  std::uint32_t magic = 0;
  otl::pipeline::Pipeline pipeline;
  /// Staging for point arrays whose stride is not 16 (max_strided_points records).
  otl::PointXYZI* strided_points = nullptr;
  std::uint32_t strided_capacity = 0;
  /// The frame's detections as the annotator reads them: max_detections + 1 records, so a
  /// longer list still reaches the annotator as "over its cap" and is flagged there.
  otl::label::Detection2D* detections = nullptr;
  std::uint32_t detection_capacity = 0;
  /// Bits the C API adds to the pipeline's flags for the last step (a strided copy capped).
  std::uint32_t extra_flags = 0;
};

struct otl_model {
  std::uint32_t magic = 0;
  otl::orf::CompactModel model;
};

namespace otl::capi {

constexpr std::uint32_t kPipelineMagic = 0x504C544FU;  // "OTLP"
constexpr std::uint32_t kModelMagic = 0x4D4C544FU;     // "OTLM"

constexpr otl_status to_c(Status status) noexcept { return static_cast<otl_status>(status); }

/// cfg as the C++ config (paper() with cfg's fields); invalid_config when an enum field is
/// out of range or the C API's own fields contradict (the rest is PipelineConfig::validate()).
Status to_pipeline_config(const otl_config& cfg, pipeline::PipelineConfig& out) noexcept;
/// The C fields of a C++ config (the inverse of to_pipeline_config on those fields).
void from_pipeline_config(const pipeline::PipelineConfig& config, otl_config& out) noexcept;

/// p when it is non-null, aligned and holds an initialised pipeline; else the status saying why.
otl_status check_handle(const otl_pipeline* p) noexcept;

}  // namespace otl::capi
