#pragma once
// Command-line options of `otl synth` (parsed here so the tests can check every error).

#include <string>
#include <vector>

#include "otl/synth/config.hpp"

namespace otl::synth {

struct CommandOptions {
  SynthConfig config;
  std::string out_dir;
  bool quiet = false;  ///< no progress bar even on a terminal
  bool help = false;
};

/// Parses the arguments after the command name.  Empty on success (options.config is then
/// valid), else one line naming the bad option.
std::string parse_options(const std::vector<std::string>& args, CommandOptions& options);

/// The usage text.
const char* usage() noexcept;

}  // namespace otl::synth
