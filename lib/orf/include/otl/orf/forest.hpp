#pragma once
// Online Random Forest (Saffari et al. 2009, as used by Yang et al. 2021): T trees grown
// online from a stream of labelled feature vectors, with online bagging (each tree learns
// a sample k ~ Poisson(1) times), random 2-feature projection tests per leaf, and
// soft-voting prediction.  All storage comes from an Arena at init(); update() and
// predict() allocate nothing.  The design, formulas and choices: docs/design/orf.md.

#include <cstddef>
#include <cstdint>

#include "otl/core/arena.hpp"
#include "otl/core/index_pool.hpp"
#include "otl/core/random.hpp"
#include "otl/core/span.hpp"
#include "otl/core/status.hpp"
#include "otl/orf/forest_config.hpp"
#include "otl/orf/orf_limits.hpp"

namespace otl::orf {

class Forest;
namespace detail {
struct Tree;
struct CheckpointCodec;
struct ForestMerger;  // fleet merge (forest_merge.hpp): copies trees between forests
/// restore_checkpoint() without the CRC check: for tests that prove the structural checks
/// alone keep every access in bounds.  Never use it on data from outside.
Status restore_checkpoint_without_checksum(Forest& forest, ConstByteSpan checkpoint) noexcept;
}  // namespace detail

/// Forest-wide counters (all since init() or as restored from a checkpoint).
struct ForestStats {
  std::uint64_t samples_learned = 0;           ///< samples accepted by update()
  std::uint64_t rejected_non_finite = 0;       ///< samples refused: a NaN or infinite feature
  std::uint64_t rejected_bad_label = 0;        ///< samples refused: label >= K
  std::uint64_t rejected_bad_size = 0;         ///< samples refused: feature count != F
  std::uint64_t splits = 0;                    ///< leaves turned into split nodes
  /// Split attempts refused because the tree's node pool or the shared leaf-slot pool was
  /// full; the sample was learned all the same (leaf statistics).
  std::uint64_t splits_refused = 0;
  std::uint64_t oob_samples = 0;               ///< samples with at least one out-of-bag tree
  std::uint64_t oob_errors = 0;                ///< of those, misclassified by the out-of-bag trees' soft vote
  std::uint64_t trees_replaced = 0;            ///< trees discarded and regrown (temporal knowledge weighting)
  std::uint64_t replays = 0;                   ///< buffered samples learned again (replay buffer)

  /// Samples given to update() and not learned: the refused ones (a full pool never loses one).
  std::uint64_t samples_lost() const noexcept { return rejected_non_finite + rejected_bad_label + rejected_bad_size; }
};

/// The pools a ForestConfig's memory budget buys (docs/design/orf.md, "Memory").
struct ForestPools {
  std::uint32_t leaf_slots = 0;      ///< forest-wide: leaves (statistics + random tests) of all trees together
  std::uint32_t nodes_per_tree = 0;  ///< each tree's node pool (odd); 0 for a budget too small or an invalid config
};

/// One tree's shape and bookkeeping.
struct TreeInfo {
  std::uint32_t node_count = 0;
  std::uint32_t leaf_count = 0;
  std::uint32_t depth = 0;  ///< deepest leaf
  std::uint64_t oob_samples = 0;     ///< since init (over every regrowth)
  std::uint64_t oob_errors = 0;      ///< the tree's own vote wrong on a sample it did not learn
  std::uint64_t splits_refused = 0;  ///< since init
  std::uint64_t replaced = 0;        ///< times discarded and regrown
  std::uint64_t age = 0;             ///< samples learned since the tree was (re)planted
};

class Forest {
 public:
  Forest() noexcept = default;
  Forest(const Forest&) = delete;
  Forest& operator=(const Forest&) = delete;

  /// Arena bytes init() takes for config (its init() run against a counting arena; at most
  /// config.memory_budget_bytes); 0 for an invalid config.
  static std::size_t required_bytes(const ForestConfig& config) noexcept;
  /// The pools config.memory_budget_bytes buys: the most leaf slots whose forest fits.
  static ForestPools pools(const ForestConfig& config) noexcept;
  /// The smallest memory_budget_bytes that buys `leaf_slots` shared leaf slots with the
  /// rest of config (for tests and tools that think in leaves); 0 when none does.
  static std::uint64_t budget_for_leaf_slots(const ForestConfig& config, std::uint32_t leaf_slots) noexcept;

  /// Validates config (invalid_config), takes its storage from arena (capacity_exceeded
  /// when it does not fit; the forest then stays uninitialised) and plants T root leaves.
  Status init(const ForestConfig& config, Arena& arena) noexcept;
  bool initialized() const noexcept { return initialized_; }
  const ForestConfig& config() const noexcept { return config_; }

  /// Learns one sample (features.size() == F, label < K), one online pass, then applies
  /// the tree replacement rule; with the replay buffer on, keeps the sample in it and learns
  /// replay_updates_per_sample buffered samples again.  ok, also when a full pool refused a split (the sample was
  /// learned; counted in stats().splits_refused); invalid_argument (F mismatch or label >= K)
  /// and non_finite_input are refused and counted in stats(); not_initialized.
  Status update(Span<const float> features, std::uint32_t label) noexcept;

