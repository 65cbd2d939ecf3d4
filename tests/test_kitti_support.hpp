#pragma once
// Helpers of the KITTI I/O tests: where the real data is, a scratch directory, and the
// check that an error names the file and the line.

#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <unistd.h>

#include "otl/kitti/error.hpp"

namespace otl::kitti::test {

/// $OTL_DATA_DIR, else OTL_DEFAULT_DATA_DIR; empty when that is not a directory.
inline std::string data_dir() {
  const char* env = std::getenv("OTL_DATA_DIR");
  const std::string dir = env != nullptr ? env : OTL_DEFAULT_DATA_DIR;
  std::error_code ec;
  return std::filesystem::is_directory(dir, ec) ? dir : std::string();
}

/// Declares `const std::string data` (the data dir) or skips the test case when it is absent.
#define OTL_KITTI_DATA_OR_SKIP(data)                                                   \
  const std::string data = ::otl::kitti::test::data_dir();                             \
  if (data.empty()) {                                                                  \
    WARN("real KITTI data not found ($OTL_DATA_DIR, " OTL_DEFAULT_DATA_DIR "): skipped"); \
    return;                                                                            \
  }

/// The frame numbers of the .bin files of a velodyne directory (the shipped sweeps), so
/// tests follow the data instead of pinning its shape.
inline std::set<int> velodyne_frames(const std::string& dir) {
  std::set<int> frames;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() == ".bin") frames.insert(std::stoi(entry.path().stem().string()));
  }
  return frames;
}

/// A fresh directory under the system temp dir, removed with the object.
class ScratchDir {
 public:
  ScratchDir() {
    static int counter = 0;
    path_ = (std::filesystem::temp_directory_path() /
             ("otl_kitti_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++)))
                .string();
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::string& path() const { return path_; }
  /// Writes content to path()/name (creating parent dirs) and returns the full path.
  std::string write(const std::string& name, const std::string& content) const {
    const std::filesystem::path file = std::filesystem::path(path_) / name;
    std::filesystem::create_directories(file.parent_path());
    std::ofstream(file, std::ios::binary) << content;
    return file.string();
  }

 private:
  std::string path_;
};

/// error reads "path:line: ..." (line > 0) or "path: ..." (line 0) and contains what.
inline void check_error(const Error& error, const std::string& path, std::size_t line, const std::string& what) {
  INFO("message: " << error.message);
  const std::string prefix = line == 0 ? path + ": " : path + ":" + std::to_string(line) + ": ";
  CHECK(error.message.rfind(prefix, 0) == 0);
  CHECK(error.message.find(what) != std::string::npos);
}

}  // namespace otl::kitti::test
