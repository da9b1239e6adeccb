#!/usr/bin/env python3
"""Generates every robot of the suite (URDF + model.yaml) from first principles.

    python3 robots/generate_robots.py           # (re)write robots/<name>/*
    python3 robots/generate_robots.py --check   # exit 1 if a committed file is stale
    python3 robots/generate_robots.py --table   # print the README robot table

Plain python3 standard library only.

The Atlas-like robots (planar_biped, planar_climber, biped3d) are *reductions*
of the Atlas v5 tree transcribed below from /work/shared/reference/
atlas_parameters.md: Atlas is posed at a configuration (all joints zero except
the arms, which hang straight down: arm_shx = -pi/2 left, +pi/2 right), and
every rigid group of Atlas links that the reduced robot does not articulate is
lumped into one body.  Lumping is exact rigid-body algebra (mass sum, mass-
weighted centre of mass, inertia tensors rotated into the body frame and moved
with the parallel-axis theorem I_B = sum R I_L R^T + m (|d|^2 1 - d d^T)).
A link belongs to the body of the nearest articulated joint above it, so e.g.
uglut/lglut (above the hip pitch joint, moved only by the locked hip yaw/roll)
ride on the pelvis of the planar robots, and ltorso (below back_bky) too.

The classic toy systems (acrobot, four_bar, pendulum_maximal, box_with_leg) are defined
directly by their textbook parameters.

Every body frame of a generated URDF is parallel to the world frame in the
generating pose; all joint origins are pure translations (rpy = 0).
"""
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REFERENCE = "/work/shared/reference/atlas_parameters.md"


