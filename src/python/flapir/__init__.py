"""FlapIR from Python: flapping-wing designs, their simulation, and optimisation runs.

    import flapir
    design = flapir.load_design("configs/default_design.yaml")
    sim = flapir.simulate(design)
    sim.summary["mean.thrust_N"], sim.history["time_s"]

    problem = flapir.Problem("configs/default.yaml")   # a run file's design problem
    result = problem.evaluate(X)                        # X: (n, problem.dimension) array

    flapir.optimize("configs/default.yaml", "results/default")
    flapir.resume("results/default", generations=20)
    flapir.report("results/default")

Units are SI throughout and every name carries its unit (``mean.thrust_N``, ``time_s``), as in
the command line's files. Conventions (axes, signs, averages) are those of configs/README.md.
Bad input raises ``flapir.InputError`` (a ValueError) with ``file``, ``line``, ``key`` and
``message``; the solver and the optimiser run with the GIL released.
"""

import json
import math
import os
import sys
import warnings

import numpy as np

from . import _core
from ._core import Design, InputError

__all__ = ["Design", "InputError", "FlapirWarning", "Simulation", "Evaluations", "Problem",
           "TestProblem", "test_problem_names",
           "load_design", "design", "simulate", "optimize", "resume", "report", "print_progress",
           "__version__", "__commit__"]

#: The project version, as ``flapir --version`` prints it (without the commit).
__version__ = _core.version
#: The git commit the module was built from ("-modified" for a changed work tree).
__commit__ = _core.commit


def version_text():
    """The version and commit, e.g. ``0.1.0 (commit 1a2b3c4d5e6f)``: ``flapir --version``'s text."""
    return _core.version_text


class FlapirWarning(UserWarning):
    """A simulation result to be read with care: elements outside the polar's angle or
    Reynolds-number range, lifting-line steps that did not converge."""


_PACKAGE_DIR = os.path.dirname(os.path.abspath(__file__))


def load_design(path):
    """Reads and validates the design file at ``path`` (the ``flapir simulate`` YAML schema).

    Relative file names inside it are resolved against the file's directory. Raises
    InputError naming the file, line and key of anything it refuses."""
    return _core.load_design(os.fspath(path))


def _json_value(value):
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    raise TypeError(f"{type(value).__name__} is not a design value")


def design(spec, base_dir=None):
    """A design from a dict with the design file's schema (keys and values as in YAML).

    Relative file names (polars, motion tables) are resolved against ``base_dir`` (default:
    the working directory). Raises InputError as load_design() does, with ``file`` "<dict>",
    ``line`` 0 and the key path, e.g. ``wings[0].geometry.span``."""
    if not isinstance(spec, dict):
        raise TypeError("a design is a dict with the design file's keys")
    text = json.dumps(spec, default=_json_value)
    try:
        return _core.design_from_text(text, "<dict>", os.fspath(base_dir) if base_dir else "")
    except InputError as e:
        error = InputError(f"<dict>: {e.key + ': ' if e.key else ''}{e.message}")
        error.file, error.line, error.key, error.message = "<dict>", 0, e.key, e.message
        raise error from None


def _as_design(value):
    if isinstance(value, Design):
        return value
    if isinstance(value, dict):
        return design(value)
    if isinstance(value, (str, os.PathLike)):
        return load_design(value)
    raise TypeError("expected a flapir.Design, a dict or a design file's path")


