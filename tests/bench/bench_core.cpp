// Core hot paths: the PRNG draws and CRC-32 that the classifier and the model files use.
// Baseline: std::mt19937 for the PRNG, a bitwise CRC for the table-driven one.
#include <cstdint>
#include <random>
#include <vector>

#include "bench.hpp"
#include "otl/core/crc32.hpp"
#include "otl/core/random.hpp"

namespace {
volatile std::uint64_t g_sink = 0;

std::uint32_t crc32_bitwise(const std::vector<std::uint8_t>& data) {
  std::uint32_t c = 0xFFFFFFFFU;
  for (std::uint8_t b : data) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320U & (0U - (c & 1U)));
  }
  return ~c;
}
}  // namespace

int main(int argc, char** argv) {
  const otl::bench::Options options = otl::bench::parse_options(argc, argv);
  constexpr int kDraws = 100000;

  std::mt19937 mt(1U);
  const auto mt_time = otl::bench::time_runs(options.repeat, [&] {
    std::uint64_t s = 0;
    for (int i = 0; i < kDraws; ++i) s += mt();
    g_sink = s;
  });
  otl::Pcg32 pcg(1U);
  const auto pcg_time = otl::bench::time_runs(options.repeat, [&] {
    std::uint64_t s = 0;
    for (int i = 0; i < kDraws; ++i) s += pcg.next_u32();
    g_sink = s;
  });
  const auto poisson_time = otl::bench::time_runs(options.repeat, [&] {
    std::uint64_t s = 0;
    for (int i = 0; i < kDraws; ++i) s += pcg.poisson(1.0);
    g_sink = s;
  });
  otl::bench::report("std::mt19937 x100k (baseline)", mt_time);
  otl::bench::report("Pcg32::next_u32 x100k", pcg_time, &mt_time);
  otl::bench::report("Pcg32::poisson(1) x100k", poisson_time, &mt_time);

  std::vector<std::uint8_t> data(1 << 20);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<std::uint8_t>(i * 2654435761U >> 24);
  const auto bitwise_time = otl::bench::time_runs(options.repeat, [&] { g_sink = crc32_bitwise(data); });
  const auto table_time = otl::bench::time_runs(options.repeat, [&] {
    g_sink = otl::crc32(otl::ConstByteSpan(data.data(), data.size()));
  });
  otl::bench::report("CRC-32 bitwise 1 MiB (baseline)", bitwise_time);
  otl::bench::report("otl::crc32 1 MiB", table_time, &bitwise_time);
  return 0;
}
