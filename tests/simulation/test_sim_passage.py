"""Topology and the O(1) writhe increment of the sampler, checked by brute force.

* ``_rot_hit`` / ``_trans_ray_hit`` / ``_sweep_blocked``: a strand passage during a
  move is exactly a jump of 4 pi of a Gauss pair term (2 turns of writhe) somewhere
  along the continuous rotation; we scan the rotation finely and compare.
* ``_junction_arc_hits_axis``: a geodesic arc crosses the point -p exactly where the
  solid angle Omega(p, a, b) of the triangle from the pole p jumps by 4 pi.
* ``_axis_pole_dwr``: Fuller's theorem with the pole on the rotation axis gives the
  exact (Gauss) writhe change of every passage-free move.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from plectoneme.simulation import kernels as K
from plectoneme.simulation.model import ChainModel
from plectoneme.simulation.sampler import simulate


def rot(v, u, a):
    """Rodrigues rotation about the unit u: a vector v (3,) or rows v (K, 3) by the angle
    a, or one vector by each of the angles a (M,), giving (M, 3)."""
    a = np.asarray(a, dtype=float)[..., None]
    v = np.asarray(v, dtype=float)
    return v * np.cos(a) + np.cross(u, v) * np.sin(a) + u * (v @ u)[..., None] * (1 - np.cos(a))


def pole_terms(p, a, bs):
    """Van Oosterom-Strackee solid angles of the triangles (p, a, b) for each row b."""
    num = bs @ np.cross(p, a)
    den = 1.0 + p @ a + bs @ p + bs @ a
    return 2.0 * np.arctan2(num, den)


def unit(rng):
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


def jumps(values) -> bool:
    """A jump of about 4 pi between neighbouring samples of a solid angle."""
    return bool(np.any(np.abs(np.diff(values)) > 2.0 * math.pi))


def test_rotating_segment_hits_fixed_segment_or_ray_as_brute_force_says():
    rng = np.random.default_rng(11)
    counts = {True: 0, False: 0}
    for it in range(240):
        u = unit(rng)
        c = rng.normal(size=3)
        kind = it % 3  # 0: segment/segment, 1: segment/fixed ray, 2: rotating ray/segment
        p0 = c + 2 * rng.normal(size=3)
        dp = unit(rng) if kind == 2 else 2 * rng.normal(size=3)
        dq = unit(rng) if kind == 1 else 2 * rng.normal(size=3)
        ang = rng.uniform(-math.pi, math.pi)
        # make Q pass near the point of P that a rotation by psi* (half of the time
        # inside the swept range) carries there, so that both outcomes are common
        psi = ang * rng.uniform(-0.5, 1.5)
        x = p0 + rng.uniform(0.0, 1.0) * dp
        y = c + rot(x - c, u, psi) + 0.05 * rng.normal(size=3)
        q0 = y - rng.uniform(0.0, 1.0) * dq
        fast = K._rot_hit(p0, dp, kind == 2, q0, dq, kind == 1, c, u[0], u[1], u[2], ang)
        om = []
        grid = np.linspace(0.0, ang, 1200)
        r0 = c + rot(p0 - c, u, grid)
        r1 = c + rot(p0 + dp - c, u, grid)
        ds = rot(dp, u, grid)
        for a0, a1, d in zip(r0, r1, ds):
            if kind == 0:
                om.append(K._omega_seg(a0, a1, q0, q0 + dq))
            elif kind == 1:
                om.append(K._omega_ray(a0, a1, q0, dq[0], dq[1], dq[2]))
            else:
                om.append(K._omega_ray(q0, q0 + dq, a0, d[0], d[1], d[2]))
        assert fast == jumps(om), (it, kind, fast)
        counts[fast] += 1
    assert min(counts.values()) > 40  # both outcomes well represented


def test_translated_vertical_ray_hits_segment_as_brute_force_says():
    rng = np.random.default_rng(12)
    counts = {True: 0, False: 0}
    for it in range(240):
        u = unit(rng)
        c = rng.normal(size=3)
        w = 3 * rng.normal(size=3)
        dq = 3 * rng.normal(size=3)
        ang = rng.uniform(-1.5, 1.5)
        psi = ang * rng.uniform(-0.5, 1.5)
        y = c + rot(w, u, psi) + (0.0, 0.0, rng.uniform(-1.0, 3.0)) \
            + 0.05 * rng.normal(size=3)
        q0 = y - rng.uniform(0.0, 1.0) * dq
        fast = K._trans_ray_hit(c, u[0], u[1], u[2], w, ang, q0, dq)
        om = [K._omega_ray(q0, q0 + dq, base, 0.0, 0.0, 1.0)
              for base in c + rot(w, u, np.linspace(0.0, ang, 1200))]
        assert fast == jumps(om), it
        counts[fast] += 1
    assert min(counts.values()) > 40


def test_junction_arc_crosses_the_axis_points_as_brute_force_says():
    rng = np.random.default_rng(13)
    n_hits = 0
    for it in range(300):
        u, a, b = unit(rng), unit(rng), unit(rng)
        ang = rng.uniform(-math.pi, math.pi)
        fast = K._junction_arc_hits_axis(a, b, u[0], u[1], u[2], ang)
        slow = []
        for q in (u, -u):
            p = -q  # the triangle from p jumps when the arc crosses -p = q
            slow.append(jumps(pole_terms(p, a, rot(b, u, np.linspace(0.0, ang, 1500)))))
        assert tuple(fast) == tuple(slow), it
        n_hits += sum(slow)
    assert 30 < n_hits < 270


@pytest.fixture(scope="module")
def writhed_chain():
    """A strongly writhed 150 nm chain (F = 2 pN, 10 turns) from a short exact run."""
    r = simulate(ChainModel(force=2.0, turns=10.0, length=150.0, writhe="gauss"), 20000,
                 equilibrate=0, seed=5, progress=False)
    pos = r.final_positions.copy()
    assert abs(K._writhe_gauss(pos)) > 2.0
    return pos


def _moved(pos, s, e, u, ang, pivot, b=3.0):
    n = pos.shape[0] - 1
    tang = np.diff(pos, axis=0) / b
    new = pos.copy()
    new[s + 1:e + 2] = new[s] + b * np.cumsum(rot(tang[s:e + 1], u, ang), axis=0)
    if pivot:
        new[n] = new[n - 1] + (0.0, 0.0, b)
    else:
        new[e + 1] = pos[e + 1]
    return new


def test_sweep_test_and_axis_pole_increment_on_a_writhed_chain(writhed_chain):
    pos = writhed_chain
    n = pos.shape[0] - 1
    b = 3.0
    tang = np.diff(pos, axis=0) / b
    rng = np.random.default_rng(14)
    blocked_n = 0
    exact_n = 0
    for it in range(60):
        pivot = it % 2 == 1
        if pivot:
            s, e = int(rng.integers(1, n - 1)), n - 2
            u = unit(rng)
            ang = rng.uniform(-0.3, 0.3)
        else:
            m = int(rng.integers(2, 40))
            s = int(rng.integers(1, n - 1 - m))
            e = s + m - 1
            u = pos[s + m] - pos[s]
            u /= np.linalg.norm(u)
            ang = rng.uniform(-math.pi, math.pi)
        blocked = K._sweep_blocked(pos, s, e, pivot, u[0], u[1], u[2], ang)
        path = [K._writhe_gauss(_moved(pos, s, e, u, a, pivot))
                for a in np.linspace(0.0, ang, 400)]
        # a passage = a jump of 2 turns of the exact writhe along the rotation
        assert blocked == bool(np.any(np.abs(np.diff(path)) > 1.0)), (it, pivot)
        blocked_n += blocked
        new_t = rot(tang[s:e + 1], u, ang)
        dwr = K._axis_pole_dwr(tang, new_t, s, e, u[0], u[1], u[2], ang)
        if not blocked and not math.isnan(dwr):
            assert dwr == pytest.approx(path[-1] - path[0], abs=1e-9)
            exact_n += 1
    assert blocked_n > 10 and exact_n > 10
