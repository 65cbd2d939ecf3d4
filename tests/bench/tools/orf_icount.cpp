// Instruction-count and equivalence driver for the orf hot paths (not built by CMake; see
// docs/benchmarks.md, "## orf"): learns the bench stream, then 1000 update / Forest::predict /
// CompactModel::predict calls in noinline functions for callgrind, and prints CRCs of compact
// models, checkpoints and all predictions of five forests to compare two commits bit for bit.
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <vector>
#include "test_orf_support.hpp"
#include "otl/core/crc32.hpp"
#include "otl/orf/compact_model.hpp"

static std::uint32_t g_crc = 0;
static void mix(const void* p, std::size_t n) {
  g_crc = otl::crc32(otl::ConstByteSpan(static_cast<const std::uint8_t*>(p), n)) ^ (g_crc * 2654435761U);
}

__attribute__((noinline)) void measured_update(otl::orf::Forest& f, const orf_test::Samples& s, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) (void)f.update(s.row(i), s.labels[i]);
}
__attribute__((noinline)) void measured_predict(const otl::orf::Forest& f, const orf_test::Samples& s, std::size_t n) {
  float d[3]; std::uint32_t l = 0;
  for (std::size_t i = 0; i < n; ++i) { (void)f.predict(s.row(i), otl::Span<float>(d, 3), l); mix(d, sizeof d); mix(&l, 4); }
}
__attribute__((noinline)) void measured_compact(const otl::orf::CompactModel& m, const orf_test::Samples& s, std::size_t n) {
  float d[3]; std::uint32_t l = 0;
  for (std::size_t i = 0; i < n; ++i) { (void)m.predict(s.row(i), otl::Span<float>(d, 3), l); mix(d, sizeof d); mix(&l, 4); }
}

int main(int argc, char** argv) {
  const bool full = argc > 1 && std::strcmp(argv[1], "full") == 0;
  otl::orf::ForestConfig config;
  config.memory_budget_bytes = otl::orf::Forest::budget_for_leaf_slots(config, config.num_trees * 512U);
  orf_test::OwnedForest f(config);
  const orf_test::Samples train = orf_test::mixed_scale(1000, 61, 1);
  const orf_test::Samples more = orf_test::mixed_scale(2000, 61, 2);
  orf_test::learn_all(f.forest, train);
  std::vector<std::uint8_t> b = orf_test::compact_bytes(f.forest);
  std::printf("model1000 crc %08x bytes %zu\n", otl::crc32(otl::ConstByteSpan(b.data(), b.size() - 4)), b.size());
  measured_update(f.forest, more, 1000);
  measured_predict(f.forest, more, 1000);
  b = orf_test::compact_bytes(f.forest);
  std::printf("model2000 crc %08x bytes %zu\n", otl::crc32(otl::ConstByteSpan(b.data(), b.size() - 4)), b.size());
  std::vector<std::uint8_t> cp = orf_test::checkpoint_bytes(f.forest);
  std::printf("checkpoint crc %08x\n", otl::crc32(otl::ConstByteSpan(cp.data(), cp.size() - 4)));
  otl::orf::CompactModel m;
  if (m.open(otl::ConstByteSpan(b.data(), b.size())) != otl::Status::ok) return 1;
  measured_compact(m, more, 1000);
  std::printf("predictions crc %08x\n", g_crc);
  if (full) {  // 20-epoch forest + other configs for equivalence
    std::vector<std::uint32_t> order(train.size());
    for (int variant = 0; variant < 4; ++variant) {
      otl::orf::ForestConfig c = config;
      if (variant == 1) c.num_projection_features = 3;
      if (variant == 2) { c.score_formula = otl::orf::ScoreFormula::reference; c.feature_scaling = otl::orf::FeatureScaling::common; }
      if (variant == 3) { c.num_projection_features = 1; c.num_random_tests = 7; c.memory_budget_bytes = otl::orf::Forest::budget_for_leaf_slots(c, c.num_trees * 32U); }
      orf_test::OwnedForest g(c);
      (void)g.forest.train(otl::Span<const float>(train.rows.data(), train.rows.size()),
                         otl::Span<const std::uint32_t>(train.labels.data(), train.size()),
                         otl::Span<std::uint32_t>(order.data(), order.size()), variant == 0 ? 20 : 5);
      g_crc = 0;
      measured_predict(g.forest, more, 2000);
      b = orf_test::compact_bytes(g.forest);
      cp = orf_test::checkpoint_bytes(g.forest);
      otl::orf::CompactModel m2;
      (void)m2.open(otl::ConstByteSpan(b.data(), b.size()));
      measured_compact(m2, more, 2000);
      std::printf("variant %d model %08x ckpt %08x pred %08x oob %llu/%llu\n", variant, otl::crc32(otl::ConstByteSpan(b.data(), b.size() - 4)),
                  otl::crc32(otl::ConstByteSpan(cp.data(), cp.size() - 4)), g_crc,
                  (unsigned long long)g.forest.stats().oob_errors, (unsigned long long)g.forest.stats().oob_samples);
    }
  }
  return 0;
}
