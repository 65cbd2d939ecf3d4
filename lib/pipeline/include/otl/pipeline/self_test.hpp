#pragma once
// Start-up self-test of the whole pipeline (ports/baremetal runs it on the Cortex-M7 image):
// a small configuration on one static buffer, a built-in 12-frame drive of two boxes in
// front of a pinhole camera with perfect detections.

#include <cstdint>

namespace otl::pipeline {

/// Bits of self_test()'s result; 0 means every check passed.
enum PipelineSelfTestFailure : std::uint32_t {
  kPipelineSelfTestInit = 1U << 0,        ///< the small configuration does not fit its static buffer
  kPipelineSelfTestStep = 1U << 1,        ///< a frame of the built-in drive was not processed ok
  kPipelineSelfTestClusters = 1U << 2,    ///< the two boxes were not both found every frame
  kPipelineSelfTestLabels = 1U << 3,      ///< the camera did not label both, or no track was accepted
  kPipelineSelfTestLearning = 1U << 4,    ///< nothing learned, or no prediction after learning
  kPipelineSelfTestModel = 1U << 5,       ///< the compact model could not be written
};

/// Runs the drive on a static buffer; returns the PipelineSelfTestFailure bits that failed.
std::uint32_t self_test() noexcept;

}  // namespace otl::pipeline
