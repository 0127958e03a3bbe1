"""Rigid-body rolling (docs/model.md section 4, check 4): with unbalanced torques the pair's
mean speed changes at (T_p - T_g r_b/R_b) / (J_p + J_g (r_b/R_b)^2), whole-wheel
inertias, whatever the mesh vibration; seen through the FMU's `pinion.w` and `gear.w`."""

import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import whole_wheel_geometry

MOTOR_TORQUE = 300.0
# Two thirds of the balancing 900 N m: a 100 N m surplus at the pinion.
LOAD_TORQUE = 600.0
STOP_TIME = 0.05


def test_calculated_radii_match_model_md(model_description, variables, fmu_path):
    g = whole_wheel_geometry(variables)
    result = simulate_fmu(fmu_path, stop_time=1e-4, output_interval=1e-4, output=["r", "R", "r_b", "R_b"])
    for name in ["r", "R", "r_b", "R_b"]:
        assert result[name][0] == pytest.approx(g[name], rel=1e-12), name
    # The figures of docs/model.md section 2 for the paper's data.
    assert g["r_b"] == pytest.approx(42.861e-3, abs=1e-6)
    assert g["R_b"] == pytest.approx(128.582e-3, abs=1e-6)


def test_torque_imbalance_accelerates_the_rigid_pair(variables, fmu_path):
    g = whole_wheel_geometry(variables)
    ratio = g["r_b"] / g["R_b"]
    acceleration = (MOTOR_TORQUE - LOAD_TORQUE * ratio) / (g["J_p"] + g["J_g"] * ratio**2)
    # 100 N m over 0.0522 kg m^2.
    assert acceleration == pytest.approx(1915.6, rel=1e-3)

    result = simulate_fmu(
        fmu_path,
        stop_time=STOP_TIME,
        output_interval=1e-5,
        start_values={"motorTorque": MOTOR_TORQUE, "loadTorque": LOAD_TORQUE},
        output=["pinion.w", "gear.w"],
    )
    t = result["time"]
    pinion_slope, pinion_w0 = np.polyfit(t, result["pinion.w"], 1)
    gear_slope = np.polyfit(t, result["gear.w"], 1)[0]
    speed = float(variables["speed"].start)
    assert pinion_w0 == pytest.approx(speed, rel=1e-4)
    # The mesh vibration rides on the rolling: a ripple of amplitude A at the mesh
    # frequency w (>= 2 pi 2500 rad/s) tilts a least-squares line over T by at most
    # about 12 A / (w T^2), below 1e-4 of the acceleration for A up to 1 rad/s.
    assert pinion_slope == pytest.approx(acceleration, rel=1e-3)
    assert gear_slope == pytest.approx(acceleration * ratio, rel=1e-3)
