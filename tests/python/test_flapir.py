"""The Python module flapir against the flapir executable it must agree with, bit for bit."""

import csv
import os
import signal
import subprocess
import sys
import threading

import numpy as np
import pytest

import flapir
from conftest import FLAPIR_BINARY, SOURCE_DIR, run_text, small_design_dict

DEFAULT_DESIGN = os.path.join(SOURCE_DIR, "configs", "default_design.yaml")
DEFAULT_RUN = os.path.join(SOURCE_DIR, "configs", "default.yaml")


def flapir_cli(*args, cwd=None):
    return subprocess.run([FLAPIR_BINARY, *map(str, args)], capture_output=True, text=True, cwd=cwd)


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.reader(f))


# Version -----------------------------------------------------------------------------------

def test_version_is_the_executables():
    out = flapir_cli("--version").stdout.strip()
    assert out == "flapir " + flapir.version_text()
    assert flapir.version_text() == f"{flapir.__version__} (commit {flapir.__commit__})"
    assert flapir.__version__.count(".") == 2


# Designs -----------------------------------------------------------------------------------

def test_simulate_equals_the_command_line(tmp_path):
    cli = flapir_cli("simulate", DEFAULT_DESIGN, "-o", tmp_path / "cli")
    assert cli.returncode == 0, cli.stderr
    rows = read_csv(tmp_path / "cli" / "history.csv")
    sim = flapir.simulate(flapir.load_design(DEFAULT_DESIGN), as_frame=False)
    assert list(sim.history) == rows[0]
    for c, name in enumerate(rows[0]):
        expected = np.array([float(r[c]) for r in rows[1:]])
        np.testing.assert_array_equal(sim.history[name], expected, err_msg=name)
    thrust = np.mean(sim.history["wing.thrust_N"])
    assert sim.summary["mean.thrust_N"] == pytest.approx(thrust, rel=1e-12)
    assert sim.summary["steps"] > sim.summary["averaged_steps"] == len(rows) - 1
    assert sim.lift_per_span_N_m.shape == (len(rows) - 1, len(sim.radii_m))


def test_history_is_a_dataframe_when_pandas_is_installed():
    pandas = pytest.importorskip("pandas")
    sim = flapir.simulate(small_design_dict())
    assert isinstance(sim.history, pandas.DataFrame)
    assert sim.history.columns[0] == "time_s"
    plain = flapir.simulate(small_design_dict(), as_frame=False)
    np.testing.assert_array_equal(sim.history["wing.lift_N"].to_numpy(), plain.history["wing.lift_N"])


def test_a_dict_is_the_same_design_as_its_file(small_design_file):
    from_dict = flapir.simulate(flapir.design(small_design_dict()), as_frame=False)
    from_file = flapir.simulate(str(small_design_file), as_frame=False)
    for name in from_file.history:
        np.testing.assert_array_equal(from_dict.history[name], from_file.history[name])
    assert from_dict.summary["mean.lift_N"] == from_file.summary["mean.lift_N"]


def test_numpy_values_and_relative_polars_in_a_dict(tmp_path):
    spec = small_design_dict()
    spec["frequency_hz"] = np.float64(7.5)
    spec["simulation"]["elements"] = np.int64(8)
    spec["wings"][0]["airfoil"] = os.path.join("configs", "airfoils", "naca8306_inviscid.pol")
    d = flapir.design(spec, base_dir=SOURCE_DIR)
    assert d.get("frequency_hz") == 7.5
    assert d.get("simulation.elements") == 8
    with pytest.raises(flapir.InputError) as error:
        flapir.design(spec, base_dir=tmp_path)
    assert error.value.key == "wings[0].airfoil"


def test_bad_dict_names_the_key():
    spec = small_design_dict()
    spec["wings"][0]["geometry"]["spna"] = 0.4
    with pytest.raises(flapir.InputError) as error:
        flapir.design(spec)
    e = error.value
    assert isinstance(e, ValueError)
    assert (e.file, e.line, e.key) == ("<dict>", 0, "wings[0].geometry.spna")
    assert "span" in e.message  # the nearest valid key
    spec = small_design_dict()
    spec["wings"][0]["geometry"]["root_chord"] = -0.07
    with pytest.raises(flapir.InputError, match="root_chord"):
        flapir.design(spec)
    with pytest.raises(TypeError):
        flapir.design([1, 2])


