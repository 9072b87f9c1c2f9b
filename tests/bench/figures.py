#!/usr/bin/env python3
"""Runs the key Google Benchmark benchmarks of one or more builds, interleaved, and writes the
markdown table of docs/benchmarks.md: median and p99 over all repetitions of every round.

    tests/bench/figures.py --build release=build/release --build native=build/native \
        --rounds 3 --repetitions 10 --out docs/benchmarks-table.md

Each round runs every benchmark binary once per build, the builds in alternating order, so a
change in the machine's load reaches all builds alike. The time of a repetition is the one the
benchmark measures: its manual time where it sets one (run names ending in /manual_time), its
wall time where it uses real time (/real_time), else its CPU time. p99 is the nearest rank
(with fewer than 100 repetitions, the slowest), the definition of
tests/bench/support/percentile_statistic.hpp. A benchmark whose registration reports
aggregates only contributes one median per round; its p99 is then not known ("n/a").
"""

import argparse
import json
import math
import os
import statistics
import subprocess
import sys

# Sets of (binary, filter, row labels by run name). The filter is a Google Benchmark regular
# expression; without labels every benchmark the filter selects is a row, under its own name.
KEY_BENCHMARKS = [
    ("qp_bench", "^BM_NmpcQp/", {
        "BM_NmpcQp/riccati_ipm_cold": "QP solve, riccati_ipm, NMPC QP N = 15, cold",
        "BM_NmpcQp/riccati_ipm_warm": "QP solve, riccati_ipm, NMPC QP N = 15, warm",
        "BM_NmpcQp/sparse_ipm_cold": "QP solve, sparse_ipm, NMPC QP N = 15, cold",
        "BM_NmpcQp/sparse_ipm_warm": "QP solve, sparse_ipm, NMPC QP N = 15, warm",
    }),
    ("nmpc_bench", "^nmpc_(feedback|prepare)", {
        "nmpc_feedback/iterations:2000/manual_time": "`nmpc_feedback` (closed loop, RTI)",
        "nmpc_prepare/iterations:2000/manual_time": "`nmpc_prepare`",
    }),
    ("nmhe_bench", "^BM_nmhe_(feedback|prepare)", {
        "BM_nmhe_feedback/manual_time": "`nmhe_feedback`",
        "BM_nmhe_prepare/manual_time": "`nmhe_prepare`",
    }),
    ("ekf_bench", "^ekf_update/rk4_substeps:1$", {
        "ekf_update/rk4_substeps:1": "`ekf_update` (1 RK4 step)",
    }),
]
# `--set key`: the table of docs/benchmarks.md; `--set <binary without _bench>`: every benchmark
# of that binary, the table of the doc that describes it.
SETS = {"key": KEY_BENCHMARKS}
for whole_binary in ("qp", "lmpc", "nmhe", "ekf", "udp", "preparation_worker", "pure_pursuit"):
    SETS[whole_binary] = [(whole_binary + "_bench", ".", None)]

UNIT_TO_US = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}


def p99(values):
    ordered = sorted(values)
    rank = max(1, math.ceil(0.99 * len(ordered)))
    return ordered[rank - 1]


def run_binary(path, bench_filter, repetitions, min_time_s):
    command = [path, "--benchmark_filter=" + bench_filter,
               "--benchmark_repetitions=%d" % repetitions,
               "--benchmark_min_time=%g" % min_time_s, "--benchmark_format=json"]
    done = subprocess.run(command, check=True, capture_output=True, text=True)
    return json.loads(done.stdout)["benchmarks"]


def clock_of(run_name):
    """manual (the benchmark's own clock), wall (UseRealTime) or CPU."""
    if run_name.endswith("/manual_time"):
        return "manual"
    return "wall" if run_name.endswith("/real_time") else "CPU"


def repetition_time_us(row):
    field = "cpu_time" if clock_of(row["run_name"]) == "CPU" else "real_time"
    return row[field] * UNIT_TO_US[row["time_unit"]]


def collect(binary, rows, samples, round_medians, seen, iterations):
    """Adds one run's repetitions to `samples`, or its median when it reports aggregates only;
    `seen` keeps the run names in order, `iterations` their QP iteration counters."""
    names_with_repetitions = {row["run_name"] for row in rows if row["run_type"] == "iteration"}
    for row in rows:
        name = row["run_name"]
        timed = row["run_type"] == "iteration" or row.get("aggregate_name") == "median"
        if timed and name not in seen:
            seen.append(name)
        # qp_bench's counter is "iterations" (JSON has no other key for it), the others'
        # "qp_iterations"; every row also has Google Benchmark's own iteration count.
        counter = "iterations" if binary == "qp_bench" else "qp_iterations"
        if counter in row and (row["run_type"] == "iteration" or
                               (timed and counter == "qp_iterations")):
            iterations[name] = row[counter]
        if row["run_type"] == "iteration":
            samples.setdefault(name, []).append(repetition_time_us(row))
        elif row.get("aggregate_name") == "median" and name not in names_with_repetitions:
            round_medians.setdefault(name, []).append(repetition_time_us(row))


