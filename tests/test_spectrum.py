"""Tests for seisframe.records response spectra: closed forms, an independent integration, scaling."""

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from seisframe import SeisframeError
from seisframe.records import Record, factor_to_sa, pga, read_record, response_spectrum, scale
from seisframe.records._spectrum import _peak_displacements, peak_displacement

ROOT = Path(__file__).resolve().parents[1]
EL_CENTRO = ROOT / "data" / "records" / "peer-classic" / "RSN6_IMPVALL.I_I-ELC180-hor1.AT2"


@pytest.fixture(scope="module")
def el_centro():
    return read_record(EL_CENTRO)


def naive_peak_displacement(acc, dt, omega, zeta):
    """Nigam-Jennings recurrence with its closed-form coefficients (Chopra, Table 5.2.1), m = 1.

    A slow, obviously-transcribed reference for 0 <= zeta < 1, independent of the kernel's
    matrix-exponential coefficients.
    """
    k = omega**2
    root = math.sqrt(1.0 - zeta**2)
    wd = omega * root
    e = math.exp(-zeta * omega * dt)
    s, c = math.sin(wd * dt), math.cos(wd * dt)
    A = e * (zeta / root * s + c)
    B = e * s / wd
    z_wdt = 2 * zeta / (omega * dt)
    C = (z_wdt + e * (((1 - 2 * zeta**2) / (wd * dt) - zeta / root) * s - (1 + z_wdt) * c)) / k
    D = (1 - z_wdt + e * ((2 * zeta**2 - 1) / (wd * dt) * s + z_wdt * c)) / k
    A1 = -e * omega / root * s
    B1 = e * (c - zeta / root * s)
    C1 = (-1 / dt + e * ((omega / root + zeta / (dt * root)) * s + c / dt)) / k
    D1 = (1 - e * (zeta / root * s + c)) / (k * dt)
    u = v = peak = 0.0
    for i in range(len(acc) - 1):
        p0, p1 = -acc[i], -acc[i + 1]
        u, v = A * u + B * v + C * p0 + D * p1, A1 * u + B1 * v + C1 * p0 + D1 * p1
        peak = max(peak, abs(u))
    return peak


def kernel_peak(acc, dt, period, zeta):
    out = np.zeros(1)
    peak_displacement(np.asarray(acc, dtype=np.float64), dt, 2 * math.pi / period, zeta, out)
    return out[0]


# --- closed forms -------------------------------------------------------------------------------


def test_step_undamped_peak_is_twice_static():
    a0, omega = 1.5, 2 * math.pi  # T = 1 s; the peak u(t = T/2) falls on a sample
    acc = np.full(501, a0)
    assert kernel_peak(acc, 0.01, 1.0, 0.0) == pytest.approx(2 * a0 / omega**2, rel=1e-12)


@pytest.mark.parametrize("zeta", [0.02, 0.05, 0.2])
def test_step_damped_overshoot(zeta):
    # u = -a0/w^2 [1 - e^{-zeta w t}(cos wd t + zeta/sqrt(1-zeta^2) sin wd t)], peak at t = pi / wd
    a0, dt = 0.7, 0.01
    wd = math.pi / 0.5  # first peak at t = 0.5 s, a sample
    omega = wd / math.sqrt(1 - zeta**2)
    expected = a0 / omega**2 * (1 + math.exp(-zeta * math.pi / math.sqrt(1 - zeta**2)))
    assert kernel_peak(np.full(301, a0), dt, 2 * math.pi / omega, zeta) == pytest.approx(expected, rel=1e-12)


def test_ramp_undamped():
    # a_g = r t  =>  u = -r (t / w^2 - sin(w t) / w^3), |u| increasing: the peak is at the end
    r, dt, n, period = 0.3, 0.01, 777, 0.37
    omega = 2 * math.pi / period
    t_end = (n - 1) * dt
    acc = r * np.arange(n) * dt
    expected = r * (t_end / omega**2 - math.sin(omega * t_end) / omega**3)
    assert kernel_peak(acc, dt, period, 0.0) == pytest.approx(expected, rel=1e-11)


def test_harmonic_at_resonance_undamped():
    # a_g = a0 sin(w t)  =>  u = a0 / (2 w^2) (w t cos w t - sin w t), growing linearly
    a0, period, per_cycle, cycles = 0.4, 0.5, 400, 10
    omega = 2 * math.pi / period
    dt = period / per_cycle
    t = np.arange(per_cycle * cycles + 1) * dt
    exact = a0 / (2 * omega**2) * np.abs(omega * t * np.cos(omega * t) - np.sin(omega * t))
    # linear interpolation of the sine: relative error ~ (w dt)^2 / 12 = 2e-5
    assert kernel_peak(a0 * np.sin(omega * t), dt, period, 0.0) == pytest.approx(exact.max(), rel=1e-4)


# --- against references -------------------------------------------------------------------------


