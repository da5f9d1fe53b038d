"""Triangle meshes: STL (ASCII or binary) and OBJ reading, placement, closedness, inside test.

Placement: a file vertex ``p`` is placed in the target frame at
``position + R(q) (scale * p)`` (scale per axis, usually one number for all three).

Inside test: the mesh is split into connected components (triangles sharing an edge, with
vertices welded when their coordinates are equal). A component is *closed* when every edge
is used by exactly two of its triangles. A point is inside the mesh when it is inside any
closed component, judged by ray-casting parity along a fixed, skewed direction; a ray that
passes within 1e-9 (barycentric) of an edge or a vertex, or starts on the surface, is cast again
along a second and then a third direction (majority of the three if all are ambiguous). Open
components (plates, surfaces) have no inside.
"""
import os
import struct

import numpy as np

from .errors import InputError
from . import rotations as rot

_CACHE = {}


class Mesh:
    """Triangles in the target frame: ``tris`` (N, 3, 3) and derived data."""

    def __init__(self, tris):
        self.tris = np.ascontiguousarray(tris, dtype=float)
        self.lo = self.tris.reshape(-1, 3).min(axis=0)
        self.hi = self.tris.reshape(-1, 3).max(axis=0)
        centres = self.tris.mean(axis=1)
        self.tri_centre = centres
        self.tri_radius = np.linalg.norm(self.tris - centres[:, None, :], axis=2).max(axis=1)
        ids = _welded(self.tris)
        self.closed_components = [c for c in _components(ids) if _is_closed(ids[c])]
        self._build_clusters()

    def _build_clusters(self, leaf=64):
        """Spatial clusters of at most ``leaf`` triangles (median splits along the longest
        side of the centroids' box), each with a sphere enclosing its triangles:
        cluster k holds triangles cluster_order[cluster_start[k]:cluster_start[k + 1]]."""
        todo, leaves = [np.arange(len(self.tris))], []
        while todo:
            ids = todo.pop()
            if len(ids) <= leaf:
                leaves.append(ids)
                continue
            c = self.tri_centre[ids]
            axis = int(np.argmax(c.max(axis=0) - c.min(axis=0)))
            order = ids[np.argsort(c[:, axis], kind="stable")]
            todo += [order[:len(order) // 2], order[len(order) // 2:]]
        self.cluster_order = np.concatenate(leaves)
        self.cluster_start = np.cumsum([0] + [len(x) for x in leaves])
        self.cluster_centre = np.array([self.tri_centre[x].mean(axis=0) for x in leaves])
        self.cluster_radius = np.array([
            (np.linalg.norm(self.tri_centre[x] - cc, axis=1) + self.tri_radius[x]).max()
            for x, cc in zip(leaves, self.cluster_centre)]) * (1 + 1e-12) + 1e-12

    @property
    def closed(self):
        return bool(self.closed_components)


def load_placed_mesh(path, scale, q, position, where="<scenario>", key="mesh.file"):
    """Read ``path`` (cached by path and modification time) and place it in T."""
    local = read_mesh_file(path, where, key)
    pts = local * np.asarray(scale, dtype=float)
    m = np.asarray(rot.to_matrix(q))
    return Mesh(pts @ m.T + np.asarray(position, dtype=float))


def read_mesh_file(path, where="<scenario>", key="mesh.file"):
    """(N, 3, 3) triangles of an STL or OBJ file, in the file's own coordinates."""
    try:
        stamp = os.stat(path).st_mtime_ns
    except OSError as e:
        raise InputError("%s: %s: cannot read mesh %s: %s" % (where, key, path,
                                                               e.strerror or e))
    cached = _CACHE.get(path)
    if cached is not None and cached[0] == stamp:
        return cached[1]
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise InputError("%s: %s: cannot read mesh %s: %s" % (where, key, path,
                                                               e.strerror or e))
    ext = os.path.splitext(path)[1].lower()
    try:
        if ext == ".stl":
            tris = _parse_stl(data)
        elif ext == ".obj":
            tris = _parse_obj(data)
        else:
            raise ValueError("unknown mesh format %r (expected .stl or .obj)" % ext)
    except (ValueError, IndexError, struct.error, UnicodeDecodeError) as e:
        raise InputError("%s: %s: mesh %s: %s" % (where, key, path, e))
    if len(tris) == 0:
        raise InputError("%s: %s: mesh %s has no triangles" % (where, key, path))
    if not np.all(np.isfinite(tris)):
        raise InputError("%s: %s: mesh %s has a non-finite coordinate" % (where, key, path))
    _CACHE[path] = (stamp, tris)
    return tris


def _parse_stl(data):
    if len(data) >= 84:
        count = struct.unpack("<I", data[80:84])[0]
        if len(data) == 84 + 50 * count:          # binary, whatever the header says
            rec = np.frombuffer(data, dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)),
                                                      ("a", "<u2")]), count=count, offset=84)
            return rec["v"].astype(float)
    text = data.decode("ascii")
    if not text.lstrip().lower().startswith("solid"):
        raise ValueError("neither a binary STL (size does not match the triangle count) "
                         "nor an ASCII STL")
    verts = []
    for line in text.splitlines():
        parts = line.split()
        if parts and parts[0].lower() == "vertex":
            if len(parts) != 4:
                raise ValueError("malformed vertex line %r" % line.strip())
            verts.append([float(x) for x in parts[1:]])
    if len(verts) % 3:
        raise ValueError("vertex count %d is not a multiple of 3" % len(verts))
    return np.asarray(verts, dtype=float).reshape(-1, 3, 3)


