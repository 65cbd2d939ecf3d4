#pragma once
// Progress of a long replay on stderr.  On a terminal: one line redrawn with '\r' (a bar,
// frame i/N, frames/s, samples learned, tracks), at most every redraw_interval_us.
// Otherwise (a log file, CI): a plain line every log_every_frames frames and at the last
// frame.  The caller passes the time, so tests are exact; the stream is any FILE*.

#include <cstdint>
#include <cstdio>
#include <string>

namespace otl::report {

struct ProgressState {
  std::uint64_t frame = 0;            ///< frames done (1-based count)
  std::uint64_t total_frames = 0;     ///< 0 when unknown
  std::uint64_t samples_learned = 0;
  std::uint64_t tracks = 0;           ///< live tracks
};

struct ProgressConfig {
  bool terminal = false;                     ///< see ProgressReporter::for_stderr
  std::uint64_t log_every_frames = 100;      ///< non-terminal: a line every N frames (0: only the last)
  std::uint64_t redraw_interval_us = 100000; ///< terminal: at most 10 redraws a second
  std::uint32_t bar_width = 30;
};

class ProgressReporter {
 public:
  ProgressReporter(std::FILE* stream, const ProgressConfig& config);
  /// On stderr, terminal = isatty(fileno(stderr)).
  static ProgressReporter for_stderr(std::uint64_t log_every_frames = 100);

  /// Reports state at now_us (any monotonic microsecond clock; the first call starts it).
  void update(const ProgressState& state, std::uint64_t now_us);
  /// Redraws the final state if it was not shown, then ends the line (a newline).
  void finish(std::uint64_t now_us);

  /// The text update() prints for state (without '\r' / newline); frames/s from elapsed_us.
  std::string format(const ProgressState& state, std::uint64_t elapsed_us) const;
  std::uint64_t lines_written() const noexcept { return lines_; }

 private:
  void emit(const ProgressState& state, std::uint64_t now_us);
  std::FILE* stream_;
  ProgressConfig config_;
  bool started_ = false;
  bool finished_ = false;
  bool last_shown_ = true;
  std::uint64_t start_us_ = 0;
  std::uint64_t last_draw_us_ = 0;
  std::size_t last_width_ = 0;
  std::uint64_t lines_ = 0;
  ProgressState last_;
};

}  // namespace otl::report
