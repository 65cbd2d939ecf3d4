// Cost of one synthetic frame: the LiDAR sweep (ray casting) dominates.  Baseline: the
// same sweep cast against the ground alone (no primitives), so the ratio shows what the
// scene's boxes and cylinders cost on top of the bare per-ray work.
//   build/release/bin/otl_bench_synth --repeat 30

#include <cstdio>
#include <ctime>

#include "bench.hpp"

#if __has_include("otl/synth/generator.hpp")
#include "otl/synth/generator.hpp"

int main(int argc, char** argv) {
  const otl::bench::Options options = otl::bench::parse_options(argc, argv);
  otl::synth::SynthConfig config;
  config.frames = options.repeat + 2;
  otl::synth::Generator generator(config);
  otl::synth::FrameOutput frame;
  generator.generate(frame);

  otl::synth::LidarModel lidar(config.sensor);
  otl::synth::Sweep sweep;
  const std::vector<otl::synth::Primitive> none;
  const otl::bench::Timing baseline = otl::bench::time_runs(options.repeat, [&] {
    otl::Pcg32 rng(1, 2);
    sweep.clear();
    lidar.cast(none, generator.ground(), frame.pose, rng, sweep);
  });
  otl::bench::report("sweep, ground only (baseline)", baseline);

  // The build machines are shared: process CPU time shows the cost without the waiting.
  const std::clock_t cpu_start = std::clock();
  const otl::bench::Timing full = otl::bench::time_runs(options.repeat, [&] {
    if (generator.next_frame() < generator.frames()) generator.generate(frame);
  });
  const double cpu_ms = 1000.0 * static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC /
                        static_cast<double>(options.repeat + 1);
  otl::bench::report("frame: traffic + sweep + camera GT + detector", full, &baseline);
  std::printf("frame CPU time (std::clock): %.2f ms a frame\n", cpu_ms);
  std::printf("last frame: %zu points, %zu agents active, %zu labels, %zu detections\n", frame.sweep.points.size(),
              frame.agents.size(), frame.objects.size(), frame.detections.size());
  return 0;
}
#else
int main() {
  std::printf("otl synth is not part of this build (OTL_BUILD_EXAMPLES=OFF)\n");
  return 0;
}
#endif
