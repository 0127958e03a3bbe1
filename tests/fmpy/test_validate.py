"""`fmpy validate`: the model descriptions of both archives against their schemas (FMI 2.0,
FMI 3.0) and fmpy's rules (unique, valid names; a complete and consistent ModelStructure;
start values; units; FMI 3.0: exactly one independent variable), and the FMI 3.0
description against the FMI 2.0 one (docs/fmi.md, "FMI 3.0")."""

import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile

import pytest
from fmpy.validation import validate_fmu

INDICATORS = [
    f"event.{side}.{kind}" for side in ("left", "right") for kind in ("driveGap", "backGap", "push")
] + [f"event.{side}.{kind}" for side in ("left", "right") for kind in ("entry", "exit", "pitch")]
FMI3_TYPES = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean", "Enumeration": "Enumeration"}


@pytest.fixture(params=["fmi2", "fmi3"])
def any_fmu_path(request, fmu_path, fmu3_path):
    return fmu_path if request.param == "fmi2" else fmu3_path


def test_validate_fmu_reports_no_problems(any_fmu_path):
    problems = validate_fmu(any_fmu_path)
    assert len(problems) == 0, "\n".join(problems)


def test_fmpy_cli_validate_exits_with_zero_problems(any_fmu_path):
    # The CLI's exit status is the number of problems it found.
    run = subprocess.run(
        [sys.executable, "-m", "fmpy", "validate", any_fmu_path], capture_output=True, text=True
    )
    assert run.returncode == 0, run.stdout + run.stderr
    assert "No problems found." in run.stdout


def test_capabilities_as_specified(model_description):
    cs = model_description.coSimulation
    assert cs.modelIdentifier == "DoubleHelicalGear"
    assert cs.canHandleVariableCommunicationStepSize
    assert cs.canGetAndSetFMUstate
    assert cs.canSerializeFMUstate
    assert cs.canInterpolateInputs
    # fmi2GetRealOutputDerivatives: first derivatives of the Real outputs (docs/fmi.md).
    assert cs.maxOutputDerivativeOrder == 1
    assert not cs.canBeInstantiatedOnlyOncePerProcess
    assert not cs.needsExecutionTool


def _interfaces(fmu3_path):
    """The FMI 3.0 interface elements' attributes, exactly as written."""
    with zipfile.ZipFile(fmu3_path) as archive:
        root = ET.fromstring(archive.read("modelDescription.xml"))
    return root, {element.tag: element.attrib for element in root if element.tag in ("ModelExchange", "CoSimulation")}


COMMON_FLAGS = {
    "modelIdentifier": "DoubleHelicalGear",
    "needsExecutionTool": "false",
    "canBeInstantiatedOnlyOncePerProcess": "false",
    "canGetAndSetFMUState": "true",
    "canSerializeFMUState": "true",
    "providesDirectionalDerivatives": "false",
    "providesAdjointDerivatives": "false",
    "providesPerElementDependencies": "false",
}


def test_fmi3_interfaces_carry_exactly_the_documented_flags(fmu3_path):
    root, interfaces = _interfaces(fmu3_path)
    assert root.get("fmiVersion") == "3.0"
    assert root.get("variableNamingConvention") == "structured"
    assert interfaces["ModelExchange"] == {
        **COMMON_FLAGS,
        "needsCompletedIntegratorStep": "true",
        "providesEvaluateDiscreteStates": "false",
    }
    assert interfaces["CoSimulation"] == {
        **COMMON_FLAGS,
        "canHandleVariableCommunicationStepSize": "true",
        "maxOutputDerivativeOrder": "1",
        "providesIntermediateUpdate": "true",
        "mightReturnEarlyFromDoStep": "true",
        "canReturnEarlyAfterIntermediateUpdate": "true",
        "hasEventMode": "true",
        "providesEvaluateDiscreteStates": "false",
    }


