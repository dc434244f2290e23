"""Start-up: whole `seisframe check` and `seisframe run` processes, cold and warm kernel cache, against
the bare interpreter importing seisframe's fixed dependencies, all in the same run.

    python benchmarks/bench_startup.py [--repeat 5] [--duration 2.0]

Every figure is the wall clock of a whole process (``python -m seisframe ...`` from this checkout,
started with `subprocess`), the best of ``--repeat`` (cold ones: one each, they compile):

- floor: ``python -c "import numpy, xarray, numba"``, what any process of this tool pays;
- ``seisframe check configs/portal.toml``: with an empty cache folder (cold: the kernels compile and
  are saved), then warm (loaded from it), and with the cache off (``SEISFRAME_NUMBA_CACHE=0``);
- ``seisframe run`` of a small campaign: the shipped portal (2 variants × 3 ζ × 3 PGAs × 2 records = 36
  `ancf` Newmark runs) cut to ``--duration`` seconds, written to a temporary folder with absolute
  record paths: first with an empty cache folder, then warm.

Each kind gets its own empty cache folder (``SEISFRAME_CACHE_DIR``) in a temporary folder, so the
user's cache is neither used nor touched. ``PYTHONDONTWRITEBYTECODE`` is removed from the children's
environment (a user's Python keeps its bytecode); the first child writes seisframe's ``__pycache__``.
Prints seconds and the ratio to the floor.
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PORTAL = ROOT / "configs" / "portal.toml"
FLOOR = "import numpy, xarray, numba"


def environment(cache, **extra):
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONDONTWRITEBYTECODE", "SEISFRAME_NUMBA_CACHE")}
    env.update(SEISFRAME_CACHE_DIR=str(cache), PYTHONPATH=str(ROOT) + os.pathsep + env.get("PYTHONPATH", ""))
    env.update(extra)
    return env


def wall(command, env, repeat=1, before=None):
    """Best wall-clock seconds of `repeat` runs of `command` (each preceded by `before()`)."""
    best = float("inf")
    for _ in range(repeat):
        if before is not None:
            before()
        start = time.perf_counter()
        done = subprocess.run(command, env=env, cwd=ROOT, capture_output=True, text=True)
        elapsed = time.perf_counter() - start
        if done.returncode != 0:
            raise SystemExit(f"{' '.join(map(str, command))} failed:\n{done.stdout}\n{done.stderr}")
        best = min(best, elapsed)
    return best


def small_campaign(folder, duration):
    """The portal of configs/ cut to `duration` s, its records by absolute path, its output in `folder`."""
    text = PORTAL.read_text()
    text = re.sub(r"(?m)^duration = .*$", f"duration = {duration}", text)
    text = re.sub(r'(?m)^file = "\.\./', f'file = "{ROOT.as_posix()}/', text)
    text = re.sub(r'(?m)^path = ".*"$', f'path = "{(folder / "small.nc").as_posix()}"', text)
    path = folder / "small.toml"
    path.write_text(text)
    return path, folder / "small.nc"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5, help="warm runs and floor runs (best of)")
    parser.add_argument("--duration", type=float, default=2.0, help="seconds of the small campaign's runs")
    args = parser.parse_args()
    python = sys.executable
    with tempfile.TemporaryDirectory(prefix="seisframe-startup-") as tmp:
        tmp = Path(tmp)
        campaign, output = small_campaign(tmp, args.duration)
        check = [python, "-m", "seisframe", "check", str(PORTAL)]
        run = [python, "-m", "seisframe", "run", str(campaign), "-q"]

        def fresh_output():
            output.unlink(missing_ok=True)

        floor_env = environment(tmp / "unused")
        floor = wall([python, "-c", FLOOR], floor_env, args.repeat)
        rows = []
        env = environment(tmp / "cache-check")
        rows.append(("check, cold (empty cache folder)", wall(check, env)))
        rows.append(("check, warm", wall(check, env, args.repeat)))
        rows.append(("check, cache off (SEISFRAME_NUMBA_CACHE=0)",
                     wall(check, environment(tmp / "cache-off", SEISFRAME_NUMBA_CACHE="0"))))
        env = environment(tmp / "cache-run")
        rows.append((f"run of {campaign.name} ({args.duration:g} s runs), cold", wall(run, env, before=fresh_output)))
        rows.append(("run, warm (second and later runs)", wall(run, env, args.repeat, before=fresh_output)))
        floor = min(floor, wall([python, "-c", FLOOR], floor_env, args.repeat))  # again, after the load

    print(f"python {sys.version.split()[0]}, {os.cpu_count()} cores; best of {args.repeat} (cold: one)")
    floor_label = f"floor: python -c {FLOOR!r}"
    width = max(len(label) for label, _ in rows + [(floor_label, 0)]) + 2
    print(f"{floor_label:<{width}} {floor:7.2f} s   1.0x")
    for label, seconds in rows:
        print(f"{label:<{width}} {seconds:7.2f} s  {seconds / floor:4.1f}x")


if __name__ == "__main__":
    main()
