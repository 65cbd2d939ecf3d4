// `otl synth`: writes a synthetic KITTI-format drive (see docs/synth.md).
// Exit status: 0 written, 1 I/O failure, 2 bad options.

#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

#include "args.hpp"
#include "command.hpp"
#include "otl/synth/options.hpp"
#include "otl/synth/writers.hpp"

namespace otl::cli {
namespace {

/// A one-line progress bar on stderr, redrawn in place.
void draw_progress(int done, int total) {
  constexpr int kWidth = 40;
  const int filled = total > 0 ? done * kWidth / total : kWidth;
  std::fprintf(stderr, "\rsynth [%.*s%*s] %d/%d", filled, "########################################",
               kWidth - filled, "", done, total);
  if (done == total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

}  // namespace

/// Entry of the `synth` command (args: what follows `otl synth`).
int run_synth(const Args& args) {
  // The table (commands.cpp) checks the grammar, names, kinds and ranges; otl::synth applies
  // the canonical flags to its SynthConfig and checks what only the whole drive can tell.
  ParsedArgs p;
  const int usage = parse_or_report(spec_of("synth"), args, p);
  if (usage >= 0) return usage;
  std::vector<std::string> canonical = p.canonical();
  if (p.quiet()) canonical.emplace_back("--quiet");
  otl::synth::CommandOptions options;
  const std::string error = otl::synth::parse_options(canonical, options);
  if (!error.empty()) return usage_error("synth", error);
  const bool show_progress = !options.quiet && isatty(fileno(stderr)) == 1;
  otl::synth::ProgressFn progress;
  if (show_progress) progress = draw_progress;
  otl::synth::DriveStats stats;
  std::string write_error;
  if (!otl::synth::write_drive(options.config, options.out_dir, progress, stats, write_error)) {
    std::fprintf(stderr, "otl synth: %s\n", write_error.c_str());
    return kExitFailure;
  }
  std::printf("wrote %d frames of sequence %s to %s: %llu points (%llu..%llu a sweep), %llu labels of %d tracks, "
              "%llu detections, crc32 %08x\n",
              stats.frames, options.config.sequence.c_str(), options.out_dir.c_str(),
              static_cast<unsigned long long>(stats.points), static_cast<unsigned long long>(stats.min_points),
              static_cast<unsigned long long>(stats.max_points), static_cast<unsigned long long>(stats.labels),
              stats.tracks_labelled, static_cast<unsigned long long>(stats.detections), stats.crc32);
  return kExitOk;
}

}  // namespace otl::cli
