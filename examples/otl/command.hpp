#pragma once
// The otl command registry: a command is one table entry (commands.cpp: its name, summary
// and flag table) plus one function.  main() handles `otl --help`, `otl --version`,
// `otl <command> --help|-h|--version` and unknown commands; a command reads its arguments
// with parse_or_report() (args.hpp) against its table and reports misuse through usage_error().

#include <string>
#include <vector>

namespace otl::cli {

using Args = std::vector<std::string>;

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;  ///< bad data, unreadable file
constexpr int kExitUsage = 2;    ///< unknown command or flag, wrong argument count

struct CommandSpec;

struct Command {
  const char* name;
  const char* summary;  ///< one line for `otl --help`
  const CommandSpec& (*spec)();  ///< the flag table: parsing, `otl <command> --help` and errors
  int (*run)(const Args& args);
  bool hidden;  ///< left out of `otl --help` (documented in its own --help and the docs)
};

/// Every command, in --help order.
const std::vector<Command>& commands();

/// The flag table of a command (by name).
const CommandSpec& spec_of(const char* name);

/// Prints the one line "otl <name>: message; see 'otl <name> --help'" on stderr; returns kExitUsage.
int usage_error(const char* command_name, const std::string& message);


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