def test_bad_file_names_file_line_and_key(tmp_path, small_design_file):
    bad = tmp_path / "bad.yaml"
    bad.write_text(small_design_file.read_text().replace("frequency_hz: 6.0", "frequency_hz: fast"))
    with pytest.raises(flapir.InputError) as error:
        flapir.load_design(bad)
    e = error.value
    assert (e.file, e.line, e.key) == (str(bad), 2, "frequency_hz")
    assert str(e).startswith(f"{bad}:2: frequency_hz: ")
    with pytest.raises(flapir.InputError, match="not found"):
        flapir.load_design(tmp_path / "missing.yaml")


def test_design_values_get_and_set(tmp_path):
    d = flapir.load_design(DEFAULT_DESIGN)
    faster = d.with_values({"frequency_hz": 9.0, "wings[0].kinematics.flap.amplitude_deg": 40})
    assert faster.get("frequency_hz") == 9.0 and d.get("frequency_hz") != 9.0
    assert faster.get("wings[0].kinematics.flap.amplitude_deg") == 40
    with pytest.raises(KeyError, match="frequency_hz"):
        d.get("frequncy_hz")
    with pytest.raises(ValueError, match="frequency_hz"):
        d.with_values({"frequency_hz": -1.0})
    faster.write(str(tmp_path / "faster.yaml"))
    again = flapir.load_design(tmp_path / "faster.yaml")
    assert again.get("frequency_hz") == 9.0


def test_history_size_is_refused_before_allocating():
    spec = small_design_dict()
    spec["simulation"].update({"cycles": 2000, "cycles_averaged": 2000, "steps_per_cycle": 2000})
    with pytest.raises(flapir.InputError) as error:
        flapir.simulate(spec, max_memory_mib=64)
    assert (error.value.file, error.value.line, error.value.key) == ("<dict>", 0, "simulation.cycles_averaged")


def test_simulate_releases_the_gil():
    spec = small_design_dict()
    spec["simulation"].update({"cycles": 400, "cycles_averaged": 1, "steps_per_cycle": 200,
                               "elements": 20})
    d = flapir.design(spec)
    done = threading.Event()
    worker = threading.Thread(target=lambda: (flapir.simulate(d, as_frame=False), done.set()))
    spins = 0
    worker.start()
    while not done.is_set():  # runs only while the solver does not hold the GIL
        spins += 1
    worker.join()
    assert spins > 10000


# Problem -------------------------------------------------------------------------------------

def test_problem_exposes_the_run_file():
    p = flapir.Problem(DEFAULT_RUN, threads=1)
    assert p.dimension == len(p.names) == len(p.bounds) == 5
    assert p.names[0] == "frequency_hz"
    assert all(lo < hi for lo, hi in p.bounds)
    assert p.objective_names == ["mean.thrust_N"] and p.maximize == [True]
    assert p.constraint_names == ["mean.lift_N >= 2.45", "extremes.power_max_W <= 35"]


def test_batches_are_the_same_on_any_thread_count(small_run_file):
    one = flapir.Problem(small_run_file, threads=1)
    two = flapir.Problem(small_run_file, threads=2)
    rng = np.random.default_rng(3)
    xs = one.lower + rng.random((16, one.dimension)) * (one.upper - one.lower)
    a, b = one.evaluate(xs), two.evaluate(xs)
    for field in ("objectives", "minimised", "constraints", "g", "violation", "feasible", "ok"):
        np.testing.assert_array_equal(getattr(a, field), getattr(b, field), err_msg=field)
    assert len(a) == 16 and 0 < a.ok.sum() < 16
    # Designs past the polar's angle range fail, with the reason; the others are scored.
    assert all("outside the polar" in a.failure[i] for i in np.flatnonzero(~a.ok))
    ok = a.ok
    # Maximised thrust is minimised negated; the lift constraint is (2 - lift) / 2.
    np.testing.assert_array_equal(a.minimised[ok], -a.objectives[ok])
    np.testing.assert_allclose(a.g[ok, 0], (2.0 - a.constraints[ok, 0]) / 2.0, rtol=1e-12)
    assert (a.feasible == (a.violation == 0)).all()
    # One vector at a time gives the same as the batch.
    for i in range(16):
        assert one(xs[i]) == a.minimised[i, 0]
        np.testing.assert_array_equal(one.constraint(xs[i]), a.g[i] if a.ok[i] else np.inf)


def test_the_problem_equals_a_direct_simulation(small_run_file):
    p = flapir.Problem(small_run_file, threads=1)
    x = [6.0, 30.0, 20.0]
    e = p.evaluate([x])
    assert e.ok[0], e.failure[0]
    sim = flapir.simulate(p.design_at(x))
    assert e.objectives[0, 0] == sim.summary["mean.thrust_N"]
    assert e.constraints[0, 0] == sim.summary["mean.lift_N"]


