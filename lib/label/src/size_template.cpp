#include "otl/label/size_template.hpp"

#include <cmath>

namespace otl::label {
namespace {

bool range_valid(const SizeRange& r) noexcept {
  return std::isfinite(r.min_m) && std::isfinite(r.max_m) && r.min_m >= 0.0F && r.min_m <= r.max_m;
}

bool fits(const SizeTemplate& t, float length, float width, float height) noexcept {
  return t.length.contains(length) && t.width.contains(width) && t.height.contains(height);
}

}  // namespace

Status SizeTemplateConfig::validate() const noexcept {
  for (const SizeTemplate& t : templates) {
    if (!range_valid(t.length) || !range_valid(t.width) || !range_valid(t.height)) return Status::invalid_config;
  }
  return Status::ok;
}

std::int32_t classify_by_size(const Box3& box, const SizeTemplateConfig& config) noexcept {
  const float a = box.size.x();
  const float b = box.size.y();
  const float height = box.size.z();
  if (!std::isfinite(a) || !std::isfinite(b) || !std::isfinite(height)) return kUnknownClass;
  const float length = a > b ? a : b;
  const float width = a > b ? b : a;
  std::int32_t found = kUnknownClass;
  for (std::size_t c = 0; c < kClassCount; ++c) {
    if (!config.enabled[c] || !fits(config.templates[c], length, width, height)) continue;
    if (found != kUnknownClass) return kUnknownClass;  // ambiguous
    found = static_cast<std::int32_t>(c);
  }
  return found;
}

}  // namespace otl::label
