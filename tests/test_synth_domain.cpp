// `otl synth` domain and long-drive knobs (docs/synth.md "Domain knobs"): object size and
// shape scale, intensity scale, steady traffic (entry window, retire distance), and
// Generator::skip() leaving every later frame as generate() would.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "otl/synth/generator.hpp"
#include "otl/synth/options.hpp"

using namespace otl::synth;

namespace {

SynthConfig small_config() {
  SynthConfig c;
  c.seed = 11;
  c.frames = 40;
  c.sensor.azimuth_step_deg = 0.68;  // a quarter of the columns: quick
  return c;
}

std::string parse(std::vector<std::string> args, CommandOptions* out = nullptr) {
  CommandOptions options;
  args.insert(args.begin(), {"--out", "d"});
  const std::string error = parse_options(args, options);
  if (out != nullptr) *out = options;
  return error;
}

bool same_points(const Sweep& a, const Sweep& b) {
  return a.points.size() == b.points.size() &&
         std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(a.points[0])) == 0;
}

}  // namespace

TEST_CASE("domain options: parsed, validated, documented", "[synth][domain]") {
  CommandOptions o;
  REQUIRE(parse({"--object-scale", "1.25", "--object-height-scale", "0.8", "--intensity-scale", "0.6",
                 "--van-fraction", "0.5", "--late-entry", "1", "--entry-window", "1", "--retire-distance", "150",
                 "--agents", "cars=20000"},
                &o) == "");
  CHECK(o.config.scene.object_scale == 1.25);
  CHECK(o.config.scene.object_height_scale == 0.8);
  CHECK(o.config.sensor.intensity_scale == 0.6);
  CHECK(o.config.scene.van_fraction == 0.5);
  CHECK(o.config.scene.late_entry_fraction == 1.0);
  CHECK(o.config.scene.entry_window_fraction == 1.0);
  CHECK(o.config.scene.retire_distance_m == 150.0);
  CHECK(o.config.scene.cars == 20000);
  CHECK(parse({"--object-scale", "3"}).find("scene.object_scale") != std::string::npos);
  CHECK(parse({"--object-height-scale", "0.1"}).find("scene.object_height_scale") != std::string::npos);
  CHECK(parse({"--intensity-scale", "0"}).find("sensor.intensity_scale") != std::string::npos);
  CHECK(parse({"--entry-window", "0"}).find("scene.entry_window_fraction") != std::string::npos);
  CHECK(parse({"--retire-distance", "-1"}).find("scene.retire_distance_m") != std::string::npos);
  CHECK(parse({"--late-entry", "x"}).find("not a number") != std::string::npos);
  const std::string help = usage();
  for (const char* option : {"--object-scale", "--object-height-scale", "--intensity-scale", "--van-fraction",
                             "--late-entry", "--entry-window", "--retire-distance", "--agents"}) {
    INFO(option);
    CHECK(help.find(option) != std::string::npos);
    bool takes_value = false;
    CHECK(is_drive_option(option, takes_value));
    CHECK(takes_value);
  }
  bool takes_value = true;
  CHECK(is_drive_option("--no-plaza", takes_value));
  CHECK_FALSE(takes_value);
  CHECK_FALSE(is_drive_option("--out", takes_value));
  CHECK_FALSE(is_drive_option("--seed", takes_value));
}

TEST_CASE("object scale: every agent's size times the factors, the same agents otherwise", "[synth][domain]") {
  SynthConfig base = small_config();
  SynthConfig scaled = base;
  scaled.scene.object_scale = 1.25;
  scaled.scene.object_height_scale = 0.8;
  const Generator a(base), b(scaled);
  const std::vector<Agent>& one = a.traffic().agents();
  const std::vector<Agent>& two = b.traffic().agents();
  REQUIRE(one.size() == two.size());
  REQUIRE_FALSE(one.empty());
  for (std::size_t i = 0; i < one.size(); ++i) {
    CHECK(two[i].cls == one[i].cls);
    CHECK(two[i].length == Approx(one[i].length * 1.25).epsilon(1e-12));
    CHECK(two[i].width == Approx(one[i].width * 1.25).epsilon(1e-12));
    CHECK(two[i].height == Approx(one[i].height * 1.25 * 0.8).epsilon(1e-12));
  }
}

TEST_CASE("intensity scale: the same returns, reflectance times the gain before quantisation", "[synth][domain]") {
  SynthConfig base = small_config();
  SynthConfig dim = base;
  dim.sensor.intensity_scale = 0.5;
  Generator a(base), b(dim);
  FrameOutput fa, fb;
  a.generate(fa);
  b.generate(fb);
  REQUIRE(fa.sweep.points.size() == fb.sweep.points.size());
  REQUIRE(fa.sweep.points.size() > 1000);
  double sum_a = 0.0, sum_b = 0.0;
  for (std::size_t i = 0; i < fa.sweep.points.size(); ++i) {
    const otl::PointXYZI& p = fa.sweep.points[i];
    const otl::PointXYZI& q = fb.sweep.points[i];
    REQUIRE(p.x == q.x);
    REQUIRE(p.y == q.y);
    REQUIRE(p.z == q.z);
    // Both are quantised to 0.01 from r and 0.5 r (clamped at 0 and 0.99): within a step.
    const double one = static_cast<double>(p.intensity);
    const double half = static_cast<double>(q.intensity);
    if (one < 0.99) REQUIRE(std::fabs(half - 0.5 * one) <= 0.0101);
    sum_a += one;
    sum_b += half;
  }
  CHECK(sum_b < 0.6 * sum_a);
}

TEST_CASE("steady traffic: late entries over the whole drive, nobody simulated beyond the retire distance",
          "[synth][domain]") {
  SynthConfig c = small_config();
  c.frames = 300;
  c.scene.cars = 12;
  c.scene.pedestrians = 8;
  c.scene.cyclists = 4;
  c.scene.parked_cars = 6;
  c.scene.late_entry_fraction = 1.0;
  c.scene.entry_window_fraction = 1.0;
  c.scene.retire_distance_m = 60.0;
  c.scene.plaza = false;
  Generator g(c);
  int latest_birth = 0;
  for (const Agent& a : g.traffic().agents()) {
    if (a.motion != Motion::parked) {
      CHECK(a.birth_frame >= 1);
      latest_birth = std::max(latest_birth, a.birth_frame);
    }
  }
  CHECK(latest_birth > 7 * c.frames / 10);  // beyond the default window
  int active_late = 0;
  FrameOutput out;
  for (int f = 0; f < c.frames; ++f) {
    g.skip(out);
    for (const Agent& a : g.traffic().agents()) {
      if (!a.active) continue;
      REQUIRE(std::fabs(a.x - g.traffic().ego().x) <= 60.0 + 2.0);  // one frame's move at most
      if (f >= 250) ++active_late;
    }
  }
  CHECK(active_late > 0);
}

TEST_CASE("skip: the frames after it are those generate() would give", "[synth][domain]") {
  const SynthConfig c = small_config();
  Generator all(c), skipping(c);
  FrameOutput a, b;
  for (int f = 0; f < 12; ++f) all.generate(a);
  for (int f = 0; f < 11; ++f) {
    skipping.skip(b);
    CHECK(b.sweep.points.empty());
    CHECK(b.objects.empty());
  }
  skipping.generate(b);
  REQUIRE(b.frame == 11);
  CHECK(same_points(a.sweep, b.sweep));
  CHECK(a.objects.size() == b.objects.size());
  CHECK(a.detections.size() == b.detections.size());
  CHECK(a.pose.x == b.pose.x);
  CHECK(a.ego_speed_mps == b.ego_speed_mps);
}
