// Run files: every malformed one is refused before any evaluation with the file, the line and
// the key; shipped run files load; write_run_config() round-trips.
#include "flapir/io/run_config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "flapir/io/input_error.hpp"
#include "test_support.hpp"

namespace flapir::io {
namespace {

namespace fs = std::filesystem;

const std::string kDesign = R"(flight: {speed: 10.0, density: 1.225}
frequency_hz: 5.0
simulation: {steps_per_cycle: 24, cycles: 2, elements: 6}
wings:
  - name: wing
    airfoil: thin_airfoil
    geometry: {span: 0.3, root_chord: 0.05}
    kinematics:
      flap: {amplitude_deg: 20}
      pitch: {mean_deg: 3}
    dynamic_stall: none
)";

// A good run file; tests replace one line of it.
const std::string kRun = R"(design: design.yaml
variables:
  - path: frequency_hz
    min: 2.0
    max: 8.0
  - {path: "wings[0].kinematics.flap.amplitude_deg", min: 5, max: 40}
objectives:
  - output: mean.thrust_N
    goal: maximize
constraints:
  - {output: mean.lift_N, min: 0.1}
optimizer:
  strategy: best/1
  population: 10
  generations: 5
  seed: 3
refinement:
  max_evaluations: 20
evaluation:
  threads: 1
)";

