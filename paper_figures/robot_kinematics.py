"""Robot geometry for the figures: a model file (robots/<name>/model.yaml) and
its URDF, read with python3-yaml and the standard library's XML parser, and
forward kinematics of the link frames and contact points.

The coordinate order is the C++ loader's (src/multibody/model_loader.cpp,
robots/README.md): the floating base first (planar: base_x, base_z,
base_pitch, p = (x, 0, z), R = Ry(pitch); spatial: base_x, base_y, base_z,
base_roll, base_pitch, base_yaw, R = Rx(roll) Ry(pitch) Rz(yaw)), then the
moving URDF joints depth-first from the root link, sibling joints in
alphabetical order of their names (as urdfdom stores them). Fixed joints add
no coordinate. A revolute or continuous joint rotates its child about its
unit axis by q, a prismatic one translates it along the axis by q, both
after the joint's <origin> (R = Rz(yaw) Ry(pitch) Rx(roll), as URDF says).

The model hash is the C++ one (src/trajectory/model_hash.cpp): SHA-256 over
name '\\0' text '\\0' of the model file and then of the URDF it names.
"""
import hashlib
import math
import os
import re
import sys
import xml.etree.ElementTree as ET

import yaml

BASE_COORDINATES = {
    "none": [],
    "planar": ["base_x", "base_z", "base_pitch"],
    "spatial": ["base_x", "base_y", "base_z", "base_roll", "base_pitch", "base_yaw"],
}


class RobotError(ValueError):
    """A robot file that cannot be used; the message names the file and the key."""


# The 3x3 / 3-vector algebra on lists of the robot generator (no numpy).
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "robots"))
from generate_robots import IDENTITY, matmul as mat_mul, matvec as mat_vec, rotation as rot_axis, vadd as vec_add  # noqa: E402,E501


def rot_rpy(r, p, y):
    """URDF's fixed-axis roll-pitch-yaw: R = Rz(y) Ry(p) Rx(r)."""
    return mat_mul(rot_axis((0, 0, 1), y), mat_mul(rot_axis((0, 1, 0), p), rot_axis((1, 0, 0), r)))


# --- files -------------------------------------------------------------------

def model_sha256(model_file):
    """The SHA-256 the C++ writes as robot.model_sha256 (src/trajectory/model_hash.cpp)."""
    files = [(os.path.basename(model_file), model_file)]
    try:
        with open(model_file) as f:
            model = yaml.safe_load(f)
        if isinstance(model, dict) and isinstance(model.get("urdf"), str):
            u = model["urdf"]
            files.append((u, u if os.path.isabs(u) else os.path.join(os.path.dirname(model_file), u)))
    except yaml.YAMLError:
        pass  # the model check below reports a malformed model file
    data = b""
    for name, path in files:
        with open(path, "rb") as f:
            data += name.encode() + b"\0" + f.read() + b"\0"
    return hashlib.sha256(data).hexdigest()


def _floats(text, n, where):
    try:
        values = [float(v) for v in (text or "").split()]
    except ValueError:
        values = []
    if len(values) != n or not all(math.isfinite(v) for v in values):
        raise RobotError(f"{where}: expected {n} finite numbers, got '{text}'")
    return values


