"""The target spectrum of ``[scale] target``: read and checked, stored beside the scaling period,
drawn against the spectra of the scaled inputs, printed by ``check``; bad files are one line naming
``scale.target``, and a target changes no run."""
import re
import shutil
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from campaigns import PORTAL_FRAME, run_cli, stderr_lines
from seisframe.campaign import run_campaign
from seisframe.config import ImplausibleValueWarning, load_campaign
from seisframe.plots import Choice, PlotOptions, draw
from seisframe.plots._spectrum import GID_LEVEL, GID_MEDIAN, GID_PERIOD, GID_TARGET, record_gid
from seisframe.records import read_record

ROOT = Path(__file__).resolve().parents[1]
RECORDS = ROOT / "data" / "records" / "peer-classic"
ELCENTRO = RECORDS / "RSN6_IMPVALL.I_I-ELC180-hor1.AT2"
CORRALITOS = RECORDS / "RSN753_LOMAP_CLS000-hor1.AT2"
CHECK = ROOT.parent / "shared" / "checks" / "check_result.py"
G = 9.80665

# two variants, two records, 1 s of linear modal superposition: the fewest kernels and steps
CAMPAIGN = PORTAL_FRAME + f"""
[damping]
zeta = [0.02]
[[records]]
name = "elcentro"
file = "{ELCENTRO.as_posix()}"
[[records]]
name = "corralitos"
file = "{CORRALITOS.as_posix()}"
[scale]
sa = [1.0, 2.0]
#TARGET
[analysis]
formulation = "linear"
integrator = "modal"
initial = "undeformed"
dt = 0.01
duration = 1.0
[output]
path = "out.nc"
"""

# a power law Sa = 2 / T m/s^2 (log-log interpolation is exact on it) over 0.02-5 s, and an irregular one
POWER_LAW = "# Sa = 2/T\nperiod,sa\n" + "".join(f"{t!r},{2.0 / t!r}\n" for t in (0.02, 0.1, 0.35, 1.0, 5.0))
IRREGULAR = "period (s), sa (m/s^2)\n0.05, 3.5\n0.2, 9.25\n0.61, 7.0\n1.7, 1.125\n4.0, 0.3\n"


def write_campaign(folder, target_text=None, target_lines='target = "target.csv"', scale=None):
    """The campaign in `folder`, with a target file of `target_text` (none: no [scale] target)."""
    text = CAMPAIGN
    if target_text is not None:
        (folder / "target.csv").write_text(target_text)
        text = text.replace("#TARGET", target_lines)
    if scale is not None:
        text = text.replace("sa = [1.0, 2.0]", scale)
    path = folder / "campaign.toml"
    path.write_text(text)
    return path


def run_to(path, output):
    report = run_campaign(load_campaign(path), output)
    return report, xr.load_dataset(report.path)


def file_table(path):
    """The file's numbers, by numpy: comment and blank lines, then a header row, left out."""
    rows = [line for line in Path(path).read_text().splitlines() if line.strip() and not line.startswith("#")]
    if not rows[0].split(",")[0].strip()[:1].isdigit():
        rows = rows[1:]
    return np.loadtxt(rows, delimiter=",", ndmin=2)


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    """The same campaign without a target, with one added (resumed onto the same result), with a
    target over Sa(T) at an explicit period, and scaled to PGA with a target."""
    out = {}
    plain = tmp_path_factory.mktemp("plain")
    out["plain_report"], out["plain"] = run_to(write_campaign(plain), plain / "out.nc")
    out["plain_path"] = Path(shutil.copy(plain / "out.nc", plain / "plain.nc"))
    write_campaign(plain, POWER_LAW)
    out["resumed_report"], out["target"] = run_to(plain / "campaign.toml", plain / "out.nc")
    out["target_path"], out["target_file"] = plain / "out.nc", plain / "target.csv"
    fixed = tmp_path_factory.mktemp("fixed")
    path = write_campaign(fixed, IRREGULAR, scale="sa = [1.0, 2.0]\nperiod = 0.3")
    _, out["fixed"] = run_to(path, fixed / "out.nc")
    out["fixed_file"] = fixed / "target.csv"
    pga = tmp_path_factory.mktemp("pga")
    _, out["pga"] = run_to(write_campaign(pga, IRREGULAR, scale="pga = [1.5]"), pga / "out.nc")
    return out


