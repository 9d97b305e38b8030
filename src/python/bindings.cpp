// flapir._core: the C++ side of the Python module flapir (src/python/flapir/__init__.py is the
// public face). Every call that runs the solver or the optimiser releases the GIL; bad input
// raises flapir.InputError (a ValueError) carrying the file, line, key and message.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "flapir/io/config_loader.hpp"
#include "flapir/io/input_error.hpp"
#include "flapir/io/number_text.hpp"
#include "flapir/io/results_writer.hpp"
#include "flapir/io/run_config.hpp"
#include "flapir/io/version.hpp"
#include "flapir/opt/batch_evaluator.hpp"
#include "flapir/opt/test_problems.hpp"
#include "flapir/physics/flapping_mav.hpp"
#include "flapir/run/cluster.hpp"
#include "flapir/run/optimization_run.hpp"
#include "flapir/run/report.hpp"
#include "flapir/study/flapping_problem.hpp"

namespace py = pybind11;
using namespace flapir;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// The source name of a design given as a Python dict (flapir.design).
constexpr const char* kDictSource = "<dict>";

// A design with the notes its loader made and the lines its keys came from.
struct PyDesign {
  io::LoadedDesign loaded;
  std::string source;  // the file or kDictSource
};

// The value at `path` of the design (flapir.Design.get).
double design_get(const PyDesign& d, const std::string& path) {
  const double v = study::design_value(d.loaded.design, path);
  if (std::isnan(v)) {
    std::string error;
    Design copy = d.loaded.design;
    study::set_design_value(copy, path, 0.0, &error);
    throw py::key_error(error.empty() ? "no design value at " + path : error);
  }
  return v;
}

// A copy of the design with `values` (path -> value) set and checked (flapir.Design.with_values).
// The values are set in the dict's order.
PyDesign design_with(const PyDesign& d, const py::dict& values) {
  PyDesign out = d;
  for (const auto& [key, value] : values) {
    std::string error;
    if (!study::set_design_value(out.loaded.design, key.cast<std::string>(), value.cast<double>(), &error))
      throw py::key_error(error);
  }
  const std::string error = validate(out.loaded.design);
  if (!error.empty()) throw py::value_error("invalid design: " + error);
  return out;
}

// PolarUse as a dict with its field names.
py::dict polar_use_dict(const PolarUse& u) {
  py::dict d;
  d["wing"] = u.wing;
  d["polar"] = u.polar;
  d["out_of_range_fraction"] = u.out_of_range_fraction;
  d["alpha_min_deg"] = u.alpha_min_deg;
  d["alpha_max_deg"] = u.alpha_max_deg;
  d["polar_min_deg"] = u.polar_min_deg;
  d["polar_max_deg"] = u.polar_max_deg;
  d["reynolds_set"] = u.reynolds_set;
  d["reynolds_outside_fraction"] = u.reynolds_outside_fraction;
  d["reynolds_min"] = u.reynolds_min;
  d["reynolds_max"] = u.reynolds_max;
  d["set_reynolds_min"] = u.set_reynolds_min;
  d["set_reynolds_max"] = u.set_reynolds_max;
  return d;
}

