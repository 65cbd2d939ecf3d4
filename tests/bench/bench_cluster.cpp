// Segmentor hot paths on the shared real KITTI frames: grid vs KD-tree clustering (same
// run, same crop), preprocessing, and the grid's adversarial cases (all points in one
// cell, one dense cluster, two dense cells just out of reach).  Baseline: the KD-tree
// (nanoflann) BFS, and for the synthetic cases a single pass over the points.  Also a digest of
// the grid's output on every sample frame, so a speed round can show it changed nothing, and
// the KD-tree on degenerate clouds (identical points, points within 1 cm), which its region
// growing once did in n² (issue 17).  And the grid probe (issue 21 item 3): the same
// clustering by a direct-indexed dense grid, standalone here, which the clusterer is timed
// against on 13 frames in the same run.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "bench.hpp"
#include "otl/cluster/clusterer.hpp"
#include "otl/cluster/detail/assembler.hpp"
#include "otl/cluster/grid_clusterer.hpp"
#include "otl/cluster/kdtree_clusterer.hpp"
#include "otl/cluster/preprocess.hpp"
#include "otl/core/crc32.hpp"
#include "otl/core/random.hpp"
#include "otl/kitti/velodyne.hpp"

using namespace otl;
using namespace otl::cluster;
using otl::bench::median_of;
using otl::bench::thread_cpu_us;

