// libFuzzer target: CompactModel::open on arbitrary bytes, as given and with the CRC
// resealed (so the structural checks are what refuses); an opened model predicts, walks
// every tree and stays inside the bytes.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fuzz_support.hpp"
#include "otl/orf/compact_model.hpp"

namespace {

void use(const otl::orf::CompactModel& model) {
  // open() bounds the class and feature counts (orf_limits), so these stay small.
  std::vector<float> features(model.num_features(), 0.5F);
  std::vector<float> distribution(model.num_classes(), 0.0F);
  std::uint32_t label = 0;
  if (model.predict(otl::Span<const float>(features.data(), features.size()),
                    otl::Span<float>(distribution.data(), distribution.size()), label) != otl::Status::ok) {
    __builtin_trap();  // an open model predicts every finite sample
  }
  if (label >= model.num_classes()) __builtin_trap();
  std::uint32_t histogram[64] = {};
  std::uint32_t leaves = 0;
  for (std::size_t t = 0; t < model.num_trees(); ++t) {
    if (model.add_depth_histogram(t, otl::Span<std::uint32_t>(histogram, 64)) != otl::Status::ok) __builtin_trap();
    leaves += model.tree_shape(t).leaf_count;
  }
  if (leaves != model.total_leaves()) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    otl::orf::CompactModel model;
    if (model.open(otl::ConstByteSpan(data, size)) == otl::Status::ok) use(model);
  }
  const std::vector<std::uint8_t> sealed = otl::fuzz::with_crc_resealed(data, size);
  otl::orf::CompactModel model;
  if (model.open(otl::ConstByteSpan(sealed.data(), sealed.size())) == otl::Status::ok) use(model);
  return 0;
}
