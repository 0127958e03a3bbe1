"""The files of examples/sweep_dask.py: `statistics.csv`, `poincare.csv` and the figures
`bifurcation.png` and `dynamic_factor.png`, in the columns and layout of the Rust sweep
(docs/sweeps.md). Only the client writes them, so the workers never import this module.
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
