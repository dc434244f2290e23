"""A whole campaign as the user waits for it: `seisframe run` against OpenSeesPy doing the same runs.

    python benchmarks/bench_campaign.py [--peer-runs 20] [--pgas 5] [--memory]

The campaign: the steel portal of FORMATS.md (12 elements, gravity off so both codes start from rest),
`linear`, Newmark, dt = 0.01 s, over the 44 FEMA P695 far-field components at `--pgas` PGAs and
2 damping ratios (440 runs of up to 10 600 steps with the defaults). seisframe is timed as whole
`seisframe run` processes (imports, the kernels loaded from the disk cache, records, every run,
the netCDF file), after one warm-up process that fills the cache, on 1 core (taskset) and on 2. OpenSeesPy
(elasticBeamColumn, consistent mass, Newmark, the same Rayleigh α and β, the very ground motion
seisframe applied, read back from its result) runs `--peer-runs` of the same runs one after another
(model built, analysed, nodal displacement read each step); its time per run is scaled to the
campaign. With `--memory`, the peak resident memory of the process for the campaign and for one
10 times larger (ten times the PGAs, 20 s of each record).
"""
import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
FAR = ROOT / "data" / "records" / "fema-p695-far-field"

SECTION = dict(E=2.05e11, A=5.0e-3, I=5.0e-5, rho=7850.0)
NODES = {"A": (0.0, 0.0), "B": (0.0, 3.0), "C": (4.0, 3.0), "D": (4.0, 0.0)}
PAIRS = [("A", "B"), ("B", "C"), ("C", "D")]


def campaign_text(pgas, duration=None, histories=True):
    import pandas as pd

    files = pd.read_csv(FAR / "metadata.csv")["file"]
    records = "".join(f'[[records]]\nname = "{Path(f).stem}"\nfile = "{(FAR / f).as_posix()}"\n' for f in files)
    members = ", ".join(f'{{ from = "{a}", to = "{b}", section = "s", elements = 4 }}' for a, b in PAIRS)
    nodes = ", ".join(f"{k} = [{x}, {y}]" for k, (x, y) in NODES.items())
    return f"""title = "FORMATS.md portal, far-field set, {len(pgas)} PGAs x 2 damping ratios"
[sections.s]
E = {SECTION['E']}
A = {SECTION['A']}
I = {SECTION['I']}
rho = {SECTION['rho']}
[frame]
nodes = {{ {nodes} }}
members = [{members}]
supports = {{ A = "fixed", D = "pinned" }}
masses = {{ B = 500.0 }}
gravity = 0.0
[damping]
zeta = [0.02, 0.05]
modes = [1, 2]
{records}
[scale]
pga = {list(pgas)}
[analysis]
formulation = "linear"
integrator = "newmark"
dt = 0.01
{f"duration = {duration}" if duration else ""}
[output]
path = "out.nc"
nodes = ["B", "C"]
quantities = ["displacement", "acceleration"]
histories = {"true" if histories else "false"}
"""


