"""Scenario YAML reading for the verifier (re-implemented from the documented format).

Frames and units
----------------
Target frame T (m, m/s): centred on the target; for ``dynamics: {model: hcw}`` it is the
Hill/LVLH frame, x radial (away from Earth), y along-track, z orbit normal. Body frame B: the
chaser's. Attitudes are body (or obstacle) to T. Angles in the YAML are degrees unless the key
says ``rad``; inside the verifier everything is SI (rad, rad/s).

Keys read (everything else is ignored, so new planner keys never break the verifier)
-------------------------------------------------------------------------------------
``spacecraft`` mass (100 kg), inertia (principal [3] or symmetric 3x3; diag 16.67), size
(box edge lengths, 1 m cube), max_thrust (1 N per body axis), max_torque (0.055 N m).
``start`` / ``goal``: position (required), velocity (0), attitude_euler_deg [yaw, pitch, roll]
intrinsic Z-Y-X or attitude_quaternion [w, x, y, z] (identity), angular_velocity_deg_s or
angular_velocity_rad_s (0, body frame). ``goal.tolerance``: position 1.0 m, velocity 0.05 m/s,
attitude_deg 5, angular_velocity_deg_s 0.5.
``obstacles``: one-key maps ``sphere {center, radius}``, ``box {center, size, attitude}``,
``cylinder {center, radius, length, attitude}`` (axis = local z, centre = middle of the axis),
``mesh {file, position, attitude, scale}`` (file relative to the scenario's folder); any of
them may carry ``target: true`` (part of the target's body).
``planner.clearance_m`` (0.5 m).
``dynamics``: ``{model: free_space}`` (default) or ``{model: hcw, mean_motion_rad_s: n}`` or
``{model: hcw, orbit_altitude_km: h}`` with n = sqrt(mu / (Re + h)^3), mu = 398600.4418
km^3/s^2, Re = 6378.137 km; ``gravity_gradient`` (false).
``approach`` (every sub-block optional): ``port {position, axis}`` (axis normalised),
``cone {half_angle_deg, range_m, apex_offset_m (0)}``, ``closing_speed {per_m, floor_mps}``,
``keep_out_sphere {center ([0,0,0]), radius_m}``, ``keep_out_ellipsoid {center, semi_axes_m,
axes}``, ``keep_out: [{sphere: {center, radius_m}} | {ellipsoid: {...}}]``,
``plume {range_m, half_angle_deg}``, ``passive_safety {horizon_s, velocity_error_mps (0)}``,
``capture {lateral_m, angle_deg, closing_speed_min_mps, closing_speed_max_mps}`` (the goal
check then judges the final state by this envelope, core.py).
cone, closing_speed and plume need the port; passive_safety needs a keep-out zone.

Numbers may be written as YAML numbers or as strings that parse as numbers (PyYAML reads
``1e-3`` as a string); booleans are never numbers; every number must be finite and within
+-1e12. Invalid input raises ``InputError`` with
one line ``FILE: KEY.PATH: MESSAGE``.
"""
import math
import os

import numpy as np
import yaml

from .errors import InputError
from . import keep_out
from . import rotations as rot

MU_EARTH_KM3_S2 = 398600.4418
R_EARTH_KM = 6378.137
MAX_MAGNITUDE = 1e12            # no scenario number is larger: beyond it the numerics overflow


class Spacecraft:
    def __init__(self, mass, inertia, size, max_thrust, max_torque):
        self.mass = mass
        self.inertia = inertia                      # 3x3 tuple of tuples, kg m^2
        self.inertia_inv = _inverse3(inertia)
        self.size = size                            # box edge lengths, m
        self.half = tuple(0.5 * s for s in size)    # half extents, m
        self.half_diagonal = math.sqrt(sum(h * h for h in self.half))
        self.max_thrust = max_thrust
        self.max_torque = max_torque


class State:
    """r (m, T), v (m/s, T), q (body->T, scalar first), w (rad/s, body rate relative to T)."""

    def __init__(self, r, v, q, w):
        self.r, self.v, self.q, self.w = tuple(r), tuple(v), tuple(q), tuple(w)

    def as_tuple(self):
        return self.r + self.v + self.q + self.w


class Tolerance:
    def __init__(self, position_m, velocity_mps, attitude_deg, angular_velocity_deg_s):
        self.position_m = position_m
        self.velocity_mps = velocity_mps
        self.attitude_deg = attitude_deg
        self.angular_velocity_deg_s = angular_velocity_deg_s


