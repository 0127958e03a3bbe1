"""The two co-simulation masters on the drivetrain's SSP, each in its own process
(examples/drivetrain/run.py starts them; docs/drivetrain.md, "The masters").

    python masters.py libcosim|ecos|ecos-unnamed SSP STEP DURATION SAMPLE CSV

ecos-unnamed: ecos initialized without naming a parameter set (it applies none).

libcosim (libcosimpy 0.0.6) aborts the process on an FMU error during initialization and
ecos (ecospy 0.7.2) leaves a /tmp/ecos_ssp_* folder per archive it loads: a subprocess
with its own TMPDIR keeps both away from the caller. Both run the SSP unmodified with
their fixed-step algorithm at STEP; the values are read every SAMPLE seconds.
"""

import csv
import ctypes
import glob
import os
import sys

# (instance, variable) of each column, in the order of the reference's CSV
# (examples/drivetrain_reference.rs). The shaft torques are read from the companions'
# outputs: the gear's inputs hold the value the master last transferred, which libcosim
# and ecos transfer at different moments.
COLUMNS = [
    ("motor.w", "motor", "rotor.w"),
    ("pinion.w", "gear", "pinion.w"),
    ("gear.w", "gear", "gear.w"),
    ("load.w", "load", "load.w"),
    ("motorTorque", "motor", "shaft.tau"),
    ("loadTorque", "load", "shaft.tau"),
    ("mesh.left.F", "gear", "mesh.left.F"),
    ("mesh.right.F", "gear", "mesh.right.F"),
]
NS = 1_000_000_000


def sample_times(duration, sample):
    n = int(round(duration / sample))
    return [k * sample for k in range(1, n + 1)]


def run_libcosim(ssp, step, duration, sample):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.ERROR)
    # libcosim counts time in integer nanoseconds.
    step_ns = int(round(step * NS))
    if abs(step_ns - step * NS) > 1e-6 * step * NS:
        raise SystemExit(f"libcosim: the step {step} s is no whole number of nanoseconds")
    execution = CosimExecution.from_ssp_file(ssp_path=ssp, step_size=step_ns)
    index = {name: execution.slave_index_from_instance_name(name) for name in ("motor", "gear", "load")}
    refs = {n: {v.name.decode(): v.reference for v in execution.slave_variables(i)} for n, i in index.items()}
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    rows = []
    for t in sample_times(duration, sample):
        if not execution.simulate_until(int(round(t * NS))):
            raise SystemExit(f"libcosim: simulate_until({t}) failed")
        now = execution.status().current_time / NS
        rows.append([now] + [observer.last_real_values(index[i], [refs[i][v]])[0] for _, i, v in COLUMNS])
    return rows


def run_ecos(ssp, step, duration, sample, parameter_set="drivetrain"):
    # ecospy's library needs TBB's symbols loaded globally before it is imported.
    for path in glob.glob(os.path.join(sys.prefix, "lib", "libtbb.so.12")):
        ctypes.CDLL(path, mode=ctypes.RTLD_GLOBAL)
    from ecospy import EcosSimulation

    rows = []
    with EcosSimulation(ssp_path=ssp, step_size=step) as sim:
        if not (sim.init(parameter_set=parameter_set) if parameter_set else sim.init()):
            raise SystemExit("ecos: init failed")
        for t in sample_times(duration, sample):
            # ecos sums its steps and stops at the last step that does not pass the
            # target: half a step more reaches t itself.
            sim.step_until(t + 0.5 * step)
            rows.append([sim.get_time()] + [sim.get_real(f"{i}::{v}") for _, i, v in COLUMNS])
        sim.terminate()
    return rows


def main(argv):
    master, ssp, step, duration, sample, out = argv
    unnamed = lambda *args: run_ecos(*args, parameter_set=None)  # noqa: E731
    run = {"libcosim": run_libcosim, "ecos": run_ecos, "ecos-unnamed": unnamed}[master]
    rows = run(os.path.abspath(ssp), float(step), float(duration), float(sample))
    with open(out, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["time"] + [c for c, _, _ in COLUMNS])
        for row in rows:
            writer.writerow([repr(float(v)) for v in row])


if __name__ == "__main__":
    main(sys.argv[1:])
