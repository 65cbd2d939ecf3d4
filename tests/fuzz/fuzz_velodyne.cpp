// libFuzzer target: the velodyne .bin decoder on arbitrary bytes.
#include <cstddef>
#include <cstdint>

#include "otl/kitti/velodyne.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto cloud = otl::kitti::parse_velodyne(data, size, "fuzz.bin");
  if (cloud.ok() && cloud.value().points.size() != size / 16) __builtin_trap();
  if (!cloud.ok() && size % 16 == 0) __builtin_trap();
  return 0;
}
