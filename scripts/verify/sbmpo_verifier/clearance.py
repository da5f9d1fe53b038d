"""Minimum clearance between the chaser's box and each obstacle over the dense poses.

The chaser is the box of ``spacecraft.size`` centred at r with attitude q (sampling.py gives the
poses). For each obstacle the minimum over poses of the clearance (geometry.py) is found
exactly, with branch and bound so that exact (GJK) evaluations are only spent where they can
matter: candidates are visited in the order of a cheap lower bound and the search stops when
the next lower bound is not below the best exact value found.

* sphere: exact and vectorised, no bound needed.
* box, cylinder: the bound is the plane bound of geometry.py from the centre's distance.
* mesh (every triangle is a piece): poses are grouped 32 at a time; a (group, triangle) pair
  is kept only if the distance between the group's bounding sphere and the triangle's bounding
  sphere, less the chaser's half diagonal, is below an upper bound of the minimum (a pose
  centre's distance to a point of the triangle). Kept pairs are expanded to (pose, triangle)
  pairs, filtered again with the exact centre-to-triangle distance and its plane bound, then
  branch and bound with the exact box-triangle clearance. A pose whose centre is inside a
  closed component of the mesh (meshes.inside) gets clearance -d, d the centre's distance to
  the mesh's surface (the box is at least that deep in the solid).
"""
import math

import numpy as np

from . import geometry as geo
from . import meshes

GROUP = 32


def min_clearance(poses, spacecraft, obstacle, index=None):
    """(clearance, pose index, detail) of the minimum over poses[index] (all if None).

    Returns (inf, None, None) for an empty selection.
    """
    idx = np.arange(len(poses)) if index is None else np.asarray(index)
    if len(idx) == 0:
        return math.inf, None, None
    kind = obstacle.kind
    if kind == "sphere":
        values = geo.box_sphere_clearance_np(poses.r[idx], poses.R[idx], spacecraft.half,
                                             obstacle.center, obstacle.radius)
        k = int(np.argmin(values))
        return float(values[k]), int(idx[k]), None
    if kind == "box":
        return _single_piece(poses, spacecraft, idx, obstacle, _box_bound, _box_exact)
    if kind == "cylinder":
        return _single_piece(poses, spacecraft, idx, obstacle, _cylinder_bound,
                             _cylinder_exact)
    if kind == "mesh":
        return _mesh(poses, spacecraft, idx, obstacle.mesh)
    raise ValueError("unknown obstacle kind %r" % kind)


def branch_and_bound(lower, exact):
    """min over k of exact(k), given lower[k] <= exact(k); returns (value, k, evaluations)."""
    order = np.argsort(lower, kind="stable")
    best, best_k, count = math.inf, None, 0
    for k in order:
        if lower[k] >= best:
            break
        value = exact(int(k))
        count += 1
        if value < best:
            best, best_k = value, int(k)
    return best, best_k, count


def _chaser(poses, spacecraft, p):
    return geo.Box(poses.r[p], poses.R[p], spacecraft.half)


# ------------------------------------------------------------------------- box, cylinder


def _matrix(q):
    from . import rotations as rot
    return np.asarray(rot.to_matrix(q))


def _box_bound(poses, spacecraft, idx, ob):
    d, closest = geo.point_box_np(poses.r[idx], np.asarray(ob.center), _matrix(ob.q),
                                  np.asarray(ob.half))
    return geo.plane_lower_bound(poses.r[idx], poses.R[idx], spacecraft.half,
                                 spacecraft.half_diagonal, d, closest)


def _box_exact(poses, spacecraft, p, ob):
    return geo.box_box_clearance(_chaser(poses, spacecraft, p),
                                 geo.Box(ob.center, _matrix(ob.q), ob.half))


def _cylinder_bound(poses, spacecraft, idx, ob):
    axis = _matrix(ob.q)[:, 2]
    d, closest = geo.point_cylinder_np(poses.r[idx], np.asarray(ob.center), axis, ob.radius,
                                       ob.half_length)
    return geo.plane_lower_bound(poses.r[idx], poses.R[idx], spacecraft.half,
                                 spacecraft.half_diagonal, d, closest)


def _cylinder_exact(poses, spacecraft, p, ob):
    axis = _matrix(ob.q)[:, 2]
    return geo.box_cylinder_clearance(_chaser(poses, spacecraft, p),
                                      geo.Cylinder(ob.center, axis, ob.radius, ob.half_length))


def _single_piece(poses, spacecraft, idx, ob, bound, exact):
    lower = bound(poses, spacecraft, idx, ob)
    value, k, count = branch_and_bound(lower,
                                       lambda k: exact(poses, spacecraft, int(idx[k]), ob))
    return value, int(idx[k]), {"exact_evaluations": count}


# ---------------------------------------------------------------------------------- mesh


