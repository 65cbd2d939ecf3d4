// The two persistent forms: the compact inference model (read in place) and the full
// checkpoint.  Round trips, exact resume, and rejection of every damaged or hostile file.
#include <catch2/catch.hpp>

#include <cmath>

#include "otl/core/crc32.hpp"
#include "otl/orf/compact_model.hpp"
#include "otl/orf/self_test.hpp"
#include "test_orf_support.hpp"

using otl::ConstByteSpan;
using otl::Span;
using otl::Status;
using otl::orf::CompactModel;
using otl::orf::ForestConfig;

namespace {

using orf_test::reseal;
using orf_test::tiny_config;
using orf_test::TinyForest;
using orf_test::view;

/// How many single-bit flips of bytes `accepts` takes (bytes are restored after each).
template <class Accepts>
std::size_t accepted_bit_flips(std::vector<std::uint8_t>& bytes, Accepts accepts) {
  std::size_t accepted = 0;
  for (std::size_t bit = 0; bit < bytes.size() * 8; ++bit) {
    bytes[bit / 8] ^= static_cast<std::uint8_t>(1U << (bit % 8));
    accepted += accepts(view(bytes)) ? 1U : 0U;
    bytes[bit / 8] ^= static_cast<std::uint8_t>(1U << (bit % 8));
  }
  return accepted;
}

/// How many proper prefixes of bytes `accepts` takes.
template <class Accepts>
std::size_t accepted_truncations(const std::vector<std::uint8_t>& bytes, Accepts accepts) {
  std::size_t accepted = 0;
  for (std::size_t size = 0; size < bytes.size(); ++size) accepted += accepts(ConstByteSpan(bytes.data(), size)) ? 1U : 0U;
  return accepted;
}

/// Exercises every read path of an opened (possibly hostile) model.
void exercise(const CompactModel& model) {
  std::vector<float> x(model.num_features(), 0.25F);
  std::vector<float> distribution(model.num_classes());
  std::uint32_t label = 0;
  for (float v : {-1e6F, 0.0F, 0.5F, 1e6F}) {
    x.assign(x.size(), v);
    (void)model.predict(Span<const float>(x.data(), x.size()), Span<float>(distribution.data(), distribution.size()), label);
  }
  std::uint32_t histogram[8] = {};
  for (std::size_t t = 0; t < model.num_trees(); ++t) {
    (void)model.tree_shape(t);
    (void)model.add_depth_histogram(t, Span<std::uint32_t>(histogram, 8));
  }
}

}  // namespace

TEST_CASE("compact model: layout sizes, and the same class as the full forest on >= 99.9 % of samples") {
  ForestConfig c;  // F = 61, K = 3, P = 2
  c.num_trees = 30;
  orf_test::set_nodes_per_tree(c, 255);
  orf_test::OwnedForest f(c);
  const orf_test::Samples train = orf_test::mixed_scale(1000, 61, 31);
  const orf_test::Samples test = orf_test::mixed_scale(3000, 61, 32);
  orf_test::learn_all(f.forest, train);
  const std::vector<std::uint8_t> bytes = orf_test::compact_bytes(f.forest);
  CompactModel model;
  REQUIRE(model.open(view(bytes)) == Status::ok);
  CHECK(model.num_classes() == 3);
  CHECK(model.num_features() == 61);
  CHECK(model.num_trees() == 30);
  CHECK(model.node_record_bytes() == 8);  // <= 8 bytes per split node at P = 2
  std::uint32_t nodes = 0;
  for (std::size_t t = 0; t < 30; ++t) {
    const otl::orf::CompactTreeShape shape = model.tree_shape(t);
    const otl::orf::TreeInfo info = f.forest.tree_info(t);
    CHECK(shape.node_count == info.node_count);
    CHECK(shape.leaf_count == info.leaf_count);
    CHECK(shape.depth == info.depth);
    nodes += shape.node_count;
  }
  CHECK(model.total_nodes() == nodes);
  CHECK(bytes.size() == otl::orf::kCompactModelHeaderBytes + 8 * 61 + 4 * 30 + 8 * nodes + 2 * 3 * model.total_leaves() + 4);

  std::size_t agree = 0;
  float worst = 0.0F;
  for (std::size_t i = 0; i < test.size(); ++i) {
    float full[3];
    float compact[3];
    std::uint32_t full_label = 0;
    std::uint32_t compact_label = 0;
    REQUIRE(f.forest.predict(test.row(i), Span<float>(full, 3), full_label) == Status::ok);
    REQUIRE(model.predict(test.row(i), Span<float>(compact, 3), compact_label) == Status::ok);
    agree += full_label == compact_label ? 1U : 0U;
    for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(full[k] - compact[k]));
  }
  CHECK(static_cast<double>(agree) >= 0.999 * static_cast<double>(test.size()));
  CHECK(worst < 1e-4F);  // leaf quantization only: routing is bit-identical
  CHECK(orf_test::accuracy(model, test) > 0.5);
}

