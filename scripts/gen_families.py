#!/usr/bin/python3
"""Seeded generator of the scenario families of issue 10 section 6 and issue 11 (HCW targets).

    /usr/bin/python3 scripts/gen_families.py [--seed 2026] [--count 10] [--out examples/families]
    /usr/bin/python3 scripts/gen_families.py --check      # regenerate in memory, compare with the shipped files

Writes OUT/FAMILY/FAMILY-NN.yaml in the sbmpo-plan scenario format (README, "Scenario format").
Each family draws from its own generator, random.Random("SEED/FAMILY"), and uses only
random(), so the files are a function of the seed alone (text, with fixed decimals).
Every scenario leaves the planner block at the library defaults except `objective`.

Families (goal at the target origin unless stated; distances are start to goal):
  spheres_min_time, spheres_min_distance  the same layouts: 0-20 spheres, starts at 20-1000 m
                                          (log-uniform), centres near the start-goal line
  wall_on_line, wall_off_line             a wall of four boxes with a 10 m square gap on the
                                          line, or with its centre 20 m off the line
  station_behind, station_beside          boxes and cylinders (core, truss, modules, panels);
                                          the goal behind the core, or beside it
  tunnel                                  a wall with a 6 m square tunnel through it, 20-40 m long
  tumbling                                start spinning at 1-5 deg/s about a random axis
  drifting                                start moving at 0.1-0.5 m/s in a random direction
  rotated_goal                            any goal attitude (uniform random quaternion)
  moving_goal                             goal velocity 0.02-0.2 m/s, random direction
  rotating_goal                           goal body rate 0.2-2 deg/s, random axis and attitude
  anisotropic                             unequal thrust, torque, inertia and size per axis
  docking                                 docking-grade tolerance (0.1 m, 0.01 m/s, 1 deg,
                                          0.01 deg/s: scenarios.hpp docking_tolerance())
  hcw_min_time, hcw_min_distance          HCW at 400 km, 0-12 spheres (the paper's clutter
                                          rule), starts at 100-220 m; the same layouts
  wall_series                             2-3 parallel walls, 10 m gaps staggered (one on the
                                          line, the others 12-20 m off it); min_time for NN % 4
                                          in {0, 1}, min_distance otherwise
  tunnel_bent                             a dog-leg 6 m tunnel (along, 10-16 m sideways, along)
                                          through a wall at its entry
  station_far_port                        the station, the goal 4-6 m off the core's far face
  hcw_detours                             under HCW at 400 km: an off-line wall gap, a tunnel,
                                          the far-side port in turn; min_time, then
                                          min_distance, every three
Families with structures (walls, stations, tunnel) alternate min_time (even NN) and
min_distance (odd NN); the others use min_time unless named.
"""
import argparse
import math
import os
import random
import sys

DEFAULT_SEED = 2026
DEFAULT_COUNT = 10
HCW_COUNT = 20


# ----------------------------------------------------------------------------- small math

def unit(v):
    n = math.sqrt(sum(c * c for c in v))
    return [c / n for c in v]


def add(a, b):
    return [x + y for x, y in zip(a, b)]


def sub(a, b):
    return [x - y for x, y in zip(a, b)]


def scale(a, s):
    return [x * s for x in a]


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def norm(a):
    return math.sqrt(dot(a, a))


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def euler_zyx_matrix(yaw, pitch, roll):
    """Rotation matrix of intrinsic Z-Y-X (yaw, pitch, roll), radians: R = Rz Ry Rx."""
    cy, sy = math.cos(yaw), math.sin(yaw)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cr, sr = math.cos(roll), math.sin(roll)
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]


def mat_vec(m, v):
    return [dot(row, v) for row in m]


