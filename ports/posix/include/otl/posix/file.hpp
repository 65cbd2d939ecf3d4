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

/// One file of write_files_atomic().
struct FileContent {
  std::string path;
  const void* data = nullptr;
  std::size_t size = 0;
};

/// Writes several files that belong together (a model and its checkpoint) all or nothing:
/// every file is written and fsynced to a temporary beside it first; only when all of them
/// succeeded are they renamed into place.  A failed write leaves every old file untouched
/// and removes the temporaries.  False with error = "path: reason".
bool write_files_atomic(const std::vector<FileContent>& files, std::string& error);

/// Whether a file can be created in path's directory (a probe file, removed again): lets a
/// command refuse an unwritable output before its work.  False with error = "path: reason".
bool check_writable(const std::string& path, std::string& error);

}  // namespace otl::posix
