"""Reads a trajectory file (format: src/trajectory/README.md, written by
trajectory::saveTrajectory) and evaluates it as the C++ Trajectory does:
per mode, the state x = (q, v) is the cubic Hermite spline through
(times, values, slopes), the input u and the force λ are linear between
their samples (first-order hold).

Every problem is a TrajectoryError naming the file and the key, e.g.
`walk.trajectory.json: modes[1].state.values[3]: has 7 numbers, expected 2 nq = 8`.
"""
import bisect
import json
import math

TOP_KEYS = {"format", "version", "robot", "modes"}
ROBOT_KEYS = {"name", "model_sha256", "nq", "nu"}
MODE_KEYS = {"name", "contacts", "start_time", "end_time", "knot_times", "state", "input", "force", "impulse"}


class TrajectoryError(ValueError):
    """A trajectory file that cannot be used; the message names the file and the key."""


def _no_duplicates(pairs):
    keys = [k for k, _ in pairs]
    for k in keys:
        if keys.count(k) > 1:
            raise ValueError(f"key '{k}' given twice")
    return dict(pairs)


class Mode:
    """One mode: name, contacts, span, knots and its sampled signals."""

    def __init__(self, m):
        self.name = m["name"]
        self.contacts = m["contacts"]
        self.start_time, self.end_time = m["start_time"], m["end_time"]
        self.knot_times = m["knot_times"]
        self.state_times = m["state"]["times"]
        self.state_values = m["state"]["values"]
        self.state_slopes = m["state"]["slopes"]
        self.input_times, self.input_values = m["input"]["times"], m["input"]["values"]
        self.force_times, self.force_values = m["force"]["times"], m["force"]["values"]
        self.impulse = m["impulse"]

    def state(self, t):
        """x(t) of the cubic Hermite spline (t clamped to the mode's span)."""
        ts = self.state_times
        t = min(max(t, ts[0]), ts[-1])
        i = min(max(bisect.bisect_right(ts, t) - 1, 0), len(ts) - 2)
        h = ts[i + 1] - ts[i]
        s = (t - ts[i]) / h
        h00, h10 = 2 * s ** 3 - 3 * s ** 2 + 1, s ** 3 - 2 * s ** 2 + s
        h01, h11 = -2 * s ** 3 + 3 * s ** 2, s ** 3 - s ** 2
        x0, x1, d0, d1 = self.state_values[i], self.state_values[i + 1], self.state_slopes[i], self.state_slopes[i + 1]
        return [h00 * a + h10 * h * da + h01 * b + h11 * h * db for a, b, da, db in zip(x0, x1, d0, d1)]


def linear(times, values, t):
    """Linear interpolation of sampled vectors (t clamped)."""
    t = min(max(t, times[0]), times[-1])
    i = min(max(bisect.bisect_right(times, t) - 1, 0), len(times) - 2)
    s = (t - times[i]) / (times[i + 1] - times[i])
    return [(1 - s) * a + s * b for a, b in zip(values[i], values[i + 1])]


class Trajectory:
    """A loaded trajectory: robot (name, model_sha256, nq, nu) and modes."""

    def __init__(self, path, robot_name, model_sha256, nq, nu, modes):
        self.path, self.robot_name, self.model_sha256 = path, robot_name, model_sha256
        self.nq, self.nu, self.modes = nq, nu, modes

    @property
    def start_time(self):
        return self.modes[0].start_time

    @property
    def end_time(self):
        return self.modes[-1].end_time

    def mode_at(self, t):
        """The mode holding t; at a boundary the later one (the post-impact state)."""
        for m in reversed(self.modes):
            if t >= m.start_time:
                return m
        return self.modes[0]

    def state(self, t):
        return self.mode_at(t).state(t)