def test_fmpy_reads_the_fmi3_interfaces(model_description3, model_description):
    md = model_description3
    assert md.fmiVersion == "3.0"
    # instantiationToken: a {uuid} of its own, not the FMI 2.0 GUID.
    assert len(md.guid) == 38 and md.guid.startswith("{") and md.guid != model_description.guid
    me, cs = md.modelExchange, md.coSimulation
    assert me.modelIdentifier == cs.modelIdentifier == "DoubleHelicalGear"
    assert me.needsCompletedIntegratorStep and not me.providesEvaluateDiscreteStates
    assert cs.canHandleVariableCommunicationStepSize and cs.hasEventMode
    assert cs.providesIntermediateUpdate and cs.mightReturnEarlyFromDoStep
    assert cs.canReturnEarlyAfterIntermediateUpdate and cs.maxOutputDerivativeOrder == 1
    for interface in (me, cs):
        assert interface.canGetAndSetFMUstate and interface.canSerializeFMUstate
        assert not interface.canBeInstantiatedOnlyOncePerProcess
        # (fmpy 0.3.32 does not read FMI 3.0's providesDirectionalDerivatives: the test
        # of the written flags above checks it.)
        assert not interface.providesAdjointDerivatives


def test_fmi3_states_and_event_indicators(model_description3, model_description):
    md = model_description3
    assert md.numberOfContinuousStates == 24 and len(md.derivatives) == 24
    states3 = [u.variable.derivative.name for u in md.derivatives]
    states2 = [u.variable.derivative.name for u in model_description.derivatives]
    assert states3 == states2 and states3[0] == "state.pinion.left.y"
    assert md.numberOfEventIndicators == 12
    assert [u.variable.name for u in md.eventIndicators] == INDICATORS
    assert [u.variable.valueReference for u in md.eventIndicators] == list(range(500, 512))
    # The same twelve (the contact modes', then the spur friction's) are the FMI 2.0
    # archive's locals, numberOfEventIndicators = 12.
    assert model_description.numberOfEventIndicators == 12
    locals2 = {v.name: v for v in model_description.modelVariables if v.causality == "local"}
    assert all(locals2[name].valueReference == 500 + k for k, name in enumerate(INDICATORS))


@pytest.mark.parametrize("which", ["fmi2", "fmi3"])
def test_time_is_the_one_independent_variable(which, model_description, model_description3):
    md = model_description if which == "fmi2" else model_description3
    independent = [v for v in md.modelVariables if v.causality == "independent"]
    assert [v.name for v in independent] == ["time"]
    time = independent[0]
    assert time.valueReference == 0 and time.variability == "continuous"
    assert time.start is None and time.initial is None and time.unit == "s"


def test_fmi3_variables_are_the_fmi2_variables(model_description3, model_description):
    v2, v3 = model_description.modelVariables, model_description3.modelVariables
    assert [v.name for v in v3] == [v.name for v in v2]
    for a, b in zip(v2, v3):
        assert b.type == FMI3_TYPES[a.type], a.name
        for key in ("valueReference", "causality", "variability", "initial", "unit", "displayUnit", "min", "max", "description"):
            assert getattr(b, key) == getattr(a, key), f"{a.name}: {key}"
        assert (b.start is None) == (a.start is None) and str(b.start) == str(a.start), a.name
        assert (b.declaredType and b.declaredType.name) == (a.declaredType and a.declaredType.name), a.name
        # FMI 3.0 `derivative` is a value reference, FMI 2.0's an index: the same state.
        assert (b.derivative and b.derivative.name) == (a.derivative and a.derivative.name), a.name


def test_fmi3_structure_is_the_fmi2_structure(model_description3, model_description):
    def names(unknowns):
        return {
            u.variable.name: None if u.dependencies is None else sorted(d.name for d in u.dependencies)
            for u in unknowns
        }

    md2, md3 = model_description, model_description3
    assert names(md3.outputs) == names(md2.outputs)
    assert names(md3.derivatives) == names(md2.derivatives)
    assert names(md3.initialUnknowns) == names(md2.initialUnknowns)
    # A rotation's rate depends on its body's torque, by value reference in FMI 3.0.
    pinion = names(md3.derivatives)["der(state.pinion.left.thDot)"]
    assert "motorTorque" in pinion and "loadTorque" not in pinion
    # The event indicators are no initial unknowns (fmpy's rule; docs/fmi.md, "FMI 3.0").
    assert not set(INDICATORS) & set(names(md3.initialUnknowns))


def test_log_categories_name_no_fmi2_status(model_description3):
    descriptions = [c.description for c in model_description3.logCategories]
    assert len(descriptions) == 4 and all("fmi2" not in d for d in descriptions)
