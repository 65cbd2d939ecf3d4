#include "otl/label/annotator.hpp"

namespace otl::label {

// First-commit stub: the real implementation follows.
Status AnnotatorConfig::validate() const noexcept { return Status::ok; }
AnnotatorConfig AnnotatorConfig::reference_preset() noexcept { return AnnotatorConfig{}; }
float reference_integer_iou(const Box2&, const Box2&) noexcept { return 0.0F; }
std::size_t Annotator::required_bytes(const AnnotatorConfig&) noexcept { return 0; }
Status Annotator::init(const AnnotatorConfig& config, Arena&) noexcept {
  config_ = config;
  return Status::ok;
}
Status Annotator::annotate(Span<const cluster::Cluster>, Span<const Detection2D>, const CameraModel&,
                           Span<Annotation>) noexcept {
  return Status::not_initialized;
}

}  // namespace otl::label
