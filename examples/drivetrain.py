"""A drivetrain around the gear FMU: a closed-loop co-simulation with fmpy.

    motor --motorTorque--> [ DoubleHelicalGear.fmu ] <--loadTorque-- load
      ^                      |                  |                      ^
      +------ pinion.w ------+                  +------- gear.w -------+

The motor's torque falls linearly with its speed (the usual torque-speed characteristic
of an electric drive near its operating point), the load's torque rises with the square of
its speed (a pump or fan on top of a constant resisting torque). Started below the mesh
resonance, the surplus torque runs the drivetrain up through it (w_h = w_n, i.e. pinion
speed w_n / z_p, about 6900 rpm with the paper's data) towards the speed where motor and
load balance. The master is the plain explicit one most tools use: at every communication
point it reads the two speeds, evaluates both characteristics and holds the torques over
the next step.

Writes to results/drivetrain/ (or --out): drivetrain.csv, summary.json and
drivetrain_time.png, drivetrain_speed.png (speed, mesh force and dynamic factor against
time and against speed). Needs examples/requirements.txt; the FMU comes from
`cargo build --release` (target/fmu/DoubleHelicalGear.fmu).

    python examples/drivetrain.py [--fmu PATH] [--out DIR] [--start-rpm 2000] [--duration 3]
"""

import argparse
import csv
import json
import math
import os
import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

REPO = Path(__file__).resolve().parent.parent
RPM = 60 / (2 * math.pi)


@dataclass
class Motor:
    """Linear torque-speed characteristic: T = stall_torque - slope * w (pinion side)."""

    stall_torque: float = 331.8  # N m
    slope: float = 0.03  # N m / (rad/s)

    def torque(self, w):
        return self.stall_torque - self.slope * w


@dataclass
class Load:
    """T = base_torque + quadratic * w^2 (gear side)."""

    base_torque: float = 870.0  # N m
    quadratic: float = 3.1e-4  # N m / (rad/s)^2

    def torque(self, w):
        return self.base_torque + self.quadratic * w * w


class GearFmu:
    """The FMU through fmpy's FMU2Slave, with variables by name."""

    def __init__(self, fmu_path, md, start_speed, motor_torque, load_torque):
        self.md = md
        self.unzip_dir = extract(fmu_path, unzipdir=tempfile.mkdtemp(prefix="drivetrain-"))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.unzip_dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName="gear",
        )
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=0.0)
        self.set_real({"speed": start_speed})
        self.fmu.enterInitializationMode()
        # The equilibrium initial state is computed under these torques.
        self.set_real({"motorTorque": motor_torque, "loadTorque": load_torque})
        self.fmu.exitInitializationMode()
        self.time = 0.0

    def set_real(self, values):
        self.fmu.setReal([self.vr[n] for n in values], list(values.values()))

    def real(self, names):
        return self.fmu.getReal([self.vr[n] for n in names])

    def integer(self, names):
        return self.fmu.getInteger([self.vr[n] for n in names])

    def step(self, h):
        self.fmu.doStep(currentCommunicationPoint=self.time, communicationStepSize=h)
        self.time += h

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.unzip_dir, ignore_errors=True)


RECORDED = ["pinion.w", "gear.w", "mesh.left.F", "mesh.right.F", "mesh.left.Kv", "mesh.right.Kv"]
COLUMNS = ["time", "motorTorque", "loadTorque", *RECORDED, "mesh.left.contact", "mesh.right.contact"]


def run_up(fmu_path, motor, load, start_rpm, duration, step):
    """The closed loop; returns the recorded columns and the gear's constants."""
    w0 = start_rpm / RPM
    md = read_model_description(fmu_path)
    start = {v.name: v.start for v in md.modelVariables}
    # Rolling gear speed: r_b / R_b = z_p / z_g.
    w0_gear = w0 * int(start["z_p"]) / int(start["z_g"])
    gear = GearFmu(fmu_path, md, w0, motor.torque(w0), load.torque(w0_gear))
    try:
        (z_p,) = gear.integer(["z_p"])
        w_n, m_p, m_g, r, R, r_b, R_b = gear.real(["w_n", "m_p", "m_g", "r", "R", "r_b", "R_b"])
        rows = []
        n_steps = int(round(duration / step))
        for n in range(n_steps + 1):
            w_p, w_g = gear.real(["pinion.w", "gear.w"])
            torques = {"motorTorque": motor.torque(w_p), "loadTorque": load.torque(w_g)}
            gear.set_real(torques)
            rows.append([gear.time, torques["motorTorque"], torques["loadTorque"], *gear.real(RECORDED),
                         *gear.integer(["mesh.left.contact", "mesh.right.contact"])])
            if n < n_steps:
                gear.step(step)
    finally:
        gear.close()
    data = {name: np.array([row[i] for row in rows]) for i, name in enumerate(COLUMNS)}
    constants = {
        "z_p": z_p,
        "w_n": w_n,
        "r_b": r_b,
        "R_b": R_b,
        # Whole wheels (MODEL.md section 2: solid discs of the reference radius).
        "J_p": m_p * r * r / 2,
        "J_g": m_g * R * R / 2,
    }
    return data, constants


