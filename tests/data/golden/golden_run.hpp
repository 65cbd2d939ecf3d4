#pragma once
// What make_golden.sh's training run put into the golden files beside it (its options and
// the otl release it ran with: change them together), for the golden tests on every target:
// tests/test_orf_golden.cpp on the host and under qemu-user, ports/baremetal/golden_check.cpp
// in the Cortex-M7 image.  The probes and their predictions are read from the files themselves.
#include <cstdint>

#include "otl/orf/format_version.hpp"

namespace golden_run {

/// The release that made the stamped goldens (model-v2.otlm, checkpoint-v4.otlc).
constexpr otl::orf::Release kWriter{0, 3, 0};
constexpr std::uint32_t kClasses = 3;          // orf-synth's classes
constexpr std::uint32_t kFeatures = 61;        // the descriptor length
constexpr std::uint32_t kTrees = 6;            // --trees 6
constexpr std::uint32_t kRandomTests = 6;      // --tests 6
constexpr std::uint64_t kSeed = 2021;          // --seed 2021
constexpr std::uint64_t kSamplesLearned = 1000;  // --train-samples 1000, one online pass
constexpr std::uint32_t kProbes = 12;          // --test-samples 12
/// probes.expected stores the confidences with 6 decimals (orf-predict --predictions).
constexpr double kConfidenceTolerance = 5.1e-7;

}  // namespace golden_run