def test_failed_designs_say_why(small_run_file):
    p = flapir.Problem(small_run_file, threads=2)
    e = p.evaluate([[6.0, 30.0, 20.0], [-1.0, 30.0, 20.0]])
    assert e.ok.tolist() == [True, False]
    assert e.failure[0] == "" and "frequency_hz" in e.failure[1]
    assert np.isnan(e.objectives[1, 0]) and e.minimised[1, 0] == np.inf
    assert not e.feasible[1] and e.violation[1] == np.inf
    assert p([-1.0, 30.0, 20.0]) == np.inf
    nan = p.evaluate([[np.nan, 30.0, 20.0]])
    assert not nan.ok[0] and nan.failure[0]
    with pytest.raises(ValueError, match=r"\(n, 3\)"):
        p.evaluate(np.zeros((2, 4)))


def test_bad_run_file_raises_input_error(tmp_path, small_design_file):
    bad = tmp_path / "bad_run.yaml"
    bad.write_text(run_text().replace("mean.thrust_N", "mean.thrust"))
    with pytest.raises(flapir.InputError) as error:
        flapir.Problem(bad)
    assert error.value.file == str(bad) and error.value.line == 7
    assert "mean.thrust_N" in error.value.message


def test_scipy_optimizes_the_problem(small_run_file):
    optimize = pytest.importorskip("scipy.optimize")
    p = flapir.Problem(small_run_file, threads=2)
    result = optimize.differential_evolution(p, p.bounds, constraints=p.scipy_constraints(),
                                             maxiter=4, popsize=5, seed=1, polish=False)
    assert all(lo <= v <= hi for v, (lo, hi) in zip(result.x, p.bounds))
    assert result.fun == p(result.x)
    # Vectorised (designs as columns, SciPy's layout): one batch per generation on the
    # problem's threads, constraints and objective from the same simulations.
    p2 = flapir.Problem(small_run_file, threads=2)
    vectorised = optimize.differential_evolution(
        p2, p2.bounds, constraints=p2.scipy_constraints(), vectorized=True, updating="deferred",
        maxiter=4, popsize=5, seed=1, polish=False)
    assert vectorised.nit == 4
    members = 5 * p2.dimension
    # The 5 generations' members, and the design SciPy sizes each constraint function with.
    assert members * 5 <= p2.evaluations <= members * 5 + 2
    assert vectorised.fun == p2(vectorised.x)
    columns = np.stack([result.x, vectorised.x], axis=1)
    np.testing.assert_array_equal(p2(columns), [p2(result.x), p2(vectorised.x)])
    assert p2.constraint(columns).shape == (1, 2)
    local = optimize.minimize(p, result.x, method="COBYLA", constraints=p.scipy_constraints(),
                              options={"maxiter": 20})
    assert local.fun <= result.fun or not p.evaluate([result.x]).feasible[0]


# Runs ----------------------------------------------------------------------------------------

def test_optimize_equals_the_command_line(tmp_path, small_run_file):
    seen = []
    assert flapir.optimize(small_run_file, tmp_path / "py", threads=2, progress=seen.append,
                           message=None) == "finished"
    cli = flapir_cli("optimize", small_run_file, "-o", tmp_path / "cli", "--threads", "1")
    assert cli.returncode == 0, cli.stderr
    for name in ("pareto.csv", "best.yaml", "fitness.csv"):
        py_rows, cli_rows = read_csv(tmp_path / "py" / name), read_csv(tmp_path / "cli" / name)
        if name == "fitness.csv":  # its wall-time columns differ
            keep = [i for i, h in enumerate(cli_rows[0]) if not h.endswith("_s")]
            py_rows = [[r[i] for i in keep] for r in py_rows]
            cli_rows = [[r[i] for i in keep] for r in cli_rows]
        assert py_rows == cli_rows, name
    assert [s["generation"] for s in seen] == list(range(0, 7))  # 0: the initial population
    assert set(seen[-1]["best"]) == {"mean.thrust_N"} and seen[-1]["max_generations"] == 6
    assert flapir.resume(tmp_path / "py", progress=None, message=None) == "already_finished"
    with pytest.raises(flapir.InputError, match="overwrite"):
        flapir.optimize(small_run_file, tmp_path / "py", progress=None, message=None)