class Simulation:
    """One simulated design.

    summary: dict of the averaged results by the names run files use (``mean.lift_N``,
        ``mean.CT``, ``extremes.power_max_W``, ``propulsive_efficiency``...) and the solver's
        statistics (``steps``, ``lifting_line_failures``, ``out_of_range_fraction``...).
    history: the time history of the averaged cycles, one row per step, columns named with
        their units as in history.csv: a pandas DataFrame when pandas is installed (and
        as_frame is not False), otherwise a dict of 1-D NumPy arrays.
    radii_m, widths_m: the first wing's element radii from its root and strip widths.
    lift_per_span_N_m: (steps, elements) array of its lift per unit span.
    polar_use: per wing, how its elements used the polar (fractions outside, ranges reached).
    """

    def __init__(self, raw, as_frame):
        self.summary = raw["summary"]
        columns = raw["columns"]
        ordered = {name: columns[name] for name in raw["column_order"]}
        self.history = ordered
        if as_frame is not False:
            try:
                import pandas
            except ImportError:
                if as_frame:
                    raise
            else:
                self.history = pandas.DataFrame(ordered, copy=False)
        self.radii_m = raw["radii_m"]
        self.widths_m = raw["widths_m"]
        self.lift_per_span_N_m = raw["lift_per_span_N_m"]
        self.polar_use = raw["polar_use"]

    def __repr__(self):
        s = self.summary
        return (f"<flapir.Simulation: mean lift {s['mean.lift_N']:.6g} N, thrust "
                f"{s['mean.thrust_N']:.6g} N, power {s['mean.power_W']:.6g} W>")


def simulate(design, as_frame=None, max_memory_mib=4096.0):
    """Simulates ``design`` (a Design, a dict with the design schema, or a design file's path)
    and returns a Simulation. The GIL is released while the solver runs.

    A history needing more than ``max_memory_mib`` is refused (InputError naming the key that
    drives its size). Non-finite loads raise RuntimeError; elements outside their polar's
    range and lifting-line steps that did not converge give a FlapirWarning."""
    d = _as_design(design)
    raw = _core.simulate(d, float(max_memory_mib))
    result = Simulation(raw, as_frame)
    if not result.summary["finite"]:
        raise RuntimeError("the simulation produced non-finite loads")
    for line in raw["warnings"].splitlines():
        warnings.warn(line.removeprefix("warning: "), FlapirWarning, stacklevel=2)
    failures = result.summary["lifting_line_failures"]
    if failures:
        warnings.warn(f"the lifting line did not converge on {failures} steps", FlapirWarning,
                      stacklevel=2)
    return result


class Evaluations:
    """The results of Problem.evaluate() for n designs, as NumPy arrays.

    objectives: (n, objectives) the outputs in their units (NaN for a failed evaluation).
    minimised: (n, objectives) what the optimiser minimises (maximised outputs negated;
        +inf for a failed evaluation).
    constraints: (n, constraints) the constrained outputs in their units.
    g: (n, constraints) the normalised constraint values, satisfied when <= 0.
    violation: (n,) the sum of max(0, g) (inf for a failed evaluation).
    feasible, ok: (n,) booleans. failure: list of n reasons ("" when ok).
    seconds: (n,) wall time of each evaluation.
    """

    def __init__(self, raw):
        self.__dict__.update(raw)

    def __len__(self):
        return len(self.failure)


class _Box:
    """Box bounds ``lower`` and ``upper`` (arrays set by the subclass)."""

    @property
    def dimension(self):
        return len(self.lower)

    @property
    def bounds(self):
        """[(lower, upper), ...] per variable: scipy.optimize's form."""
        return list(zip(self.lower.tolist(), self.upper.tolist()))