def _parse_obj(data):
    verts, tris = [], []
    for number, line in enumerate(data.decode("utf-8").splitlines(), 1):
        parts = line.split()
        if not parts:
            continue
        if parts[0] == "v":
            if len(parts) < 4:
                raise ValueError("line %d: a vertex needs 3 coordinates" % number)
            verts.append([float(x) for x in parts[1:4]])
        elif parts[0] == "f":
            idx = []
            for token in parts[1:]:
                i = int(token.split("/")[0])
                i = i - 1 if i > 0 else len(verts) + i
                if not 0 <= i < len(verts):
                    raise ValueError("line %d: face index %s out of range" % (number, token))
                idx.append(i)
            if len(idx) < 3:
                raise ValueError("line %d: a face needs 3 vertices" % number)
            for k in range(1, len(idx) - 1):          # fan
                tris.append((idx[0], idx[k], idx[k + 1]))
    v = np.asarray(verts, dtype=float).reshape(-1, 3)
    return v[np.asarray(tris, dtype=int).reshape(-1, 3)]


# --------------------------------------------------------------------------- topology


def _unique_rows(a):
    """np.unique(a, axis=0, return_inverse=True, return_counts=True) for a contiguous 2-D
    array, through a byte view of each row (much faster than axis=0)."""
    a = np.ascontiguousarray(a)
    view = a.view(np.dtype((np.void, a.dtype.itemsize * a.shape[1]))).ravel()
    _, inverse, counts = np.unique(view, return_inverse=True, return_counts=True)
    return inverse, counts


def _welded(tris):
    """Vertex ids (N, 3): equal coordinates give equal ids (-0.0 is taken as 0.0)."""
    pts = tris.reshape(-1, 3) + 0.0
    inverse, _ = _unique_rows(pts)
    return inverse.reshape(-1, 3)


def _edges(ids):
    """(3N, 2) sorted vertex-id pairs and the triangle of each."""
    e = np.concatenate([ids[:, [0, 1]], ids[:, [1, 2]], ids[:, [2, 0]]])
    tri = np.tile(np.arange(len(ids)), 3)
    return np.sort(e, axis=1), tri


def _components(ids):
    """Triangle index arrays of the edge-connected components.

    Vectorised union-find: every round, each root that shares an edge with a smaller root is
    hooked under the smallest such root, then the pointers are compressed to roots; repeat
    until the two triangles of every shared edge have the same root.
    """
    edges, tri = _edges(ids)
    order = np.lexsort((edges[:, 1], edges[:, 0]))
    e, t = edges[order], tri[order]
    same = np.nonzero(np.all(e[1:] == e[:-1], axis=1))[0]
    a, b = t[same], t[same + 1]
    parent = np.arange(len(ids))
    while True:
        ra, rb = parent[a], parent[b]
        differ = ra != rb
        if not np.any(differ):
            break
        hi = np.maximum(ra, rb)[differ]
        lo = np.minimum(ra, rb)[differ]
        o = np.argsort(hi, kind="stable")
        hi, lo = hi[o], lo[o]
        first = np.concatenate([[True], hi[1:] != hi[:-1]])
        roots = hi[first]
        parent[roots] = np.minimum(parent[roots],
                                   np.minimum.reduceat(lo, np.nonzero(first)[0]))
        while True:                                  # compress to roots
            jumped = parent[parent]
            if np.array_equal(jumped, parent):
                break
            parent = jumped
    return [np.nonzero(parent == r)[0] for r in np.unique(parent)]


def _is_closed(ids):
    """Closed: at least 4 triangles and every edge used by exactly two (ids: welded)."""
    if len(ids) < 4:
        return False
    edges, _ = _edges(ids)
    _, counts = _unique_rows(edges)
    return bool(np.all(counts == 2))


# ------------------------------------------------------------------------ inside test

_RAY_DIRECTIONS = np.array([[0.5773502691896258, 0.5773502691896258, 0.5773502691896258],
                            [-0.26726124191242440, 0.53452248382484879, 0.80178372573727319],
                            [0.87287156094396956, -0.21821789023599239, 0.43643578047198478]])


