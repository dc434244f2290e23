"""Large displacement, many variants: `seisframe run` against Exudyn's ANCF cable for the same runs.

    python benchmarks/bench_falling_beam.py [--variants 20] [--steps 20000]

The scene: a 0.6 m beam pinned at one end and released from the horizontal under gravity (the paper's
§4.2 pendulum, straight), 8 elements, the paper's section with `--variants` Young's moduli from
1e6 to 5e8 Pa (soft enough to bend visibly down to nearly rigid), `ancf`, Newmark (trapezoidal),
`--steps` steps of 1e-4 s. seisframe is timed as whole `seisframe run` processes (after one that fills
the kernel cache), on 2 threads; Exudyn (ObjectANCFCable2D, its implicit trapezoidal solver, Newton
tolerance 1e-8) runs the same variants one after another in this process. Prints both times, the ratio
and the largest tip difference between the codes.
"""
import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

SECTION = dict(A=1.0e-4, I=1.0e-8 / 12, rho=10.0)
ARM, ELEMENTS, DT = 0.6, 8, 1e-4


def moduli(n):
    return np.geomspace(1e6, 5e8, n)


def campaign_text(n, steps):
    values = ", ".join(f"{e:.6g}" for e in moduli(n))
    return f"""title = "pinned beam falling from the horizontal, {n} stiffness variants"
[sections.s]
E = 5.0e8
A = {SECTION['A']}
I = {SECTION['I']}
rho = {SECTION['rho']}
[frame]
nodes = {{ O = [0.0, 0.0], T = [{ARM}, 0.0] }}
members = [{{ from = "O", to = "T", section = "s", elements = {ELEMENTS} }}]
supports = {{ O = "pinned" }}
gravity = 9.81
[variants]
"sections.s.E" = [{values}]
[analysis]
formulation = "ancf"
integrator = "newmark"
dt = {DT}
duration = {steps * DT:.10g}
initial = "undeformed"
tolerance = 1e-8
[output]
path = "out.nc"
nodes = ["T"]
quantities = ["displacement"]
"""


def whole_process(args):
    start = time.perf_counter()
    done = subprocess.run(args, capture_output=True, text=True)
    if done.returncode:
        raise SystemExit(done.stderr)
    return time.perf_counter() - start


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--variants", type=int, default=20)
    parser.add_argument("--steps", type=int, default=20000)
    args = parser.parse_args()
    import xarray as xr
    from exudyn_reference import simulate

    with tempfile.TemporaryDirectory() as folder:
        campaign = Path(folder) / "beam.toml"
        campaign.write_text(campaign_text(args.variants, args.steps))
        run = [sys.executable, "-m", "seisframe", "run", str(campaign), "-q"]
        warm = whole_process(run + ["-o", str(Path(folder) / "warm.nc")])
        ours = whole_process(run + ["-o", str(Path(folder) / "out.nc"), "--threads", "2"])
        with xr.open_dataset(Path(folder) / "out.nc") as ds:
            tip = ds.displacement.sel(node="T").values[:, 0] + np.array([ARM, 0.0])  # (variant, time, axis)
            statuses = {str(s) for s in ds.status.values.ravel()}
    start = time.perf_counter()
    difference = 0.0
    for k, modulus in enumerate(moduli(args.variants)):
        out = simulate({"O": (0.0, 0.0), "T": (ARM, 0.0)}, [{"from": "O", "to": "T", "elements": ELEMENTS}],
                       dict(SECTION, E=modulus), pinned=["O"], record=["T"], dt=DT, duration=args.steps * DT)
        difference = max(difference, float(np.linalg.norm(out["position"]["T"] - tip[k], axis=1).max()) / ARM)
    theirs = time.perf_counter() - start
    print(f"{args.variants} variants x {args.steps} steps, 8 elements, ancf Newmark; statuses {sorted(statuses)}")
    print(f"seisframe run, first process (fills the cache) {warm:6.1f} s")
    print(f"seisframe run, whole process, 2 threads        {ours:6.1f} s")
    print(f"Exudyn ObjectANCFCable2D, the same runs        {theirs:6.1f} s")
    print(f"ratio Exudyn / seisframe: {theirs / ours:.1f}; largest tip difference {difference:.1e} of the arm")


if __name__ == "__main__":
    main()
