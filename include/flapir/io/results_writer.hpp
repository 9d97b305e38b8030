// Writing simulation results: time history (CSV), summary (YAML), and the printed table.
#pragma once

#include <string>

#include "flapir/physics/flapping_mav.hpp"

namespace flapir::io {

// CSV with one header row of column names (units in the names) and one row per step.
std::string history_csv(const History& history);

// YAML summary: averages, downstroke/upstroke averages (dimensional and coefficients),
// extremes, power, efficiency, reference values, solver statistics and run time.
std::string summary_yaml(const Summary& summary, const std::string& design_file);

// A short human-readable table of the summary for the terminal.
std::string summary_table(const Summary& summary);

}  // namespace flapir::io
