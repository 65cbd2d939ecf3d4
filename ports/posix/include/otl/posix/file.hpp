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

/// rename(from, to), then an fsync of to's directory: the new name survives a crash.  False
/// with error = "to: reason".
bool rename_durably(const std::string& from, const std::string& to, std::string& error);

/// Copies the file src to dst atomically (a temporary beside dst, fsync, rename) through a
/// fixed 64 KiB buffer: memory does not grow with the file.  False with error = "path:
/// reason" (dst then untouched, the temporary removed).
bool copy_file_atomic(const std::string& src, const std::string& dst, std::string& error);

/// A file grown by appends through a fixed buffer (a run's samples.libsvm while it is being
/// written): memory stays bounded whatever the file's size.  Errors are sticky: after the
/// first failed write every call fails with the same "path: reason".
class AppendFile {
 public:
  AppendFile() = default;
  ~AppendFile();
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;

  /// Opens path for appending after its first `keep_bytes` bytes (the rest is cut off; 0 and
  /// no file: a new empty file).  False when path is shorter than keep_bytes.
  bool open(const std::string& path, std::uint64_t keep_bytes, std::string& error);
  bool append(const void* data, std::size_t size, std::string& error);
  /// Writes the buffer out and fsyncs the file: everything appended so far is on disk.
  bool sync(std::string& error);
  /// sync(), then closes (open() may be called again).
  bool close(std::string& error);
  bool is_open() const noexcept { return fd_ >= 0; }
  const std::string& path() const noexcept { return path_; }

 private:
  bool drain(std::string& error);
  static constexpr std::size_t kBufferBytes = 64 * 1024;
  int fd_ = -1;
  std::string path_;
  std::vector<std::uint8_t> buffer_;
  std::string failed_;  ///< the first error, sticky
};

/// Whether a file can be created in path's directory (a probe file, removed again): lets a
/// command refuse an unwritable output before its work.  False with error = "path: reason".
bool check_writable(const std::string& path, std::string& error);

}  // namespace otl::posix
