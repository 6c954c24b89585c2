// Faults from outside the solver (issue 12, "Runs you can stop, resume and trust"): an output directory that
// cannot be written, a file-size limit reached mid-run (as a full disk), and a case too large for the
// machine (a rank of a distributed run that dies: tests/mpi/run_on_ranks.py). Each ends with status 2 or 3 and
// one "isph:" line that says what happened, and leaves what was written before it readable.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "run_support.hpp"

namespace isph::runs {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

fs::path c100() { return source_dir() / "cases/paper/C100.toml"; }

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// An isph command started with fork and exec (run_isph goes through a shell), so that the test knows its
// process id; stdout and stderr go to files of `scratch`, and a file-size limit (bytes) and environment
// variables ("NAME=value") may be added.
class Started {
 public:
  Started(const std::vector<std::string>& args, const fs::path& scratch,
          rlim_t file_size_limit = RLIM_INFINITY, std::vector<std::string> environment = {}) {
    static int counter = 0;
    const std::string tag = "started_" + std::to_string(counter++);
    out_ = (scratch / (tag + "_stdout.txt")).string();
    err_ = (scratch / (tag + "_stderr.txt")).string();
    std::vector<std::string> words = {isph_binary().string()};
    words.insert(words.end(), args.begin(), args.end());
    for (const auto& w : words) command_.append(command_.empty() ? "" : " ").append(shell_quote(w));
    std::vector<char*> argv;
    for (auto& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    for (char** e = environ; *e != nullptr; ++e) environment.emplace_back(*e);
    std::vector<char*> envp;
    for (auto& e : environment) envp.push_back(e.data());
    envp.push_back(nullptr);
    start_ = Clock::now();
    pid_ = fork();
    if (pid_ == 0) {  // only async-signal-safe calls from here to exec
      const int in = open("/dev/null", O_RDONLY);
      const int out = open(out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int err = open(err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (in < 0 || out < 0 || err < 0) _exit(126);
      dup2(in, STDIN_FILENO);
      dup2(out, STDOUT_FILENO);
      dup2(err, STDERR_FILENO);
      const rlimit limit{file_size_limit, file_size_limit};
      if (file_size_limit != RLIM_INFINITY && setrlimit(RLIMIT_FSIZE, &limit) != 0) _exit(126);
      execve(argv[0], argv.data(), envp.data());
      _exit(127);
    }
  }
  ~Started() {
    if (running()) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  Started(const Started&) = delete;
  Started& operator=(const Started&) = delete;

  pid_t pid() const { return pid_; }
  bool running() {
    if (pid_ <= 0 || done_) return false;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) != pid_) return true;
    done_ = true;
    status_ = status;
    return false;
  }

  // Waits for the command to end, killing it after `limit`; exit_code -1 where it did not exit by itself.
  RunResult wait(std::chrono::duration<double> limit) {
    while (running() && Clock::now() - start_ < limit) std::this_thread::sleep_for(10ms);
    if (running()) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
      done_ = true;
      status_ = -1;
    }
    RunResult r;
    r.command = command_;
    r.seconds = seconds_since(start_);
    if (status_ != -1 && WIFEXITED(status_)) r.exit_code = WEXITSTATUS(status_);
    r.out = read_file(out_);
    r.err = read_file(err_);
    return r;
  }

 private:
  std::string out_, err_, command_;
  Clock::time_point start_;
  pid_t pid_ = -1;
  bool done_ = false;
  int status_ = -1;
};

std::size_t history_rows(const fs::path& file) {
  const std::string text = read_file(file);
  const auto lines = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
  return lines > 0 ? lines - 1 : 0;
}

// history.csv as a reader finds it: the header, and every row whole (ending in a line break, every field a
// number).
void expect_history_readable(const fs::path& file) {
  const std::string text = read_file(file);
  ASSERT_FALSE(text.empty()) << file;
  EXPECT_EQ(text.back(), '\n') << file << " ends in a half-written row:\n"
                               << text.substr(text.rfind('\n') + 1);
  const Csv history = read_csv(file);
  EXPECT_EQ(history.header.front(), "step") << file;
  EXPECT_TRUE(history_rows_finite(history)) << file;
}

// --- output that cannot be written: status 2 naming the path -----------------------------------------

class OutputFaults : public ::testing::Test {
 protected:
  // A one-step run of C100 at d/dx = 6 into `out`.
  RunResult run_into(const fs::path& out, std::initializer_list<std::string> sets = {}) {
    std::vector<std::string> args =
        quiet_run_args(c100(), out, {"numerics.resolution=6", "numerics.max_steps=1"});
    for (const auto& s : sets) args.insert(args.end(), {"--set", s});
    return run_isph(args, scratch_.path());
  }
  static void expect_refused(const RunResult& r, const std::vector<std::string>& expected) {
    EXPECT_EQ(r.exit_code, 2) << r;
    const auto lines = r.isph_lines();
    ASSERT_EQ(lines.size(), 1u) << r;
    std::printf("%s\n", lines[0].c_str());
    EXPECT_EQ(lines[0].rfind("isph: error: ", 0), 0u) << r;
    for (const auto& e : expected)
      EXPECT_NE(lines[0].find(e), std::string::npos) << "no \"" << e << "\" in\n" << r;
  }
  TempDir scratch_{"output"};
};

TEST_F(OutputFaults, AnOutputDirectoryUnderAFileIsRefusedBeforeTheSetUp) {
  write_file(scratch_ / "plain", "a file, not a directory\n");
  const fs::path out = scratch_ / "plain" / "out";
  const RunResult r = run_into(out);
  expect_refused(r, {"cannot create the output directory '" + out.string() + "'", "Not a directory"});
  EXPECT_LT(r.seconds, 10.0) << "refused only after the set-up?";
}

TEST_F(OutputFaults, AReadOnlyOutputDirectoryIsRefused) {
  if (geteuid() == 0) GTEST_SKIP() << "root writes in a read-only directory";
  const fs::path locked = scratch_ / "locked";
  fs::create_directories(locked);
  fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                              fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
  expect_refused(run_into(locked),
                 {"cannot write in the output directory '" + locked.string() + "'", "Permission denied"});
  expect_refused(
      run_into(locked / "sub"),
      {"cannot create the output directory '" + (locked / "sub").string() + "'", "Permission denied"});
  fs::permissions(locked, fs::perms::owner_all);
}

// An output file that cannot be opened (a directory in the place of history.csv): status 2 naming it.
TEST_F(OutputFaults, AnOutputFileThatCannotBeOpenedIsNamed) {
  const fs::path out = scratch_ / "out";
  fs::create_directories(out / "history.csv");
  expect_refused(run_into(out), {(out / "history.csv").string()});
}

// --- a file-size limit reached mid-run (as a full disk): status 2 or 3, what was written kept ----------

// The Eigen solver: under a file-size limit this small Open MPI cannot start (hypre_solver.cpp refuses it).
TEST_F(OutputFaults, AFileSizeLimitMidRunEndsTheRunAndKeepsTheHistory) {
  const fs::path out = scratch_ / "out";
  constexpr rlim_t limit = 6000;  // history.csv reaches it after some 20 steps of C100 at d/dx = 6
  Started run(quiet_run_args(
                  c100(), out,
                  {"numerics.resolution=6", "numerics.ppe_solver=bicgstab-ilut", "numerics.max_steps=500"}),
              scratch_.path(), limit);
  const RunResult r = run.wait(300s);
  EXPECT_TRUE(r.exit_code == 2 || r.exit_code == 3) << r;
  const auto lines = r.isph_lines();
  ASSERT_EQ(lines.size(), 1u) << r;
  EXPECT_NE(lines[0].find((out / "history.csv").string()), std::string::npos) << r;
  std::printf("%s\n", lines[0].c_str());
  EXPECT_LE(fs::file_size(out / "history.csv"), limit);
  EXPECT_GE(history_rows(out / "history.csv"), 10u);
  EXPECT_NE(lines[0].find("File too large"), std::string::npos) << "the cause, named: " << r;
}

TEST_F(OutputFaults, AFileSizeLimitMidRunLeavesNoHalfRow) {
  const fs::path out = scratch_ / "out";
  Started run(quiet_run_args(
                  c100(), out,
                  {"numerics.resolution=6", "numerics.ppe_solver=bicgstab-ilut", "numerics.max_steps=500"}),
              scratch_.path(), 6000);
  const RunResult r = run.wait(300s);
  EXPECT_TRUE(r.exit_code == 2 || r.exit_code == 3) << r;
  expect_history_readable(out / "history.csv");
}

// A snapshot that does not fit under the limit: status 2 naming it, and no part of it left behind.
TEST_F(OutputFaults, ASnapshotThatDoesNotFitLeavesNoPartOfItself) {
  const fs::path out = scratch_ / "out";
  Started run(quiet_run_args(c100(), out,
                             {"numerics.resolution=6", "numerics.ppe_solver=bicgstab-ilut",
                              "numerics.max_steps=5", "output.snapshot_interval=0.1"},
                             /*snapshots=*/true),
              scratch_.path(), 200000);  // a snapshot at d/dx = 6 is some 950 kB
  const RunResult r = run.wait(300s);
  EXPECT_EQ(r.exit_code, 2) << r;
  const auto lines = r.isph_lines();
  ASSERT_EQ(lines.size(), 1u) << r;
  EXPECT_EQ(lines[0], "isph: error: cannot write '" + (out / "snapshots" / "particles_00000.vtu").string() +
                          "': File too large")
      << r;
  for (const auto& e : fs::recursive_directory_iterator(out))
    EXPECT_NE(e.path().extension(), ".tmp") << e.path() << " left behind";
  EXPECT_FALSE(fs::exists(out / "snapshots" / "particles_00000.vtu"));
}

// --- a case too large for the machine: refused before the set-up -------------------------------------

// The new user: `domain.height = 1000000` (a typo) passed `isph check`, and `isph run` sat silent in
// the set-up of 2.6 billion particles. Both now refuse it at once, with the estimate and the key to override.
TEST(RunSize, ATypoInTheBoxIsRefusedByCheckAndRun) {
  TempDir scratch("size");
  const fs::path out = scratch / "out";
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"check", c100().string(), "--set", "domain.height=1000000"},
        {"run", c100().string(), "--out", out.string(), "--set", "domain.height=1000000"}}) {
    const RunResult r = run_isph(args, scratch.path());
    EXPECT_EQ(r.exit_code, 2) << r;
    EXPECT_LT(r.seconds, 10.0) << r;
    const auto lines = r.err_lines();
    ASSERT_EQ(lines.size(), 1u) << r;
    for (const char* part :
         {"isph: error: the box 8 x 1e+06 at d/dx = 18 makes about 2.59 billion particles",
          "GiB of memory, more than the", "available", "numerics.memory_limit", "domain.height"})
      EXPECT_NE(lines[0].find(part), std::string::npos) << "no \"" << part << "\" in\n" << r;
  }
  EXPECT_FALSE(fs::exists(out)) << "a refused case still created its output directory";
}

