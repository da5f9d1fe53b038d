#!/usr/bin/python3
"""Checks of bench/families.py's lower bounds (run: /usr/bin/python3 bench/test_families_bounds.py)."""
import math
import os
import random
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import families as fb  # noqa: E402


def brute_min_time(d, v0, v1, A, n=4000):
    """Two-phase bang-bang (either sign first): scan the first phase's length t1 for the roots
    of x(t1) = d (bisection), take the shortest total time."""
    best = math.inf
    for s in (1.0, -1.0):
        def f(t1):
            va = v0 + s * A * t1
            t2 = (va - v1) / (s * A)
            if t2 < 0:
                return None, None
            return v0 * t1 + 0.5 * s * A * t1 * t1 + va * t2 - 0.5 * s * A * t2 * t2 - d, t1 + t2
        prev = None
        for k in range(n + 1):
            t = 400.0 * k / n
            cur = f(t)[0]
            if prev is not None and cur is not None and (prev[1] <= 0) != (cur <= 0):
                lo, hi = prev[0], t
                for _ in range(80):
                    mid = 0.5 * (lo + hi)
                    fm = f(mid)[0]
                    if fm is None or (fm <= 0) == (prev[1] <= 0):
                        lo = mid
                    else:
                        hi = mid
                best = min(best, f(hi)[1])
            if cur is not None and cur == 0:
                best = min(best, f(t)[1])
            prev = (t, cur) if cur is not None else None
    return best


class Bounds(unittest.TestCase):
    def test_rest_to_rest(self):
        self.assertAlmostEqual(fb.min_time_1d(100.0, 0.0, 0.0, 0.01), 2 * math.sqrt(100.0 / 0.01), places=9)

    def test_min_time_against_search(self):
        rng = random.Random(3)
        for _ in range(30):
            d, v0, v1, A = rng.uniform(0, 50), rng.uniform(-0.5, 0.5), rng.uniform(-0.3, 0.3), 0.0173
            exact, brute = fb.min_time_1d(d, v0, v1, A), brute_min_time(d, v0, v1, A)
            self.assertAlmostEqual(exact, brute, delta=1e-6)

    def test_sphere_detour_plane_case(self):
        # from (-2,0,0) to (2,0,0) around the unit sphere: two tangents sqrt(3) and a pi/3 arc
        self.assertAlmostEqual(fb.sphere_detour([-2, 0, 0], [2, 0, 0], [0, 0, 0], 1.0),
                               2 * math.sqrt(3) + math.pi / 3, places=12)

    def test_sphere_detour_clear_line(self):
        self.assertAlmostEqual(fb.sphere_detour([-2, 3, 0], [2, 3, 0], [0, 0, 0], 1.0), 4.0, places=12)

    def test_sphere_detour_below_any_avoiding_polyline(self):
        rng = random.Random(5)
        for _ in range(200):
            a = [rng.uniform(-10, -3), rng.uniform(-1, 1), rng.uniform(-1, 1)]
            b = [rng.uniform(3, 10), rng.uniform(-1, 1), rng.uniform(-1, 1)]
            r = rng.uniform(0.5, 2.5)
            lb = fb.sphere_detour(a, b, [0, 0, 0], r)
            # a feasible path: a -> (0, h) over the top at the radius' circumscribing square -> b
            u = [rng.uniform(-1, 1) for _ in range(3)]
            u[0] = 0.0
            n = math.sqrt(sum(c * c for c in u)) or 1.0
            p1 = [-r, r * math.sqrt(2) * u[1] / n, r * math.sqrt(2) * u[2] / n]
            p2 = [r, p1[1], p1[2]]
            length = (math.dist(a, p1) + math.dist(p1, p2) + math.dist(p2, b))
            # the polyline is feasible only if its segments miss the ball: check by sampling
            ok = all(math.dist([x + t * (y - x) for x, y in zip(s, e)], [0, 0, 0]) >= r
                     for s, e in ((a, p1), (p1, p2), (p2, b)) for t in [k / 200 for k in range(201)])
            if ok:
                self.assertLessEqual(lb, length + 1e-9)
            self.assertGreaterEqual(lb, math.dist(a, b) - 1e-9)


if __name__ == "__main__":
    unittest.main()
