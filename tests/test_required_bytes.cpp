// required_bytes() of every module is its own init() run against a counting arena
// (otl/core/arena.hpp).  For several configs of each module: a malloc-aligned buffer of
// exactly required_bytes() holds it and init() takes every byte (at the worst malloc phase);
// one byte less fails cleanly there (capacity_exceeded, not initialised); a buffer at the
// worst address needs at most Arena::kBufferAlignment - 1 bytes more.  The counting arena itself: exact padding,
// nullptr, saturation.
#include <catch2/catch.hpp>

#include <cstdint>
#include <memory>
#include <vector>

#include "otl/pipeline/pipeline.hpp"

using namespace otl;

namespace {

unsigned char* align_up(unsigned char* p) {
  const std::uintptr_t misalignment = reinterpret_cast<std::uintptr_t>(p) % Arena::kBufferAlignment;
  return misalignment == 0 ? p : p + (Arena::kBufferAlignment - misalignment);
}

/// Checks the contract on a fresh object per run, at every address phase malloc may give
/// (one on 64-bit hosts, two on 32-bit ARM); `init(object, arena)`.
template <class Module, class Init>
void check_exact(std::size_t required, Init&& init) {
  REQUIRE(required > 0);
  REQUIRE(required != SIZE_MAX);
  std::vector<unsigned char> storage(required + 2 * Arena::kBufferAlignment);
  unsigned char* aligned = align_up(storage.data());
  std::size_t most = 0;
  bool one_less_fails = false;
  for (std::size_t phase = 0; phase < Arena::kPhases; ++phase) {
    unsigned char* base = aligned + phase * Arena::kMallocAlignment;
    {  // exactly required_bytes: fits
      Arena arena(base, required);
      auto module = std::make_unique<Module>();
      CHECK(init(*module, arena) == Status::ok);
      CHECK(arena.failed_bytes() == 0);
      most = arena.used() > most ? arena.used() : most;
    }
    {  // one byte less: refused (at the worst phase), nothing initialised
      Arena arena(base, required - 1);
      auto module = std::make_unique<Module>();
      const Status s = init(*module, arena);
      if (s != Status::ok) {
        CHECK(s == Status::capacity_exceeded);
        CHECK_FALSE(module->initialized());
        one_less_fails = true;
      }
    }
  }
  CHECK(most == required);  // and at the worst phase init() takes every byte
  CHECK(one_less_fails);
  {  // any address: kBufferAlignment - 1 more is enough (the worst start is one past aligned)
    Arena arena(aligned + 1, required + Arena::kBufferAlignment - 1);
    auto module = std::make_unique<Module>();
    CHECK(init(*module, arena) == Status::ok);
  }
}

pipeline::PipelineConfig tiny_pipeline() {
  pipeline::PipelineConfig c = pipeline::PipelineConfig::paper();
  c.preprocess.max_input_points = 1000;
  c.preprocess.max_voxels = 700;
  c.cluster.max_input_points = 500;
  c.cluster.max_clusters = 8;
  c.annotator.max_clusters = 8;
  c.annotator.max_detections = 4;
  c.annotator.max_candidates = 16;
  c.tracker.max_tracks = 4;
  c.tracker.max_measurements = 8;
  c.discriminator.max_tracks = 4;
  c.discriminator.max_pending_per_track = 3;
  c.discriminator.max_samples_per_frame = 5;
  c.forest.num_trees = 3;
  c.forest.num_random_tests = 5;
  c.forest.memory_budget_bytes = orf::Forest::budget_for_leaf_slots(c.forest, 3 * 4);
  return c;
}

struct Preset {
  const char* name;
  pipeline::PipelineConfig config;
};

std::vector<Preset> presets() {
  return {{"paper", pipeline::PipelineConfig::paper()},
          {"ecu", pipeline::PipelineConfig::ecu()},
          {"reference", pipeline::PipelineConfig::reference()},
          {"tiny", tiny_pipeline()}};
}

}  // namespace

TEST_CASE("counting arena: the bytes an aligned buffer would give, no memory, saturating", "[core][arena]") {
  Arena counter = Arena::counting();
  CHECK(counter.is_counting());
  CHECK(counter.allocate<char>(3) == nullptr);
  CHECK(counter.used() == 3);
  CHECK(counter.allocate<std::uint32_t>(2) == nullptr);  // 1 byte of padding, like a real aligned base
  CHECK(counter.used() == 12);
  CHECK(counter.failed_bytes() == 0);

  alignas(Arena::kBufferAlignment) unsigned char buffer[64];
  Arena real(buffer, sizeof buffer);
  CHECK(real.allocate<char>(3) != nullptr);
  CHECK(real.allocate<std::uint32_t>(2) != nullptr);
  CHECK(real.used() == counter.used());

  CHECK(counter.allocate<std::uint64_t>(SIZE_MAX / 4) == nullptr);  // overflowing request
  CHECK(counter.used() == SIZE_MAX);
  CHECK(counter.allocate<char>(1) == nullptr);
  CHECK(counter.used() == SIZE_MAX);  // stays saturated
  CHECK(bytes_taken_by([](Arena& a) { return a.allocate<double>(SIZE_MAX / 4), Status::ok; }) == SIZE_MAX);
  CHECK(bytes_taken_by([](Arena& a) { return a.allocate<double>(2), Status::ok; }) == 16);
  CHECK(bytes_taken_by([](Arena& a) { return a.allocate<double>(2), Status::invalid_config; }) == 0);
  CHECK_FALSE(Arena(buffer, sizeof buffer).is_counting());
}