namespace {

volatile float g_sink = 0.0F;

std::vector<PointXYZI> read_velodyne(const std::string& path) {
  auto cloud = kitti::read_velodyne(path);
  if (!cloud) {
    std::fprintf(stderr, "%s\n", cloud.error().message.c_str());
    std::exit(1);
  }
  return cloud.take().points;
}

/// The `otl cluster` default crop: finite, z >= -1.5, x*x + y*y <= 50^2.
std::vector<PointXYZI> crop(const std::vector<PointXYZI>& in) {
  std::vector<PointXYZI> out;
  for (const auto& p : in) {
    if (is_finite(p) && p.z >= -1.5F && p.x * p.x + p.y * p.y <= 2500.0F) out.push_back(p);
  }
  return out;
}

/// A clusterer (Clusterer, GridClusterer or KdTreeClusterer) with its arena and output set.
template <class Method>
struct BasicRunner {
  std::unique_ptr<unsigned char[]> buffer;
  std::size_t bytes = 0;
  std::unique_ptr<Arena> arena;
  Method clusterer;
  ClusterSet set;
  explicit BasicRunner(const ClusterConfig& config) {
    bytes = Method::required_bytes(config) + ClusterSet::required_bytes(config.max_clusters, config.max_input_points);
    buffer.reset(new unsigned char[bytes]);
    arena = std::make_unique<Arena>(buffer.get(), bytes);
    if (clusterer.init(config, *arena) != Status::ok || set.init(*arena, config.max_clusters, config.max_input_points) != Status::ok) {
      std::fprintf(stderr, "init failed\n");
      std::exit(1);
    }
  }
  void run(const std::vector<PointXYZI>& points) { clusterer.cluster(PointView(points.data(), points.size()), set); }
};
using Runner = BasicRunner<Clusterer>;

ClusterConfig command_config(Method method) {
  ClusterConfig c;
  c.method = method;
  c.min_points = 10;
  c.max_points = 25000;
  return c;
}

void bench_frame(const std::string& name, const std::vector<PointXYZI>& points, int repeat, bool smoke) {
  Runner grid(command_config(Method::grid));
  const auto grid_time = bench::time_runs(repeat, [&] { grid.run(points); });
  std::printf("%s: %zu points, %zu clusters, grid arena %.1f MiB\n", name.c_str(), points.size(), grid.set.size(),
              static_cast<double>(grid.bytes) / (1024.0 * 1024.0));
  if (kdtree_available() && !smoke) {  // seconds per run: not in the ctest smoke run
    Runner kdtree(command_config(Method::kdtree));
    const auto kd_time = bench::time_runs(repeat < 5 ? repeat : 5, [&] { kdtree.run(points); });
    bench::report(name + " kdtree (baseline)", kd_time);
    bench::report(name + " grid", grid_time, &kd_time);
  } else {
    bench::report(name + " grid", grid_time);
  }
}

void bench_synthetic(const std::string& name, const std::vector<PointXYZI>& points, int repeat) {
  ClusterConfig config = command_config(Method::grid);
  config.max_points = 1000000;
  BasicRunner<GridClusterer> grid(config);
  const auto scan_time = bench::time_runs(repeat, [&] {
    float s = 0.0F;
    for (const auto& p : points) s += p.x * p.x + p.y * p.y;
    g_sink = s;
  });
  const auto grid_time = bench::time_runs(repeat, [&] { grid.run(points); });
  bench::report(name + ": one pass (baseline)", scan_time);
  bench::report(name + ": grid", grid_time, &scan_time);
  std::printf("  %zu points, %zu clusters, %llu point-pair tests\n", points.size(), grid.set.size(),
              static_cast<unsigned long long>(grid.clusterer.last_pair_tests()));
}

/// The grid's residual worst case: two dense arcs in neighbouring cells, concentric, radii
/// r and r + tol (1 + 1e-4): their boxes are within reach but no pair is, so every point of
/// one is tested against every point of the other (documented in docs/design/cluster.md).
std::vector<PointXYZI> concentric_arcs(std::size_t per_arc) {
  std::vector<PointXYZI> points;
  for (const float radius : {0.05F, 0.05F + 0.5F * 1.0001F}) {
    for (std::size_t k = 0; k < per_arc; ++k) {
      const float angle = -0.3F + 0.6F * static_cast<float>(k) / static_cast<float>(per_arc);
      points.push_back(PointXYZI{10.0F + radius * std::cos(angle), 5.0F + radius * std::sin(angle), -1.0F, 0.0F});
    }
  }
  return points;
}

std::vector<PointXYZI> uniform_square(std::uint64_t seed, std::size_t n, float side) {
  Pcg32 rng(seed);
  std::vector<PointXYZI> points(n);
  for (auto& p : points) p = PointXYZI{10.0F + rng.uniform_float(0.0F, side), 5.0F + rng.uniform_float(0.0F, side), -1.0F, 0.0F};
  return points;
}

/// The KD-tree method on a degenerate cloud, with the grid as the same-run baseline (both
/// keep blobs of any size: max_points 10^6).  Also the KD-tree's reported points per input
/// point (its work: each search in a blob reports the whole blob, so searching around every
/// point was n²), and whether both give the same clusters.
void bench_kdtree_degenerate(const std::string& name, const std::vector<PointXYZI>& points, int repeat) {
  if (!kdtree_available()) return;
  ClusterConfig config = command_config(Method::kdtree);
  config.max_points = 1000000;
  BasicRunner<KdTreeClusterer> kdtree(config);
  config.method = Method::grid;
  BasicRunner<GridClusterer> grid(config);
  const int runs = repeat < 5 ? repeat : 5;
  const auto grid_time = bench::time_runs(runs, [&] { grid.run(points); });
  const auto kd_time = bench::time_runs(runs, [&] { kdtree.run(points); });
  bool same = kdtree.set.size() == grid.set.size();
  for (std::size_t k = 0; same && k < grid.set.size(); ++k) same = kdtree.set[k].count == grid.set[k].count;
  bench::report(name + ": grid (baseline)", grid_time);
  bench::report(name + ": kdtree", kd_time, &grid_time);
  std::printf("  %zu points, %zu clusters, kdtree reported %.2f points per point, same clusters as the grid: %s\n",
              points.size(), kdtree.set.size(),
              static_cast<double>(kdtree.clusterer.last_reported_points()) / static_cast<double>(points.size()),
              same ? "yes" : "NO");
}

std::vector<PointXYZI> identical_points(std::size_t n) {
  return std::vector<PointXYZI>(n, PointXYZI{10.0F, 5.0F, -1.0F, 0.0F});
}

std::vector<PointXYZI> dense_line(std::size_t n, float length) {
  std::vector<PointXYZI> points;
  for (std::size_t k = 0; k < n; ++k) {
    points.push_back(PointXYZI{10.0F + length * static_cast<float>(k) / static_cast<float>(n), 5.0F, -1.0F, 0.0F});
  }
  return points;
}

/// Feeds the whole output of a clustering call: stats, and per cluster its points and every
/// float of its geometry (bit patterns).
void feed(Crc32& crc, const ClusterSet& set) {
  const ClusterStats& stats = set.stats();
  crc.update(&stats, sizeof stats);
  for (const Cluster& c : set.clusters()) {
    const auto indices = set.indices(c);
    crc.update(indices.data(), indices.size() * sizeof(std::uint32_t));
    const float values[] = {c.centroid.x(),   c.centroid.y(),   c.centroid.z(),   c.min.x(),      c.min.y(),
                            c.min.z(),        c.max.x(),        c.max.y(),        c.max.z(),      c.box.center.x(),
                            c.box.center.y(), c.box.center.z(), c.box.size.x(),   c.box.size.y(), c.box.size.z(),
                            c.box.yaw_rad,    c.height_m};
    crc.update(values, sizeof values);
  }
}

struct Digests {
  std::uint32_t single = 0;
  std::uint32_t rings = 0;
};

/// CRC-32 of one method's output on the files, cropped as `otl cluster` does, single
/// tolerance and rings.
Digests output_digests(const std::vector<std::string>& files, Method method) {
  ClusterConfig rings = command_config(method);
  rings.use_rings = true;
  Runner single_runner(command_config(method));
  Runner ring_runner(rings);
  Crc32 single_crc, ring_crc;
  for (const std::string& file : files) {
    const std::vector<PointXYZI> points = crop(read_velodyne(file));
    single_runner.run(points);
    feed(single_crc, single_runner.set);
    ring_runner.run(points);
    feed(ring_crc, ring_runner.set);
  }
  return Digests{single_crc.value(), ring_crc.value()};
}

/// The grid's digests on every .bin file under root (sorted paths): a speed round that claims
/// an unchanged output must leave both as docs/benchmarks.md records them.  Without --smoke
/// the KD-tree's too, which must equal the grid's (the same output, bit for bit).
void print_output_digest(const std::string& root, bool with_kdtree) {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    if (entry.is_regular_file() && entry.path().extension() == ".bin") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  const Digests grid = output_digests(files, Method::grid);
  std::printf("output digest over %zu frames (cropped): single tolerance %08x, rings %08x\n", files.size(), grid.single,
              grid.rings);
  if (!with_kdtree || !kdtree_available()) return;
  const Digests kdtree = output_digests(files, Method::kdtree);
  std::printf("kdtree output digest: single tolerance %08x, rings %08x (%s the grid's)\n", kdtree.single, kdtree.rings,
              kdtree.single == grid.single && kdtree.rings == grid.rings ? "equal to" : "DIFFERENT FROM");
}


/// The grid probe (issue 21 item 3): the same clustering done the direct way, standalone in
/// this bench.  The points' cells (the clusterer's side, tolerance * 15 / (16 sqrt 2), so a
/// cell is connected) index a dense table over the frame's x-y extent: one counting sort
/// (count, prefix sum, scatter), each occupied cell's bounding box, then its 12 forward
/// neighbour cells (at most 2 apart per axis) looked up by index, joined by union-find when a
/// pair of their points is within tolerance (box distance first, then each point's distance
/// to the other box, first pair found stops),
/// and every point labelled with its component.  The library's own Assembler turns the labels
/// into the ClusterSet, so probe and clusterer produce the same output (checked on every
/// probe frame) and differ only in how the grid is built and walked: the grid limit the
/// clusterer is held to.  Single tolerance only; tables sized once for the largest frame.
class GridProbe {
 public:
  GridProbe(const ClusterConfig& config, const std::vector<std::vector<PointXYZI>>& frames)
      : config_(config),
        bytes_(cluster::detail::Assembler::required_bytes(config) + ClusterSet::required_bytes(config.max_clusters, config.max_input_points)),
        buffer_(new unsigned char[bytes_]),
        arena_(buffer_.get(), bytes_) {
    inv_cell_ = 1.0F / (config.tolerance_m * 0.70710678F * 15.0F / 16.0F);
    tol_squared_ = config.tolerance_m * config.tolerance_m;
    std::size_t cells = 0, points = 0;
    for (const auto& f : frames) {
      extent(f);
      cells = std::max(cells, static_cast<std::size_t>(nx_) * ny_);
      points = std::max(points, f.size());
    }
    count_.resize(cells + 1);
    occupied_id_.resize(cells);
    cell_of_.resize(points);
    order_.resize(points);
    xy_.resize(2 * points);
    label_.resize(points);
    occupied_.resize(points);
    parent_.resize(points);
    box_.resize(points);
    if (assembler_.init(config, arena_) != Status::ok || set.init(arena_, config.max_clusters, config.max_input_points) != Status::ok) {
      std::fprintf(stderr, "grid probe init failed\n");
      std::exit(1);
    }
  }

