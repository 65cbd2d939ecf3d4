#pragma once
// The one argument grammar of every `otl` command (docs/cli.md):
//
//   otl CMD [INPUT ...] [--flag value | --flag=value | --switch] ...
//
// Each command declares its flags in a table (CommandSpec: name, value kind, default, allowed
// values or range, help).  parse_args() reads a command line against that table; the help
// text (help_text) and every usage error are generated from the same table, so they cannot
// disagree.  Usage errors are one line: "otl CMD: what is wrong; see 'otl CMD --help'".
//
// Conventions every table follows:
// - the input (directory or file) is positional;
// - `--out` is a directory when the command writes several files (replay, synth, write-sample)
//   and the file itself when it writes one (dataset, orf-train, track, view, model merge);
// - `A:B` is a half-open frame range: frames numbered A <= n < B;
// - `--quiet`, `--verbose`, `--help`/`-h` and `--version` exist on every command.

#include <cstddef>
#include <string>
#include <vector>

#include "command.hpp"

namespace otl::cli {

enum class ValueKind {
  none,     ///< a switch: --strict
  text,     ///< any non-empty text (a path, a name)
  integer,  ///< a whole number in [min, max]
  number,   ///< a finite number in [min, max] (max excluded when max_exclusive)
  choice,   ///< one of choices
  range,    ///< A:B with 0 <= A <= B: frames A <= n < B
};

struct Choice {
  const char* value;
  const char* help;  ///< one line: what the value means; nullptr when obvious
};

struct FlagSpec {
  const char* name;           ///< "--sequence"
  ValueKind kind = ValueKind::none;
  const char* metavar = "";   ///< "NNNN", "FILE" (choice and range: generated)
  const char* default_value = nullptr;  ///< as the help shows it; nullptr: none (unset)
  const char* help = "";      ///< what it does; '\n' starts a continuation line
  std::vector<Choice> choices = {};
  double min = 0.0;
  double max = 0.0;           ///< integer / number: the allowed range [min, max]
  bool max_exclusive = false;
  bool repeatable = false;    ///< may be given several times (values kept in order)
  bool also_count = false;    ///< range: a plain N is accepted too (a drive length)
  const char* section = nullptr;  ///< the help groups flags under this heading (from here on)
};

/// An old spelling still accepted: it is rewritten, with a note on stderr (once a process).
struct AliasSpec {
  const char* old_name;     ///< "--kitti-tracking"
  const char* new_name;     ///< the flag it means, or nullptr: its value is positional input
  const char* implied_flag = nullptr;   ///< also sets this flag ...
  const char* implied_value = nullptr;  ///< ... to this value (e.g. --object DIR: --layout object)
};

struct CommandSpec {
  const char* name;         ///< "track"
  const char* synopsis;     ///< after "otl NAME ": "DIR [flags]"
  const char* inputs_help;  ///< what the positional arguments are (one paragraph)
  std::size_t min_inputs = 0;
  std::size_t max_inputs = 0;
  const char* description = "";  ///< what the command does, its outputs, its exit codes
  std::vector<FlagSpec> flags;   ///< --quiet, --verbose, --help, --version are added to every command
  std::vector<AliasSpec> aliases = {};
  std::vector<const char*> examples = {};
};

/// A command line read against a CommandSpec.
class ParsedArgs {
 public:
  std::vector<std::string> inputs;  ///< positional arguments, in order

  bool has(const std::string& flag) const;  ///< given on the command line
  /// The last value given, else the default ("" when neither).
  std::string text(const std::string& flag) const;
  /// Every value given, in order (repeatable flags).
  std::vector<std::string> all(const std::string& flag) const;
  long long integer(const std::string& flag) const;  ///< text() as an integer (validated by parse_args)
  double number(const std::string& flag) const;      ///< text() as a number (validated by parse_args)
  /// A:B of a range flag; false when it was not given (or is a plain count: first 0, end N).
  bool range(const std::string& flag, long long& first, long long& end) const;
  bool quiet() const { return has("--quiet"); }
  bool verbose() const { return has("--verbose"); }

  /// The command line rewritten in the canonical spelling: inputs first, then "--flag" or
  /// "--flag value" in the order given, aliases replaced, --quiet/--verbose left out.
  std::vector<std::string> canonical() const;

  std::vector<std::pair<std::string, std::string>> given;  ///< (flag, value) in order; value "" for switches
  const CommandSpec* spec = nullptr;
};

/// Reads args (what follows `otl NAME`).  False with a one-line reason (no "otl NAME:" prefix).
bool parse_args(const CommandSpec& spec, const Args& args, ParsedArgs& out, std::string& error);

/// parse_args, then --verbose's echo of every flag's value; on error prints it as usage_error
/// does.  Returns -1 when usable, else the exit code.
int parse_or_report(const CommandSpec& spec, const Args& args, ParsedArgs& out);

/// "otl VERSION (commit HASH)" on stdout (otl --version, otl CMD --version).
void print_version();

/// The full help text of a command, generated from its table.
std::string help_text(const CommandSpec& spec);

/// Every flag name the command accepts (its table, the common flags and the old spellings).
std::vector<std::string> accepted_flags(const CommandSpec& spec);

/// The flag of spec closest to a mistyped name (edit distance <= 2, or <= a third of its
/// length); "" when none is close.
std::string closest_flag(const CommandSpec& spec, const std::string& typo);
/// The same over any list of names (the command names).
std::string closest_name(const std::vector<std::string>& candidates, const std::string& typo);

/// The common flags every command has.
const std::vector<FlagSpec>& common_flags();

}  // namespace otl::cli
