// flapir optimize and resume on the ranks of an MPI job, as a cluster user runs them (Open
// MPI's mpirun --oversubscribe, several ranks on this machine): results bit for bit those of
// one process for any number of ranks and threads, a stop forwarded by mpirun, resumes on
// other rank counts and without MPI, a lost rank, bad input answered once with exit 2 from
// every rank, and the commands that run on rank 0 alone.
#include "flapir/run/cluster.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <numeric>
#include <regex>
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace flapir::test {
namespace {

namespace fs = std::filesystem;

// mpirun with `ranks` processes of `program` followed by `args` (allowed as root, as CI runs).
std::vector<std::string> mpirun(int ranks, const std::vector<std::string>& args,
                                const std::string& program = FLAPIR_BINARY) {
  std::vector<std::string> command = {FLAPIR_MPIEXEC, "--oversubscribe", "-np", std::to_string(ranks)};
  if (geteuid() == 0) command.push_back("--allow-run-as-root");
  command.push_back(program);
  command.insert(command.end(), args.begin(), args.end());
  return command;
}

// Runs `mpirun -np RANKS PROGRAM ARGS` through the shell, as flapir() does.
CommandResult flapir_on_ranks(int ranks, const std::string& args, const std::string& program = FLAPIR_BINARY) {
  std::string command;
  for (const std::string& word : mpirun(ranks, {args}, program)) command += word + " ";
  return run_shell(command);
}

// Occurrences of `what` in `text`.
int occurrences(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

// The number of designs the workers evaluated, from rank 0's statistics line (-1: no line).
long long designs_by_workers(const std::string& err) {
  std::smatch m;
  if (!std::regex_search(err, m, std::regex("over \\d+ ranks \\((\\d+) by the workers"))) return -1;
  return std::stoll(m[1]);
}

// `flapir optimize FILE -o DIR OPTIONS` on `ranks` ranks: it must exit 0 with the results of
// the one-process run in `one`, and say `layout` after "evaluating on ". Returns what it
// printed.
CommandResult optimize_on_ranks(int ranks, const std::string& file, const fs::path& dir,
                                const std::string& options, const fs::path& one,
                                const std::string& layout) {
  const CommandResult r =
      flapir_on_ranks(ranks, "optimize " + file + " -o " + dir.string() + " " + options);
  EXPECT_EQ(r.code, 0) << r.err;
  if (r.code != 0) return r;
  expect_same_results(one, dir);
  EXPECT_NE(r.err.find("evaluating on " + layout), std::string::npos) << r.err;
  return r;
}

// The generations of the progress lines in `err`, in the order printed.
std::vector<int> progress_generations(const std::string& err) {
  std::vector<int> out;
  const std::regex line("(^|\n)generation (\\d+)[ /]");
  for (auto it = std::sregex_iterator(err.begin(), err.end(), line); it != std::sregex_iterator();
       ++it)
    out.push_back(std::stoi((*it)[2]));
  return out;
}

// The pid of the process of rank `rank` among `mpirun_pid`'s children (-1: none found).
pid_t rank_pid(pid_t mpirun_pid, int rank) {
  const std::string wanted = "OMPI_COMM_WORLD_RANK=" + std::to_string(rank);
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::istringstream stat(slurp(entry.path() / "stat"));
    std::string pid, comm, state;
    long parent = 0;
    stat >> pid >> comm >> state >> parent;
    if (parent != mpirun_pid) continue;
    std::string environ = slurp(entry.path() / "environ");
    for (std::size_t at = 0; at < environ.size();) {
      const std::size_t end = environ.find('\0', at);
      if (environ.compare(at, end - at, wanted) == 0) return static_cast<pid_t>(std::stol(name));
      if (end == std::string::npos) break;
      at = end + 1;
    }
  }
  return -1;
}

TEST(Cluster, ThreeRanksGiveTheResultsOfOneProcess) {
  const std::string file = small_run(8, 12);
  const fs::path one = scratch_directory() / "one", ranks = scratch_directory() / "ranks";
  ASSERT_EQ(flapir("optimize " + file + " -o " + one.string() + " --threads 1").code, 0);
  const CommandResult r =
      optimize_on_ranks(3, file, ranks, "--threads 2", one,
                        "3 MPI ranks on 1 host, 6 evaluation threads (per rank: 3 x 2)");
  EXPECT_GT(designs_by_workers(r.err), 0) << r.err;
  EXPECT_EQ(occurrences(r.out, "wrote "), 1) << r.out;  // rank 0 alone speaks
  // Rank 0's writer reports each generation's progress once the next batch is out: every
  // generation once, in order, the last before the refinement starts.
  std::smatch last;
  ASSERT_TRUE(std::regex_search(r.err, last, std::regex("finished: .* after generation (\\d+)")))
      << r.err;
  std::vector<int> every(static_cast<std::size_t>(std::stoi(last[1]) + 1));
  std::iota(every.begin(), every.end(), 0);
  EXPECT_EQ(progress_generations(r.err), every) << r.err;
  EXPECT_LT(r.err.rfind("\ngeneration " + std::string(last[1]) + " "), r.err.find("refining"))
      << r.err;
}

// Rank 0 dispatching only (--rank0-threads 0): the workers evaluate every design, with the
// results of one process; a resume with rank 0 evaluating again continues them.
TEST(Cluster, ADispatchingRankZeroGivesTheResultsOfOneProcess) {
  const std::string file = small_run(8, 12);
  const fs::path one = scratch_directory() / "one", ranks = scratch_directory() / "ranks";
  ASSERT_EQ(flapir("optimize " + file + " -o " + one.string() + " --threads 1").code, 0);
  const CommandResult r = optimize_on_ranks(
      3, file, ranks, "--threads 2 --rank0-threads 0", one,
      "3 MPI ranks on 1 host, 4 evaluation threads (per rank: 0, 2, 2); rank 0 dispatches only");
  std::smatch designs;
  ASSERT_TRUE(std::regex_search(r.err, designs, std::regex("cluster: (\\d+) designs")));
  EXPECT_EQ(designs_by_workers(r.err), std::stoll(designs[1])) << r.err;
  const CommandResult more =
      flapir_on_ranks(2, "resume " + ranks.string() + " --generations 2 --rank0-threads 1");
  ASSERT_EQ(more.code, 0) << more.err;
  ASSERT_EQ(flapir("resume " + one.string() + " --generations 2").code, 0);
  expect_same_results(one, ranks);
}

// Node groups forced on one host (--node-leaders on): rank 1 leads ranks 2 and 3 and spreads
// the chunks rank 0 gives it over them (a one-thread leader only dispatches; with two threads
// it evaluates on one); the results are one process's, with rank 0
// evaluating and with rank 0 dispatching only, and a run stopped by SIGUSR1 mid-run under
// them resumes in one process to the uninterrupted result.
TEST(Cluster, NodeLeadersGiveTheResultsOfOneProcessAndStopCleanly) {
  const std::string file = small_run(8, 12);
  const fs::path one = scratch_directory() / "one", led = scratch_directory() / "led",
                 dispatched = scratch_directory() / "dispatched";
  ASSERT_EQ(flapir("optimize " + file + " -o " + one.string() + " --threads 1").code, 0);
  optimize_on_ranks(4, file, led, "--threads 1 --node-leaders on", one,
                    "4 MPI ranks on 1 host, 3 evaluation threads (per rank: 1, 0, 1, 1); node "
                    "leaders, each spreading its node's chunks: 1");
  const CommandResult d = optimize_on_ranks(
      4, file, dispatched, "--threads 2 --rank0-threads 0 --node-leaders on", one,
      "4 MPI ranks on 1 host, 5 evaluation threads (per rank: 0, 1, 2, 2); rank 0 dispatches "
      "only; node leaders, each spreading its node's chunks: 1");
  std::smatch designs;
  ASSERT_TRUE(std::regex_search(d.err, designs, std::regex("cluster: (\\d+) designs")));
  EXPECT_EQ(designs_by_workers(d.err), std::stoll(designs[1])) << d.err;  // all through the leader

  const std::string longer = default_run(40);
  const fs::path whole = scratch_directory() / "whole", run = scratch_directory() / "run";
  ASSERT_EQ(flapir("optimize " + longer + " -o " + whole.string()).code, 0);
  const int status = run_then_signal(
      mpirun(4, {"optimize", longer, "-o", run.string(), "--threads", "1", "--node-leaders", "on"}),
      run, 5, SIGUSR1);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGUSR1);
  const CommandResult rest = flapir("resume " + run.string());
  ASSERT_EQ(rest.code, 0) << rest.err;
  expect_same_results(whole, run);
}

// --node-leaders auto groups beyond 512 workers (this host cannot start that many ranks; the
// grouping itself is tested with --node-leaders on above); on and off regardless of the count.
TEST(Cluster, AutoGroupsByNodeBeyond512Workers) {
  using G = run::Cluster::Grouping;
  EXPECT_FALSE(run::groups_by_node(G::kAuto, 1));
  EXPECT_FALSE(run::groups_by_node(G::kAuto, 512));
  EXPECT_TRUE(run::groups_by_node(G::kAuto, 513));
  EXPECT_TRUE(run::groups_by_node(G::kByNode, 2));
  EXPECT_FALSE(run::groups_by_node(G::kNone, 4095));
}

// 66 ranks under the default grouping: rank 0 talks to every worker, with one process's results.
TEST(Cluster, SixtySixRanksGiveTheResultsOfOneProcess) {
  const std::string file = small_run(8, 12);
  const fs::path one = scratch_directory() / "one", many = scratch_directory() / "many";
  ASSERT_EQ(flapir("optimize " + file + " -o " + one.string() + " --threads 1").code, 0);
  optimize_on_ranks(66, file, many, "--threads 1", one,
                    "66 MPI ranks on 1 host, 66 evaluation threads (per rank: 66 x 1)\n");
}

TEST(Cluster, AParetoRunOnTwoRanksGivesTheResultsOfOneProcess) {
  const fs::path dir = scratch_directory();
  std::ofstream(dir / "design.yaml") << kSmallDesign;
  std::string text = run_text("design.yaml", 6, 16);
  text.replace(text.find("constraints:"), 0, "  - {output: mean.power_W, goal: minimize}\n");
  std::ofstream(dir / "front.yaml") << text;
  const std::string file = (dir / "front.yaml").string();
  ASSERT_EQ(flapir("optimize " + file + " -o " + (dir / "one").string() + " --threads 2").code, 0);
  const CommandResult r = flapir_on_ranks(2, "optimize " + file + " -o " + (dir / "ranks").string());
  ASSERT_EQ(r.code, 0) << r.err;
  expect_same_results(dir / "one", dir / "ranks");
}

// SIGUSR1, which mpirun forwards to every rank (SIGINT and SIGTERM it answers by ending the
// job), stops the run after the generation in flight with exit 128 + 10; the run resumes on
// two ranks (rank 0 dispatching only), is stopped again, and finishes in one process without
// MPI, with the results of an uninterrupted run.
TEST(Cluster, AStoppedRunResumesOnOtherRankCountsAndWithoutMpi) {
  const std::string file = default_run(40);
  const fs::path whole = scratch_directory() / "whole", run = scratch_directory() / "run";
  ASSERT_EQ(flapir("optimize " + file + " -o " + whole.string()).code, 0);

  int status = run_then_signal(mpirun(3, {"optimize", file, "-o", run.string()}), run, 5, SIGUSR1);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGUSR1);
  EXPECT_NE(slurp(run / "status.yaml").find("state: interrupted"), std::string::npos);
  const int first_stop = count_lines(run / "fitness.csv") - 1;

  status = run_then_signal(mpirun(2, {"resume", run.string(), "--rank0-threads", "0"}), run,
                           first_stop + 8, SIGUSR1);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGUSR1);
  EXPECT_GT(count_lines(run / "fitness.csv") - 1, first_stop);

  const CommandResult r = flapir("resume " + run.string());
  ASSERT_EQ(r.code, 0) << r.err;
  expect_same_results(whole, run);
  EXPECT_NE(slurp(run / "status.yaml").find("sessions: 3"), std::string::npos);
}

