// Simulation results as CSV, YAML and a terminal table.
#include "flapir/io/results_writer.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "flapir/io/input_error.hpp"
#include "flapir/io/number_text.hpp"

namespace flapir::io {

namespace {

void emit_number(YAML::Emitter& e, double v) {
  if (std::isnan(v)) {
    e << ".nan";
  } else {
    e << v;
  }
}

std::string mib_text(double bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f MiB", bytes / 1048576.0);
  return buf;
}

}  // namespace

void check_history_size(const Design& design, const std::map<std::string, int>& lines,
                        const std::string& file, double max_memory_mib, double max_output_mib) {
  const HistorySize h = history_size(design);
  // history_csv: up to 24 characters per number and a separator (shortest round trip); the
  // text is built in memory before it is written.
  const double csv_bytes = static_cast<double>(h.rows) * static_cast<double>(h.columns) * 25.0;
  const double memory_bytes = h.memory_bytes + csv_bytes;
  const auto line = [&](const std::string& k) {
    const auto it = lines.find(k);
    if (it != lines.end()) return it->second;
    const auto sim = lines.find("simulation");
    return sim != lines.end() ? sim->second : 0;
  };
  const std::string shape = std::to_string(h.rows) + " rows (steps_per_cycle x cycles_averaged) of " +
                            std::to_string(h.columns) + " columns and " + std::to_string(h.spanwise) +
                            " spanwise values";
  if (memory_bytes > max_memory_mib * 1048576.0) {
    // The spanwise lift (elements per row) or the rows themselves fill the memory.
    const std::string key = h.spanwise > h.columns ? "simulation.elements" : "simulation.cycles_averaged";
    throw InputError(file, line(key), key,
                     "the history needs about " + mib_text(memory_bytes) + " of memory (" + shape +
                         "), above the limit of " + mib_text(max_memory_mib * 1048576.0) +
                         ": average fewer cycles, use fewer steps or elements, or raise the limit "
                         "with --max-memory MIB");
  }
  if (csv_bytes > max_output_mib * 1048576.0)
    throw InputError(file, line("simulation.cycles_averaged"), "simulation.cycles_averaged",
                     "history.csv would take up to " + mib_text(csv_bytes) + " (" + shape +
                         "), above the limit of " + mib_text(max_output_mib * 1048576.0) +
                         ": average fewer cycles or use fewer steps, or raise the limit with "
                         "--max-output MIB");
}

std::string history_csv(const History& h) {
  std::string out;
  for (std::size_t c = 0; c < h.columns.size(); ++c) out += (c ? "," : "") + h.columns[c];
  out += '\n';
  const std::size_t cols = h.columns.size();
  for (std::size_t r = 0; r < h.rows(); ++r) {
    for (std::size_t c = 0; c < cols; ++c) {
      if (c) out += ',';
      out += detail::number_text(h.values[r * cols + c]);
    }
    out += '\n';
  }
  return out;
}

std::string summary_yaml(const Summary& s, const std::vector<PolarUse>& polar_use,
                         const std::string& design_file) {
  YAML::Emitter e;
  e.SetDoublePrecision(10);
  e << YAML::Comment("FlapIR summary. Lift is perpendicular to the flight path (up), thrust along "
                     "it; power is the aerodynamic power required (W). Averages over the last "
                     "cycles_averaged cycles; downstroke = d(flap)/dt < 0 of the first wing.");
  e << YAML::BeginMap;
  e << YAML::Key << "design" << YAML::Value << design_file;
  // Named results, grouped by the prefix before the dot.
  std::string open_group;
  for (const SummaryOutput& o : summary_outputs(s)) {
    const auto dot = o.name.find('.');
    const std::string group = dot == std::string::npos ? "" : o.name.substr(0, dot);
    if (group != open_group) {
      if (!open_group.empty()) e << YAML::EndMap;
      if (!group.empty()) e << YAML::Key << group << YAML::Value << YAML::BeginMap;
      open_group = group;
    }
    e << YAML::Key << (dot == std::string::npos ? o.name : o.name.substr(dot + 1)) << YAML::Value;
    emit_number(e, o.value);
  }
  if (!open_group.empty()) e << YAML::EndMap;
  e << YAML::Key << "reference" << YAML::Value << YAML::BeginMap
    << YAML::Key << "speed_m_s" << YAML::Value << s.reference_speed
    << YAML::Key << "area_m2" << YAML::Value << s.reference_area
    << YAML::Key << "mean_chord_m" << YAML::Value << s.mean_chord << YAML::EndMap;
  e << YAML::Key << "solver" << YAML::Value << YAML::BeginMap
    << YAML::Key << "steps" << YAML::Value << s.steps
    << YAML::Key << "averaged_steps" << YAML::Value << s.averaged_steps
    << YAML::Key << "out_of_polar_fraction" << YAML::Value << s.out_of_range_fraction
    << YAML::Key << "lifting_line_mean_iterations" << YAML::Value << s.mean_lifting_line_iterations
    << YAML::Key << "lifting_line_failures" << YAML::Value << s.lifting_line_failures
    << YAML::Key << "finite" << YAML::Value << s.finite
    << YAML::Key << "run_time_s" << YAML::Value << s.run_time_s << YAML::EndMap;
  e << YAML::Key << "polar_use" << YAML::Value << YAML::BeginSeq;
  for (const PolarUse& u : polar_use) {
    e << YAML::BeginMap << YAML::Key << "wing" << YAML::Value << u.wing
      << YAML::Key << "polar" << YAML::Value << u.polar
      << YAML::Key << "out_of_polar_fraction" << YAML::Value << u.out_of_range_fraction
      << YAML::Key << "alpha_eff_min_deg" << YAML::Value << u.alpha_min_deg
      << YAML::Key << "alpha_eff_max_deg" << YAML::Value << u.alpha_max_deg
      << YAML::Key << "polar_alpha_min_deg" << YAML::Value << u.polar_min_deg
      << YAML::Key << "polar_alpha_max_deg" << YAML::Value << u.polar_max_deg;
    if (u.reynolds_set) {
      e << YAML::Key << "outside_reynolds_fraction" << YAML::Value << u.reynolds_outside_fraction
        << YAML::Key << "reynolds_min" << YAML::Value << u.reynolds_min
        << YAML::Key << "reynolds_max" << YAML::Value << u.reynolds_max
        << YAML::Key << "set_reynolds_min" << YAML::Value << u.set_reynolds_min
        << YAML::Key << "set_reynolds_max" << YAML::Value << u.set_reynolds_max;
    }
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

std::string summary_table(const Summary& s) {
  std::ostringstream os;
  char line[160];
  std::snprintf(line, sizeof line, "%-12s %12s %12s %12s %10s %10s %10s\n", "", "lift [N]",
                "thrust [N]", "power [W]", "CL", "CT", "CP");
  os << line;
  const std::pair<const char*, std::pair<const Loads*, const Coefficients*>> rows[] = {
      {"mean", {&s.mean, &s.mean_coefficients}},
      {"downstroke", {&s.downstroke, &s.downstroke_coefficients}},
      {"upstroke", {&s.upstroke, &s.upstroke_coefficients}}};
  for (const auto& [name, lc] : rows) {
    if (std::isnan(lc.first->lift)) {
      std::snprintf(line, sizeof line, "%-12s %12s %12s %12s %10s %10s %10s\n", name, "n/a", "n/a",
                    "n/a", "n/a", "n/a", "n/a");
    } else {
      // Coefficients to 4 decimals; a diverged design's (|c| >= 1e5) in exponent form, so that
      // the row keeps its width and its line end.
      char cl[24], ct[24], cp[24];
      const auto coefficient = [](char(&out)[24], double value) {
        if (std::abs(value) < 1e5) {
          std::snprintf(out, sizeof out, "%10.4f", value);
        } else {
          std::snprintf(out, sizeof out, "%10.3e", value);
        }
      };
      coefficient(cl, lc.second->cl);
      coefficient(ct, lc.second->ct);
      coefficient(cp, lc.second->cp);
      std::snprintf(line, sizeof line, "%-12s %12.5g %12.5g %12.5g %s %s %s\n", name,
                    lc.first->lift, lc.first->thrust, lc.first->power, cl, ct, cp);
    }
    os << line;
  }
  char efficiency[48];
  if (std::isnan(s.efficiency)) {
    std::snprintf(efficiency, sizeof efficiency, "n/a (needs T > 0, P > 0, V > 0)");
  } else {
    std::snprintf(efficiency, sizeof efficiency, "%.4f", s.efficiency);
  }
  std::snprintf(line, sizeof line,
                "peak lift %.5g N, peak thrust %.5g N, peak power %.5g W; propulsive "
                "efficiency %s\n",
                s.peak_lift, s.peak_thrust, s.peak_power, efficiency);
  os << line;
  std::snprintf(line, sizeof line, "%d steps in %.3g ms; %.3g%% of element-steps outside the polar\n",
                s.steps, s.run_time_s * 1e3, 100.0 * s.out_of_range_fraction);
  os << line;
  return os.str();
}

std::string polar_use_warnings(const std::vector<PolarUse>& polar_use) {
  // (Sized to fit: a set's name holds two file paths.)
  const auto print = [](std::string& out, const char* format, auto... values) {
    const int size = std::snprintf(nullptr, 0, format, values...);
    std::string line(static_cast<std::size_t>(size) + 1, '\0');
    std::snprintf(line.data(), line.size(), format, values...);
    line.pop_back();
    out += line;
  };
  std::string out;
  for (const PolarUse& u : polar_use) {
    if (u.out_of_range_fraction > 0.0)
      print(out,
            "warning: wing '%s': %.3g%% of element-steps outside the polar %s (effective angles "
            "%.4g .. %.4g deg reached, the polar covers %.4g .. %.4g deg; outside it the end rows "
            "hold)\n",
            u.wing.c_str(), 100.0 * u.out_of_range_fraction, u.polar.c_str(), u.alpha_min_deg,
            u.alpha_max_deg, u.polar_min_deg, u.polar_max_deg);
    if (u.reynolds_outside_fraction > 0.0)
      print(out,
            "warning: wing '%s': %.3g%% of element-steps outside the Reynolds range of %s "
            "(element Reynolds numbers %.4g .. %.4g reached, the set covers %.4g .. %.4g; outside "
            "it the first or last polar holds)\n",
            u.wing.c_str(), 100.0 * u.reynolds_outside_fraction, u.polar.c_str(), u.reynolds_min,
            u.reynolds_max, u.set_reynolds_min, u.set_reynolds_max);
  }
  return out;
}

}  // namespace flapir::io
