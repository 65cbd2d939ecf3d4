// The one argument parser of the otl commands (args.hpp).

#include "args.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>

#include "otl/core/version.hpp"
#include "otl/host/build_commit.hpp"

namespace otl::cli {
namespace {

const FlagSpec* find_flag(const std::vector<FlagSpec>& flags, const std::string& name) {
  for (const FlagSpec& f : flags) {
    if (name == f.name) return &f;
  }
  return nullptr;
}

const FlagSpec* find_any(const CommandSpec& spec, const std::string& name) {
  const FlagSpec* f = find_flag(spec.flags, name);
  return f != nullptr ? f : find_flag(common_flags(), name);
}

const AliasSpec* find_alias(const CommandSpec& spec, const std::string& name) {
  for (const AliasSpec& a : spec.aliases) {
    if (name == a.old_name) return &a;
  }
  return nullptr;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0U : 1U)});
      diagonal = above;
    }
  }
  return row[b.size()];
}



bool parse_whole(const std::string& text, long long& out) {
  if (text.empty() || text.find_first_not_of("0123456789-+") != std::string::npos) return false;
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (errno != 0 || *end != '\0') return false;
  out = v;
  return true;
}

bool parse_real(const std::string& text, double& out) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (errno != 0 || *end != '\0' || !std::isfinite(v)) return false;
  out = v;
  return true;
}

std::string format_number(double v) {
  if (v >= 1.8e19) return "2^64-1";
  char buffer[32];
  if (v == std::floor(v) && std::fabs(v) < 1e16) {
    std::snprintf(buffer, sizeof buffer, "%.0f", v);
  } else {
    std::snprintf(buffer, sizeof buffer, "%.15g", v);
  }
  return buffer;
}

/// A whole number that may exceed long long (unsigned 64-bit seeds), as a double for the
/// range check.
bool parse_whole_value(const std::string& text, double& out) {
  long long v = 0;
  if (parse_whole(text, v)) {
    out = static_cast<double>(v);
    return true;
  }
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) return false;
  errno = 0;
  char* end = nullptr;
  const unsigned long long u = std::strtoull(text.c_str(), &end, 10);
  if (errno != 0 || *end != '\0') return false;
  out = static_cast<double>(u);
  return true;
}

bool parse_frame_range(const std::string& text, long long& first, long long& end) {
  const std::size_t colon = text.find(':');
  return colon != std::string::npos && parse_whole(text.substr(0, colon), first) &&
         parse_whole(text.substr(colon + 1), end) && first >= 0 && end >= first;
}

std::string choice_list(const FlagSpec& f) {
  std::string out;
  for (std::size_t i = 0; i < f.choices.size(); ++i) {
    out += (i == 0 ? "" : i + 1 == f.choices.size() ? " or " : ", ");
    out += f.choices[i].value;
  }
  return out;
}

std::string interval(const FlagSpec& f) {
  return "[" + format_number(f.min) + ", " + format_number(f.max) + (f.max_exclusive ? ")" : "]");
}

/// "" when value suits f, else what is wrong.
std::string check_value(const FlagSpec& f, const std::string& value) {
  const std::string head = std::string(f.name) + " '" + value + "'";
  switch (f.kind) {
    case ValueKind::none:
      return {};
    case ValueKind::text:
      return value.empty() ? std::string(f.name) + " needs a non-empty value" : std::string();
    case ValueKind::integer: {
      double v = 0.0;
      if (!parse_whole_value(value, v) || v < f.min || v > f.max) {
        return head + ": expected a whole number in " + interval(f);
      }
      return {};
    }
    case ValueKind::number: {
      double v = 0.0;
      if (!parse_real(value, v) || v < f.min || v > f.max || (f.max_exclusive && v >= f.max)) {
        return head + ": expected a number in " + interval(f);
      }
      return {};
    }
    case ValueKind::choice:
      for (const Choice& c : f.choices) {
        if (value == c.value) return {};
      }
      return head + ": expected " + choice_list(f);
    case ValueKind::range: {
      long long a = 0, b = 0;
      if (parse_frame_range(value, a, b)) return {};
      if (f.also_count && parse_whole(value, b) && b >= 1) return {};
      return head + ": expected A:B with 0 <= A <= B (frames A <= n < B)" + (f.also_count ? " or a count N" : "");
    }
  }
  return {};
}

