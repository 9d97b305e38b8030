// flapir optimize / resume, run as a user runs them: the run directory, refusals, thread-count
// determinism, a run killed with SIGKILL mid-generation or stopped with SIGINT and resumed,
// damaged checkpoints, changed and malformed run files.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "cli_support.hpp"
#include "flapir/run/checkpoint.hpp"

namespace flapir::test {
namespace {

namespace fs = std::filesystem;

TEST(Optimize, WritesARunDirectoryWhoseBestDesignSimulates) {
  const fs::path run = scratch_directory() / "run";
  const CommandResult r = flapir("optimize " + small_run() + " -o " + run.string());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"run.yaml", "base_design.yaml", "checkpoint", "checkpoint.prev", "fitness.csv",
                        "evaluations.csv", "pareto.csv", "best.yaml", "status.yaml"})
    EXPECT_TRUE(fs::exists(run / f)) << f;
  // L-SHADE-NLPSR on a budget of 7 x 10 evaluations, its population shrinking from 10 to 4 as
  // round(10 - 6 t^(1 - t)) at t = evaluations / 70: generations 0..10 of 10, 9, 8, 7, 6, 5,
  // 5, 5, 4, 4, 4 members (67 evaluations; the next generation would exceed the budget), and
  // the refinement's, each logged once.
  EXPECT_EQ(count_lines(run / "fitness.csv"), 1 + 11);
  const std::string evaluations = slurp(run / "evaluations.csv");
  EXPECT_EQ(count_lines(run / "evaluations.csv"), 1 + 67 + 30);
  EXPECT_NE(evaluations.find("\n10,refine,0,"), std::string::npos);  // after generation 10
  EXPECT_NE(r.err.find("generation 10  evaluations 67/70"), std::string::npos) << r.err;
  const std::string status = slurp(run / "status.yaml");
  EXPECT_NE(status.find("state: finished"), std::string::npos) << status;
  EXPECT_NE(status.find("refinement:"), std::string::npos) << status;

  // best.yaml runs as it is, and gives the thrust pareto.csv reports.
  const fs::path sim = scratch_directory() / "sim";
  const CommandResult s = flapir("simulate " + (run / "best.yaml").string() + " -o " + sim.string());
  ASSERT_EQ(s.code, 0) << s.err;
  std::istringstream pareto(slurp(run / "pareto.csv"));
  std::string header, row;
  std::getline(pareto, header);
  std::getline(pareto, row);
  EXPECT_EQ(header, "chosen,frequency_hz,wings[0].kinematics.flap.amplitude_deg,"
                    "wings[0].kinematics.twist.amplitude_deg,mean.thrust_N,constraint:mean.lift_N,feasible");
  std::vector<double> cells;
  std::istringstream rs(row);
  for (std::string c; std::getline(rs, c, ',');) cells.push_back(std::stod(c));
  const std::string summary = slurp(sim / "summary.yaml");
  const auto at = summary.find("thrust_N: ");
  ASSERT_NE(at, std::string::npos);
  const double thrust = std::stod(summary.substr(at + 10));
  EXPECT_NEAR(thrust, cells[4], 1e-9 * std::abs(cells[4]));  // summary.yaml has 10 digits
}

TEST(Optimize, AnExistingRunDirectoryIsRefusedUnlessOverwriting) {
  const std::string file = small_run(2, 8);
  const fs::path run = scratch_directory() / "run";
  ASSERT_EQ(flapir("optimize " + file + " -o " + run.string()).code, 0);
  const std::string before = slurp(run / "evaluations.csv");
  const CommandResult again = flapir("optimize " + file + " -o " + run.string());
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.err.find("flapir resume"), std::string::npos) << again.err;
  EXPECT_NE(again.err.find("--overwrite"), std::string::npos) << again.err;
  EXPECT_EQ(slurp(run / "evaluations.csv"), before);
  EXPECT_EQ(flapir("optimize " + file + " -o " + run.string() + " --overwrite").code, 0);
}

TEST(Optimize, ResultsAreIdenticalForOneAndTwoThreads) {
  const std::string file = small_run(8, 12);
  const fs::path one = scratch_directory() / "one", two = scratch_directory() / "two";
  ASSERT_EQ(flapir("optimize " + file + " -o " + one.string() + " --threads 1").code, 0);
  ASSERT_EQ(flapir("optimize " + file + " -o " + two.string() + " --threads 2").code, 0);
  expect_same_results(one, two);
}