def inside(mesh, points):
    """Boolean array: which points (M, 3) are inside a closed component of the mesh."""
    points = np.asarray(points, dtype=float).reshape(-1, 3)
    result = np.zeros(len(points), dtype=bool)
    if not mesh.closed_components:
        return result
    box = np.all((points >= mesh.lo) & (points <= mesh.hi), axis=1)
    for comp in mesh.closed_components:
        tris = mesh.tris[comp]
        lo, hi = tris.reshape(-1, 3).min(axis=0), tris.reshape(-1, 3).max(axis=0)
        cand = np.nonzero(box & np.all((points >= lo) & (points <= hi), axis=1) & ~result)[0]
        if len(cand):
            result[cand] = _parity_vote(tris, points[cand])
    return result


def _parity_vote(tris, points):
    """Inside by ray parity. A ray that passes within 1e-9 (barycentric) of an edge or a
    vertex, or starts on the surface, is ambiguous: the point is cast again along the next
    direction; a point ambiguous along all three takes the majority of the three parities."""
    votes = np.zeros((len(points), len(_RAY_DIRECTIONS)), dtype=bool)
    final = np.zeros(len(points), dtype=bool)
    todo = np.arange(len(points))
    for k, direction in enumerate(_RAY_DIRECTIONS):
        count, ambiguous = _crossings(tris, points[todo], direction)
        votes[todo, k] = count % 2 == 1
        final[todo[~ambiguous]] = votes[todo[~ambiguous], k]
        todo = todo[ambiguous]
        if not len(todo):
            return final
    final[todo] = votes[todo].sum(axis=1) * 2 > len(_RAY_DIRECTIONS)
    return final


def _crossings(tris, points, direction, chunk=4000000):
    """Triangles crossed by each ray points + s direction (s > 0), and an ambiguity flag.

    A ray can only cross triangles whose bounding sphere it passes through; those pairs are
    selected with one matrix product, then tested with the Moller-Trumbore equations.
    """
    a, e1, e2 = tris[:, 0], tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0]
    centre = tris.mean(axis=1)
    radius = np.linalg.norm(tris - centre[:, None, :], axis=2).max(axis=1) * (1 + 1e-9) + 1e-12
    pvec = np.cross(direction, e2)
    det = np.einsum("ij,ij->i", e1, pvec)
    scale = np.linalg.norm(e1, axis=1) * np.linalg.norm(e2, axis=1)
    counts = np.zeros(len(points), dtype=int)
    ambiguous = np.zeros(len(points), dtype=bool)
    step = max(1, chunk // max(1, len(tris)))
    for s in range(0, len(points), step):
        p = points[s:s + step]
        o = centre.mean(axis=0)
        w0 = centre - o                                  # (T, 3)
        p0 = p - o                                       # (P, 3)
        along = (w0 @ direction)[None, :] - (p0 @ direction)[:, None]
        dist2 = ((w0 * w0).sum(1)[None, :] + (p0 * p0).sum(1)[:, None] - 2.0 * p0 @ w0.T
                 - along * along)
        slack = 1e-9 * ((w0 * w0).sum(1)[None, :] + (p0 * p0).sum(1)[:, None]) + 1e-12
        pi, ti = np.nonzero((along >= -radius[None, :]) & (dist2 <= radius[None, :] ** 2 + slack))
        if not len(pi):
            continue
        tvec = p[pi] - a[ti]
        dt = det[ti]
        flat = np.abs(dt) <= 1e-12 * scale[ti]
        inv = 1.0 / np.where(flat, 1.0, dt)
        u = np.einsum("ij,ij->i", tvec, pvec[ti]) * inv
        qvec = np.cross(tvec, e1[ti])
        v = (qvec @ direction) * inv
        t = np.einsum("ij,ij->i", qvec, e2[ti]) * inv
        eps = 1e-9
        hit = ~flat & (u >= 0.0) & (v >= 0.0) & (u + v <= 1.0) & (t > 0.0)
        near = ~flat & (u >= -eps) & (v >= -eps) & (u + v <= 1.0 + eps) & (t > -eps) & (
            (np.abs(u) <= eps) | (np.abs(v) <= eps) | (np.abs(1.0 - u - v) <= eps)
            | (np.abs(t) <= eps))
        np.add.at(counts, s + pi[hit], 1)
        ambiguous[s + pi[near]] = True
        # a ray lying in the plane of a triangle it passes through is ambiguous too
        inplane = flat & (np.abs(np.einsum("ij,ij->i", tvec, np.cross(e1[ti], e2[ti])))
                          <= 1e-9 * scale[ti] * (np.linalg.norm(tvec, axis=1) + 1.0))
        ambiguous[s + pi[inplane]] = True
    return counts, ambiguous