TEST_CASE("counting arena: containers take nothing and report ok", "[core][arena]") {
  Arena counter = Arena::counting();
  BoundedVector<float> v;
  CHECK(v.init(counter, 10) == Status::ok);
  CHECK(v.capacity() == 0);
  BoundedIndexPool pool;
  CHECK(pool.init(counter, 5) == Status::ok);
  BoundedRingBuffer<int> ring;
  CHECK(ring.init(counter, 3) == Status::ok);
  CHECK(ring.capacity() == 0);

  alignas(Arena::kBufferAlignment) unsigned char buffer[256];
  Arena real(buffer, sizeof buffer);
  BoundedVector<float> real_v;
  BoundedIndexPool real_pool;
  BoundedRingBuffer<int> real_ring;
  REQUIRE(real_v.init(real, 10) == Status::ok);
  REQUIRE(real_pool.init(real, 5) == Status::ok);
  REQUIRE(real_ring.init(real, 3) == Status::ok);
  CHECK(counter.used() == real.used());
}

TEST_CASE("required_bytes is what init takes: every module, paper, ecu, reference and tiny configs",
          "[memory][required_bytes]") {
  for (const Preset& p : presets()) {
    const pipeline::PipelineConfig& c = p.config;
    INFO(p.name << " preset");
    REQUIRE(c.validate() == Status::ok);
    check_exact<cluster::Preprocessor>(cluster::Preprocessor::required_bytes(c.preprocess),
                                       [&](cluster::Preprocessor& m, Arena& a) { return m.init(c.preprocess, a); });
    check_exact<cluster::Clusterer>(cluster::Clusterer::required_bytes(c.cluster),
                                    [&](cluster::Clusterer& m, Arena& a) { return m.init(c.cluster, a); });
    const std::size_t k = c.cluster.max_clusters;
    const std::size_t points = c.cluster.max_input_points;
    check_exact<cluster::ClusterSet>(cluster::ClusterSet::required_bytes(k, points),
                                     [&](cluster::ClusterSet& m, Arena& a) { return m.init(a, k, points); });
    check_exact<label::Annotator>(label::Annotator::required_bytes(c.annotator),
                                  [&](label::Annotator& m, Arena& a) { return m.init(c.annotator, a); });
    check_exact<track::Tracker>(track::Tracker::required_bytes(c.tracker),
                                [&](track::Tracker& m, Arena& a) { return m.init(c.tracker, a); });
    check_exact<label::Discriminator>(label::Discriminator::required_bytes(c.discriminator),
                                      [&](label::Discriminator& m, Arena& a) { return m.init(c.discriminator, a); });
    check_exact<label::SampleBatch>(label::SampleBatch::required_bytes(c.discriminator),
                                    [&](label::SampleBatch& m, Arena& a) { return m.init(a, c.discriminator); });
    check_exact<orf::Forest>(orf::Forest::required_bytes(c.forest),
                             [&](orf::Forest& m, Arena& a) { return m.init(c.forest, a); });
    check_exact<pipeline::Pipeline>(pipeline::Pipeline::required_bytes(c),
                                    [&](pipeline::Pipeline& m, Arena& a) { return m.init(c, a, nullptr); });
    CHECK(orf::Forest::required_bytes(c.forest) <= c.forest.memory_budget_bytes);
  }
}

TEST_CASE("required_bytes of the forest: the pools fill the budget, one more slot would not fit", "[memory][orf]") {
  for (const Preset& p : presets()) {
    const orf::ForestConfig& c = p.config.forest;
    INFO(p.name << " preset");
    const orf::ForestPools pools = orf::Forest::pools(c);
    REQUIRE(pools.leaf_slots > 0);
    CHECK(orf::Forest::budget_for_leaf_slots(c, pools.leaf_slots) == orf::Forest::required_bytes(c));
    CHECK(orf::Forest::budget_for_leaf_slots(c, pools.leaf_slots + 1) > c.memory_budget_bytes);
  }
}

TEST_CASE("required_bytes is 0 for an invalid config", "[memory][required_bytes]") {
  pipeline::PipelineConfig c = pipeline::PipelineConfig::paper();
  c.forest.num_trees = 0;
  CHECK(orf::Forest::required_bytes(c.forest) == 0);
  CHECK(pipeline::Pipeline::required_bytes(c) == 0);
  track::TrackerConfig t;
  t.max_tracks = 0;
  CHECK(track::Tracker::required_bytes(t) == 0);
  CHECK(label::SampleBatch::required_bytes(0, 61) == 0);
}
