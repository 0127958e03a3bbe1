"""The time (value reference 0) and the six event indicators (500-505) read by
fmi2GetReal (docs/fmi.md, "Variables"): the time is that of the instant the values refer
to, the indicators are exactly what fmi2GetEventIndicators returns, and setting the time
is refused."""

import ctypes

import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Model,
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    calloc,
    free,
)
from fmpy.logging import addLoggerProxy

INDICATORS = list(range(500, 512))
MESSAGES = []


def _logger(environment, instance, status, category, message):
    MESSAGES.append(message.decode())


# fmpy 0.3.32 formats the FMU's messages in one process-wide proxy that calls the logger
# given last: callbacks that live as long as the process, so that no later instance logs
# through a freed Python logger (which crashes the interpreter).
CALLBACKS = fmi2CallbackFunctions()
CALLBACKS.logger = fmi2CallbackLoggerTYPE(_logger)
CALLBACKS.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
CALLBACKS.freeMemory = fmi2CallbackFreeMemoryTYPE(free)


def instance(cls, model_description, unzip_dir, name):
    fmu = cls(
        guid=model_description.guid,
        unzipDirectory=unzip_dir,
        modelIdentifier=model_description.coSimulation.modelIdentifier,
        instanceName=name,
    )
    addLoggerProxy(ctypes.byref(CALLBACKS))
    fmu.instantiate(callbacks=CALLBACKS)
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    return fmu


def test_co_simulation_time_follows_the_steps(model_description, unzip_dir, variables):
    fmu = instance(FMU2Slave, model_description, unzip_dir, "time-cs")
    try:
        assert fmu.getReal([0]) == [0.0]
        fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=2.5e-4)
        assert fmu.getReal([0]) == [2.5e-4]
        g = fmu.getReal(INDICATORS)
        b_n = float(variables["b_n"].start)
        # Per helix delta - b_n and delta + b_n (2 b_n apart), and the push indicator,
        # constant 1 under the default contact law (paper); no bias in Co-Simulation.
        for helix in (0, 3):
            assert g[helix + 1] - g[helix] == pytest.approx(2 * b_n, rel=1e-12)
            assert g[helix + 2] == 1.0
        delta = fmu.getReal([variables["mesh.left.delta"].valueReference])[0]
        assert g[0] == pytest.approx(delta - b_n, rel=1e-12)
        MESSAGES.clear()
        with pytest.raises(FMICallException):
            fmu.setReal([0], [1.0])
        assert MESSAGES == [
            "fmi2SetReal: time (value reference 0) is the independent variable (SetTime in "
            "Model Exchange, the communication point in Co-Simulation): it cannot be set"
        ]
        assert fmu.getReal([0]) == [2.5e-4]
    finally:
        fmu.terminate()
        fmu.freeInstance()


def test_model_exchange_indicators_are_get_event_indicators(model_description, unzip_dir):
    fmu = instance(FMU2Model, model_description, unzip_dir, "time-me")
    try:
        fmu.newDiscreteStates()
        fmu.enterContinuousTimeMode()
        for t in (1e-4, 3.7e-4):
            fmu.setTime(t)
            z = (ctypes.c_double * 12)()
            fmu.getEventIndicators(z, 12)
            assert fmu.getReal(INDICATORS) == list(z)
            assert fmu.getReal([0]) == [t]
        with pytest.raises(FMICallException):
            fmu.setReal([0], [0.5])
    finally:
        fmu.terminate()
        fmu.freeInstance()
