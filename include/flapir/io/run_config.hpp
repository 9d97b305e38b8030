// The optimisation run file (`flapir optimize RUN.yaml`; schema in configs/README.md): a base
// design, design variables, objectives, constraints and the optimiser's settings.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "flapir/opt/differential_evolution.hpp"
#include "flapir/opt/local_refinement.hpp"
#include "flapir/physics/design.hpp"
#include "flapir/study/flapping_problem.hpp"

namespace flapir::io {

struct RunConfig {
  std::string file;         // the run file read
  std::string design_file;  // the base design file (resolved path)
  Design base;              // the design file's design with `fixed` applied
  std::vector<std::pair<std::string, double>> fixed;  // `set:` design values, by path, in order
  std::vector<study::DesignVariable> variables;
  std::vector<study::Objective> objectives;
  std::vector<study::Constraint> constraints;
  opt::DeSettings optimizer;
  bool refine = true;  // NLopt refinement of the best design (several objectives: of the compromise point)
  opt::RefinementSettings refinement;
  int threads = 0;                          // 0: all hardware threads
  double max_out_of_polar_fraction = 0.05;  // of element-steps; more is a failed evaluation
  std::vector<double> hypervolume_reference;  // user-facing units, one per objective; empty: automatic
};

// Reads and checks the run file at `path` and the design it names, before any evaluation.
// Throws InputError naming the file, the line and the key for everything load_design()
// refuses and for: an unknown design-variable path (listing the valid fields), bounds not
// increasing or giving an invalid design, an unknown output name (nearest one suggested),
// a constraint without exactly one of min/max, invalid optimiser settings, and a `set:` value
// whose path does not exist or that makes the design invalid.
RunConfig load_run_config(const std::string& path);

// The design problem `config` describes (its base design, variables, objectives, constraints
// and out-of-polar limit): the one every evaluator of a run builds.
study::FlappingProblem make_problem(const RunConfig& config);

// The run-file name of an optimiser ("lshade_nlpsr", "lshade", "jso", "classic", "demo").
std::string algorithm_name(opt::Algorithm algorithm);
// The optimiser of a run-file name (algorithm_name's inverse); nullopt for an unknown name.
std::optional<opt::Algorithm> algorithm_of_name(const std::string& name);
// The run-file names of a DE strategy ("rand/1", "best/1", "current-to-best/1", "rand/2") and
// of a crossover ("binomial", "exponential").
std::string strategy_name(opt::Strategy strategy);
std::string crossover_name(opt::Crossover crossover);

// Writes `config` as a run file naming `design_file` (as written) for its base design;
// load_run_config() reads it back to the same settings. Atomic.
void write_run_config(const RunConfig& config, const std::string& design_file,
                      const std::string& path);

}  // namespace flapir::io
