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
    if (!parse_int(item.substr(eq + 1), 0, kMaxAgentsPerKind, count)) {
      return "--agents: count of '" + key + "' must be an integer in [0, " + std::to_string(kMaxAgentsPerKind) + "]";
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

const char* drive_options_usage() noexcept {
  return "  --agents LIST           class mix: e.g. cars=12,pedestrians=8,cyclists=4,parked=6\n"
         "  --detector MODE         paper | perfect | none (default paper)\n"
         "  --ego-speed MPS         ego speed, 0 for a parked sensor (default 6)\n"
         "  --range-noise M         LiDAR range noise sigma (default 0.02)\n"
         "  --dropout P             random return dropout (default 0.03)\n"
         "  --azimuth-step DEG      horizontal resolution (default 0.17)\n"
         "  --intensity-scale K     reflectance gain of the sensor, [0.1, 5] (default 1)\n"
         "  --object-scale K        every agent's length, width, height x K, [0.5, 2] (default 1)\n"
         "  --object-height-scale K agents' height x K on top, [0.5, 2] (default 1)\n"
         "  --van-fraction P        share of cars built as vans (default 0.2)\n"
         "  --late-entry P          share of agents entering after frame 0 (default 0.35)\n"
         "  --entry-window P        late entries enter within the first P of the drive (default 0.7)\n"
         "  --retire-distance M     agents farther than M from the ego wait or leave; 0 off (default 0)\n"
         "  --no-gait               pedestrians without leg motion\n"
         "  --no-plaza              no open square (no circling agents)\n";
}

const char* usage() noexcept {
  static const std::string text = std::string(
                                      "usage: otl synth --out DIR [options]\n"
                                      "  Writes a synthetic drive in the KITTI tracking layout under DIR.\n"
                                      "  --out DIR               output directory (created)\n"
                                      "  --sequence NNNN         sequence name, four digits (default 0000)\n"
                                      "  --frames N              number of sweeps at 10 Hz (default 300)\n"
                                      "  --seed S                random seed, unsigned 64-bit (default 1)\n") +
                                  drive_options_usage() +
                                  "  --quiet                 no progress bar\n"
                                  "  --help                  this text\n";
  return text.c_str();
}

namespace {

struct DriveOption {
  const char* name;
  bool takes_value;
};
constexpr DriveOption kDriveOptions[] = {
    {"--agents", true},          {"--detector", true},        {"--ego-speed", true},
    {"--range-noise", true},     {"--dropout", true},         {"--azimuth-step", true},
    {"--intensity-scale", true}, {"--object-scale", true},    {"--object-height-scale", true},
    {"--van-fraction", true},    {"--late-entry", true},      {"--entry-window", true},
    {"--retire-distance", true}, {"--no-gait", false},        {"--no-plaza", false}};

}  // namespace

bool is_drive_option(const std::string& name, bool& takes_value) {
  for (const DriveOption& o : kDriveOptions) {
    if (name == o.name) {
      takes_value = o.takes_value;
      return true;
    }
  }
  return false;
}

std::string apply_drive_option(const std::string& name, const std::string& value, SynthConfig& config) {
  if (name == "--no-gait") config.scene.pedestrian_gait = false;
  if (name == "--no-plaza") config.scene.plaza = false;
  if (name == "--no-gait" || name == "--no-plaza") return {};
  if (name == "--agents") return parse_agents(value, config.scene);
  if (name == "--detector") {
    if (value == "paper") config.detector.mode = DetectorConfig::Mode::paper;
    else if (value == "perfect") config.detector.mode = DetectorConfig::Mode::perfect;
    else if (value == "none") config.detector.mode = DetectorConfig::Mode::none;
    else return "--detector '" + value + "' must be paper, perfect or none";
    return {};
  }
  double x = 0.0;
  if (!parse_double(value, x)) return name + " '" + value + "' is not a number";
  double* const targets[] = {&config.scene.ego_speed_mps,       &config.sensor.range_noise_m,
                             &config.sensor.dropout_probability, &config.sensor.azimuth_step_deg,
                             &config.sensor.intensity_scale,     &config.scene.object_scale,
                             &config.scene.object_height_scale,  &config.scene.van_fraction,
                             &config.scene.late_entry_fraction,  &config.scene.entry_window_fraction,
                             &config.scene.retire_distance_m};
  const char* const names[] = {"--ego-speed",    "--range-noise",         "--dropout",      "--azimuth-step",
                               "--intensity-scale", "--object-scale",     "--object-height-scale",
                               "--van-fraction", "--late-entry",          "--entry-window", "--retire-distance"};
  static_assert(sizeof(targets) / sizeof(targets[0]) == sizeof(names) / sizeof(names[0]), "one name a field");
  for (std::size_t i = 0; i < sizeof(names) / sizeof(names[0]); ++i) {
    if (name == names[i]) {
      *targets[i] = x;
      return {};
    }
  }
  return "unknown option '" + name + "'";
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
    bool takes_value = true;
    const bool drive = is_drive_option(name, takes_value);
    if (name == "--quiet" || (drive && !takes_value)) {
      if (has_value) return name + " takes no value";
      if (name == "--quiet") options.quiet = true;
      else apply_drive_option(name, value, config);
      continue;
    }
    if (!drive && name != "--out" && name != "--sequence" && name != "--frames" && name != "--seed") {
      return "unknown option '" + args[i] + "' (see --help)";
    }
    if (!has_value) {
      if (i + 1 >= args.size()) return name + " needs a value";
      value = args[++i];
    }
    long long n = 0;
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
    } else {
      const std::string error = apply_drive_option(name, value, config);
      if (!error.empty()) return error;
    }
  }
  if (options.out_dir.empty()) return "--out DIR is required";
  const std::string invalid = config.validate();
  if (!invalid.empty()) return "invalid configuration: " + invalid;
  return {};
}

}  // namespace otl::synth
