// The whole per-frame system (issue 8's speed bar: one frame, preprocessing through
// learning, <= 5 ms median on one host core): Pipeline::step on the 30 real sweeps of KITTI
// tracking 0000 (frames 100..129) with the paper preset, full wiring, the YOLOv8
// yolov8s_coco_filtered detections and the oxts ego poses.  Every file is read before any
// timing.  Each repetition replays the 30 frames through a fresh pipeline (re-initialised
// in the same arena), so every repetition sees the same forest state at the same frame and
// the per-frame distribution is over identical work; continuing to learn across
// repetitions would need the timestamps and poses rewound, which the tracker refuses.
// Every repetition runs once under the wall clock and once under the thread CPU clock (the
// shared machine preempts us: wall times then include other processes' slices).  Baseline
// in the same run: a memcpy of the frame's points plus one pass over them.  Then: the
// forest at the end, a result fingerprint (what a speed change must not move), the
// Preprocessor's steps switched on one by one, Pipeline::required_bytes and peak RSS.
// docs/benchmarks.md § pipeline.  `--smoke` (ctest): 3 frames, one repetition.  SKIPs
// without the data.
#include <algorithm>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "bench.hpp"
#include "otl/cluster/preprocess.hpp"
#include "otl/kitti/label_input.hpp"
#include "otl/orf/format_version.hpp"
#include "otl/kitti/velodyne.hpp"
#include "otl/pipeline/pipeline.hpp"
#include "otl/posix/port.hpp"
#include "otl/replay/source.hpp"

using namespace otl;

namespace {

volatile float g_sink = 0.0F;

/// One frame with everything step() needs, in memory.
struct LoadedFrame {
  std::vector<PointXYZI> points;
  std::vector<label::Detection2D> detections;
  label::CameraModel camera;
  double timestamp_s = 0.0;
  std::uint32_t index = 0;
  const RigidTransform* pose = nullptr;
};

/// frames consecutive frames from the first one numbered first_index or later.
std::vector<LoadedFrame> load(const replay::Source& source, int first_index, std::size_t frames) {
  std::size_t first = 0;
  while (first < source.sequence.frames.size() && source.sequence.frames[first].index < first_index) ++first;
  std::vector<LoadedFrame> out(std::min(frames, source.sequence.frames.size() - first));
  for (std::size_t k = 0; k < out.size(); ++k) {
    const std::size_t i = first + k;
    LoadedFrame& o = out[k];
    const kitti::Frame& f = source.sequence.frames[i];
    auto cloud = kitti::read_velodyne(f.cloud_path);
    if (!cloud) {
      std::fprintf(stderr, "%s\n", cloud.error().message.c_str());
      std::exit(1);
    }
    o.points = cloud.take().points;
    o.detections = kitti::to_label_detections(f.detections);
    o.camera = replay::camera_of(f);
    o.timestamp_s = f.timestamp_s;
    o.index = static_cast<std::uint32_t>(f.index);
    o.pose = source.poses.empty() ? nullptr : &source.poses[i];
  }
  return out;
}

pipeline::Frame view_of(const LoadedFrame& f) {
  pipeline::Frame frame;
  frame.points = PointView(f.points.data(), f.points.size());
  frame.timestamp_s = f.timestamp_s;
  frame.index = f.index;
  frame.sensor_to_world = f.pose;
  frame.detections = Span<const label::Detection2D>(f.detections.data(), f.detections.size());
  frame.camera = &f.camera;
  return frame;
}

/// Median and p99 of a set of per-frame samples (microseconds).
struct Spread {
  double median_us = 0.0;
  double p99_us = 0.0;
};

Spread spread_of(std::vector<double> us) {
  if (us.empty()) return {};
  std::sort(us.begin(), us.end());
  const auto at = [&](double q) { return us[static_cast<std::size_t>(q * static_cast<double>(us.size() - 1) + 0.5)]; };
  return Spread{at(0.5), at(0.99)};
}

/// Thread CPU time in microseconds: what the step costs when the shared machine preempts us
/// (wall times then include other processes' slices; CPU times do not).
std::uint64_t thread_cpu_us() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000U + static_cast<std::uint64_t>(ts.tv_nsec) / 1000U;
}

