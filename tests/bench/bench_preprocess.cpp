// The segmentor's preprocessing (Preprocessor, paper preset) on the shared real KITTI
// sweeps: tracking 0000 frames 100..129 (~120 k points each) and object 000002.  Each timed
// run processes every frame once; the times reported are per frame.  Baseline, same run: a
// copy of the input into the output buffer plus one pass over the points (the memory traffic
// any preprocessing must pay).  The chain is also timed cumulatively, step by step (drops
// only, + range crop, + voxel grid, + z clip, + RANSAC ground), to show where the time goes.
// Then the voxel grid alone on the tracking frames' cropped clouds: the library's table beside
// the alternatives issue 21 measured (bench copies: voxel_grid_records.hpp, voxel_sort.hpp),
// thread CPU time, outputs checked identical (exit 1 if not).  docs/benchmarks.md,
// "### Preprocessing".
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <ctime>

#include "bench.hpp"
#include "otl/cluster/detail/voxel_grid.hpp"
#include "otl/cluster/preprocess.hpp"
#include "otl/kitti/velodyne.hpp"
#include "voxel_grid_records.hpp"
#include "voxel_sort.hpp"

using namespace otl;
using namespace otl::cluster;
using otl::bench::median_of;
using otl::bench::thread_cpu_us;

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

/// The voxel grid alone on the cloud the paper chain hands it (after drops and range crop):
/// the library's table, the two alternatives issue 21 asked to measure (records with a
/// prefetch, bench copy; sort-based, bench), interleaved per repetition (load changes hit
/// all alike), thread CPU time per frame; the baseline row copies the cloud into the
/// grid's in-place buffer, which the two table rows include.  Checks that all three give
/// the same points and the same point -> voxel map.
void bench_voxel_variants(const Frames& frames, const bench::Options& options) {
  PreprocessConfig crop_only = PreprocessConfig::paper();
  crop_only.voxel_grid = crop_only.z_clip = crop_only.remove_ground = false;
  Runner crop(crop_only);
  Frames cropped;
  std::size_t most = 0;
  for (const auto& f : frames) {
    crop.run(f);
    cropped.emplace_back(crop.out.begin(), crop.out.end());
    most = std::max(most, cropped.back().size());
  }
  const float leaf = PreprocessConfig::paper().voxel_leaf_m;
  std::vector<unsigned char> buffer(cluster::detail::VoxelGrid::required_bytes(most) +
                                    bench::tried::RecordVoxelGrid::required_bytes(most) + Arena::bytes_for<PointXYZI>(most) +
                                    2 * Arena::kBufferAlignment);
  Arena arena(buffer.data(), buffer.size());
  cluster::detail::VoxelGrid now;
  bench::tried::RecordVoxelGrid records;
  BoundedVector<PointXYZI> cloud;
  if (now.init(arena, most) != Status::ok || records.init(arena, most) != Status::ok || cloud.init(arena, most) != Status::ok) {
    std::fprintf(stderr, "voxel bench init failed\n");
    std::exit(1);
  }
  bench::SortVoxelGrid sorted(most);
  std::vector<std::uint32_t> voxel_of(most);
  std::vector<PointXYZI> sort_out(most);
  std::size_t mismatches = 0;
  bool sort_ok = true;
  const auto load = [&](const std::vector<PointXYZI>& f) {
    cloud.clear();
    for (const auto& p : f) cloud.push_back(p);
  };
  // Warm-up run: the library table's points and map per frame, the others compared with them.
  Frames reference(cropped.size());
  std::vector<std::vector<std::uint32_t>> reference_map(cropped.size());
  const auto check = [&](std::size_t frame, int variant, std::uint32_t n) {
    const std::vector<PointXYZI> points =
        variant == 3 ? sort_out : std::vector<PointXYZI>(cloud.begin(), cloud.end());
    const std::vector<std::uint32_t> map(voxel_of.begin(), voxel_of.begin() + n);
    if (variant == 1) {
      reference[frame] = points;
      reference_map[frame] = map;
      return;
    }
    const bool same = points.size() == reference[frame].size() &&
                      std::memcmp(points.data(), reference[frame].data(), points.size() * sizeof(PointXYZI)) == 0;
    mismatches += same && map == reference_map[frame] ? 0U : 1U;
  };
  const char* const names[] = {"copy into the grid's buffer (baseline)", "table (lib: 4 arrays)",
                               "table, 48-byte records + slot prefetch", "sort-based (LSD radix)"};
  std::vector<double> us[4];
  for (int r = 0; r <= options.repeat; ++r) {  // r == 0: warm-up and the agreement check
    for (int variant = 0; variant < 4; ++variant) {
      const double start = thread_cpu_us();
      for (std::size_t frame = 0; frame < cropped.size(); ++frame) {
        const std::vector<PointXYZI>& f = cropped[frame];
        const auto n = static_cast<std::uint32_t>(f.size());
        if (variant == 0) {
          load(f);
        } else if (variant == 1) {
          load(f);
          now.apply(cloud, leaf, voxel_of.data());
        } else if (variant == 2) {
          load(f);
          records.apply(cloud, leaf, voxel_of.data());
        } else {
          std::uint32_t voxels = 0;
          sort_ok = sorted.apply(f.data(), n, leaf, sort_out.data(), voxel_of.data(), voxels) && sort_ok;
          sort_out.resize(voxels);
        }
        if (r == 0 && variant > 0) check(frame, variant, n);
        sort_out.resize(most);
      }
      if (r > 0) us[variant].push_back((thread_cpu_us() - start) / static_cast<double>(cropped.size()));
    }
  }
  std::printf("voxel grid alone on the cropped clouds (%zu frames, thread CPU time per frame, %d interleaved "
              "repetitions; x = of the library's table):\n", cropped.size(), options.repeat);
  const double old_us = median_of(us[1]);
  for (int variant = 0; variant < 4; ++variant) {
    const double m = median_of(us[variant]);
    std::printf("  %-40s median %8.1f us  x%.3f\n", names[variant], m, m / old_us);
  }
  std::printf("  outputs (points, point -> voxel) identical to the library's table: %s%s\n",
              mismatches == 0 ? "yes" : "NO", sort_ok ? "" : " (sort variant skipped a frame: box > 2^32 voxels)");
  if (mismatches != 0) std::exit(1);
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
  bench_voxel_variants(tracking, options);
  bench_frames("object 000002", object, options);
  return 0;
}