class Gen:
    """random() only, so the stream is the same on every Python 3."""

    def __init__(self, seed, family):
        self.r = random.Random("%d/%s" % (seed, family))

    def u(self, lo, hi):
        return lo + (hi - lo) * self.r.random()

    def i(self, lo, hi):  # inclusive
        return min(hi, lo + int(self.r.random() * (hi - lo + 1)))

    def direction(self):
        while True:
            v = [self.u(-1, 1) for _ in range(3)]
            n = norm(v)
            if 0.1 < n <= 1.0:
                return scale(v, 1.0 / n)

    def quaternion(self):
        """Uniform random unit quaternion (w, x, y, z), w >= 0 (Shoemake)."""
        u1, u2, u3 = self.r.random(), self.r.random(), self.r.random()
        a, b = math.sqrt(1 - u1), math.sqrt(u1)
        q = [b * math.cos(2 * math.pi * u3), a * math.sin(2 * math.pi * u2),
             a * math.cos(2 * math.pi * u2), b * math.sin(2 * math.pi * u3)]
        if q[0] < 0:
            q = [-c for c in q]
        return q

    def euler_deg(self, max_pitch=60.0):
        return [self.u(-180, 180), self.u(-max_pitch, max_pitch), self.u(-180, 180)]


# ----------------------------------------------------------------------------- YAML text

def f3(x):
    s = "%.3f" % x
    return "0.000" if s == "-0.000" else s


def f6(x):
    s = "%.6f" % x
    return "0.000000" if s == "-0.000000" else s


def vec(v, fmt=f3):
    return "[" + ", ".join(fmt(c) for c in v) + "]"


class Scenario:
    def __init__(self, name, comment):
        self.name = name
        self.comment = comment
        self.spacecraft = None      # dict of key -> list
        self.start = {"position": [0, 0, 0]}
        self.goal = {"position": [0.0, 0.0, 0.0]}
        self.tolerance = None       # [pos, vel, att_deg, rate_deg_s]
        self.dynamics = None        # text
        self.obstacles = []         # text lines
        self.objective = "min_time"

    def text(self, header):
        out = ["# " + line if line else "#" for line in header]
        out += ["# " + line for line in self.comment]
        out.append("name: %s" % self.name)
        if self.spacecraft:
            out.append("spacecraft:")
            for k in ("mass", "inertia", "size", "max_thrust", "max_torque"):
                if k in self.spacecraft:
                    v = self.spacecraft[k]
                    out.append("  %s: %s" % (k, f3(v) if isinstance(v, float) else vec(v, f6 if k == "max_torque" else f3)))
        for label, st in (("start", self.start), ("goal", self.goal)):
            out.append("%s:" % label)
            out.append("  position: %s" % vec(st["position"]))
            if "velocity" in st:
                out.append("  velocity: %s" % vec(st["velocity"], f6))
            if "euler" in st:
                out.append("  attitude_euler_deg: %s" % vec(st["euler"]))
            if "quaternion" in st:
                out.append("  attitude_quaternion: %s" % vec(st["quaternion"], lambda x: "%.9f" % x))
            if "rate_deg_s" in st:
                out.append("  angular_velocity_deg_s: %s" % vec(st["rate_deg_s"], f6))
            if label == "goal" and self.tolerance:
                t = self.tolerance
                out.append("  tolerance: {position: %s, velocity: %s, attitude_deg: %s, angular_velocity_deg_s: %s}"
                           % tuple(repr(x) for x in t))
        if self.dynamics:
            out.append("dynamics: %s" % self.dynamics)
        if self.obstacles:
            out.append("obstacles:")
            out += ["  - " + o for o in self.obstacles]
        out.append("planner:")
        out.append("  objective: %s        # every other setting is the library default" % self.objective)
        return "\n".join(out) + "\n"


def sphere(c, r):
    return "sphere: {center: %s, radius: %s}" % (vec(c), f3(r))


def box(c, size, euler=None):
    s = "box: {center: %s, size: %s" % (vec(c), vec(size))
    if euler is not None:
        s += ", attitude_euler_deg: %s" % vec(euler)
    return s + "}"


