#include "otl/report/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cinttypes>

namespace otl::report {

ProgressReporter::ProgressReporter(std::FILE* stream, const ProgressConfig& config)
    : stream_(stream), config_(config) {}

ProgressReporter ProgressReporter::for_stderr(std::uint64_t log_every_frames) {
  ProgressConfig c;
  c.terminal = isatty(fileno(stderr)) == 1;
  c.log_every_frames = log_every_frames;
  return ProgressReporter(stderr, c);
}

std::string ProgressReporter::format(const ProgressState& s, std::uint64_t elapsed_us) const {
  const double seconds = static_cast<double>(elapsed_us) * 1e-6;
  const double rate = seconds > 0.0 ? static_cast<double>(s.frame) / seconds : 0.0;
  std::string out;
  char buffer[160];
  if (config_.terminal && s.total_frames > 0) {
    const std::uint64_t done = std::min(s.frame, s.total_frames);
    const auto filled = static_cast<std::size_t>(done * config_.bar_width / s.total_frames);
    out = "[" + std::string(filled, '#') + std::string(config_.bar_width - filled, '.') + "] ";
  }
  if (s.total_frames > 0) {
    std::snprintf(buffer, sizeof buffer, "frame %" PRIu64 "/%" PRIu64 " (%3.0f%%)", s.frame, s.total_frames,
                  100.0 * static_cast<double>(s.frame) / static_cast<double>(s.total_frames));
  } else {
    std::snprintf(buffer, sizeof buffer, "frame %" PRIu64, s.frame);
  }
  out += buffer;
  std::snprintf(buffer, sizeof buffer, "  %.1f frames/s  samples %" PRIu64 "  tracks %" PRIu64, rate,
                s.samples_learned, s.tracks);
  return out + buffer;
}

void ProgressReporter::emit(const ProgressState& state, std::uint64_t now_us) {
  const std::string text = format(state, now_us - start_us_);
  if (config_.terminal) {
    // Pad over the rest of a longer previous line.
    const std::size_t pad = last_width_ > text.size() ? last_width_ - text.size() : 0;
    std::fprintf(stream_, "\r%s%*s", text.c_str(), static_cast<int>(pad), "");
    last_width_ = text.size();
  } else {
    std::fprintf(stream_, "%s\n", text.c_str());
    ++lines_;
  }
  std::fflush(stream_);
  last_draw_us_ = now_us;
  last_shown_ = true;
}

void ProgressReporter::update(const ProgressState& state, std::uint64_t now_us) {
  if (!started_) {
    started_ = true;
    start_us_ = now_us;
    last_draw_us_ = now_us;
  }
  if (now_us < start_us_) now_us = start_us_;  // a clock that stepped back is not a negative rate
  last_ = state;
  last_shown_ = false;
  const bool last_frame = state.total_frames > 0 && state.frame >= state.total_frames;
  bool due = false;
  if (config_.terminal) {
    due = last_frame || state.frame <= 1 || now_us - last_draw_us_ >= config_.redraw_interval_us;
  } else {
    due = last_frame || (config_.log_every_frames > 0 && state.frame % config_.log_every_frames == 0);
  }
  if (due) emit(state, now_us);
}

void ProgressReporter::finish(std::uint64_t now_us) {
  if (finished_) return;
  finished_ = true;
  if (started_ && !last_shown_) emit(last_, now_us < start_us_ ? start_us_ : now_us);
  if (config_.terminal && started_) {
    std::fputc('\n', stream_);
    ++lines_;
    std::fflush(stream_);
  }
}

}  // namespace otl::report
