"""Reading Furrow run directories (log.csv, summary.json, config.toml; docs/outputs.md) and
the per-run figures `furrow compare` tabulates and `furrow plot` draws. Standard library only,
so `furrow compare` works without matplotlib."""

import csv
import json
import math
import os
import tomllib

EXIT_OK = 0
EXIT_USAGE = 2
EXIT_RUN_DATA = 11  # A run directory's file or column is missing or malformed (README).

# The paper's field figures (Kayacan et al. 2018, Sec. V), metres.
PAPER_TRACKING = {
    "NMHE + NMPC": {"tractor": (0.1665, 0.3309), "trailer": (0.1032, 0.2501)},
    "EKF + ISL-LMPC": {"tractor": (0.1926, 0.3701), "trailer": (0.1527, 0.3333)},
}
# The paper's Table I (ms): preparation and feedback step; its mean KKT tolerances.
PAPER_TABLE_I_MS = {"nmhe": (6.0637, 0.7938), "nmpc": (5.1745, 0.2159), "lmpc": (1.2000, 0.0330)}
PAPER_KKT = {"nmhe": 7.8641e-4, "nmpc": 4.264e-3}
# The paper's input bounds (eq. 9): steering +-35 deg (tractor), +-25 deg (trailer), HP 0-100 %.
PAPER_BOUNDS = {
    "tractor_steer_max_rad": math.radians(35.0),
    "trailer_steer_max_rad": math.radians(25.0),
    "hydrostat_min_pct": 0.0,
    "hydrostat_max_pct": 100.0,
}
DEFAULT_SETTLE_S = 20.0  # The start transient `after_start` leaves out (as summary.json's).


class RunDataError(Exception):
    """A run directory that cannot give what was asked; the message names file and column."""


def _number(text):
    return float(text) if text != "" else math.nan


def read_log(path):
    """log.csv as {column: list}; numbers as floats (NaN for an empty field), text kept."""
    try:
        with open(path, newline="") as handle:
            rows = list(csv.reader(handle))
    except OSError as error:
        raise RunDataError(f"{path}: cannot read: {error.strerror}") from None
    if not rows:
        raise RunDataError(f"{path}: empty file (expected a log.csv header)")
    header = rows[0]
    columns = {name: [] for name in header}
    for line, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            raise RunDataError(f"{path}:{line}: expected {len(header)} fields, got {len(row)}")
        for name, text in zip(header, row):
            try:
                columns[name].append(_number(text))
            except ValueError:
                columns[name].append(text)
    return columns


class Run:
    """One run directory: its summary, its log's columns and its merged configuration."""

    def __init__(self, directory, need_summary=True):
        self.directory = os.path.normpath(directory)
        self.label = os.path.basename(self.directory) or self.directory
        self.log_path = os.path.join(self.directory, "log.csv")
        if not os.path.isdir(self.directory):
            raise RunDataError(f"{self.directory}: not a run directory (no such directory)")
        self.columns = read_log(self.log_path)
        self.summary = self._read_summary(need_summary)
        self.config = self._read_config()

    def _read_summary(self, required):
        path = os.path.join(self.directory, "summary.json")
        if not os.path.exists(path):
            if required:
                raise RunDataError(f"{path}: missing (every run directory has one)")
            return {}
        try:
            with open(path) as handle:
                return json.load(handle)
        except (OSError, ValueError) as error:
            raise RunDataError(f"{path}: unreadable: {error}") from None

    def _read_config(self):
        path = os.path.join(self.directory, "config.toml")
        try:
            with open(path, "rb") as handle:
                return tomllib.load(handle)
        except (OSError, tomllib.TOMLDecodeError):
            return {}

    def has(self, name):
        return name in self.columns

    def column(self, name, needed_for):
        if name not in self.columns:
            raise RunDataError(f"{self.log_path}: missing column '{name}' (needed for {needed_for})")
        return self.columns[name]

    def strategy(self):
        s = self.summary
        return f"{s.get('estimator', '?')} + {s.get('controller', '?')}"

    def bounds(self):
        """The input bounds: the controller's `bounds.*` keys in the run's config, else the
        vehicle's steering stops (`vehicle.*_steer_limit_rad`), else the paper's."""
        written = dict(self.config.get("controller", {}).get("bounds", {}))
        vehicle = self.config.get("vehicle", {})
        for body in ("tractor", "trailer"):
            stop = vehicle.get(f"{body}_steer_limit_rad")
            if stop is not None:
                written.setdefault(f"{body}_steer_max_rad", stop)
        return {key: float(written.get(key, value)) for key, value in PAPER_BOUNDS.items()}


def mean(values):
    finite = [v for v in values if isinstance(v, float) and not math.isnan(v)]
    return sum(finite) / len(finite) if finite else None


def percentile(values, share):
    """Nearest-rank percentile (the smallest value with `share` of the samples at or below)."""
    finite = sorted(v for v in values if isinstance(v, float) and not math.isnan(v))
    if not finite:
        return None
    rank = max(1, math.ceil(share * len(finite)))
    return finite[rank - 1]
