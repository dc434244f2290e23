"""Tests for seisframe.solvers._linalg (banded LDL^T kernels and dense LU fallback)."""

import zlib

import numpy as np
import pytest
import scipy.linalg

from seisframe.solvers._linalg import (
    band_add,
    band_ldlt_factor,
    band_ldlt_solve,
    band_matvec,
    band_matvec_add,
    from_band,
    half_bandwidth,
    lu_factor,
    lu_solve,
    to_band,
)

# (n, b): n = 1, b = 0, b = n - 1 and typical frame sizes.
SHAPES = [(1, 0), (2, 1), (5, 0), (7, 6), (10, 3), (23, 4), (46, 8), (60, 59), (80, 12)]


def _random_symmetric_band(rng, n, b):
    """Dense symmetric matrix with entries in [-1, 1] inside the band, exact zeros outside."""
    S = rng.uniform(-1.0, 1.0, (n, n))
    S = np.triu(S) - np.triu(S, b + 1)
    S = S + np.triu(S, 1).T
    return S


def _spd_band(rng, n, b):
    """Well-conditioned SPD banded matrix (eigenvalues in [1, ~2b+3])."""
    S = _random_symmetric_band(rng, n, b)
    lam_min = np.linalg.eigvalsh(S)[0]
    return S + (1.0 - lam_min) * np.eye(n)


def _quasi_definite_band(rng, n, b):
    """Symmetric indefinite but quasi-definite banded matrix.

    Strictly diagonally dominant with a random sign on each diagonal entry: the rows with a positive
    diagonal form a positive definite H, the others a negative definite -G, interleaved.
    """
    S = _random_symmetric_band(rng, n, b)
    signs = np.where(rng.random(n) < 0.5, -1.0, 1.0)
    signs[0] = 1.0
    if n > 1:
        signs[-1] = -1.0  # make sure it is indefinite
    np.fill_diagonal(S, signs * (2.0 * b + 2.0 + rng.random(n)))
    return S


def _band_of(A, b):
    out = np.empty((b + 1, A.shape[0]))
    to_band(A, b, out)
    return out


@pytest.fixture
def rng(request):
    return np.random.default_rng(zlib.crc32(request.node.name.encode()))


# --------------------------------------------------------------------------- storage


@pytest.mark.parametrize("n,b", SHAPES)
def test_half_bandwidth(rng, n, b):
    A = _random_symmetric_band(rng, n, b)
    A[0, b] = A[b, 0] = 1.0  # the outermost diagonal is certainly nonzero
    assert half_bandwidth(A) == b


def test_half_bandwidth_edge_cases():
    assert half_bandwidth(np.zeros((4, 4))) == 0
    assert half_bandwidth(np.zeros((0, 0))) == 0
    assert half_bandwidth(np.diag([1.0, 2.0, 3.0])) == 0
    A = np.eye(5)
    A[4, 1] = 1e-320  # a subnormal is not zero (tolerance 0)
    assert half_bandwidth(A) == 3
    with pytest.raises(ValueError):
        half_bandwidth(np.zeros((2, 3)))


@pytest.mark.parametrize("n,b", SHAPES)
def test_band_round_trip(rng, n, b):
    A = _random_symmetric_band(rng, n, b)
    band = _band_of(A, b)
    for k in range(b + 1):
        np.testing.assert_array_equal(band[k, : n - k], np.diagonal(A, k))
        np.testing.assert_array_equal(band[k, n - k :], 0.0)
    dense = np.full((n, n), np.nan)
    from_band(band, dense)
    np.testing.assert_array_equal(dense, A)


def test_band_layout_matches_scipy_lower_form(rng):
    n, b = 9, 3
    A = _spd_band(rng, n, b)
    band = _band_of(A, b)
    rhs = rng.standard_normal(n)
    x = scipy.linalg.solveh_banded(band, rhs, lower=True)
    np.testing.assert_allclose(A @ x, rhs, rtol=0, atol=1e-12)


def test_to_band_wider_than_matrix(rng):
    A = _random_symmetric_band(rng, 3, 2)
    band = _band_of(A, 5)
    np.testing.assert_array_equal(band[3:], 0.0)
    dense = np.empty((3, 3))
    from_band(band, dense)
    np.testing.assert_array_equal(dense, A)
    x = rng.standard_normal(3)
    y = np.empty(3)
    band_matvec(band, x, y)
    np.testing.assert_allclose(y, A @ x, rtol=1e-14, atol=1e-14)


def test_shape_errors():
    with pytest.raises(ValueError):
        to_band(np.eye(3), 1, np.empty((3, 3)))
    with pytest.raises(ValueError):
        band_matvec(np.ones((2, 4)), np.ones(3), np.empty(4))
    with pytest.raises(ValueError):
        band_ldlt_factor(np.ones((2, 4)), np.empty((3, 4)))
    with pytest.raises(ValueError):
        band_add(np.ones((2, 4)), 1.0, np.ones((3, 4)), 1.0, np.empty((2, 4)))


