"""Sliding friction at the teeth (docs/model.md section 12) through fmpy: Model Exchange
(CVode, with the friction's indicators of a spur gear as its events) against
Co-Simulation, the two FMI versions alike, and the refused inputs."""

import math

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.simulation import instantiate_fmu

STOP = 0.01
INTERVAL = 1e-5
RTOL = 1e-9
OUTPUTS = ["mesh.left.F", "mesh.right.F", "mesh.left.Kv", "mesh.left.Tfp", "mesh.left.Tfg",
           "mesh.lossPower", "mesh.efficiency"]

CASES = [
    ("helical 6700 rpm constant", {"speed": 6700 * math.pi / 30, "frictionLaw": 2}),
    ("helical 5000 rpm iso14179", {"frictionLaw": 3}),
    ("spur 5000 rpm constant", {"beta": 0.0, "frictionLaw": 2}),
]


def run(path, model_description, fmi_type, start_values):
    values = dict(start_values)
    if fmi_type == "CoSimulation":
        values["solver.rtol"] = RTOL
    return simulate_fmu(path, model_description=model_description, fmi_type=fmi_type,
                        solver="CVode", relative_tolerance=RTOL, stop_time=STOP,
                        output_interval=INTERVAL, record_events=False, start_values=values,
                        output=OUTPUTS)


@pytest.mark.parametrize("name, start_values", CASES, ids=[c[0] for c in CASES])
def test_model_exchange_matches_co_simulation_with_friction(unzip_dir, model_description, name, start_values):
    me = run(unzip_dir, model_description, "ModelExchange", start_values)
    cs = run(unzip_dir, model_description, "CoSimulation", start_values)
    loaded = np.abs(cs["mesh.left.Kv"]) > 0.1
    f_st = float(np.median(cs["mesh.left.F"][loaded] / cs["mesh.left.Kv"][loaded]))
    force = max(float(np.max(np.abs(me[f] - cs[f]))) / f_st for f in ("mesh.left.F", "mesh.right.F"))
    # The friction torques against their own scale, mu F_st times the pitch radius.
    scale = float(np.max(np.abs(cs["mesh.left.Tfg"])))
    torque = max(float(np.max(np.abs(me[f] - cs[f]))) / scale for f in ("mesh.left.Tfp", "mesh.left.Tfg"))
    loss = float(np.mean(cs["mesh.lossPower"]))
    print(f"{name}: |F_ME - F_CS| <= {force:.2e} F_st, |T_f,ME - T_f,CS| <= {torque:.2e} of the "
          f"largest T_fg ({scale:.3f} N m), mean loss {loss:.1f} W, CS efficiency at the end "
          f"{cs['mesh.efficiency'][-1]:.6f}")
    assert force <= 2e-3, f"{name}: {force:.3e} F_st"
    assert torque <= 2e-3, f"{name}: {torque:.3e}"
    assert loss > 100.0
    assert 0.98 < cs["mesh.efficiency"][-1] < 1.0


def test_both_fmi_versions_report_the_same_efficiency(fmu_path, fmu3_path, model_description, model_description3):
    def series(path, md):
        return simulate_fmu(path, model_description=md, fmi_type="CoSimulation", stop_time=0.005,
                            output_interval=1e-4, start_values={"frictionLaw": 2, "beta": 0.0},
                            output=["mesh.efficiency", "mesh.left.Tfp"])
    two, three = series(fmu_path, model_description), series(fmu3_path, model_description3)
    for name in ("mesh.efficiency", "mesh.left.Tfp"):
        assert two[name].tobytes() == three[name].tobytes(), name
    assert np.all(two["mesh.efficiency"][1:] < 1.0)


@pytest.mark.parametrize("name, value", [("mu", -0.01), ("mu", float("nan")), ("oilViscosity", -1e-3),
                                          ("roughness", float("inf")), ("lubricantFactor", -1.0)])
def test_bad_friction_inputs_are_refused_by_name(unzip_dir, model_description, name, value):
    messages = []

    def logger(environment, instance, status, category, message):
        messages.append(message.decode())

    fmu = instantiate_fmu(unzip_dir, model_description, "CoSimulation", logger=logger)
    vr = {v.name: v.valueReference for v in model_description.modelVariables}
    try:
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.setInteger([vr["frictionLaw"]], [2])
        try:
            fmu.setReal([vr[name]], [value])
        except FMICallException:
            # A non-finite value is refused at once.
            assert any(name in m for m in messages), messages
            return
        with pytest.raises(FMICallException):
            fmu.exitInitializationMode()
        assert any(f"parameter {name}" in m for m in messages), messages
    finally:
        fmu.freeInstance()