  void run(const std::vector<PointXYZI>& f) {
    const auto n = static_cast<std::uint32_t>(f.size());
    const PointView view(f.data(), f.size());
    cluster::detail::begin_frame(view, config_, set);
    extent(f);
    std::fill(count_.begin(), count_.begin() + static_cast<std::ptrdiff_t>(nx_ * ny_ + 1), 0U);
    for (std::uint32_t i = 0; i < n; ++i) {
      const std::uint32_t cell = static_cast<std::uint32_t>(cell_of(f[i].x) - x0_) * ny_ + static_cast<std::uint32_t>(cell_of(f[i].y) - y0_);
      cell_of_[i] = cell;
      ++count_[cell + 1];
    }
    for (std::uint32_t c = 0; c < nx_ * ny_; ++c) count_[c + 1] += count_[c];  // count_[c]: first slot of cell c
    std::uint32_t occupied = 0;
    for (std::uint32_t i = 0; i < n; ++i) {
      const std::uint32_t slot = count_[cell_of_[i]]++;  // count_[c] ends at the first slot of c + 1
      order_[slot] = i;
      xy_[2 * slot] = f[i].x;
      xy_[2 * slot + 1] = f[i].y;
    }
    // Occupied cells in table order: the ones whose [start, end) is not empty.
    std::uint32_t start = 0;
    for (std::uint32_t c = 0; c < nx_ * ny_; ++c) {
      const std::uint32_t end = count_[c];
      occupied_id_[c] = end > start ? occupied : kEmpty;
      if (end > start) {
        Box b{xy_[2 * start], xy_[2 * start + 1], xy_[2 * start], xy_[2 * start + 1], start, end};
        for (std::uint32_t k = start + 1; k < end; ++k) {
          b.x0 = std::min(b.x0, xy_[2 * k]);
          b.x1 = std::max(b.x1, xy_[2 * k]);
          b.y0 = std::min(b.y0, xy_[2 * k + 1]);
          b.y1 = std::max(b.y1, xy_[2 * k + 1]);
        }
        box_[occupied] = b;
        occupied_[occupied] = c;
        parent_[occupied] = occupied;
        ++occupied;
      }
      start = end;
    }
    static const int kForward[12][2] = {{0, 1}, {0, 2}, {1, -2}, {1, -1}, {1, 0}, {1, 1}, {1, 2}, {2, -2}, {2, -1}, {2, 0}, {2, 1}, {2, 2}};
    for (std::uint32_t a = 0; a < occupied; ++a) {
      std::uint32_t ra = find(a);
      const std::int32_t cx = static_cast<std::int32_t>(occupied_[a] / ny_), cy = static_cast<std::int32_t>(occupied_[a] % ny_);
      for (const auto& d : kForward) {
        const std::int32_t ox = cx + d[0], oy = cy + d[1];
        if (ox >= static_cast<std::int32_t>(nx_) || oy < 0 || oy >= static_cast<std::int32_t>(ny_)) continue;
        const std::uint32_t b = occupied_id_[static_cast<std::uint32_t>(ox) * ny_ + static_cast<std::uint32_t>(oy)];
        if (b == kEmpty) continue;
        const std::uint32_t rb = find(b);
        if (ra == rb || !touch(box_[a], box_[b])) continue;
        parent_[std::max(ra, rb)] = std::min(ra, rb);
        ra = std::min(ra, rb);
      }
    }
    for (std::uint32_t a = 0; a < occupied; ++a) {
      const std::uint32_t root = find(a);
      for (std::uint32_t k = box_[a].begin; k < box_[a].end; ++k) label_[order_[k]] = root;
    }
    set.set_status(assembler_.assemble(view, label_.data(), n, occupied, set));
  }

