"""Minimum clearance between the chaser's box and each obstacle over the dense poses.

The chaser is the box of ``spacecraft.size`` centred at r with attitude q (sampling.py gives the
poses). For each obstacle the minimum over poses of the clearance (geometry.py) is found
exactly, with branch and bound so that exact (GJK) evaluations are only spent where they can
matter: candidates are visited in the order of a cheap lower bound and the search stops when
the next lower bound is not below the best exact value found.

* sphere: exact and vectorised, no bound needed.
* box, cylinder: the bound is the plane bound of geometry.py from the centre's distance.
* mesh (every triangle is a piece): poses are grouped 32 at a time and triangles into spatial
  clusters of at most 64 (meshes.Mesh). A (group, cluster) pair is kept only if the distance
  between their bounding spheres, less the chaser's half diagonal, is not above an upper bound
  of the minimum (a pose centre's distance to a point of a triangle); kept pairs are expanded
  to (group, triangle), then (pose, triangle) pairs with the same test on tighter spheres, then
  filtered with the exact centre-to-triangle distance and its plane bound. Branch and bound
  then runs in tiers: in the plane bound's order, blocks of pairs get the vectorised
  separating-axis bound (geometry.box_triangle_separation_np), and only pairs whose bound is
  below the best value found get the exact box-triangle clearance. A pose whose centre is inside a
  closed component of the mesh (meshes.inside) gets clearance -d, d the centre's distance to
  the mesh's surface (the box is at least that deep in the solid).
"""
import math

import numpy as np

from . import geometry as geo
from . import meshes
from . import rotations as rot

GROUP = 32
EARLY_EXACT = 8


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
    """min over k of exact(k), given lower[k] <= exact(k); returns (value, k, evaluations).

    A NaN (from absurd input magnitudes) is never hidden: a NaN bound is explored first and a
    NaN exact value is returned as the minimum, which fails the check.
    """
    lower = np.where(np.isnan(lower), -np.inf, lower)
    order = np.argsort(lower, kind="stable")
    best, best_k, count = math.inf, None, 0
    for k in order:
        if lower[k] >= best:
            break
        value = exact(int(k))
        count += 1
        if math.isnan(value):
            return value, int(k), count
        if value < best:
            best, best_k = value, int(k)
    return best, (int(order[0]) if best_k is None else best_k), count


def _chaser(poses, spacecraft, p):
    return geo.Box(poses.r[p], poses.R[p], spacecraft.half)


# ------------------------------------------------------------------------- box, cylinder


def _matrix(q):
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


def pairwise_distance_bounds(a, b):
    """(lower, upper) bounds of the distances between the rows of a (A, 3) and b (B, 3).

    Computed as |a|^2 + |b|^2 - 2 a.b (one matrix product, in coordinates centred on b) with
    the rounding error of that expression bounded, so the bounds are safe for pruning.
    """
    o = b.mean(axis=0)
    a0, b0 = a - o, b - o
    na, nb = (a0 * a0).sum(axis=1)[:, None], (b0 * b0).sum(axis=1)[None, :]
    d2 = na + nb - 2.0 * (a0 @ b0.T)
    err = 1e-12 * (na + nb) + 1e-300
    return np.sqrt(np.maximum(d2 - err, 0.0)), np.sqrt(np.maximum(d2 + err, 0.0))


