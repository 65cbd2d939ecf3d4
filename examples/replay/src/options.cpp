// `otl replay` command line.

#include <cstdint>
#include <cstdlib>
#include <initializer_list>
#include <string>

#include "otl/kitti/detections.hpp"
#include "otl/replay/replay.hpp"
#include "otl/synth/options.hpp"

namespace otl::replay {
namespace {

bool parse_int(const std::string& text, long lo, long hi, long& out) {
  if (text.empty()) return false;
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (end != text.c_str() + text.size() || v < lo || v > hi) return false;
  out = v;
  return true;
}

bool parse_wiring(const std::string& text, pipeline::Wiring& out) {
  for (const pipeline::Wiring w :
       {pipeline::Wiring::full, pipeline::Wiring::no_tracker, pipeline::Wiring::volumetric_only}) {
    if (text == pipeline::to_string(w)) {
      out = w;
      return true;
    }
  }
  return false;
}

/// A:B, frame numbers A <= n < B.  A:A is well formed but empty (run_replay: exit 1, no
/// frames); B < A is a malformed range.
bool parse_range(const std::string& text, int& first, int& end) {
  const std::size_t colon = text.find(':');
  long a = 0, b = 0;
  if (colon == std::string::npos || !parse_int(text.substr(0, colon), 0, 9999999, a) ||
      !parse_int(text.substr(colon + 1), 0, 10000000, b) || b < a) {
    return false;
  }
  first = static_cast<int>(a);
  end = static_cast<int>(b);
  return true;
}

/// [CLASS=]FILE: a prefix before '=' without a path separator is a class name.
bool parse_detection_argument(const std::string& text, ReplayOptions& o) {
  DetectionArgument a;
  const std::size_t eq = text.find('=');
  if (eq != std::string::npos && eq > 0 && text.substr(0, eq).find('/') == std::string::npos) {
    a.cls = text.substr(0, eq);
    a.path = text.substr(eq + 1);
    kitti::DetectionClass cls = kitti::DetectionClass::other;
    if (a.path.empty() || !kitti::parse_detection_class(a.cls, cls)) return false;
  } else {
    a.path = text;
  }
  o.source.detections.push_back(a);
  return true;
}

bool one_of(const std::string& v, std::initializer_list<const char*> allowed) {
  for (const char* a : allowed) {
    if (v == a) return true;
  }
  return false;
}

bool parse_count(const std::string& text, long lo, long hi, std::uint32_t& out) {
  long n = 0;
  if (!parse_int(text, lo, hi, n)) return false;
  out = static_cast<std::uint32_t>(n);
  return true;
}

bool parse_split(const std::string& text, double& out) {
  char* end = nullptr;
  out = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && out >= 0.0 && out < 1.0;
}

/// Applies option a with its value; false when the value is bad.
bool apply(const std::string& a, const std::string& v, ReplayOptions& o) {
  long n = 0;
  if (a == "--sequence") o.source.sequence = v;
  if (a == "--layout") o.source.layout = v;
  if (a == "--detections") return parse_detection_argument(v, o);
  if (a == "--detector") o.source.detector = v;
  if (a == "--format") o.source.format = v;
  if (a == "--labels") o.source.labels = v == "auto";
  if (a == "--model-in") o.model_in = v;
  if (a == "--out") o.out = v;
  if (a == "--eval") o.eval_dir = v;
  if (a == "--resume") {
    o.out = v;
    o.resume = true;
  }
  if (a == "--layout") return one_of(v, {"tracking", "raw", "object", "auto"});
  if (a == "--format") return one_of(v, {"yolo", "yolov8", "pointrcnn", "kitti", "2d"});
  if (a == "--labels") return one_of(v, {"auto", "none"});
  if (a == "--wiring") return parse_wiring(v, o.wiring);
  if (a == "--config") {
    o.ecu_config = v == "ecu";
    return one_of(v, {"paper", "ecu"});
  }
  if (a == "--checkpoint-every") return parse_count(v, 0, 100000000, o.checkpoint_every);
  if (a == "--pictures") return parse_count(v, 0, 1000, o.pictures);
  if (a == "--crash-after-frames") return parse_count(v, 1, 100000000, o.crash_after_frames);
  if (a == "--synth") {
    std::uint64_t seed = 0;
    if (v.empty() || v.find_first_not_of("0123456789") != std::string::npos || v.size() > 19) return false;
    seed = std::strtoull(v.c_str(), nullptr, 10);
    o.synth = true;
    o.synth_config.seed = seed;
    return true;
  }
  if (a == "--prequential-window") return parse_count(v, 1, 100000000, o.prequential_window);
  if (a == "--frames") o.has_frames = parse_range(v, o.first_frame, o.end_frame);
  if (a == "--eval-frames") o.has_eval_frames = parse_range(v, o.eval_first_frame, o.eval_end_frame);
  if (a == "--frames") return o.has_frames;
  if (a == "--eval-frames") return o.has_eval_frames;
  if (a == "--eval-split") return parse_split(v, o.eval_split);
  if (a == "--seed") {
    if (!parse_int(v, 0, 0x7FFFFFFF, n)) return false;
    o.seed = static_cast<std::uint64_t>(n);
  }
  return true;
}

}  // namespace

bool parse_replay_options(const std::vector<std::string>& args, ReplayOptions& o, std::string& error) {
  static const char* const kValued[] = {"--sequence", "--layout", "--detections", "--detector", "--format",
                                        "--labels", "--wiring", "--config", "--model-in", "--checkpoint-every", "--out",
                                        "--seed", "--frames", "--eval", "--eval-split", "--eval-frames",
                                        "--pictures", "--resume", "--crash-after-frames", "--synth",
                                        "--prequential-window"};
  std::vector<std::pair<std::string, std::string>> drive_options;  // `otl synth` options, for --synth
  std::string frames_count;  // --frames N (no colon): only with --synth, frames 0 <= n < N
  o.args = args;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--ablation") {
      o.ablation = true;
      continue;
    }
    if (a == "--force") {
      o.force = true;
      continue;
    }
    if (a == "--strict") {
      o.strict = true;
      continue;
    }
    if (a == "--no-comparators") {
      o.comparators = false;
      continue;
    }
    if (a == "--no-tree-replacement") {
      o.tree_replacement = false;
      continue;
    }
    bool drive_value = false;
    if (a != "--detector" && synth::is_drive_option(a, drive_value)) {
      if (drive_value && i + 1 >= args.size()) {
        error = "missing value for " + a;
        return false;
      }
      drive_options.emplace_back(a, drive_value ? args[++i] : std::string());
      continue;
    }
    bool valued = false;
    for (const char* v : kValued) valued = valued || a == v;
    if (valued) {
      if (i + 1 >= args.size()) {
        error = "missing value for " + a;
        return false;
      }
      const std::string& value = args[++i];
      if (a == "--frames" && value.find(':') == std::string::npos) {  // --synth's drive length N
        frames_count = value;
        continue;
      }
      if (!apply(a, value, o)) {
        error = "bad value '" + value + "' for " + a;
        return false;
      }
      continue;
    }
    if (a.size() > 1 && a[0] == '-') {
      error = "unknown option " + a;
      return false;
    }
    if (!o.dir.empty()) {
      error = "expected one DIR, got '" + o.dir + "' and '" + a + "'";
      return false;
    }
    o.dir = a;
  }
  const int held_out_choices = (o.eval_dir.empty() ? 0 : 1) + (o.eval_split != 0.2 ? 1 : 0) + (o.has_eval_frames ? 1 : 0);
  if (held_out_choices > 1) {
    error = "--eval, --eval-split and --eval-frames exclude each other";
    return false;
  }
  if (!frames_count.empty()) {
    long frames = 0;
    if (!o.synth || !parse_int(frames_count, 1, 1000000, frames)) {
      error = "bad value '" + frames_count + "' for --frames";
      return false;
    }
    o.has_frames = true;
    o.first_frame = 0;
    o.end_frame = static_cast<int>(frames);
  }
  if (o.synth) {
    if (!o.dir.empty()) {
      error = "--synth generates the drive: no DIR with it (got '" + o.dir + "')";
      return false;
    }
    if (!o.has_frames) {
      error = "--synth needs --frames N (the drive's length)";
      return false;
    }
    // --detector is the simulated camera's mode with --synth (paper, perfect, none).
    if (!o.source.detector.empty()) drive_options.emplace_back("--detector", o.source.detector);
    o.source.detector.clear();
    o.synth_config.frames = o.end_frame;
    o.synth_config.sequence = o.source.sequence;
    for (const auto& [name, value] : drive_options) {
      const std::string bad = synth::apply_drive_option(name, value, o.synth_config);
      if (!bad.empty()) {
        error = bad;
        return false;
      }
    }
    const std::string invalid = o.synth_config.validate();
    if (!invalid.empty()) {
      error = "--synth: invalid drive: " + invalid;
      return false;
    }
    return true;
  }
  if (!drive_options.empty()) {
    error = drive_options.front().first + " shapes a synthetic drive: it needs --synth SEED";
    return false;
  }
  if (o.dir.empty() && !o.resume) {
    error = "expected DIR (a KITTI root, tracking training dir or raw drive)";
    return false;
  }
  if (!o.source.detections.empty() && !o.source.detector.empty()) {
    error = "--detections and --detector exclude each other";
    return false;
  }
  return true;
}

}  // namespace otl::replay
