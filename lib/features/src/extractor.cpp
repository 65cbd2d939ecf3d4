#include "otl/features/extractor.hpp"

#include <cmath>

#include "cluster_view.hpp"
#include "otl/core/limits.hpp"

namespace otl::features {

const char* to_string(Convention convention) noexcept {
  switch (convention) {
    case Convention::paper:
      return "paper";
    case Convention::reference:
      return "reference";
  }
  return "unknown";
}

Status FeatureConfig::validate() const noexcept {
  if (convention != Convention::paper && convention != Convention::reference) return Status::invalid_config;
  if (minimum_points < 3 || minimum_points > kMaxPointsPerFrame) return Status::invalid_config;
  return Status::ok;
}

namespace {

bool is_finite(const Vec3f& v) noexcept { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

bool all_finite(const float* values) noexcept {
  for (std::size_t i = 0; i < kFeatureCount; ++i) {
    if (!std::isfinite(values[i])) return false;
  }
  return true;
}

void fill_zero(float* values) noexcept {
  for (std::size_t i = 0; i < kFeatureCount; ++i) values[i] = 0.0F;
}

/// extract() after the output size check: writes the descriptor or zeros.
Status describe(const FeatureConfig& config, PointView points, Span<const std::uint32_t> indices,
                const Vec3f& sensor_origin, float* out) noexcept {
  fill_zero(out);
  if (config.validate() != Status::ok) return Status::invalid_config;
  if (indices.size() < config.minimum_points) return Status::empty_input;
  if (!is_finite(sensor_origin)) return Status::non_finite_input;
  const detail::ClusterView cluster{points, indices};
  detail::FirstMoments moments;
  const Status status = detail::compute_first_moments(cluster, sensor_origin, moments);
  if (status != Status::ok) return status;
  detail::IntensityAccumulator intensity(moments);
  detail::SliceAccumulator slices(moments);
  slices.accumulate(cluster, intensity);
  if (slices.find_axes()) slices.accumulate_extents(cluster);
  out[kIndexNumPoints] = static_cast<float>(moments.count);
  out[kIndexMinRange] = moments.min_range_m;
  detail::write_shape_tensors(moments, slices.cluster_scatter(moments.centroid), config.convention,
                              out + kIndexCovariance);
  slices.write(out + kIndexSlices);
  intensity.write(config.convention, out + kIndexHistogram);
  if (all_finite(out)) return Status::ok;
  fill_zero(out);
  return Status::numerical_failure;
}

/// invalid_argument unless offsets is a non-decreasing list of positions in indices.
Status check_offsets(Span<const std::uint32_t> indices, Span<const std::uint32_t> offsets) noexcept {
  if (offsets.empty()) return Status::invalid_argument;
  for (std::size_t k = 0; k + 1 < offsets.size(); ++k) {
    if (offsets.data()[k + 1] < offsets.data()[k]) return Status::invalid_argument;
  }
  return offsets.data()[offsets.size() - 1] <= indices.size() ? Status::ok : Status::invalid_argument;
}

void count_outcome(Status status, BatchSummary& summary) noexcept {
  if (status == Status::ok) {
    ++summary.described;
  } else if (status == Status::empty_input) {
    ++summary.too_few_points;
  } else {
    ++summary.rejected;
  }
}

}  // namespace

Status extract(const FeatureConfig& config, PointView points, Span<const std::uint32_t> indices,
               const Vec3f& sensor_origin, Span<float> out) noexcept {
  if (out.size() != kFeatureCount) return Status::invalid_argument;
  return describe(config, points, indices, sensor_origin, out.data());
}

BatchSummary extract_batch(const FeatureConfig& config, PointView points, Span<const std::uint32_t> indices,
                           Span<const std::uint32_t> offsets, const Vec3f& sensor_origin, Span<float> rows,
                           Span<Status> row_status) noexcept {
  BatchSummary summary;
  if (config.validate() != Status::ok) {
    summary.status = Status::invalid_config;
    return summary;
  }
  summary.status = check_offsets(indices, offsets);
  if (summary.status != Status::ok) return summary;
  const std::size_t clusters = offsets.size() - 1;
  const std::size_t row_capacity = rows.size() / kFeatureCount;
  const std::size_t capacity = row_capacity < row_status.size() ? row_capacity : row_status.size();
  const std::size_t written = clusters < capacity ? clusters : capacity;
  for (std::size_t k = 0; k < written; ++k) {
    const std::uint32_t begin = offsets.data()[k];
    const Span<const std::uint32_t> cluster(indices.data() + begin, offsets.data()[k + 1] - begin);
    const Status status = describe(config, points, cluster, sensor_origin, rows.data() + k * kFeatureCount);
    row_status.data()[k] = status;
    count_outcome(status, summary);
  }
  summary.dropped = clusters - written;
  if (summary.dropped > 0) summary.status = Status::capacity_exceeded;
  return summary;
}

}  // namespace otl::features
