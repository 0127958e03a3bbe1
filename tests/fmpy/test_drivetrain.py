"""examples/drivetrain.py, run briefly: a short run-up through the mesh resonance."""

import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "drivetrain.py"
START_RPM = 6000.0
DURATION = 0.5


@pytest.fixture(scope="module")
def drivetrain():
    spec = importlib.util.spec_from_file_location("drivetrain", EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def run(drivetrain, fmu_path, work_dir):
    out = work_dir / "drivetrain"
    # A communication step takes the solver some tens of steps; the guard turns a
    # solver that stops making progress into a refused step (a failure) instead of a hang.
    summary = drivetrain.main(
        ["--fmu", fmu_path, "--out", str(out), "--start-rpm", str(START_RPM), "--duration", str(DURATION),
         "--set", "solver.maxSteps=200000"]
    )
    data = np.genfromtxt(out / "drivetrain.csv", delimiter=",", names=True, deletechars="")
    return summary, data, out


def test_outputs_written(run):
    summary, data, out = run
    with open(out / "summary.json") as f:
        assert json.load(f) == pytest.approx(summary)
    for name in ["drivetrain_time.png", "drivetrain_speed.png"]:
        png = (out / name).read_bytes()
        assert png[:8] == b"\x89PNG\r\n\x1a\n"
        assert len(png) > 20_000, name
    # One row per communication point.
    assert len(data) == round(DURATION / summary["communication_step_s"]) + 1
    assert data["time"][-1] == pytest.approx(DURATION, rel=1e-12)


def test_torques_follow_the_characteristics(run, drivetrain):
    _, data, _ = run
    motor, load = drivetrain.Motor(), drivetrain.Load()
    np.testing.assert_allclose(data["motorTorque"], motor.torque(data["pinion.w"]), rtol=1e-15)
    np.testing.assert_allclose(data["loadTorque"], load.torque(data["gear.w"]), rtol=1e-15)


def test_speed_gain_is_the_impulse_of_the_net_torque(run):
    """The FMU's speed change over the run equals the impulse of the coupled torques over
    the reduced inertia (docs/model.md section 4), whatever the vibration on the way."""
    summary, _, _ = run
    assert summary["start_rpm"] == pytest.approx(START_RPM, rel=1e-3)
    gain = summary["end_rpm"] - summary["start_rpm"]
    assert gain > 0
    # pinion.w carries the mesh vibration on top of the rigid rolling: its end value is
    # off by the ripple amplitude, about 1 % of this gain or less.
    assert gain == pytest.approx(summary["rigid_body_speed_gain_rpm"], rel=2e-2)


def test_resonance_is_passed(run):
    summary, _, _ = run
    # w_n / z_p with the paper's data (docs/model.md section 2: w_n = 21662 rad/s, z_p = 30).
    assert summary["resonance_rpm"] == pytest.approx(6895, rel=1e-3)
    assert summary["start_rpm"] < summary["resonance_rpm"] < summary["end_rpm"]


def test_resonant_response_with_contact_loss(run):
    """The stiffness ripple (K_ma / K_mn = 1/3) excites the mesh mode; at w_h = w_n the
    linear amplification 1 / (2 zeta_m) = 7 would take the force ripple to about
    +/- 2.4 F_st. The teeth separate on the way (backlash), which limits the peak and,
    being a softening spring, moves it below the linear resonance speed."""
    summary, _, _ = run
    assert summary["peak_dynamic_factor"] > 2.0
    assert summary["samples_with_a_helix_out_of_drive_contact"] > 0
    assert 0.8 * summary["resonance_rpm"] < summary["rpm_at_peak_dynamic_factor"] < summary["resonance_rpm"]
