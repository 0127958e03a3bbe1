"""A drivetrain around the gear FMU: a closed-loop co-simulation with fmpy.

    motor --motorTorque--> [ DoubleHelicalGear.fmu ] <--loadTorque-- load
      ^                      |                  |                      ^
      +------ pinion.w ------+                  +------- gear.w -------+

The motor's torque falls linearly with its speed (the usual torque-speed characteristic
of an electric drive near its operating point), the load's torque rises with the square of
its speed (a pump or fan on top of a constant resisting torque). Started at 2000 rpm, the
surplus torque runs the drivetrain up through the speed range of the mesh resonance
towards the speed where motor and load balance: the dynamic factor peaks near 4800 rpm,
the resonance of the coupled 12-degree-of-freedom model, well below the single-mesh
estimate w_h = w_n (pinion speed w_n / z_p, 6895 rpm with the paper's data), where the
run shows no peak. The master is the plain explicit one most tools use: at every communication
point it reads the two speeds, evaluates both characteristics and holds the torques over
the next step.

Writes to results/drivetrain_runup/ (or --out; never into the repository's committed files):
drivetrain.csv, summary.json and
drivetrain_time.png, drivetrain_speed.png (speed, mesh force and dynamic factor against
time and against speed). Needs examples/requirements.txt; the FMU comes from
`cargo build --release` (target/fmu/DoubleHelicalGear.fmu).

    python examples/drivetrain.py [--fmu PATH] [--out DIR] [--start-rpm 2000] [--duration 3]
                                  [--step 2e-5] [--set NAME=VALUE ...]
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
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave, fmi2LastSuccessfulTime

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

    def __init__(self, fmu_path, md, start_speed, motor_torque, load_torque, parameters):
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
        self.set_parameters(parameters)
        self.fmu.enterInitializationMode()
        # The equilibrium initial state is computed under these torques.
        self.set_real({"motorTorque": motor_torque, "loadTorque": load_torque})
        self.fmu.exitInitializationMode()
        self.time = 0.0

    def set_real(self, values):
        self.fmu.setReal([self.vr[n] for n in values], list(values.values()))

    def set_parameters(self, parameters):
        """{name: text} from --set, converted by the variable's type."""
        types = {v.name: v.type for v in self.md.modelVariables}
        for name, text in parameters.items():
            if name not in types:
                raise SystemExit(f"--set {name}: the FMU has no variable of that name")
            if types[name] == "Real":
                self.set_real({name: float(text)})
            elif types[name] == "Boolean":
                if text not in ("true", "false"):
                    raise SystemExit(f"--set {name}={text}: a Boolean is true or false")
                self.fmu.setBoolean([self.vr[name]], [text == "true"])
            else:
                self.fmu.setInteger([self.vr[name]], [int(text)])

    def real(self, names):
        return self.fmu.getReal([self.vr[n] for n in names])

    def integer(self, names):
        return self.fmu.getInteger([self.vr[n] for n in names])

    def step(self, h):
        try:
            self.fmu.doStep(currentCommunicationPoint=self.time, communicationStepSize=h)
        except FMICallException as e:
            reached = self.fmu.getRealStatus(fmi2LastSuccessfulTime) if e.status == 2 else self.time
            raise SystemExit(f"the FMU refused the step from t = {self.time} s ({e}); it reached t = {reached} s")
        self.time += h

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.unzip_dir, ignore_errors=True)


RECORDED = ["pinion.w", "gear.w", "mesh.left.F", "mesh.right.F", "mesh.left.Kv", "mesh.right.Kv"]
COLUMNS = ["time", "motorTorque", "loadTorque", *RECORDED, "mesh.left.contact", "mesh.right.contact"]


def run_up(fmu_path, motor, load, start_rpm, duration, step, parameters=None):
    """The closed loop; returns the recorded columns and the gear's constants."""
    w0 = start_rpm / RPM
    md = read_model_description(fmu_path)
    start = {v.name: v.start for v in md.modelVariables}
    # Rolling gear speed: r_b / R_b = z_p / z_g.
    w0_gear = w0 * int(start["z_p"]) / int(start["z_g"])
    gear = GearFmu(fmu_path, md, w0, motor.torque(w0), load.torque(w0_gear), parameters or {})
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
        # Whole wheels (docs/model.md section 2: solid discs of the reference radius).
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


def envelope(values, window):
    """Max and min over consecutive windows of samples: the samples at the communication
    points alias the mesh frequency, their envelope shows the vibration amplitude."""
    n = len(values) // window * window
    blocks = values[:n].reshape(-1, window)
    return blocks.max(axis=1), blocks.min(axis=1), slice(window // 2, n, window)


def plot(data, summary, out, window=100):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rpm = data["pinion.w"] * RPM
    for x, label, name in [(data["time"], "time (s)", "drivetrain_time.png"), (rpm, "pinion speed (rpm)", "drivetrain_speed.png")]:
        fig, axes = plt.subplots(3, 1, figsize=(9, 9), sharex=True)
        axes[0].plot(x, rpm, lw=0.8)
        axes[0].set_ylabel("pinion speed (rpm)")
        for side, color in [("left", "tab:blue"), ("right", "tab:orange")]:
            for ax, column, scale in [(axes[1], f"mesh.{side}.F", 1e-3), (axes[2], f"mesh.{side}.Kv", 1.0)]:
                ax.plot(x, data[column] * scale, lw=0.2, color=color, alpha=0.25)
                high, low, at = envelope(data[column] * scale, window)
                ax.plot(x[at], high, lw=1.0, color=color, label=f"{side} helix, max/min per {window} samples")
                ax.plot(x[at], low, lw=1.0, color=color)
        axes[1].set_ylabel("normal mesh force (kN)")
        axes[2].set_ylabel("dynamic factor K_v")
        axes[2].set_xlabel(label)
        if x is rpm:
            for ax in axes[1:]:
                ax.axvline(summary["resonance_rpm"], color="k", ls="--", lw=0.8, label="w_h = w_n")
        axes[2].legend(loc="upper left", fontsize="small")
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
    parser.add_argument("--out", default=str(REPO / "results" / "drivetrain_runup"), help="output directory")
    parser.add_argument("--start-rpm", type=float, default=2000.0, help="initial pinion speed")
    parser.add_argument("--duration", type=float, default=3.0, help="simulated time (s)")
    # 2e-5 s: at least 11 samples per mesh period up to 9000 rpm, so that the samples do
    # not alias the mesh frequency into a false envelope.
    parser.add_argument("--step", type=float, default=2e-5, help="communication step (s)")
    parser.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                        help="set an FMU parameter, e.g. --set contactLaw=3 (noTension; repeatable)")
    args = parser.parse_args(argv)
    parameters = dict(item.split("=", 1) for item in args.set if "=" in item)
    if len(parameters) != len(args.set):
        parser.error("--set takes NAME=VALUE")
    if not Path(args.fmu).is_file():
        parser.error(f"no FMU at {args.fmu}: build it with `cargo build --release` or pass --fmu")
    if args.duration <= 0 or args.step <= 0:
        parser.error("--duration and --step must be positive")

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    data, constants = run_up(args.fmu, Motor(), Load(), args.start_rpm, args.duration, args.step, parameters)
    summary = summarize(data, constants, args.step)
    write_csv(data, out / "drivetrain.csv")
    plot(data, summary, out)
    with open(out / "summary.json", "w") as f:
        json.dump(summary, f, indent=2)
    print(json.dumps(summary, indent=2))
    return summary


if __name__ == "__main__":
    main()
