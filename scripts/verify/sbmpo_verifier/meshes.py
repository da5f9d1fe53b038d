"""Triangle meshes: STL (ASCII or binary) and OBJ reading, placement, closedness, inside test.

Placement: a file vertex ``p`` is placed in the target frame at
``position + R(q) (scale * p)`` (scale per axis, usually one number for all three).

Inside test: the mesh is split into connected components (triangles sharing an edge, with
vertices welded when their coordinates are equal). A component is *closed* when every edge
is used by exactly two of its triangles. A point is inside the mesh when it is inside any
closed component, judged by ray-casting parity along three fixed, skewed directions (majority
vote, so that a ray grazing an edge or a vertex cannot flip the answer alone). Open components
(plates, surfaces) have no inside.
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
        self.closed_components = [c for c in _components(self.tris) if _is_closed(self.tris[c])]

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


def _welded(tris):
    """Vertex ids (N, 3): equal coordinates give equal ids."""
    _, inverse = np.unique(tris.reshape(-1, 3), axis=0, return_inverse=True)
    return inverse.reshape(-1, 3)


def _edges(ids):
    """(3N, 2) sorted vertex-id pairs and the triangle of each."""
    e = np.concatenate([ids[:, [0, 1]], ids[:, [1, 2]], ids[:, [2, 0]]])
    tri = np.tile(np.arange(len(ids)), 3)
    return np.sort(e, axis=1), tri


def _components(tris):
    ids = _welded(tris)
    edges, tri = _edges(ids)
    parent = list(range(len(tris)))

    def find(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    order = np.lexsort((edges[:, 1], edges[:, 0]))
    e, t = edges[order], tri[order]
    same = np.all(e[1:] == e[:-1], axis=1)
    for k in np.nonzero(same)[0]:
        ra, rb = find(int(t[k])), find(int(t[k + 1]))
        if ra != rb:
            parent[ra] = rb
    roots = np.array([find(i) for i in range(len(tris))])
    return [np.nonzero(roots == r)[0] for r in np.unique(roots)]


def _is_closed(tris):
    if len(tris) < 4:
        return False
    edges, _ = _edges(_welded(tris))
    _, counts = np.unique(edges, axis=0, return_counts=True)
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
            votes = sum(_crossings(tris, points[cand], d) % 2 for d in _RAY_DIRECTIONS)
            result[cand] = votes >= 2
    return result


def _crossings(tris, points, direction, chunk=200000):
    """Number of triangles each ray points + s direction (s > 0) crosses (Moller-Trumbore)."""
    a, e1, e2 = tris[:, 0], tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0]
    pvec = np.cross(direction, e2)                    # (T, 3)
    det = np.einsum("ij,ij->i", e1, pvec)
    ok = np.abs(det) > 1e-300
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    counts = np.zeros(len(points), dtype=int)
    step = max(1, chunk // max(1, len(tris)))
    for s in range(0, len(points), step):
        p = points[s:s + step]
        tvec = p[:, None, :] - a[None, :, :]           # (P, T, 3)
        u = np.einsum("ptk,tk->pt", tvec, pvec) * inv
        qvec = np.cross(tvec, e1[None, :, :])
        v = np.einsum("k,ptk->pt", direction, qvec) * inv
        t = np.einsum("ptk,tk->pt", qvec, e2) * inv
        hit = ok & (u >= 0.0) & (v >= 0.0) & (u + v <= 1.0) & (t > 0.0)
        counts[s:s + step] = hit.sum(axis=1)
    return counts
