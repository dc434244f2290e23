"""Start-up: the command line and the campaign import no heavy optional module, and compiled kernels
are cached on disk by default, in their own folder per setting, shared safely by processes, or not at
all with SEISFRAME_NUMBA_CACHE=0. Each check runs in a fresh interpreter."""
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
HEAVY = ("scipy.signal", "scipy.stats", "scipy.interpolate", "scipy.integrate", "obspy", "matplotlib")

KERNEL = """
import json, numpy as np
from seisframe import _jit
from seisframe.solvers._linalg import to_band
out = np.zeros((2, 3))
to_band(np.diag([1.0, 2.0, 3.0]), 1, out)
assert out[0].tolist() == [1.0, 2.0, 3.0]
print(json.dumps({"cache": _jit.CACHE, "folder": str(_jit.CACHE_DIR) if _jit.CACHE_DIR else None,
                  "hits": sum(to_band.stats.cache_hits.values()), "misses": sum(to_band.stats.cache_misses.values())}))
"""


def environment(**settings):
    env = {k: v for k, v in os.environ.items()
           if not k.startswith("SEISFRAME_") and k not in ("NUMBA_CACHE_DIR", "NUMBA_DISABLE_JIT")}
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    env.update({k: str(v) for k, v in settings.items()})
    return env


def start(script, **settings):
    return subprocess.Popen([sys.executable, "-c", script], env=environment(**settings), cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def finish(process):
    out, err = process.communicate(timeout=300)
    assert process.returncode == 0, err
    return json.loads(out.strip().splitlines()[-1])


def run(script, **settings):
    return finish(start(script, **settings))


def test_cli_campaign_records_and_solvers_import_no_heavy_module():
    script = ("import json, sys, seisframe.cli, seisframe.campaign, seisframe.records, seisframe.solvers, "
              "seisframe.model; "
              f"print(json.dumps(sorted(m for m in {HEAVY!r} if m in sys.modules)))")
    assert run(script) == []


def test_kernels_are_cached_by_default_in_a_folder_concurrent_processes_share(tmp_path):
    both = [start(KERNEL, SEISFRAME_CACHE_DIR=tmp_path) for _ in range(2)]  # racing on an empty folder
    for result in map(finish, both):
        assert result["cache"] and Path(result["folder"]).is_relative_to(tmp_path)
        assert "-exact-" in Path(result["folder"]).name
    again = run(KERNEL, SEISFRAME_CACHE_DIR=tmp_path)
    assert (again["hits"], again["misses"]) == (1, 0)
    index = list(tmp_path.rglob("_linalg.to_band-*.nbi"))
    data = list(tmp_path.rglob("_linalg.to_band-*.nbc"))
    assert len(index) == 1 and len(data) == 1  # one key, one file: named by the key, not numbered
    assert not list(tmp_path.rglob("*.tmp.*"))


def test_fastmath_kernels_have_their_own_folder(tmp_path):
    exact = run(KERNEL, SEISFRAME_CACHE_DIR=tmp_path)
    fast = run(KERNEL, SEISFRAME_CACHE_DIR=tmp_path, SEISFRAME_FASTMATH=1)
    assert fast["misses"] == 1  # compiled: the exact code is not loaded
    assert "-fastmath-" in Path(fast["folder"]).name and fast["folder"] != exact["folder"]
    assert list(Path(fast["folder"]).rglob("*.nbi"))


def test_cache_off_writes_nothing(tmp_path):
    off = run(KERNEL, SEISFRAME_CACHE_DIR=tmp_path, SEISFRAME_NUMBA_CACHE=0)
    assert off == {"cache": False, "folder": None, "hits": 0, "misses": 1}
    assert not any(tmp_path.iterdir())


def test_cache_folder_follows_the_environment(tmp_path):
    script = "import json; from seisframe import _jit; print(json.dumps(str(_jit.cache_root())))"
    assert run(script, SEISFRAME_CACHE_DIR=tmp_path / "a") == str(tmp_path / "a")
    assert run(script, NUMBA_CACHE_DIR=tmp_path / "n") == str(tmp_path / "n" / "seisframe")
    if sys.platform.startswith("linux"):
        assert run(script, XDG_CACHE_HOME=tmp_path / "x") == str(tmp_path / "x" / "seisframe")


@pytest.mark.parametrize("n", [1, 2, 7, 500])
def test_intensity_integrals_are_scipys_to_the_bit(n):
    from scipy.integrate import cumulative_trapezoid

    from seisframe.records._intensity import _cumulative_trapezoid

    y = np.random.default_rng(n).normal(size=n)
    assert np.array_equal(_cumulative_trapezoid(y, 0.005), cumulative_trapezoid(y, dx=0.005, initial=0.0))