// flapir._core.simulate: the summary (named outputs, as the run file names them, and the
// solver's statistics), the history's columns and the spanwise lift. A too-large history of a
// design from a dict is refused naming no line (its JSON text's lines are not the user's).
py::dict simulate(const PyDesign& d, double max_memory_mib) {
  const bool from_dict = d.source == kDictSource;
  io::check_history_size(d.loaded.design, from_dict ? std::map<std::string, int>{} : d.loaded.lines,
                         d.source, max_memory_mib, std::numeric_limits<double>::infinity());
  History history;
  Summary summary;
  std::vector<PolarUse> polar_use;
  {
    py::gil_scoped_release release;
    FlappingMAV mav(d.loaded.design);
    summary = mav.simulate(&history);
    polar_use = mav.polar_use();
  }
  py::dict s;
  for (const SummaryOutput& o : summary_outputs(summary)) s[py::str(o.name)] = o.value;
  s["reference_speed_m_s"] = summary.reference_speed;
  s["reference_area_m2"] = summary.reference_area;
  s["mean_chord_m"] = summary.mean_chord;
  s["steps"] = summary.steps;
  s["averaged_steps"] = summary.averaged_steps;
  s["out_of_range_fraction"] = summary.out_of_range_fraction;
  s["mean_lifting_line_iterations"] = summary.mean_lifting_line_iterations;
  s["lifting_line_failures"] = summary.lifting_line_failures;
  s["finite"] = summary.finite;
  s["run_time_s"] = summary.run_time_s;

  const std::size_t rows = history.rows(), cols = history.columns.size();
  py::dict columns;
  for (std::size_t c = 0; c < cols; ++c) {
    Array a(static_cast<py::ssize_t>(rows));
    double* out = a.mutable_data();
    for (std::size_t r = 0; r < rows; ++r) out[r] = history.values[r * cols + c];
    columns[py::str(history.columns[c])] = a;
  }
  const std::size_t span = history.radii_m.size();
  Array lift({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(span)});
  std::copy(history.lift_per_span.begin(), history.lift_per_span.end(), lift.mutable_data());
  py::list uses;
  for (const PolarUse& u : polar_use) uses.append(polar_use_dict(u));

  py::dict out;
  out["summary"] = s;
  out["columns"] = columns;
  out["column_order"] = history.columns;
  out["radii_m"] = Array(static_cast<py::ssize_t>(span), history.radii_m.data());
  out["widths_m"] = Array(static_cast<py::ssize_t>(span), history.widths_m.data());
  out["lift_per_span_N_m"] = lift;
  out["polar_use"] = uses;
  out["warnings"] = io::polar_use_warnings(polar_use);
  return out;
}

// flapir._core.Problem: a run file's design problem, evaluated in batches on its own threads.
class PyProblem {
 public:
  PyProblem(const std::string& run_file, int threads)
      : config_(io::load_run_config(run_file)),
        problem_(std::make_unique<study::FlappingProblem>(io::make_problem(config_))) {
    evaluator_ = std::make_unique<opt::BatchEvaluator>(*problem_, run::evaluation_threads(threads, config_.threads));
  }

  // Evaluates the rows of `xs` (n x dimension): a dict of arrays.
  py::dict evaluate(const Array& xs) const {
    const std::size_t dim = problem_->dimension();
    if (xs.ndim() != 2 || static_cast<std::size_t>(xs.shape(1)) != dim)
      throw py::value_error("expected an array of shape (n, " + std::to_string(dim) + "), one design per row");
    const std::size_t n = static_cast<std::size_t>(xs.shape(0));
    std::vector<std::vector<double>> points(n, std::vector<double>(dim));
    const double* in = xs.data();
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < dim; ++j) points[i][j] = in[i * dim + j];
    std::vector<opt::Evaluation> results;
    std::vector<double> seconds;
    {
      py::gil_scoped_release release;
      results = evaluator_->evaluate(points, &seconds);
    }
    return pack(results, seconds);
  }

  const io::RunConfig& config() const { return config_; }
  const study::FlappingProblem& problem() const { return *problem_; }
  int threads() const { return evaluator_->threads(); }

 private:
  py::dict pack(const std::vector<opt::Evaluation>& results, const std::vector<double>& seconds) const {
    const auto n = static_cast<py::ssize_t>(results.size());
    const auto m = static_cast<py::ssize_t>(problem_->objectives());
    const auto c = static_cast<py::ssize_t>(problem_->constraints());
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    Array objectives({n, m}), minimised({n, m}), outputs({n, c}), g({n, c}), violation(n), time(n);
    py::array_t<bool> ok(n), feasible(n);
    py::list failure;
    for (py::ssize_t i = 0; i < n; ++i) {
      const opt::Evaluation& e = results[static_cast<std::size_t>(i)];
      for (py::ssize_t k = 0; k < m; ++k) {
        const auto kk = static_cast<std::size_t>(k);
        objectives.mutable_at(i, k) = problem_->objective_value(kk, e);
        minimised.mutable_at(i, k) = e.ok ? e.objectives[kk] : inf;
      }
      for (py::ssize_t k = 0; k < c; ++k) {
        const auto kk = static_cast<std::size_t>(k);
        outputs.mutable_at(i, k) = problem_->constraint_output(kk, e);
        g.mutable_at(i, k) = e.ok ? e.constraints[kk] : nan;
      }
      violation.mutable_at(i) = e.violation();
      time.mutable_at(i) = seconds[static_cast<std::size_t>(i)];
      ok.mutable_at(i) = e.ok;
      feasible.mutable_at(i) = e.feasible();
      failure.append(e.failure);
    }
    py::dict out;
    out["objectives"] = objectives;
    out["minimised"] = minimised;
    out["constraints"] = outputs;
    out["g"] = g;
    out["violation"] = violation;
    out["ok"] = ok;
    out["feasible"] = feasible;
    out["failure"] = failure;
    out["seconds"] = time;
    return out;
  }

  io::RunConfig config_;
  std::unique_ptr<study::FlappingProblem> problem_;
  std::unique_ptr<opt::BatchEvaluator> evaluator_;
};

