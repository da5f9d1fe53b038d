#!/usr/bin/python3
"""Draw an sbmpo-plan trajectory: the 3-D path with obstacles and the start and goal attitude
frames (like Figure 5 of Francis et al., AIAA GNC 2013), and the profiles over time of position,
velocity, Euler attitude, angular rate, thrust and torque (like Figures 6 and 7).

    /usr/bin/python3 scripts/plot_trajectory.py --csv plan.csv [--scene scene.json |
        --scenario scenario.yaml] --out plan.png [--format png] [--title NAME]

The scene JSON is what sbmpo-plan writes for --plot (obstacles in SI, quaternions w, x, y, z
body to target, and `euler_zyx_deg`, the yaw, pitch, roll of every waypoint, which the attitude
profile draws). --scenario reads the YAML directly instead (needs PyYAML); it understands the
same obstacle keys. Only matplotlib (Agg backend) and the standard library are required.
"""

import argparse
import csv
import json
import math
import os
import struct
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

HEADER = "t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,ux,uy,uz,taux,tauy,tauz".split(",")
DEG = 180.0 / math.pi


# ---- small quaternion helpers (w, x, y, z), body -> target ----------------------------------
def quat_matrix(q):
    w, x, y, z = q
    n = math.sqrt(w * w + x * x + y * y + z * z) or 1.0
    w, x, y, z = w / n, x / n, y / n, z / n
    return [
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ]


def rotate(m, v):
    return [sum(m[i][j] * v[j] for j in range(3)) for i in range(3)]


def euler_zyx_deg(q):
    """yaw, pitch, roll in degrees (intrinsic Z-Y-X) of a unit quaternion.

    Used only without a scene from sbmpo-plan (which carries the angles it computed with the
    library's spacecraft::euler_zyx_rad_from_quat). This is the same corrected formula: cos(pitch)
    from the first column of R, and at gimbal lock (cos(pitch) < 1e-7) roll = 0 and
    yaw = 2 atan2(z, w), so the angles still describe the rotation at pitch = +-90 deg.
    """
    w, x, y, z = q
    r00 = 1 - 2 * (y * y + z * z)
    r10 = 2 * (w * z + x * y)
    s = max(-1.0, min(1.0, 2 * (w * y - z * x)))
    cp = math.hypot(r00, r10)
    if cp < 1e-7:
        yaw = 2 * math.atan2(z, w)
        if yaw > math.pi:
            yaw -= 2 * math.pi
        if yaw <= -math.pi:
            yaw += 2 * math.pi
        return yaw * DEG, (90.0 if s > 0 else -90.0), 0.0
    yaw = math.atan2(r10, r00)
    pitch = math.atan2(s, cp)
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    return yaw * DEG, pitch * DEG, roll * DEG


def euler_to_quat_deg(e):
    yaw, pitch, roll = (a / DEG * 0.5 for a in e)
    cy, sy = math.cos(yaw), math.sin(yaw)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cr, sr = math.cos(roll), math.sin(roll)
    return [cy * cp * cr + sy * sp * sr, cy * cp * sr - sy * sp * cr,
            cy * sp * cr + sy * cp * sr, sy * cp * cr - cy * sp * sr]


# ---- inputs ---------------------------------------------------------------------------------
def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows or rows[0] != HEADER:
        sys.exit("plot_trajectory.py: %s: not an sbmpo-plan trajectory CSV" % path)
    cols = {name: [] for name in HEADER}
    for r in rows[1:]:
        for name, v in zip(HEADER, r):
            cols[name].append(float(v))
    return cols


