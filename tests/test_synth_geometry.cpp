// Ray intersections (analytic cases), the ground, and the LiDAR's azimuth bins (oracle:
// the same sweep with every ray testing every primitive).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include "otl/synth/det_trig.hpp"
#include "otl/synth/generator.hpp"
#include "otl/synth/lidar.hpp"

using namespace otl::synth;

namespace {

const MaterialSample kGrey{0.5, 0.0};

Ray ray_towards(double dx, double dy, double dz) {
  const double n = std::sqrt(dx * dx + dy * dy + dz * dz);
  Ray r;
  r.dx = dx / n;
  r.dy = dy / n;
  r.dz = dz / n;
  return r;
}

}  // namespace

TEST_CASE("ray hits an axis-aligned box on its near face", "[synth][geometry]") {
  const Primitive box = Primitive::box(10.0, 0.0, -1.0, 1.0, 2.0, 4.0, 1.0, 0.0, kGrey, 3);
  double t = 0.0, c = 0.0;
  REQUIRE(intersect(box, ray_towards(1, 0, 0), 0.0, 100.0, t, c));
  CHECK(t == Approx(9.0));
  CHECK(c == Approx(1.0));
  // Oblique: through (9, 1, 0) from the origin.
  REQUIRE(intersect(box, ray_towards(9, 1, 0), 0.0, 100.0, t, c));
  CHECK(t == Approx(std::sqrt(82.0)));
  CHECK(c == Approx(9.0 / std::sqrt(82.0)));
  CHECK_FALSE(intersect(box, ray_towards(1, 0, 0), 0.0, 8.5, t, c));  // beyond t_max
  CHECK_FALSE(intersect(box, ray_towards(-1, 0, 0), 0.0, 100.0, t, c));
  CHECK_FALSE(intersect(box, ray_towards(10, 0, 1.2), 0.0, 100.0, t, c));  // over the top
}

TEST_CASE("ray hits a rotated box at the analytic distance", "[synth][geometry]") {
  // A 2 x 2 box rotated 45 deg at x = 10: its near corner sits at x = 10 - sqrt(2).
  const double c45 = det_cos(kPi / 4), s45 = det_sin(kPi / 4);
  const Primitive box = Primitive::box(10.0, 0.0, -1.0, 1.0, 2.0, 2.0, c45, s45, kGrey, 0);
  double t = 0.0, c = 0.0;
  REQUIRE(intersect(box, ray_towards(1, 0, 0), 0.0, 100.0, t, c));
  CHECK(t == Approx(10.0 - std::sqrt(2.0)));
  CHECK(c == Approx(std::sqrt(0.5)));
}

TEST_CASE("ray hits a vertical cylinder on its side and its cap", "[synth][geometry]") {
  const Primitive cyl = Primitive::cylinder(5.0, 0.0, -3.0, -1.0, 0.5, kGrey, 1);
  double t = 0.0, c = 0.0;
  REQUIRE(intersect(cyl, ray_towards(1, 0, -0.4), 0.0, 100.0, t, c));  // side at x = 4.5, z = -1.8
  CHECK(t * ray_towards(1, 0, -0.4).dx == Approx(4.5));
  // Steeply down onto the top cap z = -1: through (5, 0, -1).
  const Ray down = ray_towards(5, 0, -1);
  REQUIRE(intersect(cyl, down, 0.0, 100.0, t, c));
  CHECK(t == Approx(std::sqrt(26.0)));
  CHECK(c == Approx(1.0 / std::sqrt(26.0)));
  CHECK_FALSE(intersect(cyl, ray_towards(1, 0, 0), 0.0, 100.0, t, c));   // passes over it
  CHECK_FALSE(intersect(cyl, ray_towards(1, 0.2, -0.4), 0.0, 100.0, t, c));  // misses sideways
}