def cylinder(c, r, length, euler=None):
    s = "cylinder: {center: %s, radius: %s, length: %s" % (vec(c), f3(r), f3(length))
    if euler is not None:
        s += ", attitude_euler_deg: %s" % vec(euler)
    return s + "}"


class Frame:
    """A random rigid rotation of a whole layout about the goal (the origin)."""

    def __init__(self, g, max_pitch=40.0):
        self.euler = g.euler_deg(max_pitch)
        self.m = euler_zyx_matrix(*[math.radians(a) for a in self.euler])

    def p(self, v):
        return mat_vec(self.m, v)

    def compose(self, local_euler):
        """Euler angles (deg) of the frame's rotation times a local rotation."""
        lm = euler_zyx_matrix(*[math.radians(a) for a in local_euler])
        m = [[sum(self.m[i][k] * lm[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
        pitch = math.asin(max(-1.0, min(1.0, -m[2][0])))
        yaw = math.atan2(m[1][0], m[0][0])
        roll = math.atan2(m[2][1], m[2][2])
        return [math.degrees(yaw), math.degrees(pitch), math.degrees(roll)]


# ----------------------------------------------------------------------------- families

def clutter(g, start, goal, n, radius_lo, radius_hi, offset_hi, keep_clear):
    """n spheres near the start-goal line, each keep_clear m off the start and the goal."""
    out = []
    d = sub(goal, start)
    while len(out) < n:
        t = g.u(0.15, 0.85)
        c = add(start, scale(d, t))
        off = g.direction()
        off = sub(off, scale(unit(d), dot(off, unit(d))))
        if norm(off) < 1e-6:
            continue
        c = add(c, scale(unit(off), g.u(0.0, offset_hi)))
        r = g.u(radius_lo, radius_hi)
        if norm(sub(c, start)) - r < keep_clear or norm(sub(c, goal)) - r < keep_clear:
            continue
        out.append((c, r))
    return out


def fam_spheres(g, k, objective):
    n = g.i(0, 20)
    dist = math.exp(g.u(math.log(20.0), math.log(1000.0)))
    start = scale(g.direction(), dist)
    s = Scenario("", ["%d spheres, start %.1f m from the goal" % (n, dist)])
    s.start = {"position": start, "euler": g.euler_deg()}
    rhi = max(1.5, min(40.0, 0.06 * dist))
    for c, r in clutter(g, start, [0, 0, 0], n, 0.4 * rhi, rhi, 0.08 * dist, 3.0):
        s.obstacles.append(sphere(c, r))
    s.objective = objective
    return s


def wall_boxes(fr, x, half, gap_centre, gap, thick=1.0):
    """Four boxes in the plane x (local frame) covering [-half, half]^2 except a square gap."""
    gy, gz = gap_centre
    h = gap / 2.0
    out = []
    # left and right of the gap (full height), then above and below it (gap width)
    pieces = [((gy - h - half) / 2.0, 0.0, (gy - h) - (-half), 2 * half),
              ((gy + h + half) / 2.0, 0.0, half - (gy + h), 2 * half),
              (gy, (gz + h + half) / 2.0, gap, half - (gz + h)),
              (gy, (gz - h - half) / 2.0, gap, (gz - h) - (-half))]
    for cy, cz, ly, lz in pieces:
        if ly <= 0.01 or lz <= 0.01:
            continue
        out.append(box(fr.p([x, cy, cz]), [thick, ly, lz], fr.euler))
    return out


def fam_wall(g, k, off_line):
    fr = Frame(g)
    dist = g.u(60.0, 150.0)
    wx = -g.u(0.3, 0.6) * dist
    half = g.u(35.0, 50.0)
    if off_line:
        a = g.u(0, 2 * math.pi)
        gc = (20.0 * math.cos(a), 20.0 * math.sin(a))
    else:
        gc = (g.u(-1.0, 1.0), g.u(-1.0, 1.0))
    start_local = [-dist, g.u(-3, 3), g.u(-3, 3)]
    s = Scenario("", ["wall at %.1f m of the %.1f m line, %.0f m half-width, 10 m gap %s" %
                      (-wx, dist, half, "centred 20 m off the line" if off_line else "on the line"),
                      "layout rotated by yaw/pitch/roll %s deg about the goal" % vec(fr.euler)])
    s.start = {"position": fr.p(start_local), "euler": g.euler_deg()}
    s.obstacles = wall_boxes(fr, wx, half, gc, 10.0)
    s.objective = "min_time" if k % 2 == 0 else "min_distance"
    return s


def station_parts(fr, core_c, far_module=True):
    """A station: a 6 x 6 x 10 m core box, a 40 m truss cylinder along local y through it,
    two module cylinders along local x (the +x one left out without far_module), and two
    12 x 6 m panels at the truss ends."""
    cx, cy, cz = core_c
    parts = [box(fr.p([cx, cy, cz]), [6.0, 6.0, 10.0], fr.euler),
             cylinder(fr.p([cx, cy, cz]), 0.8, 40.0, fr.compose([0.0, 0.0, 90.0])),  # z -> y
             cylinder(fr.p([cx - 7.0, cy, cz]), 2.0, 8.0, fr.compose([0.0, 90.0, 0.0])),  # z -> x
             cylinder(fr.p([cx + 7.0, cy, cz + 2.0]), 1.5, 6.0, fr.compose([0.0, 90.0, 0.0])),
             box(fr.p([cx, cy - 20.0, cz]), [0.2, 6.0, 12.0], fr.euler),
             box(fr.p([cx, cy + 20.0, cz]), [0.2, 6.0, 12.0], fr.euler)]
    if not far_module:
        del parts[3]
    return parts


def fam_station(g, k, beside):
    fr = Frame(g)
    dist = g.u(60.0, 160.0)
    if beside:
        # the goal 7 m off the core's -z face (beside it), the start far out on the +z side
        core = [g.u(-2.0, 2.0), g.u(-3.0, 3.0), 12.0]
        start_local = [g.u(-0.3, 0.3) * dist, g.u(-0.2, 0.2) * dist, dist]
        where = "beside the core (12 m from its centre, off its -z face), start on the +z side"
    else:
        # the goal behind the core along local x (the modules stick out toward the start)
        core = [g.u(-14.0, -12.0), g.u(-2.0, 2.0), g.u(-2.0, 2.0)]
        start_local = [-dist, g.u(-0.1, 0.1) * dist, g.u(-0.1, 0.1) * dist]
        where = "behind the core (the station between start and goal along local x)"
    s = Scenario("", ["station of boxes and cylinders, goal %s" % where,
                      "start %.1f m out; layout rotated by %s deg about the goal" % (dist, vec(fr.euler))])
    s.start = {"position": fr.p(start_local), "euler": g.euler_deg()}
    s.obstacles = station_parts(fr, core)
    s.objective = "min_time" if k % 2 == 0 else "min_distance"
    return s


def fam_tunnel(g, k):
    fr = Frame(g)
    length = g.u(20.0, 40.0)
    exit_x = -g.u(8.0, 15.0)
    entry_x = exit_x - length
    dist = -entry_x + g.u(20.0, 60.0)
    gap, thick, half = 6.0, 1.0, g.u(30.0, 40.0)
    mid = (entry_x + exit_x) / 2.0
    s = Scenario("", ["a 6 m square tunnel, %.1f m long, through a wall of half-width %.0f m at its entry;" % (length, half),
                      "start %.1f m out on its axis; layout rotated by %s deg about the goal" % (dist, vec(fr.euler))])
    s.start = {"position": fr.p([-dist, g.u(-1, 1), g.u(-1, 1)]), "euler": g.euler_deg()}
    o = gap / 2.0 + thick / 2.0
    for cy, cz, ly, lz in ((o, 0.0, thick, gap + 2 * thick), (-o, 0.0, thick, gap + 2 * thick),
                           (0.0, o, gap, thick), (0.0, -o, gap, thick)):
        s.obstacles.append(box(fr.p([mid, cy, cz]), [length, ly, lz], fr.euler))
    s.obstacles += wall_boxes(fr, entry_x - 0.5, half, (0.0, 0.0), gap + 2 * thick)
    s.objective = "min_time" if k % 2 == 0 else "min_distance"
    return s


def tube_boxes(fr, x0, x1, cy, cz, inner=6.0, thick=1.0, open_sides=()):
    """A square tube along local x from x0 to x1 around (cy, cz): its four walls, each a box
    (thickness `thick`, the corners overlapping). open_sides: of "+y", "-y", "+z", "-z", walls
    left out (where another tube joins)."""
    o = inner / 2.0 + thick / 2.0
    out = []
    for side, (dy, dz, ly, lz) in (("+y", (o, 0.0, thick, inner + 2 * thick)), ("-y", (-o, 0.0, thick, inner + 2 * thick)),
                                   ("+z", (0.0, o, inner, thick)), ("-z", (0.0, -o, inner, thick))):
        if side in open_sides:
            continue
        out.append(box(fr.p([(x0 + x1) / 2.0, cy + dy, cz + dz]), [x1 - x0, ly, lz], fr.euler))
    return out


def fam_wall_series(g, k):
    """Two or three parallel walls between start and goal, each with a 10 m gap, the gaps
    staggered (one on the line, the others 12-20 m off it): the path zig-zags through them."""
    fr = Frame(g)
    n = 2 + (k % 2)
    dist = g.u(90.0, 150.0)
    half = g.u(30.0, 40.0)
    xs = sorted(-g.u(0.2, 0.8) * dist for _ in range(n))
    while any(b - a < 12.0 for a, b in zip(xs, xs[1:])):
        xs = sorted(-g.u(0.2, 0.8) * dist for _ in range(n))
    s = Scenario("", ["%d walls in series (1 m thick, %.0f m half-width, 10 m gaps) on the %.1f m line:" % (n, half, dist),
                      "at %s m from the goal; layout rotated by %s deg about the goal" %
                      (", ".join("%.1f" % -x for x in xs), vec(fr.euler))])
    s.start = {"position": fr.p([-dist, g.u(-2, 2), g.u(-2, 2)]), "euler": g.euler_deg()}
    on = g.i(0, n - 1)
    for i, x in enumerate(xs):
        if i == on:
            gc = (g.u(-1.0, 1.0), g.u(-1.0, 1.0))
        else:
            a, r = g.u(0, 2 * math.pi), g.u(12.0, 20.0)
            gc = (r * math.cos(a), r * math.sin(a))
        s.obstacles += wall_boxes(fr, x, half, gc, 10.0)
    s.objective = "min_time" if k % 4 < 2 else "min_distance"
    return s


def fam_tunnel_bent(g, k):
    """A dog-leg tunnel (6 m square): along the line, then sideways by 10-16 m, then along the
    line again to its exit, through a wall at its entry; the goal past the exit."""
    fr = Frame(g)
    la, lc = g.u(12.0, 20.0), g.u(8.0, 14.0)
    shift = g.u(10.0, 16.0) * (1 if g.r.random() < 0.5 else -1)
    exit_x = -g.u(10.0, 15.0)
    x1 = exit_x - lc            # the second bend (end of the sideways leg)
    x0 = x1 - la                # the entry
    dist = -x0 + g.u(20.0, 50.0)
    half = g.u(30.0, 40.0)
    s = Scenario("", ["a dog-leg 6 m tunnel: %.1f m along the line, %.1f m sideways, %.1f m along it again;" % (la, shift, lc),
                      "start %.1f m out; layout rotated by %s deg about the goal" % (dist, vec(fr.euler))])
    s.start = {"position": fr.p([-dist, g.u(-1, 1), g.u(-1, 1)]), "euler": g.euler_deg()}
    side = "+y" if shift > 0 else "-y"
    other = "-y" if shift > 0 else "+y"
    # leg A: local x in [x0, x1], around (0, 0); its far end closed, its side open at the end
    s.obstacles += tube_boxes(fr, x0, x1 - 6.0, 0.0, 0.0)
    s.obstacles += tube_boxes(fr, x1 - 6.0, x1, 0.0, 0.0, open_sides=(side,))
    s.obstacles.append(box(fr.p([x1 + 0.5, 0.0, 0.0]), [1.0, 8.0, 8.0], fr.euler))  # A's end cap
    # leg B: sideways (local y), x in [x1 - 6, x1], from y = 0 to y = shift
    lo, hi = (3.0, shift - 3.0) if shift > 0 else (shift + 3.0, -3.0)
    cyb, lyb = (lo + hi) / 2.0, hi - lo
    for dx in (-3.5, 3.5):
        s.obstacles.append(box(fr.p([x1 - 3.0 + dx, cyb, 0.0]), [1.0, lyb, 8.0], fr.euler))
    for dz in (-3.5, 3.5):
        s.obstacles.append(box(fr.p([x1 - 3.0, cyb, dz]), [8.0, lyb, 1.0], fr.euler))
    # leg C: along x from x1 - 6 to exit_x around (shift, 0), open toward B at its start
    s.obstacles += tube_boxes(fr, x1 - 6.0, x1, shift, 0.0, open_sides=(other,))
    s.obstacles.append(box(fr.p([x1 - 6.5, shift, 0.0]), [1.0, 8.0, 8.0], fr.euler))  # C's back cap
    s.obstacles += tube_boxes(fr, x1, exit_x, shift, 0.0)
    s.obstacles += wall_boxes(fr, x0 - 0.5, half, (0.0, 0.0), 8.0)
    s.objective = "min_time" if k % 2 == 0 else "min_distance"
    return s


def fam_station_far_port(g, k):
    """The station of station_behind with the goal at a port on the core's far face (4-6 m
    off it, on the side away from the start): the approach must go round the station."""
    fr = Frame(g)
    dist = g.u(60.0, 150.0)
    core = [-g.u(4.0, 6.0) - 3.0, g.u(-1.0, 1.0), g.u(-1.0, 1.0)]   # far face 4-6 m from the goal
    start_local = [-dist, g.u(-0.1, 0.1) * dist, g.u(-0.1, 0.1) * dist]
    s = Scenario("", ["station of boxes and cylinders, goal at a port %.1f m off the core's far face" % (-core[0] - 3.0),
                      "start %.1f m out on the near side; layout rotated by %s deg about the goal" % (dist, vec(fr.euler))])
    s.start = {"position": fr.p(start_local), "euler": g.euler_deg()}
    s.obstacles = station_parts(fr, core, far_module=False)  # the port's side is clear
    s.objective = "min_time" if k % 2 == 0 else "min_distance"
    return s


def fam_hcw_detours(g, k):
    """Under HCW at 400 km: a wall with an off-line gap, a straight tunnel, or the far-side
    port, in turn; both objectives."""
    kind = k % 3
    make = (lambda: fam_wall(g, 1, True), lambda: fam_tunnel(g, 0), lambda: fam_station_far_port(g, 0))[kind]
    s = make()
    s.comment = ["HCW at 400 km; " + s.comment[0]] + s.comment[1:]
    s.dynamics = "{model: hcw, orbit_altitude_km: 400}"
    s.objective = "min_time" if (k // 3) % 2 == 0 else "min_distance"
    return s


def free_start(g, lo=50.0, hi=200.0):
    dist = g.u(lo, hi)
    return dist, scale(g.direction(), dist)


def fam_tumbling(g, k):
    dist, p = free_start(g)
    rate = g.u(1.0, 5.0)
    w = scale(g.direction(), rate)
    s = Scenario("", ["start %.1f m out, tumbling at %.2f deg/s" % (dist, rate)])
    s.start = {"position": p, "euler": g.euler_deg(), "rate_deg_s": w}
    return s


def fam_drifting(g, k):
    dist, p = free_start(g)
    speed = g.u(0.1, 0.5)
    v = scale(g.direction(), speed)
    s = Scenario("", ["start %.1f m out, drifting at %.3f m/s" % (dist, speed)])
    s.start = {"position": p, "velocity": v, "euler": g.euler_deg()}
    return s


def fam_rotated_goal(g, k):
    dist, p = free_start(g)
    s = Scenario("", ["start %.1f m out, goal at any attitude" % dist])
    s.start = {"position": p, "euler": g.euler_deg()}
    s.goal = {"position": [0.0, 0.0, 0.0], "quaternion": g.quaternion()}
    return s


def fam_moving_goal(g, k):
    dist, p = free_start(g)
    speed = g.u(0.02, 0.2)
    s = Scenario("", ["start %.1f m out, goal moving at %.3f m/s" % (dist, speed)])
    s.start = {"position": p, "euler": g.euler_deg()}
    s.goal = {"position": [0.0, 0.0, 0.0], "velocity": scale(g.direction(), speed)}
    return s


def fam_rotating_goal(g, k):
    dist, p = free_start(g)
    rate = g.u(0.2, 2.0)
    s = Scenario("", ["start %.1f m out, goal rotating at %.2f deg/s, any attitude" % (dist, rate)])
    s.start = {"position": p, "euler": g.euler_deg()}
    s.goal = {"position": [0.0, 0.0, 0.0], "quaternion": g.quaternion(),
              "rate_deg_s": scale(g.direction(), rate)}
    return s


def fam_anisotropic(g, k):
    dist, p = free_start(g)
    while True:
        inertia = [g.u(8.0, 30.0) for _ in range(3)]
        if all(inertia[i] + inertia[(i + 1) % 3] > inertia[(i + 2) % 3] * 1.05 for i in range(3)):
            break
    sc = {"mass": g.u(60.0, 200.0), "inertia": inertia,
          "size": [g.u(0.8, 2.0) for _ in range(3)],
          "max_thrust": [g.u(0.3, 1.5) for _ in range(3)],
          "max_torque": [g.u(0.02, 0.08) for _ in range(3)]}
    n = g.i(0, 5)
    s = Scenario("", ["start %.1f m out, anisotropic vehicle, %d spheres" % (dist, n)])
    s.spacecraft = sc
    s.start = {"position": p, "euler": g.euler_deg()}
    for c, r in clutter(g, p, [0, 0, 0], n, 4.0, 10.0, 10.0, 4.0 + max(sc["size"])):
        s.obstacles.append(sphere(c, r))
    return s


def fam_docking(g, k):
    dist, p = free_start(g, 20.0, 200.0)
    n = g.i(0, 5)
    s = Scenario("", ["start %.1f m out, %d spheres, docking-grade tolerance" % (dist, n)])
    s.start = {"position": p, "euler": g.euler_deg()}
    s.tolerance = [0.1, 0.01, 1.0, 0.01]
    for c, r in clutter(g, p, [0, 0, 0], n, 0.02 * dist + 1.0, 0.06 * dist + 1.0, 0.05 * dist, 3.0):
        s.obstacles.append(sphere(c, r))
    s.objective = "min_time" if k % 2 == 0 else "min_distance"
    return s


def fam_hcw(g, k, objective):
    n = g.i(0, 12)
    dist = g.u(100.0, 220.0)
    p = scale(g.direction(), dist)
    s = Scenario("", ["HCW at 400 km, start %.1f m out, %d spheres (the paper's clutter rule)" % (dist, n)])
    s.start = {"position": p, "euler": g.euler_deg()}
    s.dynamics = "{model: hcw, orbit_altitude_km: 400}"
    for c, r in clutter(g, p, [0, 0, 0], n, 4.0, 12.0, 10.0, 3.0):
        s.obstacles.append(sphere(c, r))
    s.objective = objective
    return s


FAMILIES = [
    ("spheres_min_time", "spheres", lambda g, k: fam_spheres(g, k, "min_time")),
    ("spheres_min_distance", "spheres", lambda g, k: fam_spheres(g, k, "min_distance")),
    ("wall_on_line", None, lambda g, k: fam_wall(g, k, False)),
    ("wall_off_line", None, lambda g, k: fam_wall(g, k, True)),
    ("station_behind", None, lambda g, k: fam_station(g, k, False)),
    ("station_beside", None, lambda g, k: fam_station(g, k, True)),
    ("tunnel", None, fam_tunnel),
    ("tumbling", None, fam_tumbling),
    ("drifting", None, fam_drifting),
    ("rotated_goal", None, fam_rotated_goal),
    ("moving_goal", None, fam_moving_goal),
    ("rotating_goal", None, fam_rotating_goal),
    ("anisotropic", None, fam_anisotropic),
    ("docking", None, fam_docking),
    ("hcw_min_time", "hcw", lambda g, k: fam_hcw(g, k, "min_time")),
    ("hcw_min_distance", "hcw", lambda g, k: fam_hcw(g, k, "min_distance")),
    # issue 23: detours around big obstacles
    ("wall_series", None, fam_wall_series),
    ("tunnel_bent", None, fam_tunnel_bent),
    ("station_far_port", None, fam_station_far_port),
    ("hcw_detours", None, fam_hcw_detours),
]


def generate(seed, count):
    """{relative path: text} of every scenario."""
    files = {}
    for family, stream, make in FAMILIES:
        g = Gen(seed, stream or family)   # families that share a stream share their layouts
        n = HCW_COUNT if family.startswith("hcw") and count == DEFAULT_COUNT else count
        for k in range(n):
            s = make(g, k)
            s.name = "%s-%02d" % (family, k)
            header = ["Generated by scripts/gen_families.py --seed %d (family %s, instance %d);" % (seed, family, k),
                      "do not edit: regenerate, and check with --check."]
            files[os.path.join(family, s.name + ".yaml")] = s.text(header)
    return files


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seed", type=int, default=DEFAULT_SEED)
    ap.add_argument("--count", type=int, default=DEFAULT_COUNT,
                    help="instances per family (HCW families: %d at the default)" % HCW_COUNT)
    ap.add_argument("--out", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..",
                                                   "examples", "families"))
    ap.add_argument("--check", action="store_true",
                    help="compare the generated text with the files in --out; exit 1 on a difference")
    a = ap.parse_args(argv)
    if a.count < 1:
        ap.error("--count must be at least 1")
    files = generate(a.seed, a.count)
    out = os.path.normpath(a.out)
    if a.check:
        bad = []
        for rel, text in sorted(files.items()):
            path = os.path.join(out, rel)
            try:
                with open(path, encoding="utf-8") as f:
                    if f.read() != text:
                        bad.append(rel + " differs")
            except OSError as e:
                bad.append("%s: %s" % (rel, e.strerror))
        on_disk = set()
        if os.path.isdir(out):
            for fam in os.listdir(out):
                d = os.path.join(out, fam)
                if os.path.isdir(d):
                    on_disk |= {os.path.join(fam, f) for f in os.listdir(d) if f.endswith(".yaml")}
        bad += ["%s is not generated by seed %d" % (rel, a.seed) for rel in sorted(on_disk - set(files))]
        for b in bad:
            print("gen_families --check: " + b, file=sys.stderr)
        if not bad:
            print("gen_families --check: %d files identical to the seed-%d generation" % (len(files), a.seed))
        return 1 if bad else 0
    for rel, text in sorted(files.items()):
        path = os.path.join(out, rel)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
    print("gen_families: wrote %d scenarios under %s" % (len(files), out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
