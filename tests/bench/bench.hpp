#pragma once
// Tiny benchmark support: median and spread of repeated timed runs, and a ratio against
// a baseline measured in the same run (the build machines are shared and noisy, so only
// same-run ratios are comparable between runs).  Each bench program is one
// tests/bench/bench_<hot path>.cpp; `--smoke` runs every case once (ctest does that so the
// programs keep working), `--repeat N` sets the repetitions.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

namespace otl::bench {

struct Options {
  int repeat = 50;
  bool smoke = false;
};

inline Options parse_options(int argc, char** argv) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--smoke") == 0) {
      options.smoke = true;
      options.repeat = 1;
    } else if (std::strcmp(argv[i], "--repeat") == 0 && i + 1 < argc) {
      options.repeat = std::max(1, std::atoi(argv[++i]));
    } else {
      std::fprintf(stderr, "usage: %s [--repeat N] [--smoke]\n", argv[0]);
      std::exit(2);
    }
  }
  return options;
}

/// Thread CPU time in microseconds (the shared machine preempts us; wall time would count
/// other processes' slices).
inline double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) / 1e3;
}

/// The upper median (the element at size / 2 after sorting); 0 for none.
inline double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

struct Timing {
  double median_us = 0.0;
  double p10_us = 0.0;
  double p90_us = 0.0;
};

/// Runs fn() `repeat` times (after one warm-up run) and returns the spread of wall times.
template <class Fn>
Timing time_runs(int repeat, Fn&& fn) {
  fn();
  std::vector<double> us;
  us.reserve(static_cast<std::size_t>(repeat));
  for (int i = 0; i < repeat; ++i) {
    const auto start = std::chrono::steady_clock::now();
    fn();
    const auto stop = std::chrono::steady_clock::now();
    us.push_back(std::chrono::duration<double, std::micro>(stop - start).count());
  }
  std::sort(us.begin(), us.end());
  const auto at = [&](double q) { return us[static_cast<std::size_t>(q * static_cast<double>(us.size() - 1))]; };
  return Timing{at(0.5), at(0.1), at(0.9)};
}

/// One result row: name, median, p10..p90, and the ratio to baseline when given.
inline void report(const std::string& name, const Timing& t, const Timing* baseline = nullptr) {
  std::printf("%-48s median %10.2f us  (p10 %10.2f, p90 %10.2f)", name.c_str(), t.median_us, t.p10_us, t.p90_us);
  if (baseline != nullptr && baseline->median_us > 0.0) std::printf("  x%.3f of baseline", t.median_us / baseline->median_us);
  std::printf("\n");
}

}  // namespace otl::bench
