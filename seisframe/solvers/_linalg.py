"""Numba kernels for symmetric banded matrices and small dense LU systems.

The time steppers factor an ``n x n`` symmetric matrix (``n`` ~ 20..2000) of half-bandwidth ``b``
(``b`` ~ 4..100) once per run, or once per Newton iteration, and back-substitute every time step.
Every kernel here is compiled for one case only (float64 arrays, 1-D right-hand sides) and writes
into preallocated ``out`` arguments; the per-step kernels (`band_matvec`, `band_matvec_add`,
`band_ldlt_solve`, `lu_solve`, `band_add`) allocate nothing.  All of them also run as plain Python
under ``NUMBA_DISABLE_JIT=1``.

Band storage
------------
A symmetric matrix ``A`` with half-bandwidth ``b`` (``A[i, j] == 0`` whenever ``|i - j| > b``) is
held by its upper band in a C-ordered array ``band`` of shape ``(b + 1, n)``::

    band[k, i] = A[i, i + k]        k = 0..b,  i = 0..n-1-k

so row ``k = 0`` is the diagonal and row ``k`` is the ``k``-th super-diagonal, stored contiguously
and left-aligned.  The tail ``band[k, n-k:]`` of each row is unused: `to_band` writes 0 there and
the kernels never read it.  For ``n = 4, b = 2``::

    band = [[A00, A11, A22, A33],
            [A01, A12, A23,  0 ],
            [A02, A13,  0 ,  0 ]]

By symmetry ``band[k, j] = A[j + k, j]``, so this is the same array as LAPACK's lower symmetric
band storage (``UPLO = 'L'`` of ``dpbtrf``) read in C order, i.e. the ``lower=True`` form of
`scipy.linalg.solveh_banded` and `scipy.linalg.cholesky_banded`.  ``b = 0`` is a diagonal matrix;
``b >= n`` is allowed (rows ``k >= n`` are all unused).

The factor written by `band_ldlt_factor` uses the same layout: ``A = L D L^T`` with ``L`` unit lower
triangular of half-bandwidth ``b`` stored as its transpose, ``factor[k, i] = L[i + k, i]``
(``k >= 1``), and ``factor[0, i] = D[i, i]``.

Dense LU
--------
`lu_factor` / `lu_solve` are a fallback for small non-symmetric systems: row-major ``A`` is
overwritten by ``L`` (unit lower, below the diagonal) and ``U`` (on and above it), and ``piv``
follows LAPACK ``dgetrf``, 0-based: row ``i`` was interchanged with row ``piv[i]``, in order
``i = 0..n-1``.  This is the convention of `scipy.linalg.lu_factor`, so ``(A, piv)`` can be passed
to `scipy.linalg.lu_solve` as is.
"""

import math

import numpy as np
from .._jit import jit

__all__ = [
    "assign",
    "band_add",
    "band_ldlt_factor",
    "band_ldlt_solve",
    "band_matvec",
    "band_matvec_add",
    "from_band",
    "half_bandwidth",
    "lu_factor",
    "lu_solve",
    "to_band",
]

@jit
def assign(target, source):
    """``target[...] = source`` for two arrays of one shape, element by element.

    Numba's slice assignment (``target[:] = source``) checks the shapes for broadcasting and compiles
    the formatting of its error message with every kernel that uses it: some seconds of compilation
    each, for nothing a kernel here needs.
    """
    flat, values = target.reshape(-1), source.reshape(-1)
    for i in range(flat.shape[0]):
        flat[i] = values[i]


# Smallest magnitude accepted for a pivot of `band_ldlt_factor` and `lu_factor`.
_PIVOT_MIN = 1e-300


def half_bandwidth(A):
    """Half-bandwidth of a dense square matrix.

    Parameters
    ----------
    A : (n, n) array_like
        Dense matrix, normally symmetric.  Only exact zeros count as zero (tolerance 0); NaN counts
        as nonzero.

    Returns
    -------
    int
        ``max |i - j|`` over the nonzero entries ``A[i, j]`` (both triangles are looked at, so the
        result is safe for a matrix whose pattern is not symmetric); 0 for a zero, diagonal or empty
        matrix.

    Raises
    ------
    ValueError
        If `A` is not a square 2-D array.
    """
    A = np.asarray(A)
    if A.ndim != 2 or A.shape[0] != A.shape[1]:
        raise ValueError(f"half_bandwidth needs a square 2-D matrix, got shape {A.shape}")
    rows, cols = np.nonzero(A)
    if rows.size == 0:
        return 0
    return int(np.max(np.abs(rows - cols)))


