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

/// The options that shape a drive (everything of `otl synth` but --out, --sequence, --frames,
/// --seed, --quiet, --help), shared by `otl synth` and `otl replay --synth`.  name is the
/// option ("--object-scale"); takes_value is set when it needs a value.
bool is_drive_option(const std::string& name, bool& takes_value);
/// Applies a drive option (is_drive_option(name) true); empty on success, else one line.
std::string apply_drive_option(const std::string& name, const std::string& value, SynthConfig& config);
/// The help lines of the drive options (part of usage()).
const char* drive_options_usage() noexcept;

}  // namespace otl::synth
