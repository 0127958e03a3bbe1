"""`examples/sweep_dask.py --map` on a LocalCluster of 2 workers against the Rust
operating map (`examples/operating_map`, built by `cargo test` beside the FMU).

A reduced map, 3 speeds x 3 torque levels from their own equilibria, two points per
Dask task (one FMU library, an instance per point): the call sequences
are the same, so every column of operating_map.csv must agree to round-off
(docs/sweeps.md, "The operating map").
"""

import csv
import math
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
MAP = ["--from", "5000", "--to", "7000", "--points", "3", "--torques", "0.5,1,1.5",
       "--first-settle-periods", "60", "--record-periods", "12", "--samples-per-period", "8",
       "--rtol", "1e-6", "--set", "contactLaw=noTension", "--set", "e_a_l=2e-6",
       "--set", "e_a_r=2e-6"]
COLUMNS = ["speed_point", "torque_level", "speed_rpm", "torque_fraction", "motor_torque",
           "kv_max", "separated_fraction", "back_side_fraction", "dynamic_factor_l",
           "dynamic_factor_r", "contact_loss_fraction_l", "contact_loss_fraction_r",
           "rms_force_l", "rms_force_r", "max_force_l", "max_force_r", "simulated_seconds"]


def rust_map_binary(fmu_path):
    """<target dir>/release/examples/operating_map, the target dir being the FMU's."""
    binary = Path(fmu_path).resolve().parent.parent / "release" / "examples" / "operating_map"
    if not binary.is_file():
        pytest.fail(f"{binary} is missing: build it with `cargo build --release --example "
                    "operating_map` (`cargo test --release` builds it)")
    return binary


def read(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def run(command, what):
    result = subprocess.run(command, capture_output=True, text=True, cwd=REPO, timeout=900)
    assert result.returncode == 0, f"{what} failed:\n{result.stdout}\n{result.stderr}"
    return result


@pytest.fixture(scope="module")
def maps(fmu_path, work_dir):
    rust_out = work_dir / "operating-map-rust"
    dask_out = work_dir / "operating-map-dask"
    run([str(rust_map_binary(fmu_path)), "--out", str(rust_out)] + MAP, "the Rust map")
    # Two points per task: the second instance of a task's FMU must equal a fresh one.
    run([sys.executable, str(REPO / "examples" / "sweep_dask.py"), "--fmu", fmu_path, "--map",
         "--workers", "2", "--chunk", "2", "--out", str(dask_out)] + MAP, "sweep_dask.py --map")
    return rust_out, dask_out


def test_dask_operating_map_equals_the_rust_map(maps):
    rust_out, dask_out = maps
    rust = read(rust_out / "operating_map.csv")
    dask = read(dask_out / "operating_map.csv")
    assert list(rust[0].keys()) == list(dask[0].keys()) == COLUMNS
    assert len(rust) == len(dask) == 9
    for r, d in zip(rust, dask):
        for column in COLUMNS:
            a, b = float(r[column]), float(d[column])
            assert math.isclose(a, b, rel_tol=1e-12, abs_tol=0.0), (
                f"{r['speed_rpm']} rpm, torque {r['torque_fraction']}: {column}: Rust {a}, "
                f"Dask {b}")


def test_the_operating_map_covers_the_grid_with_distinct_points(maps):
    _, dask_out = maps
    rows = read(dask_out / "operating_map.csv")
    # Torque level by torque level, speeds ascending; the torque 0.5, 1, 1.5 x 300 N m.
    cells = [(int(r["torque_level"]), int(r["speed_point"])) for r in rows]
    assert cells == [(level, k) for level in range(3) for k in range(3)]
    assert [float(r["speed_rpm"]) for r in rows[:3]] == pytest.approx([5000, 6000, 7000],
                                                                      rel=1e-14)
    assert [float(r["motor_torque"]) for r in rows[::3]] == [150.0, 300.0, 450.0]
    assert [float(r["torque_fraction"]) for r in rows[::3]] == [0.5, 1.0, 1.5]
    # The load follows the motor: the static force, max F / K_v, scales with the torque.
    static = [float(r["max_force_l"]) / float(r["dynamic_factor_l"]) for r in rows[2::3]]
    assert static[1] / static[0] == pytest.approx(2.0, rel=1e-9)
    assert static[2] / static[0] == pytest.approx(3.0, rel=1e-9)
    # Neither a table of equal rows nor one without contact loss.
    assert len({r["kv_max"] for r in rows}) == 9
    assert all(float(r["kv_max"]) > 1.0 for r in rows)
    assert any(float(r["separated_fraction"]) > 0.0 for r in rows)
    assert any(float(r["separated_fraction"]) == 0.0 for r in rows)
