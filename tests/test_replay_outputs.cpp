// `otl replay`'s outputs are all-or-nothing and its resume state is checked field by field
// (issue 17): a previous run is refused without --force and replaced only once the new run
// has finished (a disk that fills half-way leaves it whole); an unwritable --out fails before
// the first frame; --resume on a finished run changes nothing; a resume.state with flipped
// bytes, an old format, edited fields (CRC recomputed) or another dataset's identity is refused.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <string>
#include <vector>

#include "otl/core/random.hpp"
#include "otl/posix/file.hpp"
#include "otl/replay/resume_state.hpp"
#include "otl/replay/run_directory.hpp"
#include "command.hpp"
#include "test_replay_support.hpp"

using otl::report::Json;
using namespace otl::test::replay;

namespace {

std::vector<std::string> small_run(const std::string& out) {
  return {drive_dir(), "--out", out, "--frames", "0:10", "--pictures", "0", "--no-comparators"};
}

/// The run in a child process whose files may not grow past limit_bytes (writes beyond fail
/// with EFBIG: SIGXFSZ ignored), as on a full disk.
int run_with_file_limit(const std::vector<std::string>& args, rlim_t limit_bytes) {
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{limit_bytes, limit_bytes};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    ::_exit(replay(args));
  }
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  REQUIRE(WIFEXITED(status));
  return WEXITSTATUS(status);
}

/// small_run(out) with a checkpoint after frame 4, crashed (the testing aid, exit 137) after
/// frame 6 in a child process: OUT holds a run to resume.
void crashed_small_run(const std::string& out) {
  std::vector<std::string> args = small_run(out);
  args.insert(args.end(), {"--checkpoint-every", "4", "--crash-after-frames", "6"});
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) ::_exit(replay(args));
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  REQUIRE(WIFEXITED(status));
  REQUIRE(WEXITSTATUS(status) == 137);
}

/// commit_run(partial, out) in a child process killed (exit 137) right after step.
void commit_killed_after(const std::string& partial, const std::string& out, int step) {
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    std::string error;
    otl::replay::commit_run(partial, out, step, error);
    ::_exit(1);
  }
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  REQUIRE(WIFEXITED(status));
  REQUIRE(WEXITSTATUS(status) == 137);
}

/// Every regular file under dir with its bytes.
std::vector<std::pair<std::string, std::string>> snapshot(const std::string& dir) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) out.emplace_back(fs::relative(e.path(), dir).string(), read_text(e.path().string()));
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST_CASE("replay outputs: a previous run is refused without --force and stays whole until the new one finished",
          "[replay]") {
  TempDir tmp("outputs");
  const std::string out = tmp / "out";
  REQUIRE(replay(small_run(out)) == 0);
  const auto before = snapshot(out);
  REQUIRE(!before.empty());

  // Without --force: refused (usage, exit 2), nothing touched.
  Captured r = replay_captured(small_run(out));
  CHECK(r.code == 2);
  CHECK(r.err.find(out + " holds a previous run; give --force") != std::string::npos);
  CHECK(snapshot(out) == before);

  // --force on a disk that fills half-way (files capped at 64 KiB: the checkpoint cannot be
  // written): exit 1, the previous run is whole.
  std::vector<std::string> args = small_run(out);
  args.push_back("--force");
  CHECK(run_with_file_limit(args, 64 * 1024) == 1);
  CHECK(snapshot(out) == before);

  // --force that finishes: the new run replaces the old one whole (no file of the old run
  // left beside it).
  write_text(out + "/stale-from-an-old-run.txt", "old\n");
  args = small_run(out);
  args.insert(args.end(), {"--force", "--seed", "7"});
  REQUIRE(replay(args) == 0);
  CHECK_FALSE(fs::exists(out + "/stale-from-an-old-run.txt"));
  CHECK_FALSE(fs::exists(out + ".partial"));
  CHECK(at(read_json(out + "/metrics.json"), "source.seed").as_uint() == 7);
}

