// Issue 19 items 1-3: every otl command speaks one grammar.  The otl binary itself is run
// (popen) with --help, -h, --version, a mistyped flag and a bad value: help on stdout and
// exit 0, usage errors exactly one line "otl CMD: ...; see 'otl CMD --help'" and exit 2.  And
// the commands written in README.md and docs/ use only flags their command accepts (issue 18
// item 6: the docs' commands are checked against the tool), reported as file:line.

#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "args.hpp"
#include "command.hpp"
#include "otl/core/version.hpp"
#include "otl/report/json.hpp"

namespace {

using otl::cli::CommandSpec;
using otl::cli::FlagSpec;
using otl::cli::ValueKind;

struct Ran {
  int code = -1;
  std::string out;
  std::string err;
};

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// Runs the otl binary with args (each single-quoted for the shell).
Ran run_otl(const std::vector<std::string>& args) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  const std::string out_path = (dir / ("otl_cli_grammar_out_" + std::to_string(::getpid()))).string();
  const std::string err_path = (dir / ("otl_cli_grammar_err_" + std::to_string(::getpid()))).string();
  std::string command = std::string("'") + OTL_CLI_BINARY + "'";
  for (const std::string& a : args) command += " '" + a + "'";
  command += " >'" + out_path + "' 2>'" + err_path + "' </dev/null";
  const int status = std::system(command.c_str());
  Ran r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_all(out_path);
  r.err = read_all(err_path);
  std::filesystem::remove(out_path);
  std::filesystem::remove(err_path);
  return r;
}

std::size_t lines_of(const std::string& text) { return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')); }

/// A usage error: one line naming the command and pointing at its help, exit 2, nothing on stdout.
void check_usage_error(const Ran& r, const std::string& command, const std::string& must_say) {
  INFO("stderr: " << r.err);
  CHECK(r.code == otl::cli::kExitUsage);
  CHECK(r.out.empty());
  CHECK(lines_of(r.err) == 1);
  CHECK(r.err.rfind("otl " + command + ": ", 0) == 0);
  const std::string tail = "; see 'otl " + command + " --help'\n";
  CHECK(r.err.size() >= tail.size());
  CHECK(r.err.compare(r.err.size() - std::min(tail.size(), r.err.size()), tail.size(), tail) == 0);
  CHECK(r.err.find(must_say) != std::string::npos);
}

/// A flag name with one inner letter dropped ("--sequence" -> "--sequnce").
std::string typo_of(const std::string& flag) {
  std::string t = flag;
  t.erase(t.size() / 2 + 1, 1);
  return t;
}

}  // namespace

TEST_CASE("otl: --help, -h, --version and the overview", "[cli][grammar]") {
  const Ran help = run_otl({"--help"});
  CHECK(help.code == 0);
  const Ran version = run_otl({"--version"});
  CHECK(version.code == 0);
  CHECK(version.out.rfind(std::string("otl ") + otl::kVersion + " (commit ", 0) == 0);
  for (const otl::cli::Command& c : otl::cli::commands()) {
    if (!c.hidden) CHECK(help.out.find(std::string("  ") + c.name + " ") != std::string::npos);
  }
  const Ran unknown = run_otl({"trak"});
  CHECK(unknown.code == otl::cli::kExitUsage);
  CHECK(lines_of(unknown.err) == 1);
  CHECK(unknown.err.find("did you mean track?") != std::string::npos);
}

