"""``seisframe plot RESULT collapse``: what is drawn is the FEMA P695 margin computed from the result
(seisframe.analysis.collapse_margin, itself checked against the P695 tables in tests/test_p695.py),
and the lognormals are scipy's: on a real adaptive IDA of a portal with IMK hinges under P-Delta, and
on a grid IDA (tests/test_p695.py's) where the records' own fit can be drawn. Also ``margin
--pushover``: μ_T read from a pushover result."""
import math
import warnings
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from scipy import stats

from campaigns import check_result, run_cli
from seisframe._errors import SeisframeWarning
from seisframe.analysis import collapse_intensities, collapse_margin, mce_demand
from seisframe.plots import Choice, PlotOptions
from seisframe.plots._api import draw
from seisframe.records import STANDARD_GRAVITY

ROOT = Path(__file__).resolve().parents[1]
FAR_FIELD = ROOT / "data" / "records" / "fema-p695-far-field"
TARGET = ROOT / "data" / "spectra" / "asce7-dmax.csv"
RECORDS = ("RSN953_NORTHR_MUL009", "RSN1111_KOBE_NIS000", "RSN1602_DUZCE_BOL000", "RSN1148_KOCAELI_ARC000",
           "RSN1244_CHICHI_CHY101-E", "RSN1116_KOBE_SHI000")
PERIOD = 0.5

HINGED_IDA = """
title = "hinged portal, adaptive IDA"
[sections.col]
E = 2.05e11
A = 5.0e-3
I = 5.0e-5
rho = 7850.0
[hinge_laws.imk]
law = "imk"
yield_moment = 1.5e4
stiffness = 2.05e8
capping = 1.1
theta_p = 0.02
theta_pc = 0.08
residual = 0.1
[frame]
nodes = { A = [0.0, 0.0], B = [0.0, 3.0], C = [4.0, 3.0], D = [4.0, 0.0] }
members = [
  { from = "A", to = "B", section = "col", elements = 2, plastic_hinges = { start = "imk" } },
  { from = "B", to = "C", section = "col", elements = 2, plastic_hinges = { start = "imk", end = "imk" } },
  { from = "C", to = "D", section = "col", elements = 2, plastic_hinges = { end = "imk" } },
]
supports = { A = "fixed", D = "fixed" }
masses = { B = 1.0e4, C = 1.0e4 }
loads = { B = [0.0, -5.0e5], C = [0.0, -5.0e5] }
gravity = 9.81
[damping]
zeta = [0.05]
modes = [1]
""" + "".join(f'[[records]]\nname = "{n}"\nfile = "{(FAR_FIELD / f"{n}.AT2").as_posix()}"\n' for n in RECORDS) + f"""
[scale]
ida = {{ measure = "sa", period = {PERIOD}, start = 1.0, step = 2.0, precision = 0.05, max_runs = 10 }}
target = "{TARGET.as_posix()}"
[analysis]
formulation = "pdelta"
dt = 0.01
duration = 15.0
collapse = {{ drift = 0.10 }}
[output]
nodes = ["B", "C"]
quantities = ["displacement"]
drifts = [["B", "A"], ["C", "D"]]
histories = false
"""


@pytest.fixture(scope="module")
def hinged(tmp_path_factory):
    """A seconds-long adaptive IDA of a portal with IMK hinges at its column bases and beam ends."""
    folder = tmp_path_factory.mktemp("collapse")
    (folder / "ida.toml").write_text(HINGED_IDA)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SeisframeWarning)
        done = run_cli("run", folder / "ida.toml", "-q", "-o", folder / "ida.nc")
    assert done.exit_code == 0, done.output
    check_result(folder / "ida.nc")
    return folder / "ida.nc"


def lines_of(fig):
    return {ln.get_gid(): ln for ln in fig.axes[0].lines}


