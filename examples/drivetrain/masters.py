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

# (instance, variable) read at each sample, and the parameters read once. The shaft
# torques are computed here from the states at the sample, k theta + c (speed difference)
# as each companion does: a companion's torque feeds its received speed through its damper
# (docs/fmi.md, "Dependencies"), so what a master reads of it depends on whether the
# master has passed the gear's new speed yet, which libcosim and ecos do at different
# moments; the gear's inputs likewise hold whatever was transferred last.
READ = [
    ("motor", "rotor.w"),
    ("gear", "pinion.w"),
    ("gear", "gear.w"),
    ("load", "load.w"),
    ("motor", "shaft.twist"),
    ("load", "shaft.twist"),
    ("gear", "mesh.left.F"),
    ("gear", "mesh.right.F"),
]
PARAMETERS = [("motor", "k_m"), ("motor", "c_m"), ("load", "k_L"), ("load", "c_L")]
# The columns, in the order of the reference's CSV (examples/drivetrain_reference.rs).
COLUMNS = ["motor.w", "pinion.w", "gear.w", "load.w", "motorTorque", "loadTorque", "mesh.left.F", "mesh.right.F"]


def columns(values, p):
    """One CSV row's columns from the values of READ and the parameters `p`."""
    w_m, w_p, w_g, w_l, twist_m, twist_l, f_l, f_r = values
    k_m, c_m, k_l, c_l = p
    return [w_m, w_p, w_g, w_l, k_m * twist_m + c_m * (w_m - w_p), k_l * twist_l + c_l * (w_g - w_l), f_l, f_r]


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
    read = lambda pairs: [observer.last_real_values(index[i], [refs[i][v]])[0] for i, v in pairs]  # noqa: E731
    for t in sample_times(duration, sample):
        if not execution.simulate_until(int(round(t * NS))):
            raise SystemExit(f"libcosim: simulate_until({t}) failed")
        now = execution.status().current_time / NS
        rows.append([now] + columns(read(READ), read(PARAMETERS)))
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
            read = [sim.get_real(f"{i}::{v}") for i, v in READ]
            rows.append([sim.get_time()] + columns(read, [sim.get_real(f"{i}::{v}") for i, v in PARAMETERS]))
        sim.terminate()
    return rows


def main(argv):
    master, ssp, step, duration, sample, out = argv
    unnamed = lambda *args: run_ecos(*args, parameter_set=None)  # noqa: E731
    run = {"libcosim": run_libcosim, "ecos": run_ecos, "ecos-unnamed": unnamed}[master]
    rows = run(os.path.abspath(ssp), float(step), float(duration), float(sample))
    with open(out, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["time"] + COLUMNS)
        for row in rows:
            writer.writerow([repr(float(v)) for v in row])


if __name__ == "__main__":
    main(sys.argv[1:])
