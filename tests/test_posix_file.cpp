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

TEST_CASE("write_files_atomic: a model and its checkpoint are replaced together or not at all", "[posix][file]") {
  const std::string dir = temp_dir();
  const std::string model = dir + "/model.otl";
  const std::string checkpoint = dir + "/checkpoint.otl";
  std::string error;
  const std::string old_model = "old model", old_checkpoint = "old checkpoint";
  REQUIRE(otl::posix::write_files_atomic({{model, old_model.data(), old_model.size()},
                                          {checkpoint, old_checkpoint.data(), old_checkpoint.size()}},
                                         error));
  // The second file cannot be written (its directory does not exist): neither is replaced.
  const std::string new_model = "new model";
  CHECK_FALSE(otl::posix::write_files_atomic(
      {{model, new_model.data(), new_model.size()}, {dir + "/missing/checkpoint.otl", "c", 1}}, error));
  CHECK(error.find(dir + "/missing/checkpoint.otl") == 0);
  std::vector<std::uint8_t> back;
  REQUIRE(otl::posix::read_file(model, back, error));
  CHECK(std::string(back.begin(), back.end()) == old_model);
  REQUIRE(otl::posix::read_file(checkpoint, back, error));
  CHECK(std::string(back.begin(), back.end()) == old_checkpoint);
  // check_writable probes without leaving anything.
  CHECK(otl::posix::check_writable(model, error));
  CHECK_FALSE(otl::posix::check_writable(dir + "/missing/x", error));
  CHECK(std::remove(model.c_str()) == 0);
  CHECK(std::remove(checkpoint.c_str()) == 0);
  CHECK(rmdir(dir.c_str()) == 0);  // no temporary left behind
}

TEST_CASE("AppendFile grows a file through its buffer, cuts it on open, and copy_file_atomic copies it", "[posix][file]") {
  const std::string dir = temp_dir();
  const std::string path = dir + "/stream.txt";
  std::string error;
  std::string expected;
  {
    otl::posix::AppendFile file;
    REQUIRE(file.open(path, 0, error));
    for (int i = 0; i < 20000; ++i) {  // ~200 kB: several buffer drains
      const std::string line = "line " + std::to_string(i) + "\n";
      REQUIRE(file.append(line.data(), line.size(), error));
      expected += line;
    }
    REQUIRE(file.close(error));
  }
  std::vector<std::uint8_t> back;
  REQUIRE(otl::posix::read_file(path, back, error));
  CHECK(std::string(back.begin(), back.end()) == expected);
  {
    otl::posix::AppendFile file;  // keep the first 10 bytes, then append
    REQUIRE(file.open(path, 10, error));
    REQUIRE(file.append("tail", 4, error));
    REQUIRE(file.close(error));
    CHECK_FALSE(file.open(path, 1000, error));  // shorter than asked
    CHECK(error.find(path + ": holds 14 bytes, fewer than the 1000 expected") != std::string::npos);
  }
  REQUIRE(otl::posix::read_file(path, back, error));
  CHECK(std::string(back.begin(), back.end()) == expected.substr(0, 10) + "tail");
  REQUIRE(otl::posix::copy_file_atomic(path, dir + "/copy.txt", error));
  std::vector<std::uint8_t> copy;
  REQUIRE(otl::posix::read_file(dir + "/copy.txt", copy, error));
  CHECK(copy == back);
  CHECK_FALSE(otl::posix::copy_file_atomic(dir + "/absent", dir + "/copy.txt", error));
  CHECK(error.find(dir + "/absent: cannot open") != std::string::npos);
  REQUIRE(otl::posix::read_file(dir + "/copy.txt", copy, error));
  CHECK(copy == back);  // a failed copy leaves the old file
  REQUIRE(otl::posix::rename_durably(dir + "/copy.txt", dir + "/moved.txt", error));
  CHECK(std::remove((dir + "/moved.txt").c_str()) == 0);
  CHECK(std::remove(path.c_str()) == 0);
  CHECK(rmdir(dir.c_str()) == 0);  // no temporary left behind
}
