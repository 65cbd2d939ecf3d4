// `otl replay`: the main job (docs/replay.md); the engine is otl::replay (examples/replay).

#include <cstdio>
#include <string>

#include "args.hpp"
#include "command.hpp"
#include "otl/replay/replay.hpp"

namespace otl::cli {

int run_replay(const Args& args) {
  // The table (commands.cpp) checks the grammar, names, kinds and ranges; otl::replay applies
  // the canonical flags to its options and checks how they combine.
  ParsedArgs p;
  const int usage = parse_or_report(spec_of("replay"), args, p);
  if (usage >= 0) return usage;
  replay::ReplayOptions options;
  std::string error;
  if (!replay::parse_replay_options(p.canonical(), options, error)) return usage_error("replay", error);
  options.quiet = p.quiet();
  return replay::run_replay(options);
}

}  // namespace otl::cli
