"""`furrow compare`: the paper's tables side by side for several runs.

    python3 furrow_compare.py --out DIR RUN_DIR...

Prints the tables as markdown and writes DIR/compare.md and DIR/compare.json (docs/compare.md).
Figures summary.json has are taken from it unchanged; the rest (p99 times, diagnostics,
steering at its bound, estimation errors, `after_start` when the summary lacks it) come from
log.csv."""

import argparse
import json
import math
import os
import sys

import furrow_runs as fr

COMPONENTS = (("estimator", "est"), ("controller", "ctl"))
STEERING_BOUND_TOLERANCE_RAD = 1e-3  # As summary.json's steering_at_bound.


def tracking(run):
    table = run.summary.get("tracking")
    if not table:
        raise fr.RunDataError(f"{run.directory}/summary.json: no 'tracking' table")
    keys = ("straight_mean_m", "curve_mean_m", "mean_m", "max_m")
    result = {body: {k: table[body].get(k) for k in keys} for body in ("tractor", "trailer")}
    result["source"] = table.get("source")
    return result


def _summary_after_start(run):
    table = run.summary.get("tracking", {})
    shared = table.get("after_start") or run.summary.get("after_start")
    bodies = {}
    for body in ("tractor", "trailer"):
        found = (shared or {}).get(body) or table.get(body, {}).get("after_start")
        if not isinstance(found, dict):
            return None
        bodies[body] = {k: found.get(k) for k in ("straight_mean_m", "curve_mean_m", "mean_m")}
    bodies["settle_s"] = (shared or {}).get("settle_s")
    bodies["source"] = "summary.json"
    return bodies


def after_start(run, settle_s):
    """Tracking means over t >= settle_s: summary.json's when it has them, else from log.csv."""
    found = _summary_after_start(run)
    if found:
        return found
    t = run.column("t", "the tracking after the start")
    segment = run.column("segment", "the tracking after the start")
    result = {"settle_s": settle_s, "source": "log.csv"}
    for body in ("tractor", "trailer"):
        error = run.column(f"err_{body}_m", "the tracking after the start")
        kept = [(s, e) for ti, s, e in zip(t, segment, error) if ti >= settle_s]
        result[body] = {
            "straight_mean_m": fr.mean([e for s, e in kept if s == "straight"]),
            "curve_mean_m": fr.mean([e for s, e in kept if s == "curve"]),
            "mean_m": fr.mean([e for _, e in kept]),
        }
    return result


def component_timing(run, role, prefix):
    timing = run.summary.get("timing_us", {})
    plugin = run.summary.get(role, "?")
    prepare = run.column(f"{prefix}_prepare_us", "Table I")
    feedback = run.column(f"{prefix}_feedback_us", "Table I")
    total = [p + f for p, f in zip(prepare, feedback)]
    prepare_mean = timing.get(f"{prefix}_prepare", {}).get("mean")
    feedback_mean = timing.get(f"{prefix}_feedback", {}).get("mean")
    both = prepare_mean is not None and feedback_mean is not None
    paper = fr.PAPER_TABLE_I_MS.get(plugin)
    return {
        "plugin": plugin,
        "prepare_us": {"mean": prepare_mean, "p99": fr.percentile(prepare, 0.99)},
        "feedback_us": {"mean": feedback_mean, "p99": fr.percentile(feedback, 0.99)},
        "total_us": {"mean": prepare_mean + feedback_mean if both else None,
                     "p99": fr.percentile(total, 0.99)},
        "paper_us": None if paper is None else {
            "prepare": 1000.0 * paper[0], "feedback": 1000.0 * paper[1],
            "total": 1000.0 * (paper[0] + paper[1])},
        "kkt_residual_mean": fr.mean(run.columns.get(f"{prefix}_kkt_residual", [])),
        "paper_kkt_residual_mean": fr.PAPER_KKT.get(plugin),
        "qp_iterations_mean": fr.mean(run.columns.get(f"{prefix}_qp_iterations", [])),
        "qp_iterations_max": max((v for v in run.columns.get(f"{prefix}_qp_iterations", [])
                                  if isinstance(v, float) and not math.isnan(v)), default=None),
    }


