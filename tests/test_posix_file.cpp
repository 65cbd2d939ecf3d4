#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

#include "otl/posix/file.hpp"
#include "otl/posix/port.hpp"

namespace {
std::string temp_dir() {
  char pattern[] = "/tmp/otl_test_XXXXXX";
  const char* dir = mkdtemp(pattern);
  REQUIRE(dir != nullptr);
  return dir;
}
}  // namespace

TEST_CASE("write_file_atomic replaces the content and leaves no temporary", "[posix][file]") {
  const std::string dir = temp_dir();
  const std::string path = dir + "/model.bin";
  std::string error;
  const std::string first = "first version";
  REQUIRE(otl::posix::write_file_atomic(path, first.data(), first.size(), error));
  const std::string second = "second";
  REQUIRE(otl::posix::write_file_atomic(path, second.data(), second.size(), error));
  std::vector<std::uint8_t> back;
  REQUIRE(otl::posix::read_file(path, back, error));
  CHECK(std::string(back.begin(), back.end()) == second);
  CHECK(std::remove(path.c_str()) == 0);
  CHECK(rmdir(dir.c_str()) == 0);  // empty: no temporary file left behind
}

TEST_CASE("write_file_atomic into a missing directory fails cleanly", "[posix][file]") {
  std::string error;
  CHECK_FALSE(otl::posix::write_file_atomic("/nonexistent_dir_otl/x.bin", "a", 1, error));
  CHECK(error.find("/nonexistent_dir_otl/x.bin") != std::string::npos);
}

TEST_CASE("read_file reports missing files and directories", "[posix][file]") {
  std::vector<std::uint8_t> out;
  std::string error;
  CHECK_FALSE(otl::posix::read_file("/nonexistent_otl_file", out, error));
  CHECK(error.find("/nonexistent_otl_file") == 0);
  CHECK_FALSE(otl::posix::read_file("/tmp", out, error));
  CHECK(error.find("not a regular file") != std::string::npos);
}

TEST_CASE("monotonic clock does not go backwards", "[posix][clock]") {
  const auto a = otl::posix::monotonic_time_us();
  const auto b = otl::posix::monotonic_time_us();
  CHECK(b >= a);
}