TEST_CASE("replay outputs: an --out that cannot be written fails before the first frame", "[replay]") {
  TempDir tmp("unwritable");
  write_text(tmp / "a-file", "x\n");
  const Captured r = replay_captured(small_run(tmp / "a-file/out"));  // a file where a directory must be
  CHECK(r.code == 1);
  CHECK(r.err.find(tmp / "a-file/out" + ": cannot write the run there") != std::string::npos);
  CHECK(r.err.find("frame 1/") == std::string::npos);  // no frame was processed
}

TEST_CASE("replay outputs: --resume on a finished run says so and changes nothing", "[replay]") {
  TempDir tmp("resume_finished");
  const std::string out = tmp / "out";
  REQUIRE(replay(small_run(out)) == 0);
  const auto before = snapshot(out);
  const Captured r = replay_captured({"--resume", out});
  CHECK(r.code == 0);
  CHECK(snapshot(out) == before);
}

TEST_CASE("replay outputs: a hostile resume.state is refused, never followed", "[replay]") {
  TempDir tmp("resume_hostile");
  const std::string out = tmp / "out";
  crashed_small_run(out);
  const std::string path = out + "/resume.state";
  const std::string good = read_text(path);
  const std::vector<std::uint8_t> bytes(good.begin(), good.end());
  otl::replay::detail::ResumeState state;
  std::string error;
  REQUIRE(otl::replay::detail::decode_resume_state(bytes, state, error));
  CHECK(at(state.progress, "frames_done").as_uint() == 4);

  const auto refused = [&](const std::string& content, const std::string& what) {
    write_text(path, content);
    const Captured r = replay_captured({"--resume", out});
    INFO(what << ": " << r.err);
    CHECK(r.code == 1);
    CHECK(r.err.find(path + ": ") != std::string::npos);
    CHECK(r.err.find(what) != std::string::npos);
  };
  // 20 random byte flips: every one caught by the CRC (or the framing before it).
  otl::Pcg32 rng(99, 3);
  for (int i = 0; i < 20; ++i) {
    std::string flipped = good;
    const std::size_t at_byte = 10 + rng.uniform_u32(static_cast<std::uint32_t>(good.size() - 10));
    flipped[at_byte] = static_cast<char>(flipped[at_byte] ^ static_cast<char>(1 + rng.uniform_u32(255)));
    write_text(path, flipped);
    const Captured r = replay_captured({"--resume", out});
    INFO("flip at " << at_byte << ": " << r.err);
    CHECK(r.code == 1);
  }
  refused("OTLRESUME1\n" + good.substr(10), "not an otl replay resume file");
  std::string old_format = good;
  old_format[10] = 1;  // format 1, the unchecked one
  refused(old_format, "resume format 1 was written by an older otl");
  old_format[10] = 2;  // format 2 held samples.libsvm and tracks.txt inside: refused the same way
  refused(old_format, "resume format 2 was written by an older otl; this one reads format 3 (start the run again)");

  // Edited fields with the CRC recomputed: refused by the field checks.
  const auto edited = [&](const std::string& key, const Json& value) {
    otl::replay::detail::ResumeState s = state;
    s.progress.set(key, value);
    const std::vector<std::uint8_t> e = otl::replay::detail::encode_resume_state(s);
    return std::string(e.begin(), e.end());
  };
  refused(edited("frames_done", Json(1e15)), "frames_done is not an integer in [0, 8]");
  refused(edited("frames_done", Json(-1)), "frames_done is not an integer");
  refused(edited("frames_done", Json(2.5)), "frames_done is not an integer");
  refused(edited("version", Json(99)), "progress version is not 3");
  refused(edited("prequential", Json::array()), "prequential is not a 3 x 3 matrix");
  Json dataset = *state.progress.find("dataset");
  dataset.set("last_frame", Json(5000));
  refused(edited("dataset", dataset), "the state belongs to another dataset or split");
  // Arguments pointing at another dataset (the frames differ): refused the same way.
  Json args_json = Json::array();
  for (const std::string& a : {drive_dir(), std::string("--out"), out, std::string("--frames"), std::string("2:12"),
                               std::string("--pictures"), std::string("0"), std::string("--no-comparators")}) {
    args_json.push(Json(a));
  }
  refused(edited("args", args_json), "the state belongs to another dataset or split");

  // The intact state still resumes.
  write_text(path, good);
  CHECK(replay({"--resume", out}) == 0);
}