def steering_at_bound(run):
    """summary.json's `steering_at_bound` shares when it has them, else from log.csv."""
    found = run.summary.get("steering_at_bound")
    if isinstance(found, dict) and "tractor_share" in found:
        return {"tractor": found.get("tractor_share"), "trailer": found.get("trailer_share"),
                "bounds_rad": {"tractor": found.get("tractor_limit_rad"),
                               "trailer": found.get("trailer_limit_rad")},
                "source": "summary.json"}
    bounds = run.bounds()
    shares = {}
    for body, key in (("tractor", "tractor_steer_max_rad"), ("trailer", "trailer_steer_max_rad")):
        command = run.column(f"cmd_delta_{body[0]}", "the steering-at-bound share")
        finite = [abs(c) for c in command if isinstance(c, float) and not math.isnan(c)]
        at_bound = [c >= bounds[key] - STEERING_BOUND_TOLERANCE_RAD for c in finite]
        shares[body] = sum(at_bound) / len(at_bound) if at_bound else None
    shares["bounds_rad"] = {"tractor": bounds["tractor_steer_max_rad"],
                            "trailer": bounds["trailer_steer_max_rad"]}
    shares["source"] = "log.csv"
    return shares


def _wrapped(angle):
    return math.atan2(math.sin(angle), math.cos(angle))


def estimation(run):
    """Mean absolute estimation errors against the simulated truth; None without truth."""
    if not run.has("true_xt"):
        return None
    c = run.columns
    need = "the estimation errors"
    for name in ("est_xt", "est_yt", "est_xi", "est_yi", "est_psit", "est_v", "est_mu"):
        run.column(name, need)
    result = {
        "tractor_position_m": fr.mean([math.hypot(a - b, p - q) for a, b, p, q in
                                       zip(c["est_xt"], c["true_xt"], c["est_yt"], c["true_yt"])]),
        "trailer_position_m": fr.mean([math.hypot(a - b, p - q) for a, b, p, q in
                                       zip(c["est_xi"], c["true_xi"], c["est_yi"], c["true_yi"])]),
        "tractor_yaw_rad": fr.mean([abs(_wrapped(a - b)) for a, b in
                                    zip(c["est_psit"], c["true_psit"])]),
        "speed_mps": fr.mean([abs(a - b) for a, b in zip(c["est_v"], c["true_v"])]),
    }
    summary = run.summary.get("estimation", {})
    for name in ("mu", "kappa", "eta"):
        # summary.json's figure when it has one (the same mean over the usable ticks).
        from_summary = summary.get(name, {}).get("mean_abs") if summary else None
        result[name] = from_summary if from_summary is not None else fr.mean(
            [abs(a - b) for a, b in zip(c[f"est_{name}"], c[f"true_{name}"])])
    return result


def counts(run):
    keys = ("ticks", "fallbacks", "deadline_misses", "phase_deadline_misses", "overruns",
            "estimator_failures", "controller_failures")
    return {k: run.summary.get(k) for k in keys}


def figures(run, settle_s):
    s = run.summary
    return {
        "label": run.label, "directory": run.directory, "config": s.get("config"),
        "estimator": s.get("estimator"), "controller": s.get("controller"),
        "hardware": s.get("hardware"), "seed": s.get("seed"), "outcome": s.get("outcome"),
        "tracking": tracking(run), "after_start": after_start(run, settle_s),
        "timing": {role: component_timing(run, role, prefix) for role, prefix in COMPONENTS},
        "counts": counts(run), "steering_at_bound_share": steering_at_bound(run),
        "estimation_error": estimation(run),
    }


def _fmt(value, scale=1.0, digits=1):
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "-"
    return f"{value * scale:.{digits}f}"


def _table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(cell) for cell in row) + " |" for row in rows]
    return "\n".join(lines)


def tracking_table(runs):
    header = ["run", "strategy", "seed", "tractor straight", "tractor curve", "tractor mean",
              "trailer straight", "trailer curve", "trailer mean",
              "after start: tractor str./curve", "trailer str./curve"]
    rows = []
    for r in runs:
        t, a = r["tracking"], r["after_start"]
        rows.append([r["label"], f"{r['estimator']} + {r['controller']}", r["seed"]] +
                    [_fmt(t[b][k], 100) for b in ("tractor", "trailer")
                     for k in ("straight_mean_m", "curve_mean_m", "mean_m")] +
                    [f"{_fmt(a[b]['straight_mean_m'], 100)} / {_fmt(a[b]['curve_mean_m'], 100)}"
                     for b in ("tractor", "trailer")])
    for name, paper in fr.PAPER_TRACKING.items():
        rows.append([f"paper (field): {name}", "", ""] +
                    [v for b in ("tractor", "trailer")
                     for v in (_fmt(paper[b][0], 100, 2), _fmt(paper[b][1], 100, 2), "-")] +
                    ["-", "-"])
    settle = runs[0]["after_start"].get("settle_s") if runs else None
    return ("Tracking: mean Euclidean error, cm (after start: t >= "
            f"{_fmt(settle, 1, 0)} s)\n\n" + _table(header, rows))