def test_stored_target_equals_the_file(results):
    for name, file in (("target", "target_file"), ("fixed", "fixed_file"), ("pga", "fixed_file")):
        ds, table = results[name], file_table(results[file])
        np.testing.assert_array_equal(ds.target_period.values, table[:, 0])
        np.testing.assert_array_equal(ds.target_spectrum.values, table[:, 1])
        assert ds.target_spectrum.dims == ("target_period",)
        assert ds.target_spectrum.attrs["units"] == "m/s^2" and ds.target_period.attrs["units"] == "s"
        assert ds.target_spectrum.attrs["long_name"] and ds.target_spectrum.attrs["file"] == "target.csv"
    assert "target_spectrum" not in results["plain"] and "target_period" not in results["plain"].coords


def test_scaling_period_is_stored_and_the_inputs_reach_the_scale_there(results):
    """scale_period: T1 by default (1 / the first stored frequency), [scale] period where given;
    absent for a PGA scale. At it the 5 % Sa of each scaled input, by scipy's lsim of the SDOF, is the
    scale's value."""
    from scipy.signal import lsim

    ds = results["target"]
    np.testing.assert_allclose(ds.scale_period.values, 1.0 / ds.frequency.values[:, 0], rtol=1e-12)
    assert ds.scale_period.attrs["units"] == "s"
    np.testing.assert_array_equal(results["fixed"].scale_period.values, [0.3, 0.3])
    assert "scale_period" not in results["pga"]
    record = read_record(ELCENTRO)
    for iv, period in enumerate(ds.scale_period.values):
        omega = 2 * np.pi / period
        t = np.arange(record.acceleration.size) * record.dt
        _, u, _ = lsim(([-1.0], [1.0, 2 * 0.05 * omega, omega**2]), record.acceleration, t)
        achieved = ds.scale_factor.values[iv, :, 0] * omega**2 * np.abs(u).max()
        np.testing.assert_allclose(achieved, ds.scale.values, rtol=1e-9)


def test_target_at_the_scaling_period_is_the_closed_form(results):
    """On Sa = 2/T the log-log interpolation is exact; outside the target it is NaN."""
    ds = results["target"]
    np.testing.assert_allclose(ds.target_at_scale_period.values, 2.0 / ds.scale_period.values, rtol=1e-12)
    assert ds.target_at_scale_period.attrs["units"] == "m/s^2"
    # irregular target, T = 0.3 s between the rows 0.2 s and 0.61 s: a straight line in log-log
    t = np.log([0.2, 0.61])
    expected = np.exp(np.interp(np.log(0.3), t, np.log([9.25, 7.0])))
    np.testing.assert_allclose(results["fixed"].target_at_scale_period.values, expected, rtol=1e-12)


def test_a_target_changes_no_run(results):
    """Adding the target to a finished campaign keeps every run (same keys), and the numbers are the same."""
    plain, target = results["plain"], results["target"]
    assert results["resumed_report"].computed == 0 and results["resumed_report"].kept == results["plain_report"].computed
    np.testing.assert_array_equal(plain.run_key.values, target.run_key.values)
    np.testing.assert_array_equal(plain.scale_factor.values, target.scale_factor.values)
    np.testing.assert_array_equal(plain.peak_displacement.values, target.peak_displacement.values)
    np.testing.assert_array_equal(plain.displacement.values, target.displacement.values)


@pytest.mark.parametrize("name", ["plain_path", "target_path"])
def test_results_with_and_without_target_pass_check_result(results, name):
    done = subprocess.run([sys.executable, str(CHECK), str(results[name])], capture_output=True, text=True)
    assert done.returncode == 0, done.stdout