TEST_CASE("otl track --out on a full disk: exit 1, the previous results file whole", "[replay][track]") {
  TempDir tmp("track_out");
  const std::string results = tmp / "results.txt";
  REQUIRE(otl::cli::run_track({"--kitti-tracking", drive_dir(), "--out", results}) == 0);
  const std::string before = read_text(results);
  REQUIRE(before.size() > 4096);
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{4096, 4096};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    ::_exit(otl::cli::run_track({"--kitti-tracking", drive_dir(), "--out", results}));
  }
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 1);
  CHECK(read_text(results) == before);
  // An --out that cannot be written fails before the tracking.
  CHECK(otl::cli::run_track({"--kitti-tracking", drive_dir(), "--out", tmp / "missing/results.txt"}) == 1);
}

// Issue 17 item 4: a kill between the steps of moving a finished --force run over the previous
// one (otl/replay/run_directory.hpp) is resolved by the next `otl replay` on OUT, the same way
// every time: once the new run is declared complete (step 1) the swap is finished, before it
// the previous run stays.
TEST_CASE("replay outputs: a --force run killed at each step of its commit is resolved by the next run", "[replay]") {
  TempDir tmp("commit_kill");
  const std::string old_run = tmp / "old", new_run = tmp / "new";
  REQUIRE(replay(small_run(old_run)) == 0);
  std::vector<std::string> args = small_run(new_run);
  args.insert(args.end(), {"--seed", "7"});
  REQUIRE(replay(args) == 0);
  const auto old_files = snapshot(old_run);
  const auto new_files = snapshot(new_run);
  REQUIRE(old_files != new_files);
  const std::string out = tmp / "out", partial = out + ".partial", replaced = out + ".replaced";
  for (int step = 0; step <= 5; ++step) {
    INFO("killed after step " << step);
    std::error_code ec;
    for (const std::string& d : {out, partial, replaced}) fs::remove_all(d, ec);
    fs::copy(old_run, out, fs::copy_options::recursive);
    fs::copy(new_run, partial, fs::copy_options::recursive);
    if (step > 0) commit_killed_after(partial, out, step);  // step 0: killed before the commit began
    const bool completed = step >= 1;
    // What the kill left: never both runs lost, the old one aside until step 4.
    CHECK((fs::exists(out) || fs::exists(replaced)));
    otl::replay::Recovery recovery;
    std::string error;
    REQUIRE(otl::replay::recover_run(out, recovery, error));
    CHECK(snapshot(out) == (completed ? new_files : old_files));
    CHECK_FALSE(fs::exists(replaced));
    CHECK(fs::exists(partial) == !completed);  // a partial never declared complete stays for --resume
    CHECK_FALSE(fs::exists(out + "/" + otl::replay::kRunCompleteMarker));
    CHECK(recovery.said.empty() == (step == 0 || step >= 4));  // after step 4 only the marker is left
    // Resolved once: a second look changes nothing.
    REQUIRE(otl::replay::recover_run(out, recovery, error));
    CHECK(recovery.said.empty());
  }

  // Through the command: killed between the renames (OUT gone, the old run in OUT.replaced);
  // `otl replay --resume OUT` finishes the swap, says so, and finds the run finished.
  std::error_code ec;
  for (const std::string& d : {out, partial, replaced}) fs::remove_all(d, ec);
  fs::copy(old_run, out, fs::copy_options::recursive);
  fs::copy(new_run, partial, fs::copy_options::recursive);
  commit_killed_after(partial, out, 2);
  REQUIRE_FALSE(fs::exists(out));
  Captured r = replay_captured({"--resume", out});
  INFO(r.err);
  CHECK(r.code == 0);
  CHECK(r.err.find(out + ": a --force run was killed while it replaced the previous run; it had finished") !=
        std::string::npos);
  CHECK(snapshot(out) == new_files);
  // The old run aside and no marker (a kill during step 1's write): the old run comes back
  // before a new --force run replaces it.
  fs::rename(out, replaced);
  args = small_run(out);
  args.push_back("--force");
  r = replay_captured(args);
  CHECK(r.code == 0);
  CHECK(r.err.find("the previous run was restored (" + replaced + " -> " + out + ")") != std::string::npos);
  CHECK_FALSE(fs::exists(replaced));
  CHECK(at(read_json(out + "/metrics.json"), "source.seed").as_uint() == 2021);
}

