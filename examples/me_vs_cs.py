"""Model Exchange against Co-Simulation at 6700 rpm: results/me_vs_cs/me_vs_cs.png.

The same FMU twice through fmpy: its Model Exchange interface integrated by CVode (the
contact switches as state events, docs/fmi.md "Model Exchange"), and its Co-Simulation
interface with its own solver, both at a relative tolerance of 1e-9. The figure shows the
normal force of the left helix over four mesh periods once contact loss has set in, the
two runs overlaid, with the contact changes each one logged (logEvents) marked. Needs
examples/requirements.txt; the FMU comes from `cargo build --release`.

    python examples/me_vs_cs.py [--fmu PATH] [--out results/me_vs_cs/me_vs_cs.png]
                                [--law 1|2|3] [--start 6e-3]
"""

import argparse
import math
import re
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from fmpy import extract, read_model_description, simulate_fmu  # noqa: E402
from fmpy.simulation import instantiate_fmu  # noqa: E402

RTOL = 1e-9
SPEED = 6700 * math.pi / 30
OUTPUTS = ["mesh.left.F", "mesh.right.F", "mesh.left.Kv"]
EVENT = re.compile(r"^t = (\S+) s: (.*) on the (left|right) helix")


def run(unzip_dir, md, fmi_type, law, stop, interval):
    """One fmpy run; returns its result and the (time, helix, what) of each logged event."""
    events = []

    def logger(environment, instance, status, category, message):
        if category == b"logEvents":
            m = EVENT.match(message.decode())
            events.append((float(m.group(1)), m.group(3), m.group(2)))

    fmu = instantiate_fmu(unzip_dir, md, fmi_type, logger=logger)
    fmu.setDebugLogging(True, ["logEvents"])
    values = {"speed": SPEED, "contactLaw": law}
    if fmi_type == "CoSimulation":
        values["solver.rtol"] = RTOL
    result = simulate_fmu(
        unzip_dir,
        model_description=md,
        fmi_type=fmi_type,
        solver="CVode",
        relative_tolerance=RTOL,
        stop_time=stop,
        output_interval=interval,
        record_events=False,
        start_values=values,
        output=OUTPUTS,
        fmu_instance=fmu,
    )
    fmu.freeInstance()
    return result, events


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--fmu", default="target/fmu/DoubleHelicalGear.fmu")
    parser.add_argument("--out", default="results/me_vs_cs/me_vs_cs.png",
                        help="the figure (docs/figures/me_vs_cs.png only when regenerated on purpose)")
    parser.add_argument("--law", type=int, default=2, help="contactLaw: 1 paper, 2 kelvinVoigt, 3 noTension")
    parser.add_argument("--start", type=float, default=6e-3, help="start of the window (s)")
    args = parser.parse_args()

    md = read_model_description(args.fmu)
    unzip_dir = extract(args.fmu)
    z_p = next(float(v.start) for v in md.modelVariables if v.name == "z_p")
    period = 2 * math.pi / (z_p * SPEED)
    stop = args.start + 4 * period
    interval = period / 200
    me, me_events = run(unzip_dir, md, "ModelExchange", args.law, stop, interval)
    cs, cs_events = run(unzip_dir, md, "CoSimulation", args.law, stop, interval)
    loaded = np.abs(cs["mesh.left.Kv"]) > 0.1
    f_st = float(np.median(cs["mesh.left.F"][loaded] / cs["mesh.left.Kv"][loaded]))
    window = me["time"] >= args.start
    error = float(np.max(np.abs(me["mesh.left.F"] - cs["mesh.left.F"]))) / f_st

    fig, ax = plt.subplots(figsize=(9, 4.5))
    t_ms = lambda t: (np.asarray(t) - args.start) / period  # noqa: E731
    ax.plot(t_ms(cs["time"][window]), cs["mesh.left.F"][window] / f_st, color="tab:blue", lw=2.5, alpha=0.5, label="Co-Simulation (own solver, rtol 1e-9)")
    ax.plot(t_ms(me["time"][window]), me["mesh.left.F"][window] / f_st, color="black", lw=0.9, ls="--", label="Model Exchange (fmpy CVode, rtol 1e-9)")
    for t, helix, what in cs_events:
        if t >= args.start and helix == "left":
            ax.axvline(t_ms(t), color="tab:blue", lw=0.8, alpha=0.4)
    marked = [(t, what) for t, helix, what in me_events if t >= args.start and helix == "left"]
    ax.plot([t_ms(t) for t, _ in marked], [0.0] * len(marked), "kx", ms=7, label="ME events (left helix): contact loss / impact")
    ax.set_xlabel(f"mesh periods after t = {args.start * 1e3:g} ms (period {period * 1e6:.1f} us)")
    ax.set_ylabel("left helix normal force F / F_st")
    law = {1: "paper", 2: "kelvinVoigt", 3: "noTension"}[args.law]
    ax.set_title(f"6700 rpm, contactLaw {law}: ME vs CS, max |dF| = {error:.1e} F_st over 0..{stop * 1e3:.2f} ms")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out, dpi=120)
    print(f"{args.out}: max |F_ME - F_CS| = {error:.2e} F_st; events ME {len(me_events)}, CS {len(cs_events)}")


if __name__ == "__main__":
    main()