def _lines(fig):
    return {line.get_gid(): line for ax in fig.axes for line in ax.get_lines()}


def test_plot_draws_the_target_and_the_scaled_spectra(results):
    ds = results["target"]
    fig = draw(ds, "spectrum", PlotOptions(choice=Choice(variant=1, scale=2.0)), "out.nc")
    lines = _lines(fig)
    table = file_table(results["target_file"])
    np.testing.assert_array_equal(lines[GID_TARGET].get_xdata(), table[:, 0])
    np.testing.assert_array_equal(lines[GID_TARGET].get_ydata(), table[:, 1])
    keep = ds.period.values > 0
    scaled = []
    for j, record in enumerate(ds.record.values):
        expected = ds.spectrum.values[j, keep] * ds.scale_factor.values[1, 1, j]
        np.testing.assert_allclose(lines[record_gid(record)].get_ydata(), expected, rtol=1e-15)
        np.testing.assert_array_equal(lines[record_gid(record)].get_xdata(), ds.period.values[keep])
        scaled.append(expected)
    np.testing.assert_allclose(lines[GID_MEDIAN].get_ydata(), np.median(scaled, axis=0), rtol=1e-15)
    np.testing.assert_array_equal(lines[GID_PERIOD].get_xdata(), [ds.scale_period.values[1]] * 2)
    assert lines[GID_LEVEL].get_ydata()[0] == 2.0  # the scale's Sa on the mark
    multiple = 2.0 / (2.0 / ds.scale_period.values[1])  # the level over the target Sa = 2/T there
    assert f"{multiple:.3g} x the target" in lines[GID_LEVEL].get_label()
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert any("Sa scaling period" in label for label in labels) and "target (target.csv)" in labels


def test_plot_marks_the_given_period_and_for_pga_the_first_mode(results):
    fixed = _lines(draw(results["fixed"], "spectrum", PlotOptions(), "out.nc"))
    np.testing.assert_array_equal(fixed[GID_PERIOD].get_xdata(), [0.3, 0.3])
    pga = results["pga"]
    lines = _lines(draw(pga, "spectrum", PlotOptions(), "out.nc"))
    np.testing.assert_allclose(lines[GID_PERIOD].get_xdata(), [1.0 / pga.frequency.values[0, 0]] * 2, rtol=1e-12)
    assert GID_LEVEL not in lines
    plain = _lines(draw(results["plain"], "spectrum", PlotOptions(), "out.nc"))
    assert GID_TARGET not in plain and GID_PERIOD in plain


def test_plot_command_writes_the_figure(results, tmp_path):
    out = tmp_path / "spectrum.png"
    done = run_cli("plot", results["target_path"], "spectrum", "--variant", "1", "--scale", "2", "-o", out)
    assert done.exit_code == 0, done.output
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_check_prints_the_target_and_its_value_at_the_scaling_period(tmp_path):
    done = run_cli("check", write_campaign(tmp_path, POWER_LAW))
    assert done.exit_code == 0, done.output
    assert "target spectrum (scale.target): target.csv: 5 periods from 0.02 to 5 s" in done.stdout
    found = re.findall(r"scaling period T = (\S+) s: Sa (\S+) m/s\^2", done.stdout)
    assert len(found) == 2  # one a variant
    for period, sa in found:
        assert float(sa) == pytest.approx(2.0 / float(period), rel=1e-3)  # both printed to 4 digits


def test_header_units_and_time_factor(tmp_path):
    """No header, Sa in g, periods times [scale] time: what the campaign holds is SI on the inputs' time."""
    (tmp_path / "target.csv").write_text("0.1 0.5\n0.5; 1.0\n2.0\t0.25\n")
    text = CAMPAIGN.replace("#TARGET", 'target = "target.csv"\ntarget_units = "g"\ntime = 0.5')
    (tmp_path / "c.toml").write_text(text)
    target = load_campaign(tmp_path / "c.toml").target
    np.testing.assert_array_equal(target.period, np.array([0.1, 0.5, 2.0]) * 0.5)
    np.testing.assert_array_equal(target.sa, np.array([0.5, 1.0, 0.25]) * G)