std::string metavar_of(const FlagSpec& f) {
  switch (f.kind) {
    case ValueKind::none:
      return {};
    case ValueKind::choice: {
      std::string out;
      for (const Choice& c : f.choices) out += (out.empty() ? "" : "|") + std::string(c.value);
      return out;
    }
    case ValueKind::range:
      return f.also_count ? "A:B|N" : "A:B";
    default:
      return *f.metavar != '\0' ? f.metavar : "VALUE";
  }
}

/// Notes an old spelling once a process (unless --quiet).
void note_alias(const CommandSpec& spec, const AliasSpec& alias, bool quiet) {
  static std::set<std::string> noted;
  if (quiet || !noted.insert(std::string(spec.name) + alias.old_name).second) return;
  std::string now = alias.new_name != nullptr ? std::string(alias.new_name) + " VALUE"
                                              : std::string("the input as a positional argument (otl ") + spec.name + " PATH)";
  if (alias.implied_flag != nullptr) now += std::string(" with ") + alias.implied_flag + " " + alias.implied_value;
  std::fprintf(stderr, "otl %s: note: %s is an old spelling, still accepted; write %s\n", spec.name, alias.old_name,
               now.c_str());
}

void append_wrapped(std::string& out, const std::string& indent, const char* text) {
  const std::string s = text;
  std::size_t start = 0;
  bool first = true;
  while (start <= s.size()) {
    const std::size_t nl = s.find('\n', start);
    const std::string line = s.substr(start, nl == std::string::npos ? std::string::npos : nl - start);
    out += (first ? "" : indent) + line + "\n";
    first = false;
    if (nl == std::string::npos) break;
    start = nl + 1;
  }
}

}  // namespace

const std::vector<FlagSpec>& common_flags() {
  static const std::vector<FlagSpec> flags = {
      {"--quiet", ValueKind::none, "", nullptr, "no progress and no notes on stderr (warnings and errors are still printed)"},
      {"--verbose", ValueKind::none, "", nullptr, "also print every flag's value (given or default) on stderr first"},
      {"--help", ValueKind::none, "", nullptr, "this text (also -h)"},
      {"--version", ValueKind::none, "", nullptr, "the version and commit (also otl --version)"},
  };
  return flags;
}

bool ParsedArgs::has(const std::string& flag) const {
  return std::any_of(given.begin(), given.end(), [&](const auto& kv) { return kv.first == flag; });
}

std::string ParsedArgs::text(const std::string& flag) const {
  for (auto it = given.rbegin(); it != given.rend(); ++it) {
    if (it->first == flag) return it->second;
  }
  const FlagSpec* f = spec != nullptr ? find_any(*spec, flag) : nullptr;
  return f != nullptr && f->default_value != nullptr ? f->default_value : "";
}

std::vector<std::string> ParsedArgs::all(const std::string& flag) const {
  std::vector<std::string> out;
  for (const auto& kv : given) {
    if (kv.first == flag) out.push_back(kv.second);
  }
  return out;
}

long long ParsedArgs::integer(const std::string& flag) const {
  long long v = 0;
  parse_whole(text(flag), v);
  return v;
}

double ParsedArgs::number(const std::string& flag) const {
  double v = 0.0;
  parse_real(text(flag), v);
  return v;
}

bool ParsedArgs::range(const std::string& flag, long long& first, long long& end) const {
  const std::string v = text(flag);
  if (v.empty()) return false;
  if (parse_frame_range(v, first, end)) return true;
  first = 0;
  return parse_whole(v, end);
}

std::vector<std::string> ParsedArgs::canonical() const {
  std::vector<std::string> out = inputs;
  for (const auto& [name, value] : given) {
    if (name == "--quiet" || name == "--verbose") continue;
    out.push_back(name);
    const FlagSpec* f = spec != nullptr ? find_any(*spec, name) : nullptr;
    if (f != nullptr && f->kind != ValueKind::none) out.push_back(value);
  }
  return out;
}

