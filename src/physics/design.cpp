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

// Whether v lies in [lo, hi] (false for NaN).
bool within(double v, double lo, double hi) { return v >= lo && v <= hi; }

// The phase and multiple of harmonic `p` (an angle's or the heave's).
void check_harmonic_timing(Checker& c, double phase_deg, double multiple, const std::string& p) {
  c.require(within(phase_deg, -kMaxAngleDeg, kMaxAngleDeg), p + ".phase_deg",
            "within [-360, 360] deg", phase_deg);
  // A fractional multiple would make the motion differ from one cycle to the next, and the
  // averaged cycles would not be periodic.
  c.require(within(multiple, 1.0, kMaxHarmonicMultiple) && multiple == std::floor(multiple),
            p + ".multiple", "a whole number from 1 to 20", multiple);
}

void check_motion(Checker& c, const AngleMotion& m, const std::string& path) {
  c.require(within(m.mean_deg, -kMaxAngleDeg, kMaxAngleDeg), path + ".mean_deg",
            "within [-360, 360] deg", m.mean_deg);
  for (std::size_t i = 0; i < m.harmonics.size(); ++i) {
    const Harmonic& h = m.harmonics[i];
    const std::string p = path + ".harmonics[" + std::to_string(i) + "]";
    c.require(within(h.amplitude_deg, -kMaxAmplitudeDeg, kMaxAmplitudeDeg), p + ".amplitude_deg",
              "within [-180, 180] deg", h.amplitude_deg);
    check_harmonic_timing(c, h.phase_deg, h.multiple, p);
  }
  for (std::size_t i = 0; i < m.table.size(); ++i) {
    const AngleSample& s = m.table[i];
    const std::string p = path + ".table[" + std::to_string(i) + "]";
    c.require(finite(s.phase) && s.phase >= 0.0 && s.phase < 1.0, p + ".phase", "in [0, 1)",
              s.phase);
    c.require(within(s.angle_deg, -kMaxAngleDeg, kMaxAngleDeg), p + ".angle_deg",
              "within [-360, 360] deg", s.angle_deg);
    if (i > 0) {
      c.require(s.phase > m.table[i - 1].phase, p + ".phase",
                "greater than the previous sample's phase", s.phase);
    }
  }
  if (!m.table.empty() && m.table.size() < 3) c.fail(path + ".table needs at least 3 samples");
}

void check_body(Checker& c, const BodyMotion& b) {
  for (std::size_t i = 0; i < b.heave.size(); ++i) {
    const HeaveHarmonic& h = b.heave[i];
    const std::string p = "body_motion.heave.harmonics[" + std::to_string(i) + "]";
    c.require(within(h.amplitude_m, -kMaxLength, kMaxLength), p + ".amplitude_m",
              "within [-100, 100] m", h.amplitude_m);
    check_harmonic_timing(c, h.phase_deg, h.multiple, p);
  }
  check_motion(c, b.pitch, "body_motion.pitch");
  c.require(b.pitch.mean_deg == 0.0, "body_motion.pitch.mean_deg",
            "0 (the body's mean attitude is flight.axis_angle_deg)", b.pitch.mean_deg);
}

}  // namespace