def run_process(args):
    """Wall time (s) and peak resident memory (MiB) of one whole process.

    The memory is GNU time's (``/usr/bin/time -f %M``): the rusage of a child forked from this
    process would count this process's own pages, copied at the fork, as the child's."""
    with tempfile.NamedTemporaryFile("r") as report:
        start = time.perf_counter()
        done = subprocess.run(["/usr/bin/time", "-f", "%M", "-o", report.name, *map(str, args)],
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        seconds = time.perf_counter() - start
        if done.returncode != 0:
            raise SystemExit(f"{' '.join(map(str, args))} failed: {done.stderr}")
        return seconds, int(report.read().split()[-1]) / 1024


def seisframe_run(campaign, output, threads):
    """A whole `seisframe run` on `threads` threads and as many cores (taskset pins one core: a second
    thread of the process, the one that writes, would otherwise take the other)."""
    args = [sys.executable, "-m", "seisframe", "run", str(campaign), "-o", str(output), "-q", "--threads", str(threads)]
    return run_process(["taskset", "-c", "0", *args] if threads == 1 else args)


def phases(campaign, output, threads):
    """Seconds of planning, running and writing, in this process (imports and kernels already loaded)."""
    from seisframe.campaign import Progress, run_campaign
    from seisframe.config import load_campaign

    class Clock(Progress):
        def planned(self, *args):
            self.planned_at = time.perf_counter()

        def writing(self, path):
            self.writing_at = time.perf_counter()

    cores = os.sched_getaffinity(0)
    os.sched_setaffinity(0, sorted(cores)[:threads])  # as many cores as threads
    try:
        clock, start = Clock(), time.perf_counter()
        run_campaign(load_campaign(campaign), output, workers=threads, progress=clock)
        end = time.perf_counter()
    finally:
        os.sched_setaffinity(0, cores)
    return clock.planned_at - start, clock.writing_at - clock.planned_at, end - clock.writing_at


def time_opensees(result, n_runs):
    """OpenSeesPy on the first `n_runs` runs of the result's grid (cycling through the records)."""
    import xarray as xr
    from opensees_reference import linear_ground_motion

    frame = {"nodes": NODES, "members": [{"from": a, "to": b, **SECTION, "elements": 4} for a, b in PAIRS],
             "supports": {"A": "fixed", "D": "pinned"}, "hinges": [], "masses": {"B": 500.0}}
    with xr.open_dataset(result) as ds:
        dt = float(ds.attrs["dt"])
        n_steps = ds.sizes["time"] - 1
        grid = [(d, s, r) for s in range(ds.sizes["scale"]) for r in range(ds.sizes["record"])
                for d in range(ds.sizes["damping"])]
        picked = [grid[k * len(grid) // n_runs] for k in range(n_runs)]
        seconds, differences = 0.0, []
        for d, s, r in picked:
            ag = ds.ground_acceleration.values[s, r]
            alpha, beta = float(ds.rayleigh_alpha[0, d]), float(ds.rayleigh_beta[0, d])
            start = time.perf_counter()
            out = linear_ground_motion(frame, ag, dt, n_steps, alpha=alpha, beta=beta, record_nodes=("B",))
            seconds += time.perf_counter() - start
            ours = ds.displacement.values[0, d, s, r, :, 0, 0]
            theirs = out["displacement"]["B"][:, 0]
            differences.append(np.abs(ours - theirs).max() / np.abs(theirs).max())
        runs = int(np.prod([ds.sizes[k] for k in ("variant", "damping", "scale", "record")]))
    return seconds / n_runs, runs, max(differences)


def runs_steps(result):
    import xarray as xr

    with xr.open_dataset(result) as ds:
        return ds.status.size * (ds.sizes["time"] - 1)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--peer-runs", type=int, default=20, help="OpenSeesPy runs timed (scaled to the campaign)")
    parser.add_argument("--pgas", type=int, default=5)
    parser.add_argument("--memory", action="store_true", help="also the peak memory at 10 times the runs")
    args = parser.parse_args()
    pgas = [round(1.0 + k, 3) for k in range(args.pgas)]
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        campaign = folder / "campaign.toml"
        campaign.write_text(campaign_text(pgas))
        warm, _ = seisframe_run(campaign, folder / "warm.nc", 2)
        one, rss_one = seisframe_run(campaign, folder / "one.nc", 1)
        two, rss_two = seisframe_run(campaign, folder / "two.nc", 2)
        per_run, runs, difference = time_opensees(folder / "two.nc", args.peer_runs)
        peer = per_run * runs
        size = (folder / "two.nc").stat().st_size / 2**20
        print(f"campaign: {runs} runs, FORMATS.md portal (12 elements), linear Newmark, dt 0.01 s; result {size:.0f} MiB")
        print(f"seisframe run, first process (fills the cache)     {warm:7.1f} s")
        print(f"seisframe run, 1 core                              {one:7.1f} s  (peak memory {rss_one:.0f} MiB)")
        print(f"seisframe run, 2 cores                             {two:7.1f} s  (peak memory {rss_two:.0f} MiB)")
        print(f"OpenSeesPy, {args.peer_runs} of the runs one after another: {per_run * 1e3:.0f} ms a run, "
              f"{peer:.0f} s for the {runs}")
        print(f"ratio OpenSeesPy / seisframe: {peer / one:.1f} (1 core), {peer / two:.1f} (2 cores); "
              f"second core: {one / two:.2f}x")
        print(f"largest difference of u_x(B) between the codes: {difference:.2e} of its peak")
        phases(campaign, folder / "p0.nc", 2)  # imports and kernels loaded in this process
        split = {t: phases(campaign, folder / f"p{t}.nc", t) for t in (1, 2)}
        for t, (planning, running, writing) in split.items():
            print(f"  in one process, {t} core(s): plan {planning:.2f} s, runs {running:.2f} s "
                  f"({running / runs_steps(folder / 'two.nc') * 1e6:.2f} us a step a run), write {writing:.2f} s")
        print(f"  second core on the runs alone: {split[1][1] / split[2][1]:.2f}x")
        if args.memory:
            small = folder / "small.toml"
            small.write_text(campaign_text(pgas, duration=20.0))
            big = folder / "big.toml"
            big.write_text(campaign_text([round(1.0 + 0.1 * k, 3) for k in range(10 * len(pgas))], duration=20.0))
            t_small, m_small = seisframe_run(small, folder / "small.nc", 2)
            t_big, m_big = seisframe_run(big, folder / "big.nc", 2)
            print(f"memory: {runs} runs of 20 s {m_small:.0f} MiB ({t_small:.1f} s), {10 * runs} runs "
                  f"{m_big:.0f} MiB ({t_big:.1f} s): {m_big / m_small:.2f}x the memory for 10x the runs")


if __name__ == "__main__":
    main()
