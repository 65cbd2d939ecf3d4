// Online Random Forest hot paths at the paper's size (T = 100, 30 tests, 2-feature
// projections, F = 61, K = 3) after 1000 samples: update, predict (full forest and compact
// model), and opening the compact model.  Baselines in the same run: the bare arithmetic of
// T x N projections for update, T x depth projections for predict, and a CRC + copy of the
// model bytes for loading.
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <cstring>
#include <vector>

#include "../test_orf_support.hpp"
#include "bench.hpp"
#include "otl/core/crc32.hpp"
#include "otl/orf/compact_model.hpp"

namespace {

volatile float g_sink = 0.0F;

/// The irreducible arithmetic of one update: T x N two-feature projections and compares.
float projections_baseline(const std::vector<float>& x, const std::vector<std::uint16_t>& features,
                           const std::vector<float>& weights) {
  float acc = 0.0F;
  for (std::size_t i = 0; i + 1 < features.size(); i += 2) {
    const float g = weights[i] * x[features[i]] + weights[i + 1] * x[features[i + 1]];
    acc += g > 0.5F ? 1.0F : 0.0F;
  }
  return acc;
}

struct Setup {
  const char* name;
  std::uint32_t epochs;
};

void run(const otl::bench::Options& options, const Setup& setup) {
  otl::orf::ForestConfig config;  // paper defaults: T 100, N 30, P 2, counter 50, depth 50
  config.memory_budget_bytes = otl::orf::Forest::budget_for_leaf_slots(config, config.num_trees * 512U);
  orf_test::OwnedForest f(config);
  const orf_test::Samples train = orf_test::mixed_scale(1000, 61, 1);
  const orf_test::Samples more = orf_test::mixed_scale(2000, 61, 2);
  std::vector<std::uint32_t> order(train.size());
  if (setup.epochs <= 1) {
    orf_test::learn_all(f.forest, train);
  } else {
    (void)f.forest.train(otl::Span<const float>(train.rows.data(), train.rows.size()),
                         otl::Span<const std::uint32_t>(train.labels.data(), train.size()),
                         otl::Span<std::uint32_t>(order.data(), order.size()), setup.epochs);
  }
  std::uint64_t nodes = 0;
  for (std::size_t t = 0; t < config.num_trees; ++t) nodes += f.forest.tree_info(t).node_count;
  std::printf("-- %s: %llu nodes in %u trees, arena %zu bytes, model %zu bytes, checkpoint %zu bytes\n", setup.name,
              static_cast<unsigned long long>(nodes), config.num_trees, f.forest.memory_footprint(),
              f.forest.compact_model_bytes(), f.forest.checkpoint_bytes());

  constexpr std::size_t kBatch = 100;
  std::vector<float> distribution(3);
  std::uint32_t label = 0;
  std::size_t next = 0;
  // Per-sample times: each run handles kBatch samples; divide by kBatch.
  const auto per_sample = [&](otl::bench::Timing t) {
    t.median_us /= kBatch;
    t.p10_us /= kBatch;
    t.p90_us /= kBatch;
    return t;
  };
  otl::Pcg32 rng(3);
  std::vector<std::uint16_t> features(2U * config.num_trees * config.num_random_tests);
  std::vector<float> weights(features.size());
  for (std::size_t i = 0; i < features.size(); ++i) {
    features[i] = static_cast<std::uint16_t>(rng.uniform_u32(61));
    weights[i] = rng.uniform_float(-1.0F, 1.0F);
  }
  std::vector<float> x(61, 0.3F);
  const auto baseline_update = per_sample(otl::bench::time_runs(options.repeat, [&] {
    for (std::size_t i = 0; i < kBatch; ++i) g_sink = projections_baseline(x, features, weights);
  }));
  std::size_t update_samples = 0;
  const std::clock_t cpu_start = std::clock();
  const auto update = per_sample(otl::bench::time_runs(options.repeat, [&] {
    for (std::size_t i = 0; i < kBatch; ++i, next = (next + 1) % more.size()) {
      (void)f.forest.update(more.row(next), more.labels[next]);
    }
    update_samples += kBatch;
  }));
  // Process CPU time of the same loop (the machine is shared: wall time includes waiting).
  const double update_cpu_us = 1e6 * static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC /
                               static_cast<double>(update_samples == 0 ? 1 : update_samples);
  // Predict baseline: T trees x ~12 levels of one projection each.
  const std::vector<std::uint16_t> predict_features(features.begin(), features.begin() + 2 * 100 * 12);
  const std::vector<float> predict_weights(weights.begin(), weights.begin() + 2 * 100 * 12);
  const auto baseline_predict = per_sample(otl::bench::time_runs(options.repeat, [&] {
    for (std::size_t i = 0; i < kBatch; ++i) g_sink = projections_baseline(x, predict_features, predict_weights);
  }));
  const auto predict = per_sample(otl::bench::time_runs(options.repeat, [&] {
    for (std::size_t i = 0; i < kBatch; ++i) {
      (void)f.forest.predict(more.row(i), otl::Span<float>(distribution.data(), 3), label);
      g_sink = distribution[0];
    }
  }));
  const std::vector<std::uint8_t> bytes = orf_test::compact_bytes(f.forest);
  otl::orf::CompactModel model;
  const auto open = otl::bench::time_runs(options.repeat, [&] {
    (void)model.open(otl::ConstByteSpan(bytes.data(), bytes.size()));
  });
  std::vector<std::uint8_t> copy(bytes.size());
  const auto baseline_open = otl::bench::time_runs(options.repeat, [&] {
    std::memcpy(copy.data(), bytes.data(), bytes.size());
    g_sink = static_cast<float>(otl::crc32(otl::ConstByteSpan(copy.data(), copy.size())));
  });
  const auto compact_predict = per_sample(otl::bench::time_runs(options.repeat, [&] {
    for (std::size_t i = 0; i < kBatch; ++i) {
      (void)model.predict(more.row(i), otl::Span<float>(distribution.data(), 3), label);
      g_sink = distribution[0];
    }
  }));
  otl::bench::report("T x N projections, per sample (baseline)", baseline_update);
  otl::bench::report("Forest::update, per sample", update, &baseline_update);
  std::printf("Forest::update, process CPU time per sample (mean of all runs): %.2f us\n", update_cpu_us);
  otl::bench::report("T x 12 projections, per sample (baseline)", baseline_predict);
  otl::bench::report("Forest::predict, per sample", predict, &baseline_predict);
  otl::bench::report("CompactModel::predict, per sample", compact_predict, &baseline_predict);
  otl::bench::report("memcpy + crc32 of the model (baseline)", baseline_open);
  otl::bench::report("CompactModel::open (validate all)", open, &baseline_open);
}

}  // namespace

int main(int argc, char** argv) {
  const otl::bench::Options options = otl::bench::parse_options(argc, argv);
  run(options, Setup{"online pass over 1000 samples", 1});
  run(options, Setup{"1000 samples x 20 epochs (paper's batch mode)", 20});
  return 0;
}