// mpirun answers SIGTERM by terminating every rank (SIGTERM, then SIGKILL a second later):
// whichever came first, the run resumes to the uninterrupted result.
TEST(Cluster, SigtermToMpirunEndsTheJobAndTheRunResumes) {
  const std::string file = default_run(40);
  const fs::path whole = scratch_directory() / "whole", run = scratch_directory() / "run";
  ASSERT_EQ(flapir("optimize " + file + " -o " + whole.string()).code, 0);
  const int status = run_then_signal(mpirun(3, {"optimize", file, "-o", run.string()}), run, 5, SIGTERM);
  EXPECT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  const CommandResult r = flapir_on_ranks(2, "resume " + run.string());
  ASSERT_EQ(r.code, 0) << r.err;
  expect_same_results(whole, run);
}

// A worker killed mid-run: Open MPI ends the job (it has no fault tolerance); the last
// checkpoint resumes, here in one process, to the uninterrupted result.
TEST(Cluster, ALostRankEndsTheJobAndTheRunResumes) {
  const std::string file = default_run(40);
  const fs::path whole = scratch_directory() / "whole", run = scratch_directory() / "run";
  ASSERT_EQ(flapir("optimize " + file + " -o " + whole.string()).code, 0);
  bool killed = false;
  const int status = run_then_signal(mpirun(3, {"optimize", file, "-o", run.string()}), run, 6, 0, std::chrono::microseconds(2000), [&](pid_t mpirun_pid) {
    const pid_t worker = rank_pid(mpirun_pid, 2);
    ASSERT_GT(worker, 0) << "no rank 2 among mpirun's children";
    killed = kill(worker, SIGKILL) == 0;
  });
  ASSERT_TRUE(killed);
  EXPECT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_LT(count_lines(run / "fitness.csv") - 1, 41);
  const CommandResult r = flapir("resume " + run.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("resuming at generation"), std::string::npos) << r.err;
  expect_same_results(whole, run);
}