TEST(RunSize, TheMemoryLimitKeySetsTheLimit) {
  TempDir scratch("limit");
  // C100 as shipped: about 62,200 particles and 0.13 GiB; check says so.
  const RunResult fits = run_isph({"check", c100().string()}, scratch.path());
  EXPECT_EQ(fits.exit_code, 0) << fits;
  EXPECT_NE(fits.out.find("about 62,200 particles and 0.13 GiB of memory"), std::string::npos) << fits;
  const RunResult refused =
      run_isph({"check", c100().string(), "--set", "numerics.memory_limit=0.1"}, scratch.path());
  EXPECT_EQ(refused.exit_code, 2) << refused;
  EXPECT_NE(refused.err.find("more than numerics.memory_limit = 0.1 GiB"), std::string::npos) << refused;
  // Past the memory, the 32-bit indices: a limit that allows the typo's 6,000 GiB cannot allow that.
  const RunResult indices = run_isph(
      {"check", c100().string(), "--set", "domain.height=1000000", "--set", "numerics.memory_limit=100000"},
      scratch.path());
  EXPECT_EQ(indices.exit_code, 2) << indices;
  EXPECT_NE(indices.err.find("more than isph's 32-bit indices hold"), std::string::npos) << indices;
}

}  // namespace
}  // namespace isph::runs