# --------------------------------------------------------------------------- products


@pytest.mark.parametrize("n,b", SHAPES)
def test_band_matvec(rng, n, b):
    A = _random_symmetric_band(rng, n, b)
    band = _band_of(A, b)
    x = rng.standard_normal(n)
    y = np.full(n, np.nan)
    band_matvec(band, x, y)
    np.testing.assert_allclose(y, A @ x, rtol=1e-13, atol=1e-13)


@pytest.mark.parametrize("n,b", SHAPES)
def test_band_matvec_add(rng, n, b):
    A = _random_symmetric_band(rng, n, b)
    band = _band_of(A, b)
    x = rng.standard_normal(n)
    y0 = rng.standard_normal(n)
    y = y0.copy()
    band_matvec_add(band, x, -2.5, y)
    np.testing.assert_allclose(y, y0 - 2.5 * (A @ x), rtol=1e-13, atol=1e-13)


@pytest.mark.parametrize("n,b", [(1, 0), (10, 3), (46, 8)])
def test_band_add(rng, n, b):
    K = _random_symmetric_band(rng, n, b)
    M = _random_symmetric_band(rng, n, b)
    C = _random_symmetric_band(rng, n, b)
    kb, mb, cb = _band_of(K, b), _band_of(M, b), _band_of(C, b)
    out = np.empty_like(kb)
    band_add(kb, 1.0, mb, 3.0, out)
    band_add(out, 1.0, cb, 0.5, out)  # out aliases band_a
    np.testing.assert_allclose(out, _band_of(K + 3.0 * M + 0.5 * C, b), rtol=1e-15, atol=1e-15)
    band_add(kb, 2.0, mb, -1.0, mb)  # out aliases band_b
    np.testing.assert_allclose(mb, _band_of(2.0 * K - M, b), rtol=1e-15, atol=1e-15)


# --------------------------------------------------------------------------- LDL^T


def _rel_residual(A, x, rhs):
    return np.linalg.norm(A @ x - rhs) / np.linalg.norm(rhs)


@pytest.mark.parametrize("kind", ["spd", "quasi_definite"])
@pytest.mark.parametrize("n,b", SHAPES)
def test_ldlt_factor_solve(rng, kind, n, b):
    A = _spd_band(rng, n, b) if kind == "spd" else _quasi_definite_band(rng, n, b)
    band = _band_of(A, b)
    saved = band.copy()
    factor = np.empty_like(band)
    assert band_ldlt_factor(band, factor)
    np.testing.assert_array_equal(band, saved)  # input untouched

    rhs = rng.standard_normal(n)
    x = np.empty(n)
    band_ldlt_solve(factor, rhs, x)
    assert _rel_residual(A, x, rhs) < 1e-12
    np.testing.assert_allclose(x, np.linalg.solve(A, rhs), rtol=1e-10, atol=1e-12)
    if kind == "spd":
        c = scipy.linalg.cho_factor(A)
        np.testing.assert_allclose(x, scipy.linalg.cho_solve(c, rhs), rtol=1e-10, atol=1e-12)
        np.testing.assert_allclose(
            x, scipy.linalg.solveh_banded(band, rhs, lower=True), rtol=1e-10, atol=1e-12
        )

    # The factor really is L D L^T with the documented layout.
    L = np.eye(n)
    for k in range(1, min(b, n - 1) + 1):
        L += np.diag(factor[k, : n - k], -k)
    np.testing.assert_allclose(L @ np.diag(factor[0]) @ L.T, A, rtol=0, atol=1e-12 * (2 * b + 3))
    if kind == "quasi_definite":
        assert np.sum(factor[0] < 0) == np.sum(np.linalg.eigvalsh(A) < 0)  # Sylvester inertia

    # In-place factor and in-place solve give bit-identical results.
    assert band_ldlt_factor(band, band)
    np.testing.assert_array_equal(band, factor)
    y = rhs.copy()
    band_ldlt_solve(band, y, y)
    np.testing.assert_array_equal(y, x)


def test_ldlt_repeated_solves_reuse_factor(rng):
    n, b = 46, 8
    A = _spd_band(rng, n, b)
    factor = _band_of(A, b)
    assert band_ldlt_factor(factor, factor)
    x = np.empty(n)
    for _ in range(5):
        rhs = rng.standard_normal(n)
        band_ldlt_solve(factor, rhs, x)
        assert _rel_residual(A, x, rhs) < 1e-12