TEST_CASE("flat ground returns at h / sin(elevation)", "[synth][geometry]") {
  SensorConfig sensor;
  sensor.range_noise_m = 0.0;
  sensor.dropout_probability = 0.0;
  sensor.azimuth_step_deg = 10.0;
  LidarModel lidar(sensor);
  Ground flat;  // no slope, no bumps
  SensorPose pose;
  pose.z = sensor.mount_height_m;
  Sweep sweep;
  otl::Pcg32 rng(1);
  lidar.cast({}, flat, pose, rng, sweep);
  REQUIRE(!sweep.points.empty());
  for (std::size_t i = 0; i < sweep.points.size(); ++i) {
    CHECK(sweep.owners[i] == kGroundOwner);
    CHECK(sweep.points[i].z == Approx(-sensor.mount_height_m).margin(1e-5));
  }
  // Beams at -24.8 deg reach the ground at 1.73 / tan(24.8 deg) m.
  const double nearest = sensor.mount_height_m / std::tan(deg_to_rad(24.8));
  double min_xy = 1e9;
  for (const auto& p : sweep.points) min_xy = std::min(min_xy, std::hypot(double{p.x}, double{p.y}));
  CHECK(min_xy == Approx(nearest).epsilon(1e-4));
}

TEST_CASE("azimuth bins give exactly the brute-force sweep", "[synth][geometry]") {
  SynthConfig config;
  config.frames = 3;
  config.scene.cars = 20;
  config.scene.pedestrians = 12;
  config.sensor.azimuth_step_deg = 0.5;  // the oracle is slow: fewer columns
  Generator generator(config);
  FrameOutput frame;
  generator.generate(frame);
  generator.generate(frame);
  // Rebuild the frame's primitives in the sensor frame.
  std::vector<Primitive> world;
  generator.world().select_near(generator.traffic().ego().x, config.sensor.max_range_m + 10.0, world);
  for (std::size_t i = 0; i < generator.traffic().agents().size(); ++i) {
    if (generator.traffic().agents()[i].active) generator.traffic().append_parts(i, world);
  }
  std::vector<Primitive> sensor;
  for (const Primitive& p : world) sensor.push_back(to_sensor_frame(p, frame.pose));
  LidarModel fast(config.sensor);
  LidarModel brute(config.sensor);
  brute.set_acceleration(false);
  Sweep a, b;
  otl::Pcg32 rng_a(5, 6), rng_b(5, 6);
  fast.cast(sensor, generator.ground(), frame.pose, rng_a, a);
  brute.cast(sensor, generator.ground(), frame.pose, rng_b, b);
  REQUIRE(a.points.size() == b.points.size());
  CHECK(std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(otl::PointXYZI)) == 0);
  CHECK(a.owners == b.owners);
  // And the generator's own sweep of that frame is the same cast.
  otl::Pcg32 rng_c(config.seed, 4096 + 2 * 1);
  Sweep c;
  fast.cast(sensor, generator.ground(), frame.pose, rng_c, c);
  CHECK(c.owners == frame.sweep.owners);
}

TEST_CASE("ground height: slope plus bounded bumps", "[synth][geometry]") {
  Ground g;
  g.slope = 0.02;
  g.bump_amplitude_m = 0.05;
  g.bump_seed = 99;
  double lo = 1e9, hi = -1e9;
  for (int i = 0; i < 2000; ++i) {
    const double x = i * 0.37 - 300.0;
    const double y = (i % 37) * 0.9 - 15.0;
    const double bump = g.height(x, y) - g.slope * x;
    lo = std::min(lo, bump);
    hi = std::max(hi, bump);
  }
  CHECK(lo >= -0.05);
  CHECK(hi <= 0.05);
  CHECK(hi - lo > 0.03);  // the bumps are there
  // Continuous across a lattice line.
  CHECK(g.height(4.0 - 1e-9, 1.0) == Approx(g.height(4.0 + 1e-9, 1.0)).margin(1e-9));
}
