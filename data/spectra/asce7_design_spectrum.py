"""Write an ASCE 7-16 design response spectrum (§11.4.6, Fig. 11.4-1) as a seisframe target spectrum CSV.

    python data/spectra/asce7_design_spectrum.py            # writes data/spectra/asce7-dmax.csv
    python data/spectra/asce7_design_spectrum.py --sds 0.8 --sd1 0.4 --tl 6 -o my-site.csv

The spectrum, with T0 = 0.2 SD1/SDS and TS = SD1/SDS:

    Sa = SDS (0.4 + 0.6 T/T0)    T < T0
    Sa = SDS                     T0 <= T <= TS
    Sa = SD1 / T                 TS < T <= TL
    Sa = SD1 TL / T^2            T > TL

SDS, SD1 in g; written in m/s^2 (g = 9.80665 m/s^2) at 100 log-spaced periods from 0.01 s to 10 s
and at the corner periods T0, TS, TL (so that log-log interpolation between rows is exact beyond T0).
The defaults are FEMA P695's SDC Dmax (Table 5-1: SMS = 1.5 g, SM1 = 0.9 g, so SDS = 2/3 SMS = 1.0 g,
SD1 = 2/3 SM1 = 0.6 g); TL = 8 s is our choice (FEMA P695 gives none).
"""
import argparse
from pathlib import Path

import numpy as np

G = 9.80665  # m/s^2


def design_spectrum(period, sds, sd1, tl):
    """ASCE 7-16 design Sa (g) at `period` (s, > 0)."""
    period = np.asarray(period, dtype=float)
    t0, ts = 0.2 * sd1 / sds, sd1 / sds
    return np.select([period < t0, period <= ts, period <= tl],
                     [sds * (0.4 + 0.6 * period / t0), np.full_like(period, sds), sd1 / period],
                     sd1 * tl / period**2)


def main():
    here = Path(__file__).resolve().parent
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sds", type=float, default=1.0, help="SDS, g")
    ap.add_argument("--sd1", type=float, default=0.6, help="SD1, g")
    ap.add_argument("--tl", type=float, default=8.0, help="TL, s")
    ap.add_argument("-o", "--output", type=Path, default=here / "asce7-dmax.csv")
    args = ap.parse_args()
    corners = [0.2 * args.sd1 / args.sds, args.sd1 / args.sds, args.tl]
    period = np.unique(np.concatenate([np.geomspace(0.01, 10.0, 100), [t for t in corners if 0.01 < t < 10.0]]))
    sa = design_spectrum(period, args.sds, args.sd1, args.tl) * G
    header = (f"# ASCE 7-16 design response spectrum (section 11.4.6, Fig. 11.4-1), 5 % damping, Sa in m/s^2\n"
              f"# SDS = {args.sds:g} g, SD1 = {args.sd1:g} g, TL = {args.tl:g} s"
              f" (T0 = {corners[0]:.4g} s, TS = {corners[1]:.4g} s); g = {G} m/s^2\n"
              "# Sa = SDS (0.4 + 0.6 T/T0) below T0, SDS to TS, SD1/T to TL, SD1 TL/T^2 beyond\n"
              "# made by data/spectra/asce7_design_spectrum.py"
              + (" (FEMA P695 SDC Dmax: SMS = 1.5 g, SM1 = 0.9 g; TL our choice)\n"
                 if (args.sds, args.sd1, args.tl) == (1.0, 0.6, 8.0) else "\n")
              + "period,sa\n")
    rows = "".join(f"{t:.6g},{s:.6g}\n" for t, s in zip(period, sa))
    args.output.write_text(header + rows)
    print(f"wrote {args.output}: {len(period)} periods")


if __name__ == "__main__":
    main()