// Issue 15: samples.libsvm and tracks.txt are streamed to disk while the run goes on; the
// resume state records their length and CRC, and a resume refuses a file changed since.
TEST_CASE("replay outputs: streamed samples and tracks are checked against the resume state", "[replay]") {
  TempDir tmp("streams");
  const std::string out = tmp / "out";
  const auto crash = [&] {
    std::error_code ec;
    fs::remove_all(out, ec);
    crashed_small_run(out);
  };
  crash();
  // While the run goes on the outputs are streams (no stale final file beside them).
  const std::string stream = out + "/samples.libsvm.stream";
  REQUIRE(fs::exists(stream));
  CHECK_FALSE(fs::exists(out + "/samples.libsvm"));
  CHECK(fs::exists(out + "/tracks.txt.stream"));
  otl::replay::detail::ResumeState state;
  std::string error;
  const std::string bytes = read_text(out + "/resume.state");
  REQUIRE(otl::replay::detail::decode_resume_state(std::vector<std::uint8_t>(bytes.begin(), bytes.end()), state, error));
  const otl::replay::detail::StreamMark mark = otl::replay::detail::stream_mark_of(state.progress, "samples.libsvm");
  REQUIRE(mark.bytes > 0);
  CHECK(fs::file_size(stream) >= mark.bytes);  // frames 5 and 6 ran after the checkpoint

  std::string text = read_text(stream);
  text[mark.bytes / 2] = text[mark.bytes / 2] == '1' ? '2' : '1';  // a byte before the mark
  write_text(stream, text);
  Captured r = replay_captured({"--resume", out});
  CHECK(r.code == 1);
  CHECK(r.err.find(stream + ": its first " + std::to_string(mark.bytes) + " bytes have CRC-32") != std::string::npos);

  crash();
  fs::resize_file(stream, mark.bytes - 1);
  r = replay_captured({"--resume", out});
  CHECK(r.code == 1);
  CHECK(r.err.find(stream + ": holds " + std::to_string(mark.bytes - 1) + " bytes, fewer than the " +
                   std::to_string(mark.bytes)) != std::string::npos);

  crash();
  fs::remove(stream);
  r = replay_captured({"--resume", out});
  CHECK(r.code == 1);
  CHECK(r.err.find(stream + ": missing") != std::string::npos);

  // Intact: resumed to the end, the outputs published under their names, no stream left.
  crash();
  REQUIRE(replay({"--resume", out}) == 0);
  CHECK(fs::exists(out + "/samples.libsvm"));
  CHECK(fs::exists(out + "/tracks.txt"));
  CHECK_FALSE(fs::exists(stream));
  CHECK_FALSE(fs::exists(out + "/tracks.txt.stream"));
  CHECK(read_text(out + "/tracks.txt") == read_text(out + "/export/kitti_tracking/data/0000.txt"));
}
