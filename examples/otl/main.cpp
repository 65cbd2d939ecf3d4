// otl: host command-line tool.  `otl --help` lists the commands; see command.hpp.

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "args.hpp"
#include "command.hpp"

namespace {

using otl::cli::Command;

bool is_help(const std::string& arg) { return arg == "--help" || arg == "-h"; }

void print_overview(std::FILE* out) {
  std::fputs("usage: otl <command> [INPUT ...] [--flag VALUE | --flag=VALUE] ...\n"
             "       otl <command> --help (-h) for its flags, defaults and examples; otl --version\n\ncommands:\n",
             out);
  for (const Command& command : otl::cli::commands()) {
    if (!command.hidden) std::fprintf(out, "  %-14s %s\n", command.name, command.summary);
  }
  std::fputs("\nEvery command: the input (file or directory) is positional; --out is the output directory when the\n"
             "command writes several files (replay, synth) and the output file when it writes one (dataset,\n"
             "orf-train, track, view, model merge); A:B is a frame range A <= n < B; --quiet, --verbose,\n"
             "--help and --version exist everywhere.  Usage errors exit 2, bad input data 1 (docs/cli.md).\n",
             out);
}

/// The command closest to a mistyped name; "" when none is close.
std::string closest_command(const std::string& typo) {
  std::vector<std::string> names;
  for (const Command& command : otl::cli::commands()) names.emplace_back(command.name);
  return otl::cli::closest_name(names, typo);
}

int dispatch(int argc, char* argv[]) {
  if (argc < 2) {
    print_overview(stderr);
    return otl::cli::kExitUsage;
  }
  const std::string name = argv[1];
  if (is_help(name)) {
    print_overview(stdout);
    return otl::cli::kExitOk;
  }
  if (name == "--version") {
    otl::cli::print_version();
    return otl::cli::kExitOk;
  }
  for (const Command& command : otl::cli::commands()) {
    if (name != command.name) continue;
    // Every command reads its arguments with parse_or_report(), which answers --help, -h and
    // --version itself (so in-process callers get the same).
    return command.run(otl::cli::Args(argv + 2, argv + argc));
  }
  const std::string near = closest_command(name);
  std::fprintf(stderr, "otl: unknown command '%s'%s; see 'otl --help'\n", name.c_str(),
               near.empty() ? "" : (" (did you mean " + near + "?)").c_str());
  return otl::cli::kExitUsage;
}

}  // namespace

int main(int argc, char* argv[]) {
  try {
    return dispatch(argc, argv);
  } catch (const std::exception& e) {  // last line of defence: report, never crash
    std::fprintf(stderr, "otl: internal error: %s\n", e.what());
    return otl::cli::kExitFailure;
  }
}