std::string write_run(const std::string& text) {
  std::ofstream(test::scratch_directory() / "design.yaml") << kDesign;
  std::ofstream(test::scratch_directory() / "run.yaml") << text;
  return (test::scratch_directory() / "run.yaml").string();
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

// Loading `text` throws an InputError at `line` naming `key`, with `words` in the message.
void expect_error(const std::string& text, int line, const std::string& key,
                  const std::string& words) {
  const std::string path = write_run(text);
  try {
    load_run_config(path);
    ADD_FAILURE() << "no error for key " << key;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(RunConfig, SetFixesDesignValuesForTheRun) {
  const std::string path = write_run(replace(kRun, "variables:", "set:\n  wings[0].geometry.span: 0.4\n  flight.speed: 12\nvariables:"));
  const RunConfig c = load_run_config(path);
  EXPECT_EQ(c.base.wings[0].geometry.span, 0.4);
  EXPECT_EQ(c.base.flight.speed, 12.0);
  ASSERT_EQ(c.fixed.size(), 2u);
  // Written back and read again: the same design.
  const std::string copy = (test::scratch_directory() / "copy.yaml").string();
  write_run_config(c, "design.yaml", copy);
  EXPECT_EQ(load_run_config(copy).base.wings[0].geometry.span, 0.4);
  expect_error(replace(kRun, "variables:", "set:\n  wings[0].geometry.spam: 0.4\nvariables:"), 3,
               "set.wings[0].geometry.spam", "span");
  expect_error(replace(kRun, "variables:", "set:\n  wings[0].geometry.span: -1\nvariables:"), 3,
               "set.wings[0].geometry.span", "design is invalid");
  expect_error(replace(kRun, "variables:", "set:\n  frequency_hz: 4\nvariables:"), 5, "variables[0].path",
               "fixed by set");
}

TEST(RunConfig, DuplicateKeysAndBoundsOutsideThePhysicalRangeAreRefused) {
  expect_error(replace(kRun, "  seed: 3", "  seed: 3\n  seed: 4"), 17, "optimizer.seed",
               "duplicate key (first given on line 16)");
  expect_error(kRun + "design: other.yaml\n", 21, "design", "duplicate key (first given on line 1)");
  expect_error(replace(kRun, "max: 40}", "max: 1e6}"), 6, "variables[1].max",
               "within [-180, 180] deg");
}

TEST(RunConfig, AHarmonicMultipleIsAnIntegerVariable) {
  const std::string multiple = "  - {path: \"wings[0].kinematics.flap.multiple\", min: 1, max: 3}\nobjectives:";
  const RunConfig c = load_run_config(write_run(replace(kRun, "objectives:", multiple)));
  EXPECT_TRUE(c.variables.back().integer);
  expect_error(replace(kRun, "objectives:",
                       "  - {path: \"wings[0].kinematics.flap.multiple\", min: 1, max: 3, integer: false}\nobjectives:"),
               7, "variables[2].integer", "whole numbers only");
}

TEST(RunConfig, LoadsAGoodFile) {
  const RunConfig c = load_run_config(write_run(kRun));
  ASSERT_EQ(c.variables.size(), 2u);
  EXPECT_EQ(c.variables[1].path, "wings[0].kinematics.flap.amplitude_deg");
  EXPECT_EQ(c.variables[0].lower, 2.0);
  EXPECT_TRUE(c.objectives[0].maximize);
  EXPECT_TRUE(c.constraints[0].is_lower_bound);
  EXPECT_EQ(c.optimizer.strategy, opt::Strategy::kBest1);
  EXPECT_EQ(c.optimizer.population, 10);
  EXPECT_EQ(c.optimizer.seed, 3u);
  EXPECT_TRUE(c.refine);
  EXPECT_EQ(c.refinement.max_evaluations, 20);
  EXPECT_EQ(c.threads, 1);
  EXPECT_EQ(c.base.frequency_hz, 5.0);
}

TEST(RunConfig, UnknownKeysSuggestTheNearest) {
  expect_error(replace(kRun, "optimizer:", "optimiser:"), 12, "optimiser", "did you mean 'optimizer'");
  expect_error(replace(kRun, "  population: 10", "  populaton: 10"), 14, "optimizer.populaton",
               "did you mean 'population'");
  expect_error(replace(kRun, "output: mean.thrust_N", "output: mean.thrust"), 8,
               "objectives[0].output", "did you mean 'mean.thrust_N'");
}

TEST(RunConfig, MissingAndWrongTypedKeys) {
  expect_error(replace(kRun, "    max: 8.0\n", ""), 3, "variables[0].max", "required");
  expect_error(replace(kRun, "design: design.yaml\n", ""), 1, "design", "required");
  expect_error(replace(kRun, "    min: 2.0", "    min: low"), 4, "variables[0].min", "expected a number");
  expect_error(replace(kRun, "  generations: 5", "  generations: 5.5"), 15, "optimizer.generations",
               "expected an integer");
  expect_error(replace(kRun, "    goal: maximize", "    goal: maximise"), 9, "objectives[0].goal",
               "did you mean 'maximize'");
  expect_error(replace(kRun, "strategy: best/1", "strategy: best1"), 13, "optimizer.strategy",
               "did you mean 'best/1'");
}

TEST(RunConfig, BadVariablesAreRefusedAtTheirLine) {
  expect_error(replace(kRun, "path: frequency_hz", "path: frequency"), 3, "variables[0].path",
               "frequency_hz");
  expect_error(replace(kRun, "    max: 8.0", "    max: 1.0"), 5, "variables[0].max", "min < max");
  // A bound that makes the design non-physical: zero frequency.
  expect_error(replace(kRun, "    min: 2.0", "    min: 0.0"), 4, "variables[0].min",
               "design is invalid");
  expect_error(replace(kRun, "wings[0].kinematics.flap.amplitude_deg", "frequency_hz"), 6,
               "variables[1].path", "already a variable");
}

TEST(RunConfig, BadConstraintsAndSettings) {
  expect_error(replace(kRun, "{output: mean.lift_N, min: 0.1}", "{output: mean.lift_N, min: 0.1, max: 2}"),
               11, "constraints[0].min", "exactly one of min");
  expect_error(replace(kRun, "  population: 10", "  population: 3"), 14, "optimizer.population",
               "population");
  expect_error(replace(kRun, "  population: 10", "  population: 2000000000"), 14, "optimizer.population",
               "at most 100000 (memory)");
  expect_error(replace(kRun, "  max_evaluations: 20", "  max_evaluations: 0"), 18,
               "refinement.max_evaluations", "positive");
  expect_error(replace(kRun, "  threads: 1", "  threads: -1"), 20, "evaluation.threads", "expected 0");
  expect_error(replace(kRun, "  seed: 3", "  seed: 3\n  hypervolume_reference: [1, 2]"), 17,
               "optimizer.hypervolume_reference", "expected 1 numbers");
  expect_error(replace(kRun, "  generations: 5", "  generations: 0"), 15, "optimizer.generations",
               "no stopping rule");
  // Several objectives are refined by COBYLA (the epsilon constraint), not BOBYQA.
  const std::string two = replace(kRun, "    goal: maximize\n", "    goal: maximize\n  - {output: mean.power_W, goal: minimize}\n");
  EXPECT_TRUE(load_run_config(write_run(two)).refine);
  expect_error(replace(two, "refinement:\n", "refinement:\n  algorithm: bobyqa\n"), 19, "refinement.algorithm",
               "bobyqa cannot hold the other objectives");
}

TEST(RunConfig, ErrorsInTheDesignNameTheDesignFile) {
  const std::string path = write_run(kRun);
  std::ofstream(test::scratch_directory() / "design.yaml") << replace(kDesign, "root_chord: 0.05", "root_chord: -0.05");
  try {
    load_run_config(path);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (test::scratch_directory() / "design.yaml").string()) << e.what();
    EXPECT_EQ(e.line(), 7) << e.what();
  }
  expect_error(replace(kRun, "design: design.yaml", "design: missing.yaml"), 1, "design", "not found");
}

// The optimiser: L-SHADE-NLPSR by default for one objective (L-SHADE by name), DEMO for
// several; the classic DE's own
// keys select the classic DE when no algorithm is named (files from before the choice), go with
// DEMO, and are refused beside jSO or L-SHADE; jSO and L-SHADE refuse several objectives, DEMO
// one.
TEST(RunConfig, ChoosesTheAlgorithm) {
  const std::string classic_keys = "  strategy: best/1\n";
  const std::string lshade = replace(kRun, classic_keys, "");
  EXPECT_EQ(load_run_config(write_run(lshade)).optimizer.algorithm, opt::Algorithm::kLshadeNlpsr);
  EXPECT_EQ(load_run_config(write_run(replace(lshade, "  population: 10",
                                              "  algorithm: lshade\n  population: 10")))
                .optimizer.algorithm,
            opt::Algorithm::kLshade);
  EXPECT_EQ(load_run_config(write_run(kRun)).optimizer.algorithm, opt::Algorithm::kClassic);
  EXPECT_EQ(load_run_config(write_run(replace(lshade, "  population: 10", "  algorithm: jso\n  population: 10")))
                .optimizer.algorithm,
            opt::Algorithm::kJso);
  expect_error(replace(kRun, classic_keys, classic_keys + "  algorithm: jso\n"), 13, "optimizer.strategy",
               "applies to algorithm: classic or demo only");
  expect_error(replace(lshade, "  population: 10", "  algorithm: jSO\n  population: 10"), 13,
               "optimizer.algorithm", "did you mean 'jso'");
  const std::string two = replace(lshade, "  - output: mean.thrust_N\n    goal: maximize",
                                  "  - output: mean.thrust_N\n    goal: maximize\n  - {output: mean.power_W, goal: minimize}");
  EXPECT_EQ(load_run_config(write_run(two)).optimizer.algorithm, opt::Algorithm::kDemo);
  EXPECT_EQ(load_run_config(write_run(replace(two, "  population: 10", "  F: 0.4\n  population: 10")))
                .optimizer.algorithm,
            opt::Algorithm::kClassic);
  const RunConfig demo = load_run_config(
      write_run(replace(two, "  population: 10", "  algorithm: demo\n  CR: 0.3\n  population: 10")));
  EXPECT_EQ(demo.optimizer.algorithm, opt::Algorithm::kDemo);
  EXPECT_EQ(demo.optimizer.cr, 0.3);
  expect_error(replace(two, "  population: 10", "  algorithm: jso\n  population: 10"), 14,
               "optimizer.algorithm", "single-objective");
  expect_error(replace(lshade, "  population: 10", "  algorithm: demo\n  population: 10"), 13,
               "optimizer.algorithm", "demo is for several objectives");
  expect_error(replace(lshade, "  generations: 5", "  generations: 5\n  max_evaluations: 9"), 15,
               "optimizer.max_evaluations", "at least the population (10)");
}

TEST(RunConfig, WrittenRunFileReadsBackTheSame) {
  const RunConfig a = load_run_config(write_run(kRun));
  write_run_config(a, "design.yaml", (test::scratch_directory() / "copy.yaml").string());
  const RunConfig b = load_run_config((test::scratch_directory() / "copy.yaml").string());
  ASSERT_EQ(a.variables.size(), b.variables.size());
  for (std::size_t i = 0; i < a.variables.size(); ++i) {
    EXPECT_EQ(a.variables[i].path, b.variables[i].path);
    EXPECT_EQ(a.variables[i].lower, b.variables[i].lower);
    EXPECT_EQ(a.variables[i].upper, b.variables[i].upper);
  }
  EXPECT_EQ(a.objectives[0].output, b.objectives[0].output);
  EXPECT_EQ(a.constraints[0].bound, b.constraints[0].bound);
  EXPECT_EQ(a.optimizer.algorithm, b.optimizer.algorithm);
  EXPECT_EQ(a.optimizer.strategy, b.optimizer.strategy);
  EXPECT_EQ(a.optimizer.f, b.optimizer.f);
  EXPECT_EQ(a.optimizer.seed, b.optimizer.seed);
  EXPECT_EQ(a.refinement.max_evaluations, b.refinement.max_evaluations);
  EXPECT_EQ(a.threads, b.threads);
}

TEST(RunConfig, ShippedRunFilesLoad) {
  const std::string configs = std::string(FLAPIR_SOURCE_DIR) + "/configs";
  std::vector<std::string> files = {configs + "/default.yaml"};
  for (const auto& entry : fs::directory_iterator(configs + "/runs")) files.push_back(entry.path().string());
  EXPECT_GE(files.size(), 3u);
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    EXPECT_NO_THROW(load_run_config(f));
  }
}

}  // namespace
}  // namespace flapir::io
