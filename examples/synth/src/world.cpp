#include "otl/synth/world.hpp"

#include <algorithm>
#include <cmath>

namespace otl::synth {
namespace {

double clamp01(double v) noexcept { return v < 0.0 ? 0.0 : (v > 1.0 ? 1.0 : v); }

/// Deterministic hash of a lattice cell to [-1, 1] (splitmix64 finaliser).
double lattice_value(std::int64_t ix, std::int64_t iy, std::uint64_t seed) noexcept {
  std::uint64_t h = seed ^ (static_cast<std::uint64_t>(ix) * 0x9E3779B97F4A7C15ULL) ^
                    (static_cast<std::uint64_t>(iy) * 0xC2B2AE3D27D4EB4FULL);
  h ^= h >> 30;
  h *= 0xBF58476D1CE4E5B9ULL;
  h ^= h >> 27;
  h *= 0x94D049BB133111EBULL;
  h ^= h >> 31;
  return static_cast<double>(h >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

double smoothstep(double f) noexcept { return f * f * (3.0 - 2.0 * f); }

/// Slab test of one local axis; false when the ray misses the slab.
bool clip_slab(double origin, double direction, double lo, double hi, int axis, double& t_near, double& t_far,
               int& near_axis) noexcept {
  if (std::fabs(direction) < 1e-12) return origin >= lo && origin <= hi;
  double t1 = (lo - origin) / direction;
  double t2 = (hi - origin) / direction;
  if (t1 > t2) std::swap(t1, t2);
  if (t1 > t_near) {
    t_near = t1;
    near_axis = axis;
  }
  if (t2 < t_far) t_far = t2;
  return t_near <= t_far;
}

bool intersect_box(const Primitive& p, const Ray& ray, double t_min, double t_max, double& t,
                   double& cos_incidence) noexcept {
  const double rx = ray.ox - p.cx;
  const double ry = ray.oy - p.cy;
  const double lx = p.cos_yaw * rx + p.sin_yaw * ry;
  const double ly = -p.sin_yaw * rx + p.cos_yaw * ry;
  const double ldx = p.cos_yaw * ray.dx + p.sin_yaw * ray.dy;
  const double ldy = -p.sin_yaw * ray.dx + p.cos_yaw * ray.dy;
  double t_near = -1e300;
  double t_far = 1e300;
  int axis = -1;
  if (!clip_slab(lx, ldx, -p.half_length, p.half_length, 0, t_near, t_far, axis)) return false;
  if (!clip_slab(ly, ldy, -p.half_width, p.half_width, 1, t_near, t_far, axis)) return false;
  if (!clip_slab(ray.oz, ray.dz, p.z0, p.z1, 2, t_near, t_far, axis)) return false;
  if (axis < 0 || t_near <= t_min || t_near >= t_max) return false;
  t = t_near;
  cos_incidence = std::fabs(axis == 0 ? ldx : (axis == 1 ? ldy : ray.dz));
  return true;
}

bool intersect_cylinder(const Primitive& p, const Ray& ray, double t_min, double t_max, double& t,
                        double& cos_incidence) noexcept {
  const double lx = ray.ox - p.cx;
  const double ly = ray.oy - p.cy;
  const double r2 = p.radius * p.radius;
  bool found = false;
  double best = t_max;
  const double a = ray.dx * ray.dx + ray.dy * ray.dy;
  if (a > 1e-12) {
    const double half_b = lx * ray.dx + ly * ray.dy;
    const double c = lx * lx + ly * ly - r2;
    const double disc = half_b * half_b - a * c;
    if (disc >= 0.0 && c > 0.0) {
      const double ts = (-half_b - std::sqrt(disc)) / a;
      const double z = ray.oz + ts * ray.dz;
      if (ts > t_min && ts < best && z >= p.z0 && z <= p.z1) {
        best = ts;
        found = true;
        const double nx = lx + ts * ray.dx;
        const double ny = ly + ts * ray.dy;
        cos_incidence = std::fabs(nx * ray.dx + ny * ray.dy) / p.radius;
      }
    }
  }
  // Caps: the top seen from above, the bottom from below (tree crowns).
  const double cap_z = ray.dz < 0.0 ? p.z1 : p.z0;
  const bool outside = ray.dz < 0.0 ? ray.oz > p.z1 : ray.oz < p.z0;
  if (std::fabs(ray.dz) > 1e-12 && outside) {
    const double tc = (cap_z - ray.oz) / ray.dz;
    const double cx = lx + tc * ray.dx;
    const double cy = ly + tc * ray.dy;
    if (tc > t_min && tc < best && cx * cx + cy * cy <= r2) {
      best = tc;
      found = true;
      cos_incidence = std::fabs(ray.dz);
    }
  }
  if (found) t = best;
  return found;
}

}  // namespace

MaterialSample sample_material(Material material, Pcg32& rng) noexcept {
  // Base reflectance ranges (KITTI reflectance is in [0, 1]): retro-reflective plates and
  // reflectors are bright, dark clothing and glass dark; glass and foliage lose returns.
  struct Range {
    double lo, hi, dropout;
  };
  static constexpr Range kRanges[] = {
      {0.12, 0.22, 0.0},  // asphalt
      {0.25, 0.35, 0.0},  // concrete
      {0.50, 0.65, 0.0},  // lane_paint
      {0.30, 0.40, 0.0},  // curb
      {0.15, 0.50, 0.0},  // wall
      {0.30, 0.50, 0.0},  // pole
      {0.08, 0.30, 0.15},  // vegetation
      {0.15, 0.55, 0.0},  // car_paint
      {0.02, 0.08, 0.35},  // glass
      {0.85, 0.99, 0.0},  // plate
      {0.90, 0.99, 0.0},  // reflector
      {0.04, 0.20, 0.02},  // clothing
      {0.25, 0.40, 0.0},  // skin
      {0.35, 0.60, 0.0},  // metal
  };
  const Range& range = kRanges[static_cast<int>(material)];
  MaterialSample out;
  out.reflectance = range.lo + (range.hi - range.lo) * rng.uniform_double();
  out.dropout = range.dropout;
  return out;
}

Primitive Primitive::box(double cx, double cy, double z0, double z1, double length, double width, double cos_yaw,
                         double sin_yaw, MaterialSample material, int owner) noexcept {
  Primitive p;
  p.kind = Kind::box;
  p.cx = cx;
  p.cy = cy;
  p.z0 = z0;
  p.z1 = z1;
  p.half_length = 0.5 * length;
  p.half_width = 0.5 * width;
  p.cos_yaw = cos_yaw;
  p.sin_yaw = sin_yaw;
  p.reflectance = material.reflectance;
  p.dropout = material.dropout;
  p.owner = owner;
  return p;
}

Primitive Primitive::cylinder(double cx, double cy, double z0, double z1, double radius, MaterialSample material,
                              int owner) noexcept {
  Primitive p;
  p.kind = Kind::cylinder;
  p.cx = cx;
  p.cy = cy;
  p.z0 = z0;
  p.z1 = z1;
  p.radius = radius;
  p.reflectance = material.reflectance;
  p.dropout = material.dropout;
  p.owner = owner;
  return p;
}

double Primitive::footprint_radius() const noexcept {
  if (kind == Kind::cylinder) return radius;
  return std::sqrt(half_length * half_length + half_width * half_width);
}

bool intersect(const Primitive& primitive, const Ray& ray, double t_min, double t_max, double& t,
               double& cos_incidence) noexcept {
  return primitive.kind == Primitive::Kind::box ? intersect_box(primitive, ray, t_min, t_max, t, cos_incidence)
                                                : intersect_cylinder(primitive, ray, t_min, t_max, t, cos_incidence);
}

double Ground::height(double x, double y) const noexcept {
  double bumps = 0.0;
  if (bump_amplitude_m > 0.0) {
    const double gx = x / bump_cell_m;
    const double gy = y / bump_cell_m;
    const double fx = std::floor(gx);
    const double fy = std::floor(gy);
    const auto ix = static_cast<std::int64_t>(fx);
    const auto iy = static_cast<std::int64_t>(fy);
    const double sx = smoothstep(gx - fx);
    const double sy = smoothstep(gy - fy);
    const double v00 = lattice_value(ix, iy, bump_seed);
    const double v10 = lattice_value(ix + 1, iy, bump_seed);
    const double v01 = lattice_value(ix, iy + 1, bump_seed);
    const double v11 = lattice_value(ix + 1, iy + 1, bump_seed);
    const double v0 = v00 + (v10 - v00) * sx;
    const double v1 = v01 + (v11 - v01) * sx;
    bumps = bump_amplitude_m * (v0 + (v1 - v0) * sy);
  }
  return slope * x + bumps;
}

double Ground::reflectance(double x, double y) const noexcept {
  const double ay = std::fabs(y);
  if (ay > road_half_width_m) return 0.30;                                  // pavement
  const bool dash_on = x - 6.0 * std::floor(x / 6.0) < 3.0;                 // 3 m dashes every 6 m
  if (ay < 0.075 && dash_on) return 0.58;                                   // centre line
  if (std::fabs(ay - (road_half_width_m - 0.3)) < 0.075) return 0.55;        // edge lines
  return 0.17 + 0.03 * clamp01(0.5 + 0.5 * lattice_value(static_cast<std::int64_t>(std::floor(x)),
                                                            static_cast<std::int64_t>(std::floor(y)), bump_seed + 7));
}

StreetLayout StreetLayout::from(const SceneConfig& scene) noexcept {
  StreetLayout layout;
  const double curb = scene.road_half_width_m;
  const double walk = scene.sidewalk_width_m;
  layout.car_lane_y = 0.29 * curb;
  layout.bike_lane_y = 0.6 * curb;
  layout.parking_y = curb - 1.0;
  layout.curb_y = curb;
  layout.pole_y = curb + 0.5;
  layout.walk_lanes_y[0] = curb + 0.3 * walk;
  layout.walk_lanes_y[1] = curb + 0.65 * walk;
  layout.bush_y = curb + walk - 0.35;
  layout.wall_y = curb + walk + 0.3;
  layout.plaza_y0 = layout.wall_y + 0.7;
  layout.plaza_y1 = layout.plaza_y0 + 30.0;
  return layout;
}

void StaticWorld::select_near(double x_centre, double reach, std::vector<Primitive>& out) const {
  // Sorted by cx; the widest footprint bounds how far left of the window a primitive can start.
  constexpr double kWidestHalfExtent = 20.0;
  const auto first = std::lower_bound(primitives.begin(), primitives.end(), x_centre - reach - kWidestHalfExtent,
                                      [](const Primitive& p, double x) { return p.cx < x; });
  for (auto it = first; it != primitives.end() && it->cx <= x_centre + reach + kWidestHalfExtent; ++it) {
    if (std::fabs(it->cx - x_centre) - it->footprint_radius() <= reach) out.push_back(*it);
  }
}

namespace {

bool near_any(double x, const std::vector<double>& xs, double clearance) {
  for (double v : xs) {
    if (std::fabs(v - x) < clearance) return true;
  }
  return false;
}

bool in_plaza(const SceneConfig& scene, double x0, double x1) {
  return scene.plaza && x1 > scene.plaza_start_m && x0 < scene.plaza_start_m + scene.plaza_length_m;
}

void add_curbs(const SceneConfig& scene, const StreetLayout& layout, double x_min, double x_max, Pcg32& rng,
               std::vector<Primitive>& out) {
  constexpr double kSegment = 4.0;  // short: each segment is flat while the ground slopes
  for (int side = -1; side <= 1; side += 2) {
    const MaterialSample material = sample_material(Material::curb, rng);
    for (double x = x_min; x < x_max; x += kSegment) {
      out.push_back(Primitive::box(x + 0.5 * kSegment, side * (layout.curb_y + 0.075), -1.0, scene.curb_height_m,
                                   kSegment, 0.15, 1.0, 0.0, material, kStaticOwner));
    }
  }
}

void add_facades(const SceneConfig& scene, const StreetLayout& layout, double x_min, double x_max, Pcg32& rng,
                 std::vector<Primitive>& out) {
  for (int side = -1; side <= 1; side += 2) {
    double x = x_min;
    while (x < x_max) {
      const double length = 8.0 + 22.0 * rng.uniform_double();
      const double setback = 1.5 * rng.uniform_double();
      const double height = 3.0 + 9.0 * rng.uniform_double();
      const MaterialSample material = sample_material(Material::wall, rng);
      const bool gap = rng.uniform_double() < scene.wall_gap_probability;
      const bool plaza_opening = side > 0 && in_plaza(scene, x, x + length);
      if (!gap && !plaza_opening) {
        // Split long facades so that no primitive is wider than the caster's bin slack.
        for (double s = 0.0; s < length; s += 10.0) {
          const double piece = std::min(10.0, length - s);
          out.push_back(Primitive::box(x + s + 0.5 * piece, side * (layout.wall_y + setback + 0.3), -1.0, height,
                                       piece, 0.6, 1.0, 0.0, material, kStaticOwner));
        }
      }
      x += length + (gap ? 2.0 + 4.0 * rng.uniform_double() : 0.0);
    }
  }
}

void add_poles_and_trees(const SceneConfig& scene, const StreetLayout& layout, double x_min, double x_max,
                         const std::vector<double>& keep_clear, Pcg32& rng, std::vector<Primitive>& out) {
  for (int side = -1; side <= 1; side += 2) {
    for (double x = x_min + scene.pole_spacing_m * rng.uniform_double(); x < x_max;
         x += scene.pole_spacing_m * (0.7 + 0.6 * rng.uniform_double())) {
      if (near_any(x, keep_clear, 2.5)) continue;
      const double y = side * layout.pole_y;
      // One random draw per statement: the order of evaluation of function arguments is
      // unspecified (GCC differs between x86-64 and aarch64), and the bytes must not.
      const double height = 4.0 + 4.0 * rng.uniform_double();
      const double radius = 0.08 + 0.04 * rng.uniform_double();
      const MaterialSample metal = sample_material(Material::pole, rng);
      out.push_back(Primitive::cylinder(x, y, -1.0, height, radius, metal, kStaticOwner));
      if (rng.uniform_double() < 0.4) {  // a traffic sign: retro-reflective
        out.push_back(Primitive::box(x, y, 2.2, 2.8, 0.6, 0.04, 1.0, 0.0, sample_material(Material::plate, rng),
                                     kStaticOwner));
      }
    }
    for (double x = x_min + scene.tree_spacing_m * rng.uniform_double(); x < x_max;
         x += scene.tree_spacing_m * (0.6 + 0.8 * rng.uniform_double())) {
      if (near_any(x, keep_clear, 3.0)) continue;
      const double y = side * layout.pole_y;
      const double trunk_top = 2.6 + 0.6 * rng.uniform_double();
      const double trunk_radius = 0.12 + 0.08 * rng.uniform_double();
      const MaterialSample bark = sample_material(Material::vegetation, rng);
      const double crown_top = trunk_top + 2.0 + 2.5 * rng.uniform_double();
      const double crown_radius = 1.0 + 0.8 * rng.uniform_double();
      const MaterialSample leaves = sample_material(Material::vegetation, rng);
      out.push_back(Primitive::cylinder(x, y, -1.0, trunk_top, trunk_radius, bark, kStaticOwner));
      out.push_back(Primitive::cylinder(x, y, trunk_top, crown_top, crown_radius, leaves, kStaticOwner));
    }
  }
}

void add_bushes(const SceneConfig& scene, const StreetLayout& layout, double x_min, double x_max, Pcg32& rng,
                std::vector<Primitive>& out) {
  for (int side = -1; side <= 1; side += 2) {
    for (double x = x_min; x < x_max; x += 3.0 + 9.0 * rng.uniform_double()) {
      const double length = 1.0 + 3.0 * rng.uniform_double();
      if (side > 0 && in_plaza(scene, x - length, x + length)) continue;
      const double height = 0.4 + 0.9 * rng.uniform_double();
      const MaterialSample leaves = sample_material(Material::vegetation, rng);
      out.push_back(Primitive::box(x, side * layout.bush_y, -1.0, height, length, 0.7, 1.0, 0.0, leaves,
                                   kStaticOwner));
    }
  }
}

}  // namespace

StaticWorld build_static_world(const SceneConfig& scene, const Ground& ground, double x_min, double x_max,
                               const std::vector<double>& keep_clear, Pcg32& rng) {
  StaticWorld world;
  world.x_min = x_min;
  world.x_max = x_max;
  const StreetLayout layout = StreetLayout::from(scene);
  add_curbs(scene, layout, x_min, x_max, rng, world.primitives);
  add_facades(scene, layout, x_min, x_max, rng, world.primitives);
  add_poles_and_trees(scene, layout, x_min, x_max, keep_clear, rng, world.primitives);
  add_bushes(scene, layout, x_min, x_max, rng, world.primitives);
  // Built with heights above the local ground; the ground slopes and has bumps.
  for (Primitive& p : world.primitives) {
    const double g = ground.height(p.cx, p.cy);
    p.z0 += g;
    p.z1 += g;
  }
  std::stable_sort(world.primitives.begin(), world.primitives.end(),
                   [](const Primitive& a, const Primitive& b) { return a.cx < b.cx; });
  return world;
}

}  // namespace otl::synth
