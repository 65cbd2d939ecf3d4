// Issue 17 item 4: the outputs of `otl replay`, `otl orf-train` and `otl track` under the
// faults an ECU bench or a CI box really has (the full-disk case of each is in
// test_replay_outputs.cpp): a read-only output directory, an output directory that vanishes
// while the command runs, and a SIGKILL at any moment of the run and its save.  After each,
// every output file is the old one or the new one whole, never a torn mix of bytes.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "command.hpp"
#include "otl/replay/run_directory.hpp"
#include "test_replay_support.hpp"

using namespace otl::test::replay;

namespace {

/// fn() in a child process, as the unprivileged user 65534 when the tests run as root (root
/// ignores directory permissions); its exit code.
int in_child(const std::function<int()>& fn, bool unprivileged = false) {
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    if (unprivileged && ::geteuid() == 0 && (::setgid(65534) != 0 || ::setuid(65534) != 0)) ::_exit(99);
    ::_exit(fn());
  }
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  REQUIRE(WIFEXITED(status));
  return WEXITSTATUS(status);
}

/// fn() in a child process killed with SIGKILL after delay (or finished before).
void killed_after(const std::function<int()>& fn, std::chrono::microseconds delay) {
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) ::_exit(fn());
  std::this_thread::sleep_for(delay);
  ::kill(pid, SIGKILL);
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
}

/// Wall time of fn() in a child process.
std::chrono::microseconds duration_of(const std::function<int()>& fn) {
  const auto start = std::chrono::steady_clock::now();
  REQUIRE(in_child(fn) == 0);
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - start);
}

/// Every regular file under dir (relative path, bytes), sorted.
std::vector<std::pair<std::string, std::string>> snapshot(const std::string& dir) {
  std::vector<std::pair<std::string, std::string>> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) out.emplace_back(fs::relative(e.path(), dir).string(), read_text(e.path().string()));
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// A small training file and forest (a few ms to learn and save).
std::vector<std::string> train_args(const TempDir& tmp, const std::string& dir, const std::string& seed) {
  const std::string train = tmp / "train.libsvm";
  if (!fs::exists(train)) REQUIRE(otl::cli::run_orf_synth({train, tmp / "test.libsvm", "--train-samples", "400"}) == 0);
  return {train, "--out", dir + "/model.otl", "--checkpoint-out", dir + "/checkpoint.otl", "--trees", "8",
          "--depth", "10", "--tests", "8", "--counter", "10", "--seed", seed};
}

std::vector<std::string> replay_args(const std::string& out) {
  return {drive_dir(), "--out", out, "--frames", "0:10", "--pictures", "0", "--no-comparators"};
}

}  // namespace

TEST_CASE("outputs: a read-only output directory is an error before the work, old files untouched",
          "[replay][outputs][faults]") {
  TempDir tmp("read_only");
  const std::string ro = tmp / "ro";
  fs::create_directories(ro);
  // Old outputs of each command in the directory, then the directory made read-only.
  REQUIRE(otl::cli::run_orf_train(train_args(tmp, ro, "1")) == 0);
  const std::string results = ro + "/results.txt";
  REQUIRE(otl::cli::run_track({"--kitti-tracking", drive_dir(), "--out", results}) == 0);
  REQUIRE(replay(replay_args(ro + "/run")) == 0);
  const auto before = snapshot(ro);
  ::chmod((ro + "/run").c_str(), 0555);
  ::chmod(ro.c_str(), 0555);

  CHECK(in_child([&] { return otl::cli::run_orf_train(train_args(tmp, ro, "2")); }, true) == 1);
  CHECK(in_child([&] { return otl::cli::run_track({"--kitti-tracking", drive_dir(), "--out", results}); }, true) == 1);
  // A new run into the read-only directory, and --force over the old run in it.
  CHECK(in_child([&] { return replay(replay_args(ro + "/new-run")); }, true) == 1);
  std::vector<std::string> force = replay_args(ro + "/run");
  force.push_back("--force");
  CHECK(in_child([&] { return replay(force); }, true) == 1);
  ::chmod(ro.c_str(), 0755);
  ::chmod((ro + "/run").c_str(), 0755);
  CHECK(snapshot(ro) == before);  // nothing changed, no temporary left
}

TEST_CASE("outputs: an output directory that vanishes before or during the run is an error, never a crash",
          "[replay][outputs][faults]") {
  TempDir tmp("vanished");
  // Gone before the command starts: refused before the work.
  CHECK(otl::cli::run_orf_train(train_args(tmp, tmp / "gone", "1")) == 1);
  CHECK(otl::cli::run_track({"--kitti-tracking", drive_dir(), "--out", tmp / "gone/results.txt"}) == 1);
  CHECK_FALSE(fs::exists(tmp / "gone"));

  // Gone while `otl replay` runs (removed as soon as the run created it): exit 1 with the
  // path, no crash, nothing recreated half-way.
  const std::string out = tmp / "parent/out";
  std::vector<std::string> args = replay_args(out);
  args[4] = "0:30";
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) ::_exit(replay(args));
  while (!fs::exists(out)) std::this_thread::sleep_for(std::chrono::microseconds(200));
  std::error_code ec;
  fs::remove_all(tmp / "parent", ec);
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 1);
  CHECK(snapshot(out).empty());
}

