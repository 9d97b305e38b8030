// Running the flapir executable from tests, as a user runs it.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "flapir/io/atomic_file.hpp"
#include "test_support.hpp"

namespace flapir::test {

struct CommandResult {
  int code;  // exit code; 128 + n when killed by signal n
  std::string out, err;
};

// The file's contents ("" when it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  return io::read_file(p.string()).value_or("");
}

// A value of status.yaml ("key: value", first match).
inline double status_value(const std::filesystem::path& run, const std::string& key) {
  std::istringstream in(slurp(run / "status.yaml"));
  for (std::string line; std::getline(in, line);) {
    const auto at = line.find(key + ": ");
    if (at != std::string::npos) return std::stod(line.substr(at + key.size() + 2));
  }
  ADD_FAILURE() << "no " << key << " in status.yaml";
  return 0.0;
}

// Runs `command` through the shell, capturing stdout and stderr in the test's scratch directory.
inline CommandResult run_shell(const std::string& command) {
  const std::filesystem::path dir = scratch_directory();
  const std::string cmd = command + " > " + (dir / "out").string() + " 2> " + (dir / "err").string();
  const int status = std::system(cmd.c_str());
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return {code, slurp(dir / "out"), slurp(dir / "err")};
}

inline CommandResult flapir(const std::string& args) { return run_shell(std::string(FLAPIR_BINARY) + " " + args); }

// Fixtures of optimisation runs.

inline const std::string kSource = FLAPIR_SOURCE_DIR;

// A cheap design (about 0.1 ms per evaluation).
inline const std::string kSmallDesign = R"(flight: {speed: 11.0, density: 1.225}
frequency_hz: 6.0
simulation: {steps_per_cycle: 24, cycles: 2, elements: 6}
wings:
  - name: wing
    airfoil: )" + kSource + R"(/configs/airfoils/naca8306_inviscid.pol
    dynamic_stall: none
    geometry: {span: 0.445, root_chord: 0.076}
    kinematics:
      flap: {amplitude_deg: 30}
      pitch: {mean_deg: -3}
      twist: {amplitude_deg: 20, phase_deg: 90}
)";

// A run file maximising thrust at 2 N of lift; `design` is a path. `algorithm` empty: the
// default (L-SHADE-NLPSR, whose `generations` set the budget); "classic" for tests that count
// generations.
inline std::string run_text(const std::string& design, int generations, int population,
                     const std::string& extra = "", const std::string& algorithm = "") {
  return "design: " + design + R"(
variables:
  - {path: frequency_hz, min: 3.0, max: 10.0}
  - {path: "wings[0].kinematics.flap.amplitude_deg", min: 10, max: 45}
  - {path: "wings[0].kinematics.twist.amplitude_deg", min: 0, max: 40}
objectives:
  - {output: mean.thrust_N, goal: maximize}
constraints:
  - {output: mean.lift_N, min: 2.0}
optimizer:
  population: )" + std::to_string(population) + "\n  generations: " + std::to_string(generations) +
         (algorithm.empty() ? "" : "\n  algorithm: " + algorithm) +
         R"(
  seed: 11
refinement:
  max_evaluations: 30
)" + extra;
}

// Writes the small design and a run file into the scratch directory; returns the run file.
inline std::string small_run(int generations = 6, int population = 10, const std::string& extra = "",
                             const std::string& algorithm = "") {
  const std::filesystem::path dir = scratch_directory();
  std::ofstream(dir / "design.yaml") << kSmallDesign;
  std::ofstream(dir / "run_file.yaml") << run_text("design.yaml", generations, population, extra, algorithm);
  return (dir / "run_file.yaml").string();
}

