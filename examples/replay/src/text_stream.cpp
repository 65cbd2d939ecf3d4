#include "text_stream.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

namespace otl::replay::detail {
namespace {

/// The CRC-32 of the first `bytes` bytes of path (read through a fixed buffer); false when the
/// file cannot be read or is shorter.
bool crc_of_prefix(const std::string& path, std::uint64_t bytes, Crc32& crc, std::string& error) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    error = path + ": cannot open: " + std::strerror(errno);
    return false;
  }
  std::vector<std::uint8_t> buffer(64 * 1024);
  std::uint64_t left = bytes;
  while (left > 0) {
    const std::size_t want = left < buffer.size() ? static_cast<std::size_t>(left) : buffer.size();
    const ssize_t n = ::read(fd, buffer.data(), want);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      error = path + ": holds " + std::to_string(bytes - left) + " bytes, fewer than the " + std::to_string(bytes) +
              " the resume state records (the file was cut or replaced since the checkpoint; start the run again)";
      ::close(fd);
      return false;
    }
    crc.update(buffer.data(), static_cast<std::size_t>(n));
    left -= static_cast<std::uint64_t>(n);
  }
  ::close(fd);
  return true;
}

}  // namespace

void TextStream::name_files(const std::string& dir, const std::string& name) {
  final_ = (std::filesystem::path(dir) / name).string();
  stream_ = final_ + ".stream";
  bytes_ = 0;
  crc_.reset();
}

bool TextStream::start(const std::string& dir, const std::string& name, std::string& error) {
  name_files(dir, name);
  return file_.open(stream_, 0, error);
}

bool TextStream::resume(const std::string& dir, const std::string& name, const StreamMark& mark, std::string& error) {
  name_files(dir, name);
  std::error_code ec;
  // An interrupted run published its text; a killed one left the stream.  Never both: each
  // is renamed to the other.
  if (!std::filesystem::exists(stream_, ec) && std::filesystem::exists(final_, ec) &&
      !posix::rename_durably(final_, stream_, error)) {
    return false;
  }
  if (!std::filesystem::exists(stream_, ec)) {
    error = stream_ + ": missing (nor " + final_ + "): the run's " + name + " is gone; start the run again";
    return false;
  }
  if (!crc_of_prefix(stream_, mark.bytes, crc_, error)) return false;
  if (crc_.value() != mark.crc32) {
    char text[160];
    std::snprintf(text, sizeof(text), ": its first %llu bytes have CRC-32 %08x, the resume state records %08x",
                  static_cast<unsigned long long>(mark.bytes), crc_.value(), mark.crc32);
    error = stream_ + text + " (changed since the checkpoint; start the run again)";
    return false;
  }
  bytes_ = mark.bytes;
  return file_.open(stream_, mark.bytes, error);
}

bool TextStream::append(const std::string& text, std::string& error) {
  if (text.empty()) return true;
  if (!file_.append(text.data(), text.size(), error)) return false;
  crc_.update(text.data(), text.size());
  bytes_ += text.size();
  return true;
}

bool TextStream::publish(std::string& error) {
  return file_.close(error) && posix::rename_durably(stream_, final_, error);
}

}  // namespace otl::replay::detail
