"""The dependencies of every output, as the descriptions declare them (docs/fmi.md,
"Dependencies"), checked numerically through the packaged binaries: one input changed at a
time without advancing the time, every output read again. An output declared independent
of that input stays bit-identical; one declared dependent changes. In Model Exchange at the
same time and state, in Co-Simulation between steps; the time itself is checked the same
way in Model Exchange (the state kept, only the time set anew)."""

import ctypes
import math
import struct
import zipfile
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Model, FMU2Slave
from fmpy.fmi3 import FMU3Model, FMU3Slave

COMPANIONS = ("DrivetrainMotor.fmu", "DrivetrainLoad.fmu")


def declared(path):
    """{output name: [names it depends on]} and the kinds, read from the XML itself (fmpy
    reads a missing list and an empty one alike)."""
    with zipfile.ZipFile(path) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    fmi3 = root.get("fmiVersion").startswith("3")
    variables = list(root.find("ModelVariables"))
    if fmi3:
        by_key = {v.get("valueReference"): v.get("name") for v in variables}
        unknowns = root.find("ModelStructure").findall("Output")
        key = "valueReference"
    else:
        by_key = {str(i + 1): v.get("name") for i, v in enumerate(variables)}
        unknowns = root.find("ModelStructure").find("Outputs").findall("Unknown")
        key = "index"
    out = {}
    for u in unknowns:
        deps = u.get("dependencies")
        kinds = u.get("dependenciesKind")
        assert deps is not None, f"{path}: output {by_key[u.get(key)]} declares no dependencies"
        assert kinds is not None, f"{path}: output {by_key[u.get(key)]} declares no dependenciesKind"
        names = [by_key[d] for d in deps.split()]
        assert kinds.split() == ["dependent"] * len(names)
        out[by_key[u.get(key)]] = names
    return out


def companion_paths(fmu_path):
    return [str(Path(fmu_path).parent / name) for name in COMPANIONS]


def test_every_output_declares_its_dependencies(fmu_path, fmu3_path, model_description):
    gear = declared(fmu_path)
    state_names = {u.variable.derivative.name for u in model_description.derivatives}
    assert len(state_names) == 24
    assert len(gear) == 70
    inputs = {v.name for v in model_description.modelVariables if v.causality == "input"}
    for name, deps in gear.items():
        # The state (every state: the safe over-statement), the time for the mesh
        # quantities that the mesh phase or the transmission error take, and no input but
        # the motor torque of the dynamic factors (F_st at the present torque).
        # The efficiency 1 - P_f / (T_p w_p) takes T_p too (at an instant in Model Exchange).
        fed = {"motorTorque"} if name.endswith(".Kv") or name == "mesh.efficiency" else set()
        assert inputs & set(deps) == fed, f"{name} declares the feedthrough {inputs & set(deps)}"
        assert set(deps) - {"time"} - fed == state_names, name
        # The friction's reactions move with the contact lines, as the mesh quantities.
        timed = (name.startswith("mesh.") and not name.endswith((".contact", ".dte"))) or name.endswith(".Fx")
        assert ("time" in deps) == timed, name
    # The FMI 3.0 archive declares the same, by value reference.
    assert declared(fmu3_path) == gear
    motor, load = (declared(p) for p in companion_paths(fmu_path))
    assert motor["shaft.tau"] == ["pinion.w"]
    assert all(d == [] for n, d in motor.items() if n != "shaft.tau")
    assert load["shaft.tau"] == ["gear.w"]
    assert load["drag.tau"] == ["time"]
    assert all(d == [] for n, d in load.items() if n not in ("shaft.tau", "drag.tau"))


def bits(values):
    return [struct.pack("<d", float(v)) for v in values]


class Reader:
    """Every output of one instance and its inputs, by name, FMI 2.0 or 3.0."""

    def __init__(self, md, fmu):
        self.fmu = fmu
        self.fmi3 = md.fmiVersion.startswith("3")
        self.outputs = [v for v in md.modelVariables if v.causality == "output"]
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.inputs = [v.name for v in md.modelVariables if v.causality == "input"]

    def read(self):
        values = []
        for v in self.outputs:
            if v.type in ("Real", "Float64"):
                get = self.fmu.getFloat64 if self.fmi3 else self.fmu.getReal
            else:
                get = self.fmu.getInt32 if self.fmi3 else self.fmu.getInteger
            values.append(get([v.valueReference])[0])
        return dict(zip((v.name for v in self.outputs), bits(values)))

    def get_input(self, name):
        return (self.fmu.getFloat64 if self.fmi3 else self.fmu.getReal)([self.vr[name]])[0]

    def set_input(self, name, value):
        (self.fmu.setFloat64 if self.fmi3 else self.fmu.setReal)([self.vr[name]], [value])


def check_inputs(reader, deps, label, step_means=()):
    """Each input changed alone and set back: the outputs as declared; returns the pairs.
    `step_means`: outputs that are means over the last communication step (Co-Simulation's
    mesh.efficiency): declared on the input for Model Exchange, where it is instantaneous,
    they keep their value until the next step."""
    base = reader.read()
    pairs = 0
    for name in reader.inputs:
        original = reader.get_input(name)
        reader.set_input(name, 1.25 * original + 7.0)
        changed = reader.read()
        for out, value in changed.items():
            if out in step_means:
                assert value == base[out], f"{label}: {out}, a mean over the last step, changed with {name}"
            elif name in deps[out]:
                assert value != base[out], f"{label}: {out} is declared on {name} but did not change"
            else:
                assert value == base[out], f"{label}: {out} changed with {name}, declared independent"
            pairs += 1
        reader.set_input(name, original)
        assert reader.read() == base, f"{label}: setting {name} back did not restore the outputs"
    print(f"{label}: {pairs} output-input pairs checked")
    return pairs


