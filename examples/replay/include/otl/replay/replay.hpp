#pragma once
// `otl replay`: a KITTI drive through the whole pipeline as the ECU would run it, learning the
// LiDAR classifier from the camera detector on the fly, scored against ground truth, with a
// report (docs/replay.md).  Host code.

#include <cstdint>
#include <string>
#include <vector>

#include "otl/pipeline/pipeline_config.hpp"
#include "otl/replay/source.hpp"
#include "otl/synth/config.hpp"

namespace otl::replay {

struct ReplayOptions {
  std::string dir;
  /// --synth SEED: no DIR; the drive `otl synth --seed SEED` (with the drive options given)
  /// would write, generated in memory as it is replayed.  synth_config.frames: --frames N.
  bool synth = false;
  synth::SynthConfig synth_config;
  /// --no-tree-replacement: ForestConfig::replacement_interval_samples = 0 (trees are never
  /// discarded and regrown), for the drift benchmark's side-by-side.
  bool tree_replacement = true;
  /// Frames per window of metrics.json's prequential series (--prequential-window).
  std::uint32_t prequential_window = 1000;
  SourceOptions source;
  pipeline::Wiring wiring = pipeline::Wiring::full;
  bool ecu_config = false;             ///< --config ecu: PipelineConfig::ecu() instead of paper()
  std::string model_in;                ///< a checkpoint (`checkpoint.otl`) to continue learning from
  std::uint32_t checkpoint_every = 0;  ///< frames between checkpoints; 0: at the end only
  std::string out = "otl-replay";
  std::uint64_t seed = 2021;
  bool has_frames = false;             ///< --frames A:B given: frame numbers A <= n < B
  int first_frame = 0;
  int end_frame = 0;
  std::string eval_dir;                ///< held-out drive or object frames; empty: a part of this drive
  double eval_split = 0.2;             ///< without eval_dir / eval frames: the last fraction held out
  bool has_eval_frames = false;        ///< --eval-frames A:B: the frames A <= n < B held out (a time block)
  int eval_first_frame = 0;
  int eval_end_frame = 0;
  bool strict = false;                 ///< warnings that nothing was taught or learned exit non-zero
  bool comparators = true;             ///< also run the perfect_camera comparator (a second replay)
  bool ablation = false;               ///< also run the other two wirings, side by side
  std::uint32_t pictures = 6;          ///< bird's-eye views of evenly spaced frames
  bool resume = false;                 ///< continue `out` from its last checkpoint
  bool quiet = false;                  ///< --quiet (otl's common flag): no progress lines
  bool force = false;                  ///< --force: replace a previous run in `out` (once the new one has finished)
  /// Set by run_replay: the directory a --force run is moved to when it has finished (out is
  /// then OUT.partial); saved in resume.state so a resumed one still lands there.
  std::string commit_to;
  /// Testing aid: after this many frames (and the checkpoint due then), exit at once with
  /// status 137 and no final save, as a SIGKILL would.  0: off.
  std::uint32_t crash_after_frames = 0;
  std::vector<std::string> args;       ///< the command line (saved for --resume)
};

/// Parses `otl replay` arguments; false with a one-line reason.
bool parse_replay_options(const std::vector<std::string>& args, ReplayOptions& out, std::string& error);

/// Runs the replay; returns the process exit code (0 ok, 1 bad data or I/O, 130 interrupted
/// after saving).  Progress and warnings go to stderr, the summary to stdout.
int run_replay(const ReplayOptions& options);

/// The pipeline configuration a replay uses: the paper preset (or, with ecu, the ECU preset)
/// with the wiring and the seed (forest, class balance and RANSAC seeds derived from it).
pipeline::PipelineConfig replay_pipeline_config(pipeline::Wiring wiring, std::uint64_t seed, bool ecu = false);
/// The same for a run's options (also --no-tree-replacement).
pipeline::PipelineConfig replay_pipeline_config(const ReplayOptions& options);

}  // namespace otl::replay
