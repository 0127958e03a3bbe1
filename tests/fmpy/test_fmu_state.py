"""FMU state through fmpy's FMU2Slave: get/set within one instance, and serialize into
a fresh instance. Continuing from a restored state must be bit-identical."""

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2Error

from conftest import Slave

OUTPUTS = ["mesh.left.F", "mesh.right.F", "mesh.Fz", "pinion.w", "gear.w", "mesh.left.delta", "p[2]", "p[8]"]
STEP = 1e-4
N_STEPS = 50


def run_steps(slave, load_torque):
    """N_STEPS communication steps; the load changes at the first, so the saved torques
    are overridden the same way in every continuation."""
    slave.set("loadTorque", load_torque)
    rows = []
    for _ in range(N_STEPS):
        slave.step(STEP)
        rows.append(slave.get(OUTPUTS))
    return np.array(rows)


@pytest.fixture
def slave_at_5ms(model_description, unzip_dir):
    slave = Slave(model_description, unzip_dir, "state-source")
    for _ in range(50):
        slave.step(STEP)
    yield slave
    slave.free()


def test_get_step_set_step_is_identical(slave_at_5ms):
    slave = slave_at_5ms
    at_save = slave.get(OUTPUTS)
    state = slave.fmu.getFMUstate()
    first = run_steps(slave, 1000.0)
    # The continuation really moved the gear, so identity below is not trivial.
    assert np.max(np.abs(first[:, 0] - at_save[0])) > 1.0

    slave.fmu.setFMUstate(state)
    slave.time = 50 * STEP
    np.testing.assert_array_equal(slave.get(OUTPUTS), at_save)
    second = run_steps(slave, 1000.0)
    np.testing.assert_array_equal(second, first)
    slave.fmu.freeFMUstate(state)


def test_serialized_state_continues_in_a_fresh_instance(slave_at_5ms, model_description, unzip_dir):
    source = slave_at_5ms
    at_save = source.get(OUTPUTS)
    state = source.fmu.getFMUstate()
    serialized = source.fmu.serializeFMUstate(state)
    source.fmu.freeFMUstate(state)
    first = run_steps(source, 1000.0)
    source.free()

    fresh = Slave(model_description, unzip_dir, "state-target")
    try:
        restored = fresh.fmu.deSerializeFMUstate(serialized)
        fresh.fmu.setFMUstate(restored)
        fresh.fmu.freeFMUstate(restored)
        fresh.time = 50 * STEP
        np.testing.assert_array_equal(fresh.get(OUTPUTS), at_save)
        second = run_steps(fresh, 1000.0)
        np.testing.assert_array_equal(second, first)
    finally:
        fresh.free()


def test_truncated_serialized_state_is_refused(slave_at_5ms):
    slave = slave_at_5ms
    state = slave.fmu.getFMUstate()
    serialized = slave.fmu.serializeFMUstate(state)
    slave.fmu.freeFMUstate(state)
    before = slave.get(OUTPUTS)
    with pytest.raises(FMICallException) as refused:
        slave.fmu.deSerializeFMUstate(serialized[: len(serialized) // 2])
    assert refused.value.status == fmi2Error
    # Nothing changed, and the instance still steps.
    np.testing.assert_array_equal(slave.get(OUTPUTS), before)
    slave.step(STEP)
    assert np.all(np.isfinite(slave.get(OUTPUTS)))
