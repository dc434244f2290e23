"""The whole `seisframe study configs/crane.toml` process, kernels cached: the goal is under a minute.

    python benchmarks/bench_study.py [--campaign configs/crane.toml] [--repeat 1] [--budget SECONDS]

Runs ``python -m seisframe study CAMPAIGN -o TMP -q`` from this checkout (``--budget`` passed on when
given), prints the process's wall clock, and from the study table written: the settings run and
skipped, the sum of the measured settings' wall times, and the worst ratio of measured to predicted
time (the budget's probe). The kernels are compiled first by one untimed `seisframe check`.
"""
import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pandas as pd

ROOT = Path(__file__).resolve().parents[1]


def environment():
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    return env


def study_process(campaign, folder, budget=None):
    """Wall clock of one whole `seisframe study` process, s."""
    command = [sys.executable, "-m", "seisframe", "study", str(campaign), "-o", str(folder), "-q"]
    if budget is not None:
        command += ["--budget", str(budget)]
    start = time.perf_counter()
    done = subprocess.run(command, env=environment(), capture_output=True, text=True)
    seconds = time.perf_counter() - start
    if done.returncode:
        sys.exit(done.stderr)
    print(done.stdout.strip())
    return seconds


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--campaign", type=Path, default=ROOT / "configs" / "crane.toml")
    parser.add_argument("--repeat", type=int, default=1)
    parser.add_argument("--budget", type=float, default=None)
    args = parser.parse_args()
    subprocess.run([sys.executable, "-m", "seisframe", "check", str(args.campaign)], env=environment(),
                   capture_output=True, check=True)
    best = float("inf")
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(args.repeat):
            best = min(best, study_process(args.campaign, Path(tmp) / f"s{i}", args.budget))
        table = pd.read_csv(Path(tmp) / "s0" / "study.csv")
    skipped = table.status.str.startswith("skipped")
    ran = table[~skipped & (table.status == "ok")]
    ratio = ran.measured_seconds / ran.predicted_seconds
    print(f"{args.campaign.name}: whole process {best:.1f} s (best of {args.repeat}); {len(table)} settings, "
          f"{int(skipped.sum())} skipped; settings measured in {table.measured_seconds.sum():.1f} s; "
          f"measured / predicted time {ratio.min():.2f} .. {ratio.max():.2f}")


if __name__ == "__main__":
    main()
