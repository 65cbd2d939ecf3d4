#pragma once
// POSIX port: what a host tool or an embedded-Linux process links to run otl.

#include <cstdint>

namespace otl::posix {

/// Installs the POSIX assert handler: prints "file:line: check failed: expr" on stderr and
/// aborts.  Call once at the start of main().
void install() noexcept;

/// The handler install() sets, for callers that chain their own.
void print_and_abort(const char* file, int line, const char* expression) noexcept;

/// Monotonic clock in microseconds (CLOCK_MONOTONIC), for timing and logs.
std::uint64_t monotonic_time_us() noexcept;

/// Peak resident set size of this process in kB (getrusage ru_maxrss; Linux counts kB),
/// or -1 when the OS does not tell.  The replay reports it as its fixed-memory evidence.
long peak_rss_kb() noexcept;

enum class LogLevel { debug, info, warning, error };
/// Writes "[level] message" and a newline to stderr.
void log(LogLevel level, const char* message) noexcept;

}  // namespace otl::posix
