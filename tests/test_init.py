"""``seisframe init`` writes a starting campaign that checks and runs from anywhere into a FORMATS.md
result; it never overwrites a file unasked. ``seisframe --version`` prints the packaging version."""
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest
import xarray as xr
from campaigns import run_cli

ROOT = Path(__file__).resolve().parents[1]
CHECK = ROOT.parent / "shared" / "checks" / "check_result.py"


def test_version_is_the_packaged_one():
    version = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["version"]
    done = run_cli("--version")
    assert done.exit_code == 0, done.output
    assert done.output == f"seisframe {version}\n"


def _shortened(path):
    """The written file at 0.5 s of its records and a step of 0.01 s, for a fast test."""
    text = path.read_text()
    short = text.replace("duration = 30.0 ", "duration = 0.5  ").replace("dt = 0.005 ", "dt = 0.01  ")
    assert short.count("duration = 0.5") == 1 and short.count("dt = 0.01") == 1, "init's step or duration moved"
    path.write_text(short)


def test_init_check_run_from_another_folder(tmp_path, monkeypatch):
    written = tmp_path / "study" / "my.toml"
    monkeypatch.chdir(tmp_path)
    done = run_cli("init", "study/my.toml")
    assert done.exit_code == 0, done.output
    campaign = tomllib.loads(written.read_text())
    assert [r["name"] for r in campaign["records"]] == ["elcentro-180", "corralitos-000"]
    for record in campaign["records"]:  # relative to the file's folder, as every path of the file
        assert not Path(record["file"]).is_absolute()
        assert (written.parent / record["file"]).resolve().is_file()
    _shortened(written)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    checked = run_cli("check", written)
    assert checked.exit_code == 0, checked.output
    assert "2 record(s)" in checked.output
    ran = run_cli("run", written, "--quiet")
    assert ran.exit_code == 0, ran.output
    out = written.parent / "my.nc"
    done = subprocess.run([sys.executable, str(CHECK), str(out)], capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr
    with xr.open_dataset(out) as ds:
        assert list(ds.record.values) == ["elcentro-180", "corralitos-000"]
        assert (ds.status.values == "ok").all()
        assert ds.sizes["time"] == 51  # 0.5 s at 0.01 s, and the initial state


def test_init_refuses_to_overwrite_without_force(tmp_path):
    target = tmp_path / "mine.toml"
    target.write_text("# my own campaign\n")
    done = run_cli("init", target)
    assert done.exit_code != 0
    assert done.output.strip().count("\n") == 0 and "--force" in done.output and str(target) in done.output
    assert target.read_text() == "# my own campaign\n"
    forced = run_cli("init", target, "--force")
    assert forced.exit_code == 0, forced.output
    assert "[[records]]" in target.read_text()


def test_init_default_name(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    done = run_cli("init")
    assert done.exit_code == 0, done.output
    text = (tmp_path / "campaign.toml").read_text()
    assert tomllib.loads(text)["output"]["path"] == "campaign.nc"


def test_the_varied_inertia_is_the_beam_s_alone(tmp_path):
    """The file says it varies the beam's inertia: the varied section is the horizontal member's only."""
    target = tmp_path / "c.toml"
    assert run_cli("init", target).exit_code == 0
    campaign = tomllib.loads(target.read_text())
    assert "the beam's inertia" in target.read_text()
    [varied] = campaign["variants"]
    section = varied.split(".")[1]
    assert varied == f"sections.{section}.I"
    nodes = campaign["frame"]["nodes"]
    users = [m for m in campaign["frame"]["members"] if m["section"] == section]
    assert len(users) == 1 and nodes[users[0]["from"]][1] == nodes[users[0]["to"]][1]  # the beam: horizontal
    others = {m["section"] for m in campaign["frame"]["members"]} - {section}
    assert others and all(nodes[m["from"]][0] == nodes[m["to"]][0] for m in campaign["frame"]["members"]
                          if m["section"] in others)  # the columns: vertical, their own section


def test_the_commented_hinge_example_is_a_plausible_campaign(tmp_path):
    """Uncommented, and named on column A-B's `from` end as its comment says, the hinge example makes
    a valid campaign that raises no implausible-value warning, and its 6EI/L is the column's."""
    import warnings

    from seisframe.config import ImplausibleValueWarning, load_campaign

    target = tmp_path / "c.toml"
    assert run_cli("init", target).exit_code == 0
    lines = target.read_text().splitlines()
    first = lines.index(next(line for line in lines if line.startswith("# [hinge_laws.base]")))
    example = [line[2:] for line in lines[first:first + 5]]
    assert example[0].startswith("[hinge_laws.base]") and example[-1].startswith("hardening")
    text = "\n".join(lines[:first] + example + lines[first + 5:]) + "\n"
    column = '{ from = "A", to = "B", section = "column", elements = 4 }'
    assert column in text
    text = text.replace(column, column[:-2] + ', plastic_hinges = { start = "base" } }')
    target.write_text(text)
    with warnings.catch_warnings():
        warnings.simplefilter("error", ImplausibleValueWarning)
        cf = load_campaign(target)
    law, section = cf.campaign.hinge_laws["base"], cf.campaign.sections["column"]
    member = 6 * section.E * section.I / 3.0
    assert f"6EI/L = {member:.3g}".replace("e+0", "e") in text and law.stiffness == pytest.approx(10 * member)
    assert cf.campaign.frame.members[0].plastic_hinges.start == "base"
