#include "otl/posix/file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace otl::posix {
namespace {

std::string describe(const std::string& path, const char* what) {
  return path + ": " + what + ": " + std::strerror(errno);
}

std::string directory_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

bool write_all(int fd, const std::uint8_t* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

bool read_file(const std::string& path, std::vector<std::uint8_t>& out, std::string& error) {
  out.clear();
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    error = describe(path, "cannot open");
    return false;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    error = path + ": not a regular file";
    ::close(fd);
    return false;
  }
  out.resize(static_cast<std::size_t>(st.st_size));
  std::size_t done = 0;
  while (done < out.size()) {
    const ssize_t n = ::read(fd, out.data() + done, out.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      error = n < 0 ? describe(path, "read failed") : path + ": file shrank while reading";
      ::close(fd);
      out.clear();
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
  return true;
}

namespace {

/// data into a fresh temporary beside path, fsynced; its name in temp.  False (and no
/// temporary left) on failure.
bool write_temporary(const std::string& path, const void* data, std::size_t size, std::string& temp,
                     std::string& error) {
  temp = path + ".tmp.XXXXXX";
  const int fd = ::mkstemp(temp.data());
  if (fd < 0) {
    error = describe(path, "cannot create temporary file");
    return false;
  }
  bool ok = write_all(fd, static_cast<const std::uint8_t*>(data), size) && ::fsync(fd) == 0;
  if (!ok) error = describe(path, "cannot write temporary file");
  if (::close(fd) != 0 && ok) {
    ok = false;
    error = describe(path, "cannot close temporary file");
  }
  if (!ok) {
    ::unlink(temp.c_str());
    return false;
  }
  ::chmod(temp.c_str(), 0644);
  return true;
}

void sync_directory_of(const std::string& path) {
  const int dir = ::open(directory_of(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

}  // namespace

bool write_files_atomic(const std::vector<FileContent>& files, std::string& error) {
  std::vector<std::string> temps;
  for (const FileContent& f : files) {
    std::string temp;
    if (!write_temporary(f.path, f.data, f.size, temp, error)) {
      for (const std::string& t : temps) ::unlink(t.c_str());
      return false;
    }
    temps.push_back(temp);
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (::rename(temps[i].c_str(), files[i].path.c_str()) != 0) {
      error = describe(files[i].path, "cannot rename temporary file into place");
      for (std::size_t j = i; j < temps.size(); ++j) ::unlink(temps[j].c_str());
      return false;
    }
    sync_directory_of(files[i].path);
  }
  error.clear();
  return true;
}

bool rename_durably(const std::string& from, const std::string& to, std::string& error) {
  if (::rename(from.c_str(), to.c_str()) != 0) {
    error = describe(to, ("cannot rename " + from + " to it").c_str());
    return false;
  }
  sync_directory_of(to);
  return true;
}

bool copy_file_atomic(const std::string& src, const std::string& dst, std::string& error) {
  const int in = ::open(src.c_str(), O_RDONLY | O_CLOEXEC);
  if (in < 0) {
    error = describe(src, "cannot open");
    return false;
  }
  std::string temp = dst + ".tmp.XXXXXX";
  const int out = ::mkstemp(temp.data());
  if (out < 0) {
    error = describe(dst, "cannot create temporary file");
    ::close(in);
    return false;
  }
  std::vector<std::uint8_t> buffer(64 * 1024);
  bool ok = true;
  for (;;) {
    const ssize_t n = ::read(in, buffer.data(), buffer.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      error = describe(src, "read failed");
      ok = false;
      break;
    }
    if (n == 0) break;
    if (!write_all(out, buffer.data(), static_cast<std::size_t>(n))) {
      error = describe(dst, "cannot write temporary file");
      ok = false;
      break;
    }
  }
  ::close(in);
  if (ok && ::fsync(out) != 0) {
    error = describe(dst, "cannot write temporary file");
    ok = false;
  }
  if (::close(out) != 0 && ok) {
    error = describe(dst, "cannot close temporary file");
    ok = false;
  }
  if (ok) ::chmod(temp.c_str(), 0644);
  if (ok && ::rename(temp.c_str(), dst.c_str()) != 0) {
    error = describe(dst, "cannot rename temporary file into place");
    ok = false;
  }
  if (!ok) {
    ::unlink(temp.c_str());
    return false;
  }
  sync_directory_of(dst);
  error.clear();
  return true;
}

AppendFile::~AppendFile() {
  if (fd_ >= 0) ::close(fd_);
}

bool AppendFile::open(const std::string& path, std::uint64_t keep_bytes, std::string& error) {
  std::string ignored;
  if (fd_ >= 0) close(ignored);
  path_ = path;
  failed_.clear();
  buffer_.clear();
  buffer_.reserve(kBufferBytes);
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    error = describe(path, "cannot open for writing");
    return false;
  }
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    error = path + ": not a regular file";
  } else if (static_cast<std::uint64_t>(st.st_size) < keep_bytes) {
    error = path + ": holds " + std::to_string(st.st_size) + " bytes, fewer than the " + std::to_string(keep_bytes) +
            " expected";
  } else if (::ftruncate(fd_, static_cast<off_t>(keep_bytes)) != 0 ||
             ::lseek(fd_, static_cast<off_t>(keep_bytes), SEEK_SET) < 0) {
    error = describe(path, "cannot cut to its expected length");
  } else {
    return true;
  }
  ::close(fd_);
  fd_ = -1;
  return false;
}

bool AppendFile::drain(std::string& error) {
  if (!failed_.empty()) {
    error = failed_;
    return false;
  }
  if (fd_ < 0) {
    error = path_ + ": not open";
    return false;
  }
  if (!write_all(fd_, buffer_.data(), buffer_.size())) {
    failed_ = describe(path_, "write failed");
    error = failed_;
    return false;
  }
  buffer_.clear();
  return true;
}

bool AppendFile::append(const void* data, std::size_t size, std::string& error) {
  const auto* bytes = static_cast<const std::uint8_t*>(data);
  while (size > 0) {
    if (buffer_.size() == kBufferBytes && !drain(error)) return false;
    const std::size_t n = std::min(size, kBufferBytes - buffer_.size());
    buffer_.insert(buffer_.end(), bytes, bytes + n);
    bytes += n;
    size -= n;
  }
  if (!failed_.empty()) {
    error = failed_;
    return false;
  }
  return true;
}

bool AppendFile::sync(std::string& error) {
  if (!drain(error)) return false;
  if (::fsync(fd_) != 0) {
    failed_ = describe(path_, "fsync failed");
    error = failed_;
    return false;
  }
  return true;
}

bool AppendFile::close(std::string& error) {
  const bool ok = sync(error);
  if (fd_ >= 0 && ::close(fd_) != 0 && ok) {
    error = describe(path_, "close failed");
    fd_ = -1;
    return false;
  }
  fd_ = -1;
  return ok;
}

bool check_writable(const std::string& path, std::string& error) {
  std::string temp;
  if (!write_temporary(path, "", 0, temp, error)) return false;
  ::unlink(temp.c_str());
  error.clear();
  return true;
}

bool write_file_atomic(const std::string& path, const void* data, std::size_t size, std::string& error) {
  return write_files_atomic({FileContent{path, data, size}}, error);
}

}  // namespace otl::posix
