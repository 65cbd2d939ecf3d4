#pragma once
// Directory helpers over std::filesystem that never throw (private to otl_kitti).

#include <string>
#include <vector>

#include "otl/kitti/error.hpp"

namespace otl::kitti::detail {

bool is_directory(const std::string& path);
bool is_regular_file(const std::string& path);
/// path + "/" + name.
std::string join(const std::string& path, const std::string& name);

/// Names of the regular files in dir ending in extension (".bin"), sorted; empty on error.
std::vector<std::string> files_with_extension(const std::string& dir, const std::string& extension);
/// Names of the subdirectories of dir, sorted; empty on error.
std::vector<std::string> subdirectories(const std::string& dir);
/// The last component of dir, ignoring a trailing '/' ("a/b/" -> "b").
std::string directory_name(const std::string& dir);
/// The parent of dir, ignoring a trailing '/' ("a/b/" -> "a").
std::string parent_directory(const std::string& dir);
/// name without its extension ("000100.bin" -> "000100").
std::string stem(const std::string& name);

/// The frame number of a file name made of digits and an extension ("000100.bin" -> 100).
bool frame_number(const std::string& name, int& out);

}  // namespace otl::kitti::detail