def timing_table(runs):
    header = ["run", "component", "plugin", "prepare mean / p99", "feedback mean / p99",
              "total mean / p99", "paper prepare / feedback / total", "mean KKT residual",
              "paper KKT", "QP iterations mean / max"]
    rows = []
    for r in runs:
        for role, _ in COMPONENTS:
            c = r["timing"][role]
            paper = c["paper_us"]
            rows.append([
                r["label"], role, c["plugin"],
                *(f"{_fmt(c[k]['mean'])} / {_fmt(c[k]['p99'])}"
                  for k in ("prepare_us", "feedback_us", "total_us")),
                "-" if paper is None else " / ".join(
                    _fmt(paper[k]) for k in ("prepare", "feedback", "total")),
                "-" if c["kkt_residual_mean"] is None else f"{c['kkt_residual_mean']:.2e}",
                f"{c['paper_kkt_residual_mean']:.3g}" if c["paper_kkt_residual_mean"] else "-",
                f"{_fmt(c['qp_iterations_mean'], 1, 2)} / {_fmt(c['qp_iterations_max'], 1, 0)}"])
    return ("Table I: execution times, us (paper: ACADO + qpOASES on a 2.26 GHz Core2 Quad)\n\n"
            + _table(header, rows))


def robustness_table(runs):
    header = ["run", "ticks", "fallbacks", "deadline misses", "phase deadline misses",
              "steering at bound: tractor / trailer %", "est. error: tractor pos. cm",
              "trailer pos. cm", "yaw mrad", "speed cm/s", "mu / kappa / eta"]
    rows = []
    for r in runs:
        c, s, e = r["counts"], r["steering_at_bound_share"], r["estimation_error"] or {}
        rows.append([
            r["label"], c["ticks"], c["fallbacks"], c["deadline_misses"],
            c["phase_deadline_misses"], f"{_fmt(s['tractor'], 100)} / {_fmt(s['trailer'], 100)}",
            _fmt(e.get("tractor_position_m"), 100), _fmt(e.get("trailer_position_m"), 100),
            _fmt(e.get("tractor_yaw_rad"), 1000), _fmt(e.get("speed_mps"), 100),
            " / ".join(_fmt(e.get(k), 1, 3) for k in ("mu", "kappa", "eta"))])
    return ("Fallbacks, deadline misses, steering at its bound, estimation errors against "
            "the truth (mean absolute; '-' without truth)\n\n" + _table(header, rows))


def render(runs):
    return "\n\n".join([tracking_table(runs), timing_table(runs), robustness_table(runs)]) + "\n"


def main(argv):
    parser = argparse.ArgumentParser(prog="furrow compare")
    parser.add_argument("--out", required=True)
    parser.add_argument("--settle-s", type=float, default=fr.DEFAULT_SETTLE_S)
    parser.add_argument("runs", nargs="+")
    arguments = parser.parse_args(argv)
    try:
        runs = [figures(fr.Run(d), arguments.settle_s) for d in arguments.runs]
    except fr.RunDataError as error:
        print(f"furrow compare: {error}", file=sys.stderr)
        return fr.EXIT_RUN_DATA
    text = render(runs)
    os.makedirs(arguments.out, exist_ok=True)
    with open(os.path.join(arguments.out, "compare.md"), "w") as handle:
        handle.write(text)
    document = {"runs": runs, "paper": {"tracking_m": fr.PAPER_TRACKING,
                                        "table_i_ms": fr.PAPER_TABLE_I_MS,
                                        "kkt_residual_mean": fr.PAPER_KKT}}
    with open(os.path.join(arguments.out, "compare.json"), "w") as handle:
        json.dump(document, handle, indent=1, allow_nan=False)
    print(text, end="")
    print(f"\n  written: {os.path.join(arguments.out, 'compare.md')}, compare.json")
    return fr.EXIT_OK


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
