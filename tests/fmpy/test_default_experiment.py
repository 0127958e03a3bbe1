"""`fmpy.simulate_fmu(fmu)` with nothing but the FMU's DefaultExperiment."""

import numpy as np
import pytest
from fmpy import simulate_fmu


def test_default_experiment_runs_with_finite_outputs(fmu_path, model_description):
    experiment = model_description.defaultExperiment
    assert experiment is not None
    assert experiment.stopTime is not None and experiment.stepSize is not None
    start, stop = float(experiment.startTime), float(experiment.stopTime)

    result = simulate_fmu(fmu_path)

    assert result["time"][0] == start
    assert result["time"][-1] == pytest.approx(stop, rel=1e-12)
    outputs = [v.name for v in model_description.modelVariables if v.causality == "output"]
    assert set(outputs) <= set(result.dtype.names)
    for name in outputs:
        assert np.all(np.isfinite(result[name])), name

    # Balanced torques (300 N m and 900 N m = 300 N m x R_b / r_b): in steady rolling the
    # pinion's mean torque balance holds, so each helix carries on average its static
    # force F_st and the mean dynamic factor is 1.
    second_half = result["time"] >= start + 0.5 * (stop - start)
    for side in ["left", "right"]:
        kv = result[f"mesh.{side}.Kv"][second_half]
        assert np.mean(kv) == pytest.approx(1.0, abs=1e-2), side
        # The stiffness ripple K_ma / K_mn = 1/3 excites the mesh below its resonance
        # (w_h / w_n = 0.725, linear amplification 1 / (1 - 0.725^2) = 2.1): a force ripple
        # of about 2 x 2.1 / 3 = 1.4 F_st peak to peak.
        ripple = np.max(kv) - np.min(kv)
        assert 1.0 < ripple < 2.0, side
