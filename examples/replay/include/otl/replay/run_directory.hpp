#pragma once
// Moving a finished `otl replay --force` run over the previous run, and putting OUT right
// after a kill during that move (docs/fault-model.md "replay --force killed while it commits").
//
// A --force run writes into OUT.partial; once everything is written commit_run() does
//   step 1  write OUT.partial/.otl-run-complete (fsynced): the new run is declared complete
//   step 2  rename OUT -> OUT.replaced          (the old run moved aside)
//   step 3  rename OUT.partial -> OUT           (the new run in place)
//   step 4  remove OUT.replaced
//   step 5  remove OUT/.otl-run-complete
// A kill between any two steps leaves a state recover_run() resolves, the same way every
// time, before any `otl replay` reads or writes OUT:
//   - OUT.partial holds the marker: the new run is complete -> the swap is finished (steps
//     2..5 from wherever they stopped);
//   - else OUT.replaced exists and OUT does not: the new run never got in place -> the old run
//     is restored (OUT.replaced -> OUT);
//   - else OUT.replaced exists beside OUT: OUT is the new run (step 3 happened) -> OUT.replaced
//     is removed;
//   - OUT/.otl-run-complete left by a kill before step 5 is removed.
// Nothing else is touched: an incomplete OUT.partial (a --force run killed while it ran)
// stays for `otl replay --resume OUT`.

#include <string>

namespace otl::replay {

constexpr const char* kRunCompleteMarker = ".otl-run-complete";

/// What recover_run() did ("" when OUT needed nothing), one sentence naming the directories.
struct Recovery {
  std::string said;
};

/// Moves partial over out (the steps above).  stop_after_step (testing aid): exit the process
/// at once with status 137 right after that step, as a SIGKILL would; 0: never.  False with
/// "path: reason" (OUT is then recovered by the next recover_run()).
bool commit_run(const std::string& partial, const std::string& out, int stop_after_step, std::string& error);

/// Resolves a commit that a kill interrupted (the rule above).  False with "path: reason" when
/// a rename or removal fails.
bool recover_run(const std::string& out, Recovery& recovery, std::string& error);

}  // namespace otl::replay