std::string closest_name(const std::vector<std::string>& candidates, const std::string& typo) {
  std::string best;
  std::size_t best_distance = 3;
  for (const std::string& name : candidates) {
    const std::size_t d = edit_distance(typo, name);
    if (d < best_distance && d <= std::max<std::size_t>(2, name.size() / 3)) {
      best = name;
      best_distance = d;
    }
  }
  return best;
}

std::string closest_flag(const CommandSpec& spec, const std::string& typo) {
  return closest_name(accepted_flags(spec), typo);
}

std::vector<std::string> accepted_flags(const CommandSpec& spec) {
  std::vector<std::string> out;
  for (const FlagSpec& f : spec.flags) out.emplace_back(f.name);
  for (const FlagSpec& f : common_flags()) out.emplace_back(f.name);
  for (const AliasSpec& a : spec.aliases) out.emplace_back(a.old_name);
  return out;
}

bool parse_args(const CommandSpec& spec, const Args& args, ParsedArgs& out, std::string& error) {
  out = ParsedArgs{};
  out.spec = &spec;
  const bool quiet = std::find(args.begin(), args.end(), "--quiet") != args.end();
  std::vector<const AliasSpec*> implied;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--") {  // everything after is input
      out.inputs.insert(out.inputs.end(), args.begin() + static_cast<std::ptrdiff_t>(i) + 1, args.end());
      break;
    }
    if (arg.size() < 2 || arg[0] != '-' || (arg[1] != '-' && arg != "-h")) {
      out.inputs.push_back(arg);
      continue;
    }
    std::string name = arg == "-h" ? std::string("--help") : arg;
    std::string value;
    bool inline_value = false;
    const std::size_t eq = name.find('=');
    if (eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      inline_value = true;
    }
    const AliasSpec* alias = find_alias(spec, name);
    const FlagSpec* flag = find_any(spec, alias != nullptr && alias->new_name != nullptr ? alias->new_name : name);
    const bool positional_alias = alias != nullptr && alias->new_name == nullptr;
    if (flag == nullptr && !positional_alias) {
      const std::string near = closest_flag(spec, name);
      error = "unknown flag " + name + (near.empty() ? std::string() : " (did you mean " + near + "?)");
      return false;
    }
    const bool takes_value = positional_alias || flag->kind != ValueKind::none;
    if (!takes_value && inline_value) {
      error = name + " takes no value";
      return false;
    }
    if (takes_value && !inline_value) {
      if (i + 1 >= args.size() || args[i + 1].rfind("--", 0) == 0) {
        error = name + " needs a value (" + (positional_alias ? std::string("a path") : metavar_of(*flag)) + ")";
        return false;
      }
      value = args[++i];
    }
    if (alias != nullptr) note_alias(spec, *alias, quiet);
    if (positional_alias) {
      if (value.empty()) {
        error = name + " needs a non-empty value";
        return false;
      }
      out.inputs.push_back(value);
    } else {
      const std::string bad = check_value(*flag, value);
      if (!bad.empty()) {
        error = bad;
        return false;
      }
      out.given.emplace_back(flag->name, value);
    }
    if (alias != nullptr && alias->implied_flag != nullptr) {
      out.given.emplace_back(alias->implied_flag, alias->implied_value);
      implied.push_back(alias);
    }
  }
  for (const AliasSpec* alias : implied) {  // an old spelling's implication against the flags given
    for (const std::string& v : out.all(alias->implied_flag)) {
      if (v == alias->implied_value) continue;
      error = std::string(alias->old_name) + " implies " + alias->implied_flag + " " + alias->implied_value + ", but " +
              alias->implied_flag + " " + v + " was given";
      return false;
    }
  }
  if (out.inputs.size() < spec.min_inputs || out.inputs.size() > spec.max_inputs) {
    std::string what = spec.synopsis;
    what = what.substr(0, what.find(" ["));
    if (out.inputs.size() > spec.max_inputs) {
      error = "unexpected argument '" + out.inputs[spec.max_inputs] + "' (usage: otl " + spec.name + " " + what + ")";
    } else {
      error = "missing input (usage: otl " + std::string(spec.name) + " " + what + ")";
    }
    return false;
  }
  return true;
}

