"""The paper's case with a load-torque step at mid-run, through `fmpy.simulate_fmu`.

The FMU is compared with the Rust in-process `Simulation` (reference CSVs written by
tests/fmu/fmpy_suite.rs on the same schedule), and with itself at communication steps from
1e-6 s to 1e-3 s.

How fmpy drives the inputs (fmpy 0.3.32, simulation.py, `simulateCS` and `Input`): at each
communication point it sets the input table's value at that time (the value after a step
when the point is the step's time) and holds it over `doStep`; it calls
`fmi2SetRealInputDerivatives` only when asked with `set_input_derivatives=True`, whatever
canInterpolateInputs says (and that path raises for any number of inputs other than nine
in this version: it assigns them to a fixed nine-element ctypes array). Communication
points are start + (n + 1) h, plus the time of any repeated time in the input table. The
Rust reference replays exactly this.
"""

import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import read_reference, start_value, whole_wheel_geometry


def load_step_input(scenario):
    t_step, t_stop = scenario["load_step_time"], scenario["stop_time"]
    motor = scenario["motorTorque"]
    before, after = scenario["loadTorque_before"], scenario["loadTorque_after"]
    dtype = [("time", np.float64), ("motorTorque", np.float64), ("loadTorque", np.float64)]
    rows = [(0.0, motor, before), (t_step, motor, before), (t_step, motor, after), (t_stop, motor, after)]
    return np.array(rows, dtype=dtype)


@pytest.fixture(scope="module")
def runs(fmu_path, load_step, reference_dir):
    """{h: (fmu result, reference)} for every communication step of the scenario."""
    out = {}
    for run in load_step["runs"]:
        h = run["communication_step"]
        reference = read_reference(reference_dir / run["csv"])
        names = [n for n in reference.dtype.names if n != "time"]
        result = simulate_fmu(
            fmu_path,
            start_time=0.0,
            stop_time=load_step["stop_time"],
            output_interval=h,
            input=load_step_input(load_step),
            # Both ways of setting the tolerance, so that the FMU runs at the
            # reference's rtol whichever one it honours.
            relative_tolerance=load_step["solver_rtol"],
            start_values={"solver.rtol": load_step["solver_rtol"]},
            output=names,
        )
        out[h] = (result, reference)
    return out


def signal_scale(reference, name):
    """The scale a relative error is measured against: a force against the largest mesh
    force of the run (the net axial force is zero by symmetry and has no scale of its
    own), anything else against its own largest magnitude."""
    if ".F" in name:
        return np.max(np.abs(reference["mesh.left.F"]))
    return np.max(np.abs(reference[name]))


@pytest.mark.parametrize("h", [1e-6, 1e-5, 1e-4, 1e-3])
def test_fmu_matches_in_process_model(runs, h):
    result, reference = runs[h]
    # Same communication points, computed the same way on both sides.
    assert len(result) == len(reference)
    np.testing.assert_array_equal(result["time"], reference["time"])
    for name in reference.dtype.names[1:]:
        scale = signal_scale(reference, name)
        assert scale > 0, name
        error = np.max(np.abs(result[name] - reference[name])) / scale
        assert error <= 1e-9, f"{name}: relative difference {error:.3e} at h = {h}"


def test_load_step_decelerates_the_pair(runs, load_step, variables):
    """The step itself is seen: after it the pinion slows down, before it it does not."""
    result, _ = runs[1e-4]
    g = whole_wheel_geometry(variables)
    ratio = g["r_b"] / g["R_b"]
    inertia = g["J_p"] + g["J_g"] * ratio**2
    t, w = result["time"], result["pinion.w"]
    t_step = load_step["load_step_time"]
    after = t > t_step + 1e-9
    slope_after = np.polyfit(t[after], w[after], 1)[0]
    torque = load_step["motorTorque"] - load_step["loadTorque_after"] * ratio
    # 10 ms holds 25 mesh periods: the fit averages the mesh vibration out to well below 1 %.
    assert slope_after == pytest.approx(torque / inertia, rel=1e-2)
    before = t < t_step - 1e-9
    slope_before = np.polyfit(t[before], w[before], 1)[0]
    assert abs(slope_before) < 1e-2 * abs(torque / inertia)


def test_communication_step_does_not_change_the_solution(runs, load_step, variables):
    """Every step size puts a communication point at the load step, so the inputs are the
    same function of time in all four runs and only the integrator's step sequence
    differs: the forces must agree to within what the tolerance promises.

    Bound: the solver keeps each state's local error below rtol times its scale, b_n for
    the deflections and b_n w_n for their rates. A local deflection error rtol b_n moves
    the mesh force by at most rtol b_n (k_max + c w_n) ~ rtol b_n (K_mn + K_ma)(1 + 2 zeta_m),
    0.09 N at rtol = 1e-6. The controller holds the embedded 4th-order estimate to that;
    the propagated 5th-order solution is typically an order of magnitude more accurate,
    so even summed over the tens of steps within the memory of the mesh mode
    (1 / (zeta_m w_n) = 0.66 ms) the error stays within 10 local tolerances: 0.9 N, 2.5e-4
    of the 3.55 kN static force. A step-dependent input or a restarted, inaccurate
    integration would show as a difference of the order of the mesh-force ripple (kN).
    """
    rtol = load_step["solver_rtol"]
    b_n = start_value(variables, "b_n")
    k_max = start_value(variables, "K_mn") + start_value(variables, "K_ma")
    zeta_m = start_value(variables, "zeta_m")
    bound = 10 * rtol * b_n * k_max * (1 + 2 * zeta_m)

    coarse, _ = runs[1e-3]
    for h in [1e-6, 1e-5, 1e-4]:
        fine, _ = runs[h]
        index = np.searchsorted(fine["time"], coarse["time"] - 1e-12)
        np.testing.assert_allclose(fine["time"][index], coarse["time"], rtol=1e-12, atol=0)
        for name in ["mesh.left.F", "mesh.right.F"]:
            difference = np.max(np.abs(fine[name][index] - coarse[name]))
            assert difference <= bound, f"{name}: h = {h} and 1e-3 differ by {difference:.3g} N (bound {bound:.3g} N)"
