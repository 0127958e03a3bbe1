#!/usr/bin/env python3
"""A speed or parameter sweep of DoubleHelicalGear.fmu, driven with fmpy on Dask distributed.

    python examples/sweep_dask.py --fmu target/fmu/DoubleHelicalGear.fmu \
        --param speed --from 3000 --to 9000 --points 200 [--scheduler tcp://HOST:8786]

Without --scheduler a LocalCluster with --workers processes is started on this machine;
with it, the tasks go to an existing cluster (`dask scheduler`, `dask worker ADDRESS`; every
worker needs this script's packages, examples/requirements-dask.txt, and reads the FMU from
its own path, or is sent the FMU's bytes with --ship-fmu).

Each task runs one chunk of grid points (one parameter set each) and returns their
statistics and Poincare points; the results are gathered into `statistics.csv`,
`poincare.csv`, `bifurcation.png` and `dynamic_factor.png`, the columns and figures of the
Rust sweep (`cargo run --release --example sweep -- --mode independent`, docs/sweeps.md).

Through the FMU every point starts from its own equilibrium: FMI 2.0 fixes the parameters
at initialization and a saved FMU state belongs to its parameters, so a point cannot
continue from another point's state; continuation (up and down) sweeps are the Rust tool's.
With --map the grid is speed x motor torque (--torques, fractions of the FMU's default
motor torque, each with the load torque that balances it), written to `operating_map.csv`
and `operating_map.png` as `cargo run --release --example operating_map` writes them.
The call sequence is the Rust tool's exactly (the settling window in one fmi2DoStep, then
one step per sample), so an independent sweep gives the same numbers either way. The
Poincare rates come from the FMU's `mesh.left.deltaDot` / `mesh.right.deltaDot`.
"""

import argparse
import json
import math
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path

# Only the client writes the files; the workers are sent run_chunk and what it uses from
# this script, pickled by value, so they need no module of their own.
from sweep_dask_output import (HELICES, write_figures, write_map, write_map_figure,
                               write_poincare, write_statistics)

MOTOR_TORQUE = ("T_p", "motorTorque")
# The operating map's torque levels, as examples/operating_map's (fractions of the paper's).
MAP_TORQUES = "0.2,0.3,0.4,0.5,0.6,0.7,0.8,0.9,1,1.1,1.2,1.3,1.4,1.5,1.6"


def grid(start, stop, points):
    """As the Rust tool's engine::grid, operation for operation (same floating point)."""
    if points <= 0:
        return []
    if points == 1:
        return [start]
    return [start + (stop - start) * k / (points - 1) for k in range(points)]


def column_name(param):
    if param == "speed":
        return "speed_rpm"
    if param in MOTOR_TORQUE:
        return "T_p"
    return param


def parse_assignment(text):
    if "=" not in text:
        raise argparse.ArgumentTypeError(f"expected NAME=VALUE, got {text}")
    name, value = text.split("=", 1)
    return name.strip(), value.strip()