def scene_from_yaml(path):
    import yaml  # optional dependency, only for --scenario

    with open(path) as f:
        doc = yaml.safe_load(f) or {}
    base = os.path.dirname(os.path.abspath(path))

    def attitude(d):
        if "attitude_quaternion" in d:
            return list(d["attitude_quaternion"])
        return euler_to_quat_deg(d.get("attitude_euler_deg", [0, 0, 0]))

    start, goal = doc.get("start", {}), doc.get("goal", {})
    scene = {
        "name": doc.get("name", os.path.splitext(os.path.basename(path))[0]),
        "spacecraft_size_m": (doc.get("spacecraft") or {}).get("size", [1, 1, 1]),
        "start": {"position": start.get("position", [0, 0, 0]), "quaternion": attitude(start)},
        "goal": {"position": goal.get("position", [0, 0, 0]), "quaternion": attitude(goal)},
        "obstacles": [],
    }
    for item in doc.get("obstacles") or []:
        (kind, o), = item.items()
        ob = {"kind": kind, "quaternion": attitude(o)}
        ob["center"] = o.get("center", o.get("position", [0, 0, 0]))
        for k in ("radius", "size", "length", "scale"):
            if k in o:
                ob[k] = o[k]
        if kind == "mesh":
            ob["file"] = os.path.join(base, o["file"])
        scene["obstacles"].append(ob)
    ap = doc.get("approach")
    if ap and ap.get("port"):
        a = {"port": {"position": ap["port"]["position"], "axis": ap["port"]["axis"]}}
        if ap.get("cone"):
            a["cone"] = dict(ap["cone"])
        if ap.get("keep_out_sphere"):
            k = ap["keep_out_sphere"]
            a["keep_out_sphere"] = {"center": k.get("center", [0, 0, 0]), "radius_m": k["radius_m"]}
        scene["approach"] = a
    return scene


def mesh_triangles(path):
    """Triangles of an OBJ or STL (ASCII or binary) file, as lists of three 3-vectors."""
    with open(path, "rb") as f:
        data = f.read()
    tris = []
    if path.lower().endswith(".stl") and not data[:5] == b"solid":
        (n,) = struct.unpack_from("<I", data, 80)
        for t in range(n):
            v = struct.unpack_from("<12f", data, 84 + 50 * t)
            tris.append([list(v[3:6]), list(v[6:9]), list(v[9:12])])
        return tris
    text = data.decode("utf-8", "replace")
    if path.lower().endswith(".stl"):
        cur = []
        for line in text.splitlines():
            p = line.split()
            if p and p[0] == "vertex":
                cur.append([float(a) for a in p[1:4]])
                if len(cur) == 3:
                    tris.append(cur)
                    cur = []
        return tris
    verts = []
    for line in text.splitlines():
        p = line.split()
        if not p:
            continue
        if p[0] == "v":
            verts.append([float(a) for a in p[1:4]])
        elif p[0] == "f":
            idx = [int(a.split("/")[0]) for a in p[1:]]
            idx = [i - 1 if i > 0 else len(verts) + i for i in idx]
            for k in range(1, len(idx) - 1):
                tris.append([verts[idx[0]], verts[idx[k]], verts[idx[k + 1]]])
    return tris