class Obstacle:
    """kind: sphere | box | cylinder | mesh; centre/attitude place the shape in T.

    sphere: center, radius.  box: center, q, half (half extents).  cylinder: center, q,
    radius, half_length (local z axis).  mesh: file, center (= position), q, scale, and
    ``mesh`` (a meshes.Mesh in T coordinates) once loaded.
    """

    def __init__(self, index, kind, target, **fields):
        self.index = index
        self.kind = kind
        self.target = target
        self.__dict__.update(fields)

    @property
    def label(self):
        name = "obstacles[%d].%s" % (self.index, self.kind)
        if self.kind == "mesh":
            name += " (%s)" % os.path.basename(self.file)
        return name


class Dynamics:
    def __init__(self, model="free_space", mean_motion=0.0, gravity_gradient=False):
        self.model = model
        self.mean_motion = mean_motion              # rad/s (0 in free space)
        self.gravity_gradient = gravity_gradient


class Approach:
    """Each attribute is None when its block is absent. Angles are stored in degrees."""

    def __init__(self):
        self.port_position = None
        self.port_axis = None
        self.cone = None            # dict half_angle_deg, range_m
        self.closing_speed = None   # dict per_m, floor_mps
        self.keep_out = None        # dict center, radius_m (the keep_out_sphere shorthand)
        self.zones = []             # keep_out_ellipsoid and the keep_out list (keep_out.py dicts)
        self.plume = None           # dict range_m, half_angle_deg
        self.passive_safety = None  # dict horizon_s, velocity_error_mps
        self.capture = None         # dict lateral_m, angle_deg, closing_speed_min/max_mps


class Scenario:
    def __init__(self):
        self.path = None
        self.base_dir = "."
        self.name = None
        self.spacecraft = None
        self.start = None
        self.goal = None
        self.tolerance = None
        self.obstacles = []
        self.clearance_m = 0.5
        self.dynamics = Dynamics()
        self.approach = None


# ------------------------------------------------------------------------------ reading


def load_scenario(source, base_dir=None, load_meshes=True):
    """Scenario from a YAML path or an already-parsed dict.

    ``base_dir`` resolves mesh files for a dict (default: the current directory).
    """
    if isinstance(source, Scenario):
        return source
    if isinstance(source, dict):
        where = "<scenario>"
        data = source
        folder = base_dir if base_dir is not None else os.getcwd()
        path = None
    else:
        path = os.fspath(source)
        where = path
        data = _read_yaml(path)
        folder = base_dir if base_dir is not None else os.path.dirname(os.path.abspath(path))
    sc = _parse(_Reader(where), data, folder)
    sc.path = path
    if sc.name is None:
        sc.name = os.path.splitext(os.path.basename(path))[0] if path else "scenario"
    if load_meshes:
        from . import meshes
        for ob in sc.obstacles:
            if ob.kind == "mesh":
                ob.mesh = meshes.load_placed_mesh(ob.file, ob.scale, ob.q, ob.center, where,
                                                  "obstacles[%d].mesh.file" % ob.index)
    return sc


def _read_yaml(path):
    try:
        with open(path, "r", encoding="utf-8") as f:
            text = f.read()
    except OSError as e:
        raise InputError("%s: cannot read the scenario: %s" % (path, e.strerror or e))
    except UnicodeDecodeError:
        raise InputError("%s: not a UTF-8 text file" % path)
    try:
        data = yaml.safe_load(text)
    except yaml.MarkedYAMLError as e:
        mark = e.problem_mark
        loc = "%s:%d:%d" % (path, mark.line + 1, mark.column + 1) if mark else path
        raise InputError("%s: YAML syntax error: %s" % (loc, e.problem or e))
    except yaml.YAMLError as e:
        raise InputError("%s: YAML error: %s" % (path, str(e).splitlines()[0]))
    if not isinstance(data, dict):
        raise InputError("%s: the scenario must be a YAML mapping" % path)
    return data