class Slave:
    """One FMU instance at a time, its parameters set by FMI name (speed in rpm)."""

    def __init__(self, fmu_path, unzip_dir, instance_name):
        from fmpy import read_model_description
        from fmpy.fmi2 import FMU2Slave

        self.md = read_model_description(fmu_path)
        self.variables = {v.name: v for v in self.md.modelVariables}
        self.fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=unzip_dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=instance_name,
        )

    def vr(self, name):
        if name not in self.variables:
            raise KeyError(f"unknown FMU variable {name}")
        return self.variables[name].valueReference

    def set_value(self, name, value):
        """`value` is a number or text, as on the command line."""
        if name == "speed":
            self.fmu.setReal([self.vr(name)], [float(value) * math.pi / 30.0])
            return
        v = self.variables.get(name)
        if v is None:
            raise KeyError(f"unknown parameter {name}")
        if v.type == "Real":
            self.fmu.setReal([v.valueReference], [float(value)])
        elif v.type == "Integer":
            number = float(value)
            if number != int(number):
                raise ValueError(f"{name} is an integer, got {value}")
            self.fmu.setInteger([v.valueReference], [int(number)])
        elif v.type == "Boolean":
            if str(value) not in ("true", "false"):
                raise ValueError(f"{name} is true or false, got {value}")
            self.fmu.setBoolean([v.valueReference], [str(value) == "true"])
        elif v.type == "Enumeration":
            items = {item.name: int(item.value) for item in v.declaredType.items}
            if str(value) not in items:
                raise ValueError(f"{name} is one of {sorted(items)}, got {value}")
            self.fmu.setInteger([v.valueReference], [items[str(value)]])
        else:
            raise ValueError(f"cannot set {name} of type {v.type}")

    def start(self, settings, rtol):
        """Instantiates and initialises at t = 0 with `settings` (name -> value)."""
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        self.fmu.setReal([self.vr("solver.rtol")], [rtol])
        motor = None
        for name, value in settings.items():
            if name in MOTOR_TORQUE:
                motor = float(value)
            else:
                self.set_value(name, value)
        if motor is not None:
            # The load that balances the motor torque, T_g = T_p / (r_b / R_b), from the
            # FMU's own base radii, as the Rust tool does.
            r_b, big_r_b = self.fmu.getReal([self.vr("r_b"), self.vr("R_b")])
            self.fmu.setReal([self.vr("motorTorque")], [motor])
            self.fmu.setReal([self.vr("loadTorque")], [motor / (r_b / big_r_b)])
        self.fmu.exitInitializationMode()

    def stop(self):
        """Ends this point's instance; the library stays loaded for the next point.

        fmpy's freeInstance also unloads the library, after which the next point's
        instantiate would call into unmapped code (a segmentation fault)."""
        self.fmu.terminate()
        self.fmu.fmi2FreeInstance(self.fmu.component)

    def close(self):
        self.fmu.freeLibrary()


