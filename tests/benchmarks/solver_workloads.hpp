// The solver's benchmark workloads, shared by solver_benchmark (Google Benchmark timings) and
// solver_instructions (a fixed number of repetitions to run under callgrind, whose instruction
// counts do not vary from run to run as timings on a shared machine do): one time step of the
// default design's wing with 50 elements, with and without the finite-span correction, and one
// evaluation of the shipped default design; each with dynamic stall (the default design's
// setting) and on the same polar without it ("Static"), with the quasi-steady trailing wake and
// with the unsteady one ("UnsteadyWake"), and the evaluation on XFOIL's NACA 8306
// Reynolds-number set (Re 30k-200k) instead of the one 60k polar ("ReynoldsSet").
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "flapir/io/config_loader.hpp"
#include "flapir/physics/flapping_mav.hpp"
#include "../fixtures.hpp"

namespace flapir::bench {

// The shipped default design (configs/default_design.yaml) with or without its dynamic stall,
// on the given trailing wake.
inline Design default_design(bool dynamic_stall, TrailingWakeModel wake = TrailingWakeModel::kQuasiSteady) {
  Design d = io::load_design(std::string(FLAPIR_SOURCE_DIR) + "/configs/default_design.yaml").design;
  if (!dynamic_stall) d.wings[0].dynamic_stall = nullptr;
  d.simulation.trailing_wake = wake;
  return d;
}

// A workload: its benchmark name, whether one repetition is a time step (else an evaluation),
// and a factory of its repetition (called once; the repetition is then run many times).
struct Workload {
  std::string name;
  bool step = false;
  std::function<std::function<double()>()> make;
};

// One time step of the default design's wing with 50 blade elements (XFOIL NACA 8306 polar at
// Re 60,000), successive calls advancing it; returns the step's lifting-line iterations.
inline std::function<double()> wing_steps(bool finite_span, bool dynamic_stall, TrailingWakeModel wake) {
  Design d = default_design(dynamic_stall, wake);
  d.simulation.elements = 50;
  auto wing = std::make_shared<Wing>(d.wings[0], d.flight, d.frequency_hz, d.simulation);
  wing->start(finite_span, BodyState{});
  const double dt = 1.0 / (d.frequency_hz * d.simulation.steps_per_cycle);
  auto k = std::make_shared<long>(0);
  return [=] {
    ++*k;
    return static_cast<double>(wing->advance(static_cast<double>(*k) * dt, dt, finite_span, BodyState{}).lifting_line_iterations);
  };
}

// Building and simulating `d` (averages only, no history, no files): what one optimiser
// evaluation costs; returns the mean thrust.
inline std::function<double()> evaluations(const Design& d) {
  return [d] { return FlappingMAV(d).simulate().mean.thrust; };
}

inline std::vector<Workload> solver_workloads() {
  using W = TrailingWakeModel;
  std::vector<Workload> out;
  for (const bool stall : {true, false}) {
    const std::string suffix = stall ? "" : "Static";
    out.push_back({"BM_StepFiniteSpan50" + suffix, true, [=] { return wing_steps(true, stall, W::kQuasiSteady); }});
    out.push_back({"BM_StepNoFiniteSpan50" + suffix, true, [=] { return wing_steps(false, stall, W::kQuasiSteady); }});
    out.push_back({"BM_StepUnsteadyWake50" + suffix, true, [=] { return wing_steps(true, stall, W::kUnsteady); }});
    out.push_back({"BM_EvaluateDefaultDesign" + suffix, false, [=] { return evaluations(default_design(stall)); }});
    out.push_back({"BM_EvaluateDefaultDesignUnsteadyWake" + suffix, false,
                   [=] { return evaluations(default_design(stall, W::kUnsteady)); }});
    out.push_back({"BM_EvaluateDefaultDesignReynoldsSet" + suffix, false,
                   [=] { return evaluations(test::on_naca8306_reynolds_set(default_design(stall))); }});
  }
  return out;
}

}  // namespace flapir::bench
