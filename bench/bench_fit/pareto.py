#!/usr/bin/env python3
"""The error-vs-FLOPs table (docs/fitting.md) and Pareto plot (docs/tradeoff.md) from run_pareto.sh.

    python3 bench/bench_fit/pareto.py OUT_DIR [docs/images/pareto-fit.png] [--earlier CSV] > table.md

One row per lens, one column per method, each cell "max / RMS (FLOPs)": the image path's sensor
position |(dx, dy)| in um over its plausible domain and the whole system's FLOPs per ray. The plot
(needs matplotlib, Debian's python3-matplotlib) is max error (log) against FLOPs per ray, one
colour per lens, one marker per method, with the 4.7 um line (half a pixel of a 4K frame on a
36 mm sensor). --earlier CSV (bench/bench_fit/pareto-earlier.csv) fills the cells OUT_DIR lacks
with figures measured before, with the same commands; the table marks them with a dagger.
"""
import csv
import glob
import os
import re
import sys

GOAL_UM = 4.7
# (cell, column title, plot marker); "taylor7" is read from dense7's tay_* columns.
METHODS = [
    ("taylor7", "Taylor 7", "X"),
    ("dense5", "dense 5", "v"),
    ("dense7", "dense 7", "o"),
    ("sparse600", "sparse 600", "<"),
    ("sparse1211", "sparse 1211", "s"),
    ("sparse2422", "sparse 2422", "D"),
    ("stop7", "stop plane, dense 7", "^"),
    ("stopsparse1211", "stop plane, sparse 1211", "P"),
    ("rings7", "3 field rings, dense 7 ¹", "*"),
]
LENSES = [
    ("brendel-tessar", "tessar"), ("double-gauss", "double Gauss"), ("double-gauss-1930", "double Gauss 1930"),
    ("double-gauss-angenieux", "Angenieux f/1.1"), ("petzval", "Petzval"), ("petzval-kodak", "Kodak Petzval"),
    ("kreitzer-tele", "Kreitzer tele 400"), ("lensbaby", "lensbaby"), ("edmund-nt32-921", "Edmund NT32-921"),
    ("edmund-nt49-291", "Edmund NT49-291"), ("biconvex-100", "biconvex singlet"), ("wideangle", "wideangle"),
    ("wideangle-ii", "wideangle-ii"),
    ("wideangle-1971", "wideangle-1971"), ("fisheye", "fisheye (220°)"), ("fisheye-ii", "fisheye-ii"),
    ("fisheye-iii", "fisheye-iii (270°)"), ("fisheye-aspherical", "fisheye-aspherical"),
]
GOAL_LENSES = {"wideangle", "double-gauss-angenieux", "fisheye-ii"}


def read_polyc_fit(path):
    """{'max', 'rms', 'flops', 'tay_max', 'tay_rms', 'tay_flops', 'time'} of the image line."""
    for line in open(path):
        p = line.split()
        if p and p[0] == "image" and len(p) >= 10:
            return {"max": float(p[2]), "rms": float(p[3]), "flops": int(p[5]), "tay_max": float(p[6]),
                    "tay_rms": float(p[7]), "tay_flops": int(p[8]), "time": float(p[9])}
    return None


def read_rings(path):
    """The pw3 and global minimax rows of a bench_fit --pieces run (x and y FLOPs), ring jumps."""
    rows, jumps = {}, ""
    for line in open(path):
        if line.startswith("#   ring boundaries"):
            jumps = line.split(":", 1)[1].strip()
            continue
        if line.startswith("#") or line.startswith("lens"):
            continue
        p = line.split()
        i = next((k for k, t in enumerate(p) if t in ("pupil", "vertex", "stop")), None)
        if i is None:
            continue
        rows[p[i + 2]] = {"flops": int(p[i + 4]), "max": float(p[-3]), "rms": float(p[-2]), "time": float(p[-1])}
    pw = rows.get("pw3-minimax")
    if pw:
        pw["global"] = rows.get("minimax")
        pw["jumps"] = jumps
    return pw


def chosen_map(log):
    m = re.search(r"note: field map auto \([^)]*\): (\w+)", open(log).read()) if os.path.exists(log) else None
    return m.group(1) if m else None


def read_earlier(path):
    """{lens: {cell: figures}} from a CSV of earlier measurements (lines starting with # skipped)."""
    res = {}
    for row in csv.DictReader(line for line in open(path) if not line.startswith("#")):
        r = {"max": float(row["max_um"]), "rms": float(row["rms_um"]), "flops": int(row["flops"]), "earlier": True}
        if row.get("map"):
            r["map"] = row["map"]
        res.setdefault(row["lens"], {})[row["cell"]] = r
    return res


def field_map(stem):
    """The field map of a cell: the one its command names, or the one `auto` chose."""
    cmd = open(stem + ".cmd").read().split() if os.path.exists(stem + ".cmd") else []
    given = cmd[cmd.index("--field-map") + 1] if "--field-map" in cmd else None
    return chosen_map(stem + ".log") if given in (None, "auto") else given


