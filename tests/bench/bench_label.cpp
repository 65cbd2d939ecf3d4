// Label Generator hot paths.
//  1. Annotator::annotate on one frame of 100 clusters (cars, pedestrians and clutter 5-40 m
//     ahead, KITTI-like pinhole 1242 x 375) and 30 detections.  Baseline in the same run: the
//     reference's algorithm without clipping: project the 8 corners of each box, bounding
//     rectangle, per-cluster scan of every detection for the best IoU (docs/design/label.md).
//  2. Discriminator::observe for 64 tracks x 61 features (one frame: 64 calls, a quarter with
//     evidence).  Baseline: copying the 64 x 61 features into a buffer (the copy observe must make).
#include <algorithm>
#include <cstring>
#include <vector>

#include "bench.hpp"
#include "otl/core/random.hpp"
#include "otl/label/annotator.hpp"
#include "otl/label/discriminator.hpp"

namespace {

using namespace otl;
using namespace otl::label;

volatile float g_sink = 0.0F;

CameraModel kitti_like_camera() {
  CameraModel camera;
  camera.velo_to_camera.rotation << 0.0F, -1.0F, 0.0F, 0.0F, 0.0F, -1.0F, 1.0F, 0.0F, 0.0F;
  camera.velo_to_camera.translation = Vec3f(0.0F, -0.08F, -0.27F);
  camera.projection << 721.5F, 0.0F, 609.6F, 44.9F, 0.0F, 721.5F, 172.9F, 0.2F, 0.0F, 0.0F, 1.0F, 0.003F;
  return camera;
}

std::vector<cluster::Cluster> make_clusters(Pcg32& rng) {
  std::vector<cluster::Cluster> clusters(100);
  for (cluster::Cluster& c : clusters) {
    const float x = rng.uniform_float(5.0F, 40.0F);
    const float y = rng.uniform_float(-0.6F, 0.6F) * x;
    c.box.center = Vec3f(x, y, -0.9F);
    c.box.size = Vec3f(rng.uniform_float(0.5F, 4.5F), rng.uniform_float(0.5F, 1.8F), rng.uniform_float(0.8F, 1.8F));
    c.box.yaw_rad = rng.uniform_float(-3.1F, 3.1F);
    c.centroid = c.box.center;
  }
  return clusters;
}

/// Detections on the projections of 30 clusters, jittered a few pixels.
std::vector<Detection2D> make_detections(const std::vector<cluster::Cluster>& clusters, const CameraModel& camera,
                                         Pcg32& rng) {
  std::vector<Detection2D> detections;
  for (std::size_t i = 0; i < clusters.size() && detections.size() < 30; i += 3) {
    Box2 r;
    if (!project_box(clusters[i].box, camera, 0.1F, r)) continue;
    Detection2D d;
    d.box = r;
    d.box.x1 += rng.uniform_float(-4.0F, 4.0F);
    d.box.x2 += rng.uniform_float(-4.0F, 4.0F);
    d.class_id = static_cast<std::int32_t>(i % 3);
    d.score = rng.uniform_float(0.3F, 1.0F);
    detections.push_back(d);
  }
  return detections;
}

/// The reference's matching: unclipped corner projection, per-cluster best-IoU scan.
float reference_style(const std::vector<cluster::Cluster>& clusters, const std::vector<Detection2D>& detections,
                      const Projection& projection) {
  float total = 0.0F;
  for (const cluster::Cluster& c : clusters) {
    Vec3f corners[8];
    c.box.corners(corners);
    Box2 r{1e9F, 1e9F, -1e9F, -1e9F};
    for (const Vec3f& p : corners) {
      const Vec3f h = projection.matrix.leftCols<3>() * p + projection.matrix.col(3);
      const float u = h.x() / h.z();
      const float v = h.y() / h.z();
      r.x1 = std::min(r.x1, u);
      r.x2 = std::max(r.x2, u);
      r.y1 = std::min(r.y1, v);
      r.y2 = std::max(r.y2, v);
    }
    float best = 0.0F;
    for (const Detection2D& d : detections) {
      if (d.score > 0.5F) best = std::max(best, iou(r, d.box));
    }
    total += best;
  }
  return total;
}

void bench_annotator(const bench::Options& options) {
  Pcg32 rng(9, 1);
  const CameraModel camera = kitti_like_camera();
  const std::vector<cluster::Cluster> clusters = make_clusters(rng);
  const std::vector<Detection2D> detections = make_detections(clusters, camera, rng);
  Projection projection;
  projection.matrix = camera.projection * camera.velo_to_camera.matrix();

  AnnotatorConfig config;
  std::vector<unsigned char> buffer(Annotator::required_bytes(config));
  Arena arena(buffer.data(), buffer.size());
  Annotator annotator;
  if (annotator.init(config, arena) != Status::ok) return;
  std::vector<Annotation> out(clusters.size());

  const bench::Timing baseline =
      bench::time_runs(options.repeat, [&] { g_sink = reference_style(clusters, detections, projection); });
  const bench::Timing annotate = bench::time_runs(options.repeat, [&] {
    (void)annotator.annotate(Span<const cluster::Cluster>(clusters.data(), clusters.size()),
                             Span<const Detection2D>(detections.data(), detections.size()), camera,
                             Span<Annotation>(out.data(), out.size()));
    g_sink = out[0].iou;
  });
  bench::report("reference-style projection + per-cluster scan (baseline)", baseline);
  bench::report("Annotator::annotate, 100 clusters x 30 detections", annotate, &baseline);
  std::printf("  detections %zu, matches %u, in image %u\n", detections.size(), annotator.stats().matches,
              annotator.stats().clusters_in_image);
}

void bench_discriminator(const bench::Options& options) {
  DiscriminatorConfig config;
  std::vector<unsigned char> buffer(Discriminator::required_bytes(config) + SampleBatch::required_bytes(config));
  Arena arena(buffer.data(), buffer.size());
  Discriminator discriminator;
  SampleBatch batch;
  if (discriminator.init(config, arena) != Status::ok || batch.init(arena, config) != Status::ok) return;
  constexpr std::uint32_t kTracks = 64;
  std::vector<float> features(std::size_t{kTracks} * config.feature_count, 0.5F);
  std::vector<float> copy(features.size());
  std::uint32_t frame = 0;

  const bench::Timing baseline = bench::time_runs(options.repeat, [&] {
    for (std::uint32_t t = 0; t < kTracks; ++t) {
      std::memcpy(copy.data() + std::size_t{t} * config.feature_count,
                  features.data() + std::size_t{t} * config.feature_count, config.feature_count * sizeof(float));
    }
    g_sink = copy[frame % copy.size()];
  });
  const bench::Timing observe = bench::time_runs(options.repeat, [&] {
    batch.clear();
    for (std::uint32_t t = 0; t < kTracks; ++t) {
      Annotation a;
      if ((t + frame) % 4 == 0) {
        a.class_id = static_cast<std::int32_t>(t % 3);
        a.detection_score = 0.55F;
      }
      const Span<const float> f(features.data() + std::size_t{t} * config.feature_count, config.feature_count);
      (void)discriminator.observe(t + 1 + (frame / 50) * kTracks, frame, t, a, f, batch);
    }
    if (frame % 50 == 49) discriminator.retire_absent({});
    ++frame;
    g_sink = static_cast<float>(batch.size());
  });
  bench::report("copy 64 x 61 features (baseline)", baseline);
  bench::report("Discriminator::observe x 64 tracks", observe, &baseline);
  std::printf("  emitted %llu, delayed %llu\n", static_cast<unsigned long long>(discriminator.stats().emitted),
              static_cast<unsigned long long>(discriminator.stats().emitted_delayed));
}

}  // namespace

int main(int argc, char** argv) {
  const bench::Options options = bench::parse_options(argc, argv);
  bench_annotator(options);
  bench_discriminator(options);
  return 0;
}