// --rank0-threads sets the threads of rank 0, which a single process is; 0 (a dispatcher
// only) needs MPI workers, and is refused before anything is written.
TEST(Optimize, RankZeroThreadsAreTheThreadsOfOneProcessAndZeroNeedsWorkers) {
  const std::string file = small_run(8, 12);
  const fs::path one = scratch_directory() / "one", two = scratch_directory() / "two";
  ASSERT_EQ(flapir("optimize " + file + " -o " + one.string() + " --threads 1").code, 0);
  const CommandResult r =
      flapir("optimize " + file + " -o " + two.string() + " --threads 1 --rank0-threads 2");
  ASSERT_EQ(r.code, 0) << r.err;
  expect_same_results(one, two);
  const fs::path none = scratch_directory() / "none";
  const CommandResult refused =
      flapir("optimize " + file + " -o " + none.string() + " --rank0-threads 0");
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.err.find("--rank0-threads 0 (rank 0 dispatching only) needs MPI workers"),
            std::string::npos)
      << refused.err;
  EXPECT_FALSE(fs::exists(none));
  EXPECT_EQ(flapir("resume " + one.string() + " --rank0-threads 0").code, 2);
  EXPECT_EQ(flapir("optimize " + file + " -o " + none.string() + " --rank0-threads -1").code, 2);
}

TEST(Optimize, ARunKilledMidGenerationResumesToTheUninterruptedResult) {
  const std::string file = default_run(40);
  const fs::path whole = scratch_directory() / "whole", killed = scratch_directory() / "killed";
  ASSERT_EQ(flapir("optimize " + file + " -o " + whole.string()).code, 0);

  // 12 generations logged, then 3.5 ms into the next one.
  const int status = optimize_then_signal(file, killed, 12, SIGKILL, std::chrono::microseconds(3500));
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run finished before it was killed";
  const int logged = count_lines(killed / "fitness.csv") - 1;
  EXPECT_LT(logged, 41);

  const CommandResult r = flapir("resume " + killed.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("resuming at generation"), std::string::npos) << r.err;
  expect_same_results(whole, killed);
  EXPECT_NE(slurp(killed / "status.yaml").find("sessions: 2"), std::string::npos);
}

TEST(Optimize, SigintStopsAtAGenerationAndTheRunResumes) {
  const std::string file = default_run(40);
  const fs::path whole = scratch_directory() / "whole", stopped = scratch_directory() / "stopped";
  ASSERT_EQ(flapir("optimize " + file + " -o " + whole.string()).code, 0);
  const int status = optimize_then_signal(file, stopped, 8, SIGINT);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);  // 128 + SIGINT
  EXPECT_NE(slurp(stopped / "status.yaml").find("state: interrupted"), std::string::npos);
  ASSERT_EQ(flapir("resume " + stopped.string()).code, 0);
  expect_same_results(whole, stopped);
}

// A run started before L-SHADE-NLPSR became the default, from a run file that names no
// optimiser, resumes as the L-SHADE it was started with: its checkpoint (format 2) records no
// optimiser. Made here from a run that names lshade, stopped, its run file's line removed and
// its checkpoint written as format 2 for that run file; the resumed run gives the
// uninterrupted L-SHADE run's results.
TEST(Optimize, ACheckpointFromBeforeTheDefaultChangedResumesWithLshade) {
  const std::string file = default_run(40, "max_evaluations: 30", "lshade");
  const fs::path whole = scratch_directory() / "whole", old = scratch_directory() / "old";
  ASSERT_EQ(flapir("optimize " + file + " -o " + whole.string()).code, 0);
  const int status = optimize_then_signal(file, old, 8, SIGINT);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 130);

  std::string run_yaml = slurp(old / "run.yaml");
  const std::string named = "\n  algorithm: lshade";
  ASSERT_NE(run_yaml.find(named), std::string::npos) << run_yaml;
  run_yaml.erase(run_yaml.find(named), named.size());
  std::ofstream(old / "run.yaml", std::ios::binary) << run_yaml;
  std::string text = slurp(old / "checkpoint");
  text = text.substr(0, text.rfind("checksum "));
  text.replace(text.find("flapir-checkpoint 3"), 19, "flapir-checkpoint 2");
  text.erase(text.find("algorithm lshade\n"), 17);
  const std::string hash = run::hash_text(run_yaml + slurp(old / "base_design.yaml"));
  const std::size_t at = text.find("config ") + 7;
  text.replace(at, text.find('\n', at) - at, hash);
  std::ofstream(old / "checkpoint", std::ios::binary)
      << text + "checksum " + run::hash_text(text) + "\n";

  const CommandResult r = flapir("resume " + old.string());
  ASSERT_EQ(r.code, 0) << r.err;
  expect_same_results(whole, old);
  EXPECT_EQ(run::read_checkpoint((old / "checkpoint").string()).algorithm, "lshade");
}