TEST_CASE("every otl command: --help, -h, --version, a mistyped flag and a bad value", "[cli][grammar]") {
  for (const otl::cli::Command& c : otl::cli::commands()) {
    const std::string name = c.name;
    const CommandSpec& spec = c.spec();
    INFO("otl " << name);
    for (const char* help_flag : {"--help", "-h"}) {
      const Ran help = run_otl({name, help_flag});
      CHECK(help.code == 0);
      CHECK(help.out.rfind("usage: otl " + name + " ", 0) == 0);
      CHECK(help.out.find("examples:\n") != std::string::npos);
      // Every flag of the table is in the help, with its default when it has one.
      for (const FlagSpec& f : spec.flags) {
        INFO(f.name);
        CHECK(help.out.find(std::string("  ") + f.name + (f.kind == ValueKind::none ? "" : " ")) != std::string::npos);
        if (f.default_value != nullptr) CHECK(help.out.find(std::string("(default ")) != std::string::npos);
      }
      for (const FlagSpec& f : otl::cli::common_flags()) CHECK(help.out.find(std::string("  ") + f.name) != std::string::npos);
    }
    const Ran version = run_otl({name, "--version"});
    CHECK(version.code == 0);
    CHECK(version.out.rfind(std::string("otl ") + otl::kVersion, 0) == 0);

    // A mistyped flag: one line, the closest flag suggested.
    std::vector<FlagSpec> all = spec.flags;
    all.insert(all.end(), otl::cli::common_flags().begin(), otl::cli::common_flags().end());
    const FlagSpec* longest = &all.front();
    for (const FlagSpec& f : all) {
      if (std::string(f.name).size() > std::string(longest->name).size()) longest = &f;
    }
    const std::string typo = typo_of(longest->name);
    check_usage_error(run_otl({name, typo}), name, "unknown flag " + typo + " (did you mean " + longest->name + "?)");
    check_usage_error(run_otl({name, "--no-such-flag-at-all"}), name, "unknown flag --no-such-flag-at-all");

    // A bad value for every flag that has a kind to break: the allowed values or range named.
    for (const FlagSpec& f : spec.flags) {
      INFO(f.name);
      switch (f.kind) {
        case ValueKind::choice:
          check_usage_error(run_otl({name, f.name, "bogus"}), name, std::string(f.name) + " 'bogus': expected ");
          check_usage_error(run_otl({name, std::string(f.name) + "=bogus"}), name, "expected ");
          break;
        case ValueKind::integer:
        case ValueKind::number:
          check_usage_error(run_otl({name, f.name, "1e300x"}), name, std::string(f.name) + " '1e300x': expected a ");
          check_usage_error(run_otl({name, f.name, "-99999999999"}), name, "in [");
          break;
        case ValueKind::range:
          check_usage_error(run_otl({name, f.name, "5:3"}), name, "expected A:B with 0 <= A <= B (frames A <= n < B)");
          break;
        case ValueKind::text:
          check_usage_error(run_otl({name, f.name}), name, std::string(f.name) + " needs a value");
          break;
        case ValueKind::none:
          check_usage_error(run_otl({name, std::string(f.name) + "=1"}), name, std::string(f.name) + " takes no value");
          break;
      }
    }
  }
}

TEST_CASE("otl: the input is positional, --flag=value works, old spellings still work and say so", "[cli][grammar]") {
  const CommandSpec& track = otl::cli::spec_of("track");
  otl::cli::ParsedArgs p;
  std::string error;
  REQUIRE(otl::cli::parse_args(track, {"DIR", "--sequence=0003", "--eval-iou", "0.5"}, p, error));
  CHECK(p.inputs == std::vector<std::string>{"DIR"});
  CHECK(p.text("--sequence") == "0003");
  CHECK(p.text("--ego") == "auto");  // the table's default
  REQUIRE(otl::cli::parse_args(track, {"--kitti-tracking", "DIR"}, p, error));
  CHECK(p.inputs == std::vector<std::string>{"DIR"});
  const CommandSpec& dataset = otl::cli::spec_of("dataset");
  REQUIRE(otl::cli::parse_args(dataset, {"--object=DIR", "--out", "x"}, p, error));
  CHECK(p.inputs == std::vector<std::string>{"DIR"});
  CHECK(p.text("--layout") == "object");
  CHECK_FALSE(otl::cli::parse_args(dataset, {"--object", "DIR", "--layout", "tracking", "--out", "x"}, p, error));
  CHECK(error.find("implies --layout object") != std::string::npos);
  // A:B is half-open everywhere.
  long long first = 0, end = 0;
  REQUIRE(otl::cli::parse_args(dataset, {"DIR", "--frames", "100:110"}, p, error));
  REQUIRE(p.range("--frames", first, end));
  CHECK(first == 100);
  CHECK(end == 110);
  // The old spelling's note is one stderr line, and the command still runs (missing DIR: exit 1).
  const Ran old = run_otl({"track", "--kitti-tracking", "/nonexistent/training"});
  CHECK(old.code == otl::cli::kExitFailure);
  CHECK(old.err.find("otl track: note: --kitti-tracking is an old spelling, still accepted") != std::string::npos);
  CHECK(run_otl({"track", "--kitti-tracking", "/nonexistent/training", "--quiet"}).err.find("note:") == std::string::npos);
  // Two inputs where one is expected: one line naming the extra one.
  check_usage_error(run_otl({"cluster", "a.bin", "b.bin"}), "cluster", "unexpected argument 'b.bin'");
  check_usage_error(run_otl({"cluster"}), "cluster", "missing input");
  check_usage_error(run_otl({"model", "inof", "x"}), "model", "did you mean info?");
}

