"""What the figures of a plan draw, as the C++ computed it: runs `dircon
kinematics <trajectory.json> --out FILE` (src/experiment/kinematics_command.h)
and reads the JSON it writes (format: src/trajectory/README.md, "Plan
kinematics"). Nothing here evaluates the model or the plan: the sampled
times, modes, coordinates, inputs, the world positions of the stick figure's
points, the contact forces and impulses and the terrain geometry are the
C++'s; this module only checks that the file is the one asked for (format,
robot name and model hash against the trajectory file) and indexes it.

Every problem is a ValueError naming the file and the key, or the dircon
command and its message.
"""
import json
import os
import subprocess
import tempfile

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FORMAT = "dircon_plan_kinematics"
KEYS = {"format", "version", "robot", "trajectory", "coordinates", "base_coordinates", "actuated", "figure", "modes",
        "samples", "terrain"}
SAMPLE_KEYS = {"t", "mode", "knot", "q", "u", "com_W", "p_W", "contact_force_W"}


def find_dircon(dircon=None):
    """The dircon binary: `dircon` if given, else $DIRCON, else build/src/experiment/dircon of this tree."""
    for path, what in ((dircon, "--dircon"), (os.environ.get("DIRCON"), "$DIRCON"),
                       (os.path.join(os.environ.get("BUILD_DIR") or os.path.join(REPO, "build"), "src", "experiment",
                                     "dircon"), "the build tree")):
        if path:
            if os.path.isfile(path) and os.access(path, os.X_OK):
                return path
            if what != "the build tree":
                raise ValueError(f"{what}: {path} is not an executable dircon binary")
    raise ValueError(f"no dircon binary in {os.path.join(REPO, 'build', 'src', 'experiment')}: build it "
                     "(bash scripts/build.sh dircon) or pass --dircon / set $DIRCON")


def add_source_arguments(ap):
    """The command-line options that say where a plan's kinematics come from (the
    arguments of compute): --dircon, --config, --tier, --robots."""
    ap.add_argument("--dircon", help="the dircon binary (default: $DIRCON, else build/src/experiment/dircon)")
    ap.add_argument("--config", help="the plan's trajectory_optimization config (the terrain of an old file)")
    ap.add_argument("--tier", help="tier of --config (default quick)")
    ap.add_argument("--robots", action="append", help="directory holding <robot>/model.yaml (repeatable)")


def run_dircon(dircon, trajectory, out_json, samples=None, config=None, tier=None, robots=()):
    """Runs `dircon kinematics`; returns its stdout. ValueError with its message on failure."""
    cmd = [dircon, "kinematics", trajectory, "--out", out_json]
    if samples is not None:
        cmd += ["--samples", str(samples)]
    if config:
        cmd += ["--config", config] + (["--tier", tier] if tier else [])
    for r in robots or ():
        cmd += ["--robots", r]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        msg = "; ".join(line[len("error: "):] if line.startswith("error: ") else line
                        for line in r.stderr.splitlines() if line.startswith("error:")) or r.stderr.strip()
        raise ValueError(f"{' '.join(cmd[:3])}: exit {r.returncode}: {msg}")
    return r.stdout


class PlanKinematics:
    """The export, indexed: samples by mode, points and contacts by name."""

    def __init__(self, doc, path):
        self.path = path
        self.doc = doc
        self.robot = doc["robot"]
        self.robot_name = self.robot["name"]
        self.planar = bool(self.robot["planar"])
        self.trajectory = doc["trajectory"]
        self.coordinates = doc["coordinates"]
        self.base_coordinates = doc["base_coordinates"]
        self.actuated = doc["actuated"]
        self.points = [p["name"] for p in doc["figure"]["points"]]
        self.point_links = [p["link"] for p in doc["figure"]["points"]]
        self.segments = [(s["link"], s["from"], s["to"]) for s in doc["figure"]["segments"]]
        self.contacts = [c["name"] for c in doc["figure"]["contacts"]]
        self.contact_points = [c["point"] for c in doc["figure"]["contacts"]]
        self.modes = doc["modes"]
        s = doc["samples"]
        self.t, self.mode, self.knot, self.q, self.u = s["t"], s["mode"], s["knot"], s["q"], s["u"]
        self.p_W, self.force_W, self.com_W = s["p_W"], s["contact_force_W"], s["com_W"]
        self.terrain = doc["terrain"]
        self.start_time, self.end_time = self.t[0], self.t[-1]

    def samples_of(self, j):
        """Indices of the samples of mode j, in time order."""
        return [i for i, m in enumerate(self.mode) if m == j]

    def active(self, i):
        """The contacts active at sample i (its mode's)."""
        return set(self.modes[self.mode[i]]["contacts"])

    def nearest(self, t):
        """The sample nearest to time t (the later mode's at a boundary)."""
        return min(range(len(self.t)), key=lambda i: (abs(self.t[i] - t), -i))


def load(path, trajectory=None):
    """Reads a kinematics export; with `trajectory` (a trajectory file), checks
    that it is that plan's: the same robot name and model hash."""
    try:
        with open(path) as f:
            doc = json.load(f)
    except OSError as e:
        raise ValueError(f"{path}: cannot read the kinematics file ({e.strerror})") from None
    except json.JSONDecodeError as e:
        raise ValueError(f"{path}: not a valid JSON kinematics file ({e})") from None
    if not isinstance(doc, dict) or doc.get("format") != FORMAT or doc.get("version") != 1:
        raise ValueError(f"{path}: format, version: expected \"{FORMAT}\" version 1")
    missing = KEYS - set(doc)
    if missing:
        raise ValueError(f"{path}: missing key(s) {', '.join(sorted(missing))}")
    missing = SAMPLE_KEYS - set(doc["samples"])
    if missing:
        raise ValueError(f"{path}: samples: missing key(s) {', '.join(sorted(missing))}")
    if trajectory:
        check_matches(doc, path, trajectory)
    return PlanKinematics(doc, path)


def check_matches(doc, path, trajectory):
    """The export is of `trajectory`'s robot (name and model hash as the file says)."""
    try:
        with open(trajectory) as f:
            robot = json.load(f)["robot"]
    except (OSError, ValueError, KeyError, TypeError) as e:
        raise ValueError(f"{trajectory}: robot: cannot read it ({e})") from None
    for key in ("name", "model_sha256"):
        if robot.get(key) != doc["robot"].get(key):
            raise ValueError(f"{path}: robot.{key}: {doc['robot'].get(key)!r}, but {trajectory} has "
                             f"{robot.get(key)!r}: not this plan's kinematics")


def compute(trajectory, dircon=None, samples=None, config=None, tier=None, robots=(), log=print):
    """`dircon kinematics` on `trajectory` into a temporary file, loaded and checked."""
    binary = find_dircon(dircon)
    with tempfile.TemporaryDirectory(prefix="dircon_kinematics_") as tmp:
        out = os.path.join(tmp, "kinematics.json")
        text = run_dircon(binary, trajectory, out, samples, config, tier, robots)
        for line in text.splitlines():
            log(line)
        return load(out, trajectory)