  ClusterSet set;

 private:
  static constexpr std::uint32_t kEmpty = 0xFFFFFFFFU;
  struct Box {
    float x0, y0, x1, y1;
    std::uint32_t begin, end;
  };
  /// floor(v * inv_cell) as the clusterer computes it (truncation, minus one where it rounded
  /// up: std::floor without SSE4.1 is a long sequence).
  std::int32_t cell_of(float v) const {
    const float s = v * inv_cell_;
    const auto t = static_cast<std::int32_t>(s);
    return static_cast<float>(t) > s ? t - 1 : t;
  }
  void extent(const std::vector<PointXYZI>& f) {
    float lo_x = INFINITY, hi_x = -INFINITY, lo_y = INFINITY, hi_y = -INFINITY;
    for (const auto& p : f) {
      lo_x = std::min(lo_x, p.x);
      hi_x = std::max(hi_x, p.x);
      lo_y = std::min(lo_y, p.y);
      hi_y = std::max(hi_y, p.y);
    }
    x0_ = cell_of(lo_x);
    y0_ = cell_of(lo_y);
    nx_ = static_cast<std::uint32_t>(cell_of(hi_x) - x0_ + 1);
    ny_ = static_cast<std::uint32_t>(cell_of(hi_y) - y0_ + 1);
  }
  std::uint32_t find(std::uint32_t a) {
    while (parent_[a] != a) a = parent_[a] = parent_[parent_[a]];
    return a;
  }
  bool touch(const Box& a, const Box& b) const {
    const float gx = std::max(0.0F, std::max(b.x0 - a.x1, a.x0 - b.x1));
    const float gy = std::max(0.0F, std::max(b.y0 - a.y1, a.y0 - b.y1));
    if (!(gx * gx + gy * gy < tol_squared_)) return false;
    for (std::uint32_t i = a.begin; i < a.end; ++i) {
      const float px = std::max(0.0F, std::max(b.x0 - xy_[2 * i], xy_[2 * i] - b.x1));
      const float py = std::max(0.0F, std::max(b.y0 - xy_[2 * i + 1], xy_[2 * i + 1] - b.y1));
      if (!(px * px + py * py < tol_squared_)) continue;  // no point of b is near this one
      for (std::uint32_t j = b.begin; j < b.end; ++j) {
        if (cluster::detail::are_neighbours(xy_[2 * i], xy_[2 * i + 1], xy_[2 * j], xy_[2 * j + 1], tol_squared_)) return true;
      }
    }
    return false;
  }

