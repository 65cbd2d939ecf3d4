#include "otl/posix/file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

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
