#pragma once
// Start-up self-test of the features module (ECUs, and the Cortex-M7 image under qemu).

#include <cstdint>

namespace otl::features {

/// Bits of self_test()'s result; 0 means every check passed.
enum FeaturesSelfTestFailure : std::uint32_t {
  kSelfTestEigenSolver = 1U << 0,  ///< 3x3 eigen-decomposition of a known matrix is off
  kSelfTestPaperBox = 1U << 1,     ///< paper-convention descriptor of a known box is off
  kSelfTestReferenceBox = 1U << 2, ///< reference-convention descriptor of the same box is off
  kSelfTestBadInput = 1U << 3,     ///< a bad input was not reported with its status
};

/// Runs every check; returns the FeaturesSelfTestFailure bits of those that failed.
std::uint32_t self_test() noexcept;

}  // namespace otl::features
