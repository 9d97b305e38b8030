// Faults around a run directory, as a user or the machine causes them: --overwrite of a live
// or a foreign directory, deleted, dangling or replaced checkpoints, a checkpoint with a valid
// checksum but impossible content, a stop during the NLopt refinement (one objective and
// several), a full disk.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "cli_support.hpp"
#include "flapir/run/checkpoint.hpp"

namespace flapir::test {
namespace {

namespace fs = std::filesystem;

std::string logs(const fs::path& run) {
  return without_column(run / "evaluations.csv", "time_s") +
         without_column(run / "fitness.csv", "wall_time_s");
}

TEST(RunFaults, OverwriteOfARunningRunIsRefusedAndItsLogsSurvive) {
  const std::string file = default_run(400);
  const fs::path run = scratch_directory() / "run";
  CommandResult overwrite{};
  std::string logs_before;
  const int status = optimize_then_signal(file, run, 5, SIGKILL, std::chrono::microseconds(0), [&] {
    overwrite = flapir("optimize " + file + " -o " + run.string() + " --overwrite");
    logs_before = slurp(run / "fitness.csv");
  });
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before it was killed";
  EXPECT_NE(overwrite.code, 0);
  EXPECT_NE(overwrite.err.find("in use by another flapir process"), std::string::npos) << overwrite.err;
  EXPECT_TRUE(fs::exists(run / "evaluations.csv"));
  // The killed run's logs are still its own, and it resumes.
  EXPECT_GE(count_lines(run / "fitness.csv"), 1 + 5);
  EXPECT_EQ(slurp(run / "fitness.csv").substr(0, logs_before.size() / 2), logs_before.substr(0, logs_before.size() / 2));
  const CommandResult r = flapir("resume " + run.string() + " --threads 2");
  EXPECT_EQ(r.code, 0) << r.err;
}

TEST(RunFaults, OverwriteNeverDeletesADirectoryThatIsNotARun) {
  const std::string file = small_run(2, 8);
  const fs::path mine = scratch_directory() / "mine";
  fs::create_directories(mine / "sub");
  std::ofstream(mine / "notes.txt") << "keep me\n";
  const CommandResult r = flapir("optimize " + file + " -o " + mine.string() + " --overwrite");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("not a FlapIR run directory"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(mine / "notes.txt"), "keep me\n");
  EXPECT_TRUE(fs::is_directory(mine / "sub"));
  EXPECT_FALSE(fs::exists(mine / ".lock"));

  // A run directory with a file of the user's in it: nothing is deleted either.
  const fs::path run = scratch_directory() / "run";
  ASSERT_EQ(flapir("optimize " + file + " -o " + run.string()).code, 0);
  std::ofstream(run / "my_analysis.ipynb") << "{}";
  const std::string before = slurp(run / "evaluations.csv");
  const CommandResult again = flapir("optimize " + file + " -o " + run.string() + " --overwrite");
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.err.find("my_analysis.ipynb"), std::string::npos) << again.err;
  EXPECT_EQ(slurp(run / "evaluations.csv"), before);
  fs::remove(run / "my_analysis.ipynb");
  EXPECT_EQ(flapir("optimize " + file + " -o " + run.string() + " --overwrite").code, 0);
}

// (Classic DE: the generation numbers are the run file's.)
TEST(RunFaults, AMissingOrDanglingCheckpointNeverRestartsARun) {
  const std::string file = small_run(5, 10, "", "classic");
  const fs::path run = scratch_directory() / "run";
  ASSERT_EQ(flapir("optimize " + file + " -o " + run.string()).code, 0);
  const std::string before = slurp(run / "evaluations.csv");

  // The link deleted: refused, pointing at the intact previous checkpoint.
  const fs::path target = fs::read_symlink(run / "checkpoint");
  fs::remove(run / "checkpoint");
  CommandResult r = flapir("resume " + run.string() + " --generations 2");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("checkpoint is missing"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("previous checkpoint (generation 5) is intact"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(run / "evaluations.csv"), before);

  // Dangling: the link back, its file gone.
  fs::create_symlink(target, run / "checkpoint");
  fs::rename(run / target, run / "moved");
  r = flapir("resume " + run.string() + " --generations 2");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--use-previous-checkpoint"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(run / "evaluations.csv"), before);

  // Both checkpoints gone, the logs full of generations: still refused.
  fs::remove(run / "checkpoint");
  const fs::path previous = fs::read_symlink(run / "checkpoint.prev");
  fs::remove(run / "checkpoint.prev");
  r = flapir("resume " + run.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("fitness.csv logs 6 generations"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(run / "evaluations.csv"), before);

  // The previous checkpoint back: the run continues from it.
  fs::create_symlink(previous, run / "checkpoint.prev");
  r = flapir("resume " + run.string() + " --use-previous-checkpoint");
  ASSERT_EQ(r.code, 0) << r.err;
  // (The previous checkpoint is generation 5's before the refinement, which runs again.)
  EXPECT_NE(r.err.find("resuming at generation 5"), std::string::npos) << r.err;
  EXPECT_EQ(count_lines(run / "fitness.csv"), 1 + 6);
}

TEST(RunFaults, ACheckpointReplacedByADirectoryOrAnotherRunsResumesFromThePreviousOne) {
  const fs::path dir = scratch_directory();
  const std::string file = small_run(5, 10);
  const fs::path run = dir / "run", other = dir / "other";
  ASSERT_EQ(flapir("optimize " + file + " -o " + run.string()).code, 0);
  ASSERT_EQ(flapir("optimize " + small_run(3, 12) + " -o " + other.string()).code, 0);
  const fs::path whole = dir / "whole";
  ASSERT_EQ(flapir("optimize " + small_run(5, 10) + " -o " + whole.string()).code, 0);

  // Another run's checkpoint copied over the link: refused by its config hash.
  fs::remove(run / "checkpoint");
  fs::copy_file(other / "checkpoint", run / "checkpoint");
  CommandResult r = flapir("resume " + run.string() + " --generations 1");
  EXPECT_EQ(r.code, 2);
  r = flapir("resume " + run.string() + " --use-previous-checkpoint");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(run / "checkpoint.damaged"));  // kept, not deleted
  EXPECT_EQ(slurp(run / "best.yaml"), slurp(whole / "best.yaml"));

  // A directory in its place.
  fs::remove(run / "checkpoint");
  fs::create_directory(run / "checkpoint");
  r = flapir("resume " + run.string() + " --generations 1");
  EXPECT_EQ(r.code, 2) << r.err;
  r = flapir("resume " + run.string() + " --use-previous-checkpoint --generations 1");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_directory(run / "checkpoint.damaged.1"));
  EXPECT_TRUE(fs::is_symlink(run / "checkpoint"));
}

// Rewrites the run's current checkpoint file with `edit` applied and a valid checksum.
void edit_checkpoint(const fs::path& run, const std::function<void(run::Checkpoint&)>& edit) {
  const fs::path file = run / fs::read_symlink(run / "checkpoint");
  run::Checkpoint c = run::read_checkpoint(file.string());
  edit(c);
  fs::remove(file);
  std::ofstream(file) << run::serialize_checkpoint(c);
}

TEST(RunFaults, ACheckpointWithAValidChecksumButImpossibleContentIsRefused) {
  const fs::path run = scratch_directory() / "run";
  ASSERT_EQ(flapir("optimize " + small_run(4, 10) + " -o " + run.string()).code, 0);
  const std::string pristine = slurp(run / "checkpoint");
  const struct {
    std::function<void(run::Checkpoint&)> edit;
    const char* says;
  } cases[] = {
      {[](run::Checkpoint& c) { c.state.population[3].x[1] = std::nan(""); }, "not finite"},
      {[](run::Checkpoint& c) { c.state.population[0].x[0] = 1e6; }, "frequency_hz = 1e+06 outside its bounds"},
      {[](run::Checkpoint& c) { c.state.generation = 90; }, "evaluations after generation 90"},
      {[](run::Checkpoint& c) { c.state.evaluations = -5; }, "must be >= 1"},
      {[](run::Checkpoint& c) { c.sessions = 0; }, "sessions"},
      {[](run::Checkpoint& c) { c.state.population.resize(2); }, "fewer than 4 members"},
      {[](run::Checkpoint& c) { c.state.population[1].x.pop_back(); }, "2 variables, not 3"},
      {[](run::Checkpoint& c) { c.wall_time_s = -1.0; }, "wall_time"},
      // L-SHADE's own state.
      {[](run::Checkpoint& c) { c.state.memory_slot = 7; }, "memory: slot 7 outside 0..5"},
      {[](run::Checkpoint& c) { c.state.memory_f[1] = 1.5; }, "F memory outside (0, 1]"},
      {[](run::Checkpoint& c) { c.state.memory_cr.pop_back(); }, "memory"},
      {[](run::Checkpoint& c) { c.state.archive.resize(40, c.state.population[0]); }, "archive: 40 members"},
      {[](run::Checkpoint& c) { c.state.population.push_back(c.state.population[0]); }, "population"},
  };
  for (const auto& c : cases) {
    edit_checkpoint(run, c.edit);
    const CommandResult r = flapir("resume " + run.string() + " --generations 1");
    EXPECT_EQ(r.code, 2) << c.says;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("use-previous-checkpoint"), std::string::npos) << r.err;
    std::ofstream(run / fs::read_symlink(run / "checkpoint")) << pristine;
  }
  EXPECT_EQ(flapir("resume " + run.string() + " --generations 1").code, 0);
}