// ---- the docs' commands use only flags their command accepts ------------------------------

namespace {

bool is_word_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
}

/// Every "otl CMD ..." (also "bin/otl CMD", "$OTL CMD") on one line: the flags written after it,
/// up to the end of its code span, a shell separator or the next command.
struct Use {
  std::string command;
  std::vector<std::string> flags;
};

std::vector<Use> uses_on_line(const std::string& line) {
  std::vector<Use> out;
  for (std::size_t at = 0; at < line.size(); ++at) {
    std::size_t name_at = std::string::npos;
    if (line.compare(at, 4, "otl ") == 0 && (at == 0 || !is_word_char(line[at - 1]) || line[at - 1] == '/')) {
      name_at = at + 4;
    } else if (line.compare(at, 5, "$OTL ") == 0) {
      name_at = at + 5;
    }
    if (name_at == std::string::npos) continue;
    std::size_t end = name_at;
    while (end < line.size() && is_word_char(line[end])) ++end;
    const std::string name = line.substr(name_at, end - name_at);
    const bool known = std::any_of(otl::cli::commands().begin(), otl::cli::commands().end(),
                                   [&](const otl::cli::Command& c) { return name == c.name; });
    // "otl track: ..." is a message, "[flags of otl cluster]" a reference: no command line.
    if (!known || (end < line.size() && (line[end] == ':' || line[end] == ']' || line[end] == ')'))) continue;
    const bool in_span = std::count(line.begin(), line.begin() + static_cast<std::ptrdiff_t>(at), '`') % 2 == 1;
    Use use{name, {}};
    std::size_t i = end;
    while (i < line.size()) {
      while (i < line.size() && line[i] == ' ') ++i;
      std::size_t j = i;
      while (j < line.size() && line[j] != ' ' && line[j] != '`') ++j;
      std::string token = line.substr(i, j - i);
      while (!token.empty() && (token[0] == '[' || token[0] == '(' || token[0] == '"' || token[0] == '\'')) {
        token.erase(0, 1);  // "[--frames" in a usage line
      }
      if (token == "|" || token == "&&" || token == ";" || token == "#" || token == ">" || token == "otl" ||
          token == "$OTL" || (j < line.size() && line[j] == '`' && in_span)) {
        if (token.rfind("--", 0) == 0) use.flags.push_back(token);
        break;
      }
      if (token.rfind("--", 0) == 0 && token.size() > 2) use.flags.push_back(token);
      if (j < line.size() && line[j] == '`') break;
      i = j;
    }
    for (std::string& f : use.flags) {  // "--out=DIR", "[--frames", "--seed)," -> the name
      while (!f.empty() && !is_word_char(f.back())) f.pop_back();
      const std::size_t eq = f.find('=');
      if (eq != std::string::npos) f.resize(eq);
    }
    out.push_back(use);
    at = end;
  }
  return out;
}

}  // namespace

TEST_CASE("README.md and docs/: every `otl CMD --flag` written there is a flag of CMD", "[cli][grammar][docs]") {
  const std::filesystem::path root = OTL_SOURCE_DIR;
  std::vector<std::filesystem::path> files = {root / "README.md"};
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root / "docs")) {
    if (entry.path().extension() == ".md") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<std::string> unknown;
  std::size_t checked = 0;
  for (const std::filesystem::path& file : files) {
    std::ifstream in(file);
    std::string line;
    bool off = false;  // between <!-- otl-cli-check: off --> and <!-- otl-cli-check: on --> (old spellings shown as such)
    for (std::size_t number = 1; std::getline(in, line); ++number) {
      if (line.find("<!-- otl-cli-check: off -->") != std::string::npos) off = true;
      if (line.find("<!-- otl-cli-check: on -->") != std::string::npos) off = false;
      if (off) continue;
      for (const Use& use : uses_on_line(line)) {
        const std::vector<std::string> accepted = otl::cli::accepted_flags(otl::cli::spec_of(use.command.c_str()));
        for (const std::string& flag : use.flags) {
          ++checked;
          const std::string where = std::filesystem::relative(file, root).string() + ":" + std::to_string(number) + ": ";
          for (const otl::cli::AliasSpec& a : otl::cli::spec_of(use.command.c_str()).aliases) {
            if (flag == a.old_name) {
              unknown.push_back(where + "otl " + use.command + " " + flag + " is an old spelling; write " +
                                (a.new_name != nullptr ? a.new_name : "the input as a positional argument"));
            }
          }
          if (flag.size() <= 2 || std::find(accepted.begin(), accepted.end(), flag) != accepted.end()) continue;
          unknown.push_back(std::filesystem::relative(file, root).string() + ":" + std::to_string(number) + ": otl " +
                            use.command + " has no flag " + flag + " (otl " + use.command + " --help)");
        }
      }
    }
  }
  std::string report;
  for (const std::string& u : unknown) report += u + "\n";
  INFO(report);
  CHECK(checked > 100);  // the scan found the docs' commands
  CHECK(unknown.empty());
}

