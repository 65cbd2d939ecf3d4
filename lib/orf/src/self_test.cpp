#include "otl/orf/self_test.hpp"

#include "otl/core/arena.hpp"
#include "otl/orf/compact_model.hpp"
#include "otl/orf/forest.hpp"

namespace otl::orf {
namespace {

constexpr std::size_t kForestStorageBytes = 40 * 1024;

ForestConfig self_test_config() noexcept {
  ForestConfig c;
  c.num_classes = 2;
  c.num_features = 2;
  c.num_trees = 4;
  c.max_depth = 6;
  c.num_random_tests = 8;
  c.counter_threshold = 8;
  c.memory_budget_bytes = kForestStorageBytes;  // the pools the static storage holds
  c.seed = 7;
  return c;
}

/// Toy sample i: class 1 when x0 + x1 > 1 on a 7 x 7 grid (skipping the boundary).
bool toy_sample(std::uint32_t i, float* x, std::uint32_t& label) noexcept {
  const std::uint32_t a = i % 7U;
  const std::uint32_t b = (i / 7U) % 7U;
  if (a + b == 6U) return false;
  x[0] = static_cast<float>(a) / 6.0F;
  x[1] = static_cast<float>(b) / 6.0F;
  label = a + b > 6U ? 1U : 0U;
  return true;
}

alignas(16) std::uint8_t g_forest_storage[kForestStorageBytes];
std::uint8_t g_model_storage[4096];

}  // namespace

std::uint32_t self_test() noexcept {
  const ForestConfig config = self_test_config();
  if (Forest::required_bytes(config) > sizeof g_forest_storage) return kSelfTestInit;
  Arena arena(g_forest_storage, sizeof g_forest_storage);
  Forest forest;
  if (forest.init(config, arena) != Status::ok) return kSelfTestInit;
  float x[2];
  std::uint32_t label = 0;
  for (std::uint32_t epoch = 0; epoch < 10; ++epoch) {
    for (std::uint32_t i = 0; i < 49; ++i) {
      if (toy_sample(i, x, label)) (void)forest.update(Span<const float>(x, 2), label);
    }
  }
  std::size_t written = 0;
  if (forest.write_compact_model(ByteSpan(g_model_storage, sizeof g_model_storage), written) != Status::ok) {
    return kSelfTestModelWrite;
  }
  CompactModel model;
  if (model.open(ConstByteSpan(g_model_storage, written)) != Status::ok) return kSelfTestModelRead;
  std::uint32_t failures = 0;
  float distribution[2];
  for (std::uint32_t i = 0; i < 49; ++i) {
    std::uint32_t compact_label = 0;
    if (!toy_sample(i, x, label)) continue;
    if (model.predict(Span<const float>(x, 2), Span<float>(distribution, 2), compact_label) != Status::ok ||
        compact_label != label) {
      failures |= kSelfTestPrediction;
    }
  }
  g_model_storage[written / 2] ^= 0x10U;
  if (model.open(ConstByteSpan(g_model_storage, written)) == Status::ok) failures |= kSelfTestCorruptionMissed;
  return failures;
}

}  // namespace otl::orf
