"""`fmpy validate`: the model description against the FMI 2.0 schema and fmpy's rules
(unique, valid names; a complete and consistent ModelStructure; start values; units)."""

import subprocess
import sys

from fmpy.validation import validate_fmu


def test_validate_fmu_reports_no_problems(fmu_path):
    problems = validate_fmu(fmu_path)
    assert len(problems) == 0, "\n".join(problems)


def test_fmpy_cli_validate_exits_with_zero_problems(fmu_path):
    # The CLI's exit status is the number of problems it found.
    run = subprocess.run(
        [sys.executable, "-m", "fmpy", "validate", fmu_path], capture_output=True, text=True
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
    assert not cs.canBeInstantiatedOnlyOncePerProcess
    assert not cs.needsExecutionTool