@jit
def to_band(A, b, out):
    """Copy the band of a dense symmetric matrix into band storage.

    Parameters
    ----------
    A : (n, n) ndarray of float64
        Dense symmetric matrix.  Only its upper triangle within the band is read; entries with
        ``|i - j| > b`` are ignored (not checked to be zero).
    b : int
        Half-bandwidth, ``b >= 0``.
    out : (b + 1, n) ndarray of float64
        Receives ``out[k, i] = A[i, i + k]``; the unused tail of each row is set to 0.

    Raises
    ------
    ValueError
        If `A` is not square, `b` is negative or `out` has the wrong shape.
    """
    n = A.shape[0]
    if A.shape[1] != n:
        raise ValueError("to_band: A must be square")
    if b < 0:
        raise ValueError("to_band: b must be >= 0")
    if out.shape[0] != b + 1 or out.shape[1] != n:
        raise ValueError("to_band: out must have shape (b + 1, n)")
    for k in range(b + 1):
        m = n - k if k < n else 0
        for i in range(m):
            out[k, i] = A[i, i + k]
        for i in range(m, n):
            out[k, i] = 0.0


@jit
def from_band(band, out):
    """Expand band storage into a dense symmetric matrix (for tests and debugging).

    Parameters
    ----------
    band : (b + 1, n) ndarray of float64
        Symmetric matrix in band storage (see the module docstring).
    out : (n, n) ndarray of float64
        Receives the dense matrix, both triangles filled, zeros outside the band.

    Raises
    ------
    ValueError
        If `out` has the wrong shape.
    """
    n = band.shape[1]
    b = band.shape[0] - 1
    if out.shape[0] != n or out.shape[1] != n:
        raise ValueError("from_band: out must have shape (n, n)")
    for i in range(n):
        for j in range(n):
            out[i, j] = 0.0
    for k in range(min(b, n - 1) + 1):
        for i in range(n - k):
            v = band[k, i]
            out[i, i + k] = v
            out[i + k, i] = v


@jit
def band_matvec(band, x, out):
    """Symmetric banded matrix-vector product ``out = A @ x``.

    Both triangles of ``A`` are used implicitly.  The loops run along the contiguous rows of `band`.

    Parameters
    ----------
    band : (b + 1, n) ndarray of float64
        ``A`` in band storage.
    x : (n,) ndarray of float64
        Vector to multiply; must not share memory with `out`.
    out : (n,) ndarray of float64
        Receives ``A @ x``.

    Raises
    ------
    ValueError
        If `x` or `out` has the wrong length.
    """
    n = band.shape[1]
    b = band.shape[0] - 1
    if x.shape[0] != n or out.shape[0] != n:
        raise ValueError("band_matvec: x and out must have length n")
    for i in range(n):
        out[i] = band[0, i] * x[i]
    for k in range(1, min(b, n - 1) + 1):
        m = n - k
        for i in range(m):  # upper triangle: A[i, i + k] x[i + k]
            out[i] += band[k, i] * x[i + k]
        for i in range(m):  # lower triangle: A[i + k, i] x[i]
            out[i + k] += band[k, i] * x[i]


@jit
def band_matvec_add(band, x, scale, out):
    """Accumulate a scaled symmetric banded product, ``out += scale * (A @ x)``.

    Meant for assembling Newmark right-hand sides such as ``f + M (a0 u + ...) + C (...)`` without
    temporaries.  Each term is added as ``band * (scale * x)``, so rounding may differ from
    ``scale * (A @ x)`` in the last bits.

    Parameters
    ----------
    band : (b + 1, n) ndarray of float64
        ``A`` in band storage.
    x : (n,) ndarray of float64
        Vector to multiply; must not share memory with `out`.
    scale : float
        Factor applied to the product.
    out : (n,) ndarray of float64
        Accumulator, updated in place.

    Raises
    ------
    ValueError
        If `x` or `out` has the wrong length.
    """
    n = band.shape[1]
    b = band.shape[0] - 1
    if x.shape[0] != n or out.shape[0] != n:
        raise ValueError("band_matvec_add: x and out must have length n")
    for i in range(n):
        out[i] += band[0, i] * (scale * x[i])
    for k in range(1, min(b, n - 1) + 1):
        m = n - k
        for i in range(m):
            out[i] += band[k, i] * (scale * x[i + k])
        for i in range(m):
            out[i + k] += band[k, i] * (scale * x[i])


