// libFuzzer target: frame file names.  The input is a list of names (one a line) made into
// empty files of a scratch directory; the velodyne directory listing
// (files_with_extension) and the frame-number parser run on them.  A name the parser
// accepts is digits + extension, and its number prints back to the digits.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>

#include "../../examples/kitti/src/files.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path& scratch() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("otl-fuzz-names-" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

void check_name(const std::string& name) {
  int number = -1;
  if (!otl::kitti::detail::frame_number(name, number)) return;
  const std::string digits = otl::kitti::detail::stem(name);
  if (number < 0) __builtin_trap();
  const std::size_t first = digits.find_first_not_of('0');
  const std::string significant = first == std::string::npos ? "0" : digits.substr(first);
  if (std::to_string(number) != significant) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  std::error_code ec;
  fs::remove_all(scratch(), ec);
  fs::create_directories(scratch(), ec);
  int files = 0;
  while (!text.empty() && files < 16) {
    const std::size_t newline = text.find('\n');
    const std::string name(text.substr(0, newline));
    text = newline == std::string_view::npos ? std::string_view() : text.substr(newline + 1);
    check_name(name);
    // Only a plain component is a file name of the directory.
    if (name.empty() || name.size() > 200 || name == "." || name == ".." || name.find('/') != std::string::npos ||
        name.find('\0') != std::string::npos) {
      continue;
    }
    if (std::FILE* f = std::fopen((scratch() / name).c_str(), "wb")) {
      std::fclose(f);
      ++files;
    }
  }
  for (const std::string& name : otl::kitti::detail::files_with_extension(scratch().string(), ".bin")) {
    if (name.size() < 4 || name.compare(name.size() - 4, 4, ".bin") != 0) __builtin_trap();
    check_name(name);
  }
  return 0;
}
