"""Fixtures of the Python module's tests: the source tree, the flapir executable, a cheap
design and a small run file (the C++ tests' tests/cli_support.hpp has the same)."""

import os
import textwrap

import pytest

SOURCE_DIR = os.environ.get("FLAPIR_SOURCE_DIR",
                            os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
FLAPIR_BINARY = os.environ.get("FLAPIR_BINARY", os.path.join(SOURCE_DIR, "build", "flapir"))
POLAR = os.path.join(SOURCE_DIR, "configs", "airfoils", "naca8306_inviscid.pol")


def small_design_dict():
    """A cheap design (about 0.1 ms per evaluation) as a dict with the design file's schema."""
    return {
        "flight": {"speed": 11.0, "density": 1.225},
        "frequency_hz": 6.0,
        "simulation": {"steps_per_cycle": 24, "cycles": 2, "elements": 6},
        "wings": [{
            "name": "wing",
            "airfoil": POLAR,
            "dynamic_stall": "none",
            "geometry": {"span": 0.445, "root_chord": 0.076},
            "kinematics": {"flap": {"amplitude_deg": 30}, "pitch": {"mean_deg": -3},
                           "twist": {"amplitude_deg": 20, "phase_deg": 90}},
        }],
    }


SMALL_DESIGN_YAML = textwrap.dedent(f"""\
    flight: {{speed: 11.0, density: 1.225}}
    frequency_hz: 6.0
    simulation: {{steps_per_cycle: 24, cycles: 2, elements: 6}}
    wings:
      - name: wing
        airfoil: {POLAR}
        dynamic_stall: none
        geometry: {{span: 0.445, root_chord: 0.076}}
        kinematics:
          flap: {{amplitude_deg: 30}}
          pitch: {{mean_deg: -3}}
          twist: {{amplitude_deg: 20, phase_deg: 90}}
    """)


def run_text(generations=6, population=10, extra=""):
    """A run file maximising thrust at 2 N of lift on the small design (classic DE, so that
    `generations` counts generations)."""
    return textwrap.dedent(f"""\
        design: design.yaml
        variables:
          - {{path: frequency_hz, min: 3.0, max: 10.0}}
          - {{path: "wings[0].kinematics.flap.amplitude_deg", min: 10, max: 45}}
          - {{path: "wings[0].kinematics.twist.amplitude_deg", min: 0, max: 40}}
        objectives:
          - {{output: mean.thrust_N, goal: maximize}}
        constraints:
          - {{output: mean.lift_N, min: 2.0}}
        optimizer:
          population: {population}
          generations: {generations}
          algorithm: classic
          seed: 11
        refinement:
          max_evaluations: 30
        """) + extra


@pytest.fixture
def small_design_file(tmp_path):
    path = tmp_path / "design.yaml"
    path.write_text(SMALL_DESIGN_YAML)
    return path


@pytest.fixture
def small_run_file(tmp_path, small_design_file):
    path = tmp_path / "run_file.yaml"
    path.write_text(run_text())
    return path
