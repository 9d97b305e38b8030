// The flapir command line, run as a user runs it: exit codes, messages, files written.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "cli_support.hpp"
#include "flapir/io/results_writer.hpp"

namespace {

namespace fs = std::filesystem;

using flapir::test::CommandResult;
using flapir::test::flapir;
using flapir::test::slurp;

const std::string kDefault = std::string(FLAPIR_SOURCE_DIR) + "/configs/default_design.yaml";

TEST(Cli, SimulateWritesHistorySummaryAndDesign) {
  const fs::path dir = flapir::test::scratch_directory() / "run";
  fs::remove_all(dir);
  const CommandResult r = flapir("simulate " + kDefault + " -o " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("mean"), std::string::npos);
  const std::string history = slurp(dir / "history.csv");
  EXPECT_EQ(history.rfind("time_s,phase,", 0), 0u);
  // The phase comes from the step index: the first averaged row is at phase 0 exactly, the
  // middle one at 0.5 (t f would give 0.9999999999999998 and 0.5000000000000002).
  std::istringstream rows(history);
  std::string header, first;
  std::getline(rows, header);
  std::getline(rows, first);
  EXPECT_EQ(first.substr(first.find(',') + 1, 2), "0,") << first;
  EXPECT_NE(history.find(",0.5,"), std::string::npos);
  for (const char* col : {"lift_N", "thrust_N", "power_W", "CL", "CT", "wing.flap_deg"})
    EXPECT_NE(history.find(col), std::string::npos) << col;
  const std::string summary = slurp(dir / "summary.yaml");
  for (const char* key : {"mean:", "downstroke:", "upstroke:", "propulsive_efficiency:", "run_time_s:"})
    EXPECT_NE(summary.find(key), std::string::npos) << key;
  // The resolved design runs as it is and gives the same summary numbers.
  const CommandResult again = flapir("simulate " + (dir / "design.yaml").string() + " -o " + (dir / "again").string());
  ASSERT_EQ(again.code, 0) << again.err;
  const std::string s2 = slurp(dir / "again" / "summary.yaml");
  EXPECT_EQ(summary.substr(summary.find("mean:"), summary.find("solver:") - summary.find("mean:")),
            s2.substr(s2.find("mean:"), s2.find("solver:") - s2.find("mean:")));
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << "left behind " << e.path();
}

// The terminal's summary table keeps one row per line with every column, for ordinary loads
// and for a diverged design's (coefficients of 1e116, which in fixed notation would overflow
// the row and swallow its line end).
TEST(Cli, SummaryTableKeepsItsRowsForAnyMagnitude) {
  for (const double scale : {1.0, 1e116}) {
    flapir::Summary s;
    for (flapir::Loads* l : {&s.mean, &s.downstroke, &s.upstroke}) {
      l->lift = 2.5 * scale;
      l->thrust = -0.4 * scale;
      l->power = 10.0 * scale;
    }
    for (flapir::Coefficients* c :
         {&s.mean_coefficients, &s.downstroke_coefficients, &s.upstroke_coefficients}) {
      c->cl = 0.6 * scale;
      c->ct = -0.1 * scale;
      c->cp = 0.3 * scale;
    }
    std::istringstream table(flapir::io::summary_table(s));
    std::string line;
    std::getline(table, line);  // the header
    for (const char* row : {"mean", "downstroke", "upstroke"}) {
      ASSERT_TRUE(std::getline(table, line)) << scale;
      std::istringstream cells(line);
      std::string name;
      double values[6];
      cells >> name;
      EXPECT_EQ(name, row) << line;
      for (double& v : values) EXPECT_TRUE(cells >> v) << line;
      EXPECT_NEAR(values[3] / (0.6 * scale), 1.0, 1e-3) << line;
      EXPECT_NEAR(values[5] / (0.3 * scale), 1.0, 1e-3) << line;
    }
    ASSERT_TRUE(std::getline(table, line));
    EXPECT_EQ(line.rfind("peak lift", 0), 0u) << line;
  }
}

// A Reynolds-number set whose range the elements leave (NACA 8318 at 30k and 60k; the small
// design's elements fly at Re 55k-75k): one stderr warning with the Reynolds numbers reached and
// the set's range, the fraction and the range in summary.yaml.
TEST(Cli, LeavingTheReynoldsRangeIsWarnedWithTheReynoldsNumbersReached) {
  const fs::path dir = flapir::test::scratch_directory();
  std::string design = flapir::test::kSmallDesign;
  const std::string source = flapir::test::kSource;
  const std::string one = source + "/configs/airfoils/naca8306_inviscid.pol";
  design.replace(design.find(one), one.size(),
                 "[" + source + "/configs/airfoils/naca8318_re30k.pol, " + source +
                     "/configs/airfoils/naca8318_re60k.pol]");
  { std::ofstream(dir / "set.yaml") << design; }
  const CommandResult r = flapir("simulate " + (dir / "set.yaml").string() + " -o " + (dir / "run").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("outside the Reynolds range of"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the set covers 3e+04 .. 6e+04"), std::string::npos) << r.err;
  const YAML::Node use = YAML::LoadFile((dir / "run" / "summary.yaml").string())["polar_use"][0];
  const double fraction = use["outside_reynolds_fraction"].as<double>();
  EXPECT_GT(fraction, 0.0);
  EXPECT_LT(fraction, 1.0);
  EXPECT_GT(use["reynolds_max"].as<double>(), 6e4);
  EXPECT_EQ(use["set_reynolds_min"].as<double>(), 3e4);
  EXPECT_EQ(use["set_reynolds_max"].as<double>(), 6e4);
}

// Effective angles beyond the polar's range (the inviscid NACA 8306 covers -20 .. 20 deg;
// pitched 22 deg nose-up the wing reaches beyond): simulate still succeeds, and says so on
// stderr per wing, with the angles reached and the range; summary.yaml has the fraction and
// the angles, history.csv the wing's least and greatest effective angle at every step.
TEST(Cli, LeavingThePolarIsWarnedPerWingWithTheAnglesReached) {
  const fs::path dir = flapir::test::scratch_directory();
  std::string design = flapir::test::kSmallDesign;
  design.replace(design.find("pitch: {mean_deg: -3}"), 21, "pitch: {mean_deg: 22}");
  { std::ofstream(dir / "steep.yaml") << design; }
  const CommandResult r = flapir("simulate " + (dir / "steep.yaml").string() + " -o " + (dir / "run").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: wing 'wing': "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("outside the polar"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the polar covers -20 .. 20 deg"), std::string::npos) << r.err;
  const YAML::Node summary = YAML::LoadFile((dir / "run" / "summary.yaml").string());
  const YAML::Node use = summary["polar_use"][0];
  EXPECT_EQ(use["wing"].as<std::string>(), "wing");
  const double fraction = use["out_of_polar_fraction"].as<double>();
  EXPECT_GT(fraction, 0.0);
  EXPECT_EQ(fraction, summary["solver"]["out_of_polar_fraction"].as<double>());  // one wing
  EXPECT_GT(use["alpha_eff_max_deg"].as<double>(), 20.0);
  EXPECT_EQ(use["polar_alpha_max_deg"].as<double>(), 20.0);
  // The history's greatest effective angle over the steps is the summary's.
  std::istringstream rows(slurp(dir / "run" / "history.csv"));
  std::string line;
  std::getline(rows, line);
  std::size_t column = 0;
  for (std::size_t at = 0; line.substr(at, line.find(',', at) - at) != "wing.alpha_eff_max_deg"; ++column) {
    at = line.find(',', at);
    ASSERT_NE(at, std::string::npos) << "no wing.alpha_eff_max_deg column";
    ++at;
  }
  double greatest = -1e9;
  while (std::getline(rows, line)) {
    std::istringstream cells(line);
    std::string cell;
    for (std::size_t c = 0; c <= column; ++c) std::getline(cells, cell, ',');
    greatest = std::max(greatest, std::stod(cell));
  }
  EXPECT_NEAR(greatest, use["alpha_eff_max_deg"].as<double>(), 1e-7);  // (10 digits in the YAML)
  // Inside the polar: no warning.
  const CommandResult quiet = flapir("simulate " + kDefault + " -o " + (dir / "default").string());
  ASSERT_EQ(quiet.code, 0) << quiet.err;
  EXPECT_EQ(quiet.err.find("outside the polar"), std::string::npos) << quiet.err;
}

// The element loops run as AVX2 code when the processor has it; FLAPIR_NO_AVX2 selects the
// baseline (SSE2) build of the same loops. Both give the same history to the last bit
// (shortest round-trip numbers): forward flight with the lifting line, and hover.
TEST(Cli, Avx2AndBaselineLoopsGiveTheSameHistoryBitForBit) {
  if (!__builtin_cpu_supports("avx2")) GTEST_SKIP() << "no AVX2 here: only the baseline runs";
  for (const std::string& design :
       {kDefault, flapir::test::kSource + "/configs/cases/hover_sweeping.yaml"}) {
    const fs::path dir = flapir::test::scratch_directory();
    fs::remove_all(dir / "avx2");
    fs::remove_all(dir / "baseline");
    const CommandResult fast = flapir("simulate " + design + " -o " + (dir / "avx2").string());
    setenv("FLAPIR_NO_AVX2", "1", 1);  // inherited by the flapir process
    const CommandResult base = flapir("simulate " + design + " -o " + (dir / "baseline").string());
    unsetenv("FLAPIR_NO_AVX2");
    ASSERT_EQ(fast.code, 0) << fast.err;
    ASSERT_EQ(base.code, 0) << base.err;
    const std::string history = slurp(dir / "avx2" / "history.csv");
    EXPECT_GT(history.size(), 10000u);
    EXPECT_TRUE(history == slurp(dir / "baseline" / "history.csv")) << design;
  }
}

TEST(Cli, BadInputExitsWithCode2AndOneMessageNamingFileLineKey) {
  const fs::path cfg = flapir::test::scratch_directory() / "bad.yaml";
  fs::create_directories(flapir::test::scratch_directory());
  std::ofstream(cfg) << "flight:\n  speed: 10\n  density: 1.2\nfrequency_hz: 5\n"
                        "wings:\n  - airfoil: thin_airfoil\n    geometry: {span: 0.3, root_chord: -1}\n    dynamic_stall: none\n";
  const CommandResult r = flapir("simulate " + cfg.string() + " -o " + (flapir::test::scratch_directory() / "bad_out").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "flapir: " + cfg.string() +
                       ":7: wings[0].geometry.root_chord: must be within [1e-6, 100] m (got -1)\n");
  EXPECT_EQ(r.err.find("terminate"), std::string::npos);
}

TEST(Cli, UsageErrorsAndMissingFilesExitWithCode2) {
  EXPECT_EQ(flapir("").code, 2);
  EXPECT_EQ(flapir("simulate").code, 2);
  EXPECT_EQ(flapir("fly " + kDefault).code, 2);
  const CommandResult missing = flapir("simulate /nonexistent.yaml");
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("/nonexistent.yaml: design file not found"), std::string::npos) << missing.err;
}

TEST(Cli, FailedRunLeavesEarlierOutputIntact) {
  const fs::path dir = flapir::test::scratch_directory() / "keep";
  fs::remove_all(dir);
  ASSERT_EQ(flapir("simulate " + kDefault + " -o " + dir.string()).code, 0);
  const std::string before = slurp(dir / "summary.yaml");
  const fs::path cfg = flapir::test::scratch_directory() / "nan.yaml";
  std::ofstream(cfg) << "flight: {speed: .nan, density: 1.2}\nfrequency_hz: 5\n"
                        "wings:\n  - airfoil: thin_airfoil\n    dynamic_stall: none\n    geometry: {span: 0.3, root_chord: 0.1}\n";
  EXPECT_EQ(flapir("simulate " + cfg.string() + " -o " + dir.string()).code, 2);
  EXPECT_EQ(slurp(dir / "summary.yaml"), before);
}

TEST(Cli, AHistoryThatWouldExhaustMemoryOrDiskIsRefusedBeforeAllocating) {
  const fs::path cfg = flapir::test::scratch_directory() / "huge.yaml";
  const auto write = [&](const std::string& simulation) {
    std::ofstream(cfg) << "flight: {speed: 10, density: 1.2}\nfrequency_hz: 5\nsimulation:\n" << simulation
                       << "wings:\n  - airfoil: thin_airfoil\n    dynamic_stall: none\n    geometry: {span: 0.3, root_chord: 0.1}\n";
  };
  const fs::path out = flapir::test::scratch_directory() / "out";
  // 5 million rows: about 6 GiB of memory (values, spanwise lift, the CSV text).
  write("  steps_per_cycle: 1000000\n  cycles: 5\n  cycles_averaged: 5\n  elements: 20\n");
  CommandResult r = flapir("simulate " + cfg.string() + " -o " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(cfg.string() + ":6: simulation.cycles_averaged: the history needs about"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--max-memory"), std::string::npos) << r.err;
  // 2000 elements over 800,000 rows: the spanwise lift is what fills memory.
  write("  steps_per_cycle: 800000\n  cycles: 1\n  elements: 2000\n");
  r = flapir("simulate " + cfg.string() + " -o " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(":6: simulation.elements: the history needs about"), std::string::npos) << r.err;
  // Memory allowed, but history.csv above its limit.
  write("  steps_per_cycle: 1000000\n  cycles: 5\n  cycles_averaged: 5\n  elements: 20\n");
  r = flapir("simulate " + cfg.string() + " -o " + out.string() + " --max-memory 100000");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("simulation.cycles_averaged: history.csv would take up to"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "history.csv"));
}

TEST(Cli, ADirectoryGivenAsTheDesignIsBadInput) {
  const CommandResult r = flapir("simulate " + flapir::test::scratch_directory().string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("is a directory; expected the design file"), std::string::npos) << r.err;
  const CommandResult o = flapir("optimize " + flapir::test::scratch_directory().string());
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("is a directory; expected the run file"), std::string::npos) << o.err;
}

TEST(Cli, VersionNamesTheProjectVersionAndCommit) {
  const CommandResult r = flapir("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out.rfind("flapir 0.", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("(commit "), std::string::npos) << r.out;
}

TEST(Cli, UnwritableOutputDirectoryIsARunFailureNotACrash) {
  const CommandResult r = flapir("simulate " + kDefault + " -o /proc/flapir_cannot_write_here");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("flapir: cannot create output directory"), std::string::npos) << r.err;
}

}  // namespace