// flapir._core.TestProblem: one of the optimiser library's single-objective analytic problems
// (opt::make_test_problem), for benchmarking other optimisers on exactly the same function.
class PyTestProblem {
 public:
  PyTestProblem(const std::string& name, std::size_t dimension)
      : problem_(opt::make_test_problem(name, dimension)) {
    if (!problem_ || problem_->objectives() != 1)
      throw py::value_error("unknown single-objective test problem '" + name + "' (choices: " +
                            join(opt::single_objective_test_problems()) + ")");
  }
  // The objective of each column of `xs` (dimension x S): SciPy's vectorized layout.
  Array columns(const Array& xs) const {
    const std::size_t dim = problem_->dimension();
    if (xs.ndim() != 2 || static_cast<std::size_t>(xs.shape(0)) != dim)
      throw py::value_error("expected an array of shape (" + std::to_string(dim) + ", S)");
    const auto n = static_cast<std::size_t>(xs.shape(1));
    Array out(static_cast<py::ssize_t>(n));
    std::vector<double> x(dim);
    const double* in = xs.data();
    double* values = out.mutable_data();
    py::gil_scoped_release release;
    for (std::size_t j = 0; j < n; ++j) {
      for (std::size_t i = 0; i < dim; ++i) x[i] = in[i * n + j];
      values[j] = problem_->evaluate(x).objectives[0];
    }
    return out;
  }
  const opt::Problem& problem() const { return *problem_; }

 private:
  static std::string join(const std::vector<std::string>& names) {
    std::string out;
    for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
    return out;
  }
  std::unique_ptr<opt::Problem> problem_;
};

// SIGINT during optimize/resume: the run stops after the generation in flight, checkpointed.
std::atomic<int> g_stop_signal{0};
extern "C" void on_interrupt(int signal_number) { g_stop_signal.store(signal_number); }

// Holds SIGINT for the run while it lasts (only from Python's main thread, which is the one
// Python's own handler serves), restoring Python's handler after.
class InterruptGuard {
 public:
  explicit InterruptGuard(bool main_thread) : active_(main_thread) {
    g_stop_signal.store(0);
    if (!active_) return;
    struct sigaction action {};
    action.sa_handler = on_interrupt;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &previous_);
  }
  ~InterruptGuard() {
    if (active_) sigaction(SIGINT, &previous_, nullptr);
  }
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

 private:
  bool active_;
  struct sigaction previous_ {};
};

py::dict progress_dict(const run::RunProgress& p) {
  py::dict d;
  d["generation"] = p.generation;
  d["max_generations"] = p.max_generations;
  d["evaluations"] = p.evaluations;
  d["max_evaluations"] = p.max_evaluations;
  py::dict best;
  for (std::size_t k = 0; k < p.objectives.size(); ++k) best[py::str(p.objectives[k])] = p.best[k];
  d["best"] = best;
  d["feasible_fraction"] = p.feasible_fraction;
  d["hypervolume"] = p.hypervolume;
  d["evaluations_per_second"] = p.evaluations_per_second;
  d["seconds_left"] = p.seconds_left;
  return d;
}

const char* outcome_name(run::RunOutcome o) {
  switch (o) {
    case run::RunOutcome::kFinished: return "finished";
    case run::RunOutcome::kInterrupted: return "interrupted";
    case run::RunOutcome::kAlreadyFinished: return "already_finished";
  }
  return "?";
}

