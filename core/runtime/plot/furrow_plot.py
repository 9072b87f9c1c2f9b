"""`furrow plot`: the paper's Fig. 4 for one or several runs, overlaid, and for a sweep directory
the envelope map (a scenario cell per row, a strategy per column) and box plots of the tracking
error per cell (docs/compare.md).

    python3 furrow_plot.py --out DIR [--svg] DIR...

Writes DIR/fig4.png (and .svg), DIR/sweep_envelope.png and DIR/sweep_boxplots.png for sweep
directories, and DIR/plots.json listing each file with its pixel size and panel count. Exit status: 0 written,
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
ENVELOPE_COLUMN_IN, ENVELOPE_ROW_IN, ENVELOPE_MARGIN_IN = 2.4, 0.42, (4.6, 1.6)
ENVELOPE_SCALE_CM = (1.0, 100.0)  # The envelope map's colour scale (log), cm.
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


def _worst_mean_cm(figures):
    """The worst seed's largest after-start mean, tractor or trailer, straight or curve, in cm."""
    worst = None
    for body in ("tractor", "trailer"):
        for segment in ("straight_mean_m", "curve_mean_m"):
            figure = figures.get(f"tracking.after_start.{body}.{segment}") or {}
            value = figure.get("worst")
            if isinstance(value, (int, float)) and math.isfinite(value):
                worst = value if worst is None else max(worst, value)
    return None if worst is None else 100.0 * worst


def _worst_max_cm(figures):
    values = [(figures.get(f"tracking.after_start.{body}.max_m") or {}).get("worst")
              for body in ("tractor", "trailer")]
    values = [v for v in values if isinstance(v, (int, float)) and math.isfinite(v)]
    return 100.0 * max(values) if values else None


def _envelope_grid(summary, path):
    """(row labels, strategies, {(row, strategy): cell}) from a sweep's summary.json."""
    cells = summary.get("cells")
    if not isinstance(cells, list) or not cells:
        raise fr.RunDataError(f"{path}: no 'cells' (needed for the envelope map)")
    rows, strategies, grid = [], [], {}
    for cell in cells:
        keys = cell.get("keys") or {}
        label = cell.get("scenario", "?") + "".join(
            f"\n{k.split('.')[-1]}={v}" for k, v in sorted(keys.items()))
        if label not in rows:
            rows.append(label)
        if cell.get("strategy") not in strategies:
            strategies.append(cell.get("strategy"))
        grid[(label, cell.get("strategy"))] = cell
    return rows, strategies, grid


def _envelope_text(cell):
    mean_cm, max_cm = _worst_mean_cm(cell["figures"]), _worst_max_cm(cell["figures"])
    text = "-" if mean_cm is None else f"{mean_cm:.1f}"
    if max_cm is not None:
        text += f" ({max_cm:.0f})"
    troubles = []
    if cell.get("left_track"):
        troubles.append(f"left {cell['left_track']}/{cell['runs']}")
    if cell.get("failed"):
        troubles.append(f"failed {cell['failed']}/{cell['runs']}")
    return text + ("\n" + ", ".join(troubles) if troubles else "")


def sweep_envelope(plt, directory):
    """The envelope at a glance: the colour is the worst seed's largest after-start mean (cm, log
    scale); each square reads mean (max) in cm, and the runs that left the track or failed.
    Cells beyond the traction-limited speed (not reachable) are hatched."""
    from matplotlib.colors import LogNorm
    path = os.path.join(directory, "summary.json")
    with open(path) as handle:
        rows, strategies, grid = _envelope_grid(json.load(handle), path)
    size = (ENVELOPE_MARGIN_IN[0] + ENVELOPE_COLUMN_IN * len(strategies),
            ENVELOPE_MARGIN_IN[1] + ENVELOPE_ROW_IN * len(rows))
    figure, axis = plt.subplots(figsize=size, dpi=DPI)
    norm = LogNorm(*ENVELOPE_SCALE_CM)
    colours = plt.get_cmap("RdYlGn_r")
    for i, row in enumerate(rows):
        for j, strategy in enumerate(strategies):
            cell = grid.get((row, strategy))
            if cell is None:
                continue
            mean_cm = _worst_mean_cm(cell["figures"])
            shade = colours(norm(min(max(mean_cm, ENVELOPE_SCALE_CM[0]), ENVELOPE_SCALE_CM[1])))\
                if mean_cm is not None else (0.85, 0.85, 0.85, 1.0)
            axis.add_patch(plt.Rectangle((j, i), 1, 1, facecolor=shade, edgecolor="white",
                                         hatch=None if cell.get("reachable") else "//"))
            luminance = 0.299 * shade[0] + 0.587 * shade[1] + 0.114 * shade[2]
            axis.text(j + 0.5, i + 0.5, _envelope_text(cell), ha="center", va="center",
                      fontsize=7, color="white" if luminance < 0.45 else "black")
    axis.set_xlim(0, len(strategies))
    axis.set_ylim(len(rows), 0)
    axis.set_xticks([j + 0.5 for j in range(len(strategies))], strategies)
    axis.xaxis.tick_top()
    axis.set_yticks([i + 0.5 for i in range(len(rows))], rows, fontsize=7)
    axis.tick_params(length=0)
    bar = figure.colorbar(plt.cm.ScalarMappable(norm=norm, cmap=colours), ax=axis, shrink=0.6)
    bar.set_label("worst seed's largest mean error after the start (cm)")
    axis.set_title("envelope: mean (max) error after the start, cm; hatched = not reachable",
                   fontsize=9, pad=24)
    figure.tight_layout()
    return figure, 1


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
        suffix = "" if len(sweeps) == 1 else f"_{index + 1}"
        if os.path.exists(os.path.join(directory, "summary.json")):
            save(*sweep_envelope(plt, directory), out, "sweep_envelope" + suffix, svg, written)
        save(*sweep_boxplots(plt, directory), out, "sweep_boxplots" + suffix, svg, written)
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