def run_point(slave, settings, plan):
    """Settles, then records; the statistics of the Rust tool's statistics.rs."""
    slave.start(settings, plan["rtol"])
    try:
        z_p = slave.fmu.getInteger([slave.vr("z_p")])[0]
        speed, static_force, half_backlash = slave.fmu.getReal(
            [slave.vr("speed"), slave.vr("F_st"), slave.vr("b_n")]
        )
        if not speed > 0:
            raise ValueError(f"the nominal speed must be > 0, got {speed} rad/s")
        period = 2.0 * math.pi / (z_p * speed)
        forces = [slave.vr(f"mesh.{h}.F") for h in HELICES]
        deflections = [slave.vr(f"mesh.{h}.delta") for h in HELICES]
        rates = [slave.vr(f"mesh.{h}.deltaDot") for h in HELICES]
        contacts = [slave.vr(f"mesh.{h}.contact") for h in HELICES]

        t = 0.0
        settle = plan["first_settle_periods"]
        if settle > 0:
            t_end = t + settle * period
            slave.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=t_end - t)
            t = t_end
        record_start = t
        samples = max(plan["samples_per_period"], 1)
        dt = period / samples
        n_samples = plan["record_periods"] * samples
        sum_squared = [0.0, 0.0]
        max_force = [-math.inf, -math.inf]
        separated = [0, 0]
        back_side = [0, 0]
        poincare = []
        for n in range(1, n_samples + 1):
            t_next = record_start + n * dt
            slave.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=t_next - t)
            t = t_next
            values = slave.fmu.getReal(forces + deflections + rates)
            state = slave.fmu.getInteger(contacts)
            for i in range(2):
                force = values[i]
                sum_squared[i] += force * force
                max_force[i] = max(max_force[i], force)
                if state[i] == 0:
                    separated[i] += 1
                elif state[i] == -1:
                    back_side[i] += 1
            if n % samples == 0:
                poincare.append((n // samples, t, values[2], values[4], values[3], values[5]))
        if n_samples == 0:
            raise ValueError("the recording window is empty (record periods = 0)")
        statistics = [
            {
                "rms_force": math.sqrt(sum_squared[i] / n_samples),
                "max_force": max_force[i],
                "dynamic_factor": max_force[i] / static_force,
                "contact_loss_fraction": separated[i] / n_samples,
                "back_side_fraction": back_side[i] / n_samples,
            }
            for i in range(2)
        ]
        return {
            "speed_rpm": speed * 30.0 / math.pi,
            "statistics": statistics,
            "poincare": poincare,
            "simulated_seconds": t,
            "b_n": half_backlash,
        }
    finally:
        slave.stop()


def run_chunk(fmu, chunk, fixed, plan):
    """One Dask task: the grid points `chunk` [(index, {name: value})], each from its
    equilibrium with the fixed settings and its own swept values.

    `fmu` is a path on the worker, or the FMU's bytes (--ship-fmu)."""
    from fmpy import extract

    work = Path(tempfile.mkdtemp(prefix="dhg-sweep-"))
    try:
        if isinstance(fmu, bytes):
            fmu_path = work / "DoubleHelicalGear.fmu"
            fmu_path.write_bytes(fmu)
        else:
            fmu_path = Path(fmu)
        unzip_dir = extract(str(fmu_path), unzipdir=str(work / "fmu"))
        slave = Slave(str(fmu_path), unzip_dir, f"sweep-{chunk[0][0]}")
        out = []
        try:
            for index, swept in chunk:
                settings = dict(fixed)
                settings.update(swept)
                point = run_point(slave, settings, plan)
                point.update(index=index, swept=swept)
                out.append(point)
        finally:
            slave.close()
        return out
    finally:
        shutil.rmtree(work, ignore_errors=True)


def paper_motor_torque(fmu_path):
    """The FMU's default motor torque (N m), the unit of the map's torque levels."""
    from fmpy import read_model_description

    [v] = [v for v in read_model_description(fmu_path).modelVariables if v.name == "motorTorque"]
    return float(v.start)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fmu", required=True, help="DoubleHelicalGear.fmu")
    parser.add_argument("--param", default="speed", help="swept parameter (FMI name; speed in rpm)")
    parser.add_argument("--from", dest="start", type=float, default=3000.0)
    parser.add_argument("--to", dest="stop", type=float, default=9000.0)
    parser.add_argument("--points", type=int, help="grid points: 200, or 61 speeds with --map")
    parser.add_argument("--first-settle-periods", type=int, default=1000,
                        help="mesh periods settled from the equilibrium before recording")
    parser.add_argument("--record-periods", type=int, default=150)
    parser.add_argument("--samples-per-period", type=int, default=32)
    parser.add_argument("--rtol", type=float, default=1e-6)
    parser.add_argument("--set", dest="fixed", action="append", default=[], type=parse_assignment,
                        metavar="NAME=VALUE", help="a fixed parameter (repeatable)")
    parser.add_argument("--chunk", type=int, default=1, help="grid points per task")
    parser.add_argument("--scheduler", help="address of an existing Dask scheduler")
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                        help="LocalCluster worker processes (without --scheduler)")
    parser.add_argument("--ship-fmu", action="store_true",
                        help="send the FMU's bytes with the tasks instead of its path")
    parser.add_argument("--map", action="store_true",
                        help="the operating map: speed x motor torque (--torques), "
                             "written to operating_map.csv and operating_map.png")
    parser.add_argument("--torques", type=lambda t: [float(x) for x in t.split(",")],
                        default=[float(x) for x in MAP_TORQUES.split(",")],
                        help="the map's motor torque levels, fractions of the paper's")
    parser.add_argument("--out", type=Path, help="results/sweep-dask, or "
                        "results/operating-map-dask with --map")
    parser.add_argument("--no-figures", action="store_true")
    args = parser.parse_args(argv)

    from dask.distributed import Client, LocalCluster

    if args.points is None:
        args.points = 61 if args.map else 200
    if args.out is None:
        args.out = Path("results/operating-map-dask" if args.map else "results/sweep-dask")
    values = grid(args.start, args.stop, args.points)
    plan = {
        "first_settle_periods": args.first_settle_periods,
        "record_periods": args.record_periods,
        "samples_per_period": args.samples_per_period,
        "rtol": args.rtol,
    }
    fixed = list(args.fixed)
    if args.map:
        if any(name in MOTOR_TORQUE + ("speed",) for name, _ in fixed):
            parser.error("speed and the motor torque are the map's axes, not fixed parameters")
        if not args.torques or not all(f > 0 for f in args.torques):
            parser.error("--torques needs fractions > 0 of the paper's torque")
        paper = paper_motor_torque(args.fmu)
        # Torque level by torque level, speeds ascending: the Rust example's order.
        cells = [(level, k) for level in range(len(args.torques)) for k in range(len(values))]
        indexed = [(n, {"T_p": args.torques[level] * paper, "speed": values[k]})
                   for n, (level, k) in enumerate(cells)]
    else:
        indexed = [(k, {args.param: v}) for k, v in enumerate(values)]
    chunk = max(args.chunk, 1)
    chunks = [indexed[k:k + chunk] for k in range(0, len(indexed), chunk)]
    fmu = Path(args.fmu).read_bytes() if args.ship_fmu else str(Path(args.fmu).resolve())
    args.out.mkdir(parents=True, exist_ok=True)

    cluster = None
    if args.scheduler:
        client = Client(args.scheduler)
    else:
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    try:
        started = time.perf_counter()
        if args.ship_fmu:
            [fmu] = client.scatter([fmu], broadcast=True)
        futures = [client.submit(run_chunk, fmu, c, fixed, plan, pure=False)
                   for c in chunks]
        done = 0
        points = []
        from dask.distributed import as_completed
        for future in as_completed(futures):
            points.extend(future.result())
            done += 1
            print(f"\r{done}/{len(futures)} tasks", end="", file=sys.stderr, flush=True)
        print(file=sys.stderr)
        wall = time.perf_counter() - started
        workers = len(client.scheduler_info()["workers"])
    finally:
        client.close()
        if cluster is not None:
            cluster.close()

    points.sort(key=lambda p: p["index"])
    if args.map:
        for p in points:
            level, k = cells[p["index"]]
            p.update(speed_point=k, torque_level=level, torque_fraction=args.torques[level],
                     motor_torque=p["swept"]["T_p"])
        write_map(points, args.out / "operating_map.csv")
        if not args.no_figures:
            write_map_figure(points, paper, args.out / "operating_map.png")
    else:
        for p in points:
            p["value"] = p["swept"][args.param]
        column = column_name(args.param)
        write_statistics(points, column, args.out / "statistics.csv")
        write_poincare(points, column, args.out / "poincare.csv")
        if not args.no_figures:
            write_figures(points, args.param, points[0]["b_n"], args.out)
    simulated = sum(p["simulated_seconds"] for p in points)
    print(json.dumps({
        "benchmark": "operating_map_dask" if args.map else "sweep_dask",
        "param": "speed x T_p" if args.map else args.param,
        "points": len(points),
        "tasks": len(chunks),
        "workers": workers,
        "first_settle_periods": plan["first_settle_periods"],
        "record_periods": plan["record_periods"],
        "samples_per_period": plan["samples_per_period"],
        "rtol": plan["rtol"],
        "simulated_seconds": simulated,
        "wall_seconds": wall,
        "sim_seconds_per_wall_second": simulated / wall,
    }))


if __name__ == "__main__":
    main()
