"""The shipped collapse IDA as the user waits for it: `seisframe run configs/moment-frame-collapse.toml`
against OpenSeesPy running the same model on a sample of the same runs.

    python benchmarks/bench_collapse.py [--peer-runs 8] [--records N] [--json PATH] [--peer-damping bending]

seisframe: two whole `python -m seisframe run CAMPAIGN -o FRESH.nc -q` processes (every core; imports,
kernels, records, the adaptive IDA's every run, the netCDF file), the first with an empty kernel cache
(cold: compilation included), the second with the cache it filled (warm); wall clock, and the CPU time
and peak memory by GNU time. `--records N` runs a trimmed copy of the campaign (its first N records), to
check that this script works; the figures to quote are the whole campaign's (no `--records`).

OpenSeesPy (tests/opensees_collapse_frame.py: the frame built from the campaign file, elasticBeamColumn
members with the PDelta transformation on the columns, IMKBilin zeroLength springs, the leaning column's
pins, Rayleigh on the members' bending stiffness alone, gravity then Newmark at the campaign's dt,
KrylovNewton, NormDispIncr 1e-8 m, step cuts on failure, the storey drifts read each step and the run
stopped at the collapse drift), serial, on `--peer-runs` of the runs the warm seisframe result holds:
their records and scale factors (`scale_factor`), its own Rayleigh alpha and beta. The sample is drawn
by status, in proportion (at least one of each status present), evenly along each status's runs sorted
by the time they stopped (the collapsed) or by record and intensity (the rest). Each run is timed
whole (model built, gravity, the dynamic run; the hinges' histories not read). Scaling: the mean time
of the sampled runs of a status times the number of seisframe's runs of that status, summed (per-run
scaling by status); the time per simulated second times the seconds seisframe simulated is printed
beside it. The ratio is OpenSees's scaled serial time over seisframe's warm wall clock.

Prints the runs, their statuses, both codes' status and peak first-storey drift per sampled run, the
machine's load average before and after, and writes every figure to `--json` (default
results/bench_collapse.json, which git ignores).
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
CONFIG = ROOT / "configs" / "moment-frame-collapse.toml"


def environment(cache):
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    env["SEISFRAME_CACHE_DIR"] = str(cache)
    return env


def seisframe_process(campaign, output, cache):
    """One whole `seisframe run`: wall clock (s), user + system CPU (s) and peak memory (MiB)."""
    with tempfile.NamedTemporaryFile("r") as report:
        command = ["/usr/bin/time", "-f", "%U %S %M", "-o", report.name,
                   sys.executable, "-m", "seisframe", "run", str(campaign), "-o", str(output), "-q"]
        start = time.perf_counter()
        done = subprocess.run(command, env=environment(cache), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                              text=True)
        wall = time.perf_counter() - start
        if done.returncode:
            raise SystemExit(f"seisframe run failed: {done.stderr}")
        user, system, memory = report.read().split()[-3:]
    return {"wall_s": wall, "cpu_s": float(user) + float(system), "peak_memory_mib": int(memory) / 1024}


def ida_runs(result):
    """The runs of an adaptive IDA result: [(record, hunt index, factor, intensity, status, stopped_at,
    peak first-storey drift)], and the run's dt, duration and Rayleigh alpha and beta."""
    import xarray as xr

    with xr.open_dataset(result) as ds:
        runs = []
        for r, record in enumerate(ds.record.values):
            for s in range(ds.sizes["scale"]):
                factor = float(ds.scale_factor.values[0, 0, s, r])
                if not math.isfinite(factor):
                    continue
                runs.append({"record": str(record), "run": s, "scale_factor": factor,
                             "ida_intensity": float(ds.ida_intensity.values[0, 0, s, r]),
                             "status": str(ds.status.values[0, 0, s, r]),
                             "stopped_at": float(ds.stopped_at.values[0, 0, s, r]),
                             "peak_drift": float(ds.peak_drift_ratio.values[0, 0, s, r, 0])})
        setting = {"dt": float(ds.attrs["dt"]), "alpha": float(ds.rayleigh_alpha[0, 0]),
                   "beta": float(ds.rayleigh_beta[0, 0])}
    return runs, setting


def simulated(run, duration):
    """Seconds of the record a run went through."""
    return run["stopped_at"] if math.isfinite(run["stopped_at"]) else duration


def sample(runs, count):
    """`count` runs drawn by status in proportion (at least one of each), evenly along each status's
    runs: the not-ok ones sorted by the time they stopped, the ok ones by record and hunt index."""
    groups = {}
    for run in runs:
        groups.setdefault(run["status"], []).append(run)
    shares = {status: max(1, round(count * len(group) / len(runs))) for status, group in groups.items()}
    while sum(shares.values()) > max(count, len(groups)):
        shares[max((s for s in shares if shares[s] > 1), key=lambda s: shares[s] / len(groups[s]))] -= 1
    picked = []
    for status, group in groups.items():
        key = (lambda run: (run["stopped_at"], run["record"])) if status != "ok" else (lambda run: (run["record"], run["run"]))
        group = sorted(group, key=key)
        m = min(shares[status], len(group))
        picked += [group[int((k + 0.5) * len(group) / m)] for k in range(m)]
    return picked


def time_opensees(campaign_file, picked, setting, damping):
    import opensees_collapse_frame as ocf

    campaign = ocf.read_campaign(campaign_file)
    out = []
    for run in picked:
        theirs = ocf.run(campaign, run["record"], run["scale_factor"], alpha=setting["alpha"], beta=setting["beta"],
                         tolerance=1e-8, hinges=False, damping=damping, pdelta="columns")
        out.append({**run, "opensees_s": theirs["seconds"], "opensees_status": theirs["status"],
                    "opensees_stopped_at": theirs["stopped_at"], "opensees_retried": theirs["retried"],
                    "opensees_peak_drift": float(np.abs(theirs["drift"][:, 0]).max())})
    return out