class Problem(_Box):
    """The design problem of a run file: its design variables, objectives and constraints.

    Evaluates batches of design vectors in parallel on ``threads`` threads (default: the run
    file's ``evaluation.threads``, else all cores), with the GIL released. Usable from
    scipy.optimize as it is::

        problem = flapir.Problem("configs/default.yaml")
        scipy.optimize.differential_evolution(problem, problem.bounds,
                                              constraints=problem.scipy_constraints())

    Calling the problem with one vector returns its minimised objective (a float for one
    objective, an array for several); a failed design gives +inf. ``evaluations`` counts the
    designs simulated through calls and constraint().
    """

    def __init__(self, run_file, threads=None):
        self._core = _core.Problem(os.fspath(run_file), int(threads or 0))
        self.names = list(self._core.names)
        self.lower = np.array(self._core.lower)
        self.upper = np.array(self._core.upper)
        self.integer = np.array(self._core.integer, dtype=bool)
        self.objective_names = list(self._core.objective_names)
        self.maximize = list(self._core.maximize)
        self.constraint_names = list(self._core.constraint_names)
        self._last = None       # the last batch SciPy asked for, and its rows
        self._last_rows = {}
        #: Designs simulated through __call__ and constraint() (for budgets).
        self.evaluations = 0

    @property
    def threads(self):
        return self._core.threads

    def evaluate(self, xs):
        """Evaluates the rows of ``xs`` (an (n, dimension) array; one vector is one row) in
        parallel and returns Evaluations in the same order. Integer variables are rounded;
        values outside the bounds are evaluated as given."""
        xs = np.asarray(xs, dtype=float)
        if xs.ndim == 1:
            xs = xs.reshape(1, -1)
        return Evaluations(self._core.evaluate(xs))

    def _evaluate_rows(self, rows):
        """Evaluations of the rows of ``rows`` (n, dimension), reusing the previous batch's
        results when every row was in it (SciPy asks for constraints and objective apart)."""
        keys = [r.tobytes() for r in rows]
        if self._last is None or any(k not in self._last_rows for k in keys):
            self._last = self.evaluate(rows)
            self._last_rows = {k: i for i, k in enumerate(keys)}
            self.evaluations += len(keys)
        return self._last, [self._last_rows[k] for k in keys]

    def _scipy_rows(self, x):
        x = np.asarray(x, dtype=float)
        if x.ndim == 1:
            return x.reshape(1, -1), False
        if x.ndim == 2 and x.shape[0] == self.dimension:
            return np.ascontiguousarray(x.T), True
        raise ValueError(f"expected {self.dimension} values, or an array of shape "
                         f"({self.dimension}, S) of S designs (SciPy's vectorized layout)")

    def __call__(self, x):
        """The minimised objective at ``x``: a float (an array for several objectives); +inf
        for a failed design. ``x`` of shape (dimension, S) gives S values, SciPy's vectorized
        layout (differential_evolution(..., vectorized=True))."""
        rows, batch = self._scipy_rows(x)
        e, at = self._evaluate_rows(rows)
        values = e.minimised[at]
        if batch:
            return values[:, 0].copy() if values.shape[1] == 1 else values.T.copy()
        return float(values[0, 0]) if values.shape[1] == 1 else values[0].copy()

    def constraint(self, x):
        """The normalised constraint values g(x), satisfied when <= 0 (+inf for a failed
        design): shape (constraints,), or (constraints, S) for SciPy's vectorized layout. The
        objective's evaluation of the same designs is reused: one simulation each."""
        rows, batch = self._scipy_rows(x)
        e, at = self._evaluate_rows(rows)
        g = e.g[at]
        g[np.isnan(g)] = math.inf
        return g.T.copy() if batch else g[0].copy()

    def scipy_constraints(self):
        """The constraints as a list of scipy.optimize.NonlinearConstraint (g <= 0)."""
        if not self.constraint_names:
            return []
        from scipy.optimize import NonlinearConstraint
        return [NonlinearConstraint(self.constraint, -np.inf, 0.0)]

    def design_at(self, x):
        """The run file's base design with ``x`` applied (a Design, e.g. for simulate())."""
        return self._core.design_at(np.asarray(x, dtype=float).reshape(-1).tolist())

    def __repr__(self):
        return (f"<flapir.Problem {self._core.run_file}: {self.dimension} variables, "
                f"objectives {self.objective_names}, {len(self.constraint_names)} constraints>")