def test_a_spreadsheet_csv_and_a_target_in_gal(tmp_path):
    """A byte-order mark before the header is read; Sa in gal read as m/s^2 warns, naming the slip."""
    (tmp_path / "target.csv").write_bytes("\ufeffperiod (s),sa (gal)\n0.1,250\n1.0,80\n".encode("utf-8"))
    text = CAMPAIGN.replace("#TARGET", 'target = "target.csv"\ntarget_units = "gal"')
    (tmp_path / "c.toml").write_text(text)
    cf, words = _target_warnings(lambda: load_campaign(tmp_path / "c.toml"))
    np.testing.assert_allclose(cf.target.sa, [2.5, 0.8], rtol=1e-15)
    assert words == []
    (tmp_path / "target.csv").write_text("period,sa\n0.1,250\n1.0,80\n")
    (tmp_path / "c.toml").write_text(CAMPAIGN.replace("#TARGET", 'target = "target.csv"'))
    _, words = _target_warnings(lambda: load_campaign(tmp_path / "c.toml"))
    assert len(words) == 1 and words[0].startswith("scale.target: target.csv reaches Sa = 250 m/s^2") \
        and 'target_units = "gal"' in words[0], words


def test_the_shipped_design_spectrum_is_asce7_dmax():
    """data/spectra/asce7-dmax.csv against ASCE 7-16 §11.4.6 written out here: SDS = 1.0 g, SD1 = 0.6 g,
    TL = 8 s; the shipped moment-frame IDA reads it (at prototype scale: time factor 1)."""
    table = file_table(ROOT / "data" / "spectra" / "asce7-dmax.csv")
    t, sa = table[:, 0], table[:, 1] / G
    sds, sd1, tl = 1.0, 0.6, 8.0
    t0, ts = 0.2 * sd1 / sds, sd1 / sds
    expected = [sds * (0.4 + 0.6 * p / t0) if p < t0 else sds if p <= ts else sd1 / p if p <= tl else sd1 * tl / p**2
                for p in t]
    np.testing.assert_allclose(sa, expected, rtol=1e-5)  # six digits in the file
    assert {0.12, 0.6, 8.0} <= set(t) and t[0] == 0.01 and t[-1] == 10.0
    cf = load_campaign(ROOT / "configs" / "moment-frame-ida.toml")
    np.testing.assert_array_equal(cf.target.period, t)


BAD = {
    "missing": (None, "no such file"),
    "not text": (b"\xff\xfe\x00\x81period", "not a text file"),
    "non-numeric": ("period,sa\n0.1,1.0\n0.5,lots\n", "'lots' is not a number"),
    "not finite": ("period,sa\n0.1,1.0\n0.5,nan\n", "'nan' is not finite"),
    "zero period": ("period,sa\n0.0,1.0\n0.5,2.0\n", "period 0 s is not positive"),
    "negative period": ("-0.1,1.0\n0.5,2.0\n", "period -0.1 s is not positive"),
    "non-increasing": ("period,sa\n0.1,1.0\n0.5,2.0\n0.5,1.5\n", "period 0.5 s does not increase"),
    "decreasing": ("period,sa\n0.1,1.0\n0.05,2.0\n", "period 0.05 s does not increase"),
    "negative sa": ("period,sa\n0.1,1.0\n0.5,-2.0\n", "sa -2 m/s2 is not positive"),
    "one row": ("period,sa\n0.1,1.0\n", "1 row(s)"),
    "empty": ("# nothing\n", "0 row(s)"),
    "three columns": ("period,sa\n0.1,1.0,3\n0.5,2.0\n", "3 columns"),
    "other header": ("T,Sa\n0.1,1.0\n0.5,2.0\n", "neither a header"),
    "header in g": ("period (s),sa (g)\n0.1,1.0\n0.5,2.0\n", "set target_units = \"g\""),
    "header in ms": ("period (ms),sa\n100,1.0\n500,2.0\n", "periods in 'ms'"),
}