def test_the_collapse_fragility_draws_the_margin(hinged):
    ds = xr.load_dataset(hinged)
    stored = ds.collapse_intensity.isel(variant=0, damping=0).values
    assert np.isfinite(stored).sum() >= 4  # the records collapse: a real IDA, some may be censored
    fig = draw(ds, "collapse", PlotOptions(ductility=3.0, quality="B,B,C"), "ida.nc")
    drawn = lines_of(fig)
    m = collapse_margin(collapse_intensities(ds, variant=0, damping=0.05), mce_demand(ds, PERIOD), period=PERIOD,
                        ductility=3.0, quality="B,B,C", sdc="Dmax")
    # the records: each at its rank over all the records
    collapsed = np.sort(stored[np.isfinite(stored)])
    np.testing.assert_array_equal(drawn["collapse_intensities"].get_xdata(), collapsed)
    np.testing.assert_allclose(drawn["collapse_intensities"].get_ydata(), np.arange(1, collapsed.size + 1) / stored.size)
    # P695's lognormal: median the records' sample median (censored above all), β_TOT; and its SSF shift
    assert m.median == np.median(np.where(np.isfinite(stored), stored, np.inf))
    x = drawn["p695"].get_xdata()
    np.testing.assert_allclose(drawn["p695"].get_ydata(), stats.lognorm(s=m.beta_total, scale=m.median).cdf(x),
                               rtol=1e-12, atol=1e-15)
    shifted = stats.lognorm(s=m.beta_total, scale=m.ssf * m.median).cdf(drawn["p695_adjusted"].get_xdata())
    np.testing.assert_allclose(drawn["p695_adjusted"].get_ydata(), shifted, rtol=1e-12, atol=1e-15)
    assert m.beta_total == pytest.approx(round(math.sqrt(0.4 ** 2 + 0.2 ** 2 + 0.2 ** 2 + 0.35 ** 2) / 0.025) * 0.025)
    # S_MT: 1.5 × the design spectrum at T (the plateau S_DS = 1.0 g at 0.5 s), the probability of collapse there
    assert drawn["smt"].get_xdata()[0] == pytest.approx(1.5 * STANDARD_GRAVITY, rel=1e-5)
    point = drawn["collapse_probability"].get_xydata()[0]
    assert point[0] == m.smt and point[1] == pytest.approx(stats.norm.cdf(-math.log(m.acmr) / m.beta_total), rel=1e-12)
    assert point[1] == pytest.approx(shifted[np.argmin(np.abs(drawn["p695_adjusted"].get_xdata() - m.smt))], abs=0.01)
    text = [t for t in fig.axes[0].texts if t.get_gid() == "margin"][0].get_text()
    for value in (m.cmr, m.acmr, m.acmr10, m.acmr20):
        assert f"{value:.3g}" in text
    assert f"ACMR20% {m.acmr20:.3g}: {'pass' if m.passes20 else 'fail'}" in text
    own = m.record_to_record  # censored at each record's highest intensity run: a fit of their own
    assert own is not None
    x = drawn["records_fit"].get_xdata()
    np.testing.assert_allclose(drawn["records_fit"].get_ydata(), stats.lognorm(s=own.beta, scale=own.median).cdf(x),
                               rtol=1e-12, atol=1e-15)


def test_in_g_every_intensity_is_over_standard_gravity(hinged):
    ds = xr.load_dataset(hinged)
    si = lines_of(draw(ds, "collapse", PlotOptions(ductility=3.0), "ida.nc"))
    g = lines_of(draw(ds, "collapse", PlotOptions(ductility=3.0, units="g"), "ida.nc"))
    for gid in ("collapse_intensities", "p695", "smt"):
        np.testing.assert_allclose(g[gid].get_xdata(), np.asarray(si[gid].get_xdata()) / STANDARD_GRAVITY, rtol=1e-12)


@pytest.fixture(scope="module")
def grid(tmp_path_factory):
    """tests/test_p695.py's linear grid IDA (two variants, five Sa levels, three records)."""
    from test_p695 import CAMPAIGN

    folder = tmp_path_factory.mktemp("grid")
    (folder / "ida.toml").write_text(CAMPAIGN)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SeisframeWarning)
        done = run_cli("run", folder / "ida.toml", "-q", "-o", folder / "ida.nc")
    assert done.exit_code == 0, done.output
    return folder / "ida.nc"