class _Reader:
    """Typed access to the YAML tree with error messages FILE: KEY.PATH: MESSAGE."""

    def __init__(self, where):
        self.where = where

    def fail(self, key, message):
        raise InputError("%s: %s: %s" % (self.where, key, message))

    def mapping(self, node, key, required=False):
        if node is None:
            if required:
                self.fail(key, "missing")
            return None
        if not isinstance(node, dict):
            self.fail(key, "expected a mapping, got %s" % _show(node))
        return node

    def number(self, node, key, default=None, positive=False, nonneg=False):
        if node is None:
            if default is None:
                self.fail(key, "missing")
            return float(default)
        value = _as_float(node)
        if value is None:
            self.fail(key, "expected a number, got %s" % _show(node))
        if not math.isfinite(value):
            self.fail(key, "must be finite, got %s" % _show(node))
        if abs(value) > MAX_MAGNITUDE:
            self.fail(key, "out of range (beyond +-%g), got %s" % (MAX_MAGNITUDE, _show(node)))
        if positive and not value > 0.0:
            self.fail(key, "must be positive, got %s" % _show(node))
        if nonneg and value < 0.0:
            self.fail(key, "must be non-negative, got %s" % _show(node))
        return value

    def vector(self, node, key, n=3, default=None, positive=False, nonneg=False,
               allow_scalar=False):
        if node is None:
            if default is None:
                self.fail(key, "missing")
            return tuple(float(x) for x in default)
        if allow_scalar and not isinstance(node, (list, tuple)):
            node = [node] * n
        if not isinstance(node, (list, tuple)) or len(node) != n:
            self.fail(key, "expected a list of %d numbers, got %s" % (n, _show(node)))
        return tuple(self.number(x, "%s[%d]" % (key, i), positive=positive, nonneg=nonneg)
                     for i, x in enumerate(node))

    def boolean(self, node, key, default=False):
        if node is None:
            return default
        if not isinstance(node, bool):
            self.fail(key, "expected true or false, got %s" % _show(node))
        return node

    def attitude(self, node, key):
        """Quaternion (tuple) from attitude_euler_deg or attitude_quaternion of a mapping."""
        euler = node.get("attitude_euler_deg")
        quat = node.get("attitude_quaternion")
        if euler is not None and quat is not None:
            self.fail(key, "give attitude_euler_deg or attitude_quaternion, not both")
        if quat is not None:
            q = self.vector(quat, key + ".attitude_quaternion", n=4)
            nq = rot.qnorm(q)
            if abs(nq - 1.0) > 1e-6:
                self.fail(key + ".attitude_quaternion", "not a unit quaternion (norm %.9g)" % nq)
            return rot.qnormalize(q)
        if euler is not None:
            e = self.vector(euler, key + ".attitude_euler_deg")
            return rot.from_euler_zyx_deg(*e)
        return (1.0, 0.0, 0.0, 0.0)


def _as_float(node):
    if isinstance(node, bool):
        return None
    if isinstance(node, (int, float)):
        return float(node)
    if isinstance(node, str):
        try:
            return float(node.strip())
        except ValueError:
            return None
    return None


def _show(node):
    text = repr(node)
    return text if len(text) <= 60 else text[:57] + "..."


def _parse(rd, data, folder):
    sc = Scenario()
    sc.base_dir = folder
    name = data.get("name")
    sc.name = str(name) if name is not None else None
    sc.spacecraft = _parse_spacecraft(rd, data.get("spacecraft"))
    sc.start = _parse_state(rd, rd.mapping(data.get("start"), "start", required=True), "start")
    goal = rd.mapping(data.get("goal"), "goal", required=True)
    sc.goal = _parse_state(rd, goal, "goal")
    sc.tolerance = _parse_tolerance(rd, goal.get("tolerance"))
    planner = rd.mapping(data.get("planner"), "planner") or {}
    sc.clearance_m = rd.number(planner.get("clearance_m"), "planner.clearance_m", default=0.5,
                               nonneg=True)
    sc.obstacles = _parse_obstacles(rd, data.get("obstacles"), folder)
    sc.dynamics = _parse_dynamics(rd, data.get("dynamics"))
    if data.get("approach") is not None:
        sc.approach = _parse_approach(rd, rd.mapping(data.get("approach"), "approach"))
    return sc