@pytest.mark.parametrize("period", [0.02, 0.1, 0.5, 1.0, 3.0, 10.0])
@pytest.mark.parametrize("zeta", [0.0, 0.05, 0.3])
def test_kernel_matches_naive_reference(el_centro, period, zeta):
    acc = el_centro.acceleration[:2000]
    expected = naive_peak_displacement(acc, el_centro.dt, 2 * math.pi / period, zeta)
    assert kernel_peak(acc, el_centro.dt, period, zeta) == pytest.approx(expected, rel=1e-11)


@pytest.mark.parametrize("period, zeta", [(0.1, 0.05), (0.6, 0.05), (2.0, 0.0), (0.5, 1.5)])
def test_kernel_matches_solve_ivp(el_centro, period, zeta):
    dt, acc = el_centro.dt, el_centro.acceleration[:600]
    t = np.arange(acc.size) * dt
    omega = 2 * math.pi / period

    def rhs(time, y):
        return [y[1], -np.interp(time, t, acc) - 2 * zeta * omega * y[1] - omega**2 * y[0]]

    sol = solve_ivp(rhs, (0.0, t[-1]), [0.0, 0.0], method="DOP853", t_eval=t, rtol=1e-10, atol=1e-14)
    expected = np.max(np.abs(sol.y[0]))
    assert kernel_peak(acc, dt, period, zeta) == pytest.approx(expected, rel=1e-7)


def test_batch_equals_single_calls(el_centro):
    periods = np.linspace(0.05, 4.0, 37)
    out = np.empty(periods.size)
    _peak_displacements(el_centro.acceleration, el_centro.dt, 2 * np.pi / periods, 0.05, out)
    singles = [kernel_peak(el_centro.acceleration, el_centro.dt, p, 0.05) for p in periods]
    np.testing.assert_array_equal(out, singles)


def test_spectrum_relations_and_short_periods(el_centro):
    periods = np.array([0.0, 1e-5, 1e-3, 0.3, 2.0])
    spectrum = response_spectrum(el_centro.acceleration, el_centro.dt, periods)
    omega = 2 * np.pi / periods[1:]
    np.testing.assert_allclose(spectrum["psv"][1:], omega * spectrum["sd"][1:], rtol=1e-15)
    np.testing.assert_allclose(spectrum["sa"][1:], omega**2 * spectrum["sd"][1:], rtol=1e-15)
    peak = pga(el_centro)
    assert spectrum["sa"][0] == peak and spectrum["sd"][0] == spectrum["psv"][0] == 0.0
    assert spectrum["sa"][1] == pytest.approx(peak, rel=1e-6)
    assert spectrum["sa"][2] == pytest.approx(peak, rel=1e-3)
    assert spectrum["sa"][3] > 1.5 * peak  # amplification near the predominant periods
    np.testing.assert_array_equal(spectrum["period"], periods)


def test_spectrum_errors(el_centro):
    acc, dt = el_centro.acceleration, el_centro.dt
    for kwargs, fragment in [
        ({"periods": [-0.1]}, "periods"),
        ({"periods": [np.nan]}, "periods"),
        ({"periods": [1.0], "damping": -0.01}, "damping"),
        ({"periods": [1.0], "dt": 0.0}, "time step"),
    ]:
        args = {"acceleration": acc, "dt": dt, **kwargs}
        with pytest.raises(SeisframeError, match=fragment):
            response_spectrum(**args)


# --- scaling ------------------------------------------------------------------------------------


@pytest.mark.parametrize("period, target", [(0.2, 4.0), (1.0, 9.81), (2.5, 0.5)])
def test_factor_to_sa_hits_target(el_centro, period, target):
    """The scaled record's Sa(T, 5 %), by the naive Nigam-Jennings recurrence (closed-form coefficients,
    not the kernel's), is the target: to the 1e-11 at which the two recurrences agree."""
    factor = factor_to_sa(el_centro, target, period)
    omega = 2 * math.pi / period
    sa = omega**2 * naive_peak_displacement(scale(el_centro, factor).acceleration, el_centro.dt, omega, 0.05)
    assert sa == pytest.approx(target, rel=1e-11)
    with pytest.raises(SeisframeError, match="is 0"):
        factor_to_sa(Record("zero", 0.01, np.zeros(20)), target, period)


# --- pure Python --------------------------------------------------------------------------------


def test_kernels_run_without_jit(el_centro):
    periods = [0.0, 0.05, 0.7, 3.0]
    script = (
        "import json, sys; from seisframe.records import read_record, response_spectrum; "
        f"r = read_record({str(EL_CENTRO)!r}); "
        f"s = response_spectrum(r.acceleration[:300], r.dt, {periods!r}, 0.05); "
        "json.dump(s['sa'].tolist(), sys.stdout)"
    )
    env = {**os.environ, "NUMBA_DISABLE_JIT": "1", "PYTHONPATH": str(ROOT)}
    command = [sys.executable, "-c", script]
    done = subprocess.run(command, env=env, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    expected = response_spectrum(el_centro.acceleration[:300], el_centro.dt, periods, 0.05)["sa"]
    np.testing.assert_allclose(json.loads(done.stdout), expected, rtol=1e-13)