TEST(Optimize, SigtermStopsTooWithItsOwnExitCode) {
  const std::string file = default_run(40);
  const fs::path stopped = scratch_directory() / "stopped";
  const int status = optimize_then_signal(file, stopped, 5, SIGTERM);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 143);  // 128 + SIGTERM
  EXPECT_NE(slurp(stopped / "status.yaml").find("state: interrupted"), std::string::npos);
  const CommandResult r = flapir("resume " + stopped.string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(slurp(stopped / "status.yaml").find("state: finished"), std::string::npos);
}

// (Classic DE: N more generations of a fixed population equal a run of that many more.)
TEST(Optimize, ResumeAddsGenerationsToAFinishedRun) {
  const fs::path dir = scratch_directory();
  const std::string short_file = small_run(4, 10, "", "classic");
  const fs::path extended = dir / "extended", longer = dir / "longer";
  ASSERT_EQ(flapir("optimize " + short_file + " -o " + extended.string()).code, 0);
  const CommandResult r = flapir("resume " + extended.string() + " --generations 3");
  ASSERT_EQ(r.code, 0) << r.err;
  std::ofstream(dir / "run_file.yaml") << run_text("design.yaml", 7, 10, "", "classic");
  ASSERT_EQ(flapir("optimize " + (dir / "run_file.yaml").string() + " -o " + longer.string()).code, 0);
  EXPECT_EQ(count_lines(extended / "fitness.csv"), 1 + 8);
  EXPECT_EQ(without_column(extended / "fitness.csv", "wall_time_s"),
            without_column(longer / "fitness.csv", "wall_time_s"));
  EXPECT_EQ(checkpoint_state(extended), checkpoint_state(longer));
  EXPECT_EQ(slurp(extended / "best.yaml"), slurp(longer / "best.yaml"));
  // Resuming a finished run without more generations changes nothing.
  const std::string before = slurp(extended / "evaluations.csv"), status = slurp(extended / "status.yaml");
  const CommandResult again = flapir("resume " + extended.string());
  ASSERT_EQ(again.code, 0);
  EXPECT_NE(again.err.find("nothing to do"), std::string::npos) << again.err;
  EXPECT_EQ(slurp(extended / "evaluations.csv"), before);
  EXPECT_EQ(slurp(extended / "status.yaml"), status);
}

// jSO and L-SHADE spend their budget: N more generations are N more of the final population's
// evaluations, and the population stays at its final size.
TEST(Optimize, ResumeExtendsAnLshadeRunByItsFinalPopulation) {
  const fs::path run = scratch_directory() / "run";
  ASSERT_EQ(flapir("optimize " + small_run(4, 10) + " -o " + run.string()).code, 0);
  const run::Checkpoint before = run::read_checkpoint((run / "checkpoint").string());
  ASSERT_EQ(before.state.population.size(), 4u);
  const CommandResult r = flapir("resume " + run.string() + " --generations 3");
  ASSERT_EQ(r.code, 0) << r.err;
  const run::Checkpoint after = run::read_checkpoint((run / "checkpoint").string());
  EXPECT_EQ(after.max_evaluations, 50 + 3 * 4);
  EXPECT_EQ(after.state.evaluations, before.state.evaluations + 3 * 4);
  EXPECT_EQ(after.state.generation, before.state.generation + 3);
  EXPECT_EQ(after.state.population.size(), 4u);
  EXPECT_EQ(after.state.stop_reason, "budget");
  EXPECT_TRUE(after.refinement.has_value());
}

// With the automatic population (18 x 3 variables = 54, its budget 54 x 5 from the
// generations), extending the budget leaves the initial population the run file's (the
// automatic size depends on the budget): the checkpoint still fits and the run continues.
TEST(Optimize, ResumeExtendsAnLshadeRunWithAnAutomaticPopulation) {
  const fs::path run = scratch_directory() / "run";
  ASSERT_EQ(flapir("optimize " + small_run(4, 0) + " -o " + run.string()).code, 0);
  for (int round = 0; round < 2; ++round) {
    const CommandResult r = flapir("resume " + run.string() + " --generations 2");
    ASSERT_EQ(r.code, 0) << r.err;
  }
  const run::Checkpoint after = run::read_checkpoint((run / "checkpoint").string());
  EXPECT_EQ(after.max_evaluations, 54 * 5 + 2 * 2 * 4);
  EXPECT_EQ(after.state.population.size(), 4u);
  const CommandResult report = flapir("report " + run.string());
  EXPECT_EQ(report.code, 0) << report.err;
}

