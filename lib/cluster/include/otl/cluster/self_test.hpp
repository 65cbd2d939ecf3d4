#pragma once
// Start-up self-test of the cluster module (run on ECUs and in the Cortex-M7 image).

#include <cstdint>

namespace otl::cluster {

enum ClusterSelfTestFailure : std::uint32_t {
  kClusterSelfTestInit = 1U << 0,       ///< the grid clusterer or its output did not initialise
  kClusterSelfTestPartition = 1U << 1,  ///< wrong clusters on the built-in scene
  kClusterSelfTestGeometry = 1U << 2,   ///< wrong box of a known rectangle
  kClusterSelfTestPreprocess = 1U << 3, ///< preprocessing of the built-in scene wrong
};

/// Runs the checks on a small built-in scene with static storage; 0 when all pass.
std::uint32_t self_test() noexcept;

}  // namespace otl::cluster