# ---- drawing --------------------------------------------------------------------------------
def draw_sphere(ax, c, r):
    n = 16
    us = [2 * math.pi * i / n for i in range(n + 1)]
    vs = [math.pi * j / (n // 2) for j in range(n // 2 + 1)]
    xs = [[c[0] + r * math.cos(u) * math.sin(v) for u in us] for v in vs]
    ys = [[c[1] + r * math.sin(u) * math.sin(v) for u in us] for v in vs]
    zs = [[c[2] + r * math.cos(v) for u in us] for v in vs]
    ax.plot_surface(_np(xs), _np(ys), _np(zs), color="tab:red", alpha=0.35, linewidth=0)


def draw_approach(ax, ap):
    """The port (a marker and its axis), the corridor cone and the keep-out sphere (wireframe)."""
    p = ap["port"]["position"]
    a = ap["port"]["axis"]
    n = math.sqrt(sum(x * x for x in a)) or 1.0
    a = [x / n for x in a]
    ax.scatter([p[0]], [p[1]], [p[2]], color="tab:green", marker="*", s=80, label="port")
    pts = [p]
    if "cone" in ap:
        L = ap["cone"]["range_m"]
        h = math.radians(ap["cone"]["half_angle_deg"])
        # two unit vectors across the axis
        t = [1.0, 0.0, 0.0] if abs(a[0]) < 0.9 else [0.0, 1.0, 0.0]
        e1 = [a[1] * t[2] - a[2] * t[1], a[2] * t[0] - a[0] * t[2], a[0] * t[1] - a[1] * t[0]]
        m = math.sqrt(sum(x * x for x in e1))
        e1 = [x / m for x in e1]
        e2 = [a[1] * e1[2] - a[2] * e1[1], a[2] * e1[0] - a[0] * e1[2], a[0] * e1[1] - a[1] * e1[0]]
        ring = []
        for i in range(25):
            u = 2 * math.pi * i / 24
            ring.append([p[k] + L * math.cos(h) * a[k] + L * math.sin(h) * (math.cos(u) * e1[k] + math.sin(u) * e2[k])
                         for k in range(3)])
        ax.plot([q[0] for q in ring], [q[1] for q in ring], [q[2] for q in ring], color="tab:green", linewidth=0.8)
        for q in ring[::6]:
            ax.plot([p[0], q[0]], [p[1], q[1]], [p[2], q[2]], color="tab:green", linewidth=0.8)
        ax.plot([], [], color="tab:green", label="approach corridor")
        pts += ring
    if "keep_out_sphere" in ap:
        c, r = ap["keep_out_sphere"]["center"], ap["keep_out_sphere"]["radius_m"]
        us = [2 * math.pi * i / 24 for i in range(25)]
        for k in range(3):  # three great circles
            ring = []
            for u in us:
                v = [0.0, 0.0, 0.0]
                v[k], v[(k + 1) % 3] = r * math.cos(u), r * math.sin(u)
                ring.append([c[j] + v[j] for j in range(3)])
            ax.plot([q[0] for q in ring], [q[1] for q in ring], [q[2] for q in ring], color="tab:orange",
                    linewidth=0.7, linestyle="--", label="keep-out sphere" if k == 0 else None)
        pts += [[c[j] - r for j in range(3)], [c[j] + r for j in range(3)]]
    return pts


def _np(a):
    import numpy  # matplotlib depends on numpy, so it is always there

    return numpy.array(a)


def box_faces(c, size, q):
    m = quat_matrix(q)
    h = [s / 2.0 for s in size]
    corners = []
    for sx in (-1, 1):
        for sy in (-1, 1):
            for sz in (-1, 1):
                p = rotate(m, [sx * h[0], sy * h[1], sz * h[2]])
                corners.append([c[i] + p[i] for i in range(3)])
    idx = [(0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4), (1, 3, 7, 5)]
    return [[corners[i] for i in f] for f in idx]


def cylinder_faces(c, r, length, q):
    """Side quads and the two end caps of a cylinder whose axis is its local z."""
    m = quat_matrix(q)
    n = 24
    ring = [(r * math.cos(2 * math.pi * k / n), r * math.sin(2 * math.pi * k / n)) for k in range(n)]

    def world(v):
        p = rotate(m, v)
        return [c[i] + p[i] for i in range(3)]

    h = length / 2.0
    faces = []
    for k in range(n):
        (x0, y0), (x1, y1) = ring[k], ring[(k + 1) % n]
        faces.append([world([x0, y0, -h]), world([x1, y1, -h]), world([x1, y1, h]),
                      world([x0, y0, h])])
    faces.append([world([x, y, h]) for x, y in ring])
    faces.append([world([x, y, -h]) for x, y in ring])
    return faces


def draw_obstacle(ax, o):
    kind = o["kind"]
    q = o.get("quaternion", [1, 0, 0, 0])
    c = o["center"]
    if kind == "sphere":
        draw_sphere(ax, c, o["radius"])
        return
    if kind == "box":
        faces = box_faces(c, o["size"], q)
    elif kind == "cylinder":
        faces = cylinder_faces(c, o["radius"], o["length"], q)
    else:
        m = quat_matrix(q)
        s = o.get("scale", 1.0)
        try:
            tris = mesh_triangles(o["file"])
        except (OSError, ValueError, struct.error):
            tris = []
        faces = [[[c[i] + rotate(m, [s * a for a in v])[i] for i in range(3)] for v in t]
                 for t in tris]
    ax.add_collection3d(Poly3DCollection(faces, facecolor="tab:red", edgecolor="darkred",
                                         linewidth=0.2, alpha=0.35))


def draw_frame(ax, p, q, length, label):
    m = quat_matrix(q)
    for axis, color in zip(range(3), ("r", "g", "b")):
        e = [0, 0, 0]
        e[axis] = length
        d = rotate(m, e)
        ax.quiver(p[0], p[1], p[2], d[0], d[1], d[2], color=color, linewidth=1.5)
    ax.text(p[0], p[1], p[2], "  " + label, fontsize=8)


def set_equal(ax, pts):
    lo = [min(p[i] for p in pts) for i in range(3)]
    hi = [max(p[i] for p in pts) for i in range(3)]
    mid = [(a + b) / 2 for a, b in zip(lo, hi)]
    half = max(max(b - a for a, b in zip(lo, hi)) / 2, 1.0)
    ax.set_xlim(mid[0] - half, mid[0] + half)
    ax.set_ylim(mid[1] - half, mid[1] + half)
    ax.set_zlim(mid[2] - half, mid[2] + half)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--csv", required=True)
    ap.add_argument("--scene")
    ap.add_argument("--scenario")
    ap.add_argument("--out", required=True)
    ap.add_argument("--format", default=None)
    ap.add_argument("--title", default=None)
    args = ap.parse_args()

    d = read_csv(args.csv)
    scene = {"obstacles": []}
    if args.scene:
        with open(args.scene) as f:
            scene = json.load(f)
    elif args.scenario:
        scene = scene_from_yaml(args.scenario)
    t = d["t"]
    path = list(zip(d["x"], d["y"], d["z"]))
    quats = list(zip(d["qw"], d["qx"], d["qy"], d["qz"]))

    fig = plt.figure(figsize=(15, 9))
    title = args.title or scene.get("name") or os.path.basename(args.csv)
    fig.suptitle(title)
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    ax.plot(d["x"], d["y"], d["z"], color="tab:blue", linewidth=1.5, label="trajectory")
    pts = list(path)
    for o in scene.get("obstacles", []):
        draw_obstacle(ax, o)
        c = o["center"]
        r = o.get("radius", max(o.get("size", [1, 1, 1])) / 2)
        pts += [[c[i] - r for i in range(3)], [c[i] + r for i in range(3)]]
    if scene.get("approach"):
        pts += draw_approach(ax, scene["approach"])
    span = max(max(p[i] for p in pts) - min(p[i] for p in pts) for i in range(3)) if pts else 1
    frame_len = max(0.08 * span, 0.5)
    if path:
        draw_frame(ax, path[0], quats[0], frame_len, "start")
        draw_frame(ax, path[-1], quats[-1], frame_len, "end")
    if "goal" in scene:
        g = scene["goal"]
        draw_frame(ax, g["position"], g["quaternion"], frame_len * 0.7, "goal")
        pts.append(g["position"])
    set_equal(ax, pts)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_title("path in the target frame")

    # The angles sbmpo-plan computed (one conversion, in the library); our own only without them.
    eul = scene.get("euler_zyx_deg")
    if not eul or len(eul) != len(quats):
        eul = [euler_zyx_deg(q) for q in quats]
    profiles = [
        ("position [m]", [d["x"], d["y"], d["z"]], ("x", "y", "z")),
        ("velocity [m/s]", [d["vx"], d["vy"], d["vz"]], ("vx", "vy", "vz")),
        ("attitude [deg]", [[e[0] for e in eul], [e[1] for e in eul], [e[2] for e in eul]],
         ("yaw", "pitch", "roll")),
        ("angular rate [deg/s]", [[w * DEG for w in d[k]] for k in ("wx", "wy", "wz")],
         ("wx", "wy", "wz")),
        ("thrust [N]", [d["ux"], d["uy"], d["uz"]], ("ux", "uy", "uz")),
        ("torque [N m]", [d["taux"], d["tauy"], d["tauz"]], ("taux", "tauy", "tauz")),
    ]
    for k, (label, series, names) in enumerate(profiles):
        a = fig.add_subplot(6, 2, 2 * k + 2)
        step = label.startswith("thrust") or label.startswith("torque")
        for s, n in zip(series, names):
            if step:
                a.step(t, s, where="post", label=n, linewidth=1)
            else:
                a.plot(t, s, label=n, linewidth=1)
        a.set_ylabel(label, fontsize=8)
        a.tick_params(labelsize=7)
        a.legend(fontsize=6, loc="upper right", ncol=3)
        a.grid(True, alpha=0.3)
        if k == len(profiles) - 1:
            a.set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(args.out, format=args.format or None, dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