class Robot:
    """The geometry of one robot: coordinate names, link tree, contacts.

    Robot(model_file) reads robots/<name>/model.yaml and its URDF; every
    problem is a RobotError naming the file and the key or element.
    """

    def __init__(self, model_file):
        self.model_file = model_file
        try:
            with open(model_file) as f:
                model = yaml.safe_load(f)
        except OSError as e:
            raise RobotError(f"{model_file}: cannot read the model file ({e.strerror})") from None
        except yaml.YAMLError as e:
            raise RobotError(f"{model_file}: not valid YAML ({e})") from None
        if not isinstance(model, dict) or not isinstance(model.get("urdf"), str):
            raise RobotError(f"{model_file}: urdf: required (a path to the robot's URDF)")
        self.base = str(model.get("floating_base", "none"))
        if self.base == "3d":
            self.base = "spatial"
        if self.base not in BASE_COORDINATES:
            raise RobotError(f"{model_file}: floating_base: expected none, planar or spatial, got '{self.base}'")
        self.planar = bool(model.get("planar", self.base == "planar"))
        self.point_dim = 2 if self.planar else 3
        self.axes = [0, 2] if self.planar else [0, 1, 2]  # world axes of a point constraint's rows
        urdf = model["urdf"]
        self.urdf_file = urdf if os.path.isabs(urdf) else os.path.join(os.path.dirname(model_file), urdf)
        self._read_urdf(self.urdf_file)
        self.name = str(model.get("name", self.urdf_name))
        self.actuated = [str(a) for a in model.get("actuated", []) or []]
        for a in self.actuated:
            if a not in self.coordinates:
                raise RobotError(f"{model_file}: actuated: unknown joint '{a}'")
        self.contacts = []  # [(name, link, point)]
        for i, c in enumerate(model.get("contacts", []) or []):
            try:
                name, link, point = str(c["name"]), str(c["link"]), [float(v) for v in c["point"]]
            except (KeyError, TypeError, ValueError):
                raise RobotError(f"{model_file}: contacts[{i}]: needs name, link and point [x, y, z]") from None
            if link not in self.links or len(point) != 3:
                raise RobotError(f"{model_file}: contacts[{i}]: unknown link '{link}' or point not of size 3")
            self.contacts.append((name, link, point))
        self.contact_index = {c[0]: i for i, c in enumerate(self.contacts)}
        self.loop_rows = 0
        for L in model.get("loops", []) or []:
            self.loop_rows += 1 if isinstance(L, dict) and L.get("kind") == "distance" else self.point_dim
        self.home = [0.0] * self.nq
        for k, v in (model.get("home", {}) or {}).items():
            if k in self.coordinates:
                self.home[self.coordinates.index(k)] = float(v)

    def _read_urdf(self, path):
        try:
            with open(path) as f:
                # Comments are dropped first: the generated URDFs say "-- do not
                # edit" inside theirs, which TinyXML accepts and expat does not.
                root = ET.fromstring(re.sub(r"<!--.*?-->", "", f.read(), flags=re.S))
        except OSError as e:
            raise RobotError(f"{path}: cannot read the URDF ({e.strerror})") from None
        except ET.ParseError as e:
            raise RobotError(f"{path}: not valid XML ({e})") from None
        if root.tag != "robot":
            raise RobotError(f"{path}: the root element is <{root.tag}>, expected <robot>")
        self.urdf_name = root.get("name", "")
        self.links = {}  # name -> centre of mass in the link frame (or None)
        for link in root.findall("link"):
            com = None
            origin = link.find("inertial/origin")
            if origin is not None:
                com = _floats(origin.get("xyz", "0 0 0"), 3, f"{path}: link '{link.get('name')}' <inertial><origin xyz>")
            self.links[link.get("name")] = com
        joints = []
        for j in root.findall("joint"):
            name, kind = j.get("name"), j.get("type")
            where = f"{path}: joint '{name}'"
            parent, child = j.find("parent"), j.find("child")
            if parent is None or child is None:
                raise RobotError(f"{where}: needs <parent link> and <child link>")
            o = j.find("origin")
            xyz = _floats(o.get("xyz", "0 0 0") if o is not None else "0 0 0", 3, where + " <origin xyz>")
            rpy = _floats(o.get("rpy", "0 0 0") if o is not None else "0 0 0", 3, where + " <origin rpy>")
            a = j.find("axis")
            axis = _floats(a.get("xyz", "1 0 0") if a is not None else "1 0 0", 3, where + " <axis xyz>")
            norm = math.sqrt(sum(v * v for v in axis))
            if kind not in ("fixed", "revolute", "continuous", "prismatic"):
                raise RobotError(f"{where}: type '{kind}' is not one the project supports")
            if kind != "fixed" and norm == 0:
                raise RobotError(f"{where}: <axis> is zero")
            for ln in (parent.get("link"), child.get("link")):
                if ln not in self.links:
                    raise RobotError(f"{where}: names a missing link '{ln}'")
            joints.append({"name": name, "type": kind, "parent": parent.get("link"), "child": child.get("link"),
                           "xyz": xyz, "R": rot_rpy(*rpy), "axis": [v / (norm or 1.0) for v in axis]})
        children = {ln: [] for ln in self.links}
        for j in joints:
            children[j["parent"]].append(j)
        roots = set(self.links) - {j["child"] for j in joints}
        if len(roots) != 1:
            raise RobotError(f"{path}: expected one root link, found {sorted(roots) or 'none (a cycle)'}")
        self.root_link = roots.pop()
        # Depth-first, siblings by joint name: the C++ coordinate order.
        self.joints = self._depth_first(children)
        self.coordinates = BASE_COORDINATES[self.base] + [j["name"] for j in self.joints if j["type"] != "fixed"]
        self.nq = len(self.coordinates)
        self.children = children

    def _depth_first(self, children):
        """Joints in depth-first order from the root, siblings by name."""
        out, stack = [], sorted(children[self.root_link], key=lambda j: j["name"], reverse=True)
        while stack:
            j = stack.pop()
            out.append(j)
            stack += sorted(children[j["child"]], key=lambda j: j["name"], reverse=True)
        return out

    def base_pose(self, q):
        """(R_WB, p_WB) of the root link for configuration q."""
        if self.base == "planar":
            return rot_axis((0, 1, 0), q[2]), [q[0], 0.0, q[1]]
        if self.base == "spatial":
            R = mat_mul(rot_axis((1, 0, 0), q[3]), mat_mul(rot_axis((0, 1, 0), q[4]), rot_axis((0, 0, 1), q[5])))
            return R, [q[0], q[1], q[2]]
        return [row[:] for row in IDENTITY], [0.0, 0.0, 0.0]

    def link_poses(self, q):
        """{link: (R_WL, p_WL)} for configuration q (length nq)."""
        if len(q) != self.nq:
            raise RobotError(f"{self.model_file}: configuration has {len(q)} entries, expected nq = {self.nq}")
        poses = {self.root_link: self.base_pose(q)}
        k = len(BASE_COORDINATES[self.base])
        for j in self.joints:
            R_P, p_P = poses[j["parent"]]
            R = mat_mul(R_P, j["R"])
            p = vec_add(p_P, mat_vec(R_P, j["xyz"]))
            if j["type"] in ("revolute", "continuous"):
                R = mat_mul(R, rot_axis(j["axis"], q[k]))
                k += 1
            elif j["type"] == "prismatic":
                p = vec_add(p, mat_vec(R, [a * q[k] for a in j["axis"]]))
                k += 1
            poses[j["child"]] = (R, p)
        return poses

    def point(self, poses, link, p_L):
        R, p = poses[link]
        return vec_add(p, mat_vec(R, p_L))

    def contact_positions(self, q, poses=None):
        """{contact: p_W} for configuration q."""
        poses = poses or self.link_poses(q)
        return {name: self.point(poses, link, p) for name, link, p in self.contacts}

    def segments(self, q):
        """The stick figure at q: a list of (link, [p_W, p_W]) line segments.

        Each link is drawn from its frame origin to its child joints' origins
        and to its contact points (the contacts of one link are also joined,
        e.g. a foot's toe and heel); a link with neither (a torso) is drawn
        from its origin through twice its centre of mass.
        """
        poses = self.link_poses(q)
        segs = []
        for ln, (R, p) in poses.items():
            ends = [poses[j["child"]][1] for j in self.children[ln]]
            pts = [self.point(poses, ln, p_L) for p_L in self.link_contact_outline(ln)]
            for e in ends + pts:
                segs.append((ln, [p, e]))
            for a, b in zip(pts, pts[1:] + pts[:1]) if len(pts) > 2 else zip(pts, pts[1:]):
                segs.append((ln, [a, b]))
            com = self.links.get(ln)
            if not ends and not pts and com is not None and any(abs(c) > 1e-9 for c in com):
                segs.append((ln, [p, self.point(poses, ln, [2 * c for c in com])]))
        return segs

    def link_contact_outline(self, link):
        """The link's contact points (link frame) in order around their centroid,
        in the plane of their two widest coordinates (a sole's corners as a polygon)."""
        pts = [c[2] for c in self.contacts if c[1] == link]
        if len(pts) < 3:
            return pts
        spread = [max(p[i] for p in pts) - min(p[i] for p in pts) for i in range(3)]
        a, b = sorted(range(3), key=lambda i: -spread[i])[:2]
        ca, cb = sum(p[a] for p in pts) / len(pts), sum(p[b] for p in pts) / len(pts)
        return sorted(pts, key=lambda p: math.atan2(p[b] - cb, p[a] - ca))

    def contact_rows(self, contacts):
        """Row offsets of each named contact inside a mode's λ (loops first; constraints.h)."""
        out, row = {}, self.loop_rows
        for c in contacts:
            out[c] = row
            row += self.point_dim
        return out, row
