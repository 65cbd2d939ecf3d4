#include "otl/posix/port.hpp"

#include <cstdio>
#include <cstdlib>
#include <ctime>

#include <sys/resource.h>

#include "otl/core/assert.hpp"

namespace otl::posix {

void print_and_abort(const char* file, int line, const char* expression) noexcept {
  std::fprintf(stderr, "%s:%d: check failed: %s\n", file, line, expression);
  std::fflush(stderr);
  std::abort();
}

void install() noexcept { otl::set_assert_handler(&print_and_abort); }

std::uint64_t monotonic_time_us() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000U + static_cast<std::uint64_t>(ts.tv_nsec) / 1000U;
}

long peak_rss_kb() noexcept {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return -1;
  return usage.ru_maxrss;
}

void log(LogLevel level, const char* message) noexcept {
  static const char* const kNames[] = {"debug", "info", "warning", "error"};
  std::fprintf(stderr, "[%s] %s\n", kNames[static_cast<int>(level)], message);
}

}  // namespace otl::posix