struct Clock {
  const char* name;
  pipeline::ClockUs now;
};
const Clock kClocks[] = {{"wall", posix::monotonic_time_us}, {"cpu", thread_cpu_us}};
constexpr std::size_t kClockCount = sizeof(kClocks) / sizeof(kClocks[0]);

/// Per-frame samples of the measured replays with one clock: the outer time of step(), its
/// StageTimes, and the baseline on the same frame right before it.
struct Samples {
  std::vector<double> step_us;
  std::vector<double> stage_us[pipeline::StageTimes::kCount];
  std::vector<double> baseline_us;
};

/// memcpy of the frame's points into scratch, then one pass over the copy.
void baseline(const LoadedFrame& f, std::vector<PointXYZI>& scratch) {
  std::memcpy(scratch.data(), f.points.data(), f.points.size() * sizeof(PointXYZI));
  float s = 0.0F;
  for (std::size_t i = 0; i < f.points.size(); ++i) s += scratch[i].x * scratch[i].x + scratch[i].y * scratch[i].y;
  g_sink = s;
}

struct Bench {
  pipeline::PipelineConfig config = pipeline::PipelineConfig::paper();
  std::size_t bytes = pipeline::Pipeline::required_bytes(config);
  std::unique_ptr<unsigned char[]> buffer{new unsigned char[bytes]};
  std::unique_ptr<pipeline::Pipeline> pipeline;
  std::vector<PointXYZI> scratch;

  /// A fresh pipeline in the same arena timed by clock, then the frames in order; samples
  /// when given.
  void replay(const std::vector<LoadedFrame>& frames, const Clock& clock, Samples* samples) {
    pipeline = std::make_unique<pipeline::Pipeline>();
    Arena arena(buffer.get(), bytes);
    if (pipeline->init(config, arena, clock.now) != Status::ok) {
      std::fprintf(stderr, "pipeline init failed\n");
      std::exit(1);
    }
    for (const LoadedFrame& f : frames) {
      const std::uint64_t t0 = clock.now();
      baseline(f, scratch);
      const std::uint64_t t1 = clock.now();
      const Status s = pipeline->step(view_of(f));
      const std::uint64_t t2 = clock.now();
      if (s != Status::ok && s != Status::capacity_exceeded) {
        std::fprintf(stderr, "frame %u: step failed (status %d)\n", f.index, static_cast<int>(s));
        std::exit(1);
      }
      if (samples == nullptr) continue;
      samples->baseline_us.push_back(static_cast<double>(t1 - t0));
      samples->step_us.push_back(static_cast<double>(t2 - t1));
      for (std::size_t k = 0; k < pipeline::StageTimes::kCount; ++k) {
        samples->stage_us[k].push_back(static_cast<double>(pipeline->times().us[k]));
      }
    }
  }
};

/// One table row: median and p99 under each clock, and the wall median's ratio to the
/// wall baseline.
void print_row(const char* name, const std::vector<double>* per_clock[kClockCount], const Spread base[kClockCount]) {
  std::printf("  %-28s", name);
  for (std::size_t c = 0; c < kClockCount; ++c) {
    const Spread s = spread_of(*per_clock[c]);
    std::printf("  %s %8.0f / %8.0f us", kClocks[c].name, s.median_us, s.p99_us);
  }
  std::printf("  x%.1f\n", spread_of(*per_clock[0]).median_us / base[0].median_us);
}

void print_forest(const orf::Forest& forest) {
  std::uint64_t nodes = 0;
  std::uint64_t leaves = 0;
  std::uint32_t depth = 0;
  for (std::size_t t = 0; t < forest.config().num_trees; ++t) {
    const orf::TreeInfo info = forest.tree_info(t);
    nodes += info.node_count;
    leaves += info.leaf_count;
    depth = std::max(depth, info.depth);
  }
  std::printf("learned forest at the end: %llu samples, %u trees, %llu nodes (%llu leaves, %llu splits), max depth %u, "
              "compact model %zu bytes\n",
              static_cast<unsigned long long>(forest.stats().samples_learned), forest.config().num_trees,
              static_cast<unsigned long long>(nodes), static_cast<unsigned long long>(leaves),
              static_cast<unsigned long long>(forest.stats().splits), depth, forest.compact_model_bytes());
}