class TestProblem(_Box):
    """One of FlapIR's single-objective analytic test problems (``test_problem_names``: sphere,
    ellipsoid, Rosenbrock, Rastrigin... and their rotated forms), the very functions FlapIR's
    optimiser comparison uses, for benchmarking another optimiser on them. Minimum 0.

    Called with one vector it returns the value; with a (dimension, S) array, the S values of
    its columns (SciPy's vectorized layout)."""

    def __init__(self, name, dimension):
        self._core = _core.TestProblem(name, int(dimension))
        self.name = name
        self.lower = np.array(self._core.lower)
        self.upper = np.array(self._core.upper)

    def __call__(self, x):
        x = np.asarray(x, dtype=float)
        if x.ndim == 1:
            return float(self._core.columns(x.reshape(-1, 1))[0])
        return self._core.columns(x)


#: The names TestProblem accepts.
test_problem_names = list(_core.test_problem_names)


def print_progress(progress):
    """The default progress callback: one line per generation on stderr (rewritten in place on
    a terminal), like flapir optimize's."""
    g = progress["generation"]
    limit = progress["max_generations"]
    evals = progress["evaluations"]
    budget = progress["max_evaluations"]
    best = ",  ".join(f"{k} {v:.6g}" for k, v in progress["best"].items())
    line = (f"generation {g}{'/' + str(limit) if limit else ''}  evaluations {evals}"
            f"{'/' + str(budget) if budget else ''}  best {best}  feasible "
            f"{100 * progress['feasible_fraction']:.0f}%")
    if not math.isnan(progress["hypervolume"]):
        line += f"  hypervolume {progress['hypervolume']:.4g}"
    live = sys.stderr.isatty()
    sys.stderr.write(("\r\033[K" if live else "") + line + ("" if live else "\n"))
    sys.stderr.flush()


def _print_message(message):
    sys.stderr.write(message + "\n")


def optimize(run_file, out_dir=None, threads=0, overwrite=False, progress=print_progress,
             message=_print_message):
    """Launches the optimisation run of ``run_file`` in ``out_dir`` (default
    results/<run file name>), as ``flapir optimize`` does, and returns "finished".

    ``progress(dict)`` is called after each generation (generation, evaluations, best value of
    each objective, feasible fraction, hypervolume, rate, seconds left), ``message(str)`` with
    notes; either may be None. Ctrl-C (SIGINT) stops the run after the generation in flight
    with its checkpoint written, then raises KeyboardInterrupt: resume() continues it. An
    exception raised by a callback stops the run the same way and is raised. Refuses an
    existing non-empty ``out_dir`` unless ``overwrite`` (InputError)."""
    run_file = os.fspath(run_file)
    if out_dir is None:
        out_dir = os.path.join("results", os.path.splitext(os.path.basename(run_file))[0])
    return _core.optimize(run_file, os.fspath(out_dir), bool(overwrite), int(threads or 0),
                          progress, message)


def resume(run_dir, generations=0, threads=0, use_previous_checkpoint=False,
           progress=print_progress, message=_print_message):
    """Continues the run in ``run_dir`` from its checkpoint, as ``flapir resume`` does;
    ``generations`` > 0 extends a run by that many generations. Returns "finished", or
    "already_finished" for a finished run without more generations. Callbacks and Ctrl-C as
    in optimize()."""
    return _core.resume(os.fspath(run_dir), int(generations), bool(use_previous_checkpoint),
                        int(threads or 0), progress, message)


def report(run_dir, point=None, output_dir=None, python="/usr/bin/python3"):
    """Writes the best-design report of ``run_dir`` (report.html, report.md, pictures), as
    ``flapir report`` does, for pareto.csv's row ``point`` (default: best.yaml's design).
    Returns a dict: directory, pictures (written), missing (not drawn), plot_error (why) and
    plot_script (the package's scripts/plot_report.py, which drew them).
    The pictures are drawn by ``python`` with matplotlib."""
    script = os.path.join(_PACKAGE_DIR, "scripts", "plot_report.py")
    return _core.report(os.fspath(run_dir), -1 if point is None else int(point),
                        os.fspath(output_dir) if output_dir else "", script, python)