TEST_CASE("writers report a buffer that is too small") {
  TinyForest tiny;
  std::vector<std::uint8_t> small(tiny.owned.forest.compact_model_bytes() - 1);
  std::size_t written = 7;
  CHECK(tiny.owned.forest.write_compact_model(otl::ByteSpan(small.data(), small.size()), written) == Status::out_of_bounds);
  CHECK(written == 0);
  small.resize(tiny.owned.forest.checkpoint_bytes() - 1);
  CHECK(tiny.owned.forest.write_checkpoint(otl::ByteSpan(small.data(), small.size()), written) == Status::out_of_bounds);
  otl::orf::Forest uninitialised;
  CHECK(uninitialised.write_compact_model(otl::ByteSpan(small.data(), small.size()), written) == Status::not_initialized);
}

TEST_CASE("checkpoint: train A, checkpoint, load, train B == train A then B, byte for byte") {
  ForestConfig c = orf_test::small_config(3, 8);
  c.num_epochs = 3;
  const orf_test::Samples s = orf_test::mixed_scale(600, 8, 41);
  std::vector<std::uint32_t> order(300);
  const auto train_half = [&](otl::orf::Forest& forest, std::size_t half) {
    const std::size_t begin = half * 300;
    orf_test::learn_all(forest, s, begin, begin + 150);  // online pass, then epochs
    (void)forest.train(Span<const float>(s.rows.data() + begin * 8, 300 * 8),
                       Span<const std::uint32_t>(s.labels.data() + begin, 300), Span<std::uint32_t>(order.data(), 300));
  };
  orf_test::OwnedForest straight(c);
  train_half(straight.forest, 0);
  const std::vector<std::uint8_t> checkpoint = orf_test::checkpoint_bytes(straight.forest);
  train_half(straight.forest, 1);

  ForestConfig stored;
  REQUIRE(otl::orf::Forest::read_checkpoint_config(view(checkpoint), stored) == Status::ok);
  CHECK(stored == c);
  orf_test::OwnedForest resumed(stored);
  REQUIRE(resumed.forest.restore_checkpoint(view(checkpoint)) == Status::ok);
  CHECK(orf_test::checkpoint_bytes(resumed.forest) == checkpoint);
  train_half(resumed.forest, 1);
  CHECK(orf_test::compact_bytes(resumed.forest) == orf_test::compact_bytes(straight.forest));
  CHECK(orf_test::checkpoint_bytes(resumed.forest) == orf_test::checkpoint_bytes(straight.forest));
  CHECK(resumed.forest.stats().samples_learned == straight.forest.stats().samples_learned);

  ForestConfig other = c;
  other.seed = 99;
  orf_test::OwnedForest mismatched(other);
  CHECK(mismatched.forest.restore_checkpoint(view(checkpoint)) == Status::invalid_argument);
}

