// Kill and resume: an `otl replay` child process that dies (a real SIGKILL once a checkpoint
// exists, and the --crash-after-frames testing aid) and is continued with --resume OUTDIR
// ends with the same model bytes as an uninterrupted run with the same options.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "test_replay_support.hpp"

using otl::report::Json;
using namespace otl::test::replay;

namespace {

constexpr int kCheckpointEvery = 5;

std::vector<std::string> run_args(const std::string& out) {
  return {drive_dir(), "--out", out, "--checkpoint-every", std::to_string(kCheckpointEvery), "--pictures", "0"};
}

/// `otl replay args` in a child process (fork, the command in-process, _exit with its code).
pid_t start_child(const std::vector<std::string>& args) {
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) ::_exit(replay(args));
  return pid;
}

int wait_child(pid_t pid) {
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  return status;
}

/// The lines of tracks.txt for frames below end.
std::vector<std::string> track_lines_before(const std::string& path, int end) {
  std::vector<std::string> out;
  for (const std::string& line : lines_of(read_text(path))) {
    if (std::stoi(fields_of(line).at(0)) < end) out.push_back(line);
  }
  return out;
}

/// The learned state and every metric but the timings and the peak RSS are the reference's.
void check_same_as_uninterrupted(const std::string& reference, const std::string& resumed) {
  for (const char* name : {"model.otl", "checkpoint.otl", "teacher.otl", "samples.libsvm"}) {
    INFO(name);
    const std::string bytes = read_text(reference + "/" + name);
    CHECK(!bytes.empty());
    CHECK(bytes == read_text(resumed + "/" + name));
  }
  const Json a = read_json(reference + "/metrics.json");
  const Json b = read_json(resumed + "/metrics.json");
  REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string& key = a.key_at(i);
    if (key == "timing_ms" || key == "peak_rss_kb") continue;
    INFO("metrics.json " << key);
    CHECK(b.key_at(i) == key);
    CHECK(without_peak_rss(b.value_at(i)) == without_peak_rss(a.value_at(i)));  // also in prequential_windows
  }
}

}  // namespace

TEST_CASE("replay resume: runs killed then resumed end with the uninterrupted model bytes", "[replay]") {
  TempDir tmp("resume");
  const std::string reference = tmp / "reference";
  REQUIRE(replay(run_args(reference)) == 0);

  // The testing aid: exit 137 right after frame 12, no final save; the last checkpoint is
  // frame 10's.
  const std::string crashed = tmp / "crashed";
  std::vector<std::string> args = run_args(crashed);
  args.insert(args.end(), {"--crash-after-frames", "12"});
  int status = wait_child(start_child(args));
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 137);
  CHECK_FALSE(fs::exists(crashed + "/metrics.json"));
  REQUIRE(fs::exists(crashed + "/resume.state"));
  CHECK(read_text(crashed + "/model.otl") != read_text(reference + "/model.otl"));
  REQUIRE(replay({"--resume", crashed}) == 0);
  check_same_as_uninterrupted(reference, crashed);
  // tracks.txt up to the checkpoint is kept as written (later lines may differ: the track
  // class votes of the frames replayed on resume come from the checkpoint's forest).
  CHECK(track_lines_before(crashed + "/tracks.txt", 10) == track_lines_before(reference + "/tracks.txt", 10));

  // A real SIGKILL as soon as the first checkpoint is on disk.
  const std::string killed = tmp / "killed";
  const pid_t pid = start_child(run_args(killed));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(10);
  while (!fs::exists(killed + "/resume.state") && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  REQUIRE(::kill(pid, SIGKILL) == 0);
  status = wait_child(pid);
  REQUIRE(WIFSIGNALED(status));  // killed mid-run (27 frames were still to go)
  CHECK(WTERMSIG(status) == SIGKILL);
  CHECK_FALSE(fs::exists(killed + "/metrics.json"));
  // The form the help shows, DIR given again (issue 19: it used to fail with "expected one DIR").
  REQUIRE(replay({drive_dir(), "--resume", killed}) == 0);
  check_same_as_uninterrupted(reference, killed);
  // Another DIR than the run's is refused, naming the run's; a finished run changes nothing.
  const std::string model_bytes = read_text(killed + "/model.otl");
  const Captured other = replay_captured({tmp.str(), "--resume", killed});
  CHECK(other.code == 1);
  CHECK(other.err.find("is a run of '" + drive_dir() + "'") != std::string::npos);
  CHECK(replay({drive_dir(), "--resume", killed}) == 0);  // "the run has finished; nothing to resume"
  CHECK(read_text(killed + "/model.otl") == model_bytes);
}

TEST_CASE("replay resume: a missing or damaged resume state is a clear error", "[replay]") {
  TempDir tmp("resume_bad");
  Captured r = replay_captured({"--resume", tmp / "nothing"});
  CHECK(r.code == 1);
  CHECK(r.err.find(tmp / "nothing/resume.state") != std::string::npos);

  const std::string out = tmp / "out";
  std::vector<std::string> args = {drive_dir(), "--out", out, "--frames", "0:6", "--checkpoint-every", "2",
                                   "--pictures", "0", "--crash-after-frames", "4"};
  const int status = wait_child(start_child(args));
  REQUIRE(WIFEXITED(status));
  REQUIRE(WEXITSTATUS(status) == 137);
  const std::string state = read_text(out + "/resume.state");
  for (const std::string& damaged : {state.substr(0, state.size() / 2), std::string("OTLRESUME1\n\xff\xff"),
                                     std::string("not a resume file")}) {
    write_text(out + "/resume.state", damaged);
    r = replay_captured({"--resume", out});
    CHECK(r.code == 1);
    CHECK(r.err.find(out + "/resume.state: ") != std::string::npos);
  }
}