/// What a speed change must leave alone: the content fingerprint of the final compact model
/// (CRC-32 of its bytes after the header, without the trailing CRC: independent of the
/// format's header and the writer's release stamp, docs/model-format.md) and the run's
/// counters (the same in every repetition: a fresh pipeline each time).
void print_fingerprint(const pipeline::Pipeline& p) {
  std::vector<std::uint8_t> model(p.compact_model_bytes());
  std::size_t written = 0;
  if (p.write_compact_model(ByteSpan(model.data(), model.size()), written) != Status::ok) {
    std::fprintf(stderr, "write_compact_model failed\n");
    std::exit(1);
  }
  const pipeline::RunCounters& c = p.counters();
  std::printf("result fingerprint: compact model content crc32 %08x, %llu clusters, %llu samples emitted, %llu kept\n",
              orf::content_fingerprint(ConstByteSpan(model.data(), written)), static_cast<unsigned long long>(c.clusters),
              static_cast<unsigned long long>(c.samples_emitted), static_cast<unsigned long long>(c.samples_kept));
}

/// One Preprocessor with its own arena and output cloud.
struct PreprocessRunner {
  std::vector<unsigned char> buffer;
  cluster::Preprocessor pre;
  BoundedVector<PointXYZI> out;
  std::vector<double> us;
  std::size_t kept = 0;

  explicit PreprocessRunner(const cluster::PreprocessConfig& config)
      : buffer(cluster::Preprocessor::required_bytes(config) + Arena::bytes_for<PointXYZI>(config.max_input_points)) {
    Arena arena(buffer.data(), buffer.size());
    if (pre.init(config, arena) != Status::ok || out.init(arena, config.max_input_points) != Status::ok) {
      std::fprintf(stderr, "preprocessor init failed\n");
      std::exit(1);
    }
  }
  void run(const LoadedFrame& f, bool record) {
    const std::uint64_t start = thread_cpu_us();
    pre.run(PointView(f.points.data(), f.points.size()), out, Span<std::uint32_t>());
    if (!record) return;
    us.push_back(static_cast<double>(thread_cpu_us() - start));
    kept += out.size();
  }
};

/// Where the preprocessing time goes: the Preprocessor alone with its steps switched on one
/// after another (each row includes the ones above it), all variants on the same frame one
/// after the other (so load changes hit them alike), median thread CPU time over frames x
/// repetitions, and the points left after each.
void preprocess_breakdown(const std::vector<LoadedFrame>& frames, int repeat, const Spread& base) {
  const char* const names[] = {"crop (range 2..100 m)", "+ voxel grid 0.1 m", "+ z clip", "+ RANSAC ground, 100 it",
                               "+ least-squares refit (paper)"};
  cluster::PreprocessConfig config = cluster::PreprocessConfig::paper();
  config.voxel_grid = config.z_clip = config.remove_ground = config.ground_refine = false;
  bool* const switches[] = {nullptr, &config.voxel_grid, &config.z_clip, &config.remove_ground, &config.ground_refine};
  std::vector<std::unique_ptr<PreprocessRunner>> runners;
  for (bool* on : switches) {
    if (on != nullptr) *on = true;
    runners.push_back(std::make_unique<PreprocessRunner>(config));
  }
  for (int r = 0; r <= repeat; ++r) {  // r == 0: warm-up
    for (const LoadedFrame& f : frames) {
      for (auto& runner : runners) runner->run(f, r > 0);
    }
  }
  std::printf("preprocessing alone, steps added one by one (thread CPU time; x = of the cpu baseline):\n");
  for (std::size_t i = 0; i < runners.size(); ++i) {
    const PreprocessRunner& runner = *runners[i];
    const double median = spread_of(runner.us).median_us;
    std::printf("  %-30s median %9.1f us  x%.1f of baseline, %zu points left on average\n", names[i], median,
                median / base.median_us, runner.kept / runner.us.size());
  }
}

}  // namespace

constexpr int kFirstFrame = 100;