TEST_CASE("every single-bit flip and every truncation of a small compact model is rejected") {
  TinyForest tiny;
  std::vector<std::uint8_t> bytes = orf_test::compact_bytes(tiny.owned.forest);
  CompactModel model;
  REQUIRE(model.open(view(bytes)) == Status::ok);
  INFO("model bytes " << bytes.size());
  const auto accepts = [&](ConstByteSpan b) { return model.open(b) == Status::ok; };
  CHECK(accepted_bit_flips(bytes, accepts) == 0);
  CHECK(accepted_truncations(bytes, accepts) == 0);
  CHECK(!model.is_open());
  bytes.push_back(0);
  CHECK(model.open(view(bytes)) == Status::corrupt_data);  // trailing bytes
  bytes.pop_back();
  bytes[0] ^= 1U;
  CHECK(model.open(view(bytes)) == Status::bad_magic);
  bytes[0] ^= 1U;
  bytes[4] = 3;
  CHECK(model.open(view(bytes)) == Status::unsupported_version);
  bytes[4] = 2;
  bytes[orf_test::CompactModelAt::kFeatureMap + 6] ^= 1U;  // a feature scale
  CHECK(model.open(view(bytes)) == Status::checksum_mismatch);
}

TEST_CASE("every single-bit flip and every truncation of a small checkpoint is rejected, the forest keeps its state") {
  TinyForest tiny;
  otl::orf::Forest& forest = tiny.owned.forest;
  std::vector<std::uint8_t> bytes = orf_test::checkpoint_bytes(forest);
  const std::vector<std::uint8_t> before = bytes;
  INFO("checkpoint bytes " << bytes.size());
  const auto accepts = [&](ConstByteSpan b) { return forest.restore_checkpoint(b) == Status::ok; };
  CHECK(accepted_bit_flips(bytes, accepts) == 0);
  CHECK(accepted_truncations(bytes, accepts) == 0);
  CHECK(orf_test::checkpoint_bytes(forest) == before);
  ForestConfig config;
  CHECK(otl::orf::Forest::read_checkpoint_config(ConstByteSpan(bytes.data(), 40), config) == Status::truncated);
}

TEST_CASE("hostile compact models with a valid CRC: cycles, bad indices, depth beyond the bound") {
  TinyForest tiny;
  const std::vector<std::uint8_t> good = orf_test::compact_bytes(tiny.owned.forest);
  CompactModel model;
  REQUIRE(model.open(view(good)) == Status::ok);
  REQUIRE(model.tree_shape(0).node_count >= 3);
  const std::size_t table_at = orf_test::CompactModelAt::kFeatureMap + 8 * 3;  // F = 3
  const std::size_t nodes_at = table_at + 4 * 3;                                // T = 3
  SECTION("right child pointing at itself (a cycle)") {
    std::vector<std::uint8_t> b = good;
    b[nodes_at] = 0;
    b[nodes_at + 1] = 0;
    reseal(b);
    CHECK(model.open(view(b)) == Status::corrupt_data);
  }
  SECTION("feature index >= F") {
    std::vector<std::uint8_t> b = good;
    b[nodes_at + 4] = 3;
    reseal(b);
    CHECK(model.open(view(b)) == Status::corrupt_data);
  }
  SECTION("leaf index out of order") {
    std::vector<std::uint8_t> b = good;
    b[nodes_at + 8] = static_cast<std::uint8_t>(b[nodes_at + 8] + 1U);  // node 1 is the root's left subtree start
    reseal(b);
    CHECK(model.open(view(b)) == Status::corrupt_data);
  }
  SECTION("node counts that do not add up") {
    std::vector<std::uint8_t> b = good;
    b[table_at] = static_cast<std::uint8_t>(b[table_at] + 2U);
    reseal(b);
    CHECK(model.open(view(b)) == Status::corrupt_data);
  }
  SECTION("a chain deeper than 255") {
    // One tree: 300 splits each with its right child a leaf, left child the next split; in
    // format 1 (24-byte header, no release stamp), which the reader keeps checking alike.
    const std::uint32_t splits = 300;
    const std::uint32_t nodes = 2 * splits + 1;
    const std::uint32_t leaves = splits + 1;
    std::vector<std::uint8_t> b(24 + 8 * 2 + 4 + 8 * nodes + 4 * leaves + 4, 0);
    const auto put16 = [&](std::size_t at, std::uint32_t v) {
      b[at] = static_cast<std::uint8_t>(v);
      b[at + 1] = static_cast<std::uint8_t>(v >> 8);
    };
    const auto put32 = [&](std::size_t at, std::uint32_t v) {
      put16(at, v & 0xFFFFU);
      put16(at + 2, v >> 16);
    };
    put32(0, otl::orf::kCompactModelMagic);
    put16(4, 1);
    b[6] = 2;
    b[7] = 2;
    put16(8, 2);
    put16(10, 1);
    put32(12, nodes);
    put32(16, leaves);
    put32(20, static_cast<std::uint32_t>(b.size()));
    put16(40, nodes);
    put16(42, leaves);
    // Pre-order: split i at index 2i, its left split at 2i + 2, its right leaf at ... the
    // right child comes after the whole left subtree, so build it from the bottom.
    std::uint32_t index = 0;
    std::uint32_t leaf = 0;
    std::vector<std::uint32_t> right_of(splits);
    for (std::uint32_t i = 0; i < splits; ++i) {
      const std::size_t at = 44 + 8 * static_cast<std::size_t>(index);
      b[at + 4] = 0;
      b[at + 5] = 1;
      b[at + 6] = 1;
      b[at + 7] = 1;
      right_of[i] = index;
      ++index;
    }
    put16(44 + 8 * static_cast<std::size_t>(index), 0x8000U | leaf++);  // deepest left leaf
    ++index;
    for (std::uint32_t i = splits; i-- > 0;) {  // right leaves, innermost first in pre-order
      put16(44 + 8 * static_cast<std::size_t>(right_of[i]), index);
      put16(44 + 8 * static_cast<std::size_t>(index), 0x8000U | leaf++);
      ++index;
    }
    reseal(b);
    CHECK(model.open(view(b)) == Status::corrupt_data);
  }
}

