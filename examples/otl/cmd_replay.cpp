// `otl replay`: the main job (docs/replay.md); the engine is otl::replay (examples/replay).

#include <cstdio>
#include <string>

#include "command.hpp"
#include "otl/replay/replay.hpp"

namespace otl::cli {

int run_replay(const Args& args) {
  replay::ReplayOptions options;
  std::string error;
  if (!replay::parse_replay_options(args, options, error)) return usage_error("replay", error);
  return replay::run_replay(options);
}

}  // namespace otl::cli
