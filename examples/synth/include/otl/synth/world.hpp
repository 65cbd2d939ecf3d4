#pragma once
// Scene geometry: boxes (yaw about +z only) and vertical cylinders, the ground height
// field, exact ray intersections, and the static street (curbs, walls, poles, trees,
// bushes).  World frame: x along the road (east), y left (north), z up; metres.

#include <cstdint>
#include <vector>

#include "otl/core/random.hpp"
#include "otl/synth/config.hpp"

namespace otl::synth {

/// What a primitive is made of: picks its reflectance and its extra dropout.
enum class Material : std::uint8_t {
  asphalt, concrete, lane_paint, curb, wall, pole, vegetation, car_paint, glass, plate,
  reflector, clothing, skin, metal,
};

struct MaterialSample {
  double reflectance = 0.0;  ///< base reflectance in [0, 1] at normal incidence
  double dropout = 0.0;      ///< extra probability that a return is lost
};
/// Reflectance and dropout of one object of this material (varies between objects).
MaterialSample sample_material(Material material, Pcg32& rng) noexcept;

/// Owner tag of static primitives and of the ground (agents own their index >= 0).
constexpr int kStaticOwner = -1;
constexpr int kGroundOwner = -2;

struct Primitive {
  enum class Kind : std::uint8_t { box, cylinder };
  Kind kind = Kind::box;
  double cx = 0.0, cy = 0.0;  ///< centre of the footprint
  double z0 = 0.0, z1 = 0.0;  ///< bottom and top
  double half_length = 0.0;   ///< box: half size along the yaw direction
  double half_width = 0.0;    ///< box: half size across it
  double cos_yaw = 1.0, sin_yaw = 0.0;
  double radius = 0.0;  ///< cylinder
  double reflectance = 0.0;
  double dropout = 0.0;
  int owner = kStaticOwner;

  static Primitive box(double cx, double cy, double z0, double z1, double length, double width, double cos_yaw,
                       double sin_yaw, MaterialSample material, int owner) noexcept;
  static Primitive cylinder(double cx, double cy, double z0, double z1, double radius, MaterialSample material,
                            int owner) noexcept;
  /// Radius of the footprint's bounding circle.
  double footprint_radius() const noexcept;
};

struct Ray {
  double ox = 0.0, oy = 0.0, oz = 0.0;
  double dx = 0.0, dy = 0.0, dz = 1.0;  ///< unit length
};

/// Nearest intersection with t in (t_min, t_max): writes t and |cos| of the incidence angle.
bool intersect(const Primitive& primitive, const Ray& ray, double t_min, double t_max, double& t,
               double& cos_incidence) noexcept;

/// Ground z = slope * x + bumps(x, y) with value-noise bumps; reflectance by zone.
struct Ground {
  double slope = 0.0;
  double bump_amplitude_m = 0.0;
  double bump_cell_m = 4.0;
  std::uint64_t bump_seed = 0;
  double road_half_width_m = 6.0;

  double height(double x, double y) const noexcept;
  /// Base reflectance of the surface at (x, y): asphalt, lane paint or pavement.
  double reflectance(double x, double y) const noexcept;
};

/// The street without its traffic; primitives sorted by cx, all owned by kStaticOwner.
struct StaticWorld {
  std::vector<Primitive> primitives;
  double x_min = 0.0, x_max = 0.0;

  /// Primitives whose footprint comes within `reach` (m) of x = x_centre.
  void select_near(double x_centre, double reach, std::vector<Primitive>& out) const;
};

/// Lateral layout of the street (|y| of each zone), derived from SceneConfig.
struct StreetLayout {
  double car_lane_y = 1.75;
  double bike_lane_y = 3.6;
  double parking_y = 5.0;
  double curb_y = 6.0;
  double pole_y = 6.5;
  double walk_lanes_y[2] = {7.1, 8.3};
  double bush_y = 9.2;
  double wall_y = 9.8;
  double plaza_y0 = 10.5, plaza_y1 = 40.0;  ///< left side only
  static StreetLayout from(const SceneConfig& scene) noexcept;
};

/// Builds curbs, facades (with gaps and the plaza opening), poles, trees and bushes over
/// [x_min, x_max], standing on `ground`.  `keep_clear` (x positions, e.g. pedestrian
/// crossings) get no poles/trees.
StaticWorld build_static_world(const SceneConfig& scene, const Ground& ground, double x_min, double x_max,
                               const std::vector<double>& keep_clear, Pcg32& rng);

}  // namespace otl::synth