@jit
def band_ldlt_factor(band, out):
    """LDL^T factorisation, without pivoting, of a symmetric banded matrix.

    Computes ``A = L D L^T`` with ``L`` unit lower triangular of the same half-bandwidth.  Without
    pivoting this exists and is stable for symmetric positive definite matrices and for symmetric
    quasi-definite ones (``[[H, B^T], [B, -G]]`` with ``H``, ``G`` positive definite, in any
    symmetric ordering); it is not meant for general indefinite matrices.  Cost ``n b^2 / 2``
    multiply-adds, no allocation.

    Parameters
    ----------
    band : (b + 1, n) ndarray of float64
        ``A`` in band storage.  Not modified unless `out` is `band`.
    out : (b + 1, n) ndarray of float64
        Receives the factor: ``out[0, i] = D[i, i]`` and ``out[k, i] = L[i + k, i]`` for
        ``k >= 1`` (``L`` stored as its transpose in the upper band).  May be `band` itself
        (in-place factorisation); must not otherwise overlap it.

    Returns
    -------
    bool
        True on success.  False as soon as a pivot ``D[j, j]`` is zero, non-finite or smaller than
        1e-300 in magnitude; `out` is then partly factored and must not be used.

    Raises
    ------
    ValueError
        If `out` does not have the shape of `band`.
    """
    n = band.shape[1]
    b = band.shape[0] - 1
    if out.shape[0] != b + 1 or out.shape[1] != n:
        raise ValueError("band_ldlt_factor: out must have the shape of band")
    for k in range(b + 1):  # a no-op when out is band
        for i in range(n):
            out[k, i] = band[k, i]
    for j in range(n):
        d = out[0, j]
        if not (abs(d) >= _PIVOT_MIN and math.isfinite(d)):
            return False
        m = min(b, n - 1 - j)
        # Right-looking update of the trailing (m x m) block with column j.  out[p, j] (= A_jp,
        # still unscaled) is needed by every p' <= p, so it is scaled only after its own turn.
        for p in range(1, m + 1):
            lp = out[p, j] / d
            if lp != 0.0:
                for q in range(p, m + 1):
                    out[q - p, j + p] -= lp * out[q, j]
            out[p, j] = lp
    return True


@jit
def band_ldlt_solve(factor, rhs, out):
    """Solve ``A x = rhs`` with the factor from `band_ldlt_factor`.

    Forward substitution with ``L``, then the diagonal scaling and back substitution with ``L^T``
    fused in one pass; ``2 n b`` multiply-adds, no allocation.

    Parameters
    ----------
    factor : (b + 1, n) ndarray of float64
        Output of a successful `band_ldlt_factor`.
    rhs : (n,) ndarray of float64
        Right-hand side.
    out : (n,) ndarray of float64
        Receives the solution ``x``.  May be `rhs` itself (in-place solve).

    Raises
    ------
    ValueError
        If `rhs` or `out` has the wrong length.
    """
    n = factor.shape[1]
    b = factor.shape[0] - 1
    if rhs.shape[0] != n or out.shape[0] != n:
        raise ValueError("band_ldlt_solve: rhs and out must have length n")
    for i in range(n):  # L z = rhs; rhs[i] is read before out[i] is written
        s = rhs[i]
        for k in range(1, min(b, i) + 1):
            s -= factor[k, i - k] * out[i - k]
        out[i] = s
    for i in range(n - 1, -1, -1):  # L^T x = D^-1 z
        s = out[i] / factor[0, i]
        for k in range(1, min(b, n - 1 - i) + 1):
            s -= factor[k, i] * out[i + k]
        out[i] = s


