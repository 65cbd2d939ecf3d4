// The segmentor's preprocessing (Preprocessor, paper preset) on the shared real KITTI
// sweeps: tracking 0000 frames 100..129 (~120 k points each) and object 000002.  Each timed
// run processes every frame once; the times reported are per frame.  Baseline, same run: a
// copy of the input into the output buffer plus one pass over the points (the memory traffic
// any preprocessing must pay).  The chain is also timed cumulatively, step by step (drops
// only, + range crop, + voxel grid, + z clip, + RANSAC ground), to show where the time goes.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "bench.hpp"
#include "otl/cluster/preprocess.hpp"
#include "otl/kitti/velodyne.hpp"

using namespace otl;
using namespace otl::cluster;

namespace {

volatile float g_sink = 0.0F;

using Frames = std::vector<std::vector<PointXYZI>>;

bool read_frame(const std::string& path, Frames& frames) {
  auto cloud = kitti::read_velodyne(path);
  if (!cloud) return false;
  frames.push_back(cloud.take().points);
  return true;
}

/// One Preprocessor with its arena and output buffer.
struct Runner {
  std::unique_ptr<unsigned char[]> buffer;
  std::size_t bytes = 0;
  std::unique_ptr<Arena> arena;
  Preprocessor pre;
  BoundedVector<PointXYZI> out;
  explicit Runner(const PreprocessConfig& config) {
    bytes = Preprocessor::required_bytes(config) + Arena::bytes_for<PointXYZI>(config.max_input_points);
    buffer.reset(new unsigned char[bytes]);
    arena = std::make_unique<Arena>(buffer.get(), bytes);
    if (pre.init(config, *arena) != Status::ok || out.init(*arena, config.max_input_points) != Status::ok) {
      std::fprintf(stderr, "init failed\n");
      std::exit(1);
    }
  }
  void run(const std::vector<PointXYZI>& points) {
    pre.run(PointView(points.data(), points.size()), out, Span<std::uint32_t>());
  }
};

bench::Timing per_frame(bench::Timing t, std::size_t frames) {
  const auto n = static_cast<double>(frames);
  return bench::Timing{t.median_us / n, t.p10_us / n, t.p90_us / n};
}

/// Copy into a bounded buffer + one pass: the floor any preprocessing pays.
bench::Timing time_baseline(const Frames& frames, int repeat, std::uint32_t capacity) {
  std::vector<unsigned char> buffer(Arena::bytes_for<PointXYZI>(capacity));
  Arena arena(buffer.data(), buffer.size());
  BoundedVector<PointXYZI> copy;
  copy.init(arena, capacity);
  const auto t = bench::time_runs(repeat, [&] {
    float s = 0.0F;
    for (const auto& frame : frames) {
      copy.clear();
      for (const auto& p : frame) copy.push_back(p);
      for (const auto& p : copy) s += p.x * p.x + p.y * p.y;
    }
    g_sink = s;
  });
  return per_frame(t, frames.size());
}

struct Step {
  const char* name;
  bool range, voxel, clip, ground;
};

void bench_frames(const std::string& name, const Frames& frames, const bench::Options& options) {
  const PreprocessConfig paper = PreprocessConfig::paper();
  const bench::Timing baseline = time_baseline(frames, options.repeat, paper.max_input_points);
  Runner chain(paper);
  const bench::Timing full =
      per_frame(bench::time_runs(options.repeat, [&] { for (const auto& f : frames) chain.run(f); }), frames.size());
  const PreprocessStats& s = chain.pre.stats();
  std::printf("%s: %zu frames; last frame %u points -> crop %u -> voxels %u -> z clip %u -> ground %u -> %u out\n",
              name.c_str(), frames.size(), s.input_points,
              s.input_points - s.non_finite_points - s.zero_range_points - s.out_of_range_points - s.range_cropped,
              s.input_points - s.non_finite_points - s.zero_range_points - s.out_of_range_points - s.range_cropped -
                  s.voxel_merged,
              s.output_points + s.ground_points, s.ground_points, s.output_points);
  std::printf("  preprocessor arena %.1f MiB\n", static_cast<double>(chain.bytes) / (1024.0 * 1024.0));
  bench::report(name + ": copy + one pass (baseline)", baseline);
  bench::report(name + ": paper chain", full, &baseline);
  if (options.smoke) return;
  const Step steps[] = {{"  drops only", false, false, false, false},
                        {"  + range crop", true, false, false, false},
                        {"  + voxel grid", true, true, false, false},
                        {"  + z clip", true, true, true, false}};
  for (const Step& step : steps) {
    PreprocessConfig c = paper;
    c.range_crop = step.range;
    c.voxel_grid = step.voxel;
    c.z_clip = step.clip;
    c.remove_ground = step.ground;
    Runner r(c);
    const auto t =
        per_frame(bench::time_runs(options.repeat, [&] { for (const auto& f : frames) r.run(f); }), frames.size());
    bench::report(name + step.name, t, &baseline);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const bench::Options options = bench::parse_options(argc, argv);
  const char* env = std::getenv("OTL_DATA_DIR");
  const std::string root = env != nullptr ? env : OTL_DEFAULT_DATA_DIR;
  Frames tracking;
  for (int frame = 100; frame <= 129; ++frame) {
    char path[64];
    std::snprintf(path, sizeof path, "/tracking/training/velodyne/0000/%06d.bin", frame);
    if (!read_frame(root + path, tracking)) break;
    if (options.smoke) break;
  }
  Frames object;
  read_frame(root + "/object/training/velodyne/000002.bin", object);
  if (tracking.empty() || object.empty()) {
    std::printf("KITTI frames not found under %s: real-frame cases skipped\n", root.c_str());
    return 0;
  }
  bench_frames("tracking 0000/000100..129", tracking, options);
  bench_frames("object 000002", object, options);
  return 0;
}
