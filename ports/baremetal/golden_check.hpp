#pragma once
// The golden model files (tests/data/golden) in the Cortex-M7 image, which has no file
// system: embed_golden.cmake turns them into const arrays at configure time (the generated
// golden_files.cpp in the build directory defines what this header declares), and
// golden_check.cpp reads them through the library as tests/test_orf_golden.cpp and
// tests/capi/test_capi_vs_cpp.cpp do on the host.
#include <cstdint>

#include "otl/core/span.hpp"

namespace otl_m7_golden {

struct GoldenFile {
  const char* name;  ///< as in tests/data/golden
  otl::ConstByteSpan bytes;
};
/// A line of probes.expected: what model-v2.otlm predicts for the probe.
struct ExpectedPrediction {
  std::uint32_t label;
  double confidence;
};

constexpr std::uint32_t kProbeFeatures = 61;
/// model-v1.otlm, model-v2.otlm, checkpoint-v2.otlc, checkpoint-v3.otlc, checkpoint-v4.otlc.
extern const otl::Span<const GoldenFile> kFiles;
/// probes.libsvm: kProbeFeatures floats a probe, row-major (a missing feature is 0).
extern const otl::Span<const float> kProbeRows;
/// probes.expected, one per probe.
extern const otl::Span<const ExpectedPrediction> kExpected;

// Failure bits of self_test().
constexpr std::uint32_t kGoldenFiles = 1U << 0;             ///< five files, their CRCs hold
constexpr std::uint32_t kGoldenModelHeader = 1U << 1;       ///< both models open: format, counts
constexpr std::uint32_t kGoldenModelWriter = 1U << 2;       ///< 0.3.0 from the stamp, 1: none
constexpr std::uint32_t kGoldenFingerprint = 1U << 3;       ///< models 1 = 2, checkpoints 2 = 3 = 4
constexpr std::uint32_t kGoldenModelPredictions = 1U << 4;  ///< probes.expected from both models
constexpr std::uint32_t kGoldenCheckpointFormat = 1U << 5;  ///< checkpoint 2, 3, 4 identified
constexpr std::uint32_t kGoldenCheckpointRestore = 1U << 6; ///< config read, all three restored
constexpr std::uint32_t kGoldenCheckpointRewrite = 1U << 7; ///< restored forests write v2 and v4 again
constexpr std::uint32_t kGoldenForestPredictions = 1U << 8; ///< restored forests predict the classes
constexpr std::uint32_t kGoldenCapi = 1U << 9;              ///< the same through otl.h

/// Reads every golden file as the host tests do; failure bits above, 0 = all passed.
std::uint32_t self_test() noexcept;

}  // namespace otl_m7_golden