def load(out, earlier):
    res = {}
    for lens, _ in LENSES:
        cells = dict(earlier.get(lens, {}))
        for f in glob.glob(os.path.join(out, lens + "--*.txt")):
            cell = os.path.basename(f)[len(lens) + 2:-4]
            r = read_rings(f) if cell == "rings7" else read_polyc_fit(f)
            if not r:
                continue
            if cell == "dense7":
                cells["taylor7"] = {"max": r["tay_max"], "rms": r["tay_rms"], "flops": r["tay_flops"]}
            if cell.startswith("stop"):
                r["map"] = field_map(f[:-4])
            cells[cell] = r
        # The rings fit only x and y: add what the dense degree-7 system's other outputs (stop
        # passes, T) cost over its x and y, measured in the same bench_fit call.
        rg, d7 = cells.get("rings7"), cells.get("dense7")
        if rg and rg.get("global") and d7:
            rg["flops"] = rg["flops"] + d7["flops"] - rg["global"]["flops"]
        res[lens] = cells
    return res


def fmt(v):
    return f"{v:.3g}" if v < 1000 else f"{v:,.0f}".replace(",", " ")


def cell_text(r, method):
    if not r:
        return "–"
    best = r["max"] <= GOAL_UM and method != "taylor7"
    mx = f"**{fmt(r['max'])}**" if best else fmt(r["max"])
    if r.get("earlier"):
        mx += " †"
    extra = f", {r['map']}" if r.get("map") else ""
    return f"{mx} / {fmt(r['rms'])} ({r['flops']}{extra})"


def table(res):
    lines = ["| lens | " + " | ".join(t for _, t, _ in METHODS) + " |", "|---" * (len(METHODS) + 1) + "|"]
    for lens, label in LENSES:
        if not res.get(lens):
            continue
        name = f"`{lens}`" + (" (goal)" if lens in GOAL_LENSES else "")
        lines.append(f"| {name} | " + " | ".join(cell_text(res[lens].get(m), m) for m, _, _ in METHODS) + " |")
    return "\n".join(lines)


def plot(res, png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(11, 7), dpi=110)
    colours = plt.get_cmap("tab20").colors
    for k, (lens, label) in enumerate(LENSES):
        cells = res.get(lens, {})
        colour = colours[k % len(colours)]
        for j, (m, title, marker) in enumerate(METHODS):
            r = cells.get(m)
            if r:
                # Many cells share a FLOP count (1211): spread the methods sideways (±5 %) to see them.
                ax.scatter(r["flops"] * (1 + 0.012 * (j - 4)), r["max"], color=colour, marker=marker, s=36,
                           edgecolors="black" if lens in GOAL_LENSES else "none", linewidths=0.6, zorder=3)
        # The lens's Pareto front: the least error at each cost or less.
        pts = sorted((r["flops"], r["max"]) for m, r in cells.items())
        front, best = [], float("inf")
        for f, e in pts:
            if e < best:
                front.append((f, e))
                best = e
        if len(front) > 1:
            ax.step([f for f, _ in front], [e for _, e in front], where="post", color=colour, lw=0.7, alpha=0.5)
    for k, (lens, label) in enumerate(LENSES):
        if res.get(lens):
            ax.scatter([], [], color=colours[k % len(colours)], marker="o", label=label)
    for m, title, marker in METHODS:
        ax.scatter([], [], color="black", marker=marker, label=title.replace(" ¹", ""))
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.axhline(GOAL_UM, color="red", lw=0.8, ls="--")
    ax.text(ax.get_xlim()[0] * 1.05, GOAL_UM * 1.08, "4.7 µm (half a 4K pixel on 36 mm)", fontsize=7, color="red")
    ax.axvline(2422, color="grey", lw=0.8, ls=":")
    ax.text(2422 * 1.02, ax.get_ylim()[1] * 0.5, "2422 FLOPs", fontsize=7, color="grey", rotation=90, va="top")
    ax.set_xlabel("FLOPs per ray, whole image-path system (cost_of)")
    ax.set_ylabel("max sensor-position error over the plausible domain (µm)")
    ax.set_title("polyc fit, image path: error vs FLOPs per ray\n(black rim: the issue's goal lenses; lines: each lens's Pareto front)")
    ax.legend(fontsize=7, ncol=2, loc="center left", bbox_to_anchor=(1.01, 0.5))
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(png)


def main():
    args = sys.argv[1:]
    earlier = {}
    if "--earlier" in args:
        k = args.index("--earlier")
        earlier = read_earlier(args[k + 1])
        del args[k:k + 2]
    if len(args) not in (1, 2):
        sys.exit(__doc__)
    res = load(args[0], earlier)
    print(table(res))
    if len(args) == 2:
        plot(res, args[1])


if __name__ == "__main__":
    main()
