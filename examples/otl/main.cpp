// otl: host command-line tool.  `otl --help` lists the commands; see command.hpp.

#include <cstdio>
#include <exception>
#include <string>

#include "command.hpp"
#include "otl/core/version.hpp"
#include "otl/host/build_commit.hpp"

namespace {

using otl::cli::Command;

bool is_help(const std::string& arg) { return arg == "--help" || arg == "-h"; }

void print_overview(std::FILE* out) {
  std::fputs("usage: otl <command> [arguments]   (otl <command> --help for details; otl --version)\n\ncommands:\n",
             out);
  for (const Command& command : otl::cli::commands()) {
    if (!command.hidden) std::fprintf(out, "  %-14s %s\n", command.name, command.summary);
  }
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
    std::printf("otl %s (commit %s)\n", otl::kVersion, otl::host::kBuildCommit);
    return otl::cli::kExitOk;
  }
  for (const Command& command : otl::cli::commands()) {
    if (name != command.name) continue;
    otl::cli::Args args(argv + 2, argv + argc);
    for (const std::string& arg : args) {
      if (is_help(arg)) {
        std::fputs(command.usage, stdout);
        return otl::cli::kExitOk;
      }
    }
    return command.run(args);
  }
  std::fprintf(stderr, "otl: unknown command '%s'\n", name.c_str());
  print_overview(stderr);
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
