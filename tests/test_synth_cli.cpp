// `otl synth` options: every error is reported with a clear message and exit status 2.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "command.hpp"
#include "otl/synth/options.hpp"

using namespace otl::synth;

namespace {

std::string parse(std::vector<std::string> args, CommandOptions* out = nullptr) {
  CommandOptions options;
  const std::string error = parse_options(args, options);
  if (out != nullptr) *out = options;
  return error;
}

int run(const std::vector<std::string>& args) { return otl::cli::run_synth(args); }

}  // namespace

TEST_CASE("options: good command lines", "[synth][cli]") {
  CommandOptions o;
  REQUIRE(parse({"--out", "/tmp/x", "--sequence", "0012", "--frames", "50", "--seed", "18446744073709551615",
                 "--agents", "cars=3,pedestrians=0,cyclists=7,parked=1", "--detector=perfect", "--ego-speed", "0",
                 "--no-gait", "--quiet"},
                &o) == "");
  CHECK(o.out_dir == "/tmp/x");
  CHECK(o.config.sequence == "0012");
  CHECK(o.config.frames == 50);
  CHECK(o.config.seed == 18446744073709551615ULL);
  CHECK(o.config.scene.cars == 3);
  CHECK(o.config.scene.pedestrians == 0);
  CHECK(o.config.scene.cyclists == 7);
  CHECK(o.config.scene.parked_cars == 1);
  CHECK(o.config.detector.mode == DetectorConfig::Mode::perfect);
  CHECK(o.config.scene.ego_speed_mps == 0.0);
  CHECK_FALSE(o.config.scene.pedestrian_gait);
  CHECK(o.quiet);
  REQUIRE(parse({"--help"}, &o) == "");
  CHECK(o.help);
}

TEST_CASE("options: every bad input names its option", "[synth][cli]") {
  CHECK(parse({}) == "--out DIR is required");
  CHECK(parse({"--out"}) == "--out needs a value");
  CHECK(parse({"--out", "d", "--bogus"}).find("unknown option '--bogus'") != std::string::npos);
  CHECK(parse({"--out", "d", "--frames", "0"}).find("--frames '0'") != std::string::npos);
  CHECK(parse({"--out", "d", "--frames", "12x"}).find("--frames") != std::string::npos);
  CHECK(parse({"--out", "d", "--frames", "-3"}).find("--frames") != std::string::npos);
  CHECK(parse({"--out", "d", "--seed", "-1"}).find("--seed") != std::string::npos);
  CHECK(parse({"--out", "d", "--seed", "99999999999999999999"}).find("--seed") != std::string::npos);
  CHECK(parse({"--out", "d", "--sequence", "12"}).find("four digits") != std::string::npos);
  CHECK(parse({"--out", "d", "--sequence", "00a1"}).find("four digits") != std::string::npos);
  CHECK(parse({"--out", "d", "--agents", "cars=3,trucks=2"}).find("unknown kind 'trucks'") != std::string::npos);
  CHECK(parse({"--out", "d", "--agents", "cars"}).find("KEY=COUNT") != std::string::npos);
  CHECK(parse({"--out", "d", "--agents", "cars=-1"}).find("'cars'") != std::string::npos);
  CHECK(parse({"--out", "d", "--agents", "cars=20001"}).find("'cars'") != std::string::npos);
  CHECK(parse({"--out", "d", "--detector", "yolo"}).find("paper, perfect or none") != std::string::npos);
  CHECK(parse({"--out", "d", "--dropout", "1.5"}).find("dropout_probability") != std::string::npos);
  CHECK(parse({"--out", "d", "--ego-speed", "fast"}).find("not a number") != std::string::npos);
  CHECK(parse({"--out", "d", "--azimuth-step", "nan"}).find("not a number") != std::string::npos);
  CHECK(parse({"--out", "d", "--quiet=1"}).find("takes no value") != std::string::npos);
}

TEST_CASE("run_synth: exit status 2 on bad options, 0 on help and on success", "[synth][cli]") {
  CHECK(run({"--frames", "3"}) == 2);
  CHECK(run({"--out", "x", "--detector", "maybe"}) == 2);
  CHECK(run({"--help"}) == 0);
  const auto dir = std::filesystem::temp_directory_path() / ("otl_synth_cli_" + std::to_string(::getpid()));
  CHECK(run({"--out", dir.string(), "--frames", "2", "--agents", "cars=2,pedestrians=1,cyclists=1", "--quiet"}) == 0);
  CHECK(std::filesystem::exists(dir / "velodyne" / "0000" / "000001.bin"));
  CHECK(std::filesystem::exists(dir / "scene.json"));
  CHECK(run({"--out", "/proc/otl_synth_nope", "--frames", "1", "--quiet"}) == 1);
  std::filesystem::remove_all(dir);
}