// Runs `start` with the GIL released, SIGINT held, and the callbacks called with the GIL.
// A callback's exception stops the run (checkpointed) and is raised afterwards; a SIGINT
// raises KeyboardInterrupt once the run has stopped. Returns the outcome's name.
template <typename Start>
std::string run_with_callbacks(int threads, py::object progress, py::object message, bool main_thread,
                               Start start) {
  std::optional<py::error_already_set> callback_error;
  std::atomic<int>& stop = g_stop_signal;
  run::RunOptions options;
  options.threads = threads;
  options.stop_requested = &stop;
  options.on_generation = [&](const run::RunProgress& p) {
    if (progress.is_none() || callback_error) return;
    py::gil_scoped_acquire gil;
    try {
      progress(progress_dict(p));
    } catch (py::error_already_set& e) {
      callback_error.emplace(std::move(e));
      stop.store(-1);
    }
  };
  options.on_message = [&](const std::string& m) {
    if (message.is_none() || callback_error) return;
    py::gil_scoped_acquire gil;
    try {
      message(m);
    } catch (py::error_already_set& e) {
      callback_error.emplace(std::move(e));
      stop.store(-1);
    }
  };
  run::RunOutcome outcome;
  {
    InterruptGuard guard(main_thread);
    py::gil_scoped_release release;
    outcome = start(options);
  }
  if (callback_error) throw std::move(*callback_error);
  if (outcome == run::RunOutcome::kInterrupted && stop.load() == SIGINT) {
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  }
  return outcome_name(outcome);
}