@jit
def band_add(band_a, scale_a, band_b, scale_b, out):
    """Linear combination of two band matrices, ``out = scale_a * A + scale_b * B``.

    Useful for ``K_eff = K + c1 M + c2 C`` (two calls, the second with ``out`` as `band_a`).

    Parameters
    ----------
    band_a, band_b : (b + 1, n) ndarray of float64
        ``A`` and ``B`` in band storage, same ``b`` and ``n`` (pad the narrower one with zero rows).
    scale_a, scale_b : float
        Coefficients.
    out : (b + 1, n) ndarray of float64
        Receives the combination, tail entries included.  May be `band_a` or `band_b`.

    Raises
    ------
    ValueError
        If the three shapes differ.
    """
    nk = band_a.shape[0]
    n = band_a.shape[1]
    if band_b.shape[0] != nk or band_b.shape[1] != n or out.shape[0] != nk or out.shape[1] != n:
        raise ValueError("band_add: band_a, band_b and out must have the same shape")
    for k in range(nk):
        for i in range(n):
            out[k, i] = scale_a * band_a[k, i] + scale_b * band_b[k, i]


@jit
def lu_factor(A, piv):
    """In-place LU factorisation with partial (row) pivoting of a small dense matrix.

    ``P A = L U``; same result and pivot convention as LAPACK ``dgetrf`` /
    `scipy.linalg.lu_factor` (the first entry of largest magnitude is the pivot).

    Parameters
    ----------
    A : (n, n) ndarray of float64
        Matrix, overwritten by ``L`` (strictly lower part, unit diagonal implied) and ``U``.
    piv : (n,) ndarray of int
        Receives the pivots, 0-based: row ``i`` was interchanged with row ``piv[i]``.

    Returns
    -------
    bool
        True on success.  False as soon as a pivot is zero, non-finite or smaller than 1e-300 in
        magnitude (numerically singular); `A` and `piv` are then partly written and must not be
        used.

    Raises
    ------
    ValueError
        If `A` is not square or `piv` has the wrong length.
    """
    n = A.shape[0]
    if A.shape[1] != n or piv.shape[0] != n:
        raise ValueError("lu_factor: A must be (n, n) and piv (n,)")
    for k in range(n):
        p = k
        amax = abs(A[k, k])
        for i in range(k + 1, n):
            v = abs(A[i, k])
            if v > amax:
                amax = v
                p = i
        piv[k] = p
        if not (amax >= _PIVOT_MIN and math.isfinite(amax)):
            return False
        if p != k:
            for j in range(n):
                t = A[k, j]
                A[k, j] = A[p, j]
                A[p, j] = t
        d = A[k, k]
        for i in range(k + 1, n):
            lik = A[i, k] / d
            A[i, k] = lik
            # No skip when lik == 0: 0 * nan must reach a later pivot so that nan input fails.
            for j in range(k + 1, n):
                A[i, j] -= lik * A[k, j]
    return True


@jit
def lu_solve(LU, piv, b, out):
    """Solve ``A x = b`` with the factor from `lu_factor`.

    Parameters
    ----------
    LU : (n, n) ndarray of float64
        Output of a successful `lu_factor` (or of `scipy.linalg.lu_factor`).
    piv : (n,) ndarray of int
        Its pivots.
    b : (n,) ndarray of float64
        Right-hand side.
    out : (n,) ndarray of float64
        Receives the solution.  May be `b` itself (in-place solve).

    Raises
    ------
    ValueError
        If `LU` is not square or `piv`, `b` or `out` has the wrong length.
    """
    n = LU.shape[0]
    if LU.shape[1] != n or piv.shape[0] != n or b.shape[0] != n or out.shape[0] != n:
        raise ValueError("lu_solve: LU must be (n, n) and piv, b, out (n,)")
    for i in range(n):  # a no-op when out is b
        out[i] = b[i]
    for i in range(n):
        p = piv[i]
        if p != i:
            t = out[i]
            out[i] = out[p]
            out[p] = t
    for i in range(n):  # L y = P b
        s = out[i]
        for j in range(i):
            s -= LU[i, j] * out[j]
        out[i] = s
    for i in range(n - 1, -1, -1):  # U x = y
        s = out[i]
        for j in range(i + 1, n):
            s -= LU[i, j] * out[j]
        out[i] = s / LU[i, i]
