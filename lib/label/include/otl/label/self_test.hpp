#pragma once
// Start-up self-test of the label module (ports/baremetal runs it on the Cortex-M7 image).

#include <cstdint>

namespace otl::label {

/// Bits of self_test()'s result; 0 means every check passed.
enum LabelSelfTestFailure : std::uint32_t {
  kLabelSelfTestProjection = 1U << 0,     ///< a cube in front of a pinhole camera off its hand-computed rectangle
  kLabelSelfTestClipping = 1U << 1,       ///< wholly-behind box projected, or partly-behind box not clipped
  kLabelSelfTestAnnotator = 1U << 2,      ///< two clusters competing for one detection resolved wrongly
  kLabelSelfTestDiscriminator = 1U << 3,  ///< p = 0.8 not accepted / pending sample not emitted once
  kLabelSelfTestSelector = 1U << 4,       ///< fixed selector not reproducible for a seed
  kLabelSelfTestSizeTemplate = 1U << 5,   ///< a KITTI-mean car/pedestrian/cyclist box misclassified
};

/// Runs every check on static buffers; returns the LabelSelfTestFailure bits of those that failed.
std::uint32_t self_test() noexcept;

}  // namespace otl::label
