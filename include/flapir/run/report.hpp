// The best-design report of an optimisation run (`flapir report RUN_DIR`): RUN_DIR/report/
// with report.md, a self-contained report.html (pictures embedded), the pictures, and the data
// they are drawn from.
#pragma once

#include <string>
#include <vector>

namespace flapir::run {

struct ReportOptions {
  int point = -1;  // row of pareto.csv to report (0-based); -1: the chosen one (best.yaml)
  std::string output_dir;  // empty: RUN_DIR/report
  // The plotting tool: Debian's python3 with matplotlib running scripts/plot_report.py.
  std::string python = "/usr/bin/python3";
  std::string plot_script;  // empty: default_plot_script()
};

struct ReportResult {
  std::string directory;                    // where it was written
  std::vector<std::string> pictures;        // written
  std::vector<std::string> missing;         // not drawn (each has a note in the report)
  std::string plot_error;                   // why, when any is missing
  std::string plot_script;                  // the plotting script run
};

// The plotting script flapir report runs: in an installed tree, PREFIX/share/flapir/scripts/
// plot_report.py beside the running executable's PREFIX/bin; otherwise the source tree's
// scripts/plot_report.py (a build tree's executable, or a program other than flapir).
std::string default_plot_script();

// Writes the report of the run in `run_dir` (into options.output_dir, default RUN_DIR/report)
// as it stands (finished, interrupted, killed or
// still running: from its latest checkpoint and logs). The best design and the base design
// are simulated again for their cycle histories. Without the plotting tool the report is
// still written, with a note in place of each picture. Throws InputError when `run_dir` is
// not a run directory, has no checkpoint, or `point` is out of range.
ReportResult write_report(const std::string& run_dir, const ReportOptions& options);

}  // namespace flapir::run
