"""The files of examples/sweep_dask.py: `statistics.csv`, `poincare.csv` and the figures
`bifurcation.png` and `dynamic_factor.png`, in the columns and layout of the Rust sweep,
and with --map `operating_map.csv` and `operating_map.png`, those of
examples/operating_map (docs/sweeps.md). Only the client writes them, so the workers never
import this module.
"""

HELICES = ("left", "right")


def write_statistics(points, column, path):
    with open(path, "w") as f:
        header = ["sweep", "segment", "point", "parameter", "value", "speed_rpm"]
        for h in ("l", "r"):
            header += [
                f"rms_force_{h}",
                f"max_force_{h}",
                f"dynamic_factor_{h}",
                f"contact_loss_fraction_{h}",
                f"back_side_fraction_{h}",
            ]
        header += ["dynamic_factor", "simulated_seconds"]
        f.write(",".join(header) + "\n")
        for p in points:
            row = ["independent", p["index"], p["index"], column, repr(p["value"]), repr(p["speed_rpm"])]
            for s in p["statistics"]:
                row += [
                    repr(s[k])
                    for k in (
                        "rms_force",
                        "max_force",
                        "dynamic_factor",
                        "contact_loss_fraction",
                        "back_side_fraction",
                    )
                ]
            kv = max(s["dynamic_factor"] for s in p["statistics"])
            row += [repr(kv), repr(p["simulated_seconds"])]
            f.write(",".join(str(x) for x in row) + "\n")


def write_poincare(points, column, path):
    with open(path, "w") as f:
        f.write(
            "sweep,segment,point,parameter,value,speed_rpm,period,time,delta_l,delta_dot_l,"
            "delta_r,delta_dot_r\n"
        )
        for p in points:
            for period, t, delta_l, rate_l, delta_r, rate_r in p["poincare"]:
                f.write(
                    f"independent,{p['index']},{p['index']},{column},{p['value']!r},{p['speed_rpm']!r},"
                    f"{period},{t!r},{delta_l!r},{rate_l!r},{delta_r!r},{rate_r!r}\n"
                )


def write_figures(points, param, half_backlash, out):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    label = {"speed": "pinion speed (rpm)", "T_p": "motor torque T_p (N m)"}.get(
        param, f"{param} (SI)"
    )
    colour = "#148c3c"
    fig, axes = plt.subplots(2, 1, figsize=(14, 11))
    for helix, ax in enumerate(axes):
        xs = [p["value"] for p in points for _ in p["poincare"]]
        ys = [q[2 + 2 * helix] * 1e6 for p in points for q in p["poincare"]]
        ax.scatter(xs, ys, s=2, color=colour, alpha=0.55, label="independent points")
        for sign in (-1, 1):
            ax.axhline(sign * half_backlash * 1e6, color="black", linestyle="--", linewidth=1)
        name = HELICES[helix]
        ax.set_title(f"Poincare section, {name} helix")
        ax.set_xlabel(label)
        ax.set_ylabel(f"mesh deflection delta_{name[0]} (um)")
        ax.legend(loc="upper right")
    fig.tight_layout()
    fig.savefig(out / "bifurcation.png", dpi=100)
    plt.close(fig)

    ordered = sorted(points, key=lambda p: p["value"])
    xs = [p["value"] for p in ordered]
    fig, (upper, lower) = plt.subplots(2, 1, figsize=(14, 10), height_ratios=(3, 2))
    upper.plot(xs, [max(s["dynamic_factor"] for s in p["statistics"]) for p in ordered],
               color=colour, linewidth=2, label="independent points")
    upper.set_title("dynamic factor K_v = max F_i / F_st,i")
    upper.set_xlabel(label)
    upper.set_ylabel("dynamic factor")
    upper.legend(loc="upper left")
    for key, style in (("contact_loss_fraction", "-"), ("back_side_fraction", "--")):
        lower.plot(xs, [max(s[key] for s in p["statistics"]) for p in ordered],
                   color=colour, linestyle=style, linewidth=2)
    lower.set_ylim(-0.02, 1.02)
    lower.set_title("fraction of time separated (solid) and in back-side contact (dashed)")
    lower.set_xlabel(label)
    lower.set_ylabel("fraction")
    fig.tight_layout()
    fig.savefig(out / "dynamic_factor.png", dpi=100)
    plt.close(fig)


MAP_COLUMNS = [
    "speed_point", "torque_level", "speed_rpm", "torque_fraction", "motor_torque", "kv_max",
    "separated_fraction", "back_side_fraction", "dynamic_factor_l", "dynamic_factor_r",
    "contact_loss_fraction_l", "contact_loss_fraction_r", "rms_force_l", "rms_force_r",
    "max_force_l", "max_force_r", "simulated_seconds",
]


def map_row(p):
    """The columns of one map point, as examples/operating_map/map.rs computes them."""
    left, right = p["statistics"]
    return {
        "speed_point": p["speed_point"],
        "torque_level": p["torque_level"],
        "speed_rpm": p["speed_rpm"],
        "torque_fraction": p["torque_fraction"],
        "motor_torque": p["motor_torque"],
        "kv_max": max(left["dynamic_factor"], right["dynamic_factor"]),
        "separated_fraction": max(left["contact_loss_fraction"], right["contact_loss_fraction"]),
        "back_side_fraction": max(left["back_side_fraction"], right["back_side_fraction"]),
        "dynamic_factor_l": left["dynamic_factor"],
        "dynamic_factor_r": right["dynamic_factor"],
        "contact_loss_fraction_l": left["contact_loss_fraction"],
        "contact_loss_fraction_r": right["contact_loss_fraction"],
        "rms_force_l": left["rms_force"],
        "rms_force_r": right["rms_force"],
        "max_force_l": left["max_force"],
        "max_force_r": right["max_force"],
        "simulated_seconds": p["simulated_seconds"],
    }


def write_map(points, path):
    """operating_map.csv, the columns of the Rust example's, in its row order."""
    with open(path, "w") as f:
        f.write(",".join(MAP_COLUMNS) + "\n")
        for p in points:
            row = map_row(p)
            f.write(",".join(repr(row[c]) for c in MAP_COLUMNS) + "\n")


def write_map_figure(points, paper_torque, path):
    """operating_map.png: heat maps of K_v and of the fraction of time separated."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    rows = [map_row(p) for p in points]
    speeds = sorted({(r["speed_point"], r["speed_rpm"]) for r in rows})
    levels = sorted({(r["torque_level"], r["torque_fraction"]) for r in rows})
    fig, axes = plt.subplots(2, 1, figsize=(14, 12))
    for ax, key, title in zip(axes, ("kv_max", "separated_fraction"),
                              ("largest dynamic factor K_v = max F_i / F_st,i",
                               "fraction of time separated (contact loss)")):
        grid = np.full((len(levels), len(speeds)), np.nan)
        for r in rows:
            grid[r["torque_level"], r["speed_point"]] = r[key]
        mesh = ax.pcolormesh([s for _, s in speeds], [f for _, f in levels], grid,
                             shading="nearest", cmap="viridis")
        fig.colorbar(mesh, ax=ax)
        ax.set_title(title)
        ax.set_xlabel("pinion speed (rpm)")
        ax.set_ylabel(f"motor torque T_p / {paper_torque:g} N m")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
