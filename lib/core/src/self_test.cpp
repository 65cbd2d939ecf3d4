#include "otl/core/self_test.hpp"

#include <cstring>

#include "otl/core/byte_io.hpp"
#include "otl/core/crc32.hpp"
#include "otl/core/det_math.hpp"
#include "otl/core/index_pool.hpp"
#include "otl/core/random.hpp"
#include "otl/core/ring_buffer.hpp"
#include "otl/core/static_vector.hpp"

namespace otl {

const std::uint64_t kRandomGoldenFingerprint = 0xef6d4b9467f6bce5ULL;  // recorded on x86-64, g++ 12

namespace {

constexpr std::uint64_t kFnvPrime = 1099511628211ULL;

template <class T>
std::uint64_t bits_of(T value) noexcept {
  static_assert(sizeof(T) <= sizeof(std::uint64_t), "fits in 64 bits");
  std::uint64_t out = 0;
  std::memcpy(&out, &value, sizeof value);
  return out;
}

bool pcg_reference_ok() noexcept {
  // pcg32_srandom_r(42, 54) of the PCG reference implementation (its pcg32-demo output).
  static const std::uint32_t kExpected[] = {0xa15c02b7U, 0x7b47f409U, 0xba1d3330U,
                                            0x83d2f293U, 0xbfa4784bU, 0xcbed606eU};
  Pcg32 rng(42U, 54U);
  for (std::uint32_t want : kExpected) {
    if (rng.next_u32() != want) return false;
  }
  return true;
}

bool crc_ok() noexcept {
  const char* text = "123456789";
  return crc32(ConstByteSpan(reinterpret_cast<const std::uint8_t*>(text), 9)) == 0xCBF43926U;
}

bool containers_ok() noexcept {
  StaticVector<int, 3> v;
  for (int i = 0; i < 5; ++i) (void)v.push_back(i);
  if (v.size() != 3 || v.dropped() != 2 || v[2] != 2) return false;
  StaticRingBuffer<int, 2> r;
  (void)r.push_overwrite(1);
  (void)r.push_overwrite(2);
  (void)r.push_overwrite(3);
  if (r.size() != 2 || r[0] != 2 || r.overwritten() != 1) return false;
  StaticIndexPool<2> pool;
  const auto a = pool.acquire();
  const auto b = pool.acquire();
  if (a == b || pool.acquire() != IndexPoolRef::kInvalid) return false;
  if (pool.release(a) != Status::ok || pool.release(a) == Status::ok) return false;
  return true;
}

bool byte_io_ok() noexcept {
  std::uint8_t buffer[12] = {};
  ByteWriter w(ByteSpan(buffer, sizeof buffer));
  (void)w.write_u32(0x01020304U);
  (void)w.write_f64(-2.5);
  if (w.status() != Status::ok || buffer[0] != 0x04) return false;
  ByteReader rd(w.written());
  std::uint32_t u = 0;
  double d = 0;
  (void)rd.read_u32(u);
  (void)rd.read_f64(d);
  std::uint8_t extra = 0;
  return rd.status() == Status::ok && u == 0x01020304U && d == -2.5 &&
         rd.read_u8(extra) == Status::truncated;
}

bool det_math_ok() noexcept {
  const double e = det_exp(1.0);
  const double l = det_log(10.0);
  return e > 2.718281828459044 && e < 2.718281828459047 && l > 2.302585092994044 && l < 2.302585092994047;
}

}  // namespace

std::uint64_t random_fingerprint(std::uint64_t seed, std::uint64_t stream, int rounds) noexcept {
  Pcg32 rng(seed, stream);
  std::uint64_t mix = 1469598103934665603ULL;
  for (int i = 0; i < rounds; ++i) {
    mix = (mix ^ bits_of(rng.uniform_float())) * kFnvPrime;
    mix = (mix ^ rng.poisson(1.0)) * kFnvPrime;
    mix = (mix ^ bits_of(rng.normal())) * kFnvPrime;
  }
  return mix;
}

std::uint32_t core_self_test() noexcept {
  std::uint32_t failures = 0;
  if (!pcg_reference_ok()) failures |= kSelfTestPcgReference;
  if (random_fingerprint(2021U, 7U, 1000) != kRandomGoldenFingerprint) failures |= kSelfTestRandomGolden;
  if (!crc_ok()) failures |= kSelfTestCrc;
  if (!containers_ok()) failures |= kSelfTestContainers;
  if (!byte_io_ok()) failures |= kSelfTestByteIo;
  if (!det_math_ok()) failures |= kSelfTestDetMath;
  return failures;
}

}  // namespace otl
