// The per-module memory table (issue 15): for each pipeline preset, the arena bytes each
// module's init() takes with the sub-config the pipeline gives it (Pipeline::init).  A
// module's required_bytes() is its own init() run against a counting arena; this program
// checks it by running that init() in a real buffer of exactly that size (it must succeed
// and take every byte) and of one byte less (it must fail).  The pipeline's own buffers
// (preprocessed cloud, feature rows, cluster records, annotations, measurements, track
// outputs, votes) are the rest of Pipeline::required_bytes; the whole pipeline is checked
// the same way.  Exits 1 when a check fails.
// docs/benchmarks.md § memory.  `--smoke` (ctest): the same run, output unchanged.
#include <cstdint>
#include <cstdio>
#include <memory>
#include <vector>

#include "bench.hpp"
#include "otl/pipeline/pipeline.hpp"

using namespace otl;

namespace {

struct Row {
  const char* name;
  std::size_t required;
  std::size_t used;  ///< measured arena.used() after init(); 0 = not measured separately
};

/// Runs init(arena) in a buffer of exactly `required` bytes at every address phase malloc
/// may give (one on 64-bit hosts); returns the most it took, or SIZE_MAX when it failed
/// somewhere or when one byte less sufficed at every phase.
template <class Init>
std::size_t measure(std::size_t required, Init&& init) {
  // The storage lives until the end: a later init() forgets what an earlier one bound.
  std::vector<unsigned char> storage(required + 2 * Arena::kBufferAlignment);
  const std::uintptr_t misalignment = reinterpret_cast<std::uintptr_t>(storage.data()) % Arena::kBufferAlignment;
  unsigned char* aligned = storage.data() + (misalignment == 0 ? 0 : Arena::kBufferAlignment - misalignment);
  std::size_t most = 0;
  bool one_less_fails = required == 0;
  for (std::size_t phase = 0; phase < Arena::kPhases; ++phase) {
    unsigned char* base = aligned + phase * Arena::kMallocAlignment;
    if (required > 0) {
      Arena short_arena(base, required - 1);
      one_less_fails = one_less_fails || init(short_arena) != Status::ok;
    }
    Arena arena(base, required);
    if (init(arena) != Status::ok) return SIZE_MAX;
    most = arena.used() > most ? arena.used() : most;
  }
  return one_less_fails ? most : SIZE_MAX;
}

double mib(std::size_t bytes) { return static_cast<double>(bytes) / (1024.0 * 1024.0); }

bool table(const char* preset, const pipeline::PipelineConfig& c) {
  const std::uint32_t f = c.forest.num_features;
  const std::uint32_t batch = c.discriminator.max_samples_per_frame;
  const std::size_t clusters = c.cluster.max_clusters;
  auto preprocessor = std::make_unique<cluster::Preprocessor>();
  auto clusterer = std::make_unique<cluster::Clusterer>();
  auto cluster_set = std::make_unique<cluster::ClusterSet>();
  auto annotator = std::make_unique<label::Annotator>();
  auto tracker = std::make_unique<track::Tracker>();
  auto discriminator = std::make_unique<label::Discriminator>();
  auto forest = std::make_unique<orf::Forest>();
  label::SampleBatch batches[2];
  std::vector<Row> rows;
  const auto add = [&rows](const char* name, std::size_t required, std::size_t used) {
    rows.push_back(Row{name, required, used});
  };
  std::size_t n = cluster::Preprocessor::required_bytes(c.preprocess);
  add("preprocessor", n, measure(n, [&](Arena& a) { return preprocessor->init(c.preprocess, a); }));
  n = cluster::Clusterer::required_bytes(c.cluster);
  add("clusterer", n, measure(n, [&](Arena& a) { return clusterer->init(c.cluster, a); }));
  n = cluster::ClusterSet::required_bytes(clusters, c.cluster.max_input_points);
  add("cluster set", n, measure(n, [&](Arena& a) { return cluster_set->init(a, clusters, c.cluster.max_input_points); }));
  n = label::Annotator::required_bytes(c.annotator);
  add("annotator", n, measure(n, [&](Arena& a) { return annotator->init(c.annotator, a); }));
  n = track::Tracker::required_bytes(c.tracker);
  add("tracker", n, measure(n, [&](Arena& a) { return tracker->init(c.tracker, a); }));
  n = label::Discriminator::required_bytes(c.discriminator);
  add("discriminator", n, measure(n, [&](Arena& a) { return discriminator->init(c.discriminator, a); }));
  n = orf::Forest::required_bytes(c.forest);
  add("forest", n, measure(n, [&](Arena& a) { return forest->init(c.forest, a); }));
  n = 2 * label::SampleBatch::required_bytes(batch, f);
  add("sample batches (2)", n, measure(n, [&](Arena& a) {
        const Status s = batches[0].init(a, batch, f);
        return s != Status::ok ? s : batches[1].init(a, batch, f);
      }));
  const std::size_t total = pipeline::Pipeline::required_bytes(c);
  std::size_t listed = 0;
  for (const Row& r : rows) listed += r.required;
  add("other pipeline buffers", total - listed, 0);
  auto whole = std::make_unique<pipeline::Pipeline>();
  const std::size_t whole_used = measure(total, [&](Arena& a) { return whole->init(c, a, nullptr); });

  bool ok = listed <= total && whole_used != SIZE_MAX;
  std::printf("\n%s preset (validate %s)\n\n", preset, c.validate() == Status::ok ? "ok" : "FAILED");
  std::printf("| module | required_bytes | MiB | init() used | share |\n|---|---:|---:|---:|---:|\n");
  for (const Row& r : rows) {
    char used[32] = "-";
    if (r.used == SIZE_MAX) {
      std::snprintf(used, sizeof used, "FAILED");
      ok = false;
    } else if (r.used != 0) {
      std::snprintf(used, sizeof used, "%zu", r.used);
      ok = ok && r.used == r.required;
    }
    std::printf("| %s | %zu | %.2f | %s | %.1f %% |\n", r.name, r.required, mib(r.required), used,
                100.0 * static_cast<double>(r.required) / static_cast<double>(total));
  }
  std::printf("| **pipeline** | **%zu** | **%.2f** | %zu | 100 %% |\n", total, mib(total), whole_used);
  ok = ok && whole_used == total;
  if (!ok) std::printf("%s: an init() failed, took other than its required_bytes or fitted in one byte less\n", preset);
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  (void)bench::parse_options(argc, argv);
  bool ok = table("paper", pipeline::PipelineConfig::paper());
  ok = table("ecu", pipeline::PipelineConfig::ecu()) && ok;
  return ok ? 0 : 1;
}