@pytest.mark.parametrize("command", ["run", "check"])
@pytest.mark.parametrize("case", list(BAD))
def test_bad_target_is_one_line_naming_scale_target(tmp_path, case, command):
    content, fragment = BAD[case]
    write_campaign(tmp_path, "x")
    target = tmp_path / "target.csv"
    if content is None:
        target.unlink()
    elif isinstance(content, bytes):
        target.write_bytes(content)
    else:
        target.write_text(content)
    done = run_cli(command, tmp_path / "campaign.toml")
    assert done.exit_code == 1, done.output
    lines = stderr_lines(done.stderr)
    assert len(lines) == 1 and "Traceback" not in done.output, done.stderr
    assert "scale.target" in lines[0] and str(target) in lines[0] and fragment in lines[0], lines[0]
    assert not (tmp_path / "out.nc").exists()
    assert not list(tmp_path.glob("*.partial")) and not list(tmp_path.glob("*.tmp"))


@pytest.mark.parametrize("lines, fragment", [
    ('target = "target.csv"\ntarget_units = "furlongs"', "scale.target_units"),
    ('target_units = "g"', "give target too"),
])
def test_bad_target_keys_name_the_key(tmp_path, lines, fragment):
    write_campaign(tmp_path, POWER_LAW, target_lines=lines)
    done = run_cli("run", tmp_path / "campaign.toml")
    assert done.exit_code == 1 and fragment in done.stderr, done.stderr
    assert not (tmp_path / "out.nc").exists()


def test_varying_the_target_is_refused(tmp_path):
    path = write_campaign(tmp_path, POWER_LAW)
    (tmp_path / "other.csv").write_text(POWER_LAW)
    path.write_text(path.read_text().replace('"sections.steel.I" = [5.0e-5, 1.0e-4]',
                                             '"scale.target" = ["target.csv", "other.csv"]'))
    done = run_cli("check", path)
    assert done.exit_code == 1 and "variants: scale.target" in done.stderr, done.stderr


def _target_warnings(call):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        done = call()
    return done, [str(w.message) for w in caught if issubclass(w.category, ImplausibleValueWarning)]


def test_a_target_short_of_the_periods_warns(tmp_path):
    """The portal's first-mode periods are 0.065 and 0.091 s; a target from 1 to 5 s covers neither
    them nor (by default) the scaling period: one line, naming both variants."""
    path = write_campaign(tmp_path, "period,sa\n1.0,2.0\n5.0,0.4\n")
    done, words = _target_warnings(lambda: run_cli("check", path))
    assert done.exit_code == 0, done.output
    assert len(words) == 1, words
    assert words[0].startswith("scale.target: target.csv covers 1 to 5 s, not the scaling period (the first-mode "
                               "period) of variants 0, 1 (0.06458 to 0.09119 s)"), words[0]
    assert done.stdout.count("outside the target") == 2
    _, words = _target_warnings(lambda: run_campaign(load_campaign(path), tmp_path / "short.nc"))
    assert len(words) == 1 and "variants 0, 1" in words[0], words
    with xr.open_dataset(tmp_path / "short.nc") as ds:
        assert np.isnan(ds.target_at_scale_period.values).all()
    # a scaling period the target covers: only the first-mode periods are named
    path.write_text(path.read_text().replace("sa = [1.0, 2.0]", "sa = [1.0, 2.0]\nperiod = 2.0"))
    _, words = _target_warnings(lambda: run_cli("check", path))
    assert len(words) == 1 and "not the first-mode period of variants 0, 1" in words[0], words
    covered = write_campaign(tmp_path, POWER_LAW)
    _, words = _target_warnings(lambda: run_cli("check", covered))
    assert words == []