def slave(path, md, name, start=None, start_ints=None):
    cls = FMU3Slave if md.fmiVersion.startswith("3") else FMU2Slave
    fmu = cls(guid=md.guid, unzipDirectory=extract(path), modelIdentifier=md.coSimulation.modelIdentifier,
              instanceName=name)
    fmu.instantiate()
    if cls is FMU2Slave:
        fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    for vr, value in (start or {}).items():
        (fmu.setFloat64 if cls is FMU3Slave else fmu.setReal)([vr], [value])
    for vr, value in (start_ints or {}).items():
        (fmu.setInt64 if cls is FMU3Slave else fmu.setInteger)([vr], [value])
    fmu.exitInitializationMode()
    return fmu


@pytest.mark.parametrize("archive", ["fmi2", "fmi3", "motor", "load"])
def test_co_simulation_outputs_follow_their_declared_inputs(archive, fmu_path, fmu3_path):
    path = {"fmi2": fmu_path, "fmi3": fmu3_path}.get(archive) or companion_paths(fmu_path)[archive == "load"]
    md = read_model_description(path)
    deps = declared(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    # The gear at contact-loss speed, so that the forces move between the steps, with
    # constant friction (2), so that its outputs move too.
    start = {vr["speed"]: 6700 * math.pi / 30} if "speed" in vr else {}
    ints = {vr["frictionLaw"]: 2} if "frictionLaw" in vr else {}
    fmu = slave(path, md, f"deps-{archive}", start, ints)
    try:
        reader = Reader(md, fmu)
        t, h = 0.0, 1e-4
        for _ in range(20):
            fmu.doStep(t, h) if archive == "fmi3" else fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            t += h
        pairs = check_inputs(reader, deps, f"{archive} CS", step_means={"mesh.efficiency"})
        assert pairs == len(reader.outputs) * len(reader.inputs)
        # The companions' shaft torque feeds its received speed through: the one pair that
        # must change.
        if archive in ("motor", "load"):
            assert sum(len([d for d in v if d != "time"]) for v in deps.values()) == 1
    finally:
        fmu.terminate()
        fmu.freeInstance()


def model(path, md, name, start_ints):
    fmi3 = md.fmiVersion.startswith("3")
    cls = FMU3Model if fmi3 else FMU2Model
    fmu = cls(guid=md.guid, unzipDirectory=extract(path), modelIdentifier=md.modelExchange.modelIdentifier,
              instanceName=name)
    fmu.instantiate()
    if not fmi3:
        fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    vr = {v.name: v.valueReference for v in md.modelVariables}
    for n, value in start_ints.items():
        if fmi3:
            fmu.setInt64([vr[n]], [value])
        else:
            fmu.setInteger([vr[n]], [value])
    for n, value in {"e_a_l": 4e-6, "e_a_r": 3e-6, "speed": 6700 * math.pi / 30}.items():
        (fmu.setFloat64 if fmi3 else fmu.setReal)([vr[n]], [value])
    fmu.exitInitializationMode()
    if fmi3:
        while fmu.updateDiscreteStates()[0]:
            pass
    else:
        while fmu.newDiscreteStates()[0]:
            pass
    fmu.enterContinuousTimeMode()
    return fmu


@pytest.mark.parametrize("archive", ["fmi2", "fmi3"])
def test_model_exchange_outputs_follow_their_declared_inputs_and_time(archive, fmu_path, fmu3_path):
    path = fmu_path if archive == "fmi2" else fmu3_path
    md = read_model_description(path)
    deps = declared(path)
    # meshPhase = time (2) with a transmission error, so that the time enters the mesh;
    # constant friction (2), so that its outputs take the time and the motor torque.
    fmu = model(path, md, f"deps-me-{archive}", {"meshPhase": 2, "frictionLaw": 2})
    try:
        reader = Reader(md, fmu)
        n = 24
        x = np.zeros(n)
        fmu.getContinuousStates(x.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), n)
        # A state off the equilibrium, a little later than the start.
        x[12:] += np.linspace(-1e-3, 1e-3, 12)
        fmu.setTime(3.3e-4)
        fmu.setContinuousStates(x.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), n)
        pairs = check_inputs(reader, deps, f"{archive} ME")
        assert pairs == 70 * 2
        base = reader.read()
        fmu.setTime(3.7e-4)
        moved = reader.read()
        timed = 0
        for out, value in moved.items():
            if "time" in deps[out]:
                assert value != base[out], f"{out} is declared on the time but did not change"
                timed += 1
            else:
                assert value == base[out], f"{out} changed with the time, declared independent"
        # 16 mesh quantities, the 8 of the helices' friction, the loss, the efficiency and
        # the 4 reactions to the friction force.
        assert timed == 16 + 8 + 2 + 4
        print(f"{archive} ME: {len(moved)} outputs checked against the time, {timed} declared on it")
    finally:
        fmu.terminate()
        fmu.freeInstance()