// Runs 12 generations of classic DE (two objectives: DEMO, power minimised beside thrust) and up
// to 1500 refinement evaluations (most of the run) into `whole`, then the same run into
// `signalled`, sending it `signal` a fifth of the whole run's time after its last generation was
// logged: inside the refinement. Returns the wait status.
int signal_during_refinement(const fs::path& whole, const fs::path& signalled, int signal,
                             bool two_objectives = false) {
  std::string file = default_run(12, "max_evaluations: 1500\n  relative_tolerance: 0", two_objectives ? "demo" : "classic");
  if (two_objectives) {
    std::string text = slurp(file);
    text.replace(text.find("constraints:"), 0, "  - {output: mean.power_W, goal: minimize}\n");
    std::ofstream(file) << text;
  }
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(flapir("optimize " + file + " -o " + whole.string()).code, 0);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return optimize_then_signal(file, signalled, 13, signal,
                              std::chrono::microseconds(static_cast<long>(2e5 * seconds)));
}

TEST(RunFaults, ASignalDuringTheRefinementStopsItAndResumeGivesTheUninterruptedResult) {
  const fs::path whole = scratch_directory() / "whole", stopped = scratch_directory() / "stopped";
  const int status = signal_during_refinement(whole, stopped, SIGINT);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const std::string state = slurp(stopped / "status.yaml");
  EXPECT_NE(state.find("state: interrupted"), std::string::npos) << state;
  EXPECT_NE(state.find("interrupted: true"), std::string::npos) << state;
  EXPECT_NE(state.find("result: FORCED_STOP"), std::string::npos) << state;
  EXPECT_NE(slurp(stopped / "evaluations.csv").find(",refine,"), std::string::npos);
  const CommandResult r = flapir("resume " + stopped.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(logs(stopped), logs(whole));
  EXPECT_EQ(slurp(stopped / "best.yaml"), slurp(whole / "best.yaml"));
  EXPECT_EQ(slurp(stopped / "pareto.csv"), slurp(whole / "pareto.csv"));
}

// The same with two objectives: the epsilon-constraint refinement of the compromise point.
TEST(RunFaults, ASignalDuringAParetoRefinementStopsItAndResumeGivesTheUninterruptedResult) {
  const fs::path whole = scratch_directory() / "whole", stopped = scratch_directory() / "stopped";
  const int status = signal_during_refinement(whole, stopped, SIGINT, true);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const std::string state = slurp(stopped / "status.yaml");
  EXPECT_NE(state.find("state: interrupted"), std::string::npos) << state;
  EXPECT_NE(state.find("result: FORCED_STOP"), std::string::npos) << state;
  const CommandResult r = flapir("resume " + stopped.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(logs(stopped), logs(whole));
  EXPECT_EQ(slurp(stopped / "best.yaml"), slurp(whole / "best.yaml"));
  EXPECT_EQ(slurp(stopped / "pareto.csv"), slurp(whole / "pareto.csv"));
  EXPECT_NE(slurp(whole / "status.yaml").find("algorithm: COBYLA"), std::string::npos);
}

TEST(RunFaults, ASigkillDuringTheRefinementResumesToTheUninterruptedResult) {
  const fs::path whole = scratch_directory() / "whole", killed = scratch_directory() / "killed";
  const int status = signal_during_refinement(whole, killed, SIGKILL);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before it was killed";
  const run::Checkpoint at_kill = run::read_checkpoint((killed / "checkpoint").string());
  EXPECT_EQ(at_kill.state.generation, 12);
  EXPECT_FALSE(at_kill.refinement.has_value()) << "killed inside the refinement";
  ASSERT_EQ(flapir("resume " + killed.string()).code, 0);
  EXPECT_EQ(logs(killed), logs(whole));
  EXPECT_EQ(slurp(killed / "best.yaml"), slurp(whole / "best.yaml"));
}

// status.yaml is rewritten at every durable point (once a second): after a SIGKILL it is at
// most that second of generations behind the checkpoint, never ahead.
TEST(RunFaults, AfterASigkillStatusLagsTheCheckpointByAtMostTheDurabilityInterval) {
  const std::string file = default_run(2000);
  const fs::path run = scratch_directory() / "run";
  const int status = optimize_then_signal(file, run, 20, SIGKILL, std::chrono::milliseconds(1700));
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before it was killed";
  const run::Checkpoint ck = run::read_checkpoint((run / "checkpoint").string());
  const std::string text = slurp(run / "status.yaml");
  const auto value = [&](const std::string& key) {
    const auto at = text.find("\n" + key + ": ");
    EXPECT_NE(at, std::string::npos) << key;
    return std::stod(text.substr(at + key.size() + 3));
  };
  EXPECT_LE(value("generation"), ck.state.generation);
  const double per_generation = ck.wall_time_s / (ck.state.generation + 1);
  EXPECT_LE(ck.wall_time_s - value("wall_time_s"), 1.0 + 2 * per_generation) << text;
  EXPECT_NE(text.find("state: running"), std::string::npos);
  // Read as the report reads it: killed, not running.
  const CommandResult r = flapir("report " + run.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(slurp(run / "report" / "report.md").find("stopped without finishing"), std::string::npos);
}

TEST(RunFaults, AFullDiskEndsTheRunAsFailedWithTheReasonAndItResumes) {
  const std::string file = small_run(60, 10);
  const fs::path full = scratch_directory() / "full", whole = scratch_directory() / "whole";
  ASSERT_EQ(flapir("optimize " + file + " -o " + whole.string()).code, 0);
  // Files above 48 KiB cannot grow (as on a full disk); SIGXFSZ ignored, so writes fail.
  const std::string cmd = "bash -c \"trap '' XFSZ; ulimit -f 48; exec " + std::string(FLAPIR_BINARY) +
                          " optimize " + file + " -o " + full.string() + "\" 2> " +
                          (scratch_directory() / "err").string();
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  const std::string err = slurp(scratch_directory() / "err");
  EXPECT_NE(err.find("File too large"), std::string::npos) << err;
  const std::string state = slurp(full / "status.yaml");
  EXPECT_NE(state.find("state: failed"), std::string::npos) << state;
  EXPECT_NE(state.find("evaluations.csv: File too large"), std::string::npos) << state;
  const CommandResult r = flapir("resume " + full.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(logs(full), logs(whole));
}

}  // namespace
}  // namespace flapir::test
