#pragma once
// Compile-time capacities of the Online Random Forest (kept next to the module until they
// move into otl/core/limits.hpp).  Each can be changed with -D; a ForestConfig may ask for
// less, never for more.  The compact model format (docs/model-format.md) stores feature
// indices in one byte and node indices in 15 bits, which bounds the first two caps.

#include <cstddef>

#ifndef OTL_ORF_MAX_FEATURES
/// Largest feature dimension F (the paper's descriptor has 61).
#define OTL_ORF_MAX_FEATURES 255
#endif
#ifndef OTL_ORF_MAX_NODES_PER_TREE
/// Largest node pool per tree.
#define OTL_ORF_MAX_NODES_PER_TREE 32767
#endif
#ifndef OTL_ORF_MAX_CLASSES
/// Largest number of classes K.
#define OTL_ORF_MAX_CLASSES 16
#endif
#ifndef OTL_ORF_MAX_PROJECTION_FEATURES
/// Largest number of features combined by one random test.
#define OTL_ORF_MAX_PROJECTION_FEATURES 4
#endif
#ifndef OTL_ORF_MAX_TREES
#define OTL_ORF_MAX_TREES 1024
#endif
#ifndef OTL_ORF_MAX_RANDOM_TESTS
#define OTL_ORF_MAX_RANDOM_TESTS 256
#endif
#ifndef OTL_ORF_MAX_REPLAY_SAMPLES
/// Largest replay buffer (samples).
#define OTL_ORF_MAX_REPLAY_SAMPLES 65536
#endif
#ifndef OTL_ORF_MAX_REPLAY_UPDATES
/// Most replayed samples learned after each new one.
#define OTL_ORF_MAX_REPLAY_UPDATES 64
#endif

namespace otl::orf {

constexpr std::size_t kMaxFeatures = OTL_ORF_MAX_FEATURES;
constexpr std::size_t kMaxNodesPerTree = OTL_ORF_MAX_NODES_PER_TREE;
constexpr std::size_t kMaxClasses = OTL_ORF_MAX_CLASSES;
constexpr std::size_t kMaxProjectionFeatures = OTL_ORF_MAX_PROJECTION_FEATURES;
constexpr std::size_t kMaxTrees = OTL_ORF_MAX_TREES;
constexpr std::size_t kMaxRandomTests = OTL_ORF_MAX_RANDOM_TESTS;
constexpr std::size_t kMaxReplaySamples = OTL_ORF_MAX_REPLAY_SAMPLES;
constexpr std::size_t kMaxReplayUpdates = OTL_ORF_MAX_REPLAY_UPDATES;
/// Depth is stored in one byte; the model reader's traversal stack has this many entries.
constexpr std::size_t kMaxDepth = 255;

static_assert(kMaxFeatures >= 1 && kMaxFeatures <= 255, "compact model stores feature indices in one byte");
static_assert(kMaxNodesPerTree >= 1 && kMaxNodesPerTree <= 32767, "compact model stores node indices in 15 bits");
static_assert(kMaxClasses >= 2 && kMaxClasses <= 255, "class ids are one byte in the model header");
static_assert(kMaxProjectionFeatures >= 1 && kMaxProjectionFeatures <= 8, "threshold grid covers |g| <= 8");
static_assert(kMaxTrees >= 1 && kMaxTrees <= 65535, "tree count is 16-bit in the model header");

}  // namespace otl::orf