bool on_main_thread() {
  return py::module_::import("threading").attr("current_thread")().is(
      py::module_::import("threading").attr("main_thread")());
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "FlapIR's C++ core; use the package flapir.";
  m.attr("version") = io::project_version();
  m.attr("commit") = io::source_commit();
  m.attr("version_text") = io::version_text();

  static py::exception<io::InputError> input_error(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const io::InputError& e) {
      py::object error = py::reinterpret_borrow<py::object>(input_error)(e.what());
      error.attr("file") = e.file();
      error.attr("line") = e.line();
      error.attr("key") = e.key();
      error.attr("message") = e.message();
      PyErr_SetObject(input_error.ptr(), error.ptr());
    }
  });

  py::class_<PyDesign>(m, "Design",
                       "A validated design (flapir.load_design, flapir.design, Problem.design_at).")
      .def_readonly("source", &PyDesign::source, "The file it was read from, or \"<dict>\".")
      .def_property_readonly("notes", [](const PyDesign& d) { return d.loaded.notes; },
                             "The loader's notes (polar gaps, merged angles).")
      .def_property_readonly("wings", [](const PyDesign& d) {
        std::vector<std::string> names;
        for (const WingDesign& w : d.loaded.design.wings) names.push_back(w.name);
        return names;
      }, "The wings' names (the history columns' prefixes).")
      .def("get", &design_get, py::arg("path"),
           "The value of the numeric field at `path`, as run files address it (\"frequency_hz\", "
           "\"wings[0].kinematics.flap.amplitude_deg\"); KeyError naming the valid choices.")
      .def("with_values", &design_with, py::arg("values"),
           "A copy with the fields of the dict `values` (path -> value) set, in order, and "
           "checked: KeyError for an unknown path, ValueError for an invalid design.")
      .def("write", [](const PyDesign& d, const std::string& path) { io::write_design(d.loaded.design, path); },
           py::arg("path"), "Writes the design as a complete design file (atomically).");

  m.def("load_design", [](const std::string& path) { return PyDesign{io::load_design(path), path}; },
        py::arg("path"));
  m.def("design_from_text",
        [](const std::string& text, const std::string& source, const std::string& base_dir) {
          return PyDesign{io::load_design_text(text, source, base_dir), source};
        },
        py::arg("text"), py::arg("source"), py::arg("base_dir"));
  m.def("simulate", &simulate, py::arg("design"), py::arg("max_memory_mib"));

  py::class_<PyProblem>(m, "Problem")
      .def(py::init<const std::string&, int>(), py::arg("run_file"), py::arg("threads"))
      .def("evaluate", &PyProblem::evaluate, py::arg("xs"))
      .def_property_readonly("threads", &PyProblem::threads)
      .def_property_readonly("names", [](const PyProblem& p) {
        std::vector<std::string> names;
        for (const auto& v : p.problem().variables()) names.push_back(v.path);
        return names;
      })
      .def_property_readonly("lower", [](const PyProblem& p) { return p.problem().lower_bounds(); })
      .def_property_readonly("upper", [](const PyProblem& p) { return p.problem().upper_bounds(); })
      .def_property_readonly("integer", [](const PyProblem& p) {
        const std::vector<bool> flags = p.problem().integer_variables();
        return std::vector<bool>(flags.begin(), flags.end());
      })
      .def_property_readonly("objective_names", [](const PyProblem& p) {
        std::vector<std::string> names;
        for (const auto& o : p.problem().objective_list()) names.push_back(o.output);
        return names;
      })
      .def_property_readonly("maximize", [](const PyProblem& p) {
        std::vector<bool> flags;
        for (const auto& o : p.problem().objective_list()) flags.push_back(o.maximize);
        return flags;
      })
      .def_property_readonly("constraint_names", [](const PyProblem& p) {
        std::vector<std::string> names;
        for (const auto& c : p.problem().constraint_list())
          names.push_back(c.output + (c.is_lower_bound ? " >= " : " <= ") + io::detail::number_text(c.bound));
        return names;
      })
      .def_property_readonly("run_file", [](const PyProblem& p) { return p.config().file; })
      .def("design_at", [](const PyProblem& p, const std::vector<double>& x) {
        if (x.size() != p.problem().dimension())
          throw py::value_error("expected " + std::to_string(p.problem().dimension()) + " values");
        PyDesign d;
        d.loaded.design = p.problem().design_at(x);
        d.source = p.config().design_file;
        return d;
      }, py::arg("x"));

  py::class_<PyTestProblem>(m, "TestProblem")
      .def(py::init<const std::string&, std::size_t>(), py::arg("name"), py::arg("dimension"))
      .def("columns", &PyTestProblem::columns, py::arg("xs"))
      .def_property_readonly("lower", [](const PyTestProblem& p) { return p.problem().lower_bounds(); })
      .def_property_readonly("upper", [](const PyTestProblem& p) { return p.problem().upper_bounds(); });
  m.attr("test_problem_names") = opt::single_objective_test_problems();

  m.def("optimize",
        [](const std::string& run_file, const std::string& out_dir, bool overwrite, int threads,
           py::object progress, py::object message) {
          return run_with_callbacks(threads, progress, message, on_main_thread(),
                                    [&](const run::RunOptions& o) {
                                      return run::launch_optimization(run_file, out_dir, overwrite, o);
                                    });
        },
        py::arg("run_file"), py::arg("out_dir"), py::arg("overwrite"), py::arg("threads"),
        py::arg("progress"), py::arg("message"));
  m.def("resume",
        [](const std::string& run_dir, int generations, bool use_previous, int threads,
           py::object progress, py::object message) {
          return run_with_callbacks(threads, progress, message, on_main_thread(),
                                    [&](const run::RunOptions& o) {
                                      return run::resume_optimization(run_dir, o, generations, use_previous);
                                    });
        },
        py::arg("run_dir"), py::arg("generations"), py::arg("use_previous_checkpoint"),
        py::arg("threads"), py::arg("progress"), py::arg("message"));
  m.def("report",
        [](const std::string& run_dir, int point, const std::string& output_dir,
           const std::string& plot_script, const std::string& python) {
          run::ReportOptions o;
          o.point = point;
          o.output_dir = output_dir;
          o.plot_script = plot_script;
          o.python = python;
          run::ReportResult r;
          {
            py::gil_scoped_release release;
            r = run::write_report(run_dir, o);
          }
          py::dict d;
          d["directory"] = r.directory;
          d["pictures"] = r.pictures;
          d["missing"] = r.missing;
          d["plot_error"] = r.plot_error;
          d["plot_script"] = r.plot_script;
          return d;
        },
        py::arg("run_dir"), py::arg("point"), py::arg("output_dir"), py::arg("plot_script"),
        py::arg("python"));
}