def load(path, rows_of=None):
    """Loads and checks a trajectory file.

    rows_of(contacts) -> d, if given, is the number of force rows of a mode
    with these contacts (loops included); force and impulse sizes are then
    checked against it. Raises TrajectoryError naming the file and the key.
    """
    def fail(key, what):
        raise TrajectoryError(f"{path}: {key}: {what}")

    try:
        with open(path, encoding="utf-8") as f:
            doc = json.load(f, object_pairs_hook=_no_duplicates)
    except OSError as e:
        raise TrajectoryError(f"{path}: cannot read the trajectory file ({e.strerror})") from None
    except ValueError as e:
        raise TrajectoryError(f"{path}: not a valid JSON trajectory file ({e})") from None

    def mapping(v, key, keys):
        if not isinstance(v, dict):
            fail(key, f"expected a mapping, got {type(v).__name__}")
        missing, unknown = keys - set(v), set(v) - keys
        if missing:
            fail(key, f"missing key(s) {', '.join(sorted(missing))}")
        if unknown:
            fail(key, f"unknown key(s) {', '.join(sorted(unknown))}")
        return v

    def number(v, key):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            fail(key, f"expected a finite number, got {json.dumps(v)}")
        return float(v)

    def array(v, key):
        if not isinstance(v, list):
            fail(key, f"expected a list, got {type(v).__name__}")
        return v

    def vector(v, key, n, what):
        array(v, key)
        if n is not None and len(v) != n:
            fail(key, f"has {len(v)} numbers, expected {what}")
        return [number(x, f"{key}[{i}]") for i, x in enumerate(v)]

    def increasing(ts, key):
        for i in range(1, len(ts)):
            if not ts[i] > ts[i - 1]:
                fail(f"{key}[{i}]", f"times not increasing ({ts[i - 1]} then {ts[i]})")

    def samples(v, key, n, what, slopes=False):
        names = ("values", "slopes") if slopes else ("values",)
        mapping(v, key, {"times", *names})
        ts = vector(v["times"], key + ".times", None, "")
        increasing(ts, key + ".times")
        if len(ts) < 2:
            fail(key + ".times", f"has {len(ts)} samples, expected at least 2")
        for name in names:
            rows = array(v[name], f"{key}.{name}")
            if len(rows) != len(ts):
                fail(f"{key}.{name}", f"has {len(rows)} rows, expected one per time ({len(ts)})")
            v[name] = [vector(r, f"{key}.{name}[{i}]", n, what) for i, r in enumerate(rows)]
        v["times"] = ts
        return v

    mapping(doc, "(top level)", TOP_KEYS)
    if doc["format"] != "dircon_trajectory":
        fail("format", f"expected \"dircon_trajectory\", got {json.dumps(doc['format'])}")
    if doc["version"] != 1:
        fail("version", f"version {json.dumps(doc['version'])} is not supported (this script reads version 1)")
    robot = mapping(doc["robot"], "robot", ROBOT_KEYS)
    for k in ("nq", "nu"):
        if not isinstance(robot[k], int) or isinstance(robot[k], bool) or robot[k] < 0:
            fail(f"robot.{k}", f"expected a non-negative integer, got {json.dumps(robot[k])}")
    if not isinstance(robot["name"], str) or not isinstance(robot["model_sha256"], str):
        fail("robot", "name and model_sha256 must be strings")
    nq, nu = robot["nq"], robot["nu"]
    modes_json = array(doc["modes"], "modes")
    if not modes_json:
        fail("modes", "is empty; a trajectory has at least one mode")
    modes = []
    for j, m in enumerate(modes_json):
        key = f"modes[{j}]"
        mapping(m, key, MODE_KEYS)
        if not isinstance(m["name"], str):
            fail(key + ".name", "expected a string")
        contacts = array(m["contacts"], key + ".contacts")
        if not all(isinstance(c, str) for c in contacts):
            fail(key + ".contacts", "expected a list of contact names")
        m["start_time"] = number(m["start_time"], key + ".start_time")
        m["end_time"] = number(m["end_time"], key + ".end_time")
        if not m["end_time"] > m["start_time"]:
            fail(key, f"end_time {m['end_time']} is not after start_time {m['start_time']}")
        m["knot_times"] = vector(m["knot_times"], key + ".knot_times", None, "")
        increasing(m["knot_times"], key + ".knot_times")
        d = rows_of(contacts) if rows_of else None
        samples(m["state"], key + ".state", 2 * nq, f"2 nq = {2 * nq}", slopes=True)
        samples(m["input"], key + ".input", nu, f"nu = {nu}")
        samples(m["force"], key + ".force", d, f"d = {d} constraint rows of this mode")
        imp = array(m["impulse"], key + ".impulse")
        m["impulse"] = vector(imp, key + ".impulse", d if imp else 0, f"d = {d} rows or none")
        for part in ("state", "input", "force"):
            ts = m[part]["times"]
            if abs(ts[0] - m["start_time"]) > 1e-12 or abs(ts[-1] - m["end_time"]) > 1e-12:
                fail(f"{key}.{part}.times", f"spans [{ts[0]}, {ts[-1]}], not the mode's [{m['start_time']}, {m['end_time']}]")
        if j > 0 and abs(m["start_time"] - modes[-1].end_time) > 1e-12:
            fail(key + ".start_time", f"{m['start_time']} does not continue the previous mode's end {modes[-1].end_time}")
        modes.append(Mode(m))
    return Trajectory(path, robot["name"], robot["model_sha256"], nq, nu, modes)