// (Classic DE: the generation numbers are the run file's.)
TEST(Optimize, ADamagedCheckpointIsRefusedAndThePreviousOneResumes) {
  const fs::path run = scratch_directory() / "run";
  ASSERT_EQ(flapir("optimize " + small_run(5, 10, "", "classic") + " -o " + run.string()).code, 0);
  std::string text = slurp(run / "checkpoint");
  text[text.size() / 2] = text[text.size() / 2] == '1' ? '2' : '1';
  std::ofstream(run / "checkpoint", std::ios::binary) << text;
  const CommandResult bad = flapir("resume " + run.string() + " --generations 2");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("checksum mismatch"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("previous checkpoint (generation 5) is intact"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("--use-previous-checkpoint"), std::string::npos) << bad.err;
  // A truncated one too.
  std::ofstream(run / "checkpoint", std::ios::binary) << text.substr(0, text.size() / 3);
  EXPECT_EQ(flapir("resume " + run.string()).code, 2);
  const CommandResult good = flapir("resume " + run.string() + " --use-previous-checkpoint");
  ASSERT_EQ(good.code, 0) << good.err;
  EXPECT_NE(good.err.find("resuming at generation 5"), std::string::npos) << good.err;
  EXPECT_EQ(count_lines(run / "fitness.csv"), 1 + 6);
}

TEST(Optimize, AChangedRunFileIsRefusedOnResume) {
  const fs::path run = scratch_directory() / "run";
  ASSERT_EQ(flapir("optimize " + small_run(2, 8) + " -o " + run.string()).code, 0);
  std::ofstream(run / "run.yaml", std::ios::app) << "# edited\n";
  const CommandResult r = flapir("resume " + run.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("changed since the checkpoint"), std::string::npos) << r.err;
}

TEST(Optimize, AMalformedRunFileFailsBeforeAnything) {
  const std::string file = small_run(2, 8, "evaluation:\n  treads: 2\n");
  const fs::path run = scratch_directory() / "run";
  const CommandResult r = flapir("optimize " + file + " -o " + run.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(file + ":17: evaluation.treads: unknown key; did you mean 'threads'"),
            std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(run));
  EXPECT_EQ(flapir("resume " + (scratch_directory() / "nowhere").string()).code, 2);
}

TEST(Optimize, TwoObjectivesGiveAParetoFrontWithHypervolume) {
  const fs::path dir = scratch_directory();
  std::ofstream(dir / "design.yaml") << kSmallDesign;
  std::string text = run_text("design.yaml", 8, 16);
  text.replace(text.find("constraints:"), 0, "  - {output: mean.power_W, goal: minimize}\n");
  text.replace(text.find("refinement:\n  max_evaluations: 30\n"), 35, "");
  std::ofstream(dir / "front.yaml") << text;
  const CommandResult r = flapir("optimize " + (dir / "front.yaml").string() + " -o " + (dir / "run").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("hypervolume"), std::string::npos);
  // The progress line shows the best of every objective.
  EXPECT_NE(r.err.find("  best mean.thrust_N "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(",  mean.power_W "), std::string::npos) << r.err;
  EXPECT_GT(count_lines(dir / "run" / "pareto.csv"), 3);
  const std::string status = slurp(dir / "run" / "status.yaml");
  EXPECT_NE(status.find("hypervolume: "), std::string::npos) << status;
  EXPECT_NE(slurp(dir / "run" / "fitness.csv").find(",hypervolume,"), std::string::npos);
  // The compromise point is refined (epsilon constraint): its evaluations are logged as
  // "refine", and when it improved, the refined design is the chosen row of pareto.csv, no
  // worse in power than the compromise point and ahead in thrust.
  EXPECT_NE(status.find("refinement:"), std::string::npos) << status;
  EXPECT_NE(r.err.find("refining the compromise point with NLopt (mean.thrust_N, with mean.power_W held"),
            std::string::npos) << r.err;
  EXPECT_NE(slurp(dir / "run" / "evaluations.csv").find(",refine,"), std::string::npos);
  const double start = status_value(dir / "run", "start_objective");
  const double refined = status_value(dir / "run", "refined_objective");
  if (status.find("improved: true") != std::string::npos) {
    EXPECT_GT(refined, start);
    EXPECT_NE(r.err.find("(the refined design joins the front and is best.yaml)"), std::string::npos) << r.err;
  } else {
    EXPECT_EQ(refined, start);
  }
}

}  // namespace
}  // namespace flapir::test
