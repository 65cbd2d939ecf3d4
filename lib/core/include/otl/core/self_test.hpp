#pragma once
// Start-up self-test of the core module, for ECUs (and the Cortex-M7 image, whose qemu run
// is how CI proves that bare-metal builds compute what the host computes).

#include <cstdint>

namespace otl {

/// Bits of core_self_test()'s result; 0 means every check passed.
enum CoreSelfTestFailure : std::uint32_t {
  kSelfTestPcgReference = 1U << 0,   ///< PCG32 raw sequence differs from the reference implementation
  kSelfTestRandomGolden = 1U << 1,   ///< derived distributions differ from the recorded golden fingerprint
  kSelfTestCrc = 1U << 2,            ///< CRC-32 check value wrong
  kSelfTestContainers = 1U << 3,     ///< a fixed-capacity container broke its contract
  kSelfTestByteIo = 1U << 4,         ///< little-endian reader/writer round trip failed
  kSelfTestDetMath = 1U << 5,        ///< deterministic exp/log off their known values
};

/// Fingerprint of n rounds of (uniform_float, poisson(1), normal) from Pcg32(seed, stream):
/// an FNV-style mix of the exact bits, equal on every platform.
std::uint64_t random_fingerprint(std::uint64_t seed, std::uint64_t stream, int rounds) noexcept;

/// random_fingerprint(2021, 7, 1000) as recorded on x86-64.
extern const std::uint64_t kRandomGoldenFingerprint;

/// Runs every core check; returns the CoreSelfTestFailure bits of those that failed.
std::uint32_t core_self_test() noexcept;

}  // namespace otl