  /// Batch training: `epochs` passes over the samples (rows of F floats, row-major), each in
  /// a fresh seeded shuffle kept in order_scratch (size >= labels.size()).  Bad samples are
  /// refused and counted as in update(); returns ok, or the last non-ok status of update().
  Status train(Span<const float> rows, Span<const std::uint32_t> labels, Span<std::uint32_t> order_scratch,
               std::uint32_t epochs) noexcept;
  /// train() with config().num_epochs.
  Status train(Span<const float> rows, Span<const std::uint32_t> labels, Span<std::uint32_t> order_scratch) noexcept {
    return train(rows, labels, order_scratch, config_.num_epochs);
  }

  /// Soft vote: distribution[k] = mean over trees of the leaf's class frequency (uniform for
  /// an empty leaf); label = argmax, ties to the lower class id.  distribution.size() >= K.
  /// invalid_argument, non_finite_input or not_initialized leave the outputs untouched.
  Status predict(Span<const float> features, Span<float> distribution, std::uint32_t& label) const noexcept;

  const ForestStats& stats() const noexcept { return stats_; }
  TreeInfo tree_info(std::size_t tree) const noexcept;
  /// Arena bytes this forest holds.
  std::size_t memory_footprint() const noexcept { return footprint_; }
  /// Min/max of feature f over the first scaling_warmup_samples learned samples (0, 0 before
  /// any): the ranges the frozen feature scaling was made from.
  float feature_min(std::size_t f) const noexcept;
  float feature_max(std::size_t f) const noexcept;

  /// Size and writer of the compact inference model (docs/model-format.md).
  std::size_t compact_model_bytes() const noexcept;
  /// Writes the compact model into out; out_of_bounds when out is too small.
  Status write_compact_model(ByteSpan out, std::size_t& written) const noexcept;

  /// Size and writer of the full checkpoint (every bit of learning state).
  std::size_t checkpoint_bytes() const noexcept;
  Status write_checkpoint(ByteSpan out, std::size_t& written) const noexcept;
  /// The config stored in a checkpoint (checks framing and CRC), to init() a forest with.
  static Status read_checkpoint_config(ConstByteSpan checkpoint, ForestConfig& config) noexcept;
  /// Replaces the learning state by the checkpoint's.  The forest must be initialised with
  /// the checkpoint's config (invalid_argument otherwise).  Every field is validated before
  /// anything changes: a rejected checkpoint (truncated, bad_magic, unsupported_version,
  /// checksum_mismatch, corrupt_data) leaves the forest as it was.
  Status restore_checkpoint(ConstByteSpan checkpoint) noexcept;

 private:
  friend struct detail::CheckpointCodec;
  friend struct detail::ForestMerger;

  /// Takes (and binds to the trees) every array of a forest with pools p, in one fixed
  /// order: init()'s storage, and through a counting arena what pools() sizes by.
  bool take_storage(const ForestConfig& config, const ForestPools& p, Arena& arena) noexcept;
  /// Bytes take_storage() takes from an aligned buffer; UINT64_MAX beyond size_t.
  static std::uint64_t storage_bytes(const ForestConfig& config, const ForestPools& p) noexcept;
  Status check_sample(Span<const float> features) const noexcept;
  void learn_range(const float* x, bool first) noexcept;
  void refresh_scaling() noexcept;
  void scale(const float* x, float* scaled) const noexcept;
  void account_oob(const float* oob_votes, std::uint32_t label) noexcept;
  /// One visit round of every tree (k ~ Poisson(1) visits each, drawn from `draws`); a fresh
  /// sample also feeds the out-of-bag counters and ages the trees, a replayed one does not.
  void learn_scaled(const float* scaled, std::uint32_t label, Pcg32& draws, bool fresh) noexcept;
  void keep_and_replay(const float* x, std::uint32_t label) noexcept;
  void age_and_replace(detail::Tree& tree) noexcept;

  ForestConfig config_{};
  bool initialized_ = false;
  Pcg32 rng_{0};
  detail::Tree* trees_ = nullptr;
  BoundedIndexPool slots_;        // the shared leaf-slot pool
  ForestPools pools_{};
  float* feature_min_ = nullptr;  // running range of the raw features
  float* feature_max_ = nullptr;
  float* offset_ = nullptr;       // scaled x = (x - offset) * scale
  float* scale_ = nullptr;
  float* draw_lo_ = nullptr;      // scaled range a test's threshold is drawn from
  float* draw_hi_ = nullptr;
  std::uint8_t* visit_scratch_ = nullptr;  // checkpoint validation: one byte per node of a tree
  std::uint32_t* slot_map_ = nullptr;      // checkpoint restore: a tree's file slot -> pool slot
  float* replay_rows_ = nullptr;           // replay buffer: capacity rows of F raw features (ring)
  std::uint8_t* replay_labels_ = nullptr;
  std::uint32_t replay_count_ = 0;         // rows held (<= capacity)
  std::uint32_t replay_next_ = 0;          // row the next sample overwrites
  Pcg32 replay_rng_{0};                    // which rows are replayed and their Poisson visits
  ForestStats stats_{};
  std::size_t footprint_ = 0;
};

}  // namespace otl::orf
