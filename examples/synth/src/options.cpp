#include "otl/synth/options.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace otl::synth {
namespace {

bool parse_int(const std::string& text, long long lo, long long hi, long long& out) {
  if (text.empty() || text.find_first_not_of("0123456789-+") != std::string::npos) return false;
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (errno != 0 || *end != '\0' || v < lo || v > hi) return false;
  out = v;
  return true;
}

bool parse_u64(const std::string& text, std::uint64_t& out) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) return false;
  errno = 0;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
  if (errno != 0 || *end != '\0') return false;
  out = v;
  return true;
}

bool parse_double(const std::string& text, double& out) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (errno != 0 || *end != '\0' || !std::isfinite(v)) return false;
  out = v;
  return true;
}

/// "cars=12,pedestrians=8,cyclists=4,parked=6" (any subset, any order).
std::string parse_agents(const std::string& text, SceneConfig& scene) {
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos) return "--agents: '" + item + "' is not KEY=COUNT";
    const std::string key = item.substr(0, eq);
    long long count = 0;
    if (!parse_int(item.substr(eq + 1), 0, 500, count)) {
      return "--agents: count of '" + key + "' must be an integer in [0, 500]";
    }
    int* target = key == "cars" ? &scene.cars
                  : key == "pedestrians" ? &scene.pedestrians
                  : key == "cyclists" ? &scene.cyclists
                  : key == "parked" ? &scene.parked_cars
                                    : nullptr;
    if (target == nullptr) return "--agents: unknown kind '" + key + "' (cars, pedestrians, cyclists, parked)";
    *target = static_cast<int>(count);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return {};
}

}  // namespace

const char* usage() noexcept {
  return "usage: otl synth --out DIR [options]\n"
         "  Writes a synthetic drive in the KITTI tracking layout under DIR.\n"
         "  --out DIR               output directory (created)\n"
         "  --sequence NNNN         sequence name, four digits (default 0000)\n"
         "  --frames N              number of sweeps at 10 Hz (default 300)\n"
         "  --seed S                random seed, unsigned 64-bit (default 1)\n"
         "  --agents LIST           e.g. cars=12,pedestrians=8,cyclists=4,parked=6\n"
         "  --detector MODE         paper | perfect | none (default paper)\n"
         "  --ego-speed MPS         ego speed, 0 for a parked sensor (default 6)\n"
         "  --range-noise M         LiDAR range noise sigma (default 0.02)\n"
         "  --dropout P             random return dropout (default 0.03)\n"
         "  --azimuth-step DEG      horizontal resolution (default 0.17)\n"
         "  --no-gait               pedestrians without leg motion\n"
         "  --no-plaza              no open square (no circling agents)\n"
         "  --quiet                 no progress bar\n"
         "  --help                  this text\n";
}

std::string parse_options(const std::vector<std::string>& args, CommandOptions& options) {
  SynthConfig& config = options.config;
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string name = args[i];
    std::string value;
    bool has_value = false;
    const std::size_t eq = name.find('=');
    if (name.rfind("--", 0) == 0 && eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      has_value = true;
    }
    if (name == "--help" || name == "-h") {
      options.help = true;
      return {};
    }
    if (name == "--quiet" || name == "--no-gait" || name == "--no-plaza") {
      if (has_value) return name + " takes no value";
      if (name == "--quiet") options.quiet = true;
      if (name == "--no-gait") config.scene.pedestrian_gait = false;
      if (name == "--no-plaza") config.scene.plaza = false;
      continue;
    }
    static const char* const kValued[] = {"--out", "--sequence", "--frames", "--seed", "--agents", "--detector",
                                          "--ego-speed", "--range-noise", "--dropout", "--azimuth-step"};
    bool known = false;
    for (const char* k : kValued) known = known || name == k;
    if (!known) return "unknown option '" + args[i] + "' (see --help)";
    if (!has_value) {
      if (i + 1 >= args.size()) return name + " needs a value";
      value = args[++i];
    }
    long long n = 0;
    double x = 0.0;
    if (name == "--out") {
      if (value.empty()) return "--out needs a directory";
      options.out_dir = value;
    } else if (name == "--sequence") {
      config.sequence = value;
    } else if (name == "--frames") {
      if (!parse_int(value, 1, 1000000, n)) return "--frames '" + value + "' must be an integer in [1, 1000000]";
      config.frames = static_cast<int>(n);
    } else if (name == "--seed") {
      if (!parse_u64(value, config.seed)) return "--seed '" + value + "' must be an unsigned 64-bit integer";
    } else if (name == "--agents") {
      const std::string error = parse_agents(value, config.scene);
      if (!error.empty()) return error;
    } else if (name == "--detector") {
      if (value == "paper") config.detector.mode = DetectorConfig::Mode::paper;
      else if (value == "perfect") config.detector.mode = DetectorConfig::Mode::perfect;
      else if (value == "none") config.detector.mode = DetectorConfig::Mode::none;
      else return "--detector '" + value + "' must be paper, perfect or none";
    } else {
      if (!parse_double(value, x)) return name + " '" + value + "' is not a number";
      if (name == "--ego-speed") config.scene.ego_speed_mps = x;
      if (name == "--range-noise") config.sensor.range_noise_m = x;
      if (name == "--dropout") config.sensor.dropout_probability = x;
      if (name == "--azimuth-step") config.sensor.azimuth_step_deg = x;
    }
  }
  if (options.out_dir.empty()) return "--out DIR is required";
  const std::string invalid = config.validate();
  if (!invalid.empty()) return "invalid configuration: " + invalid;
  return {};
}

}  // namespace otl::synth
