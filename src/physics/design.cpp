// Validation of a Design: physical values and solver limits.
#include "flapir/physics/design.hpp"

#include <cmath>
#include <sstream>

namespace flapir {

namespace {

class Checker {
 public:
  // Records the first failure: "<path> must be <what> (got <value>)".
  void require(bool ok, const std::string& path, const std::string& what, double value) {
    if (ok || !error_.empty()) return;
    std::ostringstream os;
    os << path << " must be " << what << " (got " << value << ")";
    error_ = os.str();
  }
  void fail(const std::string& message) {
    if (error_.empty()) error_ = message;
  }
  const std::string& error() const { return error_; }

 private:
  std::string error_;
};

bool finite(double v) { return std::isfinite(v); }

void check_motion(Checker& c, const AngleMotion& m, const std::string& path) {
  c.require(finite(m.mean_deg), path + ".mean_deg", "finite", m.mean_deg);
  for (std::size_t i = 0; i < m.harmonics.size(); ++i) {
    const Harmonic& h = m.harmonics[i];
    const std::string p = path + ".harmonics[" + std::to_string(i) + "]";
    c.require(finite(h.amplitude_deg), p + ".amplitude_deg", "finite", h.amplitude_deg);
    c.require(finite(h.phase_deg), p + ".phase_deg", "finite", h.phase_deg);
    c.require(finite(h.multiple) && h.multiple > 0.0, p + ".multiple", "> 0", h.multiple);
  }
  for (std::size_t i = 0; i < m.table.size(); ++i) {
    const AngleSample& s = m.table[i];
    const std::string p = path + ".table[" + std::to_string(i) + "]";
    c.require(finite(s.phase) && s.phase >= 0.0 && s.phase < 1.0, p + ".phase", "in [0, 1)",
              s.phase);
    c.require(finite(s.angle_deg), p + ".angle_deg", "finite", s.angle_deg);
    if (i > 0) {
      c.require(s.phase > m.table[i - 1].phase, p + ".phase",
                "greater than the previous sample's phase", s.phase);
    }
  }
  if (!m.table.empty() && m.table.size() < 3) c.fail(path + ".table needs at least 3 samples");
}

}  // namespace

std::string validate(const Design& d) {
  Checker c;
  c.require(finite(d.flight.speed) && d.flight.speed >= 0.0, "flight.speed", ">= 0 m/s",
            d.flight.speed);
  c.require(finite(d.flight.density) && d.flight.density > 0.0, "flight.density",
            "> 0 kg/m^3", d.flight.density);
  c.require(finite(d.flight.axis_angle_deg) && std::abs(d.flight.axis_angle_deg) <= 90.0,
            "flight.axis_angle_deg", "within [-90, 90] deg", d.flight.axis_angle_deg);
  c.require(finite(d.flight.hover_reference_speed) && d.flight.hover_reference_speed >= 0.0,
            "flight.hover_reference_speed", ">= 0 m/s", d.flight.hover_reference_speed);
  c.require(finite(d.frequency_hz) && d.frequency_hz > 0.0, "frequency_hz", "> 0 Hz",
            d.frequency_hz);

  const SimulationSettings& s = d.simulation;
  c.require(s.steps_per_cycle >= 4, "simulation.steps_per_cycle", ">= 4", s.steps_per_cycle);
  c.require(s.cycles >= 1, "simulation.cycles", ">= 1", s.cycles);
  c.require(s.cycles_averaged >= 1 && s.cycles_averaged <= s.cycles,
            "simulation.cycles_averaged", "between 1 and simulation.cycles", s.cycles_averaged);
  c.require(s.elements >= 1 && s.elements <= kMaxElements, "simulation.elements",
            "between 1 and " + std::to_string(kMaxElements), s.elements);
  c.require(finite(s.lifting_line_tolerance) && s.lifting_line_tolerance > 0.0 &&
                s.lifting_line_tolerance < 1.0,
            "simulation.lifting_line_tolerance", "in (0, 1)", s.lifting_line_tolerance);
  c.require(s.lifting_line_max_iterations >= 1, "simulation.lifting_line_max_iterations", ">= 1",
            s.lifting_line_max_iterations);
  const double element_steps = static_cast<double>(s.steps_per_cycle) * s.cycles *
                               s.elements * static_cast<double>(d.wings.size());
  c.require(element_steps <= static_cast<double>(kMaxElementSteps), "simulation.steps_per_cycle",
            "small enough that steps_per_cycle * cycles * elements * wings is at most " +
                std::to_string(kMaxElementSteps),
            element_steps);
  const double rows = static_cast<double>(s.steps_per_cycle) * s.cycles_averaged;
  c.require(rows <= static_cast<double>(kMaxHistoryRows), "simulation.cycles_averaged",
            "small enough that steps_per_cycle * cycles_averaged is at most " +
                std::to_string(kMaxHistoryRows) + " history rows",
            rows);

  if (d.wings.empty()) c.fail("wings must list at least one wing");
  for (std::size_t i = 0; i < d.wings.size(); ++i) {
    const WingDesign& w = d.wings[i];
    const std::string p = "wings[" + std::to_string(i) + "]";
    const WingGeometry& g = w.geometry;
    c.require(finite(g.span) && g.span > 0.0, p + ".geometry.span", "> 0 m", g.span);
    if (g.planform == Planform::kTabulated) {
      if (g.chord_table.size() < 2) c.fail(p + ".geometry.chord_table needs at least 2 stations");
      for (std::size_t k = 0; k < g.chord_table.size(); ++k) {
        const ChordStation& st = g.chord_table[k];
        const std::string q = p + ".geometry.chord_table[" + std::to_string(k) + "]";
        c.require(finite(st.chord) && st.chord > 0.0, q + ".chord", "> 0 m", st.chord);
        c.require(finite(st.r_over_R) && st.r_over_R >= 0.0 && st.r_over_R <= 1.0,
                  q + ".r_over_R", "in [0, 1]", st.r_over_R);
        if (k > 0)
          c.require(st.r_over_R > g.chord_table[k - 1].r_over_R, q + ".r_over_R",
                    "increasing", st.r_over_R);
      }
    } else {
      c.require(finite(g.root_chord) && g.root_chord > 0.0, p + ".geometry.root_chord", "> 0 m",
                g.root_chord);
    }
    if (g.planform == Planform::kTapered)
      c.require(finite(g.taper_ratio) && g.taper_ratio > 0.0, p + ".geometry.taper_ratio",
                "> 0", g.taper_ratio);
    c.require(finite(g.pitch_axis) && g.pitch_axis >= 0.0 && g.pitch_axis <= 1.0,
              p + ".geometry.pitch_axis", "in [0, 1] (fraction of chord)", g.pitch_axis);
    c.require(finite(g.moment_axis) && g.moment_axis >= 0.0 && g.moment_axis <= 1.0,
              p + ".geometry.moment_axis", "in [0, 1] (fraction of chord)", g.moment_axis);
    c.require(finite(g.root_x) && finite(g.root_y) && finite(g.root_z), p + ".geometry.root",
              "finite", g.root_x + g.root_y + g.root_z);
    if (!w.airfoil) c.fail(p + ".airfoil is required");
    check_motion(c, w.kinematics.flap, p + ".kinematics.flap");
    check_motion(c, w.kinematics.sweep, p + ".kinematics.sweep");
    check_motion(c, w.kinematics.pitch, p + ".kinematics.pitch");
    check_motion(c, w.kinematics.twist, p + ".kinematics.twist");
  }
  return c.error();
}

}  // namespace flapir