# ------------------------------------------------------------ linear algebra
def vadd(a, b): return [a[i] + b[i] for i in range(3)]
def vsub(a, b): return [a[i] - b[i] for i in range(3)]
def vscale(s, a): return [s * x for x in a]
def dot(a, b): return sum(a[i] * b[i] for i in range(3))
def matvec(M, v): return [dot(M[i], v) for i in range(3)]
def matmul(A, B): return [[sum(A[i][k] * B[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
def transpose(A): return [[A[j][i] for j in range(3)] for i in range(3)]
def madd(A, B): return [[A[i][j] + B[i][j] for j in range(3)] for i in range(3)]
IDENTITY = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
ZERO3 = [[0.0] * 3 for _ in range(3)]
AXES = {"x": [1.0, 0.0, 0.0], "y": [0.0, 1.0, 0.0], "z": [0.0, 0.0, 1.0]}


def rotation(axis, angle):
    """Rodrigues rotation about a unit axis (same formula as spatial.h axisAngle)."""
    x, y, z = axis
    c, s = math.cos(angle), math.sin(angle)
    t = 1.0 - c
    return [[c + x * x * t, x * y * t - z * s, x * z * t + y * s],
            [x * y * t + z * s, c + y * y * t, y * z * t - x * s],
            [x * z * t - y * s, y * z * t + x * s, c + z * z * t]]


def inertia(ixx, iyy, izz, ixy=0.0, ixz=0.0, iyz=0.0):
    return [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]]


def principal_moments(I):
    """Eigenvalues of a symmetric 3x3 matrix (trigonometric closed form), ascending."""
    p1 = I[0][1] ** 2 + I[0][2] ** 2 + I[1][2] ** 2
    q = (I[0][0] + I[1][1] + I[2][2]) / 3.0
    if p1 == 0.0:
        return sorted([I[0][0], I[1][1], I[2][2]])
    p2 = sum((I[i][i] - q) ** 2 for i in range(3)) + 2.0 * p1
    p = math.sqrt(p2 / 6.0)
    Bm = [[(I[i][j] - (q if i == j else 0.0)) / p for j in range(3)] for i in range(3)]
    detB = (Bm[0][0] * (Bm[1][1] * Bm[2][2] - Bm[1][2] * Bm[2][1])
            - Bm[0][1] * (Bm[1][0] * Bm[2][2] - Bm[1][2] * Bm[2][0])
            + Bm[0][2] * (Bm[1][0] * Bm[2][1] - Bm[1][1] * Bm[2][0]))
    phi = math.acos(max(-1.0, min(1.0, detB / 2.0))) / 3.0
    e1 = q + 2.0 * p * math.cos(phi)
    e3 = q + 2.0 * p * math.cos(phi + 2.0 * math.pi / 3.0)
    return sorted([e1, 3.0 * q - e1 - e3, e3])


def check_physical(name, mass, I):
    """Positive mass, positive-definite inertia obeying the triangle inequality."""
    e = principal_moments(I)
    if not (mass > 0.0 and e[0] > 0.0 and e[2] <= e[0] + e[1] + 1e-12 * e[2]):
        raise ValueError("%s: unphysical mass properties m=%r principal moments=%r" % (name, mass, e))


# ------------------------------------------------------------ mass properties
class MassProps:
    """Mass m, centre of mass c and inertia Ic about c, all in one frame."""

    def __init__(self, m, c, Ic):
        self.m, self.c, self.Ic = m, list(c), Ic

    def transformed(self, R, p):
        """Expressed in a frame F given the pose (R_FL, p_FL) of the current frame L."""
        return MassProps(self.m, vadd(p, matvec(R, self.c)), matmul(matmul(R, self.Ic), transpose(R)))


def lump(parts):
    """Combines MassProps expressed in one common frame (parallel-axis theorem)."""
    m = sum(p.m for p in parts)
    c = vscale(1.0 / m, [sum(p.m * p.c[i] for p in parts) for i in range(3)])
    Ic = ZERO3
    for p in parts:
        d = vsub(p.c, c)
        shift = [[p.m * ((dot(d, d) if i == j else 0.0) - d[i] * d[j]) for j in range(3)] for i in range(3)]
        Ic = madd(Ic, madd(p.Ic, shift))
    return MassProps(m, c, Ic)


# ------------------------------------------------------------ Atlas facts
# Transcribed from atlas_parameters.md.  Sided links/joints are given for the
# LEFT side (sign s = +1); right = mirror in y (s = -1).  Entries the table
# calls "small" or "~0" are 0.
HEAD_SENSOR_MASS = 0.5  # "head (+sensors) 1.42 (+~0.5)": a point mass at the head COM

CENTRE_LINKS = {
    "pelvis": (9.509, [0.0111, 0.0, 0.0271], inertia(0.1244, 0.0958, 0.1167, 0.0008, -0.0007, -0.0005)),
    "ltorso": (2.270, [-0.0112984, 0.0, 0.0746835], inertia(0.0039092, 0.00341694, 0.00174492, 0.0, -0.000342, 0.0)),
    "mtorso": (0.799, [-0.00816, -0.01312, 0.03060], inertia(0.000454, 0.000483, 0.000444)),
    "utorso": (84.409, [-0.0622, 0.0023, 0.3157], inertia(1.577, 1.602, 0.565, -0.032, 0.102, 0.047)),
    "head": (1.42 + HEAD_SENSOR_MASS, [-0.0755, 0.0, 0.0277], inertia(0.00397, 0.00412, 0.00352)),
}
LEG_LINKS = {  # left side
    "uglut": (1.959, [0.00529, -0.00345, 0.00313], inertia(0.000743, 0.000688, 0.000412)),
    "lglut": (0.898, [0.01333, 0.01705, -0.03121], inertia(0.000691, 0.001269, 0.001065)),
    "uleg": (8.204, [0.0, 0.0, -0.21], inertia(0.09, 0.09, 0.02)),
    "lleg": (4.515, [0.001, 0.0, -0.187], inertia(0.077, 0.076, 0.01, 0.0, -0.003, 0.0)),
    "talus": (0.125, [0.0, 0.0, 0.0], inertia(1.02e-5, 8.43e-6, 1.30e-5)),
    "foot": (2.41, [0.027, 0.0, -0.067], inertia(0.002, 0.007, 0.008)),
}
ARM_LINKS = {  # left side
    "clav": (4.466, [0.0, 0.0, -0.084], inertia(0.011, 0.009, 0.004, 0.0, 0.0, 0.004)),
    "scap": (3.899, [0.0, 0.0, 0.0], inertia(0.00319, 0.00583, 0.00583)),
    "uarm": (4.386, [0.0, 0.065, 0.0], inertia(0.00656, 0.00358, 0.00656)),
    "larm": (3.248, [0.0, 0.0, 0.0], inertia(0.00265, 0.00446, 0.00446)),
    "ufarm": (2.4798, [0.00015, 0.08296, 0.00037], inertia(0.012731, 0.002857, 0.011948)),
    "lfarm": (0.648, [0.00017, -0.02515, 0.00163], inertia(0.000764, 0.000429, 0.000825)),
    "hand": (0.5839, [0.00016, -0.08159, 0.00002], inertia(0.000388, 0.000477, 0.000379)),
}
# (name, parent, child, origin, axis, lower, upper, effort).  For the sided
# joints about x or z the limits are the left side's.
CENTRE_JOINTS = [
    ("back_bkz", "pelvis", "ltorso", [-0.0125, 0.0, 0.0], "z", -0.663, 0.663, 106.0),
    ("back_bky", "ltorso", "mtorso", [0.0, 0.0, 0.162], "y", -0.219, 0.539, 445.0),
    ("back_bkx", "mtorso", "utorso", [0.0, 0.0, 0.05], "x", -0.524, 0.524, 300.0),
    # ASSUMED (not in the reference table): the neck pivot; only places 1.9 kg.
    ("neck_ay", "utorso", "head", [0.2546, 0.0, 0.6215], "y", -0.6, 1.1, 5.0),
]
LEG_JOINTS = [
    ("leg_hpz", "pelvis", "uglut", [0.0, 0.089, 0.0], "z", -0.174, 0.787, 275.0),
    ("leg_hpx", "uglut", "lglut", [0.0, 0.0, 0.0], "x", -0.524, 0.524, 530.0),
    ("leg_hpy", "lglut", "uleg", [0.05, 0.0225, -0.066], "y", -1.612, 0.658, 840.0),
    ("leg_kny", "uleg", "lleg", [-0.05, 0.0, -0.374], "y", 0.0, 2.356, 890.0),
    ("leg_aky", "lleg", "talus", [0.0, 0.0, -0.422], "y", -1.0, 0.7, 740.0),
    ("leg_akx", "talus", "foot", [0.0, 0.0, 0.0], "x", -0.8, 0.8, 360.0),
]
# The table prints the arm offsets as "0 -+0.11 ...", which would send the left
# arm through the chest from its shoulder at y = +0.2256; the arms extend
# outward, so the left side uses +y here.
ARM_JOINTS = [
    ("arm_shz", "utorso", "clav", [0.1406, 0.2256, 0.4776], "z", -1.571, 0.785, 87.0),
    ("arm_shx", "clav", "scap", [0.0, 0.11, -0.245], "x", -1.571, 1.571, 99.0),
    ("arm_ely", "scap", "uarm", [0.0, 0.187, -0.016], "y", 0.0, 3.142, 63.0),
    ("arm_elx", "uarm", "larm", [0.0, 0.119, 0.0092], "x", 0.0, 2.356, 112.0),
    ("arm_uwy", "larm", "ufarm", [0.0, 0.29955, -0.00921], "y", -3.011, 3.011, 25.0),
    # ASSUMED (wrist joints are not in the reference table): mid wrist at the
    # elbow's spacing, lower wrist coincident with it.
    ("arm_mwx", "ufarm", "lfarm", [0.0, 0.119, 0.0092], "x", -1.7, 1.7, 25.0),
    ("arm_lwy", "lfarm", "hand", [0.0, 0.0, 0.0], "y", -2.9, 2.9, 25.0),
]
# ASSUMED: the palm point, 0.1 m beyond the hand frame along the arm.
PALM_IN_HAND = [0.0, 0.1, 0.0]
# Foot contact geometry, in the foot frame (left foot).
TOE_X, HEEL_X, SOLE_Z = 0.1728, -0.0876, -0.07645
SOLE_Y_LEFT, SOLE_Y_RIGHT = 0.066, -0.0626  # outer / inner edge of the LEFT foot
SOLE_CENTRE_X = 0.0426

SIDES = (("left", "l", 1.0), ("right", "r", -1.0))


def mirror_vec(v, s): return [v[0], s * v[1], v[2]]


def mirror_inertia(I, s):
    """Reflection y -> s y flips ixy and iyz."""
    return [[I[0][0], s * I[0][1], I[0][2]], [s * I[1][0], I[1][1], s * I[1][2]], [I[2][0], s * I[2][1], I[2][2]]]


def mirror_limits(axis, lo, hi, s):
    """A reflection in y reverses positive rotation about x and z, not about y."""
    return (lo, hi) if (s > 0 or axis == "y") else (-hi, -lo)


def sided_chain(prefix, s, links, joints):
    """Links and joints of one side from the left-side tables (the ONE place that mirrors)."""
    out_links = {prefix + "_" + n: (m, mirror_vec(c, s), mirror_inertia(I, s)) for n, (m, c, I) in links.items()}
    out_joints = []
    for name, parent, child, origin, axis, lo, hi, effort in joints:
        lo, hi = mirror_limits(axis, lo, hi, s)
        parent = parent if parent in CENTRE_LINKS else prefix + "_" + parent
        out_joints.append((prefix + "_" + name, parent, prefix + "_" + child, mirror_vec(origin, s), axis, lo, hi, effort))
    return out_links, out_joints


def atlas_tree():
    """(links, joints) of the whole Atlas, both sides."""
    links = dict(CENTRE_LINKS)
    joints = list(CENTRE_JOINTS)
    for _, prefix, s in SIDES:
        for table_links, table_joints in ((LEG_LINKS, LEG_JOINTS), (ARM_LINKS, ARM_JOINTS)):
            l, j = sided_chain(prefix, s, table_links, table_joints)
            links.update(l)
            joints.extend(j)
    for name, (m, _, I) in links.items():
        check_physical("Atlas " + name, m, I)
    return links, joints


ATLAS_LINKS, ATLAS_JOINTS = atlas_tree()
ATLAS_JOINT = {j[0]: j for j in ATLAS_JOINTS}
# The generating pose: arms hanging straight down beside the torso.
ARMS_DOWN = {"l_arm_shx": -math.pi / 2, "r_arm_shx": math.pi / 2}


def atlas_pose(q):
    """World pose {link: (R_WL, p_WL)} of every Atlas link, pelvis at the origin."""
    pose = {"pelvis": (IDENTITY, [0.0, 0.0, 0.0])}
    pending = list(ATLAS_JOINTS)
    while pending:
        rest = []
        for j in pending:
            name, parent, child, origin, axis, *_ = j
            if parent not in pose:
                rest.append(j)
                continue
            R, p = pose[parent]
            # Quarter turns are exact: drop the 6e-17 that cos(pi/2) leaves behind.
            Rj = [[0.0 if abs(v) < 1e-15 else v for v in row] for row in rotation(AXES[axis], q.get(name, 0.0))]
            pose[child] = (matmul(R, Rj), vadd(p, matvec(R, origin)))
        pending = rest
    return pose


POSE = atlas_pose(ARMS_DOWN)


def atlas_point(link, p_L=(0.0, 0.0, 0.0)):
    R, p = POSE[link]
    return vadd(p, matvec(R, list(p_L)))


def midpoint(links):
    pts = [atlas_point(l) for l in links]
    return [sum(p[i] for p in pts) / len(pts) for i in range(3)]


def lumped_body(atlas_links, origin_W):
    """MassProps of a group of Atlas links in a world-parallel frame at origin_W."""
    parts = []
    for name in atlas_links:
        m, c, I = ATLAS_LINKS[name]
        R, p = POSE[name]
        parts.append(MassProps(m, c, I).transformed(R, vsub(p, origin_W)))
    total = lump(parts)
    # Left/right sums cancel only up to rounding: snap the 1e-17 residue to 0.
    scale = max(abs(v) for row in total.Ic for v in row)
    total.c = [0.0 if abs(v) < 1e-14 else v for v in total.c]
    total.Ic = [[0.0 if abs(v) < 1e-14 * scale else v for v in row] for row in total.Ic]
    return total


def atlas_mass(atlas_links):
    return sum(ATLAS_LINKS[n][0] for n in atlas_links)


# ------------------------------------------------------------ robot description
class Link:
    def __init__(self, name, props=None, note=""):
        self.name, self.props, self.note = name, props, note


class Joint:
    """kind: revolute | continuous | prismatic | fixed.  origin: child frame in parent."""

    def __init__(self, name, kind, parent, child, origin, axis="y", lower=None, upper=None, effort=0.0):
        self.name, self.kind, self.parent, self.child = name, kind, parent, child
        self.origin, self.axis, self.lower, self.upper, self.effort = list(origin), axis, lower, upper, effort


class Robot:
    def __init__(self, name, description):
        self.name, self.description = name, description
        self.links, self.joints = [], []
        self.floating_base, self.planar = "none", False
        self.actuated, self.torque_limits, self.springs = [], {}, {}
        self.contacts, self.loops, self.home = [], [], {}
        self.mirror = None  # {"swap": [(left, right), ...], "flip": [...]}: the model file's mirror map
        self.frame_W = {}  # generating-pose world origin of each link (Atlas-derived robots)
        self.mass_note = ""

    def add_link(self, name, props, origin_W=None, note=""):
        self.links.append(Link(name, props, note))
        if origin_W is not None:
            self.frame_W[name] = origin_W

    def add_joint(self, joint):
        self.joints.append(joint)

    def total_mass(self):
        return sum(l.props.m for l in self.links if l.props)


def add_lumped(robot, name, parent, atlas_links, origin_W, joint_name, kind, axis="y", limits=(None, None),
               effort=0.0):
    """Adds a body lumping `atlas_links`, joined to `parent` at its generating-pose origin."""
    robot.add_link(name, lumped_body(atlas_links, origin_W), origin_W, "lumps " + ", ".join(atlas_links))
    robot.add_joint(Joint(joint_name, kind, parent, name, vsub(origin_W, robot.frame_W[parent]), axis,
                          limits[0], limits[1], effort))


def atlas_limits(atlas_joint):
    j = ATLAS_JOINT[atlas_joint]
    return (j[5], j[6]), j[7]


# ------------------------------------------------------------ forward kinematics of a generated robot
def base_coordinates(robot):
    return {"none": [], "planar": [("base_x", "prismatic", "x"), ("base_z", "prismatic", "z"),
                                   ("base_pitch", "revolute", "y")],
            "spatial": [("base_x", "prismatic", "x"), ("base_y", "prismatic", "y"), ("base_z", "prismatic", "z"),
                        ("base_roll", "revolute", "x"), ("base_pitch", "revolute", "y"),
                        ("base_yaw", "revolute", "z")]}[robot.floating_base]


def forward_kinematics(robot, q):
    """World pose {link: (R, p)} at configuration q (a dict; missing entries 0), as the loader builds it."""
    R, p = IDENTITY, [0.0, 0.0, 0.0]
    for name, kind, axis in base_coordinates(robot):
        if kind == "prismatic":
            p = vadd(p, vscale(q.get(name, 0.0), matvec(R, AXES[axis])))
        else:
            R = matmul(R, rotation(AXES[axis], q.get(name, 0.0)))
    pose = {robot.links[0].name: (R, p)}
    for j in robot.joints:  # listed parent-first
        Rp, pp = pose[j.parent]
        Rj, pj = Rp, vadd(pp, matvec(Rp, j.origin))
        qi = q.get(j.name, 0.0)
        if j.kind in ("revolute", "continuous"):
            Rj = matmul(Rp, rotation(AXES[j.axis], qi))
        elif j.kind == "prismatic":
            pj = vadd(pj, vscale(qi, matvec(Rp, AXES[j.axis])))
        pose[j.child] = (Rj, pj)
    return pose


def point_W(pose, link, p_L):
    R, p = pose[link]
    return vadd(p, matvec(R, p_L))


def center_of_mass(robot, q):
    pose = forward_kinematics(robot, q)
    m = robot.total_mass()
    return vscale(1.0 / m, [sum(l.props.m * point_W(pose, l.name, l.props.c)[i] for l in robot.links if l.props)
                            for i in range(3)])


# ------------------------------------------------------------ Atlas-like robots
def foot_corners(side, s, planar):
    """Contact points of one foot, in the foot frame: planar toe/heel, or the four sole corners."""
    if planar:
        return [(side + "_toe", [TOE_X, 0.0, SOLE_Z]), (side + "_heel", [HEEL_X, 0.0, SOLE_Z])]
    # Left foot: its left edge is the outer one; the right foot mirrors it.
    y_left, y_right = (SOLE_Y_LEFT, SOLE_Y_RIGHT) if s > 0 else (-SOLE_Y_RIGHT, -SOLE_Y_LEFT)
    return [(side + "_toe_left", [TOE_X, y_left, SOLE_Z]), (side + "_toe_right", [TOE_X, y_right, SOLE_Z]),
            (side + "_heel_left", [HEEL_X, y_left, SOLE_Z]), (side + "_heel_right", [HEEL_X, y_right, SOLE_Z])]


def add_leg(robot, side, prefix, s, spatial, pelvis, relaxed):
    """One leg (the same function builds left and right).  Planar: hip, knee and
    ankle pitch; spatial: the six Atlas leg joints with their own links."""
    A = lambda n: prefix + "_" + n  # Atlas link/joint name of this side
    joints = []  # (our joint, our link, Atlas links, Atlas joint)
    if spatial:
        joints += [(side + "_hip_yaw", side + "_uglut", [A("uglut")], A("leg_hpz")),
                   (side + "_hip_roll", side + "_lglut", [A("lglut")], A("leg_hpx"))]
    joints += [(side + "_hip" + ("_pitch" if spatial else ""), side + "_thigh", [A("uleg")], A("leg_hpy")),
               (side + "_knee", side + "_shin", [A("lleg")], A("leg_kny"))]
    if spatial:
        joints += [(side + "_ankle_pitch", side + "_talus", [A("talus")], A("leg_aky")),
                   (side + "_ankle_roll", side + "_foot", [A("foot")], A("leg_akx"))]
    else:
        joints += [(side + "_ankle", side + "_foot", [A("talus"), A("foot")], A("leg_aky"))]
    parent = pelvis
    for joint, link, atlas_links, atlas_joint in joints:
        limits, effort = atlas_limits(atlas_joint)
        kind = "continuous" if relaxed else "revolute"
        add_lumped(robot, link, parent, atlas_links, atlas_point(atlas_links[0]), joint, kind,
                   ATLAS_JOINT[atlas_joint][4], (None, None) if relaxed else limits, effort)
        parent = link
    for name, p in foot_corners(side, s, not spatial):
        robot.contacts.append((name, side + "_foot", p))
    return [j[0] for j in joints]


def legs(robot, spatial, pelvis="pelvis", relaxed=False):
    return [add_leg(robot, side, prefix, s, spatial, pelvis, relaxed) for side, prefix, s in SIDES]


ARM_CHAIN = ["clav", "scap", "uarm", "larm", "ufarm", "lfarm", "hand"]
TORSO = ["mtorso", "utorso", "head"]
PELVIS_LOCKED = ["pelvis", "ltorso", "l_uglut", "l_lglut", "r_uglut", "r_lglut"]


def leg_mirror(leg_joints, flip=()):
    """Mirror map of a biped: each left leg joint swaps with its right twin
    (legs() builds both sides with one function, so they pair in order); the
    coordinates in `flip` change sign (sagittal-plane mirroring of a spatial
    robot: base y, roll and yaw, and the roll and yaw joints of both legs)."""
    left, right = leg_joints
    return {"swap": list(zip(left, right)), "flip": list(flip)}


def both(names):
    return [p + "_" + n for _, p, _ in SIDES for n in names]


def stand(robot, leg_joints, knee=0.6):
    """Home: feet flat on z = 0 with the whole-body COM above the sole centres.

    Both legs take the same hip h, knee k and ankle -(h + k) (foot parallel to the
    pelvis, base pitch 0); h is found by bisection so that COM_x = sole-centre x;
    then base_z lifts the soles to exactly z = 0."""
    pitch = [lj[2:5] if len(lj) == 6 else lj for lj in leg_joints]  # (hip, knee, ankle) pitch joints

    def pose_for(h):
        q = {}
        for hip, knee_joint, ankle in pitch:
            q[hip], q[knee_joint], q[ankle] = h, knee, -(h + knee)
        return q

    foot_link = next(link for _, link, _ in robot.contacts if link.endswith("_foot"))

    def com_error(h):
        q = pose_for(h)
        sole = point_W(forward_kinematics(robot, q), foot_link, [SOLE_CENTRE_X, 0.0, SOLE_Z])
        return center_of_mass(robot, q)[0] - sole[0]

    lo, hi = -0.8, 0.4
    if com_error(lo) * com_error(hi) > 0:
        raise RuntimeError(robot.name + ": cannot balance the standing pose")
    for _ in range(60):  # 1.2 rad / 2^60: converged to rounding
        mid = 0.5 * (lo + hi)
        if com_error(lo) * com_error(mid) <= 0:
            hi = mid
        else:
            lo = mid
    q = pose_for(0.5 * (lo + hi))
    pose = forward_kinematics(robot, q)
    lowest = min(point_W(pose, link, p)[2] for _, link, p in robot.contacts if link.endswith("_foot"))
    q["base_z"] = -lowest
    robot.home = q


def atlas_base(robot, torso_links, back):
    """Pelvis (root, with everything the locked hip yaw/roll and back yaw carry) and torso."""
    robot.add_link("pelvis", lumped_body(PELVIS_LOCKED, [0.0, 0.0, 0.0]), [0.0, 0.0, 0.0],
                   "lumps " + ", ".join(PELVIS_LOCKED))
    limits, effort = atlas_limits("back_bky")
    kind = "revolute" if back else "fixed"
    add_lumped(robot, "torso", "pelvis", torso_links, atlas_point("mtorso"), "back" if back else "torso_fixed",
               kind, "y", limits, effort)


def planar_biped():
    r = Robot("planar_biped", "Underactuated planar Atlas-like biped (paper Sec. IV-A): planar floating base, "
              "back pitch, hip/knee/ankle pitch per leg; passive spring-damper ankles.")
    r.floating_base, r.planar = "planar", True
    atlas_base(r, TORSO + both(ARM_CHAIN), back=True)
    leg_joints = legs(r, spatial=False)
    r.actuated = ["back"] + [j for lj in leg_joints for j in lj if "ankle" not in j]
    r.springs = {lj[2]: (10.0, 2.0, 0.0) for lj in leg_joints}
    r.mirror = leg_mirror(leg_joints)
    stand(r, leg_joints)
    r.mass_note = "all of Atlas (arms lumped into the torso)"
    return r


def planar_climber():
    r = Robot("planar_climber", "Planar Atlas-like climber (paper Sec. IV-B): the planar biped without the back "
              "joint (torso fixed to the pelvis), actuated ankles, relaxed joint limits, and one planar "
              "shoulder/elbow arm carrying both Atlas arms moving together, with a hand contact.")
    r.floating_base, r.planar = "planar", True
    atlas_base(r, TORSO + both(["clav"]), back=False)
    leg_joints = legs(r, spatial=False, relaxed=True)
    # Both arms hang at the sides; the planar arm pivots at their shoulder (arm_shx) and elbow (arm_elx).
    _, shoulder_effort = atlas_limits("l_arm_shx")
    _, elbow_effort = atlas_limits("l_arm_elx")
    add_lumped(r, "upper_arm", "torso", both(["scap", "uarm"]), midpoint(both(["scap"])), "shoulder",
               "continuous", "y", effort=2 * shoulder_effort)
    add_lumped(r, "forearm", "upper_arm", both(["larm", "ufarm", "lfarm", "hand"]), midpoint(both(["larm"])),
               "elbow", "continuous", "y", effort=2 * elbow_effort)
    palm_W = [sum(atlas_point(p + "_hand", mirror_vec(PALM_IN_HAND, s))[i] for _, p, s in SIDES) / 2
              for i in range(3)]
    r.contacts.append(("hand", "forearm", vsub(palm_W, r.frame_W["forearm"])))
    r.actuated = [j for lj in leg_joints for j in lj] + ["shoulder", "elbow"]
    stand(r, leg_joints)
    r.mass_note = "all of Atlas (both arms in the planar arm)"
    return r


def biped3d():
    r = Robot("biped3d", "3D Atlas-like biped (paper Sec. IV-C): spatial floating base at the pelvis (torso and "
              "arms lumped onto it by a fixed joint), the six Atlas leg joints per leg, 8 sole-corner contacts.")
    r.floating_base, r.planar = "spatial", False
    r.add_link("pelvis", lumped_body(["pelvis"], [0.0, 0.0, 0.0]), [0.0, 0.0, 0.0], "Atlas pelvis")
    add_lumped(r, "torso", "pelvis", ["ltorso"] + TORSO + both(ARM_CHAIN), atlas_point("mtorso"), "torso_fixed",
               "fixed")
    leg_joints = legs(r, spatial=True)
    r.actuated = [j for lj in leg_joints for j in lj]
    r.mirror = leg_mirror(leg_joints, ["base_y", "base_roll", "base_yaw"] +
                          [j for lj in leg_joints for j in lj if j.endswith("_roll") or j.endswith("_yaw")])
    stand(r, leg_joints)
    r.mass_note = "all of Atlas (arms lumped into the torso)"
    return r


# ------------------------------------------------------------ classic systems
def rod_inertia(m, length, radius, along):
    """Uniform solid cylinder about its centre: axial m r^2/2, transverse m (3 r^2 + L^2)/12."""
    axial, transverse = m * radius ** 2 / 2.0, m * (3.0 * radius ** 2 + length ** 2) / 12.0
    d = [transverse] * 3
    d["xyz".index(along)] = axial
    return inertia(*d)


def acrobot():
    # Spong (1995) parameters: l1, l2, m1, m2, lc1, lc2, I1, I2 (I about the COM, about y).
    l1, m1, m2, lc1, lc2, I1, I2 = 1.0, 1.0, 1.0, 0.5, 1.0, 0.083, 0.33
    r = Robot("acrobot", "Spong's acrobot: two links hinged about y, q = 0 hanging down, elbow actuated. "
              "Out-of-plane inertias (ixx = iyy, izz = 1e-3) do not affect planar motion.")
    r.planar = True
    r.add_link("ground", None)
    for name, parent, origin, m, lc, I in (("link1", "ground", [0.0, 0.0, 0.0], m1, lc1, I1),
                                           ("link2", "link1", [0.0, 0.0, -l1], m2, lc2, I2)):
        r.add_link(name, MassProps(m, [0.0, 0.0, -lc], inertia(I, I, 1e-3)))
        r.add_joint(Joint("shoulder" if parent == "ground" else "elbow", "continuous", parent, name, origin))
    r.actuated = ["elbow"]
    r.mass_note = "m1 + m2"
    return r


FOUR_BAR = {"crank": 0.2, "coupler": 0.7, "rocker": 0.5, "ground": 0.6}  # link lengths, m
ROD_DENSITY, ROD_RADIUS = 2.0, 0.01  # kg/m, m
FOUR_BAR_HOME_CRANK = 1.0  # rad


def four_bar_closure(theta1):
    """Joint angles (q_crank, q_coupler, q_rocker) closing the loop at crank angle theta1.

    Link i points along its local +x; a rotation q about y turns x into
    (cos a, -sin a) in the (x, z) plane with a the absolute link angle."""
    a, b, c, d = (FOUR_BAR[k] for k in ("crank", "coupler", "rocker", "ground"))
    Bx, Bz = a * math.cos(theta1), -a * math.sin(theta1)
    ex, ez = d - Bx, -Bz  # from B to the far ground pivot D = (d, 0)
    e = math.hypot(ex, ez)
    along = (b * b - c * c + e * e) / (2.0 * e)  # circle-circle intersection
    h = math.sqrt(b * b - along * along)
    Cx = Bx + (along * ex - h * ez) / e
    Cz = Bz + (along * ez + h * ex) / e
    a2 = math.atan2(-(Cz - Bz), Cx - Bx)
    a3 = math.atan2(-(0.0 - Cz), d - Cx)
    return theta1, a2 - theta1, a3 - a2


def four_bar():
    L = FOUR_BAR
    s, l = min(L.values()), max(L.values())
    if not (s + l < sum(L.values()) - s - l and L["crank"] == s):
        raise ValueError("four_bar: lengths are not a Grashof crank-rocker")
    r = Robot("four_bar", "Planar Grashof crank-rocker four-bar (closed chain). Ground pivots A = (0,0,0) "
              "and D = (%g,0,0); crank %g, coupler %g, rocker %g m; uniform rods %g kg/m, radius %g m. "
              "The loop holds the rocker tip at D (2 rows), leaving 1 DOF." % (
                  L["ground"], L["crank"], L["coupler"], L["rocker"], ROD_DENSITY, ROD_RADIUS))
    r.planar = True
    r.add_link("ground", None)
    parent, origin = "ground", [0.0, 0.0, 0.0]
    names = {"crank": "crank", "coupler": "crank_coupler", "rocker": "coupler_rocker"}
    for link in ("crank", "coupler", "rocker"):
        m = ROD_DENSITY * L[link]
        r.add_link(link, MassProps(m, [L[link] / 2, 0.0, 0.0], rod_inertia(m, L[link], ROD_RADIUS, "x")))
        r.add_joint(Joint(names[link], "continuous", parent, link, origin, effort=20.0 if link == "crank" else 0.0))
        parent, origin = link, [L[link], 0.0, 0.0]
    r.loops = [{"name": "ground_pivot_d", "kind": "point_to_world", "link": "rocker",
                "point": [L["rocker"], 0.0, 0.0], "anchor": [L["ground"], 0.0, 0.0]}]
    r.actuated = ["crank"]
    r.torque_limits = {"crank": 20.0}
    r.home = dict(zip(names.values(), four_bar_closure(FOUR_BAR_HOME_CRANK)))
    r.mass_note = "%g kg/m x (%g + %g + %g) m" % (ROD_DENSITY, L["crank"], L["coupler"], L["rocker"])
    return r


SLIDER_MASS = 1e-9  # kg: the loader requires mass on every moving link


def pendulum_maximal():
    r = Robot("pendulum_maximal", "The 1 kg, 1 m pendulum in maximal coordinates: prismatic x then z from the "
              "world carry the bob; a distance loop holds it at 1 m from the origin (1 row). The x slider "
              "carries %g kg, because every moving link needs a positive mass." % SLIDER_MASS)
    r.planar = True
    r.add_link("ground", None)
    r.add_link("slider_x", MassProps(SLIDER_MASS, [0.0] * 3, inertia(1e-12, 1e-12, 1e-12)))
    r.add_link("bob", MassProps(1.0, [0.0] * 3, inertia(1e-6, 1e-6, 1e-6)))
    r.add_joint(Joint("slide_x", "prismatic", "ground", "slider_x", [0.0] * 3, "x", -1e3, 1e3))
    r.add_joint(Joint("slide_z", "prismatic", "slider_x", "bob", [0.0] * 3, "z", -1e3, 1e3))
    r.loops = [{"name": "rod", "kind": "distance", "link": "bob", "point": [0.0, 0.0, 0.0],
                "anchor": [0.0, 0.0, 0.0], "length": 1.0}]
    r.home = {"slide_x": math.sin(0.5), "slide_z": -math.cos(0.5)}
    r.mass_note = "1 kg bob + %g kg slider" % SLIDER_MASS
    return r


def box_with_leg():
    # The box with a leg of tests/transcription/test_systems.h (its hybrid tests), as a
    # robot for the experiments: the hybrid convergence-order system (flight,
    # then landing on the foot at a known time).
    r = Robot("box_with_leg", "A 5 kg box (0.6 x 0.4 m) on a planar floating base with one actuated 1 kg leg "
              "(0.5 m, hip about y); contacts at the foot and the box's two lower corners. Home: standing on "
              "the foot, leg vertical under the box, foot at z = 0.")
    r.floating_base, r.planar = "planar", True
    r.add_link("box", MassProps(5.0, [0.0] * 3, inertia(0.2, 0.25, 0.2)))
    r.add_link("leg", MassProps(1.0, [0.0, 0.0, -0.25], inertia(0.03, 0.03, 0.01)))
    r.add_joint(Joint("hip", "revolute", "box", "leg", [0.0] * 3, "y", -2.0, 2.0, 50.0))
    r.actuated = ["hip"]
    r.contacts = [("foot", "leg", [0.0, 0.0, -0.5]), ("corner_front", "box", [0.3, 0.0, -0.2]),
                  ("corner_back", "box", [-0.3, 0.0, -0.2])]
    r.home = {"base_z": 0.5}
    r.mass_note = "box 5 kg + leg 1 kg"
    return r


ROBOTS = [planar_biped, planar_climber, biped3d, acrobot, four_bar, pendulum_maximal, box_with_leg]


# ------------------------------------------------------------ writers
def num(x):
    """Shortest text that parses back to the same double."""
    x = 0.0 if x == 0.0 else x  # no "-0"
    return repr(float(x))


def vec(v, sep=" "):
    return sep.join(num(x) for x in v)


def header(robot, comment):
    lines = ["GENERATED by robots/generate_robots.py -- do not edit by hand.",
             "Regenerate: python3 robots/generate_robots.py   (check: --check)",
             "Source facts: the Atlas tables of " + REFERENCE if robot.frame_W else
             "Source: the parameters in robots/generate_robots.py (" + robot.name + "())"]
    return "\n".join(comment + l for l in lines)


def urdf(robot):
    out = ['<?xml version="1.0"?>', "<!--", header(robot, "  "),
           "  " + robot.description.replace("--", "-"), "-->", '<robot name="%s">' % robot.name]
    for l in robot.links:
        if l.props is None:
            out.append('  <link name="%s"/>' % l.name)
            continue
        check_physical(robot.name + "/" + l.name, l.props.m, l.props.Ic)
        I = l.props.Ic
        if l.note:
            out.append("  <!-- %s -->" % l.note)
        out += ['  <link name="%s">' % l.name, "    <inertial>",
                '      <origin xyz="%s" rpy="0 0 0"/>' % vec(l.props.c),
                '      <mass value="%s"/>' % num(l.props.m),
                '      <inertia ixx="%s" ixy="%s" ixz="%s" iyy="%s" iyz="%s" izz="%s"/>' % tuple(
                    num(v) for v in (I[0][0], I[0][1], I[0][2], I[1][1], I[1][2], I[2][2])),
                "    </inertial>", "  </link>"]
    for j in robot.joints:
        out += ['  <joint name="%s" type="%s">' % (j.name, j.kind), '    <parent link="%s"/>' % j.parent,
                '    <child link="%s"/>' % j.child, '    <origin xyz="%s" rpy="0 0 0"/>' % vec(j.origin)]
        if j.kind != "fixed":
            out.append('    <axis xyz="%s"/>' % vec(AXES[j.axis]))
        if j.kind in ("revolute", "prismatic"):
            out.append('    <limit lower="%s" upper="%s" effort="%s" velocity="10"/>' % (
                num(j.lower), num(j.upper), num(j.effort)))
        elif j.kind == "continuous" and j.effort > 0:
            out.append('    <limit effort="%s" velocity="10"/>' % num(j.effort))
        out.append("  </joint>")
    out.append("</robot>")
    return "\n".join(out) + "\n"


def yaml_list(items):
    return "[" + ", ".join(items) + "]"


def model_yaml(robot):
    out = [header(robot, "# "), "name: " + robot.name, "description: \"%s\"" % robot.description,
           "urdf: %s.urdf" % robot.name, "floating_base: " + robot.floating_base,
           "planar: " + ("true" if robot.planar else "false"),
           "actuated: " + yaml_list(robot.actuated)]
    if robot.torque_limits or robot.actuated:
        limits = dict(robot.torque_limits)
        for j in robot.joints:
            if j.name in robot.actuated and j.effort > 0 and j.name not in limits:
                limits[j.name] = j.effort
        if limits:
            out.append("torque_limits: {%s}" % ", ".join("%s: %s" % (k, num(limits[k]))
                                                          for k in robot.actuated if k in limits))
    if robot.springs:
        out.append("springs:")
        for j, (k, b, rest) in robot.springs.items():
            out.append("  %s: {stiffness: %s, damping: %s, rest: %s}" % (j, num(k), num(b), num(rest)))
    if robot.contacts:
        out.append("contacts:")
        out += ["  - {name: %s, link: %s, point: [%s]}" % (n, l, vec(p, ", ")) for n, l, p in robot.contacts]
    if robot.loops:
        out.append("loops:")
        for L in robot.loops:
            extra = ", length: %s" % num(L["length"]) if "length" in L else ""
            out.append("  - {name: %s, kind: %s, link: %s, point: [%s], anchor: [%s]%s}" % (
                L["name"], L["kind"], L["link"], vec(L["point"], ", "), vec(L["anchor"], ", "), extra))
    if robot.home:
        out.append("home:")
        out += ["  %s: %s" % (k, num(v)) for k, v in robot.home.items()]
    if robot.mirror:
        out.append("mirror:  # left/right mirror map for periodic gaits: joint pairs that swap, joints whose sign flips")
        out.append("  swap: [%s]" % ", ".join("[%s, %s]" % p for p in robot.mirror["swap"]))
        out.append("  flip: " + yaml_list(robot.mirror["flip"]))
    return "\n".join(out) + "\n"


def files(robot):
    d = os.path.join(HERE, robot.name)
    return {os.path.join(d, robot.name + ".urdf"): urdf(robot), os.path.join(d, "model.yaml"): model_yaml(robot)}


def table(robots):
    rows = ["| robot | base | DOF (nq) | state dim | nu | contacts | loop rows | total mass (kg) | mass from |",
            "|---|---|---|---|---|---|---|---|---|"]
    for r in robots:
        nq = len(base_coordinates(r)) + sum(1 for j in r.joints if j.kind != "fixed")
        loop_rows = sum(1 if L["kind"] == "distance" else (2 if r.planar else 3) for L in r.loops)
        rows.append("| %s | %s | %d | %d | %d | %d | %d | %.6f | %s |" % (
            r.name, r.floating_base, nq, 2 * nq, len(r.actuated), len(r.contacts), loop_rows, r.total_mass(),
            r.mass_note))
    return "\n".join(rows)


def main(argv):
    robots = [make() for make in ROBOTS]
    if "--table" in argv:
        print(table(robots))
        return 0
    stale = []
    for r in robots:
        for path, text in files(r).items():
            old = open(path).read() if os.path.exists(path) else None
            if old == text:
                continue
            if "--check" in argv:
                stale.append(path)
            else:
                os.makedirs(os.path.dirname(path), exist_ok=True)
                with open(path, "w") as f:
                    f.write(text)
                print("wrote", os.path.relpath(path, os.path.dirname(HERE)))
    if stale:
        print("stale (run python3 robots/generate_robots.py):\n  " + "\n  ".join(stale))
        return 1
    print("robots/*: up to date" if "--check" in argv else table(robots))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
