// Writing simulation results: time history (CSV), summary (YAML), and the printed table.
#pragma once

#include <map>
#include <string>

#include "flapir/physics/flapping_mav.hpp"

namespace flapir::io {

// Default limits of a simulation with a history (flapir simulate --max-memory / --max-output).
inline constexpr double kDefaultMaxMemoryMiB = 4096.0;
inline constexpr double kDefaultMaxOutputMiB = 1024.0;

// Refuses the history of `design` (read from `file`, `lines`: its keys' lines, may be empty)
// when the history (history_size()) and its CSV text need more than `max_memory_mib` of memory,
// or history.csv would be larger than `max_output_mib`: an InputError naming the key that drives the size
// (simulation.cycles_averaged, or simulation.elements when the spanwise lift dominates) at its
// line, with the estimate.
void check_history_size(const Design& design, const std::map<std::string, int>& lines,
                        const std::string& file, double max_memory_mib = kDefaultMaxMemoryMiB,
                        double max_output_mib = kDefaultMaxOutputMiB);

// CSV with one header row of column names (units in the names) and one row per step.
std::string history_csv(const History& history);

// YAML summary: averages, downstroke/upstroke averages (dimensional and coefficients),
// extremes, power, efficiency, reference values, solver statistics, run time, and per wing
// how its elements used the polar (`polar_use`, FlappingMAV::polar_use()).
std::string summary_yaml(const Summary& summary, const std::vector<PolarUse>& polar_use,
                         const std::string& design_file);

// A short human-readable table of the summary for the terminal.
std::string summary_table(const Summary& summary);

// One warning line per wing whose elements left its polar's angle range in the averaged
// cycles: the fraction of element-steps, the angles reached and the polar's range; and one per
// wing whose elements left its Reynolds-number set's range, likewise (empty when none did).
std::string polar_use_warnings(const std::vector<PolarUse>& polar_use);

}  // namespace flapir::io