std::string validate(const Design& d) {
  Checker c;
  c.require(within(d.flight.speed, 0.0, kMaxSpeed), "flight.speed",
            "within [0, 150] m/s (the model is incompressible)", d.flight.speed);
  c.require(within(d.flight.density, 1e-6, kMaxDensity), "flight.density",
            "within [1e-6, 2000] kg/m^3", d.flight.density);
  c.require(within(d.flight.axis_angle_deg, -90.0, 90.0), "flight.axis_angle_deg",
            "within [-90, 90] deg", d.flight.axis_angle_deg);
  c.require(within(d.flight.viscosity, 1e-7, 1.0), "flight.viscosity",
            "within [1e-7, 1] Pa s (air 1.8e-5, water 1e-3)", d.flight.viscosity);
  c.require(within(d.flight.hover_reference_speed, 0.0, kMaxSpeed),
            "flight.hover_reference_speed", "within [0, 150] m/s", d.flight.hover_reference_speed);
  c.require(within(d.frequency_hz, 1e-6, kMaxFrequencyHz) && d.frequency_hz > 0.0, "frequency_hz",
            "within (0, 1000] Hz", d.frequency_hz);

  check_body(c, d.body);

  const SimulationSettings& s = d.simulation;
  c.require(s.steps_per_cycle >= 4 && s.steps_per_cycle <= 1000000, "simulation.steps_per_cycle",
            "between 4 and 1000000", s.steps_per_cycle);
  c.require(s.cycles >= 1 && s.cycles <= 10000, "simulation.cycles", "between 1 and 10000", s.cycles);
  c.require(s.cycles_averaged >= 1 && s.cycles_averaged <= s.cycles,
            "simulation.cycles_averaged", "between 1 and simulation.cycles", s.cycles_averaged);
  c.require(s.elements >= 1 && s.elements <= kMaxElements, "simulation.elements",
            "between 1 and " + std::to_string(kMaxElements), s.elements);
  c.require(finite(s.lifting_line_tolerance) && s.lifting_line_tolerance > 0.0 &&
                s.lifting_line_tolerance < 1.0,
            "simulation.lifting_line_tolerance", "in (0, 1)", s.lifting_line_tolerance);
  c.require(s.lifting_line_max_iterations >= 1 && s.lifting_line_max_iterations <= 1000,
            "simulation.lifting_line_max_iterations", "between 1 and 1000",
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
    c.require(within(g.span, 1e-6, kMaxLength), p + ".geometry.span", "within [1e-6, 100] m", g.span);
    if (g.planform == Planform::kTabulated) {
      if (g.chord_table.size() < 2) c.fail(p + ".geometry.chord_table needs at least 2 stations");
      for (std::size_t k = 0; k < g.chord_table.size(); ++k) {
        const ChordStation& st = g.chord_table[k];
        const std::string q = p + ".geometry.chord_table[" + std::to_string(k) + "]";
        c.require(within(st.chord, 1e-6, kMaxLength), q + ".chord", "within [1e-6, 100] m", st.chord);
        c.require(finite(st.r_over_R) && st.r_over_R >= 0.0 && st.r_over_R <= 1.0,
                  q + ".r_over_R", "in [0, 1]", st.r_over_R);
        if (k > 0)
          c.require(st.r_over_R > g.chord_table[k - 1].r_over_R, q + ".r_over_R",
                    "increasing", st.r_over_R);
      }
    } else {
      c.require(within(g.root_chord, 1e-6, kMaxLength), p + ".geometry.root_chord",
                "within [1e-6, 100] m", g.root_chord);
    }
    if (g.planform == Planform::kTapered)
      c.require(within(g.taper_ratio, 1e-3, 10.0), p + ".geometry.taper_ratio",
                "within [0.001, 10]", g.taper_ratio);
    c.require(finite(g.pitch_axis) && g.pitch_axis >= 0.0 && g.pitch_axis <= 1.0,
              p + ".geometry.pitch_axis", "in [0, 1] (fraction of chord)", g.pitch_axis);
    c.require(finite(g.moment_axis) && g.moment_axis >= 0.0 && g.moment_axis <= 1.0,
              p + ".geometry.moment_axis", "in [0, 1] (fraction of chord)", g.moment_axis);
    c.require(within(g.root_x, -kMaxLength, kMaxLength), p + ".geometry.root_x",
              "within [-100, 100] m", g.root_x);
    c.require(within(g.root_y, -kMaxLength, kMaxLength), p + ".geometry.root_y",
              "within [-100, 100] m", g.root_y);
    c.require(within(g.root_z, -kMaxLength, kMaxLength), p + ".geometry.root_z",
              "within [-100, 100] m", g.root_z);
    if (!w.airfoil) c.fail(p + ".airfoil is required");
    if (w.reynolds_set && w.dynamic_stall &&
        !(w.dynamic_stall_set && &w.dynamic_stall_set->polars() == w.reynolds_set.get()))
      c.fail(p + ".dynamic_stall on a Reynolds-number set needs the model of every polar of the "
                 "set (dynamic_stall_set on the same set)");
    if (w.dynamic_stall_set && !(w.reynolds_set && w.dynamic_stall))
      c.fail(p + ".dynamic_stall_set is given without a Reynolds-number set and dynamic_stall");
    check_motion(c, w.kinematics.flap, p + ".kinematics.flap");
    check_motion(c, w.kinematics.sweep, p + ".kinematics.sweep");
    check_motion(c, w.kinematics.pitch, p + ".kinematics.pitch");
    check_motion(c, w.kinematics.twist, p + ".kinematics.twist");
  }
  return c.error();
}

}  // namespace flapir