  ClusterConfig config_;
  std::size_t bytes_;
  std::unique_ptr<unsigned char[]> buffer_;
  Arena arena_;
  cluster::detail::Assembler assembler_;
  float inv_cell_ = 0.0F, tol_squared_ = 0.0F;
  std::int32_t x0_ = 0, y0_ = 0;
  std::uint32_t nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> count_, occupied_id_, cell_of_, order_, label_, occupied_, parent_;
  std::vector<float> xy_;
  std::vector<Box> box_;
};

/// The clusterer (GridClusterer, the bench's `otl cluster` config) against the grid probe on
/// the probe frames: both outputs compared frame by frame (digest), then per repetition the
/// probe over all frames, then the clusterer over all frames (thread CPU time), and the
/// median of the per-repetition ratios, plus per frame the median ratio.
void bench_grid_probe(const std::vector<std::string>& files, int repeat) {
  std::vector<std::vector<PointXYZI>> frames;
  for (const std::string& file : files) frames.push_back(crop(read_velodyne(file)));
  const ClusterConfig config = command_config(Method::grid);
  BasicRunner<GridClusterer> grid(config);
  GridProbe probe(config, frames);
  bool same = true;
  for (const auto& f : frames) {
    grid.run(f);
    probe.run(f);
    Crc32 a, b;
    feed(a, grid.set);
    feed(b, probe.set);
    same = same && a.value() == b.value();
  }
  std::vector<double> grid_us, probe_us, ratio;
  std::vector<std::vector<double>> frame_ratio(frames.size());
  std::vector<double> probe_frame_us(frames.size());
  for (int r = 0; r <= repeat; ++r) {  // r == 0: warm-up
    // All frames by one method, then by the other: each finds a frame after the 12 others
    // (neither runs on a frame the other just pulled into the cache).
    double g = 0.0, p = 0.0;
    for (std::size_t k = 0; k < frames.size(); ++k) {
      const double t0 = thread_cpu_us();
      probe.run(frames[k]);
      probe_frame_us[k] = thread_cpu_us() - t0;
      p += probe_frame_us[k];
    }
    for (std::size_t k = 0; k < frames.size(); ++k) {
      const double t0 = thread_cpu_us();
      grid.run(frames[k]);
      const double t = thread_cpu_us() - t0;
      g += t;
      if (r > 0) frame_ratio[k].push_back(t / probe_frame_us[k]);
    }
    if (r == 0) continue;
    grid_us.push_back(g);
    probe_us.push_back(p);
    ratio.push_back(g / p);
  }
  double lo = 1e30, hi = 0.0;
  for (const auto& v : frame_ratio) {
    lo = std::min(lo, median_of(v));
    hi = std::max(hi, median_of(v));
  }
  std::printf("grid probe on %zu frames (cropped, thread CPU time per repetition of all frames, %d repetitions): "
              "same output as the clusterer: %s\n",
              frames.size(), repeat, same ? "yes" : "NO");
  std::printf("  grid probe (baseline)                          median %10.2f us\n", median_of(probe_us));
  std::printf("  grid clusterer                                 median %10.2f us  x%.3f of baseline "
              "(median of per-repetition ratios; per frame %.3f .. %.3f)\n",
              median_of(grid_us), median_of(ratio), lo, hi);
}

}  // namespace

