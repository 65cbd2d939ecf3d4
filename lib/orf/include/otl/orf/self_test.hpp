#pragma once
// Embedded self-test of the classifier: trains a tiny forest in place on separable toy
// data, writes its compact model into a static buffer, reads it back and predicts.

#include <cstdint>

namespace otl::orf {

enum OrfSelfTestFailure : std::uint32_t {
  kSelfTestInit = 1U << 0,               ///< the forest did not fit its static storage
  kSelfTestModelWrite = 1U << 1,         ///< the compact model did not fit or failed to write
  kSelfTestModelRead = 1U << 2,          ///< the written model was rejected
  kSelfTestPrediction = 1U << 3,         ///< a toy sample was misclassified
  kSelfTestCorruptionMissed = 1U << 4,   ///< a flipped bit was not detected
};

/// 0 on success, else the OrfSelfTestFailure bits.  Not reentrant (static storage).
std::uint32_t self_test() noexcept;

}  // namespace otl::orf
