// The flapir command line, run as a user runs it: exit codes, messages, files written.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_support.hpp"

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
                        "wings:\n  - airfoil: thin_airfoil\n    geometry: {span: 0.3, root_chord: -1}\n";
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
                        "wings:\n  - airfoil: thin_airfoil\n    geometry: {span: 0.3, root_chord: 0.1}\n";
  EXPECT_EQ(flapir("simulate " + cfg.string() + " -o " + dir.string()).code, 2);
  EXPECT_EQ(slurp(dir / "summary.yaml"), before);
}

TEST(Cli, UnwritableOutputDirectoryIsARunFailureNotACrash) {
  const CommandResult r = flapir("simulate " + kDefault + " -o /proc/flapir_cannot_write_here");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("flapir: cannot create output directory"), std::string::npos) << r.err;
}

}  // namespace