def _mesh(poses, spacecraft, idx, mesh):
    centers = poses.r[idx]
    hd = spacecraft.half_diagonal
    inside = meshes.inside(mesh, centers) if mesh.closed else np.zeros(len(idx), dtype=bool)
    best, best_p, best_tri, detail = math.inf, None, None, {}
    if np.any(inside):
        ins = np.nonzero(inside)[0]
        depth, tri = _point_mesh_distance(centers[ins], mesh)
        k = int(np.argmax(depth))
        best, best_p, best_tri = -float(depth[k]), int(idx[ins[k]]), int(tri[k])
        detail["poses_inside"] = int(len(ins))
    out = np.nonzero(~inside)[0]
    if len(out):
        value, p, tri, stats = _mesh_outside(poses, spacecraft, idx[out], mesh, hd)
        detail.update(stats)
        if value < best:
            best, best_p, best_tri = value, p, tri
    detail["triangle"] = best_tri
    return best, best_p, detail


def _point_mesh_distance(points, mesh, chunk=200000):
    """Distance from each point to the mesh surface, and the nearest triangle."""
    tris = mesh.tris
    out_d = np.empty(len(points))
    out_t = np.empty(len(points), dtype=int)
    step = max(1, chunk // len(tris))
    for s in range(0, len(points), step):
        p = points[s:s + step]
        P, T = len(p), len(tris)
        pp = np.repeat(p, T, axis=0)
        tt = np.tile(np.arange(T), P)
        d, _ = geo.point_triangle_np(pp, tris[tt, 0], tris[tt, 1], tris[tt, 2])
        d = d.reshape(P, T)
        out_t[s:s + step] = d.argmin(axis=1)
        out_d[s:s + step] = d.min(axis=1)
    return out_d, out_t


def _mesh_outside(poses, spacecraft, idx, mesh, hd, chunk=4000000):
    centers = poses.r[idx]
    tc, tr = mesh.tri_centre, mesh.tri_radius
    # 1. groups of consecutive poses against every triangle's bounding sphere
    starts = np.arange(0, len(idx), GROUP)
    gid = np.repeat(np.arange(len(starts)), np.diff(np.append(starts, len(idx))))
    gc = np.add.reduceat(centers, starts, axis=0) / np.bincount(gid)[:, None]
    gr = np.zeros(len(starts))
    np.maximum.at(gr, gid, np.linalg.norm(centers - gc[gid], axis=1))
    upper = math.inf
    kept_g, kept_t = [], []
    step = max(1, chunk // len(tc))

    def group_distances(s):
        return np.linalg.norm(gc[s:s + step, None, :] - tc[None, :, :], axis=2)

    for s in range(0, len(starts), step):          # pass 1: an upper bound of the minimum
        upper = min(upper, float((group_distances(s) + gr[s:s + step, None]).min()))
    for s in range(0, len(starts), step):          # pass 2: pairs that may beat it
        lower = group_distances(s) - gr[s:s + step, None] - tr[None, :] - hd
        g, t = np.nonzero(lower <= upper)
        kept_g.append(g + s)
        kept_t.append(t)
    g, t = np.concatenate(kept_g), np.concatenate(kept_t)
    # 2. expand to (pose, triangle) pairs
    sizes = np.bincount(gid)
    counts = sizes[g]
    pair_t = np.repeat(t, counts)
    first = starts[g]
    offsets = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
    pair_p = np.repeat(first, counts) + offsets            # index into idx
    dc = np.linalg.norm(centers[pair_p] - tc[pair_t], axis=1)
    upper = min(upper, float(dc.min()))
    keep = dc - tr[pair_t] - hd <= upper
    pair_p, pair_t = pair_p[keep], pair_t[keep]
    # 3. exact centre-to-triangle distance and the plane bound
    tris = mesh.tris
    d, closest = geo.point_triangle_np(centers[pair_p], tris[pair_t, 0], tris[pair_t, 1],
                                       tris[pair_t, 2])
    upper = min(upper, float(d.min()))
    pose_sel = idx[pair_p]
    lower = geo.plane_lower_bound(centers[pair_p], poses.R[pose_sel], spacecraft.half, hd,
                                  d, closest)
    keep = lower <= upper
    pair_p, pair_t, lower = pair_p[keep], pair_t[keep], lower[keep]
    if len(pair_p) == 0:            # cannot happen (the argmin of d survives); be safe
        return math.inf, None, None, {}

    def exact(k):
        p = int(idx[pair_p[k]])
        tri = tris[pair_t[k]]
        return geo.box_triangle_clearance(_chaser(poses, spacecraft, p),
                                          geo.Triangle(tri[0], tri[1], tri[2]))

    value, k, count = branch_and_bound(lower, exact)
    return value, int(idx[pair_p[k]]), int(pair_t[k]), {"exact_evaluations": count,
                                                        "candidate_pairs": int(len(pair_p))}
