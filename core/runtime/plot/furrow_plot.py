"""`furrow plot`: the paper's Fig. 4 for one or several runs, overlaid, and box plots of the
tracking error per cell for a sweep directory (docs/plots.md).

    python3 furrow_plot.py --out DIR [--svg] DIR...

Writes DIR/fig4.png (and .svg), DIR/sweep_boxplots.png for sweep directories, and
DIR/plots.json listing each file with its pixel size and panel count. Exit status: 0 written,
11 a run's file or column is missing or malformed, 10 matplotlib is not installed."""

import argparse
import json
import math
import os
import sys

import furrow_runs as fr

EXIT_NO_MATPLOTLIB = 10
FIG4_SIZE_IN = (15.0, 9.0)
SWEEP_SIZE_IN = (12.0, 5.0)
DPI = 100  # 1500 x 900 px for Fig. 4, 1200 x 500 px for the box plots.


def _segment_spans(t, segment):
    """(start, end) of each stretch of curve, for shading."""
    spans, start = [], None
    for time, name in zip(t, segment):
        if name == "curve" and start is None:
            start = time
        elif name != "curve" and start is not None:
            spans.append((start, time))
            start = None
    if start is not None:
        spans.append((start, t[-1]))
    return spans


def _actual(run, body):
    """The body's actual path: the truth when simulated, else the measured GNSS position."""
    source = "true" if run.has(f"true_x{body}") else "meas"
    return (run.column(f"{source}_x{body}", f"the {body}'s path"),
            run.column(f"{source}_y{body}", f"the {body}'s path"))


def _longest(runs):
    """The run that drew the longest: its reference and segments cover every other run's."""
    return max(runs, key=lambda run: len(run.column("t", "the time axis")))


def draw_path(axis, runs, body, title):
    first = _longest(runs)
    axis.plot(first.column(f"ref_x{body}", "the reference path"),
              first.column(f"ref_y{body}", "the reference path"), "k--", lw=1.2, label="reference")
    for run in runs:
        x, y = _actual(run, body)
        axis.plot(x, y, lw=1.0, label=run.label)
    axis.set(title=title, xlabel="x (m)", ylabel="y (m)")
    axis.set_aspect("equal", adjustable="datalim")
    axis.legend(fontsize=7, loc="best")


def draw_error(axis, runs, body, title):
    first = _longest(runs)
    t = first.column("t", "the error plot")
    for start, end in _segment_spans(t, first.column("segment", "the straight/curve shading")):
        axis.axvspan(start, end, color="0.9", lw=0)
    for run in runs:
        axis.plot(run.column("t", "the error plot"),
                  [100.0 * e for e in run.column(f"err_{body}_m", "the error plot")],
                  lw=1.0, label=run.label)
    axis.set(title=title + " (shaded: curve)", xlabel="t (s)", ylabel="Euclidean error (cm)")
    axis.set_ylim(bottom=0)
    axis.legend(fontsize=7, loc="upper right")


def draw_commands(axis, runs):
    bounds = runs[0].bounds()
    hp_axis = axis.twinx()
    for index, run in enumerate(runs):
        t = run.column("t", "the commands plot")
        style = ["-", "--", ":", "-."][index % 4]
        for name, colour in (("cmd_delta_t", "C0"), ("cmd_delta_i", "C1")):
            values = run.column(name, "the commands plot")
            axis.plot(t, [math.degrees(v) for v in values], style, color=colour, lw=1.0,
                      label=f"{name[4:]} {run.label}")
        hp_axis.plot(t, run.column("cmd_hp", "the commands plot"), style, color="C2", lw=1.0,
                     label=f"HP {run.label}")
    for key, colour in (("tractor_steer_max_rad", "C0"), ("trailer_steer_max_rad", "C1")):
        for sign in (-1.0, 1.0):
            axis.axhline(sign * math.degrees(bounds[key]), color=colour, ls=":", lw=0.8)
    for key in ("hydrostat_min_pct", "hydrostat_max_pct"):
        hp_axis.axhline(bounds[key], color="C2", ls=":", lw=0.8)
    axis.set(title="(e) commands and their bounds (dotted)", xlabel="t (s)",
             ylabel="steering (deg)")
    hp_axis.set_ylabel("HP (%)")
    axis.legend(fontsize=6, loc="lower left")
    hp_axis.legend(fontsize=6, loc="lower right")


def draw_traction(axis, runs):
    truth = _longest(runs)
    for index, run in enumerate(runs):
        t = run.column("t", "the traction plot")
        style = ["-", "-.", ":", (0, (5, 1))][index % 4]
        for name, colour in (("mu", "C0"), ("kappa", "C1"), ("eta", "C2")):
            axis.plot(t, run.column(f"est_{name}", "the traction plot"), ls=style, color=colour,
                      lw=1.0, label=f"{name} {run.label}" if len(runs) > 1 else f"{name} estimated")
            if run is truth and run.has(f"true_{name}"):
                axis.plot(t, run.column(f"true_{name}", "the traction plot"), "--",
                          color=colour, lw=1.6, alpha=0.6, label=f"{name} truth")
    axis.set(title="(f) traction parameters", xlabel="t (s)", ylabel="coefficient")
    axis.set_ylim(0.0, 1.1)
    axis.legend(fontsize=6, loc="lower left", ncol=2)