def test_a_failing_callback_stops_the_run_resumably(tmp_path, small_run_file):
    def stop_at_third(progress):
        if progress["generation"] == 3:
            raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        flapir.optimize(small_run_file, tmp_path / "run", progress=stop_at_third, message=None)
    assert "state: interrupted" in (tmp_path / "run" / "status.yaml").read_text()
    assert len(read_csv(tmp_path / "run" / "fitness.csv")) == 1 + 4  # generations 0 to 3
    assert flapir.resume(tmp_path / "run", progress=None, message=None) == "finished"
    flapir.optimize(small_run_file, tmp_path / "whole", progress=None, message=None)
    assert read_csv(tmp_path / "run" / "pareto.csv") == read_csv(tmp_path / "whole" / "pareto.csv")
    assert flapir.resume(tmp_path / "run", generations=2, progress=None, message=None) == "finished"
    assert len(read_csv(tmp_path / "run" / "fitness.csv")) == 1 + 9


CTRL_C_SCRIPT = """
import sys, flapir
def progress(p):
    print("generation", p["generation"], flush=True)
try:
    flapir.optimize(sys.argv[1], sys.argv[2], threads=1, progress=progress, message=None)
except KeyboardInterrupt:
    print("interrupted", flush=True)
    sys.exit(130)
"""


def test_ctrl_c_stops_the_run_checkpointed(tmp_path, small_design_file):
    run_file = tmp_path / "long_run.yaml"
    run_file.write_text(run_text(generations=2000))
    child = subprocess.Popen([sys.executable, "-c", CTRL_C_SCRIPT, str(run_file), str(tmp_path / "run")],
                             stdout=subprocess.PIPE, text=True, env=os.environ.copy())
    assert child.stdout.readline().startswith("generation")
    child.send_signal(signal.SIGINT)
    out, _ = child.communicate(timeout=60)
    assert child.returncode == 130 and out.strip().endswith("interrupted")
    status = (tmp_path / "run" / "status.yaml").read_text()
    assert "state: interrupted" in status
    generations = len(read_csv(tmp_path / "run" / "fitness.csv")) - 1
    assert 1 <= generations < 2000
    assert flapir.resume(tmp_path / "run", generations=1, progress=None, message=None) == "finished"


def test_report_draws_with_the_packaged_script(tmp_path, small_run_file):
    pytest.importorskip("matplotlib")
    flapir.optimize(small_run_file, tmp_path / "run", progress=None, message=None)
    r = flapir.report(tmp_path / "run")
    assert r["directory"] == str(tmp_path / "run" / "report")
    assert r["missing"] == [] and r["plot_error"] == ""
    assert r["plot_script"] == os.path.join(os.path.dirname(flapir.__file__), "scripts", "plot_report.py")
    assert len(r["pictures"]) >= 3
    assert (tmp_path / "run" / "report" / "report.html").stat().st_size > 10000
    with pytest.raises(flapir.InputError):
        flapir.report(tmp_path / "run", point=99)
    with pytest.raises(flapir.InputError):
        flapir.report(tmp_path / "nothing")


def test_a_run_directory_in_use_is_refused(tmp_path, small_design_file):
    run_file = tmp_path / "long_run.yaml"
    run_file.write_text(run_text(generations=2000))
    started, release = threading.Event(), threading.Event()

    def hold(progress):
        started.set()
        if release.is_set():
            raise RuntimeError("released")

    errors = []

    def run():
        try:
            flapir.optimize(run_file, tmp_path / "run", threads=1, progress=hold, message=None)
        except RuntimeError as e:
            errors.append(str(e))

    worker = threading.Thread(target=run)
    worker.start()
    try:
        assert started.wait(60)
        with pytest.raises(RuntimeError, match="in use by another"):
            flapir.resume(tmp_path / "run", progress=None, message=None)
        with pytest.raises((RuntimeError, flapir.InputError), match="in use by another|another process"):
            flapir.optimize(run_file, tmp_path / "run", overwrite=True, progress=None, message=None)
    finally:
        release.set()
        worker.join()
    assert errors == ["released"]
    assert "state: interrupted" in (tmp_path / "run" / "status.yaml").read_text()


def test_test_problems_are_the_optimiser_librarys():
    assert "rastrigin" in flapir.test_problem_names and len(flapir.test_problem_names) >= 10
    sphere = flapir.TestProblem("sphere", 4)
    assert sphere.dimension == 4 and len(sphere.bounds) == 4
    rng = np.random.default_rng(2)
    xs = sphere.lower[:, None] + rng.random((4, 6)) * (sphere.upper - sphere.lower)[:, None]
    values = sphere(xs)
    assert values.shape == (6,)
    for j in range(6):
        assert values[j] == sphere(xs[:, j])
    np.testing.assert_allclose(values, (xs ** 2).sum(axis=0), rtol=1e-15)
    with pytest.raises(ValueError, match="rastrigin"):
        flapir.TestProblem("rastrigan", 4)
