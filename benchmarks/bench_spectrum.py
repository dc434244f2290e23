"""Response spectra of the 44 FEMA P695 far-field components at 200 periods: seisframe against scipy.

Run by hand from the repository root::

    python benchmarks/bench_spectrum.py [--peer-periods 20]

The peer is `scipy.signal.lsim` (first-order hold, i.e. the same exact piecewise-linear solution)
called once per period and record.  It is slow, so by default it runs on every 10th period only
(20 of 200) and the comparison is per oscillator (one record at one period).  Both are measured in
this run; the largest relative difference of Sd on the shared periods is printed as a check.
"""

import argparse
import sys
import time
from pathlib import Path

import numba
import numpy as np
import scipy.signal

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from seisframe.records import read_record, response_spectrum  # noqa: E402

FAR_FIELD = ROOT / "data" / "records" / "fema-p695-far-field"
ZETA = 0.05


def seisframe_spectra(records, periods):
    return [response_spectrum(r.acceleration, r.dt, periods, ZETA)["sd"] for r in records]


def lsim_spectra(records, periods):
    spectra = []
    for r in records:
        sd = []
        for period in periods:
            omega = 2 * np.pi / period
            a = [[0, 1], [-omega**2, -2 * ZETA * omega]]
            system = scipy.signal.StateSpace(a, [[0], [-1]], [[1, 0]], [[0]])
            _, u, _ = scipy.signal.lsim(system, r.acceleration, r.time)
            sd.append(np.max(np.abs(u)))
        spectra.append(np.array(sd))
    return spectra


def timed(fn, *args):
    start = time.perf_counter()
    result = fn(*args)
    return time.perf_counter() - start, result


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--periods", type=int, default=200)
    parser.add_argument("--peer-periods", type=int, default=20, help="how many periods lsim runs")
    args = parser.parse_args()

    records = [read_record(p) for p in sorted(FAR_FIELD.glob("*.AT2"))]
    periods = np.geomspace(0.01, 10.0, args.periods)
    every = max(1, args.periods // args.peer_periods)
    peer_periods = periods[::every]
    samples = sum(r.npts for r in records)
    print(f"{len(records)} records, {samples} samples, {periods.size} periods, zeta = {ZETA}")

    compile_s, _ = timed(response_spectrum, records[0].acceleration, records[0].dt, periods[:2], ZETA)
    print(f"compile (first call): {compile_s:.2f} s")
    threads = numba.get_num_threads()
    per_osc = {}
    for n in sorted({1, threads}):
        numba.set_num_threads(n)
        runs = [timed(seisframe_spectra, records, periods) for _ in range(3)]
        ours_s, ours = min(runs, key=lambda run: run[0])
        per_osc[n] = ours_s / (len(records) * periods.size)
        print(
            f"seisframe, {n} thread(s), best of 3: {ours_s:.3f} s"
            f"  ({per_osc[n] * 1e6:.1f} us per record x period)"
        )
    numba.set_num_threads(threads)

    peer_s, peer = timed(lsim_spectra, records, peer_periods)
    peer_per_osc = peer_s / (len(records) * peer_periods.size)
    print(
        f"scipy.signal.lsim, {peer_periods.size} periods: {peer_s:.2f} s"
        f"  ({peer_per_osc * 1e6:.0f} us per record x period; all {periods.size} periods"
        f" would take ~{peer_per_osc * len(records) * periods.size:.0f} s)"
    )
    for n, t in per_osc.items():
        print(f"ratio lsim / seisframe ({n} thread(s)), per record x period: {peer_per_osc / t:.0f}")
    diff = max(np.max(np.abs(o[::every] / p - 1.0)) for o, p in zip(ours, peer))
    print(f"largest relative difference of Sd on the shared periods: {diff:.1e}")


if __name__ == "__main__":
    main()