TEST_CASE("with the CRC bypassed, damaged models and checkpoints never make a reader leave its bytes (ASan)") {
  TinyForest tiny;
  std::vector<std::uint8_t> model_bytes = orf_test::compact_bytes(tiny.owned.forest);
  std::vector<std::uint8_t> checkpoint = orf_test::checkpoint_bytes(tiny.owned.forest);
  CompactModel model;
  std::size_t structurally_rejected = 0;
  for (std::size_t bit = 0; bit < model_bytes.size() * 8; ++bit) {
    model_bytes[bit / 8] ^= static_cast<std::uint8_t>(1U << (bit % 8));
    // Exact-size copy, so ASan sees any read past the end.
    const std::vector<std::uint8_t> copy = model_bytes;
    if (otl::orf::detail::open_compact_model(view(copy), false, model) == Status::ok) {
      exercise(model);
    } else {
      ++structurally_rejected;
    }
    model_bytes[bit / 8] ^= static_cast<std::uint8_t>(1U << (bit % 8));
  }
  CHECK(structurally_rejected > 0);
  otl::Pcg32 rng(77);
  for (int round = 0; round < 3000; ++round) {  // multi-byte damage
    std::vector<std::uint8_t> copy = model_bytes;
    for (int k = 0; k < 4; ++k) copy[rng.uniform_u32(static_cast<std::uint32_t>(copy.size()))] = static_cast<std::uint8_t>(rng.next_u32());
    if (otl::orf::detail::open_compact_model(view(copy), false, model) == Status::ok) exercise(model);
  }

  orf_test::OwnedForest target(tiny_config());
  const orf_test::Samples s = orf_test::mixed_scale(20, 3, 5);
  std::size_t restored = 0;
  for (std::size_t bit = 0; bit < checkpoint.size() * 8; bit += 3) {
    checkpoint[bit / 8] ^= static_cast<std::uint8_t>(1U << (bit % 8));
    const std::vector<std::uint8_t> copy = checkpoint;
    if (otl::orf::detail::restore_checkpoint_without_checksum(target.forest, view(copy)) == Status::ok) {
      ++restored;  // a flip in a counter or a threshold is still a consistent state: keep learning on it
      for (std::size_t i = 0; i < s.size(); ++i) (void)target.forest.update(s.row(i), s.labels[i] % 2U);
      const std::vector<std::uint8_t> written = orf_test::compact_bytes(target.forest);
      CHECK(model.open(view(written)) == Status::ok);
    }
    checkpoint[bit / 8] ^= static_cast<std::uint8_t>(1U << (bit % 8));
  }
  CHECK(restored < checkpoint.size() * 8 / 3);
}

TEST_CASE("the embedded self-test passes on the host") { CHECK(otl::orf::self_test() == 0U); }