def summarize(data, constants, step):
    ratio = constants["r_b"] / constants["R_b"]
    inertia = constants["J_p"] + constants["J_g"] * ratio**2
    # Torques are held over each step: their impulse is a plain sum.
    net = data["motorTorque"][:-1] - data["loadTorque"][:-1] * ratio
    kv = np.maximum(data["mesh.left.Kv"], data["mesh.right.Kv"])
    peak = int(np.argmax(kv))
    separated = (data["mesh.left.contact"] != 1) | (data["mesh.right.contact"] != 1)
    return {
        "start_rpm": data["pinion.w"][0] * RPM,
        "end_rpm": data["pinion.w"][-1] * RPM,
        "duration_s": data["time"][-1],
        "communication_step_s": step,
        "resonance_rpm": constants["w_n"] / constants["z_p"] * RPM,
        "peak_dynamic_factor": float(kv[peak]),
        "rpm_at_peak_dynamic_factor": data["pinion.w"][peak] * RPM,
        "time_at_peak_dynamic_factor_s": data["time"][peak],
        "max_mesh_force_N": float(np.max(np.maximum(data["mesh.left.F"], data["mesh.right.F"]))),
        "samples_with_a_helix_out_of_drive_contact": int(np.count_nonzero(separated)),
        "reduced_inertia_kg_m2": inertia,
        "rigid_body_speed_gain_rpm": float(np.sum(net) * step / inertia * RPM),
    }


def plot(data, summary, out):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rpm = data["pinion.w"] * RPM
    for x, label, name in [(data["time"], "time (s)", "drivetrain_time.png"), (rpm, "pinion speed (rpm)", "drivetrain_speed.png")]:
        fig, axes = plt.subplots(3, 1, figsize=(9, 9), sharex=True)
        axes[0].plot(x, rpm, lw=0.8)
        axes[0].set_ylabel("pinion speed (rpm)")
        for side in ["left", "right"]:
            axes[1].plot(x, data[f"mesh.{side}.F"] / 1e3, lw=0.3, label=f"{side} helix")
            axes[2].plot(x, data[f"mesh.{side}.Kv"], lw=0.3, label=f"{side} helix")
        axes[1].set_ylabel("normal mesh force (kN)")
        axes[2].set_ylabel("dynamic factor K_v")
        axes[2].set_xlabel(label)
        if x is rpm:
            for ax in axes[1:]:
                ax.axvline(summary["resonance_rpm"], color="k", ls="--", lw=0.8, label="w_h = w_n")
        axes[2].legend(loc="upper left")
        fig.suptitle(
            f"Run-up {summary['start_rpm']:.0f} -> {summary['end_rpm']:.0f} rpm: "
            f"peak K_v {summary['peak_dynamic_factor']:.2f} at {summary['rpm_at_peak_dynamic_factor']:.0f} rpm"
        )
        fig.tight_layout()
        fig.savefig(out / name, dpi=120)
        plt.close(fig)


def write_csv(data, path):
    with open(path, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(COLUMNS)
        for row in zip(*(data[c] for c in COLUMNS)):
            writer.writerow([repr(float(v)) for v in row])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    default_fmu = os.environ.get("DHG_FMU_PATH", str(REPO / "target" / "fmu" / "DoubleHelicalGear.fmu"))
    parser.add_argument("--fmu", default=default_fmu, help="the packaged FMU")
    parser.add_argument("--out", default=str(REPO / "results" / "drivetrain"), help="output directory")
    parser.add_argument("--start-rpm", type=float, default=2000.0, help="initial pinion speed")
    parser.add_argument("--duration", type=float, default=3.0, help="simulated time (s)")
    parser.add_argument("--step", type=float, default=1e-4, help="communication step (s)")
    args = parser.parse_args(argv)
    if not Path(args.fmu).is_file():
        parser.error(f"no FMU at {args.fmu}: build it with `cargo build --release` or pass --fmu")
    if args.duration <= 0 or args.step <= 0:
        parser.error("--duration and --step must be positive")

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    data, constants = run_up(args.fmu, Motor(), Load(), args.start_rpm, args.duration, args.step)
    summary = summarize(data, constants, args.step)
    write_csv(data, out / "drivetrain.csv")
    plot(data, summary, out)
    with open(out / "summary.json", "w") as f:
        json.dump(summary, f, indent=2)
    print(json.dumps(summary, indent=2))
    return summary


if __name__ == "__main__":
    main()
