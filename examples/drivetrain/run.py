"""The drivetrain SSP in libcosim and in ecos, checked against the monolithic reference.

    python examples/drivetrain/run.py [--step 2e-6] [--duration 0.2] [--masters libcosim,ecos]
                                      [--out results/drivetrain] [--fmu-dir target/fmu]
                                      [--reference-bin target/release/examples/drivetrain_reference]

Builds DoubleHelicalGearDrivetrain.ssp into --out from system.toml at --step
(build_ssp.py), runs it unmodified in each master (masters.py, one process each), runs
the monolithic reference (`cargo run --release --example drivetrain_reference`, or the
binary given), and writes to --out: <master>.csv, reference.csv, comparison.json (each
master's errors against the reference, the tolerance and whether it holds) and
drivetrain_masters.png (speeds, shaft torques and mesh forces against time: the run-up
from 1000 rpm and the load step at 0.1 s). Exits 1 when a master misses the tolerance.

The tolerance (docs/drivetrain.md, "Masters against the reference"): the explicit
coupling's error is first order in the communication step h; the coupling study
(examples/drivetrain_coupling.rs) measures its constants for this system. A master
passes when its errors stay within twice the study's first-order error at h.
"""

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
sys.path.insert(0, str(HERE))
import build_ssp  # noqa: E402

# First-order error constants of the explicit coupling (docs/drivetrain.md, table of
# "Coupling error against communication step": the largest error / h from 1e-6 s to
# 1e-5 s, where the error is linear in h): error <= C * h.
SPEED_ERROR_PER_STEP = 190.0  # relative speed error per second of step
MEAN_FORCE_ERROR_PER_STEP = 380.0  # mean mesh-force error in F_st per second of step
MARGIN = 2.0
# The window of the mean mesh force (s): several mesh periods at the run-up's speeds.
WINDOW = 0.01
SPEEDS = ["motor.w", "pinion.w", "gear.w", "load.w"]


def tolerance(step):
    return {
        "speed_rel": MARGIN * SPEED_ERROR_PER_STEP * step,
        "mean_mesh_force_per_F_st": MARGIN * MEAN_FORCE_ERROR_PER_STEP * step,
    }


def read_csv(path):
    data = np.genfromtxt(path, delimiter=",", names=True, deletechars="")
    return {name: np.atleast_1d(data[name]) for name in data.dtype.names}


def run_master(master, ssp, step, duration, sample, out):
    """The master in its own process (and its own TMPDIR, which ecos litters)."""
    with tempfile.TemporaryDirectory(prefix=f"drivetrain-{master}-") as tmp:
        env = dict(os.environ, TMPDIR=tmp)
        command = [sys.executable, str(HERE / "masters.py"), master, str(ssp), repr(step), repr(duration),
                   repr(sample), str(out)]
        result = subprocess.run(command, env=env, capture_output=True, text=True)
    if result.returncode != 0:
        raise SystemExit(f"{master} failed (exit {result.returncode}):\n{result.stderr[-4000:]}")
    return read_csv(out)


def reference_command(binary):
    """The given binary, else cargo (which builds the example when needed), else the one a
    `cargo build --release --examples` left in target/; without any of them, say what to do."""
    if binary:
        if not Path(binary).is_file():
            raise SystemExit(f"--reference-bin {binary}: no such file")
        return [str(binary)]
    if shutil.which("cargo"):
        return ["cargo", "run", "--quiet", "--release", "--example", "drivetrain_reference", "--"]
    built = REPO / "target" / "release" / "examples" / "drivetrain_reference"
    if built.is_file():
        return [str(built)]
    raise SystemExit(
        "the monolithic reference is a Rust example and cargo is not on the PATH: install Rust "
        "(https://rustup.rs) and run again, or pass --reference-bin PATH to a drivetrain_reference "
        "built elsewhere (`cargo build --release --examples` writes target/release/examples/drivetrain_reference)"
    )


def run_reference(binary, out, duration, sample):
    args = ["--out", str(out), "--duration", repr(duration), "--sample", repr(sample)]
    command = [*reference_command(binary), *args]
    result = subprocess.run(command, cwd=REPO, capture_output=True, text=True)
    if result.returncode != 0:
        raise SystemExit(f"the reference failed:\n{result.stderr[-4000:]}")
    with open(Path(out) / "summary.json") as f:
        return read_csv(Path(out) / "reference.csv"), json.load(f)


