// flapir report on real runs: one, two and three objectives, no feasible design, a killed run,
// and no plotting tool. Every section and picture is there and the numbers equal the logs'.
// When Debian's chromium is installed, report.html is opened headless and screenshotted.
#include <gtest/gtest.h>
#include <signal.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include "cli_support.hpp"
#include "flapir/io/input_error.hpp"
#include "flapir/run/report.hpp"

namespace flapir::test {
namespace {

namespace fs = std::filesystem;

const char* kSections[] = {"## Run", "## NLopt refinement", "## Convergence", "## Pareto front",
                           "## Kinematics over one cycle", "## Loads over one cycle",
                           "## Spanwise lift", "## Files"};

// The report's way of showing a number: 4 significant digits and the unit.
std::string shown(double v, const std::string& unit = "") {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return unit.empty() ? std::string(buf) : std::string(buf) + " " + unit;
}

// First data row of a CSV file as column -> value.
std::map<std::string, double> first_row(const fs::path& file, std::size_t row = 0) {
  std::istringstream in(slurp(file));
  std::string header, line;
  std::getline(in, header);
  for (std::size_t r = 0; r <= row; ++r) std::getline(in, line);
  std::map<std::string, double> out;
  std::istringstream hs(header), ls(line);
  for (std::string h, v; std::getline(hs, h, ',') && std::getline(ls, v, ',');) out[h] = std::stod(v);
  return out;
}

// Runs `run_file` into DIR/run and reports it; returns the run directory.
fs::path run_and_report(const std::string& run_file, const std::string& report_args = "") {
  const fs::path run = scratch_directory() / "run";
  const CommandResult o = flapir("optimize " + run_file + " -o " + run.string());
  EXPECT_EQ(o.code, 0) << o.err;
  const CommandResult r = flapir("report " + run.string() + report_args);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  return run;
}

void expect_sections_and_pictures(const fs::path& run, std::vector<std::string> pictures) {
  const std::string md = slurp(run / "report" / "report.md");
  const std::string html = slurp(run / "report" / "report.html");
  for (const char* s : kSections) EXPECT_NE(md.find(s), std::string::npos) << s;
  for (const std::string& p : pictures) {
    EXPECT_TRUE(fs::exists(run / "report" / p)) << p;
    EXPECT_NE(md.find("](" + p + ")"), std::string::npos) << p;
  }
  std::size_t embedded = 0;
  for (auto at = html.find("data:image/png;base64,"); at != std::string::npos;
       at = html.find("data:image/png;base64,", at + 1))
    ++embedded;
  EXPECT_EQ(embedded, pictures.size());
  EXPECT_EQ(md.find("Picture not drawn"), std::string::npos);
  EXPECT_EQ(html.find("src=\"http"), std::string::npos) << "the page must open without network";
}

TEST(Report, OneObjectiveShowsTheRunTheBestDesignAndTheRefinement) {
  const fs::path run = run_and_report(small_run(6, 10));
  expect_sections_and_pictures(run, {"convergence.png", "kinematics.png", "loads.png", "spanwise.png"});
  const std::string md = slurp(run / "report" / "report.md");
  // The answer leads: the design, its objective, then the run's facts.
  EXPECT_LT(md.find("## Answer: the best design"), md.find("## Run"));
  EXPECT_NE(md.find("**The best design is feasible.** mean.thrust_N "), std::string::npos) << md;
  // The numbers are the logs' numbers, with units.
  const auto best = first_row(run / "pareto.csv");
  EXPECT_NE(md.find("| `mean.thrust_N` | maximize | " + shown(best.at("mean.thrust_N"), "N") + " |"),
            std::string::npos) << md;
  EXPECT_NE(md.find("| `frequency_hz` | 3 Hz | " + shown(best.at("frequency_hz"), "Hz") + " | 10 Hz |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `mean.lift_N` | >= 2 N | " + shown(best.at("constraint:mean.lift_N"), "N") + " | " +
                    shown(best.at("constraint:mean.lift_N") - 2.0, "N") + " |"),
            std::string::npos) << md;
  EXPECT_NE(md.find("| evaluations (DE) | 67 |"), std::string::npos);
  EXPECT_NE(md.find("L-SHADE-NLPSR (success-history adaptation"), std::string::npos) << md;
  EXPECT_NE(md.find("population 10 shrinking on NL-SHADE-RSP's curve to 4 over 70 evaluations"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| evaluations (refinement) | 30 |"), std::string::npos);
  EXPECT_NE(md.find("| wall time | " + shown(status_value(run, "wall_time_s"), "s") + " |"), std::string::npos);
  EXPECT_NE(md.find("| gain | " + shown(status_value(run, "gain"), "N") + " |"), std::string::npos) << md;
  EXPECT_NE(md.find("| seed | 11 |"), std::string::npos);
  EXPECT_NE(md.find("| state | finished |"), std::string::npos);
  EXPECT_NE(md.find("| sessions | 1 (never resumed) |"), std::string::npos);
  EXPECT_NE(md.find("run_file.yaml`"), std::string::npos) << "the launched run file is named";
  EXPECT_NE(md.find("One objective: the front is the single best design."), std::string::npos);
  // The pictures' data: histories of both designs and the spanwise lift.
  for (const char* f : {"best_history.csv", "base_history.csv", "spanwise.csv"})
    EXPECT_TRUE(fs::exists(run / "report" / "data" / f)) << f;
}

// The two- and three-objective runs: thrust up, power down (and peak power down).
std::string front_run(bool three) {
  const fs::path dir = scratch_directory();
  std::ofstream(dir / "design.yaml") << kSmallDesign;
  std::string text = run_text("design.yaml", 8, 16);
  text.replace(text.find("constraints:"), 0,
               std::string("  - {output: mean.power_W, goal: minimize}\n") +
                   (three ? "  - {output: extremes.power_max_W, goal: minimize}\n" : ""));
  text.replace(text.find("refinement:\n  max_evaluations: 30\n"), 35, "");
  std::ofstream(dir / "front.yaml") << text;
  return (dir / "front.yaml").string();
}

TEST(Report, TwoObjectivesShowTheFrontAndTheChosenPoint) {
  const fs::path run = run_and_report(front_run(false));
  expect_sections_and_pictures(run, {"convergence.png", "pareto.png", "kinematics.png", "loads.png", "spanwise.png"});
  const std::string md = slurp(run / "report" / "report.md");
  const int designs = count_lines(run / "pareto.csv") - 1;
  EXPECT_NE(md.find(" of pareto.csv, " + std::to_string(designs) + " designs, rows from 0)"), std::string::npos) << md;
  // The front as a table sorted by the first objective (thrust), one row per design.
  const std::string table = md.substr(md.find("| row | `mean.thrust_N` | `mean.power_W` |"));
  double previous = -1e300;
  int rows = 0;
  for (std::size_t at = table.find("\n| "); at != std::string::npos && rows < designs; at = table.find("\n| ", at + 1)) {
    const std::size_t cell = table.find("| ", at + 3) + 2;
    const double thrust = std::stod(table.substr(cell));
    if (table.compare(at, 5, "\n|---") == 0) continue;
    EXPECT_GE(thrust, previous);
    previous = thrust;
    ++rows;
  }
  EXPECT_EQ(rows, designs);
  EXPECT_NE(md.find("The compromise point"), std::string::npos);
  // The compromise point refined by the epsilon constraint, power held.
  EXPECT_NE(md.find("COBYLA (epsilon constraint: the first objective improved, the others held)"), std::string::npos) << md;
  EXPECT_NE(md.find("| `mean.power_W` held: before, after | "), std::string::npos) << md;
  EXPECT_NE(md.find("DEMO (Pareto-based DE, last front cut by hypervolume contribution)"), std::string::npos);
  // Another point of the front on request, into its own directory beside the first.
  const fs::path other = scratch_directory() / "point1";
  const CommandResult r = flapir("report " + run.string() + " --point 1 -o " + other.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto second = first_row(run / "pareto.csv", 1);
  EXPECT_NE(slurp(other / "report.md").find("| `mean.power_W` | minimize | " + shown(second.at("mean.power_W"), "W")),
            std::string::npos);
  EXPECT_TRUE(fs::exists(other / "loads.png"));
  EXPECT_EQ(slurp(run / "report" / "report.md"), md) << "the first report stays as it was";
  const CommandResult bad = flapir("report " + run.string() + " --point 9999");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--point"), std::string::npos) << bad.err;
}

TEST(Report, ThreeObjectivesShowEveryPair) {
  const fs::path run = run_and_report(front_run(true));
  expect_sections_and_pictures(run, {"convergence.png", "pareto.png", "kinematics.png", "loads.png", "spanwise.png"});
  EXPECT_NE(slurp(run / "report" / "data" / "plot.json").find("extremes.power_max_W"), std::string::npos);
}

TEST(Report, NoFeasibleDesignIsSaidPlainly) {
  const fs::path dir = scratch_directory();
  std::ofstream(dir / "design.yaml") << kSmallDesign;
  std::string text = run_text("design.yaml", 3, 8);
  text.replace(text.find("min: 2.0}"), 9, "min: 1000.0}");  // 1000 N of lift: impossible
  std::ofstream(dir / "impossible.yaml") << text;
  const fs::path run = run_and_report((dir / "impossible.yaml").string());
  const std::string md = slurp(run / "report" / "report.md");
  EXPECT_NE(md.find("**No feasible design was found.**"), std::string::npos) << md;
  const auto best = first_row(run / "pareto.csv");
  EXPECT_EQ(best.at("feasible"), 0.0);
  EXPECT_NE(md.find(" | " + shown(best.at("constraint:mean.lift_N") - 1000.0, "N") + " | violated |"), std::string::npos) << md;
}

TEST(Report, AnInfeasibleBaseDesignIsFlaggedAndBindingConstraintsNamed) {
  const fs::path dir = scratch_directory();
  std::ofstream(dir / "design.yaml") << kSmallDesign;
  std::string text = run_text("design.yaml", 10, 12);
  // The base design flaps 30 deg: 1.5 N of lift at most is out of its reach.
  text.replace(text.find("  - {output: mean.lift_N, min: 2.0}"), 35,
               "  - {output: mean.lift_N, min: 2.0}\n  - {output: extremes.power_max_W, max: 10.0}");
  std::ofstream(dir / "capped.yaml") << text;
  const fs::path run = run_and_report((dir / "capped.yaml").string());
  const std::string md = slurp(run / "report" / "report.md");
  const std::string json = slurp(run / "report" / "data" / "plot.json");
  EXPECT_NE(json.find("\"constraints\": [{\"output\": \"mean.lift_N\", \"bound\": 2, \"min\": true}"), std::string::npos) << json;
  EXPECT_NE(json.find("\"best_means\": {\"lift_N\": "), std::string::npos) << json;
  // What the answer says binds is what the logged numbers say: within 0.1 % of the bound.
  const auto best = first_row(run / "pareto.csv");
  ASSERT_EQ(best.at("feasible"), 1.0);
  const bool lift_binds = best.at("constraint:mean.lift_N") - 2.0 <= 2e-3;
  const bool power_binds = 10.0 - best.at("constraint:extremes.power_max_W") <= 1e-2;
  EXPECT_EQ(md.find("mean.lift_N >= 2 N") != std::string::npos && md.find("Binding constraints") != std::string::npos,
            lift_binds) << md;
  EXPECT_EQ(md.find("No constraint binds.") != std::string::npos, !lift_binds && !power_binds) << md;
  EXPECT_NE(md.find("**The base design is infeasible** (it violates extremes.power_max_W <= 10 W)"), std::string::npos) << md;
  EXPECT_NE(md.find("(infeasible) |"), std::string::npos) << md;
}

TEST(Report, AKilledRunIsReportedFromItsCheckpoint) {
  const fs::path dir = scratch_directory(), run = dir / "run";
  std::ofstream(dir / "run_file.yaml") << run_text(kSource + "/configs/default_design.yaml", 60, 12);
  const int status = optimize_then_signal((dir / "run_file.yaml").string(), run, 6, SIGKILL);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run finished before it was killed";
  const CommandResult r = flapir("report " + run.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string md = slurp(run / "report" / "report.md");
  EXPECT_NE(md.find("stopped without finishing (killed or crashed)"), std::string::npos) << md;
  EXPECT_NE(md.find("Not run yet: it follows the last generation."), std::string::npos);
  const std::string checkpoint = slurp(run / "checkpoint");
  const auto at = checkpoint.find("\ngeneration ") + 12;
  const std::string generation = checkpoint.substr(at, checkpoint.find('\n', at) - at);
  EXPECT_NE(md.find("| generations done | " + generation + " |"), std::string::npos) << md;
}

TEST(Report, WithoutThePlottingToolEveryPictureHasANote) {
  const fs::path run = scratch_directory() / "run";
  ASSERT_EQ(flapir("optimize " + small_run(2, 8) + " -o " + run.string()).code, 0);
  run::ReportOptions options;
  options.python = "/nonexistent/python3";
  const run::ReportResult r = run::write_report(run.string(), options);
  EXPECT_EQ(r.missing.size(), 4u);
  EXPECT_TRUE(r.pictures.empty());
  EXPECT_NE(r.plot_error.find("not installed"), std::string::npos) << r.plot_error;
  const std::string md = slurp(run / "report" / "report.md");
  std::size_t notes = 0;
  for (auto at = md.find("Picture not drawn"); at != std::string::npos; at = md.find("Picture not drawn", at + 1)) ++notes;
  EXPECT_EQ(notes, 4u);
  EXPECT_NE(slurp(run / "report" / "report.html").find("class=\"note\""), std::string::npos);
  EXPECT_THROW(run::write_report((scratch_directory() / "nowhere").string(), options), io::InputError);
}

// Debian's chromium opens report.html from disk, headless, and writes a screenshot
// (results in the scratch directory, report.png).
TEST(Report, OpensInAHeadlessBrowser) {
  const char* chromium = "/usr/bin/chromium";
  if (!fs::exists(chromium)) GTEST_SKIP() << "chromium is not installed";
  const fs::path run = run_and_report(small_run(6, 10));
  const fs::path shot = scratch_directory() / "report.png";
  const std::string cmd = std::string(chromium) +
                          " --headless --no-sandbox --disable-gpu --hide-scrollbars --window-size=1100,5200"
                          " --screenshot=" + shot.string() + " file://" + (run / "report" / "report.html").string() +
                          " > " + (scratch_directory() / "chromium.log").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(scratch_directory() / "chromium.log");
  ASSERT_TRUE(fs::exists(shot));
  EXPECT_GT(fs::file_size(shot), 100000u) << "a page with four pictures";
}

}  // namespace
}  // namespace flapir::test
