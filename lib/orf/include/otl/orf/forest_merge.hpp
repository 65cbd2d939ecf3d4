#pragma once
// Fleet merge: one forest of the configured size from several vehicles' checkpoints.  Every
// tree of every input is a candidate; the candidates are ranked by their out-of-bag error
// with an age floor and the best ones that fit the merged forest's pools are taken (the
// rule and its equation: docs/design/orf.md, "Fleet merge").  Inputs are validated by the
// checkpoint decoder (Forest::restore_checkpoint), so a damaged one is refused.  All
// storage comes from one caller arena (scratch_bytes()); nothing is allocated.

#include <cstddef>
#include <cstdint>

#include "otl/core/arena.hpp"
#include "otl/core/span.hpp"
#include "otl/core/status.hpp"
#include "otl/orf/forest.hpp"

namespace otl::orf {

/// Most checkpoints one merge takes.
constexpr std::size_t kMaxMergeInputs = 64;

/// Why a merge was refused (set beside a non-ok Status).
enum class MergeProblem : std::uint8_t {
  none = 0,
  no_inputs,                ///< empty_input
  too_many_inputs,          ///< capacity_exceeded: more than kMaxMergeInputs
  damaged_checkpoint,       ///< the decoder's status (truncated, bad_magic, unsupported_version, ...)
  classes_differ,           ///< invalid_argument: K differs from the first input's
  features_differ,          ///< invalid_argument: F differs from the first input's
  config_differs,           ///< invalid_argument: another learning parameter differs (the seed may)
  feature_scaling_differs,  ///< invalid_argument: the frozen warm-up ranges differ (no shared base)
  target_invalid,           ///< invalid_config: the options' tree count or budget make no valid config
  scratch_too_small,        ///< capacity_exceeded: the arena is smaller than scratch_bytes()
};

/// Short, stable, lower-case name ("feature_scaling_differs"); never null.
const char* to_string(MergeProblem problem) noexcept;

/// What a candidate tree's out-of-bag error is compared by.
enum class MergeRanking : std::uint8_t {
  /// Its error divided by the mean error of the trees of its own forest (default): each
  /// vehicle's errors are measured on its own stream, so this removes how hard that stream was.
  relative_to_own_forest = 0,
  /// Its error as it is.
  absolute = 1,
};

struct MergeOptions {
  MergeRanking ranking = MergeRanking::relative_to_own_forest;
  /// Trees that have learned fewer samples than this since they were planted rank after
  /// every older tree: their OOB error rests on too little evidence.
  std::uint64_t min_age_samples = 500;
  /// T of the merged forest; 0 = the inputs' num_trees.
  std::uint32_t num_trees = 0;
  /// memory_budget_bytes of the merged forest; 0 = the inputs' budget.
  std::uint64_t memory_budget_bytes = 0;
};

/// What a merge did (and, when refused, where).
struct MergeReport {
  MergeProblem problem = MergeProblem::none;
  std::uint32_t problem_input = 0;   ///< index of the input the problem was found in
  Status input_status = Status::ok;  ///< the decoder's verdict on that input (damaged_checkpoint)
  std::uint32_t inputs = 0;
  std::uint32_t candidates = 0;      ///< trees of all inputs
  std::uint32_t chosen = 0;          ///< trees taken from the inputs
  std::uint32_t below_age_floor = 0; ///< of the chosen, younger than min_age_samples
  std::uint32_t duplicates = 0;      ///< candidates identical to a tree already chosen, skipped (until T were chosen)
  /// Candidates ranked high enough that did not fit the merged forest's pools: more nodes
  /// than its per-tree node pool, or more leaves than the shared slots left (one slot is
  /// kept for each tree still to come).
  std::uint32_t did_not_fit_nodes = 0;
  std::uint32_t did_not_fit_slots = 0;
  std::uint32_t fresh = 0;           ///< trees planted fresh (a root leaf) because too few candidates fit
  std::uint32_t chosen_from[kMaxMergeInputs] = {};  ///< chosen trees per input
};

class ForestMerge {
 public:
  ForestMerge() noexcept = default;
  ForestMerge(const ForestMerge&) = delete;
  ForestMerge& operator=(const ForestMerge&) = delete;

  /// Arena bytes merge() takes for these inputs and options (0 when an input's framing, CRC
  /// or config is unreadable, or the target config is invalid).
  static std::size_t scratch_bytes(Span<const ConstByteSpan> inputs, const MergeOptions& options) noexcept;

  /// Builds the merged forest from arena storage.  The first input is the base: its config
  /// (with the options' tree count and budget), generator and forest-wide counters carry
  /// over; the trees keep their input order.  Statuses: ok; empty_input, capacity_exceeded,
  /// invalid_argument, invalid_config or the decoder's status for a damaged input, with
  /// report.problem saying which.  The result is deterministic in the inputs and their order.
  Status merge(Span<const ConstByteSpan> inputs, const MergeOptions& options, Arena& arena,
               MergeReport& report) noexcept;

  /// The merged forest (initialised after a successful merge(); lives in the arena).  Write
  /// it with checkpoint_bytes()/write_checkpoint() and compact_model_bytes()/write_compact_model().
  const Forest& forest() const noexcept { return merged_; }

 private:
  Forest input_;   // each input restored in turn (validation, then copying its chosen trees)
  Forest merged_;
};

}  // namespace otl::orf