def compare(master, reference, f_st, step, window=WINDOW):
    """Errors at the instants both have (the master's sample times on the reference's
    grid), as the coupling study measures them."""
    index = np.searchsorted(reference["time"], master["time"] - 0.25 * step)
    index = np.minimum(index, len(reference["time"]) - 1)
    same = np.abs(reference["time"][index] - master["time"]) < 0.25 * step
    if not same.all():
        raise SystemExit(f"master sample times off the reference's grid, e.g. {master['time'][~same][:3]}")
    ref = {k: v[index] for k, v in reference.items()}
    speed = max(float(np.max(np.abs(master[c] / ref[c] - 1))) for c in SPEEDS)
    force = 0.5 * (master["mesh.left.F"] + master["mesh.right.F"] - ref["mesh.left.F"] - ref["mesh.right.F"])
    dt = np.median(np.diff(master["time"])) if len(master["time"]) > 1 else window
    per = max(1, int(round(window / dt)))
    n = len(force) // per * per
    mean = np.abs(force[:n].reshape(-1, per).mean(axis=1)) / f_st if n else np.abs(force) / f_st
    torque = max(float(np.max(np.abs(master[c] - ref[c]))) for c in ("motorTorque", "loadTorque"))
    return {
        "max_speed_error_rel": speed,
        "max_mean_mesh_force_error_per_F_st": float(np.max(mean)),
        "max_mesh_force_error_per_F_st": float(np.max(np.abs(force)) / f_st),
        "max_shaft_torque_error_Nm": torque,
        "samples": int(len(force)),
    }


def plot(results, reference, out):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 1, figsize=(9, 10), sharex=True)
    styles = {"reference": dict(color="k", lw=1.6), "libcosim": dict(color="tab:blue", lw=0.9, ls="--"),
              "ecos": dict(color="tab:orange", lw=0.9, ls=":")}
    for name, data in [("reference", reference), *results.items()]:
        style = styles.get(name, {})
        for column, label in [("motor.w", "motor"), ("pinion.w", "pinion"), ("load.w", "load x 3")]:
            scale = 3.0 if column == "load.w" else 1.0
            axes[0].plot(data["time"], data[column] * scale * 30 / np.pi, label=f"{label} ({name})", **style)
        axes[1].plot(data["time"], data["motorTorque"], label=f"motor shaft ({name})", **style)
        axes[1].plot(data["time"], data["loadTorque"] / 3, label=f"load shaft / 3 ({name})", **style)
        axes[2].plot(data["time"], data["mesh.left.F"] * 1e-3, label=f"left helix ({name})", **style)
    axes[0].set_ylabel("speed (rpm)")
    axes[1].set_ylabel("shaft torque (N m)")
    axes[2].set_ylabel("mesh force F_l (kN)")
    axes[2].set_xlabel("time (s)")
    for ax in axes:
        ax.axvline(0.1, color="grey", lw=0.6)
        ax.legend(fontsize="x-small", ncol=3)
    fig.suptitle("Drivetrain SSP: run-up from 1000 rpm, load step at 0.1 s; masters against the monolithic reference")
    fig.tight_layout()
    fig.savefig(out / "drivetrain_masters.png", dpi=110)
    plt.close(fig)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    system = build_ssp.read_system()
    parser.add_argument("--step", type=float, default=system["step"], help="communication step (s)")
    parser.add_argument("--duration", type=float, default=system["stop"], help="simulated time (s)")
    parser.add_argument("--sample", type=float, default=1e-4, help="sampling interval of the outputs (s)")
    parser.add_argument("--masters", default="libcosim,ecos")
    parser.add_argument("--out", default=str(REPO / "results" / "drivetrain"))
    parser.add_argument("--fmu-dir", default=str(REPO / "target" / "fmu"))
    parser.add_argument("--reference-bin", default=None, help="the drivetrain_reference example's binary")
    parser.add_argument("--no-plot", action="store_true")
    args = parser.parse_args(argv)
    if not (args.step > 0 and args.duration > 0 and args.sample >= args.step):
        parser.error("--step and --duration must be > 0 and --sample >= --step")
    ratio = args.sample / args.step
    if abs(ratio - round(ratio)) > 1e-9 * ratio:
        parser.error("--sample must be a whole number of steps")
    masters = [m for m in args.masters.split(",") if m]
    if not set(masters) <= {"libcosim", "ecos"}:
        parser.error("--masters: libcosim, ecos")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    ssp, _ = build_ssp.build(args.fmu_dir, out / "DoubleHelicalGearDrivetrain.ssp", args.step)
    reference, summary = run_reference(args.reference_bin, out, args.duration, args.sample)
    f_st = summary["f_st_N"]
    results, report = {}, {"step_s": args.step, "duration_s": args.duration, "f_st_N": f_st,
                           "tolerance": tolerance(args.step), "masters": {}}
    for master in masters:
        results[master] = run_master(master, ssp, args.step, args.duration, args.sample, out / f"{master}.csv")
        errors = compare(results[master], reference, f_st, args.step)
        tol = report["tolerance"]
        errors["within_tolerance"] = bool(errors["max_speed_error_rel"] <= tol["speed_rel"]
                                          and errors["max_mean_mesh_force_error_per_F_st"] <= tol["mean_mesh_force_per_F_st"])
        report["masters"][master] = errors
    with open(out / "comparison.json", "w") as f:
        json.dump(report, f, indent=2)
    if not args.no_plot:
        plot(results, reference, out)
    print(json.dumps(report, indent=2))
    return report


if __name__ == "__main__":
    report = main()
    sys.exit(0 if all(m["within_tolerance"] for m in report["masters"].values()) else 1)
