#pragma once
// File helpers for host tools (never used by lib/).

#include <cstdint>
#include <string>
#include <vector>

namespace otl::posix {

/// Whole content of path into out.  False with error = "path: reason" on failure.
bool read_file(const std::string& path, std::vector<std::uint8_t>& out, std::string& error);

/// Writes data to path atomically: a temporary file in the same directory, fsync, rename
/// over path, fsync of the directory.  Either the old or the new content survives a crash
/// or a full disk; never a torn file.  False with error = "path: reason" on failure (the
/// old file is then untouched and the temporary removed).
bool write_file_atomic(const std::string& path, const void* data, std::size_t size, std::string& error);

}  // namespace otl::posix
