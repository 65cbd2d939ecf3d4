// libFuzzer target: the ORF checkpoint decoder (Forest::read_checkpoint_config +
// restore_checkpoint) on arbitrary bytes with the CRC resealed.  A restored forest learns,
// predicts, and writes a checkpoint that restores and writes again to the same bytes.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "fuzz_support.hpp"
#include "otl/orf/forest.hpp"

namespace {

// A config asking for more arena than this is refused by the fuzz target (not by the
// library): the fuzzer would spend its time in memset.
constexpr std::size_t kMaxArenaBytes = 64U << 20;

void restore(const std::vector<std::uint8_t>& bytes) {
  const otl::ConstByteSpan span(bytes.data(), bytes.size());
  otl::orf::ForestConfig config;
  if (otl::orf::Forest::read_checkpoint_config(span, config) != otl::Status::ok) return;
  const std::size_t need = otl::orf::Forest::required_bytes(config);
  if (need == 0 || need > kMaxArenaBytes) return;
  std::vector<unsigned char> buffer(need);
  otl::Arena arena(buffer.data(), buffer.size());
  otl::orf::Forest forest;
  if (forest.init(config, arena) != otl::Status::ok) return;
  if (forest.restore_checkpoint(span) != otl::Status::ok) return;

  // Written back and restored again, the state writes the same bytes (the decoder kept
  // every field it accepted; the first write may renumber leaf slots).
  std::vector<std::uint8_t> first(forest.checkpoint_bytes());
  std::size_t written = 0;
  if (forest.write_checkpoint(otl::ByteSpan(first.data(), first.size()), written) != otl::Status::ok) __builtin_trap();
  first.resize(written);
  {
    std::vector<unsigned char> buffer2(need);
    otl::Arena arena2(buffer2.data(), buffer2.size());
    otl::orf::Forest copy;
    if (copy.init(config, arena2) != otl::Status::ok) __builtin_trap();
    if (copy.restore_checkpoint(otl::ConstByteSpan(first.data(), first.size())) != otl::Status::ok) __builtin_trap();
    std::vector<std::uint8_t> second(copy.checkpoint_bytes());
    std::size_t written2 = 0;
    if (copy.write_checkpoint(otl::ByteSpan(second.data(), second.size()), written2) != otl::Status::ok) __builtin_trap();
    if (written2 != written || std::memcmp(first.data(), second.data(), written) != 0) __builtin_trap();
  }

  std::vector<float> x(config.num_features, 0.25F);
  std::vector<float> distribution(config.num_classes, 0.0F);
  std::uint32_t label = 0;
  if (forest.predict(otl::Span<const float>(x.data(), x.size()), otl::Span<float>(distribution.data(), distribution.size()),
                     label) != otl::Status::ok) {
    __builtin_trap();
  }
  for (std::uint32_t k = 0; k < config.num_classes && k < 4; ++k) {
    (void)forest.update(otl::Span<const float>(x.data(), x.size()), k);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  restore(otl::fuzz::with_crc_resealed(data, size));
  return 0;
}