// Lines of a CSV file with the named column removed (timings differ between runs).
inline std::string without_column(const std::filesystem::path& file, const std::string& column) {
  std::istringstream in(slurp(file));
  std::string line, out;
  long drop = -1;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream ls(line);
    while (std::getline(ls, cell, ',')) cells.push_back(cell);
    if (drop < 0) {
      for (std::size_t i = 0; i < cells.size(); ++i)
        if (cells[i] == column) drop = static_cast<long>(i);
      EXPECT_GE(drop, 0) << column << " not in " << file;
    }
    for (std::size_t i = 0; i < cells.size(); ++i)
      if (static_cast<long>(i) != drop) out += cells[i] + ",";
    out += "\n";
  }
  return out;
}

// The checkpoint's optimiser state: the population and archive lines.
inline std::string checkpoint_state(const std::filesystem::path& run) {
  std::istringstream in(slurp(run / "checkpoint"));
  std::string line, out;
  while (std::getline(in, line))
    if (line.rfind("ind ", 0) == 0 || line.rfind("generation ", 0) == 0 ||
        line.rfind("evaluations ", 0) == 0)
      out += line + "\n";
  return out;
}

// Whether two run directories hold the same results (everything but the timings).
inline void expect_same_results(const std::filesystem::path& a, const std::filesystem::path& b) {
  EXPECT_EQ(without_column(a / "evaluations.csv", "time_s"), without_column(b / "evaluations.csv", "time_s"));
  EXPECT_EQ(without_column(a / "fitness.csv", "wall_time_s"), without_column(b / "fitness.csv", "wall_time_s"));
  EXPECT_EQ(slurp(a / "pareto.csv"), slurp(b / "pareto.csv"));
  EXPECT_EQ(slurp(a / "best.yaml"), slurp(b / "best.yaml"));
  EXPECT_EQ(checkpoint_state(a), checkpoint_state(b));
}

// Number of lines of `file`.
inline int count_lines(const std::filesystem::path& file) {
  std::ifstream in(file);
  int n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

// Starts `command` (argv[0] the executable) in the background, waits until RUN_DIR's
// fitness.csv has `generations` rows (or 60 s pass) and `delay` more, calls `while_running`
// (if any, with the command's pid), sends the command `signal`, and returns its wait status.
inline int run_then_signal(std::vector<std::string> command, const std::filesystem::path& run_dir,
                           int generations, int signal,
                           std::chrono::microseconds delay = std::chrono::microseconds(0),
                           const std::function<void(pid_t)>& while_running = {}) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (std::string& a : command) argv.push_back(a.data());
    argv.push_back(nullptr);
    freopen("/dev/null", "w", stdout);
    freopen("/dev/null", "w", stderr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (count_lines(run_dir / "fitness.csv") < 1 + generations && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  std::this_thread::sleep_for(delay);
  if (while_running) while_running(pid);
  EXPECT_EQ(kill(pid, signal), 0);
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

// run_then_signal() of `flapir optimize RUN_FILE -o RUN_DIR`.
inline int optimize_then_signal(const std::string& run_file, const std::filesystem::path& run_dir,
                                int generations, int signal,
                                std::chrono::microseconds delay = std::chrono::microseconds(0),
                                const std::function<void()>& while_running = {}) {
  return run_then_signal({FLAPIR_BINARY, "optimize", run_file, "-o", run_dir.string()}, run_dir, generations,
                         signal, delay, [&](pid_t) { if (while_running) while_running(); });
}

// A run file of the default design (about 0.6 ms per evaluation, 7 ms per generation of 12
// here), so that signals land inside work; `refinement` replaces "max_evaluations: 30".
inline std::string default_run(int generations, const std::string& refinement = "max_evaluations: 30",
                               const std::string& algorithm = "") {
  const std::filesystem::path file = scratch_directory() / "run_file.yaml";
  std::string text = run_text(kSource + "/configs/default_design.yaml", generations, 12, "", algorithm);
  text.replace(text.find("max_evaluations: 30"), 19, refinement);
  std::ofstream(file) << text;
  return file.string();
}

}  // namespace flapir::test
