#include "files.hpp"

#include <algorithm>
#include <filesystem>
#include <system_error>

#include "text.hpp"

namespace otl::kitti::detail {
namespace fs = std::filesystem;
namespace {

template <class Keep>
std::vector<std::string> sorted_names(const std::string& dir, Keep keep) {
  std::vector<std::string> names;
  std::error_code ec;
  fs::directory_iterator it(dir, ec);
  for (; !ec && it != fs::directory_iterator(); it.increment(ec)) {
    if (keep(*it)) names.push_back(it->path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

fs::path without_trailing_slash(const std::string& dir) {
  fs::path path = fs::path(dir).lexically_normal();
  if (!path.has_filename() && path.has_parent_path()) path = path.parent_path();
  return path;
}

}  // namespace

std::string directory_name(const std::string& dir) { return without_trailing_slash(dir).filename().string(); }
std::string parent_directory(const std::string& dir) { return without_trailing_slash(dir).parent_path().string(); }

bool is_directory(const std::string& path) {
  std::error_code ec;
  return fs::is_directory(path, ec);
}

bool is_regular_file(const std::string& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

std::string join(const std::string& path, const std::string& name) {
  if (path.empty() || path.back() == '/') return path + name;
  return path + "/" + name;
}

std::vector<std::string> files_with_extension(const std::string& dir, const std::string& extension) {
  return sorted_names(dir, [&extension](const fs::directory_entry& entry) {
    std::error_code ec;
    return entry.is_regular_file(ec) && entry.path().extension() == extension;
  });
}

std::vector<std::string> subdirectories(const std::string& dir) {
  return sorted_names(dir, [](const fs::directory_entry& entry) {
    std::error_code ec;
    return entry.is_directory(ec);
  });
}

std::string stem(const std::string& name) { return fs::path(name).stem().string(); }

bool frame_number(const std::string& name, int& out) {
  const std::string digits = stem(name);
  if (digits.empty() || !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    return false;
  }
  return parse_number(digits, out);
}

}  // namespace otl::kitti::detail
