"""Batched kernels (`seisframe.solvers._batch`): a batch of `linear` runs equals the same runs done one
at a time by the one-run kernels (`implicit_run`, `central_difference_run`, themselves checked
against the dense references of `tests/naive.py` in test_dynamics.py), a run lost inside a batch is
marked and its neighbours are intact, and the multi-column band kernels equal the one-column ones.

The batch repeats the one-run arithmetic operation for operation, so the agreement is exact in
practice; the tests allow 1e-12 of each quantity's peak, the issue's criterion, so that a future
reordering (fastmath, another summation) is held to that and no more.
"""
from __future__ import annotations

import numpy as np
import pytest

from seisframe.config._schema import FrameSpec, Section
from seisframe.model import build_model
from seisframe.solvers import (_api, central_difference_run, critical_step, implicit_run, make_outputs, make_system,
                               run_many)
from seisframe.solvers._api import _empty_records
from seisframe.solvers._batch import (band_product_add_many, band_product_many, band_solve_many,
                                      central_difference_batch, explicit_factor, implicit_batch, implicit_factor,
                                      split_band)
from seisframe.solvers._linalg import band_ldlt_factor, band_ldlt_solve, band_matvec, band_matvec_add, to_band

QUANTITIES = ("displacement", "velocity", "acceleration", "reaction")
EVERY = 3
HHT = -0.1
STATUS = {0: "ok", 1: "diverged", 2: "failed", 3: "diverged"}  # 3: a non-finite state


def _portal():
    """The portal of FORMATS.md, 2 elements a member (23 coordinates, half-bandwidth 7), 500 kg at B."""
    frame = FrameSpec(nodes={"A": (0.0, 0.0), "B": (0.0, 3.0), "C": (4.0, 3.0), "D": (4.0, 0.0)},
                      members=[{"from": a, "to": b, "section": "s", "elements": 2}
                               for a, b in (("A", "B"), ("B", "C"), ("C", "D"))],
                      supports={"A": "fixed", "D": "pinned"}, masses={"B": 500.0}, gravity=0.0)
    return build_model(frame, {"s": Section(E=2.05e11, A=5.0e-3, I=5.0e-5, rho=7850.0)})


MODEL = _portal()
SYSTEM = make_system(MODEL, "linear", 0.6, 2e-4)  # Rayleigh damping, so C enters every product
OUTPUTS = make_outputs(MODEL, ["A", "B", "C"], EVERY)  # A: fixed (index −1), B, C free
RNG = np.random.default_rng(6)
U0 = RNG.normal(scale=1e-4, size=MODEL.n_coordinates)  # the same start for every run, not at rest
V0 = RNG.normal(scale=1e-3, size=MODEL.n_coordinates)


def _grounds(runs, steps, dt):
    """Each run its own a_g (m/s²): a few sines of random amplitude, frequency and phase."""
    rng = np.random.default_rng(runs)
    t = dt * np.arange(steps + 1)
    amplitude, frequency, phase = rng.uniform(0.5, 3.0, (3, runs, 3))
    return np.einsum("rk,rkt->rt", amplitude, np.sin(2 * np.pi * frequency[..., None] * 5 * t + phase[..., None]))