def _parse_spacecraft(rd, node):
    node = rd.mapping(node, "spacecraft") or {}
    mass = rd.number(node.get("mass"), "spacecraft.mass", default=100.0, positive=True)
    inertia = _parse_inertia(rd, node.get("inertia"))
    size = rd.vector(node.get("size"), "spacecraft.size", default=(1.0, 1.0, 1.0),
                     positive=True, allow_scalar=True)
    thrust = rd.vector(node.get("max_thrust"), "spacecraft.max_thrust", default=(1.0,) * 3,
                       nonneg=True, allow_scalar=True)
    torque = rd.vector(node.get("max_torque"), "spacecraft.max_torque", default=(0.055,) * 3,
                       nonneg=True, allow_scalar=True)
    return Spacecraft(mass, inertia, size, thrust, torque)


def _parse_inertia(rd, node):
    key = "spacecraft.inertia"
    if node is None:
        d = 16.67
        return ((d, 0.0, 0.0), (0.0, d, 0.0), (0.0, 0.0, d))
    if isinstance(node, (list, tuple)) and len(node) == 3 and all(
            isinstance(r, (list, tuple)) for r in node):
        rows = tuple(rd.vector(r, "%s[%d]" % (key, i)) for i, r in enumerate(node))
        scale = max(abs(x) for r in rows for x in r)
        for i in range(3):
            for j in range(i + 1, 3):
                if abs(rows[i][j] - rows[j][i]) > 1e-9 * max(scale, 1e-300):
                    rd.fail(key, "the 3x3 inertia is not symmetric")
        if not _positive_definite(rows):
            rd.fail(key, "the 3x3 inertia is not positive definite")
        return rows
    diag = rd.vector(node, key, positive=True)
    return ((diag[0], 0.0, 0.0), (0.0, diag[1], 0.0), (0.0, 0.0, diag[2]))


def _positive_definite(m):
    a = m[0][0]
    b = m[0][0] * m[1][1] - m[0][1] * m[1][0]
    return a > 0.0 and b > 0.0 and _det3(m) > 0.0


def _det3(m):
    return (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]))


def _inverse3(m):
    d = _det3(m)
    c = [[0.0] * 3 for _ in range(3)]
    for i in range(3):
        for j in range(3):
            a, b = [k for k in range(3) if k != j], [k for k in range(3) if k != i]
            minor = m[a[0]][b[0]] * m[a[1]][b[1]] - m[a[0]][b[1]] * m[a[1]][b[0]]
            c[i][j] = (-1.0) ** (i + j) * minor / d
    return tuple(tuple(r) for r in c)


def _parse_state(rd, node, key):
    r = rd.vector(node.get("position"), key + ".position")
    v = rd.vector(node.get("velocity"), key + ".velocity", default=(0.0, 0.0, 0.0))
    q = rd.attitude(node, key)
    deg = node.get("angular_velocity_deg_s")
    rad = node.get("angular_velocity_rad_s")
    if deg is not None and rad is not None:
        rd.fail(key, "give angular_velocity_deg_s or angular_velocity_rad_s, not both")
    if deg is not None:
        w = tuple(math.radians(x) for x in rd.vector(deg, key + ".angular_velocity_deg_s"))
    else:
        w = rd.vector(rad, key + ".angular_velocity_rad_s", default=(0.0, 0.0, 0.0))
    return State(r, v, q, w)


def _parse_tolerance(rd, node):
    node = rd.mapping(node, "goal.tolerance") or {}
    k = "goal.tolerance."
    return Tolerance(
        rd.number(node.get("position"), k + "position", default=1.0, positive=True),
        rd.number(node.get("velocity"), k + "velocity", default=0.05, positive=True),
        rd.number(node.get("attitude_deg"), k + "attitude_deg", default=5.0, positive=True),
        rd.number(node.get("angular_velocity_deg_s"), k + "angular_velocity_deg_s",
                  default=0.5, positive=True))


_OBSTACLE_KINDS = ("sphere", "box", "cylinder", "mesh")


def _parse_obstacles(rd, node, folder):
    if node is None:
        return []
    if not isinstance(node, list):
        rd.fail("obstacles", "expected a list, got %s" % _show(node))
    out = []
    for i, item in enumerate(node):
        key = "obstacles[%d]" % i
        if not isinstance(item, dict) or len(item) != 1:
            rd.fail(key, "expected a one-key mapping (sphere, box, cylinder or mesh), got %s"
                    % _show(item))
        kind, body = next(iter(item.items()))
        if kind not in _OBSTACLE_KINDS:
            rd.fail(key, "unknown obstacle kind %s (expected sphere, box, cylinder or mesh)"
                    % _show(kind))
        key = "%s.%s" % (key, kind)
        body = rd.mapping(body, key, required=True)
        target = rd.boolean(body.get("target"), key + ".target")
        out.append(_parse_obstacle(rd, i, kind, body, key, target, folder))
    return out


