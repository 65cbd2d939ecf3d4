// libFuzzer target: the segmentor and the descriptor on fuzzed clouds.  The bytes are a
// velodyne .bin (x, y, z, reflectance float32, the last partial point dropped); the cloud
// goes through the paper preprocessing, the grid and the KD-tree clusterers (bounded
// configs), the volumetric filter and the feature extractor.  Checked: both clusterers give
// the same partition, every cluster's indices are in range and within the size bounds, and
// every described row is finite.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "otl/cluster/clusterer.hpp"
#include "otl/cluster/preprocess.hpp"
#include "otl/cluster/volumetric.hpp"
#include "otl/features/extractor.hpp"
#include "otl/kitti/velodyne.hpp"

namespace {

constexpr std::uint32_t kMaxPoints = 4096;  // bounded: a fuzz input is at most 64 KiB of points

struct Segmentor {
  explicit Segmentor(otl::cluster::Method method) {
    config.method = method;
    config.max_input_points = kMaxPoints;
    config.max_clusters = 64;
    config.min_points = 3;
    config.max_points = 2000;
    buffer.resize(otl::cluster::Clusterer::required_bytes(config) +
                  otl::cluster::ClusterSet::required_bytes(config.max_clusters, config.max_input_points));
    otl::Arena arena(buffer.data(), buffer.size());
    ok = clusterer.init(config, arena) == otl::Status::ok &&
         set.init(arena, config.max_clusters, config.max_input_points) == otl::Status::ok;
  }
  otl::cluster::ClusterConfig config;
  std::vector<unsigned char> buffer;
  otl::cluster::Clusterer clusterer;
  otl::cluster::ClusterSet set;
  bool ok = false;
};

struct Prepare {
  Prepare() {
    config = otl::cluster::PreprocessConfig::paper();
    config.max_input_points = kMaxPoints;
    buffer.resize(otl::cluster::Preprocessor::required_bytes(config) +
                  otl::Arena::bytes_for<otl::PointXYZI>(config.max_input_points));
    otl::Arena arena(buffer.data(), buffer.size());
    ok = preprocessor.init(config, arena) == otl::Status::ok && out.init(arena, config.max_input_points) == otl::Status::ok;
  }
  otl::cluster::PreprocessConfig config;
  std::vector<unsigned char> buffer;
  otl::cluster::Preprocessor preprocessor;
  otl::BoundedVector<otl::PointXYZI> out;
  bool ok = false;
};

void check_clusters(const otl::cluster::ClusterSet& set, const otl::cluster::ClusterConfig& config, std::size_t points) {
  for (std::size_t k = 0; k < set.size(); ++k) {
    const auto indices = set.indices(set[k]);
    if (indices.size() != set[k].count || indices.size() < config.min_points || indices.size() > config.max_points) {
      __builtin_trap();
    }
    for (std::uint32_t i : indices) {
      if (i >= points) __builtin_trap();
    }
  }
}

bool same_partition(const otl::cluster::ClusterSet& a, const otl::cluster::ClusterSet& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const auto ia = a.indices(a[k]);
    const auto ib = b.indices(b[k]);
    if (ia.size() != ib.size()) return false;
    for (std::size_t i = 0; i < ia.size(); ++i) {
      if (ia[i] != ib[i]) return false;
    }
  }
  return true;
}

void describe(const otl::cluster::ClusterSet& set, otl::PointView points) {
  std::vector<std::uint32_t> indices;
  std::vector<std::uint32_t> offsets{0};
  for (std::size_t k = 0; k < set.size(); ++k) {
    for (std::uint32_t i : set.indices(set[k])) indices.push_back(i);
    offsets.push_back(static_cast<std::uint32_t>(indices.size()));
  }
  std::vector<float> rows(set.size() * otl::features::kFeatureCount);
  std::vector<otl::Status> status(set.size());
  const otl::features::FeatureConfig config;
  const auto summary = otl::features::extract_batch(
      config, points, otl::Span<const std::uint32_t>(indices.data(), indices.size()),
      otl::Span<const std::uint32_t>(offsets.data(), offsets.size()), otl::Vec3f::Zero(),
      otl::Span<float>(rows.data(), rows.size()), otl::Span<otl::Status>(status.data(), status.size()));
  if (summary.status != otl::Status::ok) __builtin_trap();
  for (std::size_t k = 0; k < set.size(); ++k) {
    if (status[k] != otl::Status::ok) continue;
    for (std::size_t f = 0; f < otl::features::kFeatureCount; ++f) {
      if (!std::isfinite(rows[k * otl::features::kFeatureCount + f])) __builtin_trap();
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Prepare prepare;
  static Segmentor grid(otl::cluster::Method::grid);
  static Segmentor kdtree(otl::cluster::Method::kdtree);
  if (!prepare.ok || !grid.ok) __builtin_trap();
  auto cloud = otl::kitti::parse_velodyne(data, size - size % 16, "fuzz.bin");
  if (!cloud.ok()) return 0;
  const std::vector<otl::PointXYZI>& raw = cloud.value().points;

  // The raw cloud (NaN, Inf, huge values and all) straight into both clusterers, then the
  // preprocessed one, as the pipeline does.
  std::vector<std::uint32_t> origin(raw.size());
  (void)prepare.preprocessor.run(otl::PointView(raw.data(), raw.size()), prepare.out,
                                 otl::Span<std::uint32_t>(origin.data(), origin.size()));
  const std::vector<otl::PointXYZI> prepared(prepare.out.begin(), prepare.out.end());
  for (const std::vector<otl::PointXYZI>* cloud_points : {&raw, &prepared}) {
    const otl::PointView view(cloud_points->data(), cloud_points->size());
    (void)grid.clusterer.cluster(view, grid.set);
    check_clusters(grid.set, grid.config, view.size());
    if (kdtree.ok) {
      (void)kdtree.clusterer.cluster(view, kdtree.set);
      check_clusters(kdtree.set, kdtree.config, view.size());
      if (kdtree.set.status() == grid.set.status() && !same_partition(grid.set, kdtree.set)) __builtin_trap();
    }
    (void)otl::cluster::apply_volumetric_filter(otl::cluster::VolumetricConfig{}, grid.set);
    check_clusters(grid.set, grid.config, view.size());
    describe(grid.set, view);
  }
  return 0;
}