TEST_CASE("outputs: orf-train killed at any moment leaves each file old or new, whole", "[replay][outputs][faults]") {
  TempDir tmp("kill_train");
  const std::string dir = tmp / "out";
  fs::create_directories(dir);
  REQUIRE(otl::cli::run_orf_train(train_args(tmp, dir, "1")) == 0);
  const std::string old_model = read_text(dir + "/model.otl"), old_checkpoint = read_text(dir + "/checkpoint.otl");
  const std::string fresh = tmp / "fresh";
  fs::create_directories(fresh);
  const auto run = duration_of([&] { return otl::cli::run_orf_train(train_args(tmp, fresh, "2")); });
  const std::string new_model = read_text(fresh + "/model.otl"), new_checkpoint = read_text(fresh + "/checkpoint.otl");
  REQUIRE(new_model != old_model);
  constexpr int kKills = 24;
  int replaced = 0;
  for (int k = 0; k <= kKills; ++k) {
    killed_after([&] { return otl::cli::run_orf_train(train_args(tmp, dir, "2")); }, run * k / kKills);
    const std::string model = read_text(dir + "/model.otl"), checkpoint = read_text(dir + "/checkpoint.otl");
    INFO("kill " << k << " of " << kKills << " after " << (run * k / kKills).count() << " us");
    CHECK((model == old_model || model == new_model));
    CHECK((checkpoint == old_checkpoint || checkpoint == new_checkpoint));
    if (model == new_model) ++replaced;
    // Back to the old pair for the next kill.
    write_text(dir + "/model.otl", old_model);
    write_text(dir + "/checkpoint.otl", old_checkpoint);
  }
  WARN(replaced << " of " << kKills + 1 << " killed runs had replaced the model");
}

TEST_CASE("outputs: otl track and otl replay killed at any moment leave the old or the new output whole",
          "[replay][outputs][faults]") {
  TempDir tmp("kill_track");
  const std::string results = tmp / "results.txt";
  const std::vector<std::string> track_old = {"--kitti-tracking", drive_dir(), "--out", results};
  REQUIRE(otl::cli::run_track(track_old) == 0);
  const std::string old_results = read_text(results);
  const std::vector<std::string> track_new = {"--kitti-tracking", drive_dir(), "--out", results, "--ego", "none"};
  const auto run = duration_of([&] { return otl::cli::run_track(track_new); });
  const std::string new_results = read_text(results);
  REQUIRE(new_results != old_results);
  constexpr int kKills = 12;
  for (int k = 0; k <= kKills; ++k) {
    write_text(results, old_results);
    killed_after([&] { return otl::cli::run_track(track_new); }, run * k / kKills);
    const std::string now = read_text(results);
    INFO("track kill " << k);
    CHECK((now == old_results || now == new_results));
  }

  // A replay --force over a previous run: once the next `otl replay` on OUT has resolved what a
  // kill during the commit left (otl::replay::recover_run), OUT is the old run or the new one
  // whole.  (A run's
  // metrics.json holds its timings: the old run is snapshotted each time, the new one is
  // recognised by its file names and seed.)
  const std::string out = tmp / "run";
  std::vector<std::string> again = replay_args(out);
  again.insert(again.end(), {"--force", "--seed", "7"});
  REQUIRE(replay(replay_args(out)) == 0);
  const auto replay_run = duration_of([&] { return replay(again); });
  std::vector<std::string> new_names;
  for (const auto& file : snapshot(out)) new_names.push_back(file.first);
  const auto is_new_run = [&](const std::vector<std::pair<std::string, std::string>>& files) {
    std::vector<std::string> names;
    for (const auto& file : files) names.push_back(file.first);
    return names == new_names && at(read_json(out + "/metrics.json"), "source.seed").as_uint() == 7;
  };
  constexpr int kReplayKills = 4;
  for (int k = 0; k <= kReplayKills; ++k) {
    std::error_code ec;
    fs::remove_all(out, ec);
    fs::remove_all(out + ".partial", ec);
    fs::remove_all(out + ".replaced", ec);
    REQUIRE(replay(replay_args(out)) == 0);
    const auto old_run = snapshot(out);
    killed_after([&] { return replay(again); }, replay_run * k / kReplayKills);
    otl::replay::Recovery recovery;
    std::string error;
    REQUIRE(otl::replay::recover_run(out, recovery, error));
    const auto now = snapshot(out);
    INFO("replay kill " << k << ": " << recovery.said);
    const bool whole = now == old_run || is_new_run(now);
    CHECK(whole);
  }
}