def test_a_grid_ida_with_a_drift_limit_draws_the_records_own_fit(grid):
    ds = xr.load_dataset(grid)
    limit = float(ds.peak_drift_ratio.max("drift").isel(variant=1, damping=0, scale=2).median())
    options = PlotOptions(ductility=2.0, smt=5.0, sdc="Dmin", drift_limit=limit, choice=Choice(variant=1))
    drawn = lines_of(draw(ds, "collapse", options, "ida.nc"))
    found = collapse_intensities(ds, drift_limit=limit, variant=1, damping=0.05)
    m = collapse_margin(found, 5.0, period=0.3, ductility=2.0, quality="B,B,B", sdc="Dmin")
    own = m.record_to_record
    assert own is not None and own.identified
    x = drawn["records_fit"].get_xdata()
    np.testing.assert_allclose(drawn["records_fit"].get_ydata(), stats.lognorm(s=own.beta, scale=own.median).cdf(x),
                               rtol=1e-12, atol=1e-15)
    assert drawn["smt"].get_xdata()[0] == 5.0
    assert "SSF 1.06" in drawn["p695_adjusted"].get_label()  # T = 0.3 s reads Table 7-1a's first row, μ_T = 2


def test_the_command_writes_the_figure_and_refuses_in_one_line(hinged, tmp_path):
    done = run_cli("plot", hinged, "collapse", "--ductility", 3, "-o", tmp_path / "c.png")
    assert done.exit_code == 0, done.output
    assert (tmp_path / "c.png").stat().st_size > 10_000
    for args, words in ((("--smt", 5.0), "--ductility: give μ_T"),
                        (("--ductility", 0.5), "ductility 0.5"),
                        (("--ductility", 3, "--quality", "B,Q,B"), "quality 'B,Q,B'"),
                        (("--pushover", tmp_path / "none.nc"), "none.nc: no such file"),
                        (("--ductility", 3, "--pushover", tmp_path / "none.nc"), "give one")):
        done = run_cli("plot", hinged, "collapse", *args, "-o", tmp_path / "bad.png")
        lines = done.output.strip().splitlines()
        assert done.exit_code == 1 and len(lines) == 1 and words in lines[0], done.output
    assert not (tmp_path / "bad.png").exists()


@pytest.fixture(scope="module")
def pushover(tmp_path_factory):
    """tests/test_pushover_properties.py's IMK column pushed past capping: μ_T known by hand."""
    from seisframe.campaign import run_campaign
    from seisframe.config import load_campaign
    from test_pushover_properties import column

    folder = tmp_path_factory.mktemp("push")
    (folder / "push.toml").write_text(column("imk", drift=0.08, steps=240))
    return run_campaign(load_campaign(folder / "push.toml"), folder / "push.nc").path


def test_margin_and_plot_read_the_ductility_of_a_pushover(hinged, pushover):
    mu = float(xr.load_dataset(pushover).period_based_ductility.item())
    done = run_cli("margin", hinged, "--period", PERIOD, "--target", "--pushover", pushover)
    assert done.exit_code == 0, done.output
    given = run_cli("margin", hinged, "--period", PERIOD, "--target", "--ductility", repr(mu))
    assert f"μ_T {mu:.4g} from push.nc" in done.output.splitlines()[0]
    assert done.output.splitlines()[1:] == given.output.splitlines()[1:]
    ds = xr.load_dataset(hinged)
    read = lines_of(draw(ds, "collapse", PlotOptions(pushover=pushover), "ida.nc"))
    same = lines_of(draw(ds, "collapse", PlotOptions(ductility=mu), "ida.nc"))
    np.testing.assert_array_equal(read["p695_adjusted"].get_ydata(), same["p695_adjusted"].get_ydata())
    refused = run_cli("margin", hinged, "--period", PERIOD, "--target", "--pushover", hinged)
    assert refused.exit_code == 1 and "not a pushover result" in refused.output