def _parse_obstacle(rd, i, kind, body, key, target, folder):
    if kind == "sphere":
        return Obstacle(i, kind, target,
                        center=rd.vector(body.get("center"), key + ".center"),
                        radius=rd.number(body.get("radius"), key + ".radius", positive=True))
    if kind == "box":
        size = rd.vector(body.get("size"), key + ".size", positive=True)
        return Obstacle(i, kind, target, center=rd.vector(body.get("center"), key + ".center"),
                        q=rd.attitude(body, key), half=tuple(0.5 * s for s in size))
    if kind == "cylinder":
        return Obstacle(i, kind, target, center=rd.vector(body.get("center"), key + ".center"),
                        q=rd.attitude(body, key),
                        radius=rd.number(body.get("radius"), key + ".radius", positive=True),
                        half_length=0.5 * rd.number(body.get("length"), key + ".length",
                                                    positive=True))
    f = body.get("file")
    if not isinstance(f, str) or not f:
        rd.fail(key + ".file", "expected a file name, got %s" % _show(f))
    scale = body.get("scale")
    if isinstance(scale, (list, tuple)):
        scale = rd.vector(scale, key + ".scale", positive=True)
    else:
        scale = (rd.number(scale, key + ".scale", default=1.0, positive=True),) * 3
    return Obstacle(i, kind, target, file=os.path.join(folder, f), scale=scale,
                    center=rd.vector(body.get("position"), key + ".position",
                                     default=(0.0, 0.0, 0.0)),
                    q=rd.attitude(body, key), mesh=None)


def _parse_dynamics(rd, node):
    node = rd.mapping(node, "dynamics")
    if node is None:
        return Dynamics()
    model = node.get("model", "free_space")
    if model == "free_space":
        return Dynamics()
    if model != "hcw":
        rd.fail("dynamics.model", "expected free_space or hcw, got %s" % _show(model))
    n_node, h_node = node.get("mean_motion_rad_s"), node.get("orbit_altitude_km")
    if (n_node is None) == (h_node is None):
        rd.fail("dynamics", "hcw needs exactly one of mean_motion_rad_s and orbit_altitude_km")
    if n_node is not None:
        n = rd.number(n_node, "dynamics.mean_motion_rad_s", positive=True)
    else:
        h = rd.number(h_node, "dynamics.orbit_altitude_km", nonneg=True)
        n = math.sqrt(MU_EARTH_KM3_S2 / (R_EARTH_KM + h) ** 3)
    gg = rd.boolean(node.get("gravity_gradient"), "dynamics.gravity_gradient")
    return Dynamics("hcw", n, gg)