def scaled(timed, runs, duration):
    """OpenSees's serial time for all `runs`: per-run means by status (a status not sampled: the mean of
    all), and by simulated seconds."""
    mean = np.mean([t["opensees_s"] for t in timed])
    by_status = 0.0
    for status in {run["status"] for run in runs}:
        times = [t["opensees_s"] for t in timed if t["status"] == status]
        by_status += (np.mean(times) if times else mean) * sum(run["status"] == status for run in runs)
    per_second = sum(t["opensees_s"] for t in timed) / sum(simulated(t, duration) for t in timed)
    return by_status, per_second * sum(simulated(run, duration) for run in runs)


def _finite(value):
    """`value` with NaN (a run that did not stop) as null, numbers as plain floats: standard JSON."""
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_finite(v) for v in value]
    if isinstance(value, (float, np.floating)):
        return float(value) if math.isfinite(value) else None
    return value


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--peer-runs", type=int, default=8, help="OpenSeesPy runs timed (scaled to the campaign)")
    parser.add_argument("--records", type=int, default=None, help="run a copy of the campaign with its first N records")
    parser.add_argument("--peer-damping", choices=("bending", "element"), default="bending",
                        help="OpenSees Rayleigh beta on the members' bending stiffness alone (seisframe's) or "
                             "on each element's whole stiffness (one element a piece instead of two)")
    parser.add_argument("--json", type=Path, default=ROOT / "results" / "bench_collapse.json")
    args = parser.parse_args()
    import tomllib

    import opensees_collapse_frame as ocf

    load_before = os.getloadavg()
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        campaign = CONFIG
        if args.records is not None:
            with CONFIG.open("rb") as f:
                names = [r["name"] for r in tomllib.load(f)["records"]][: args.records]
            campaign = folder / "campaign.toml"
            campaign.write_text(ocf.campaign_text(CONFIG, records=names))
        cache = folder / "cache"
        cold = seisframe_process(campaign, folder / "cold.nc", cache)
        warm = seisframe_process(campaign, folder / "warm.nc", cache)
        runs, setting = ida_runs(folder / "warm.nc")
    duration = float(ocf.read_campaign(CONFIG)["analysis"]["duration"])  # the trimmed copy's records are the file's
    timed = time_opensees(CONFIG, sample(runs, args.peer_runs), setting, args.peer_damping)
    peer, peer_by_seconds = scaled(timed, runs, duration)
    load_after = os.getloadavg()
    statuses = {s: sum(run["status"] == s for run in runs) for s in sorted({run["status"] for run in runs})}
    records = len({run["record"] for run in runs})
    seconds = sum(simulated(run, duration) for run in runs)
    print(f"campaign: {CONFIG.name}{'' if args.records is None else f' (its first {args.records} records)'}: "
          f"{records} records, {len(runs)} runs ({', '.join(f'{n} {s}' for s, n in statuses.items())}), "
          f"{seconds:.0f} s simulated at dt {setting['dt']:g} s")
    print(f"seisframe run, cold (compiles the kernels)  {cold['wall_s']:7.1f} s wall, {cold['cpu_s']:7.1f} s CPU, "
          f"{cold['peak_memory_mib']:.0f} MiB")
    print(f"seisframe run, warm                         {warm['wall_s']:7.1f} s wall, {warm['cpu_s']:7.1f} s CPU, "
          f"{warm['peak_memory_mib']:.0f} MiB")
    print(f"OpenSeesPy, {len(timed)} of the runs one after another (damping: {args.peer_damping}):")
    for t in timed:
        print(f"  {t['record']:24s} run {t['run']:2d} x {t['scale_factor']:7.4f}: {t['opensees_s']:6.1f} s  "
              f"seisframe {t['status']:9s} at {t['stopped_at']:5.2f} s, peak drift {t['peak_drift']:.4f} | "
              f"OpenSees {t['opensees_status']:9s} at {t['opensees_stopped_at']:5.2f} s, {t['opensees_peak_drift']:.4f}, "
              f"{t['opensees_retried']} step(s) cut")
    print(f"OpenSeesPy scaled to the {len(runs)} runs: {peer:.0f} s serial (per-run means by status), "
          f"{peer_by_seconds:.0f} s (per simulated second)")
    print(f"ratio OpenSeesPy (serial) / seisframe run (warm, {os.cpu_count()} cores): {peer / warm['wall_s']:.1f} "
          f"({peer_by_seconds / warm['wall_s']:.1f} per simulated second); cold: {peer / cold['wall_s']:.1f}")
    print(f"load average before {load_before[0]:.2f} {load_before[1]:.2f} {load_before[2]:.2f}, "
          f"after {load_after[0]:.2f} {load_after[1]:.2f} {load_after[2]:.2f}")
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps(_finite({
        "campaign": CONFIG.name, "records": records, "trimmed_to_records": args.records, "runs": len(runs),
        "statuses": statuses, "simulated_s": seconds, "seisframe_cold": cold, "seisframe_warm": warm,
        "cores": os.cpu_count(), "opensees_damping": args.peer_damping, "opensees_sample": timed,
        "opensees_scaled_s": peer, "opensees_scaled_by_simulated_s": peer_by_seconds,
        "ratio_warm": peer / warm["wall_s"], "ratio_cold": peer / cold["wall_s"],
        "ratio_warm_by_simulated_s": peer_by_seconds / warm["wall_s"],
        "load_average_before": load_before, "load_average_after": load_after,
    }), indent=1))
    print(f"written: {args.json}")


if __name__ == "__main__":
    main()