void print_version() { std::printf("otl %s (commit %s)\n", otl::kVersion, otl::host::kBuildCommit); }

int parse_or_report(const CommandSpec& spec, const Args& args, ParsedArgs& out) {
  std::string error;
  // -h / --help / --version anywhere answer at once (before the checks: `otl track --help`
  // needs no DIR).
  for (const std::string& arg : args) {
    if (arg == "--help" || arg == "-h") {
      std::fputs(help_text(spec).c_str(), stdout);
      return kExitOk;
    }
    if (arg == "--version") {
      print_version();
      return kExitOk;
    }
  }
  if (!parse_args(spec, args, out, error)) return usage_error(spec.name, error);
  if (out.verbose()) {
    std::string line = std::string("otl ") + spec.name + ":";
    for (const std::string& input : out.inputs) line += " " + input;
    for (const FlagSpec& f : spec.flags) {
      const bool given = out.has(f.name);
      if (f.kind == ValueKind::none) {
        line += std::string(" ") + f.name + "=" + (given ? "on" : "off");
      } else if (given || f.default_value != nullptr) {
        std::string values;
        for (const std::string& v : given ? out.all(f.name) : std::vector<std::string>{out.text(f.name)}) {
          values += (values.empty() ? "" : ",") + v;
        }
        line += std::string(" ") + f.name + "=" + values;
      }
    }
    std::fprintf(stderr, "%s\n", line.c_str());
  }
  return -1;
}

std::string help_text(const CommandSpec& spec) {
  std::string out = std::string("usage: otl ") + spec.name + " " + spec.synopsis + "\n\n";
  append_wrapped(out, "", spec.inputs_help);
  if (*spec.description != '\0') {
    out += "\n";
    append_wrapped(out, "", spec.description);
  }
  out += "\nflags (--flag VALUE or --flag=VALUE):\n";
  const auto add = [&](const FlagSpec& f) {
    std::string head = std::string("  ") + f.name;
    if (f.kind != ValueKind::none) head += " " + metavar_of(f);
    std::string help = f.help;
    if (f.default_value != nullptr) help += std::string(" (default ") + (*f.default_value ? f.default_value : "\"\"") + ")";
    if ((f.kind == ValueKind::integer || f.kind == ValueKind::number) && f.max > f.min) help += "; range " + interval(f);
    if (f.repeatable) help += "; repeatable";
    const std::string indent(24, ' ');
    if (head.size() >= 23) {
      out += head + "\n" + indent;
    } else {
      out += head + std::string(24 - head.size(), ' ');
    }
    append_wrapped(out, indent, help.c_str());
    for (const Choice& c : f.choices) {
      if (c.help == nullptr) continue;
      out += indent + "  " + c.value + ": ";
      append_wrapped(out, indent + "    ", c.help);
    }
  };
  const char* section = nullptr;
  for (const FlagSpec& f : spec.flags) {
    if (f.section != nullptr && (section == nullptr || std::string(section) != f.section)) {
      out += std::string("\n") + f.section + ":\n";
      section = f.section;
    }
    add(f);
  }
  out += "\nevery command:\n";
  for (const FlagSpec& f : common_flags()) add(f);
  if (!spec.aliases.empty()) {
    out += "old spellings, still accepted (a note on stderr says the new one):";
    for (const AliasSpec& a : spec.aliases) {
      out += std::string(" ") + a.old_name + " (" + (a.new_name != nullptr ? a.new_name : "the input");
      if (a.implied_flag != nullptr) out += std::string(" + ") + a.implied_flag + " " + a.implied_value;
      out += ")";
    }
    out += "\n";
  }
  if (!spec.examples.empty()) {
    out += "\nexamples:\n";
    for (const char* e : spec.examples) out += std::string("  ") + e + "\n";
  }
  out += "\nExit status: 0 done, 1 bad input data or I/O, 2 bad usage.\n";
  return out;
}

}  // namespace otl::cli