def machine_line():
    model = "unknown CPU"
    with open("/proc/cpuinfo") as cpuinfo:
        for line in cpuinfo:
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    return "%s, %d cores" % (model, os.cpu_count())


def load_average():
    with open("/proc/loadavg") as loadavg:
        return loadavg.read().split()[0]


def cell(value):
    if value is None:
        return "n/a"
    return "%.3g us" % value if value < 100 else "%.0f us" % value


def rows_of(benchmark_set, seen):
    """(run name, label) of every row, in the order of the set, then of the runs."""
    rows = []
    for binary, _, labels in benchmark_set:
        if labels is None:
            rows += [(name, "`%s`" % name) for name in seen[binary]]
        else:
            rows += list(labels.items())
    return rows


def table(builds, results, rows, iterations):
    counted = any(name in iterations for name, _ in rows)
    header = "| benchmark | clock |" + (" QP iterations |" if counted else "")
    rule = "| --- | --- |" + (" --- |" if counted else "")
    for name, _ in builds:
        header += " %s median | %s p99 |" % (name, name)
        rule += " --- | --- |"
    if len(builds) == 2:
        header += " %s / %s (median) |" % (builds[1][0], builds[0][0])
        rule += " --- |"
    lines = [header, rule]
    for run_name, label in rows:
        clock = clock_of(run_name)
        count = iterations.get(run_name)
        line = "| %s | %s |" % (label, clock)
        if counted:
            line += " %s |" % ("" if count is None else "%.3g" % count)
        medians = []
        for build_name, _ in builds:
            median, tail = results[build_name].get(run_name, (None, None))
            medians.append(median)
            line += " %s | %s |" % (cell(median), cell(tail))
        if len(builds) == 2:
            ratio = (medians[1] / medians[0]) if None not in medians else None
            line += " %s |" % ("n/a" if ratio is None else "%.2f" % ratio)
        lines.append(line)
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--build", action="append", required=True, metavar="NAME=DIR",
                        help="a build directory with bench/ binaries (repeat for more builds)")
    parser.add_argument("--set", choices=sorted(SETS), default="key", dest="benchmark_set",
                        help="key: docs/benchmarks.md; qp, lmpc, ...: every benchmark of "
                        "that binary")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--repetitions", type=int, default=10)
    parser.add_argument("--min-time", type=float, default=0.2, dest="min_time_s",
                        help="--benchmark_min_time of each repetition, s")
    parser.add_argument("--out", help="write the table here as well as to stdout")
    arguments = parser.parse_args()
    builds = [tuple(spec.split("=", 1)) for spec in arguments.build]
    benchmark_set = SETS[arguments.benchmark_set]
    seen = {binary: [] for binary, _, _ in benchmark_set}
    iterations = {}

    samples = {name: {} for name, _ in builds}
    round_medians = {name: {} for name, _ in builds}
    load_before = load_average()
    for round_index in range(arguments.rounds):
        order = builds if round_index % 2 == 0 else list(reversed(builds))
        for binary, bench_filter, _ in benchmark_set:
            for build_name, directory in order:
                print("round %d: %s %s" % (round_index + 1, build_name, binary), file=sys.stderr)
                rows = run_binary(os.path.join(directory, "bench", binary), bench_filter,
                                  arguments.repetitions, arguments.min_time_s)
                collect(binary, rows, samples[build_name], round_medians[build_name], seen[binary],
                        iterations)
    load_after = load_average()

    results = {}
    for build_name, _ in builds:
        results[build_name] = {}
        for run_name, values in samples[build_name].items():
            results[build_name][run_name] = (statistics.median(values), p99(values))
        for run_name, values in round_medians[build_name].items():
            results[build_name][run_name] = (statistics.median(values), None)

    command = "tests/bench/figures.py " + " ".join(
        ["--set %s" % arguments.benchmark_set] +
        ["--build %s" % spec for spec in arguments.build] +
        ["--rounds %d" % arguments.rounds, "--repetitions %d" % arguments.repetitions,
         "--min-time %g" % arguments.min_time_s])
    text = "\n".join([
        table(builds, results, rows_of(benchmark_set, seen), iterations), "",
        "`%s`; %d rounds x %d repetitions per build; %s; load average %s before, %s after." % (
            command, arguments.rounds, arguments.repetitions, machine_line(), load_before,
            load_after), ""])
    sys.stdout.write(text)
    if arguments.out:
        with open(arguments.out, "w") as out:
            out.write(text)


if __name__ == "__main__":
    main()
