#pragma once
// Shared helpers of the `otl replay` tests: the synthetic drive they replay, temporary output
// directories, in-process runs with stderr captured, and file readers.
//
// The drive (40 frames, `otl synth` defaults for the agents, half the azimuth resolution so a
// sweep is ~62k points and the tests stay quick under qemu) is written once per ctest run by
// the fixture test `otl_replay_drive` (tests/cmake/replay_tests.cmake) into
// OTL_REPLAY_DRIVE_DIR; a test binary run by hand writes it there itself when it is absent.
// Tests that damage a drive work on a hard-linked copy.

#include <catch2/catch.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "command.hpp"
#include "otl/report/json.hpp"

#ifndef OTL_REPLAY_DRIVE_DIR
#define OTL_REPLAY_DRIVE_DIR "otl-replay-drive"
#endif

namespace otl::test::replay {

namespace fs = std::filesystem;

constexpr int kDriveFrames = 40;
constexpr int kHeldOutFrames = 8;  ///< the default --eval-split 0.2 of 40 frames
constexpr int kTrainFrames = kDriveFrames - kHeldOutFrames;

inline std::vector<std::string> drive_synth_args(const std::string& out) {
  return {"--out",  out, "--frames", std::to_string(kDriveFrames), "--agents", "cars=12,pedestrians=8,cyclists=4,parked=6",
          "--seed", "3", "--azimuth-step", "0.34", "--quiet"};
}

/// Writes the drive afresh (the fixture does this once per ctest run).
inline bool write_drive(const std::string& dir) {
  std::error_code ec;
  fs::remove_all(dir, ec);
  return otl::cli::run_synth(drive_synth_args(dir)) == 0;
}

/// The shared drive (read only: copy_drive() it before changing anything).
inline const std::string& drive_dir() {
  static const std::string dir = [] {
    const std::string d = OTL_REPLAY_DRIVE_DIR;
    if (!fs::exists(fs::path(d) / "scene.json")) REQUIRE(write_drive(d));
    return d;
  }();
  return dir;
}

/// A fresh directory removed at scope exit.
class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(fs::temp_directory_path() / ("otl_replay_" + name + "_" + std::to_string(::getpid()))) {
    std::error_code ec;
    fs::remove_all(path_, ec);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string str() const { return path_.string(); }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

/// A copy of the shared drive in dest whose files are hard links: replace a file (remove,
/// then write) rather than edit it in place.
inline std::string copy_drive(const TempDir& dest) {
  const std::string copy = dest / "drive";
  fs::copy(drive_dir(), copy, fs::copy_options::recursive | fs::copy_options::create_hard_links);
  return copy;
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline void write_text(const std::string& path, const std::string& text) {
  std::error_code ec;
  fs::remove(path, ec);  // never write through a hard link into the shared drive
  std::ofstream(path, std::ios::binary) << text;
}

inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

inline std::vector<std::string> fields_of(const std::string& line) {
  std::vector<std::string> fields;
  std::istringstream in(line);
  for (std::string f; in >> f;) fields.push_back(f);
  return fields;
}

/// `otl replay ARGS` in-process (the command the binary runs).
inline int replay(const std::vector<std::string>& args) { return otl::cli::run_replay(args); }

struct Captured {
  int code = -1;
  std::string err;  ///< what the command wrote to stderr
};

/// `otl replay ARGS` in-process with its stderr captured (fd 2 redirected to a file).
inline Captured replay_captured(const std::vector<std::string>& args) {
  const std::string path =
      (fs::temp_directory_path() / ("otl_replay_stderr_" + std::to_string(::getpid()))).string();
  std::fflush(stderr);
  const int saved = ::dup(2);
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  REQUIRE(saved >= 0);
  REQUIRE(fd >= 0);
  ::dup2(fd, 2);
  ::close(fd);
  Captured out;
  out.code = replay(args);
  std::fflush(stderr);
  ::dup2(saved, 2);
  ::close(saved);
  out.err = read_text(path);
  std::remove(path.c_str());
  return out;
}

inline otl::report::Json read_json(const std::string& path) {
  otl::report::Json json;
  std::string error;
  const bool parsed = otl::report::parse_json(read_text(path), json, error);
  INFO(path << ": " << error);
  REQUIRE(parsed);
  return json;
}

/// The member at a '.'-separated path; fails the test when absent.
inline const otl::report::Json& at(const otl::report::Json& j, const std::string& path) {
  const otl::report::Json* node = &j;
  std::size_t begin = 0;
  while (begin <= path.size()) {
    const std::size_t dot = std::min(path.find('.', begin), path.size());
    const std::string key = path.substr(begin, dot - begin);
    node = node->find(key);
    INFO("metrics key " << path);
    REQUIRE(node != nullptr);
    begin = dot + 1;
  }
  return *node;
}

/// j without its "peak_rss_kb" members at any depth (what depends on the process, not the run).
inline otl::report::Json without_peak_rss(const otl::report::Json& j) {
  if (j.is_array()) {
    otl::report::Json out = otl::report::Json::array();
    for (std::size_t i = 0; i < j.size(); ++i) out.push(without_peak_rss(j.at(i)));
    return out;
  }
  if (!j.is_object()) return j;
  otl::report::Json out = otl::report::Json::object();
  for (std::size_t i = 0; i < j.size(); ++i) {
    if (j.key_at(i) != "peak_rss_kb") out.set(j.key_at(i), without_peak_rss(j.value_at(i)));
  }
  return out;
}

/// A number of metrics.json at a dotted path.
inline double num(const otl::report::Json& j, const std::string& path) { return at(j, path).as_double(); }

}  // namespace otl::test::replay