def _point_mesh_distance(points, mesh, chunk=2000000):
    """Distance from each point to the mesh surface, and the nearest triangle (pruned)."""
    tris, tc, tr = mesh.tris, mesh.tri_centre, mesh.tri_radius
    out_d = np.full(len(points), np.inf)
    out_t = np.zeros(len(points), dtype=int)
    step = max(1, chunk // len(tris))
    for s in range(0, len(points), step):
        p = points[s:s + step]
        lo, hi = pairwise_distance_bounds(p, tc)
        best_upper = hi.min(axis=1)                   # a point of some triangle
        pi, ti = np.nonzero(lo - tr[None, :] <= best_upper[:, None])
        d, _ = geo.point_triangle_np(p[pi], tris[ti, 0], tris[ti, 1], tris[ti, 2])
        order = np.lexsort((d, pi))                   # per point, nearest first
        first = order[np.concatenate([[True], pi[order][1:] != pi[order][:-1]])]
        out_d[s + pi[first]] = d[first]
        out_t[s + pi[first]] = ti[first]
    return out_d, out_t


def _expand(groups, sizes, starts):
    """For each group index in ``groups``: every member index, and which entry it came from."""
    counts = sizes[groups]
    entry = np.repeat(np.arange(len(groups)), counts)
    offsets = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
    return starts[groups][entry] + offsets, entry


def _early_upper(poses, spacecraft, idx, tris, starts, sizes, g, t, score):
    """A tight upper bound of the minimum, cheaply: the exact clearance of the few most
    promising (group, triangle) pairs, each at the group's pose nearest to the triangle."""
    upper = math.inf
    take = np.argsort(score)[:EARLY_EXACT] if len(score) > EARLY_EXACT else np.arange(len(score))
    for k in take:
        members = idx[starts[g[k]]:starts[g[k]] + sizes[g[k]]]
        tri = tris[t[k]]
        p = members[int(np.argmin(np.linalg.norm(poses.r[members] - tri.mean(axis=0), axis=1)))]
        upper = min(upper, geo.box_triangle_clearance(_chaser(poses, spacecraft, int(p)),
                                                      geo.Triangle(*tri)))
    return upper


def _mesh_outside(poses, spacecraft, idx, mesh, hd, chunk=4000000, tier=4096):
    """Minimum box-triangle clearance over poses[idx] and all triangles (see module doc)."""
    centers = poses.r[idx]
    tris, tc, tr = mesh.tris, mesh.tri_centre, mesh.tri_radius
    # A. groups of consecutive poses against the triangle clusters' spheres
    starts = np.arange(0, len(idx), GROUP)
    sizes = np.diff(np.append(starts, len(idx)))
    gid = np.repeat(np.arange(len(starts)), sizes)
    gc = np.add.reduceat(centers, starts, axis=0) / sizes[:, None]
    gr = np.zeros(len(starts))
    np.maximum.at(gr, gid, np.linalg.norm(centers - gc[gid], axis=1))
    gr = gr * (1 + 1e-12) + 1e-9
    cc, cr = mesh.cluster_centre, mesh.cluster_radius
    kept, upper = [], math.inf
    step = max(1, chunk // len(cc))
    for s in range(0, len(starts), step):
        lo, hi = pairwise_distance_bounds(gc[s:s + step], cc)
        # every pose is within gr of its group's centre, every triangle centroid within cr of
        # its cluster's centre: a centre-to-centroid distance bounds the clearance above
        upper = min(upper, float((hi + gr[s:s + step, None] + cr[None, :]).min()))
        lower = lo - gr[s:s + step, None] - cr[None, :] - hd
        g, c = np.nonzero(lower <= upper)
        kept.append((g + s, c, lower[g, c]))
    g = np.concatenate([k[0] for k in kept])
    c = np.concatenate([k[1] for k in kept])
    keep = np.concatenate([k[2] for k in kept]) <= upper
    g, c = g[keep], c[keep]
    # B. (group, triangle)
    csize = np.diff(mesh.cluster_start)
    member, entry = _expand(c, csize, mesh.cluster_start[:-1])
    t, g = mesh.cluster_order[member], g[entry]
    dist = np.linalg.norm(gc[g] - tc[t], axis=1)
    upper = min(upper, float((dist + gr[g]).min()))
    upper = min(upper, _early_upper(poses, spacecraft, idx, tris, starts, sizes, g, t,
                                    dist - tr[t]))
    keep = dist - gr[g] - tr[t] - hd <= upper
    g, t = g[keep], t[keep]
    # C. (pose, triangle)
    pair_p, entry = _expand(g, sizes, starts)                   # index into idx
    pair_t = t[entry]
    dc = np.linalg.norm(centers[pair_p] - tc[pair_t], axis=1)
    upper = min(upper, float(dc.min()))
    keep = dc - tr[pair_t] - hd <= upper
    pair_p, pair_t = pair_p[keep], pair_t[keep]
    # D. exact centre-to-triangle distance and its plane bound
    d, closest = geo.point_triangle_np(centers[pair_p], tris[pair_t, 0], tris[pair_t, 1],
                                       tris[pair_t, 2])
    upper = min(upper, float(d.min()))
    pose_sel = idx[pair_p]
    lower = geo.plane_lower_bound(centers[pair_p], poses.R[pose_sel], spacecraft.half, hd,
                                  d, closest)
    keep = lower <= upper
    pair_p, pair_t, lower = pair_p[keep], pair_t[keep], lower[keep]
    order = np.argsort(lower, kind="stable")
    pair_p, pair_t, lower = pair_p[order], pair_t[order], lower[order]

    def exact(k):
        tri = tris[pair_t[k]]
        return geo.box_triangle_clearance(_chaser(poses, spacecraft, int(idx[pair_p[k]])),
                                          geo.Triangle(tri[0], tri[1], tri[2]))

    # E. branch and bound in tiers: plane bound, then (per block, lazily) the vectorised
    # separating-axis bound, then the exact clearance
    lower = np.where(np.isnan(lower), -np.inf, lower)
    best, best_k, count = math.inf, 0, 0
    for s in range(0, len(lower), tier):
        if lower[s] >= best:
            break
        block = np.arange(s, min(s + tier, len(lower)))
        block = block[lower[block] < best]
        sat = geo.box_triangle_separation_np(centers[pair_p[block]],
                                             poses.R[idx[pair_p[block]]], spacecraft.half,
                                             tris[pair_t[block]])
        bound = np.maximum(lower[block], sat - geo.GJK_TOL)
        for j in np.argsort(bound, kind="stable"):
            if bound[j] >= best:
                break
            value = exact(int(block[j]))
            count += 1
            if value < best or math.isnan(value):
                best, best_k = value, int(block[j])
                if math.isnan(value):
                    break
        if math.isnan(best):
            break
    return best, int(idx[pair_p[best_k]]), int(pair_t[best_k]), {
        "exact_evaluations": count, "candidate_pairs": int(len(lower))}
