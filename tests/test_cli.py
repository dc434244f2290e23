"""The command line: a campaign runs into a FORMATS.md dataset; every user mistake is one clear line."""
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from campaigns import PORTAL_FRAME, run_cli, stderr_lines

ROOT = Path(__file__).resolve().parents[1]
CHECK = ROOT.parent / "shared" / "checks" / "check_result.py"
RECORD = ROOT / "data" / "records" / "peer-classic" / "RSN6_IMPVALL.I_I-ELC180-hor1.AT2"

PORTAL = PORTAL_FRAME + f"""
[damping]
zeta = [0.02, 0.05]
[[records]]
name = "elcentro"
file = "{RECORD.as_posix()}"
[scale]
pga = [1.0, 2.0]
[analysis]
integrator = "newmark"
dt = 0.01
duration = 3.0  # El Centro peaks at 2.18 s
[output]
path = "out.nc"
quantities = ["displacement", "velocity", "acceleration", "reaction"]
"""


def without_records(text, analysis):
    """The campaign with no [[records]] and [scale], and another [analysis] table."""
    head, rest = text.split("[[records]]")
    tail = rest.split("[output]")[1]
    return head + "[analysis]\n" + analysis + "\n[output]" + tail


def write(tmp_path, text, name="campaign.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def check_result(path, kind=None):
    cmd = [sys.executable, str(CHECK), str(path)] + (["--type", kind] if kind else [])
    done = subprocess.run(cmd, capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr


def test_run_writes_the_dataset_of_formats(tmp_path):
    campaign = write(tmp_path, PORTAL)
    result = run_cli("run", campaign)
    assert result.exit_code == 0, result.output
    out = tmp_path / "out.nc"
    check_result(out)
    with xr.open_dataset(out) as ds:
        assert dict(ds.sizes) == {"variant": 2, "damping": 2, "scale": 2, "record": 1, "time": 301, "node": 4,
                                  "axis": 2, "support": 2, "mode": 6, "period": 100,
                                  "mesh_node": 7, "element": 6, "element_end": 2, "member": 3, "hinge": 0}
        assert list(ds["sections.steel.I"].values) == [5.0e-5, 1.0e-4]
        assert ds["scale"].attrs["kind"] == "pga"
        assert (ds.status.values == "ok").all()
        # the scaled input reaches its target PGA
        np.testing.assert_allclose(np.abs(ds.ground_acceleration).max("time").values[:, 0], [1.0, 2.0], rtol=1e-12)
        # the stiffer variant has the higher first frequency, and the damping ratio is 2 % at mode 1
        f = ds.frequency.values
        assert f[1, 0] > f[0, 0]
        # (the fit and the ratios against a free decay and the damped eigenvalues: tests/test_damping.py)
        np.testing.assert_allclose(ds.damping_ratio.values[:, 0, :2], 0.02, rtol=1e-3)
        assert ds.damping_ratio.attrs["units"] == "1"
        assert "campaign" in ds.attrs and ds.attrs["formulation"] == "ancf"


def test_output_option_and_no_records(tmp_path):
    text = without_records(PORTAL, 'dt = 0.01\nduration = 0.5\ninitial = "undeformed"')
    campaign = write(tmp_path, text)
    out = tmp_path / "free.nc"
    result = run_cli("run", campaign, "-o", out)
    assert result.exit_code == 0, result.output
    check_result(out)
    with xr.open_dataset(out) as ds:
        assert "record" not in ds.dims and "scale" not in ds.dims
        # released undeformed under gravity: the beam sags
        assert ds.displacement.sel(node="C", axis="y").min() < 0


@pytest.mark.parametrize("kind", ["static", "modal"])
def test_static_and_modal(tmp_path, kind):
    text = without_records(PORTAL, f'type = "{kind}"')
    campaign = write(tmp_path, text)
    result = run_cli("run", campaign)
    assert result.exit_code == 0, result.output
    check_result(tmp_path / "out.nc", kind)


def test_check_prints_the_model(tmp_path):
    result = run_cli("check", write(tmp_path, PORTAL))
    assert result.exit_code == 0, result.output
    assert "elements 6" in result.output
    assert "frequencies (Hz)" in result.output
    assert "critical central-difference step" in result.output
    assert "record elcentro: 5372 points of 0.01 s, PGA 2.754 m/s^2" in result.output


def _mutate(old, new):
    assert old in PORTAL, old
    return PORTAL.replace(old, new)


MISTAKES = {
    "unknown node": (_mutate('{ from = "A", to = "B"', '{ from = "A", to = "X"'), "frame.members[0].to: unknown node 'X'"),
    "unknown section": (_mutate('to = "C", section = "steel"', 'to = "C", section = "beam"'),
                        "frame.members[1].section: unknown section 'beam'"),
    "zero-length member": (_mutate("D = [4.0, 0.0] }", "D = [4.0, 0.0], E = [4.0, 3.0] }").replace(
        '{ from = "C", to = "D"', '{ from = "C", to = "E"'), "frame.nodes: C and E are at the same position"),
    "member to itself": (_mutate('{ from = "A", to = "B"', '{ from = "A", to = "A"'), "frame.members[0]: member A-A has zero length"),
    "negative E": (_mutate("E = 2.05e11", "E = -2.05e11"), "sections.steel.E"),
    "zero rho": (_mutate("rho = 7850.0", "rho = 0.0"), "sections.steel.rho"),
    "duplicate node": (_mutate("D = [4.0, 0.0] }", "D = [4.0, 0.0], A = [1.0, 1.0] }"), "not valid TOML"),
    "unknown integrator": (_mutate('integrator = "newmark"', 'integrator = "runge-kutta"'), "analysis.integrator"),
    "unknown key": (_mutate("[analysis]", "[analysis]\nstep = 0.1"), "analysis.step: unknown key"),
    "unknown support": (_mutate('D = "pinned"', 'D = "clamped"'), "frame.supports.D"),
    "support at unknown node": (_mutate('D = "pinned"', 'Z = "pinned"'), "frame.supports: unknown node 'Z'"),
    "missing record file": (_mutate(RECORD.as_posix(), "nowhere.AT2"), "nowhere.AT2"),
    "bad variant path": (_mutate('"sections.steel.I"', '"sections.steel.J"'), "variants: 'sections.steel.J'"),
    "mechanism under static": (_mutate('supports = { A = "fixed", D = "pinned" }',
                                       'supports = { A = "pinned", D = "pinned" }\nhinges = ["B", "C"]'), "mechanism"),
    "explicit above the critical step": (_mutate('integrator = "newmark"', 'integrator = "central-difference"'),
                                         "critical central-difference step"),
    "a step that cannot resample a record": (_mutate("dt = 0.01\nduration", "dt = 60.0\nduration = 120.0\n#"),
                                             "record 'elcentro': a step of 60 s cannot resample it"),
    "modal on ancf": (_mutate('integrator = "newmark"', 'integrator = "modal"'), "needs formulation = 'linear'"),
}


@pytest.mark.parametrize("name", list(MISTAKES))
def test_a_mistake_is_one_clear_line(tmp_path, name):
    text, expected = MISTAKES[name]
    campaign = write(tmp_path, text)
    good = tmp_path / "out.nc"
    good.write_bytes(b"a good result from before")
    result = run_cli("run", campaign)
    assert result.exit_code == 1
    lines = stderr_lines(result.stderr)
    assert len(lines) == 1, result.stderr
    assert expected in lines[0]
    assert "Traceback" not in result.output
    assert good.read_bytes() == b"a good result from before"
    assert not list(tmp_path.glob("*.tmp"))


def test_missing_campaign_file(tmp_path):
    result = run_cli("check", tmp_path / "absent.toml")
    assert result.exit_code == 1
    assert "absent.toml" in result.stderr


def test_console_script_runs():
    done = subprocess.run([sys.executable, "-m", "seisframe", "--help"], capture_output=True, text=True)
    assert done.returncode == 0 and "run" in done.stdout


def test_a_column_that_buckles_under_its_load(tmp_path):
    """Euler load of a cantilever column: π²EI/(4L²) = 2.8 MN for this one; 5 MN on top buckles it."""
    text = PORTAL.split("[frame]")[0] + """[frame]
nodes = { A = [0.0, 0.0], B = [0.0, 3.0] }
members = [{ from = "A", to = "B", section = "steel", elements = 4 }]
supports = { A = "fixed" }
loads = { B = [0.0, -5.0e6] }
[analysis]
type = "modal"
formulation = "ancf"
"""
    result = run_cli("run", write(tmp_path, text))
    assert result.exit_code == 1
    assert "the initial state is unstable" in result.stderr
    # below the Euler load the same column is stable, and softer than unloaded (geometric stiffness)
    result = run_cli("run", write(tmp_path, text.replace("-5.0e6", "-2.0e6")))
    assert result.exit_code == 0, result.output


def test_run_resumes_and_cleans_its_checkpoint(tmp_path):
    campaign = write(tmp_path, PORTAL)
    folder = tmp_path / "out.nc.partial"
    assert run_cli("run", campaign).exit_code == 0
    assert not folder.exists()
    with xr.open_dataset(tmp_path / "out.nc") as ds:
        first = ds.displacement.values
    # run again: every run is found finished in the result, none is redone; an empty checkpoint
    # folder (as after a stop before the first batch) is used, then removed
    folder.mkdir()
    result = run_cli("run", campaign)
    assert result.exit_code == 0 and not folder.exists()
    assert "0 run now, 8 kept" in result.stdout
    with xr.open_dataset(tmp_path / "out.nc") as ds:
        np.testing.assert_array_equal(ds.displacement.values, first)


def test_summary_reads_results(tmp_path):
    campaign = write(tmp_path, PORTAL)
    assert run_cli("run", campaign).exit_code == 0
    result = run_cli("summary", tmp_path / "out.nc")
    assert result.exit_code == 0, result.output
    assert "runs: 8 ok" in result.output
    assert "median over the records of peak_displacement (m)" in result.output
    with xr.open_dataset(tmp_path / "out.nc") as ds:
        peak = float(ds.peak_displacement.sel(node="C", axis="x").median("record")[0, 0, 0])
    assert f"{peak:.4g}" in result.output
    for kind in ("static", "modal"):
        write(tmp_path, without_records(PORTAL, f'type = "{kind}"'), f"{kind}.toml")
        assert run_cli("run", tmp_path / f"{kind}.toml", "-o", tmp_path / f"{kind}.nc").exit_code == 0
        assert run_cli("summary", tmp_path / f"{kind}.nc").exit_code == 0


@pytest.mark.parametrize("name, expected", [("absent.nc", "no such file"), ("campaign.toml", "not a readable netCDF")])
def test_summary_of_something_else_is_one_line(tmp_path, name, expected):
    write(tmp_path, PORTAL)
    result = run_cli("summary", tmp_path / name)
    assert result.exit_code == 1
    assert expected in result.stderr and len(stderr_lines(result.stderr)) == 1


def test_the_result_is_an_ordinary_file(tmp_path):
    """Written through a private temporary file, the result still gets the usual permissions (umask)."""
    import os

    campaign = write(tmp_path, without_records(PORTAL, 'type = "modal"'))
    assert run_cli("run", campaign).exit_code == 0
    mask = os.umask(0)
    os.umask(mask)
    assert (tmp_path / "out.nc").stat().st_mode & 0o777 == 0o666 & ~mask