def test_ldlt_structural_zeros_inside_band(rng):
    # A frame-like pattern: sparse inside the band (zero entries are skipped by the factor).
    n, b = 30, 6
    A = _spd_band(rng, n, b)
    mask = rng.random((n, n)) < 0.5
    mask = mask | mask.T
    np.fill_diagonal(mask, False)
    A[mask] = 0.0
    A += (abs(np.linalg.eigvalsh(A)[0]) + 1.0) * np.eye(n)
    factor = np.empty((b + 1, n))
    assert band_ldlt_factor(_band_of(A, b), factor)
    rhs = rng.standard_normal(n)
    x = np.empty(n)
    band_ldlt_solve(factor, rhs, x)
    assert _rel_residual(A, x, rhs) < 1e-12


@pytest.mark.parametrize(
    "A",
    [
        np.zeros((3, 3)),
        np.array([[1.0, 1.0], [1.0, 1.0]]),  # singular: second pivot is exactly 0
        np.array([[4.0, 2.0, 0.0], [2.0, 1.0, 3.0], [0.0, 3.0, 5.0]]),  # zero pivot mid-way
        np.array([[0.0, 1.0], [1.0, 0.0]]),  # nonsingular, but no pivoting: zero first pivot
        np.array([[1e-301, 0.0], [0.0, 1.0]]),  # pivot below 1e-300
        np.array([[1.0, np.nan], [np.nan, 1.0]]),
        np.array([[1.0, 0.0], [0.0, np.inf]]),
    ],
    ids=["zero", "rank1", "midway", "no_pivoting", "tiny", "nan", "inf"],
)
def test_ldlt_factor_reports_failure(A):
    b = half_bandwidth(A)
    factor = np.empty((b + 1, A.shape[0]))
    assert band_ldlt_factor(_band_of(A, b), factor) is False


def test_ldlt_singular_laplacian():
    # Free-free stiffness (a singular SPSD chain): the last pivot is zero up to rounding.
    n = 12
    K = 2.0 * np.eye(n) - np.eye(n, k=1) - np.eye(n, k=-1)
    K[0, 0] = K[-1, -1] = 1.0
    factor = np.empty((2, n))
    assert not band_ldlt_factor(_band_of(K, 1), factor)


# --------------------------------------------------------------------------- dense LU


@pytest.mark.parametrize("n", [1, 2, 5, 12, 30])
def test_lu_against_scipy(rng, n):
    A = rng.standard_normal((n, n)) + 0.1 * n * np.eye(n)
    rhs = rng.standard_normal(n)
    LU = A.copy()
    piv = np.empty(n, dtype=np.intp)
    assert lu_factor(LU, piv)

    lu_ref, piv_ref = scipy.linalg.lu_factor(A)
    np.testing.assert_array_equal(piv, piv_ref)
    np.testing.assert_allclose(LU, lu_ref, rtol=1e-12, atol=1e-12)

    x = np.empty(n)
    lu_solve(LU, piv, rhs, x)
    x_ref = scipy.linalg.lu_solve((lu_ref, piv_ref), rhs)
    np.testing.assert_allclose(x, x_ref, rtol=1e-10, atol=1e-12)
    assert _rel_residual(A, x, rhs) < 1e-12
    # Interchangeable with scipy in both directions, and in place.
    np.testing.assert_allclose(scipy.linalg.lu_solve((LU, piv), rhs), x, rtol=1e-12, atol=1e-14)
    y = rhs.copy()
    lu_solve(lu_ref, piv_ref, y, y)
    np.testing.assert_allclose(y, x, rtol=1e-12, atol=1e-14)


def test_lu_needs_pivoting():
    A = np.array([[0.0, 2.0, 1.0], [1.0, 1.0, 0.0], [3.0, 0.0, 1.0]])
    LU = A.copy()
    piv = np.empty(3, dtype=np.intp)
    assert lu_factor(LU, piv)
    x = np.empty(3)
    rhs = np.array([1.0, 2.0, 3.0])
    lu_solve(LU, piv, rhs, x)
    np.testing.assert_allclose(A @ x, rhs, rtol=0, atol=1e-14)


@pytest.mark.parametrize(
    "A",
    [
        np.zeros((2, 2)),
        np.array([[1.0, 2.0], [2.0, 4.0]]),
        np.array([[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [1.0, 1.0, 1.0]]),  # rank 2
        np.array([[1.0, np.nan], [0.0, 1.0]]),  # nan above the diagonal
        np.array([[1.0, 0.0, 0.0], [np.nan, 1.0, 0.0], [0.0, 0.0, 1.0]]),  # nan below it
        np.array([[1e-301, 0.0], [0.0, 1.0]]),  # pivot below 1e-300
    ],
    ids=["zero", "rank1", "rank2", "nan_upper", "nan_lower", "tiny"],
)
def test_lu_reports_failure(A):
    piv = np.empty(A.shape[0], dtype=np.intp)
    assert lu_factor(A.copy(), piv) is False