def _records(runs, steps):
    """Output arrays, filled with 7.0 (not NaN) so that the NaN of a lost run is the kernel's doing."""
    out = _empty_records(runs, steps // EVERY + 1, OUTPUTS, len(SYSTEM.reaction_load), QUANTITIES)
    for o in out:
        o.fill(7.0)
    return out


def _one_at_a_time(integrator, grounds, dt, v0=V0):
    """Each run alone by its one-run kernel (from U0, v0): (records (4 arrays), status)."""
    out = _records(*grounds.shape)
    codes = []
    for r, ground in enumerate(grounds):
        rows = tuple(o[r] for o in out)
        if integrator == "central-difference":
            codes.append(central_difference_run(SYSTEM, OUTPUTS, ground, dt, U0, v0, *rows))
        else:
            alpha = 0.0 if integrator == "newmark" else HHT
            codes.append(implicit_run(SYSTEM, OUTPUTS, ground, dt, alpha, U0, v0, 1e-8, 25, 4, *rows, np.zeros(2)))
    return out, [STATUS[c] for c in codes]


def _batched(integrator, grounds, dt):
    """The runs stepped together by the batched kernel, one factor: (records, status)."""
    out = _records(*grounds.shape)
    status = np.full(len(grounds), -1, dtype=np.int64)
    factor = np.empty_like(SYSTEM.mass)
    if integrator == "central-difference":
        assert explicit_factor(SYSTEM, dt, factor)
        central_difference_batch(SYSTEM, factor, OUTPUTS, grounds, dt, U0, V0, *out, status)
    else:
        alpha = 0.0 if integrator == "newmark" else HHT
        assert implicit_factor(SYSTEM, dt, alpha, factor)
        implicit_batch(SYSTEM, factor, OUTPUTS, grounds, dt, alpha, U0, V0, *out, status)
    return out, [STATUS[c] for c in status]


def _step(integrator):
    """Newmark and HHT at 0.005 s (ω_max Δt ≫ 1: the stiff axial modes are in play); central difference
    at half its critical step."""
    if integrator == "central-difference":
        return 0.5 * critical_step(MODEL, "linear")
    return 0.005


def _assert_same_run(batch, alone, r, lost_from=None):
    """Every quantity of run r within 1e-12 of its peak, NaN exactly where the run alone has NaN
    (from record ``lost_from`` on, if given)."""
    for name, mine, theirs in zip(QUANTITIES, batch, alone):
        mine, theirs = mine[r], theirs[r]
        assert mine.shape == theirs.shape and mine.size, name
        assert np.array_equal(np.isnan(mine), np.isnan(theirs)), name
        if lost_from is None:
            assert np.isfinite(mine).all(), name
        else:  # NaN from the record of the lost step on (central difference's v and a of the record
            # before already use the lost u₊)
            assert np.isnan(mine[lost_from:]).all(), name
            assert name != "displacement" or np.isfinite(mine[:lost_from]).all()
        finite = np.isfinite(theirs)
        if finite.any():
            peak = np.abs(theirs[finite]).max()
            assert peak > 0, name
            assert np.abs(mine[finite] - theirs[finite]).max() <= 1e-12 * peak, name


INTEGRATORS = ["newmark", "hht", "central-difference"]


@pytest.mark.parametrize("runs", [1, 2, 5, 8], ids=lambda r: f"{r}runs")
@pytest.mark.parametrize("integrator", INTEGRATORS)
def test_a_batch_equals_the_runs_done_one_at_a_time(integrator, runs):
    steps = 61  # not a multiple of EVERY: the last step is not recorded
    dt = _step(integrator)
    grounds = _grounds(runs, steps, dt)
    batch, batch_status = _batched(integrator, grounds, dt)
    alone, alone_status = _one_at_a_time(integrator, grounds, dt)
    assert batch_status == alone_status == ["ok"] * runs
    for r in range(runs):
        _assert_same_run(batch, alone, r)
    # the fixed node A records 0 displacement and velocity, a_g as its absolute x acceleration
    assert not batch[0][:, :, :2].any() and not batch[1][:, :, :2].any()
    np.testing.assert_array_equal(batch[2][:, :, 0], grounds[:, ::EVERY])


@pytest.mark.parametrize("poison", ["scaled", "nan"])
@pytest.mark.parametrize("integrator", INTEGRATORS)
def test_a_run_lost_in_a_batch_is_marked_and_its_neighbours_are_intact(integrator, poison):
    """Runs 1 and 3 of 5 are lost at different steps, run 3 at a recorded step; 0, 2, 4 (run 4 moved
    into a lost run's column) go on as if alone."""
    steps = 60
    dt = _step(integrator)
    grounds = _grounds(5, steps, dt)
    if poison == "scaled":
        grounds[1] *= 1e12  # far beyond the divergence limit from the first steps
        grounds[3, 30:] *= 1e12
    else:
        grounds[1, 1] = np.nan
        grounds[3, 30] = np.nan
    batch, batch_status = _batched(integrator, grounds, dt)
    alone, alone_status = _one_at_a_time(integrator, grounds, dt)
    assert batch_status == alone_status == ["ok", "diverged", "ok", "diverged", "ok"]
    for r in (0, 2, 4):
        _assert_same_run(batch, alone, r)
    for r in (1, 3):
        displacement = alone[0][r]
        lost_from = int(np.argmax(np.isnan(displacement[:, -1])))
        assert 0 < lost_from < displacement.shape[0]
        _assert_same_run(batch, alone, r, lost_from)
    if poison == "nan":  # lost at step 30 (the implicit kernels: NaN from record 30/3 = 10 on) or 31
        # (central difference sees it one step later, in u₊; record 10 is written before: from 11 on)
        k = 11 if integrator == "central-difference" else 10
        assert np.isnan(batch[0][3, k:]).all() and np.isfinite(batch[0][3, :k]).all()


@pytest.mark.parametrize("integrator", INTEGRATORS)
def test_run_many_batches_linear_runs_and_gives_their_one_run_numbers(integrator, monkeypatch):
    calls = []
    for name in ("implicit_batch", "central_difference_batch"):
        kernel = getattr(_api, name)
        monkeypatch.setattr(_api, name, lambda *a, _k=kernel: calls.append(a[3].shape[0]) or _k(*a))
    runs, steps = 13, 40
    dt = _step(integrator)
    grounds = _grounds(runs, steps, dt)
    grounds[4, 20] = np.nan
    out = run_many(MODEL, "linear", integrator, OUTPUTS, grounds, dt, U0, alpha=0.6, beta=2e-4,
                   hht_alpha=HHT, quantities=QUANTITIES, workers=2)
    assert sorted(calls) == [6, 7]  # one batch a thread
    alone, alone_status = _one_at_a_time(integrator, grounds, dt, v0=np.zeros_like(V0))  # run_many: from rest
    assert list(out["status"]) == alone_status
    assert alone_status[4] == "diverged" and alone_status.count("ok") == runs - 1
    batch = tuple(out[q] for q in QUANTITIES)
    for r in range(runs):
        _assert_same_run(batch, alone, r, 7 if r == 4 else None)


def test_ancf_and_small_groups_still_go_one_run_at_a_time(monkeypatch):
    monkeypatch.setattr(_api, "_run_batched", lambda *a, **k: pytest.fail("batched"))
    grounds = _grounds(3, 10, 0.005)
    for formulation in ("linear", "ancf"):  # 3 runs on 1 thread is below SMALL
        out = run_many(MODEL, formulation, "newmark", OUTPUTS, grounds, 0.005, U0, workers=1)
        assert list(out["status"]) == ["ok"] * 3


@pytest.mark.parametrize("workers", [1, 2, 3])
@pytest.mark.parametrize("runs", [1, 2, 5, 13, 127, 128, 129, 1000])
def test_batches_cover_the_runs_evenly_with_no_idle_thread(runs, workers):
    spans = _api.batches(runs, workers)
    assert spans[0][0] == 0 and spans[-1][1] == runs
    assert all(a < b for a, b in spans) and all(b == c for (_, b), (c, _) in zip(spans, spans[1:]))
    sizes = [b - a for a, b in spans]
    assert max(sizes) <= _api.BATCH and max(sizes) - min(sizes) <= 1
    assert len(spans) % workers == 0 if runs >= workers else len(spans) == runs


def _random_band(rng, n, b, spd):
    dense = rng.uniform(-1, 1, (n, n))
    dense = np.triu(dense) - np.triu(dense, b + 1)
    dense = dense + np.triu(dense, 1).T
    if spd:
        dense += (1.0 - np.linalg.eigvalsh(dense)[0]) * np.eye(n)
    band = np.empty((b + 1, n))
    to_band(dense, b, band)
    return band


@pytest.mark.parametrize("n, b", [(1, 0), (5, 0), (2, 1), (7, 6), (9, 9), (23, 7), (30, 4), (31, 5)])
def test_multi_column_band_kernels_equal_the_one_column_ones(n, b):
    rng = np.random.default_rng(n * 100 + b)
    columns, m = 6, 5  # column 5 is beyond m: left alone
    band = _random_band(rng, n, b, spd=True)
    upper, lower = np.empty_like(band), np.empty_like(band)
    split_band(band, upper, lower)
    x = np.zeros((b + n + b, columns))
    x[b:b + n] = rng.normal(size=(n, columns))
    inside = slice(b, b + n)

    out = np.full_like(x, 7.0)
    band_product_many(upper, lower, x, m, out)
    added = np.full_like(x, 7.0)
    added[inside] = rng.normal(size=(n, columns))
    expected_added = added[inside].copy()
    band_product_add_many(upper, lower, x, m, added)
    for c in range(m):
        one = np.empty(n)
        band_matvec(band, x[inside, c], one)
        np.testing.assert_array_equal(out[inside, c], one)
        band_matvec_add(band, x[inside, c], 1.0, expected_added[:, c])
        np.testing.assert_array_equal(added[inside, c], expected_added[:, c])
    assert (out[inside, m:] == 7.0).all() and (out[:b] == 7.0).all() and (out[b + n:] == 7.0).all()

    factor = np.empty_like(band)
    assert band_ldlt_factor(band, factor)
    split_band(factor, upper, lower)
    z = x.copy()
    band_solve_many(upper, lower, z, m)
    for c in range(m):
        one = np.empty(n)
        band_ldlt_solve(factor, x[inside, c], one)
        np.testing.assert_array_equal(z[inside, c], one)
    np.testing.assert_array_equal(z[:, m:], x[:, m:])
    assert not z[:b].any() and not z[b + n:].any()