def fig4(plt, runs):
    figure, axes = plt.subplots(2, 3, figsize=FIG4_SIZE_IN, dpi=DPI)
    names = ", ".join(r.label for r in runs)
    figure.suptitle(f"Fig. 4 — {names}", fontsize=10)
    draw_path(axes[0][0], runs, "t", "(a) tractor: reference and actual path")
    draw_path(axes[1][0], runs, "i", "(b) trailer: reference and actual path")
    draw_error(axes[0][1], runs, "tractor", "(c) tractor error")
    draw_error(axes[1][1], runs, "trailer", "(d) trailer error")
    draw_commands(axes[0][2], runs)
    draw_traction(axes[1][2], runs)
    figure.tight_layout()
    return figure, 6


def _sweep_cells(rows):
    """Groups a sweep's runs.csv rows by cell: its `cell` column, else the keys before `seed`."""
    header = list(rows[0].keys())
    if "cell" in header:
        keys = ["cell"]
    elif "seed" in header:
        keys = header[:header.index("seed")]
    else:
        keys = header[:1]
    cells = {}
    for row in rows:
        cells.setdefault(" ".join(row[k] for k in keys), []).append(row)
    return cells


def _error_column(header, body, path):
    """The cell's judged figure: the mean error after the start, else over the whole run."""
    for wanted in (f"tracking.after_start.{body}.mean_m", f"tracking.{body}.mean_m"):
        if wanted in header:
            return wanted
    for suffix in (f"{body}.mean_m", f"{body}_mean_m"):
        for name in header:
            if name.endswith(suffix):
                return name
    raise fr.RunDataError(f"{path}: missing column '{body}_mean_m' (needed for the box plots)")


def sweep_boxplots(plt, directory):
    import csv
    path = os.path.join(directory, "runs.csv")
    with open(path, newline="") as handle:
        rows = list(csv.DictReader(handle))
    if not rows:
        raise fr.RunDataError(f"{path}: no runs")
    cells = _sweep_cells(rows)
    figure, axes = plt.subplots(1, 2, figsize=SWEEP_SIZE_IN, dpi=DPI)
    for axis, body in zip(axes, ("tractor", "trailer")):
        column = _error_column(list(rows[0].keys()), body, path)
        data = [[100.0 * float(r[column]) for r in group if r[column] not in ("", "nan")]
                for group in cells.values()]
        axis.boxplot(data, vert=True)
        axis.set_xticks(range(1, len(cells) + 1), list(cells.keys()), rotation=60, ha="right",
                        fontsize=6)
        after = "after_start" in column
        axis.set(title=f"{body}: mean error per cell{' after the start' if after else ''}",
                 ylabel="mean Euclidean error (cm)")
    figure.tight_layout()
    return figure, 2


def save(figure, panels, out, stem, svg, written):
    path = os.path.join(out, stem + ".png")
    figure.savefig(path, dpi=DPI)
    width, height = (round(v * DPI) for v in figure.get_size_inches())
    written.append({"file": stem + ".png", "width_px": width, "height_px": height,
                    "panels": panels})
    if svg:
        figure.savefig(os.path.join(out, stem + ".svg"))
        written.append({"file": stem + ".svg", "panels": panels})


def draw_all(plt, directories, out, svg):
    written = []
    sweeps = [d for d in directories if os.path.exists(os.path.join(d, "runs.csv"))]
    runs = [fr.Run(d, need_summary=False) for d in directories if d not in sweeps]
    if runs:
        save(*fig4(plt, runs), out, "fig4", svg, written)
    for index, directory in enumerate(sweeps):
        stem = "sweep_boxplots" if len(sweeps) == 1 else f"sweep_boxplots_{index + 1}"
        save(*sweep_boxplots(plt, directory), out, stem, svg, written)
    return written


def main(argv):
    parser = argparse.ArgumentParser(prog="furrow plot")
    parser.add_argument("--out", required=True)
    parser.add_argument("--svg", action="store_true")
    parser.add_argument("directories", nargs="+")
    arguments = parser.parse_args(argv)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("furrow plot: matplotlib is not installed (Debian: python3-matplotlib; "
              "cmake/bootstrap.sh installs it)", file=sys.stderr)
        return EXIT_NO_MATPLOTLIB
    os.makedirs(arguments.out, exist_ok=True)
    try:
        written = draw_all(plt, arguments.directories, arguments.out, arguments.svg)
    except fr.RunDataError as error:
        print(f"furrow plot: {error}", file=sys.stderr)
        return fr.EXIT_RUN_DATA
    with open(os.path.join(arguments.out, "plots.json"), "w") as handle:
        json.dump({"files": written}, handle, indent=1)
    for entry in written:
        size = f", {entry['width_px']} x {entry['height_px']} px" if "width_px" in entry else ""
        print(f"  {os.path.join(arguments.out, entry['file'])} ({entry['panels']} panels{size})")
    return fr.EXIT_OK


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