def _parse_approach(rd, node):
    ap = Approach()
    k = "approach."
    port = rd.mapping(node.get("port"), k + "port")
    if port is not None:
        ap.port_position = rd.vector(port.get("position"), k + "port.position")
        axis = rd.vector(port.get("axis"), k + "port.axis")
        na = math.sqrt(sum(a * a for a in axis))
        if not na > 0.0:
            rd.fail(k + "port.axis", "must not be zero")
        ap.port_axis = tuple(a / na for a in axis)
    cone = rd.mapping(node.get("cone"), k + "cone")
    if cone is not None:
        half = rd.number(cone.get("half_angle_deg"), k + "cone.half_angle_deg", nonneg=True)
        if half > 180.0:
            rd.fail(k + "cone.half_angle_deg", "must be at most 180, got %g" % half)
        ap.cone = {"half_angle_deg": half,
                   "range_m": rd.number(cone.get("range_m"), k + "cone.range_m", positive=True),
                   "apex_offset_m": rd.number(cone.get("apex_offset_m"), k + "cone.apex_offset_m",
                                              default=0.0, nonneg=True)}
    cs = rd.mapping(node.get("closing_speed"), k + "closing_speed")
    if cs is not None:
        ap.closing_speed = {
            "per_m": rd.number(cs.get("per_m"), k + "closing_speed.per_m", nonneg=True),
            "floor_mps": rd.number(cs.get("floor_mps"), k + "closing_speed.floor_mps",
                                   nonneg=True)}
    ko = rd.mapping(node.get("keep_out_sphere"), k + "keep_out_sphere")
    if ko is not None:
        ap.keep_out = {
            "center": rd.vector(ko.get("center"), k + "keep_out_sphere.center",
                                default=(0.0, 0.0, 0.0)),
            "radius_m": rd.number(ko.get("radius_m"), k + "keep_out_sphere.radius_m",
                                  positive=True)}
    ke = rd.mapping(node.get("keep_out_ellipsoid"), k + "keep_out_ellipsoid")
    if ke is not None:
        ap.zones.append(_parse_ellipsoid(rd, ke, k + "keep_out_ellipsoid"))
    zl = node.get("keep_out")
    if zl is not None:
        if not isinstance(zl, list):
            rd.fail(k + "keep_out", "expected a list of zones, got %s" % _show(zl))
        for i, z in enumerate(zl):
            key = "%skeep_out[%d]" % (k, i)
            if not isinstance(z, dict) or len(z) != 1 or list(z)[0] not in ("sphere", "ellipsoid"):
                rd.fail(key, "expected {sphere: {...}} or {ellipsoid: {...}}")
            if "sphere" in z:
                sp = rd.mapping(z["sphere"], key + ".sphere", required=True)
                ap.zones.append(keep_out.sphere(
                    rd.vector(sp.get("center"), key + ".sphere.center"),
                    rd.number(sp.get("radius_m"), key + ".sphere.radius_m", positive=True)))
            else:
                el = rd.mapping(z["ellipsoid"], key + ".ellipsoid", required=True)
                ap.zones.append(_parse_ellipsoid(rd, el, key + ".ellipsoid"))
    cp = rd.mapping(node.get("capture"), k + "capture")
    if cp is not None:
        ap.capture = {key: rd.number(cp.get(key), k + "capture." + key, nonneg=True)
                      for key in ("lateral_m", "angle_deg", "closing_speed_min_mps",
                                  "closing_speed_max_mps")}
        if not ap.capture["closing_speed_max_mps"] > ap.capture["closing_speed_min_mps"]:
            rd.fail(k + "capture.closing_speed_max_mps", "must be above closing_speed_min_mps")
        if ap.port_position is None:
            rd.fail(k + "capture", "needs approach.port")
    pl = rd.mapping(node.get("plume"), k + "plume")
    if pl is not None:
        half = rd.number(pl.get("half_angle_deg"), k + "plume.half_angle_deg", nonneg=True)
        if half > 180.0:
            rd.fail(k + "plume.half_angle_deg", "must be at most 180, got %g" % half)
        ap.plume = {"range_m": rd.number(pl.get("range_m"), k + "plume.range_m", positive=True),
                    "half_angle_deg": half}
    ps = rd.mapping(node.get("passive_safety"), k + "passive_safety")
    if ps is not None:
        ap.passive_safety = {"horizon_s": rd.number(ps.get("horizon_s"),
                                                    k + "passive_safety.horizon_s",
                                                    positive=True),
                             "velocity_error_mps": rd.number(
                                 ps.get("velocity_error_mps"),
                                 k + "passive_safety.velocity_error_mps", default=0.0,
                                 nonneg=True)}
    for block in ("cone", "closing_speed", "plume"):
        if getattr(ap, block) is not None and ap.port_position is None:
            rd.fail(k + block, "needs approach.port")
    if ap.passive_safety is not None and ap.keep_out is None and not ap.zones:
        rd.fail(k + "passive_safety", "needs a keep-out zone")
    return ap


def _parse_ellipsoid(rd, node, key):
    axes = node.get("axes")
    m = np.eye(3)
    if axes is not None:
        if not isinstance(axes, list) or len(axes) != 3:
            rd.fail(key + ".axes", "expected 3 directions")
        for j in range(3):
            d = np.asarray(rd.vector(axes[j], "%s.axes[%d]" % (key, j)), dtype=float)
            nd = np.linalg.norm(d)
            if not nd > 0.0:
                rd.fail("%s.axes[%d]" % (key, j), "must not be zero")
            m[:, j] = d / nd
        if not np.allclose(m.T @ m, np.eye(3), atol=1e-6):
            rd.fail(key + ".axes", "must be mutually perpendicular")
    return keep_out.ellipsoid(rd.vector(node.get("center"), key + ".center"),
                              rd.vector(node.get("semi_axes_m"), key + ".semi_axes_m",
                                        positive=True), m)
