#pragma once
// The otl command registry: a command is one table entry (commands.cpp) plus one function.
// main() handles `otl --help`, `otl <command> --help` and unknown commands; a command parses
// only its own arguments and reports misuse through usage_error().

#include <string>
#include <vector>

namespace otl::cli {

using Args = std::vector<std::string>;

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;  ///< bad data, unreadable file
constexpr int kExitUsage = 2;    ///< unknown command or flag, wrong argument count

struct Command {
  const char* name;
  const char* summary;  ///< one line for `otl --help`
  const char* usage;    ///< full text for `otl <command> --help`
  int (*run)(const Args& args);
  bool hidden;  ///< left out of `otl --help` (documented in its own --help and the docs)
};

/// Every command, in --help order.
const std::vector<Command>& commands();

/// Prints "otl <name>: message" and the command's usage on stderr; returns kExitUsage.
int usage_error(const char* command_name, const std::string& message);

/// The positional arguments of args; usage_error for any "-flag" (commands without options).
bool positional_only(const char* command_name, const Args& args, Args& positional, int& exit_code);

int run_info(const Args& args);
int run_write_sample(const Args& args);
int run_orf_synth(const Args& args);
int run_orf_curve(const Args& args);
int run_orf_train(const Args& args);
int run_orf_predict(const Args& args);
int run_model(const Args& args);
int run_track(const Args& args);
int run_cluster(const Args& args);
int run_features(const Args& args);
int run_dataset(const Args& args);
int run_synth(const Args& args);
int run_replay(const Args& args);
int run_view(const Args& args);

}  // namespace otl::cli
