#include <catch2/catch.hpp>

#include <cstdio>
#include <string>

#include "otl/report/progress.hpp"

using namespace otl::report;

namespace {

/// A temporary FILE* standing in for a non-terminal stderr; contents() is what was written.
class CapturedStream {
 public:
  CapturedStream() : file_(std::tmpfile()) { REQUIRE(file_ != nullptr); }
  ~CapturedStream() { std::fclose(file_); }
  CapturedStream(const CapturedStream&) = delete;
  CapturedStream& operator=(const CapturedStream&) = delete;
  std::FILE* get() const { return file_; }
  std::string contents() const {
    std::fflush(file_);
    std::rewind(file_);
    std::string out;
    for (int c = std::fgetc(file_); c != EOF; c = std::fgetc(file_)) out += static_cast<char>(c);
    std::fseek(file_, 0, SEEK_END);
    return out;
  }

 private:
  std::FILE* file_;
};

ProgressConfig terminal_config(bool terminal) {
  ProgressConfig c;
  c.terminal = terminal;
  return c;
}

ProgressState state(std::uint64_t frame, std::uint64_t total) {
  ProgressState s;
  s.frame = frame;
  s.total_frames = total;
  s.samples_learned = frame * 10;
  s.tracks = 3;
  return s;
}

}  // namespace

TEST_CASE("progress on a non-terminal: a log line every N frames and at the end", "[report][progress]") {
  CapturedStream f;
  ProgressConfig c = terminal_config(false);
  c.log_every_frames = 10;
  ProgressReporter progress(f.get(), c);
  for (std::uint64_t i = 1; i <= 25; ++i) progress.update(state(i, 25), (i - 1) * 100000);  // 10 frames/s
  progress.finish(2500000);
  CHECK(f.contents() ==
        "frame 10/25 ( 40%)  11.1 frames/s  samples 100  tracks 3\n"
        "frame 20/25 ( 80%)  10.5 frames/s  samples 200  tracks 3\n"
        "frame 25/25 (100%)  10.4 frames/s  samples 250  tracks 3\n");
  CHECK(progress.lines_written() == 3);
}

TEST_CASE("progress with an unknown total - finish shows the last state once", "[report][progress]") {
  CapturedStream f;
  ProgressConfig c = terminal_config(false);
  c.log_every_frames = 0;
  ProgressReporter progress(f.get(), c);
  progress.update(state(1, 0), 1000000);
  progress.update(state(7, 0), 3000000);
  CHECK(f.contents().empty());
  progress.finish(3000000);
  progress.finish(4000000);  // idempotent
  CHECK(f.contents() == "frame 7  3.5 frames/s  samples 70  tracks 3\n");
}

TEST_CASE("progress on a terminal: one bar redrawn with carriage returns throttled", "[report][progress]") {
  CapturedStream f;
  ProgressConfig c = terminal_config(true);
  c.bar_width = 10;
  c.redraw_interval_us = 100000;
  ProgressReporter progress(f.get(), c);
  for (std::uint64_t i = 1; i <= 100; ++i) progress.update(state(i, 100), i * 10000);  // 100 frames/s
  progress.finish(1000000);
  const std::string out = f.contents();
  std::size_t redraws = 0;
  for (char ch : out) redraws += ch == '\r' ? 1U : 0U;
  CHECK(redraws >= 10);
  CHECK(redraws <= 12);
  CHECK(out.find('\n') == out.size() - 1);  // one line: the newline comes from finish()
  CHECK(out.find("\r[#####.....] frame 51/100 ( 51%)") != std::string::npos);  // frames 1, 11, 21, ...: every 100 ms
  CHECK(out.find("\r[##########] frame 100/100 (100%)") != std::string::npos);
  CHECK(progress.format(state(3, 6), 1000000) == "[#####.....] frame 3/6 ( 50%)  3.0 frames/s  samples 30  tracks 3");
}

TEST_CASE("progress survives a clock that steps back and frames beyond the total", "[report][progress]") {
  CapturedStream f;
  ProgressConfig c = terminal_config(true);
  ProgressReporter progress(f.get(), c);
  progress.update(state(1, 2), 5000000);
  progress.update(state(5, 2), 1000000);
  progress.finish(0);
  const std::string out = f.contents();
  CHECK(out.find("frame 5/2 (250%)  0.0 frames/s") != std::string::npos);
  CHECK(out.back() == '\n');
}