int main(int argc, char** argv) {
  const bench::Options options = bench::parse_options(argc, argv);
  const char* env = std::getenv("OTL_DATA_DIR");
  const std::string root = env != nullptr ? env : OTL_DEFAULT_DATA_DIR;
  const std::string tracking = root + "/tracking/training/velodyne/0000/000100.bin";
  const std::string object = root + "/object/training/velodyne/000002.bin";
  if (std::ifstream(tracking).good() && std::ifstream(object).good()) {
    bench_frame("tracking 0000/000100 cropped", crop(read_velodyne(tracking)), options.repeat, options.smoke);
    bench_frame("object 000002 cropped", crop(read_velodyne(object)), options.repeat, options.smoke);
    // The paper chain: preprocessing, then rings clustering.
    const auto raw = read_velodyne(tracking);
    const PreprocessConfig pre_config = PreprocessConfig::paper();
    std::vector<unsigned char> buffer(Preprocessor::required_bytes(pre_config) +
                                      Arena::bytes_for<PointXYZI>(pre_config.max_input_points));
    Arena arena(buffer.data(), buffer.size());
    Preprocessor pre;
    BoundedVector<PointXYZI> kept;
    pre.init(pre_config, arena);
    kept.init(arena, pre_config.max_input_points);
    const auto pre_time = bench::time_runs(options.repeat, [&] {
      pre.run(PointView(raw.data(), raw.size()), kept, Span<std::uint32_t>());
    });
    ClusterConfig rings;
    rings.use_rings = true;
    Runner ring_grid(rings);
    const std::vector<PointXYZI> cloud(kept.begin(), kept.end());
    const auto ring_time = bench::time_runs(options.repeat, [&] { ring_grid.run(cloud); });
    // The production path: paper preprocessing, then the segmentor's defaults (one 0.5 m
    // tolerance, 20..100 000 points), as the learner's pipeline runs it.
    Runner single_grid{ClusterConfig{}};
    const auto single_time = bench::time_runs(options.repeat, [&] { single_grid.run(cloud); });
    std::printf("tracking 0000/000100 paper chain: %zu -> %zu points, %zu clusters (rings), %zu (single tolerance)\n",
                raw.size(), cloud.size(), ring_grid.set.size(), single_grid.set.size());
    bench::report("  preprocess (paper, RANSAC 100 it)", pre_time);
    bench::report("  grid, rings + merge", ring_time);
    bench::report("  grid, single 0.5 m (pipeline default)", single_time);
    print_output_digest(root, !options.smoke);
    // The 13 probe frames: every non-tracking frame of the sample (object, reduced, raw) and
    // tracking 0000 frames 20, 40, .., 120.
    std::vector<std::string> probe_files;
    for (const char* f : {"/object/training/velodyne/000000.bin", "/object/training/velodyne/000001.bin",
                          "/object/training/velodyne/000002.bin", "/object/training/velodyne_reduced/000134.bin"}) {
      probe_files.push_back(root + f);
    }
    for (int k = 0; k < 3; ++k) {
      probe_files.push_back(root + "/raw/2011_09_26/2011_09_26_drive_unknown_sync/velodyne_points/data/000000000" +
                            std::to_string(k) + ".bin");
    }
    for (int frame = 20; frame <= 120; frame += 20) {
      char path[96];
      std::snprintf(path, sizeof path, "/tracking/training/velodyne/0000/%06d.bin", frame);
      probe_files.push_back(root + path);
    }
    bench_grid_probe(probe_files, options.smoke ? 1 : options.repeat);
  } else {
    std::printf("KITTI frames not found under %s: real-frame cases skipped\n", root.c_str());
  }
  bench_synthetic("100k points in one 0.3 m cell", uniform_square(1, 100000, 0.3F), options.repeat);
  bench_synthetic("100k points, one 10 m cluster", uniform_square(2, 100000, 10.0F), options.repeat);
  bench_synthetic("100k points in a 15 m square", uniform_square(3, 100000, 15.0F), options.repeat);
  bench_synthetic("2 x 1000 points, concentric arcs", concentric_arcs(1000), options.repeat);
  bench_synthetic("2 x 4000 points, concentric arcs", concentric_arcs(4000), options.repeat);
  bench_kdtree_degenerate("40k identical points", identical_points(40000), options.repeat);
  bench_kdtree_degenerate("40k points within 1 cm", uniform_square(4, 40000, 0.01F), options.repeat);
  bench_kdtree_degenerate("120k identical points", identical_points(120000), options.repeat);
  bench_kdtree_degenerate("120k points within 1 cm", uniform_square(5, 120000, 0.01F), options.repeat);
  std::vector<PointXYZI> two_blobs = identical_points(20000);
  const std::vector<PointXYZI> small_square = uniform_square(6, 20000, 0.01F);
  two_blobs.insert(two_blobs.end(), small_square.begin(), small_square.end());
  bench_kdtree_degenerate("20k identical + 20k within 1 cm (one blob)", two_blobs, options.repeat);
  bench_kdtree_degenerate("40k points on a 1 m line", dense_line(40000, 1.0F), options.repeat);
  bench_kdtree_degenerate("120k points in a 1 m square", uniform_square(7, 120000, 1.0F), options.repeat);
  return 0;
}