int main(int argc, char** argv) {
  posix::install();
  bench::Options options = bench::parse_options(argc, argv);
  const char* env = std::getenv("OTL_DATA_DIR");
  const std::string root = env != nullptr ? env : OTL_DEFAULT_DATA_DIR;
  // The YOLOv8 detections and frames 100..129 the recorded numbers were measured on.
  replay::SourceOptions source_options;
  source_options.detector = "yolov8s_coco_filtered";
  auto source = replay::open_source(root, source_options);
  if (!source) {
    std::printf("SKIP: no KITTI tracking 0000 under %s (%s)\n", root.c_str(), source.error().message.c_str());
    return 0;
  }
  if (source.value().detector != "yolov8s_coco_filtered" || source.value().poses.empty()) {
    std::printf("SKIP: %s has no yolov8s_coco_filtered detections or no oxts poses\n", root.c_str());
    return 0;
  }
  const std::vector<LoadedFrame> frames = load(source.value(), kFirstFrame, options.smoke ? 3 : 30);
  std::size_t max_points = 0;
  std::size_t total_points = 0;
  for (const LoadedFrame& f : frames) {
    max_points = std::max(max_points, f.points.size());
    total_points += f.points.size();
  }
  const long rss_loaded_kb = posix::peak_rss_kb();

  Bench bench;
  bench.scratch.resize(max_points);
  bench.replay(frames, kClocks[0], nullptr);  // warm-up: caches, page faults of the arena
  Samples samples[kClockCount];
  for (int r = 0; r < options.repeat; ++r) {
    for (std::size_t c = 0; c < kClockCount; ++c) bench.replay(frames, kClocks[c], &samples[c]);
  }
  const long rss_replayed_kb = posix::peak_rss_kb();  // before the breakdown's own arenas

  Spread base[kClockCount];
  for (std::size_t c = 0; c < kClockCount; ++c) base[c] = spread_of(samples[c].baseline_us);
  std::printf("KITTI tracking 0000 frames %u..%u (%zu frames, %zu points on average), paper preset, full wiring, %s, "
              "oxts poses; %d repetitions x %zu frames per clock, fresh pipeline per repetition\n",
              frames.front().index, frames.back().index, frames.size(), total_points / frames.size(),
              source.value().detector.c_str(), options.repeat, frames.size());
  std::printf("  %-28s  per frame: median / p99 under each clock; x = wall median / wall baseline median\n", "");
  const std::vector<double>* rows[kClockCount];
  for (std::size_t c = 0; c < kClockCount; ++c) rows[c] = &samples[c].baseline_us;
  print_row("memcpy + one pass (baseline)", rows, base);
  for (std::size_t c = 0; c < kClockCount; ++c) rows[c] = &samples[c].step_us;
  print_row("step (outside)", rows, base);
  for (std::size_t k = 0; k < pipeline::StageTimes::kCount; ++k) {
    for (std::size_t c = 0; c < kClockCount; ++c) rows[c] = &samples[c].stage_us[k];
    print_row(pipeline::stage_name(k), rows, base);
  }
  std::printf("frames per second at the median step: %.0f (wall), %.0f (cpu)\n",
              1e6 / spread_of(samples[0].step_us).median_us, 1e6 / spread_of(samples[1].step_us).median_us);
  print_forest(bench.pipeline->forest());
  print_fingerprint(*bench.pipeline);
  std::printf("samples learned per class (car/pedestrian/cyclist): %llu / %llu / %llu; clusters per frame: %.1f\n",
              static_cast<unsigned long long>(bench.pipeline->counters().samples_learned[0]),
              static_cast<unsigned long long>(bench.pipeline->counters().samples_learned[1]),
              static_cast<unsigned long long>(bench.pipeline->counters().samples_learned[2]),
              static_cast<double>(bench.pipeline->counters().clusters) / static_cast<double>(frames.size()));
  preprocess_breakdown(frames, options.smoke ? 1 : std::max(1, options.repeat / 5), base[1]);
  std::printf("Pipeline::required_bytes %zu (%.1f MiB); peak RSS %ld kB after reading the frames, %ld kB after "
              "the replays\n",
              bench.bytes, static_cast<double>(bench.bytes) / (1024.0 * 1024.0), rss_loaded_kb, rss_replayed_kb);
  return 0;
}
