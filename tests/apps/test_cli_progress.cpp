// The progress line of run, simulate, benchmark and consistency: drawn on stderr only when
// stderr is a terminal (here a pseudo-terminal), erased at the end, never with --quiet, and
// the work's output the same either way.

#include <fcntl.h>
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>

#include "cli_runner.hpp"
#include "support/test_data.hpp"
#include "support/wall_dataset.hpp"

namespace ekfslam {
namespace {

using test::contains;

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct CliRun {
  int exit_code = -1;
  std::string out;  ///< stdout (a file)
  std::string err;  ///< stderr: a file, or what the pseudo-terminal showed
};

enum class Stderr { file, terminal };

// Runs `ekfslam ARGS` with stdout into a file and stderr into a file or a pseudo-terminal
// 100 columns wide. nullopt when no pseudo-terminal can be opened here.
std::optional<CliRun> run_ekfslam(const std::string& args, Stderr where,
                                  const std::filesystem::path& scratch) {
  const auto out_file = scratch / "stdout.txt";
  const auto err_file = scratch / "stderr.txt";
  const int out_fd = ::open(out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  int master = -1, err_fd = -1;
  if (where == Stderr::terminal) {
    winsize size{};
    size.ws_col = 100;
    size.ws_row = 24;
    if (::openpty(&master, &err_fd, nullptr, nullptr, &size) != 0) {
      ::close(out_fd);
      return std::nullopt;
    }
  } else {
    err_fd = ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  }
  const std::string command = "exec " + std::string(EKFSLAM_BINARY) + " " + args;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(out_fd, STDOUT_FILENO);
    ::dup2(err_fd, STDERR_FILENO);
    if (master >= 0) {
      ::close(master);
    }
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(out_fd);
  ::close(err_fd);
  CliRun run;
  if (master >= 0) {
    char buffer[4096];
    for (;;) {  // until the child's side closes (EIO)
      const ssize_t n = ::read(master, buffer, sizeof buffer);
      if (n > 0) {
        run.err.append(buffer, static_cast<std::size_t>(n));
      } else if (n < 0 && errno == EINTR) {
        continue;
      } else {
        break;
      }
    }
    ::close(master);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = read_file(out_file);
  if (where == Stderr::file) {
    run.err = read_file(err_file);
  }
  return run;
}

#define EKFSLAM_RUN_OR_SKIP(var, args, where, scratch)                       \
  const std::optional<CliRun> var##_opt = run_ekfslam(args, where, scratch); \
  if (!var##_opt) {                                                          \
    GTEST_SKIP() << "no pseudo-terminal here (openpty failed): " << (args);  \
  }                                                                          \
  const CliRun& var = *var##_opt;                                            \
  ASSERT_EQ(var.exit_code, 0) << "ekfslam " << (args) << "\n" << var.out << var.err

// The line was drawn, redrawn in place and erased at the end: the terminal's last bytes
// blank it and return to its start, nothing is left after it.
void expect_drawn_and_erased(const std::string& shown, const std::string& final_count) {
  EXPECT_TRUE(contains(shown, "\r")) << shown;
  EXPECT_TRUE(contains(shown, final_count)) << shown;
  EXPECT_TRUE(contains(shown, " left")) << shown;
  EXPECT_EQ(shown.find('\n'), std::string::npos) << "the line is not left behind: " << shown;
  ASSERT_FALSE(shown.empty());
  EXPECT_EQ(shown.back(), '\r') << shown;
  const std::size_t last_draw = shown.rfind(final_count);
  EXPECT_EQ(shown.find_first_not_of(" \r", shown.find('\r', last_draw)), std::string::npos)
      << "ends with the line blanked: " << shown;
}

TEST(CliProgress, RunDrawsItsLineOnATerminalOnly) {
  test::ScratchDir dir("cli_progress_run");
  const auto data = dir.path() / "wall";
  test::write_wall_dataset(data, 6);
  const std::string args = "run " + data.string() + " --method ekf-fr --out ";

  EKFSLAM_RUN_OR_SKIP(to_file, args + (dir.path() / "file").string(), Stderr::file, dir.path());
  EXPECT_EQ(to_file.err, "") << "no progress into a file";
  EXPECT_TRUE(contains(to_file.out, "ekf-fr: 6 frames")) << to_file.out;

  EKFSLAM_RUN_OR_SKIP(shown, args + (dir.path() / "tty").string(), Stderr::terminal, dir.path());
  expect_drawn_and_erased(shown.err, "6/6 frames");
  EXPECT_TRUE(contains(shown.err, "ekf-fr [")) << shown.err;
  EXPECT_TRUE(contains(shown.err, "0/6 frames")) << "drawn before the first frame: " << shown.err;
  EXPECT_TRUE(contains(shown.out, "ekf-fr: 6 frames")) << shown.out;
  EXPECT_FALSE(contains(shown.out, "\r")) << "stdout has no progress";

  EKFSLAM_RUN_OR_SKIP(quiet, args + (dir.path() / "quiet").string() + " --quiet", Stderr::terminal,
                      dir.path());
  EXPECT_EQ(quiet.err, "") << "--quiet: nothing on the terminal";

  // The same run with and without the line.
  for (const char* file : {"trajectory.txt", "pose_covariance.txt"}) {
    const std::string reference = read_file(dir.path() / "file" / file);
    EXPECT_FALSE(reference.empty()) << file;
    EXPECT_EQ(read_file(dir.path() / "tty" / file), reference) << file;
    EXPECT_EQ(read_file(dir.path() / "quiet" / file), reference) << file;
  }
}

TEST(CliProgress, SimulateDrawsItsLineOnATerminalOnly) {
  test::ScratchDir dir("cli_progress_simulate");
  const std::string args = "simulate --scenario paper-indoor-7 --frames 4 --out ";
  EKFSLAM_RUN_OR_SKIP(to_file, args + (dir.path() / "file").string(), Stderr::file, dir.path());
  EXPECT_EQ(to_file.err, "");
  EKFSLAM_RUN_OR_SKIP(shown, args + (dir.path() / "tty").string(), Stderr::terminal, dir.path());
  expect_drawn_and_erased(shown.err, "4/4 frames");
  EXPECT_TRUE(contains(shown.err, "paper-indoor-7 [")) << shown.err;
  EKFSLAM_RUN_OR_SKIP(quiet, args + (dir.path() / "quiet").string() + " -q", Stderr::terminal,
                      dir.path());
  EXPECT_EQ(quiet.err, "");
  for (const char* file : {"groundtruth.txt", "frames.txt", "range/000003.png"}) {
    EXPECT_EQ(read_file(dir.path() / "tty" / file), read_file(dir.path() / "file" / file)) << file;
  }
}

TEST(CliProgress, BenchmarkCountsRunsUnderItsStdoutLines) {
  test::ScratchDir dir("cli_progress_benchmark");
  test::write_wall_dataset(dir.path() / "data" / "wall", 4);
  const std::string args = "benchmark --suite real --data " + (dir.path() / "data").string() +
                           " --methods vro --runs 3 --jobs 2 --out ";
  EKFSLAM_RUN_OR_SKIP(to_file, args + (dir.path() / "file").string(), Stderr::file, dir.path());
  EXPECT_EQ(to_file.err, "");
  EXPECT_TRUE(contains(to_file.out, "[3/3] wall vro")) << to_file.out;
  EKFSLAM_RUN_OR_SKIP(shown, args + (dir.path() / "tty").string(), Stderr::terminal, dir.path());
  expect_drawn_and_erased(shown.err, "3/3 runs");
  EXPECT_TRUE(contains(shown.err, "0/3 runs")) << shown.err;
  EXPECT_TRUE(contains(shown.out, "[3/3] wall vro")) << shown.out;
  EKFSLAM_RUN_OR_SKIP(quiet, args + (dir.path() / "quiet").string() + " --quiet", Stderr::terminal,
                      dir.path());
  EXPECT_EQ(quiet.err, "");
  EXPECT_EQ(read_file(dir.path() / "tty" / "runs" / "wall" / "vro-seed2" / "trajectory.txt"),
            read_file(dir.path() / "file" / "runs" / "wall" / "vro-seed2" / "trajectory.txt"));
}

TEST(CliProgress, AnErrorAfterTheLineIsDrawnStartsOnAClearedLine) {
  test::ScratchDir dir("cli_progress_error");
  test::write_wall_dataset(dir.path() / "data" / "wall", 3);
  const auto out = dir.path() / "out";
  std::filesystem::create_directories(out / "table.md");  // the tables cannot be written
  const std::optional<CliRun> r =
      run_ekfslam("benchmark --suite real --data " + (dir.path() / "data").string() +
                      " --methods vro --runs 2 --jobs 1 --out " + out.string(),
                  Stderr::terminal, dir.path());
  if (!r) {
    GTEST_SKIP() << "no pseudo-terminal here (openpty failed)";
  }
  EXPECT_EQ(r->exit_code, 1) << r->out << r->err;
  const std::size_t error = r->err.find("ekfslam: error: cannot write");
  ASSERT_NE(error, std::string::npos) << r->err;
  EXPECT_TRUE(contains(r->err.substr(0, error), "2/2 runs")) << r->err;
  // Just before the message: the line blanked, the cursor back at its start.
  ASSERT_GT(error, 0u);
  EXPECT_EQ(r->err[error - 1], '\r') << r->err;
  const std::size_t blank = r->err.rfind('\r', error - 2);
  ASSERT_NE(blank, std::string::npos);
  EXPECT_EQ(r->err.find_first_not_of(' ', blank + 1), error - 1) << r->err;
}

TEST(CliProgress, ConsistencyDrawsItsLineOnATerminalOnly) {
  test::ScratchDir dir("cli_progress_consistency");
  const std::string args = "consistency --runs 2 --steps 4 --jobs 2 --out ";
  EKFSLAM_RUN_OR_SKIP(to_file, args + (dir.path() / "file").string(), Stderr::file, dir.path());
  EXPECT_EQ(to_file.err, "") << "no progress into a file";
  EKFSLAM_RUN_OR_SKIP(shown, args + (dir.path() / "tty").string(), Stderr::terminal, dir.path());
  expect_drawn_and_erased(shown.err, "2/2 runs");
  EKFSLAM_RUN_OR_SKIP(quiet, args + (dir.path() / "quiet").string() + " --quiet", Stderr::terminal,
                      dir.path());
  EXPECT_EQ(quiet.err, "");
  EXPECT_EQ(read_file(dir.path() / "tty" / "nees.csv"),
            read_file(dir.path() / "file" / "nees.csv"));
}

TEST(CliProgress, HelpDocumentsTheLineAndQuiet) {
  const test::CliResult top = test::run_cli("--help");
  EXPECT_TRUE(contains(top.output, "progress line on stderr")) << top.output;
  for (const char* command : {"run", "simulate", "benchmark", "consistency"}) {
    const test::CliResult help = test::run_cli(std::string(command) + " --help");
    EXPECT_EQ(help.exit_code, 0) << help.output;
    EXPECT_TRUE(contains(help.output, "-q,--quiet")) << command << "\n" << help.output;
    EXPECT_TRUE(contains(help.output, "No progress line")) << command << "\n" << help.output;
  }
}

}  // namespace
}  // namespace ekfslam
