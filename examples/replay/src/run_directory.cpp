#include "otl/replay/run_directory.hpp"

#include <unistd.h>

#include <filesystem>

#include "otl/posix/file.hpp"

namespace otl::replay {
namespace {

namespace fs = std::filesystem;

constexpr int kExitKilled = 137;

std::string marker_in(const std::string& dir) { return (fs::path(dir) / kRunCompleteMarker).string(); }

bool exists(const std::string& path) {
  std::error_code ec;
  return fs::exists(path, ec);
}

bool remove_tree(const std::string& path, std::string& error) {
  std::error_code ec;
  fs::remove_all(path, ec);
  if (ec) error = path + ": cannot remove (" + ec.message() + ")";
  return !ec;
}

void stop_if(int step, int stop_after_step) {
  if (step == stop_after_step) ::_exit(kExitKilled);
}

/// Steps 2..5 from wherever a previous attempt stopped (each one skipped when done already).
bool finish_swap(const std::string& partial, const std::string& out, int stop_after_step, std::string& error) {
  const std::string replaced = out + ".replaced";
  if (exists(out) && !exists(replaced) && !posix::rename_durably(out, replaced, error)) return false;
  stop_if(2, stop_after_step);
  if (!posix::rename_durably(partial, out, error)) return false;
  stop_if(3, stop_after_step);
  if (!remove_tree(replaced, error)) return false;
  stop_if(4, stop_after_step);
  if (!remove_tree(marker_in(out), error)) return false;
  stop_if(5, stop_after_step);
  return true;
}

}  // namespace

bool commit_run(const std::string& partial, const std::string& out, int stop_after_step, std::string& error) {
  const std::string replaced = out + ".replaced";
  // A leftover of an older commit (recover_run() removes it first; be sure).
  if (exists(replaced) && exists(out) && !remove_tree(replaced, error)) return false;
  static const char kText[] = "this run is complete: otl replay moves it over the previous run\n";
  if (!posix::write_file_atomic(marker_in(partial), kText, sizeof(kText) - 1, error)) return false;
  stop_if(1, stop_after_step);
  return finish_swap(partial, out, stop_after_step, error);
}

bool recover_run(const std::string& out, Recovery& recovery, std::string& error) {
  recovery.said.clear();
  const std::string partial = out + ".partial";
  const std::string replaced = out + ".replaced";
  if (exists(marker_in(partial))) {
    if (!finish_swap(partial, out, 0, error)) return false;
    recovery.said = out + ": a --force run was killed while it replaced the previous run; it had finished, so the "
                          "replacement was completed (" + partial + " -> " + out + ")";
    return true;
  }
  if (exists(replaced) && !exists(out)) {
    if (!posix::rename_durably(replaced, out, error)) return false;
    recovery.said = out + ": a --force run was killed while it replaced the previous run before the new one was in "
                          "place; the previous run was restored (" + replaced + " -> " + out + ")";
    return true;
  }
  if (exists(replaced)) {
    if (!remove_tree(replaced, error)) return false;
    recovery.said = out + ": removed " + replaced + ", the previous run a killed --force run had already replaced";
  }
  if (exists(marker_in(out)) && !remove_tree(marker_in(out), error)) return false;
  return true;
}

}  // namespace otl::replay