// Every rank's exit code, through a shell that reports it.
TEST(Cluster, ABadRunFileGivesOneMessageAndExitTwoFromEveryRank) {
  const fs::path dir = scratch_directory();
  std::ofstream(dir / "bad.yaml") << "design: design.yaml\nvariables: [\n";
  const CommandResult r = flapir_on_ranks(
      3, "-c '\"$0\" optimize " + (dir / "bad.yaml").string() + " -o " + (dir / "run").string() +
             "; echo \"rank $OMPI_COMM_WORLD_RANK exit $?\"' " + FLAPIR_BINARY, "sh");
  EXPECT_EQ(occurrences(r.err, "bad.yaml:"), 1) << r.err;
  for (int rank = 0; rank < 3; ++rank)
    EXPECT_NE(r.out.find("rank " + std::to_string(rank) + " exit 2"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir / "run" / "checkpoint"));
}

TEST(Cluster, OtherCommandsRunOnRankZeroAlone) {
  const fs::path dir = scratch_directory();
  std::ofstream(dir / "design.yaml") << kSmallDesign;
  const CommandResult r = flapir_on_ranks(2, "simulate " + (dir / "design.yaml").string() + " -o " +
                                                 (dir / "sim").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(occurrences(r.out, "wrote "), 1) << r.out;
  EXPECT_TRUE(fs::exists(dir / "sim" / "summary.yaml"));
  const CommandResult help = flapir_on_ranks(2, "--help");
  EXPECT_EQ(help.code, 0);
  EXPECT_EQ(occurrences(help.out, "Usage:"), 1) << help.out;
}

}  // namespace
}  // namespace flapir::test