TEST_CASE("otl orf-curve --json: the one JSON writer's output reads back, one entry a step", "[cli][json]") {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("otl_cli_grammar_json_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string train = (dir / "train.libsvm").string(), test = (dir / "test.libsvm").string();
  const std::string json_path = (dir / "curve.json").string();
  REQUIRE(run_otl({"orf-synth", train, test, "--train-samples", "200", "--test-samples", "100"}).code == 0);
  REQUIRE(run_otl({"orf-curve", train, test, "--step=100", "--steps", "2", "--seeds", "2", "--trees", "5",
                   "--json", json_path, "--quiet"})
              .code == 0);
  otl::report::Json root;
  std::string error;
  REQUIRE(otl::report::parse_json(read_all(json_path), root, error));
  const otl::report::Json* steps = root.find("steps");
  REQUIRE(steps != nullptr);
  REQUIRE(steps->size() == 2);
  CHECK(steps->at(0).find("samples")->as_int() == 100);
  CHECK(steps->at(1).find("samples")->as_int() == 200);
  const double f1 = steps->at(1).find("macro_f1_mean")->as_double();
  CHECK(f1 > 0.0);
  CHECK(f1 <= 1.0);
  const otl::report::Json* confusion = steps->at(1).find("confusion");
  REQUIRE(confusion != nullptr);
  REQUIRE(confusion->size() == 3);
  std::int64_t total = 0;  // summed over the 2 seeds: 2 x 100 test samples
  for (std::size_t r = 0; r < 3; ++r) {
    for (std::size_t c = 0; c < confusion->at(r).size(); ++c) total += confusion->at(r).at(c).as_int();
  }
  CHECK(total == 200);
  std::filesystem::remove_all(dir);
}

TEST_CASE("README.md and docs/: every build/PRESET/ path names a preset of CMakePresets.json", "[cli][docs]") {
  // The presets build into build/${presetName} (CMakePresets.json "binaryDir"); a doc that
  // says build/rel/bin/otl sends the reader to a directory no preset makes.
  const std::filesystem::path root = OTL_SOURCE_DIR;
  const std::string presets = read_all((root / "CMakePresets.json").string());
  REQUIRE(presets.find("\"binaryDir\": \"${sourceDir}/build/${presetName}\"") != std::string::npos);
  std::vector<std::filesystem::path> files = {root / "README.md"};
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root / "docs")) {
    if (entry.path().extension() == ".md") files.push_back(entry.path());
  }
  std::vector<std::string> wrong;
  std::size_t checked = 0;
  for (const std::filesystem::path& file : files) {
    std::ifstream in(file);
    std::string line;
    for (std::size_t number = 1; std::getline(in, line); ++number) {
      for (std::size_t at = line.find("build/"); at != std::string::npos; at = line.find("build/", at + 6)) {
        if (at > 0 && (is_word_char(line[at - 1]) || line[at - 1] == '/' || line[at - 1] == '.')) continue;
        const std::size_t slash = line.find('/', at + 6);
        if (slash == std::string::npos || line.compare(slash, 5, "/bin/") != 0) continue;  // only build/X/bin/...
        const std::string preset = line.substr(at + 6, slash - at - 6);
        ++checked;
        const bool placeholder = !preset.empty() && std::all_of(preset.begin(), preset.end(), [](char c) {
          return (c >= 'A' && c <= 'Z') || c == '_';
        });  // build/NAME/bin: a metavariable
        if (placeholder || preset.find('$') != std::string::npos || preset.find('<') != std::string::npos ||
            presets.find("\"name\": \"" + preset + "\"") != std::string::npos) {
          continue;
        }
        wrong.push_back(std::filesystem::relative(file, root).string() + ":" + std::to_string(number) + ": build/" +
                        preset + "/bin: no preset '" + preset + "' in CMakePresets.json");
      }
    }
  }
  std::string report;
  for (const std::string& w : wrong) report += w + "\n";
  INFO(report);
  CHECK(checked > 10);
  CHECK(wrong.empty());
}
