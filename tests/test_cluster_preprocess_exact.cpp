// The Preprocessor's fast paths (cluster::detail::VoxelGrid, cluster::detail::InlierCounter, the composed
// origin map) against straightforward references that do the same float operations in the
// same order, so every comparison is bit for bit: a std::map voxel grid, a point-by-point
// inlier count, and the whole paper chain with brute-force RANSAC scoring.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "otl/cluster/detail/inlier_counter.hpp"
#include "otl/cluster/detail/voxel_grid.hpp"
#include "otl/cluster/preprocess.hpp"
#include "otl/core/random.hpp"
#include "otl/kitti/velodyne.hpp"
#include "test_cluster_oracle.hpp"

using namespace otl;
using namespace otl::cluster;

namespace {

bool same_bits(const PointXYZI& a, const PointXYZI& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// Voxel grid as a map from integer indices: voxels in order of their first point, sums of
/// (p - first point) in input order, mean = first + sum * (1 / count).
struct ReferenceVoxels {
  std::vector<PointXYZI> out;
  std::vector<std::uint32_t> voxel_of;
};

/// max_voxels: a point whose voxel is not among the first max_voxels voxels is refused
/// (voxel_of = kRemoved), counted in refused.
ReferenceVoxels reference_voxels(const std::vector<PointXYZI>& in, float leaf, std::size_t max_voxels = SIZE_MAX,
                                 std::uint32_t* refused = nullptr) {
  using Key = std::tuple<long, long, long>;
  const float inv = 1.0F / leaf;
  std::map<Key, std::uint32_t> id_of;
  std::vector<PointXYZI> first;
  std::vector<Vec4f> sum;
  std::vector<std::uint32_t> count;
  ReferenceVoxels r;
  for (const PointXYZI& p : in) {
    const Key key{static_cast<long>(std::floor(p.x * inv)), static_cast<long>(std::floor(p.y * inv)),
                  static_cast<long>(std::floor(p.z * inv))};
    auto it = id_of.find(key);
    if (it == id_of.end() && first.size() == max_voxels) {
      r.voxel_of.push_back(kRemoved);
      if (refused != nullptr) ++*refused;
      continue;
    }
    if (it == id_of.end()) {
      it = id_of.emplace(key, static_cast<std::uint32_t>(first.size())).first;
      first.push_back(p);
      sum.push_back(Vec4f::Zero());
      count.push_back(0);
    }
    const std::uint32_t v = it->second;
    const PointXYZI& f = first[v];
    sum[v] += Vec4f(p.x - f.x, p.y - f.y, p.z - f.z, p.intensity - f.intensity);
    ++count[v];
    r.voxel_of.push_back(v);
  }
  for (std::size_t v = 0; v < first.size(); ++v) {
    const float k = 1.0F / static_cast<float>(count[v]);
    const PointXYZI& f = first[v];
    r.out.push_back(PointXYZI{f.x + sum[v].x() * k, f.y + sum[v].y() * k, f.z + sum[v].z() * k,
                              f.intensity + sum[v].w() * k});
  }
  return r;
}

struct VoxelHarness {
  std::vector<unsigned char> buffer;
  Arena arena;
  cluster::detail::VoxelGrid grid;
  BoundedVector<PointXYZI> points;
  std::vector<std::uint32_t> voxel_of;
  explicit VoxelHarness(std::size_t n)
      : buffer(cluster::detail::VoxelGrid::required_bytes(n) + Arena::bytes_for<PointXYZI>(n) + 64),
        arena(buffer.data(), buffer.size()) {
    REQUIRE(grid.init(arena, n) == Status::ok);
    REQUIRE(points.init(arena, n) == Status::ok);
  }
  std::uint32_t run(const std::vector<PointXYZI>& in, float leaf) {
    points.clear();
    for (const PointXYZI& p : in) points.push_back(p);
    voxel_of.assign(in.size(), 0);
    return grid.apply(points, leaf, voxel_of.data());
  }
};

void check_voxels(VoxelHarness& h, const std::vector<PointXYZI>& in, float leaf) {
  const std::uint32_t voxels = h.run(in, leaf);
  const ReferenceVoxels ref = reference_voxels(in, leaf);
  REQUIRE(voxels == ref.out.size());
  REQUIRE(h.points.size() == ref.out.size());
  std::size_t differing = 0;
  for (std::size_t v = 0; v < ref.out.size(); ++v) differing += same_bits(h.points[v], ref.out[v]) ? 0U : 1U;
  CHECK(differing == 0);
  CHECK(h.voxel_of == ref.voxel_of);
}

std::vector<PointXYZI> lattice(int side, int per_voxel, float leaf, float origin) {
  std::vector<PointXYZI> in;
  Pcg32 rng(5);
  for (int r = 0; r < per_voxel; ++r) {
    for (int i = 0; i < side; ++i) {
      for (int j = 0; j < side; ++j) {
        for (int k = 0; k < side; ++k) {
          in.push_back(PointXYZI{origin + (static_cast<float>(i) + rng.uniform_float(0.01F, 0.99F)) * leaf,
                                 origin + (static_cast<float>(j) + rng.uniform_float(0.01F, 0.99F)) * leaf,
                                 origin + (static_cast<float>(k) + rng.uniform_float(0.01F, 0.99F)) * leaf,
                                 rng.uniform_float()});
        }
      }
    }
  }
  return in;
}

}  // namespace

TEST_CASE("voxel table = map reference: growth, dense tiles, one voxel, floor edges", "[cluster][preprocess][voxel]") {
  VoxelHarness h(40000);
  SECTION("every point its own voxel: the table grows from 1 to 2 slots per point") {
    const auto in = oracle::uniform_cloud(3, 40000, 50.0F);
    check_voxels(h, in, 0.001F);
    CHECK(h.points.size() > 39000);
    CHECK(h.grid.slots_in_use() >= 2 * h.points.size());
  }
  SECTION("a full lattice: every voxel of every 4 x 4 x 4 tile occupied, 3 points each") {
    const auto in = lattice(20, 3, 0.1F, -1.0F);
    check_voxels(h, in, 0.1F);
    CHECK(h.points.size() == 8000);
    CHECK(h.grid.last_max_probe() < h.grid.slots_in_use());
  }
  SECTION("all points in one voxel, and the same frame twice (tables reused)") {
    std::vector<PointXYZI> in(30000, PointXYZI{3.05F, -7.05F, -1.05F, 0.5F});
    for (std::size_t k = 0; k < in.size(); k += 7) in[k].x = 3.01F;
    check_voxels(h, in, 0.1F);
    CHECK(h.points.size() == 1);
    check_voxels(h, in, 0.1F);
  }
  SECTION("floor edges: -0, tiny negatives, exact multiples, large coordinates") {
    std::vector<PointXYZI> in;
    for (const float v : {0.0F, -0.0F, -1e-30F, 1e-30F, -0.1F, 0.1F, -0.2F, 0.3F, -999.95F, 999.95F, -1000.0F,
                          1000.0F, std::nextafter(-0.1F, 0.0F), std::nextafter(0.1F, 1.0F)}) {
      in.push_back(PointXYZI{v, 1.0F, -v, 0.25F});
      in.push_back(PointXYZI{1.0F, v, v, 0.75F});
    }
    check_voxels(h, in, 0.1F);
  }
}

TEST_CASE("voxel grid fed in pieces (the fused drop + crop pass) = in one piece = map reference",
          "[cluster][preprocess][voxel]") {
  VoxelHarness h(60000);
  const auto in = oracle::uniform_cloud(8, 60000, 20.0F);
  const ReferenceVoxels ref = reference_voxels(in, 0.1F);
  for (const std::uint32_t piece : {1U, 3U, 63U, 64U, 65U, 1000U, 60000U}) {
    INFO("piece " << piece);
    h.grid.begin(in.size(), 0.1F);
    std::vector<std::uint32_t> voxel_of(in.size(), 0);
    for (std::uint32_t at = 0; at < in.size(); at += piece) {
      const auto n = static_cast<std::uint32_t>(std::min<std::size_t>(piece, in.size() - at));
      h.grid.add(in.data() + at, n, voxel_of.data() + at);
    }
    REQUIRE(h.grid.voxels() == ref.out.size());
    std::vector<PointXYZI> out(h.grid.voxels());
    h.grid.finish(out.data());
    std::size_t differing = 0;
    for (std::size_t v = 0; v < out.size(); ++v) differing += same_bits(out[v], ref.out[v]) ? 0U : 1U;
    CHECK(differing == 0);
    CHECK(voxel_of == ref.voxel_of);
  }
}

TEST_CASE("range crop on squared ranges = min < sqrt(x*x + y*y) < max, at the boundaries to the last bit",
          "[cluster][preprocess][crop]") {
  Pcg32 rng(31);
  for (const auto& range : std::vector<std::pair<float, float>>{{2.0F, 100.0F}, {0.3F, 55.5F}, {0.0F, 7.77F},
                                                                {1.0F / 3.0F, 999.9F}}) {
    PreprocessConfig config = PreprocessConfig::minimal();
    config.range_crop = true;
    config.min_range_m = range.first;
    config.max_range_m = range.second;
    std::vector<PointXYZI> in;
    for (const float m : {range.first, range.second}) {
      float r = m;
      for (int k = 0; k < 8; ++k) r = std::nextafter(r, 0.0F);
      for (int k = 0; k < 17; ++k, r = std::nextafter(r, 1e9F)) {  // m - 8 ulp .. m + 8 ulp
        in.push_back(PointXYZI{r, 0.0F, -1.0F, 0.0F});
        in.push_back(PointXYZI{0.0F, -r, 1.0F, 0.0F});
        for (int a = 0; a < 20; ++a) {  // the same nominal range in other directions
          const float angle = rng.uniform_float(0.0F, 6.2831853F);
          in.push_back(PointXYZI{r * std::cos(angle), r * std::sin(angle), 0.5F, 0.0F});
        }
      }
    }
    oracle::PreprocessHarness h(config);
    REQUIRE(h.init_status == Status::ok);
    h.run(in);
    std::size_t wrong = 0, kept = 0;
    for (std::size_t i = 0; i < in.size(); ++i) {
      const float root = std::sqrt(in[i].x * in[i].x + in[i].y * in[i].y);
      const bool expected = root > range.first && root < range.second;
      wrong += (h.origin[i] != kRemoved) == expected ? 0U : 1U;
      kept += expected ? 1U : 0U;
    }
    INFO("range " << range.first << " .. " << range.second);
    CHECK(wrong == 0);
    CHECK(kept > 0);
    CHECK(kept < in.size());
  }
}

namespace {

std::uint32_t brute_force_inliers(const std::vector<PointXYZI>& points, const Vec4f& n, float distance) {
  std::uint32_t inliers = 0;
  for (const PointXYZI& p : points) {
    const float d = n.x() * p.x + n.y() * p.y + n.z() * p.z + n.w();
    inliers += std::fabs(d) < distance ? 1U : 0U;
  }
  return inliers;
}

/// A unit normal within tilt of z and an offset putting the plane near the cloud.
Vec4f random_plane(Pcg32& rng, float tilt) {
  Vec3f n(rng.uniform_float(-tilt, tilt), rng.uniform_float(-tilt, tilt), 1.0F);
  n.normalize();
  return Vec4f(n.x(), n.y(), n.z(), rng.uniform_float(0.5F, 2.5F));
}

}  // namespace

TEST_CASE("block-bounded inlier count = point-by-point count, also at the slab boundary", "[cluster][preprocess][ransac]") {
  Pcg32 rng(11);
  std::vector<PointXYZI> cloud;
  // Scan-like rings of ground and objects, plus points exactly at |distance| = 0.2 (to the
  // float bit) of one fixed plane, plus far points up to 1000 m.
  for (int ring = 0; ring < 8; ++ring) {
    for (int k = 0; k < 2000; ++k) {
      const float angle = 6.2831853F * static_cast<float>(k) / 2000.0F;
      const float r = 5.0F + 6.0F * static_cast<float>(ring);
      const float z = k % 5 == 0 ? rng.uniform_float(-1.5F, 1.0F) : -1.73F + rng.uniform_float(-0.05F, 0.05F);
      cloud.push_back(PointXYZI{r * std::cos(angle), r * std::sin(angle), z, 0.1F});
    }
  }
  const Vec4f edge(0.0F, 0.0F, 1.0F, 1.73F);
  for (int k = 0; k < 500; ++k) {
    const float x = rng.uniform_float(-40.0F, 40.0F), y = rng.uniform_float(-40.0F, 40.0F);
    float z = -1.73F + 0.2F;
    if (k % 3 == 1) z = std::nextafter(z, 0.0F);
    if (k % 3 == 2) z = std::nextafter(z, -10.0F);
    cloud.push_back(PointXYZI{x, y, z, 0.0F});
  }
  cloud.push_back(PointXYZI{1000.0F, -1000.0F, -2.0F, 0.0F});
  cloud.push_back(PointXYZI{-999.0F, 998.0F, -1.7F, 0.0F});

  std::vector<unsigned char> buffer(cluster::detail::InlierCounter::required_bytes(cloud.size()) +
                                    Arena::bytes_for<PointXYZI>(cloud.size()) + 64);
  Arena arena(buffer.data(), buffer.size());
  cluster::detail::InlierCounter counter;
  BoundedVector<PointXYZI> points;
  REQUIRE(counter.init(arena, cloud.size()) == Status::ok);
  REQUIRE(points.init(arena, cloud.size()) == Status::ok);
  for (const PointXYZI& p : cloud) points.push_back(p);
  counter.prepare(points);

  std::size_t wrong = 0, wrong_cutoff = 0;
  std::vector<Vec4f> planes{edge};
  for (int k = 0; k < 300; ++k) planes.push_back(random_plane(rng, 0.1F));
  for (const Vec4f& plane : planes) {
    const std::uint32_t exact = brute_force_inliers(cloud, plane, 0.2F);
    wrong += counter.count(plane, 0.2F, 0) == exact ? 0U : 1U;
    if (exact > 0) wrong += counter.count(plane, 0.2F, exact - 1) == exact ? 0U : 1U;
    // Cannot beat to_beat: some value <= to_beat (the caller keeps only a larger count).
    wrong_cutoff += counter.count(plane, 0.2F, exact) <= exact ? 0U : 1U;
    wrong_cutoff += counter.count(plane, 0.2F, exact + 1000) <= exact + 1000 ? 0U : 1U;
  }
  CHECK(wrong == 0);
  CHECK(wrong_cutoff == 0);
  CHECK(brute_force_inliers(cloud, edge, 0.2F) > 0);
}

namespace {

/// The paper chain written out point by point (drops, crop, map voxel grid with its
/// max_voxels cap, z clip, RANSAC with the same hypotheses -- the library's draws and
/// plane_through() -- and a brute-force count, the least-squares refit with branches over the
/// inliers), with its origin map.
struct ReferenceChain {
  std::vector<PointXYZI> out;
  std::vector<std::uint32_t> origin;
  Vec4f plane = Vec4f::Zero();
  bool found = false;
  std::uint32_t refused = 0;  // points whose voxel was beyond max_voxels
  std::uint32_t ground = 0;
};

/// The refit as docs/design/cluster.md (Preprocessing) states it: centred least squares z = alpha x + beta y + gamma
/// over the points with |plane . p| < distance, visiting only those, in order.
void reference_refit(const std::vector<PointXYZI>& points, Vec4f& plane, float distance) {
  const auto inlier = [&](const PointXYZI& p) {
    return std::fabs(plane.x() * p.x + plane.y() * p.y + plane.z() * p.z + plane.w()) < distance;
  };
  const PointXYZI* ref = nullptr;
  Vec3f mean = Vec3f::Zero();
  std::uint32_t count = 0;
  for (const PointXYZI& p : points) {
    if (!inlier(p)) continue;
    if (ref == nullptr) ref = &p;
    mean += Vec3f(p.x - ref->x, p.y - ref->y, p.z - ref->z);
    ++count;
  }
  if (count < 3) return;
  mean /= static_cast<float>(count);
  mean += Vec3f(ref->x, ref->y, ref->z);
  float sxx = 0.0F, sxy = 0.0F, syy = 0.0F, sxz = 0.0F, syz = 0.0F;
  for (const PointXYZI& p : points) {
    if (!inlier(p)) continue;
    const float dx = p.x - mean.x(), dy = p.y - mean.y(), dz = p.z - mean.z();
    sxx += dx * dx;
    sxy += dx * dy;
    syy += dy * dy;
    sxz += dx * dz;
    syz += dy * dz;
  }
  const float det = sxx * syy - sxy * sxy;
  if (!(det > 1e-12F * (sxx * syy + 1e-30F))) return;
  const float alpha = (sxz * syy - syz * sxy) / det;
  const float beta = (syz * sxx - sxz * sxy) / det;
  const float norm = std::sqrt(alpha * alpha + beta * beta + 1.0F);
  const Vec3f n(-alpha / norm, -beta / norm, 1.0F / norm);
  plane = Vec4f(n.x(), n.y(), n.z(), -(n.x() * mean.x() + n.y() * mean.y() + n.z() * mean.z()));
}

ReferenceChain reference_chain(const std::vector<PointXYZI>& in, const PreprocessConfig& c) {
  ReferenceChain r;
  std::vector<PointXYZI> kept;
  std::vector<std::uint32_t> index;  // per input point: index in kept
  for (const PointXYZI& p : in) {
    const bool finite = std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::isfinite(p.intensity);
    const bool zero = p.x == 0.0F && p.y == 0.0F && p.z == 0.0F;
    const float m = c.max_abs_coordinate_m;
    const bool within = std::fabs(p.x) <= m && std::fabs(p.y) <= m && std::fabs(p.z) <= m;
    const float range = std::sqrt(p.x * p.x + p.y * p.y);
    const bool keep = finite && !zero && within && range > c.min_range_m && range < c.max_range_m;
    index.push_back(keep ? static_cast<std::uint32_t>(kept.size()) : kRemoved);
    if (keep) kept.push_back(p);
  }
  const ReferenceVoxels voxels = reference_voxels(kept, c.voxel_leaf_m, c.cloud_capacity(), &r.refused);
  std::vector<std::uint32_t> step(voxels.out.size(), kRemoved);  // voxel -> after z clip
  std::vector<PointXYZI> clipped;
  for (std::size_t v = 0; v < voxels.out.size(); ++v) {
    const PointXYZI& p = voxels.out[v];
    if (p.z >= c.z_min_m && p.z <= c.z_max_m) {
      step[v] = static_cast<std::uint32_t>(clipped.size());
      clipped.push_back(p);
    }
  }
  const auto n = static_cast<std::uint32_t>(clipped.size());
  Pcg32 rng(c.ground_seed);
  std::uint32_t best = 0;
  const float min_normal_z = cluster::detail::deterministic_cos(c.ground_max_tilt_rad);
  for (std::uint32_t it = 0; it < c.ground_iterations && n >= 3; ++it) {
    std::uint32_t drawn[3];
    cluster::detail::draw_three_distinct(rng, n, drawn);
    Vec4f plane;
    if (!cluster::detail::plane_through(clipped[drawn[0]], clipped[drawn[1]], clipped[drawn[2]], plane) ||
        plane.z() < min_normal_z) {
      continue;
    }
    const std::uint32_t inliers = brute_force_inliers(clipped, plane, c.ground_distance_m);
    if (inliers > best) {
      best = inliers;
      r.plane = plane;
    }
  }
  r.found = best > 0;
  if (r.found && c.ground_refine) reference_refit(clipped, r.plane, c.ground_distance_m);
  std::vector<std::uint32_t> final_index(clipped.size(), kRemoved);
  for (std::size_t q = 0; q < clipped.size(); ++q) {
    const PointXYZI& p = clipped[q];
    const float d = r.plane.x() * p.x + r.plane.y() * p.y + r.plane.z() * p.z + r.plane.w();
    if (r.found && std::fabs(d) < c.ground_distance_m) {
      ++r.ground;
      continue;
    }
    final_index[q] = static_cast<std::uint32_t>(r.out.size());
    r.out.push_back(p);
  }
  for (const std::uint32_t j : index) {
    std::uint32_t o = kRemoved;
    const std::uint32_t v = j != kRemoved ? voxels.voxel_of[j] : kRemoved;
    if (v != kRemoved && step[v] != kRemoved) o = final_index[step[v]];
    r.origin.push_back(o);
  }
  return r;
}

void check_chain(const std::vector<PointXYZI>& in, const std::string& name, const PreprocessConfig& config) {
  oracle::PreprocessHarness h(config);
  REQUIRE(h.init_status == Status::ok);
  const Status status = h.run(in);
  const ReferenceChain ref = reference_chain(in, config);
  INFO(name << ", max_voxels " << config.max_voxels << ", refit " << config.ground_refine);
  if (config.max_voxels != 0) CHECK(ref.refused > 0);  // the cap is reached
  CHECK(status == (ref.refused > 0 ? Status::capacity_exceeded : Status::ok));
  CHECK(h.pre.stats().over_capacity_points == ref.refused);
  CHECK(h.pre.stats().ground_points == ref.ground);
  REQUIRE(h.out.size() == ref.out.size());
  CHECK(h.pre.stats().ground_found == ref.found);
  CHECK(std::memcmp(h.pre.stats().ground_plane.data(), ref.plane.data(), sizeof(float) * 4) == 0);
  std::size_t differing = 0;
  for (std::size_t q = 0; q < ref.out.size(); ++q) differing += same_bits(h.out[q], ref.out[q]) ? 0U : 1U;
  CHECK(differing == 0);
  CHECK(h.origin == ref.origin);
}

/// The configurations the chain is compared in: paper without and with the refit, and the
/// paper chain with max_voxels below the cloud's voxel count (the cap reached: what fits is
/// kept and the rest reported).
std::vector<PreprocessConfig> chain_configs(std::uint32_t capped_voxels) {
  PreprocessConfig no_refit = PreprocessConfig::paper();
  no_refit.ground_refine = false;
  PreprocessConfig capped = PreprocessConfig::paper();
  capped.max_voxels = capped_voxels;
  return {no_refit, PreprocessConfig::paper(), capped};
}

void check_chain(const std::vector<PointXYZI>& in, const std::string& name, std::uint32_t capped_voxels) {
  for (const PreprocessConfig& config : chain_configs(capped_voxels)) check_chain(in, name, config);
}

std::string data_dir() {
  const char* env = std::getenv("OTL_DATA_DIR");
  return env != nullptr ? std::string(env) : std::string(OTL_DEFAULT_DATA_DIR);
}

}  // namespace

TEST_CASE("paper chain = point-by-point reference chain, bit for bit (synthetic scene)", "[cluster][preprocess]") {
  Pcg32 rng(23);
  std::vector<PointXYZI> in;
  for (int k = 0; k < 30000; ++k) {  // ground, objects, bad points
    const float x = rng.uniform_float(-60.0F, 60.0F), y = rng.uniform_float(-60.0F, 60.0F);
    const float z = k % 4 == 0 ? rng.uniform_float(-1.6F, 0.5F) : -1.73F + 0.02F * x + rng.uniform_float(-0.05F, 0.05F);
    in.push_back(PointXYZI{x, y, z, rng.uniform_float()});
  }
  in[10] = PointXYZI{std::nanf(""), 1.0F, 1.0F, 0.0F};
  in[20] = PointXYZI{};
  in[30] = PointXYZI{1.0F, 1.0F, 1e30F, 0.0F};
  in[40] = PointXYZI{5.0F, 5.0F, -1.0F, std::numeric_limits<float>::infinity()};
  check_chain(in, "synthetic", 5000);
}

TEST_CASE("paper chain = point-by-point reference chain on the real KITTI frames", "[cluster][preprocess][kitti]") {
  const std::string root = data_dir();
  const std::vector<std::string> frames{"/tracking/training/velodyne/0000/000100.bin",
                                        "/tracking/training/velodyne/0000/000129.bin",
                                        "/object/training/velodyne/000002.bin"};
  if (!std::ifstream(root + frames[0]).good()) {
    WARN("SKIPPED: KITTI sample not found at " << root << " (set OTL_DATA_DIR)");
    return;
  }
  for (const std::string& frame : frames) {
    auto cloud = kitti::read_velodyne(root + frame);
    REQUIRE(cloud.ok());
    check_chain(cloud.take().points, frame, 30000);  // a sweep has 38-55 k voxels of 0.1 m
  }
}
