"""examples/sweep_dask.py on a LocalCluster of 2 workers against the Rust sweep.

Four speeds from their own equilibria, through the FMU on Dask and in-process with the
Rust tool (`examples/sweep`, built by `cargo test` beside the FMU): the call sequences are
the same, so the statistics and Poincare deflections must agree to round-off.
"""

import csv
import math
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
SWEEP = ["--param", "speed", "--from", "4000", "--to", "7000", "--points", "4",
         "--first-settle-periods", "60", "--record-periods", "12", "--samples-per-period", "8",
         "--rtol", "1e-6", "--no-figures"]
STATISTICS = ["rms_force_l", "max_force_l", "dynamic_factor_l", "contact_loss_fraction_l",
              "back_side_fraction_l", "rms_force_r", "max_force_r", "dynamic_factor_r",
              "contact_loss_fraction_r", "back_side_fraction_r", "dynamic_factor",
              "simulated_seconds", "value", "speed_rpm"]


def rust_sweep_binary(fmu_path):
    """<target dir>/release/examples/sweep, the target dir being the FMU's."""
    target = Path(fmu_path).resolve().parent.parent
    binary = target / "release" / "examples" / "sweep"
    if not binary.is_file():
        pytest.fail(f"{binary} is missing: build it with `cargo build --release --example sweep` "
                    "(`cargo test --release` builds it)")
    return binary


def read(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def run(command, what):
    result = subprocess.run(command, capture_output=True, text=True, cwd=REPO, timeout=900)
    assert result.returncode == 0, f"{what} failed:\n{result.stdout}\n{result.stderr}"
    return result


@pytest.fixture(scope="module")
def sweeps(fmu_path, work_dir):
    rust_out = work_dir / "sweep-rust"
    dask_out = work_dir / "sweep-dask"
    run([str(rust_sweep_binary(fmu_path)), "--mode", "independent", "--out", str(rust_out)]
        + SWEEP, "the Rust sweep")
    run([sys.executable, str(REPO / "examples" / "sweep_dask.py"), "--fmu", fmu_path,
         "--workers", "2", "--out", str(dask_out)] + SWEEP, "sweep_dask.py")
    return rust_out, dask_out


def test_dask_statistics_equal_the_rust_sweep(sweeps):
    rust_out, dask_out = sweeps
    rust = read(rust_out / "statistics.csv")
    dask = read(dask_out / "statistics.csv")
    assert list(rust[0].keys()) == list(dask[0].keys()), "the same columns"
    assert len(rust) == len(dask) == 4
    for r, d in zip(rust, dask):
        assert (r["sweep"], r["point"], r["parameter"]) == (d["sweep"], d["point"], d["parameter"])
        for column in STATISTICS:
            a, b = float(r[column]), float(d[column])
            assert math.isclose(a, b, rel_tol=1e-12, abs_tol=0.0), (
                f"point {r['point']} ({r['value']} rpm) {column}: Rust {a}, Dask {b}")
    # Four distinct points, and the resonant end of the range really separates the teeth:
    # a comparison of four identical rows would prove nothing.
    assert [float(r["value"]) for r in dask] == [4000.0, 5000.0, 6000.0, 7000.0]
    assert float(dask[0]["contact_loss_fraction_l"]) == 0.0
    assert float(dask[3]["contact_loss_fraction_l"]) > 0.0


def test_dask_poincare_deflections_equal_the_rust_sweep(sweeps):
    rust_out, dask_out = sweeps
    rust = read(rust_out / "poincare.csv")
    dask = read(dask_out / "poincare.csv")
    assert len(rust) == len(dask) == 4 * 12
    for r, d in zip(rust, dask):
        assert (r["point"], r["period"]) == (d["point"], d["period"])
        for column in ("time", "delta_l", "delta_r"):
            a, b = float(r[column]), float(d[column])
            assert math.isclose(a, b, rel_tol=1e-12), f"{column} at {r}: Rust {a}, Dask {b}"
        # The rates pass through zero, so they are compared on the scale of the largest.
        for column in ("delta_dot_l", "delta_dot_r"):
            a, b = float(r[column]), float(d[column])
            scale = max(abs(float(q[column])) for q in rust)
            assert scale > 0.0 and abs(a - b) <= 1e-12 * scale, (
                f"{column} at {r}: Rust {a}, Dask {b}")
