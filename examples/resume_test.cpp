// Kill-and-resume test of a training example: a run killed with SIGKILL (twice, at moments drawn
// from a seed, one of them possibly during a checkpoint's write) and resumed each time must end
// with the same files as a run never interrupted: policy (and policy_final) byte for byte, and
// metrics.csv apart from its wall_seconds column. A run stopped by SIGINT writes its checkpoint,
// exits with 130 and resumes the same way. A fresh run into a folder holding a checkpoint, and a
// resume with other settings, are refused.
//
// The moments are drawn within 300 ms of a new checkpoint. On a machine fast enough to finish the
// run before a kill lands, the kills are drawn again, from the start, within a quarter of that
// (down to 0.3 ms): a kill that comes too late tests nothing, and is not a failure of resuming.
//
//   hoil_test_resume WORKDIR PROGRAM ARGS...     (the test adds --out DIR or --resume DIR)
#include <sys/stat.h>
#include <sys/wait.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include <hoil/core/random.hpp>

#include "check.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::vector<std::string> base_command;

pid_t spawn(const std::vector<std::string>& extra, const fs::path& log) {
  std::vector<std::string> words = base_command;
  words.insert(words.end(), extra.begin(), extra.end());
  std::fflush(nullptr);  // or the child's freopen writes what this process has buffered again
  const pid_t pid = fork();
  if (pid == 0) {
    std::FILE* out = std::freopen(log.c_str(), "a", stdout);
    if (out == nullptr || dup2(fileno(stdout), STDERR_FILENO) < 0) _exit(126);
    std::vector<char*> argv;
    for (auto& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

int exit_code(int status) { return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : WEXITSTATUS(status); }

int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return exit_code(status);
}

int run(const std::vector<std::string>& extra, const fs::path& log) { return wait_exit(spawn(extra, log)); }

// The inode of DIR/checkpoint, 0 while there is none: each atomic write renames a new file over it.
ino_t checkpoint_inode(const fs::path& dir) {
  struct stat info {};
  return stat((dir / "checkpoint").c_str(), &info) == 0 ? info.st_ino : 0;
}

constexpr int stalled = -1;

// Waits until the checkpoint is a newer file than `seen`: true. False if the process ended first
// (its exit code in `code`), or wrote none for 5 minutes (then it is killed; `code` is stalled).
bool wait_for_new_checkpoint(const fs::path& dir, ino_t seen, pid_t pid, int& code) {
  const auto deadline = Clock::now() + std::chrono::minutes(5);
  while (Clock::now() < deadline) {
    const ino_t now = checkpoint_inode(dir);
    if (now != 0 && now != seen) return true;
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      code = exit_code(status);
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  kill(pid, SIGKILL);
  wait_exit(pid);
  code = stalled;
  return false;
}

// What wait_for_new_checkpoint's `code` says about a run that wrote no new checkpoint.
std::string no_checkpoint(int code, const fs::path& log) {
  return (code == stalled ? std::string("wrote no checkpoint for 5 minutes") : "ended with exit code " + std::to_string(code)) +
         " before writing a checkpoint; see " + log.string();
}

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// metrics.csv without its second column (wall_seconds), which is the only one timing changes.
std::string metrics_without_time(const fs::path& dir) {
  std::istringstream in(read(dir / "metrics.csv"));
  std::string line, out;
  while (std::getline(in, line)) {
    const auto first = line.find(',');
    const auto second = line.find(',', first + 1);
    out += line.substr(0, first) + line.substr(second) + '\n';
  }
  return out;
}

void check_same_results(const fs::path& reference, const fs::path& resumed, const char* what) {
  int policies = 0;
  for (const char* file : {"policy", "policy_final"}) {
    if (!fs::exists(reference / file)) continue;
    ++policies;
    HOIL_CHECK_MSG(read(reference / file) == read(resumed / file),
                   std::string(what) + ": " + file + " differs from the uninterrupted run's");
  }
  HOIL_CHECK_MSG(policies > 0, std::string(what) + ": the uninterrupted run wrote no policy");
  const std::string a = metrics_without_time(reference), b = metrics_without_time(resumed);
  HOIL_CHECK_MSG(a == b, std::string(what) + ": metrics.csv differs from the uninterrupted run's:\n" + a + "vs\n" + b);
  HOIL_CHECK_MSG(!fs::exists(resumed / "checkpoint"), std::string(what) + ": the finished run left its checkpoint");
  // A summary's whole-run time (hoil-atari's) counts the processes before a resume, as the
  // training's wall_seconds does, so it is never the smaller.
  const nlohmann::json summary = nlohmann::json::parse(read(resumed / "summary.json"), nullptr, false);
  if (summary.is_object() && summary.contains("total_wall_seconds")) {
    const double whole = summary["total_wall_seconds"], training = summary["wall_seconds"];
    HOIL_CHECK_MSG(whole >= training, std::string(what) + ": summary.json's total_wall_seconds " + std::to_string(whole) +
                                          " is less than its wall_seconds " + std::to_string(training));
  }
}

bool log_contains(const fs::path& log, const std::string& text) { return read(log).find(text) != std::string::npos; }

enum class KillOutcome { landed, too_late, failed };

// A run into `killed`, killed twice with SIGKILL, each time within `max_delay_us` (drawn from
// `rng`) of a new checkpoint, and resumed each time. too_late: the run ended, or had finished
// its work and removed its checkpoint, before a kill landed (its results are whole all the same,
// killed once or never). failed: a check failed.
KillOutcome kill_twice_and_resume(const fs::path& killed, const fs::path& log, hoil::Rng& rng,
                                  std::uint64_t max_delay_us) {
  fs::remove_all(killed);
  pid_t pid = spawn({"--out", killed.string()}, log);
  for (int kill_round = 0; kill_round < 2; ++kill_round) {
    int code = 0;
    if (!wait_for_new_checkpoint(killed, checkpoint_inode(killed), pid, code)) {
      if (code == 0) return KillOutcome::too_late;
      HOIL_CHECK_MSG(false, "the run " + no_checkpoint(code, log));
      return KillOutcome::failed;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(rng.below(max_delay_us)));
    kill(pid, SIGKILL);
    code = wait_exit(pid);
    if (code == 0) return KillOutcome::too_late;
    HOIL_CHECK_MSG(code == 128 + SIGKILL, "the killed run ended with exit code " + std::to_string(code) + "; see " + log.string());
    if (code != 128 + SIGKILL) return KillOutcome::failed;
    if (!fs::exists(killed / "checkpoint")) return KillOutcome::too_late;
    pid = spawn({"--resume", killed.string()}, log);
  }
  const int code = wait_exit(pid);
  HOIL_CHECK_MSG(code == 0, "the resumed run ended with exit code " + std::to_string(code) + "; see " + log.string());
  return code == 0 ? KillOutcome::landed : KillOutcome::failed;
}

}  // namespace

int main(int argc, char** argv) {
  return hoil::test::run("resume", [&] {
    if (argc < 3) throw std::runtime_error("usage: hoil_test_resume WORKDIR PROGRAM ARGS...");
    const fs::path work = argv[1];
    base_command.assign(argv + 2, argv + argc);
    fs::remove_all(work);
    fs::create_directories(work);
    const fs::path log = work / "log.txt";

    const fs::path reference = work / "uninterrupted";
    HOIL_CHECK(run({"--out", reference.string()}, log) == 0);

    // Killed twice, each time at a moment drawn from the seed after a new checkpoint appeared.
    const fs::path killed = work / "killed";
    hoil::Rng rng(20261213);
    std::uint64_t max_delay_us = 300'000;
    KillOutcome outcome = kill_twice_and_resume(killed, log, rng, max_delay_us);
    while (outcome == KillOutcome::too_late) {
      check_same_results(reference, killed, "a run that finished before a kill landed");
      if (max_delay_us <= 1000) break;
      max_delay_us /= 4;
      std::printf("resume: the run finished before a kill landed; again, with kills within %.1f ms of a checkpoint\n",
                  double(max_delay_us) / 1000.0);
      outcome = kill_twice_and_resume(killed, log, rng, max_delay_us);
    }
    HOIL_CHECK_MSG(outcome != KillOutcome::too_late,
                   "no kill landed, even within " + std::to_string(max_delay_us) +
                       " us of a checkpoint: the run finishes too soon after its checkpoints; give the test a longer run");
    if (outcome == KillOutcome::landed) check_same_results(reference, killed, "killed twice and resumed");

    // SIGINT: the run writes a checkpoint, says how to continue, and exits with 130.
    const fs::path interrupted = work / "interrupted";
    pid_t pid = spawn({"--out", interrupted.string()}, log);
    int code = 0;
    if (!wait_for_new_checkpoint(interrupted, 0, pid, code)) {
      HOIL_CHECK_MSG(false, "the run to be stopped by SIGINT " + no_checkpoint(code, log));
      return;
    }
    kill(pid, SIGINT);
    HOIL_CHECK_MSG(wait_exit(pid) == 130, "a run stopped by SIGINT should exit with 130");
    HOIL_CHECK(log_contains(log, "continue with the same command and --resume"));

    // A fresh run into that folder would overwrite it; a resume with other settings (pi_2's seed,
    // PPO's learning rate) would not continue the same run. All are refused before anything is written.
    const std::string before = read(interrupted / "checkpoint");
    HOIL_CHECK(run({"--out", interrupted.string()}, log) == 2);
    HOIL_CHECK(log_contains(log, "holds the checkpoint of an unfinished run"));
    HOIL_CHECK(run({"--resume", interrupted.string(), "--seed", "99"}, log) == 2);
    HOIL_CHECK(log_contains(log, "was written by a run with other settings"));
    HOIL_CHECK(log_contains(log, "seed: 1 vs 99"));
    HOIL_CHECK(run({"--resume", interrupted.string(), "--learning-rate", "0.01"}, log) == 2);
    HOIL_CHECK(log_contains(log, "learning_rate: ") && log_contains(log, " vs 0.01"));
    HOIL_CHECK_MSG(read(interrupted / "checkpoint") == before, "a refused command changed the checkpoint");

    // A truncated checkpoint is refused, naming the file; the run then resumes from a good one.
    {
      std::ofstream(interrupted / "checkpoint", std::ios::binary | std::ios::trunc) << before.substr(0, before.size() / 2);
    }
    HOIL_CHECK(run({"--resume", interrupted.string()}, log) == 2);
    HOIL_CHECK(log_contains(log, (interrupted / "checkpoint").string()));
    std::ofstream(interrupted / "checkpoint", std::ios::binary | std::ios::trunc) << before;
    HOIL_CHECK(run({"--resume", interrupted.string()}, log) == 0);
    check_same_results(reference, interrupted, "stopped by SIGINT and resumed");
  });
}
