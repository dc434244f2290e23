"""Shapes and animations mark the plastic hinges: filled where the hinge's plastic rotation
(``hinge_rotation``) has passed YIELD_ROTATION in absolute value by the time drawn, open where not.
The markers drawn are checked against the stored rotations themselves, time by time, and their
places against the drawn joints."""
import warnings
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from campaigns import run_text
from seisframe._errors import SeisframeWarning
from seisframe.plots import Choice, PlotOptions
from seisframe.plots._animate import _frames, animation_data
from seisframe.plots._api import draw
from seisframe.plots._hinges import HINGE_OFFSET, YIELD_ROTATION

ROOT = Path(__file__).resolve().parents[1]
ELCENTRO = ROOT / "data" / "records" / "peer-classic" / "RSN6_IMPVALL.I_I-ELC180-hor1.AT2"

PORTAL = f"""
[sections.col]
E = 2.05e11
A = 5.0e-3
I = 5.0e-5
rho = 7850.0
[hinge_laws.b]
law = "bilinear"
yield_moment = 1.5e4
stiffness = 2.05e8  # 10 x 6EI/L (with 100 x, modified Newton on the initial stiffness fails after yield)
hardening = 0.02
[frame]
nodes = {{ A = [0.0, 0.0], B = [0.0, 3.0], C = [4.0, 3.0], D = [4.0, 0.0] }}
members = [
  {{ from = "A", to = "B", section = "col", elements = 2, plastic_hinges = {{ start = "b" }} }},
  {{ from = "B", to = "C", section = "col", elements = 2, plastic_hinges = {{ start = "b", end = "b" }} }},
  {{ from = "C", to = "D", section = "col", elements = 2, plastic_hinges = {{ end = "b" }} }},
]
supports = {{ A = "fixed", D = "fixed" }}
masses = {{ B = 1.0e4, C = 1.0e4 }}
loads = {{ B = [0.0, -5.0e5], C = [0.0, -5.0e5] }}
[damping]
zeta = [0.05]
modes = [1]
[[records]]
name = "elcentro"
file = "{ELCENTRO.as_posix()}"
[scale]
sa = [0.5, 3.0]
period = 0.5
[analysis]
formulation = "pdelta"
dt = 0.01
duration = 3.0
[output]
nodes = ["A", "B", "C", "D"]
quantities = ["displacement"]
"""


@pytest.fixture(scope="module")
def result(tmp_path_factory):
    """The portal under El Centro at Sa(0.5 s) = 0.5 m/s^2 (elastic) and 3 m/s^2 (its hinges yield one
    after another)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SeisframeWarning)
        return xr.load_dataset(run_text(tmp_path_factory.mktemp("marks"), PORTAL, "portal"))


def yielded_by(ds, scale, k):
    """The hinges whose |plastic rotation| has passed the threshold at sample k or before, from the
    stored rotations."""
    rotation = ds.hinge_rotation.isel(variant=0, damping=0, record=0).sel(scale=scale).values[: k + 1]
    return {str(n) for n, r in zip(ds.plastic_hinge.values, np.abs(rotation).max(axis=0)) if r > YIELD_ROTATION}


def a_time_between(ds, scale):
    """A sample where some hinges have yielded and some not."""
    hinges = ds.sizes["plastic_hinge"]
    for k in range(ds.sizes["time"]):
        if 0 < len(yielded_by(ds, scale, k)) < hinges:
            return k
    raise AssertionError("no sample with some hinges yielded and some not")


def markers(ax, gid):
    return np.concatenate([ln.get_xydata().reshape(-1, 2) for ln in ax.lines if ln.get_gid() == gid] or [np.empty((0, 2))])


def joints_drawn(ds, scale, k, magnify):
    """Each hinge's joint (its member's start or end node) as drawn: reference + magnify × displacement."""
    u = ds.displacement.isel(variant=0, damping=0, record=0).sel(scale=scale).isel(time=k)
    out = {}
    for name in ds.plastic_hinge.values:
        member, end = str(name).rsplit(":", 1)
        node = member.split("-")[0 if end == "start" else 1]
        out[str(name)] = ds.node_position.sel(node=node).values + magnify * u.sel(node=node).values
    return out


def hinges_at(points, joints, size):
    """The hinges whose joint lies at the marker's offset (HINGE_OFFSET of the frame's size) from each point."""
    found = set()
    for p in points:
        near = [n for n, j in joints.items() if abs(np.hypot(*(p - j)) - HINGE_OFFSET * size) < 1e-9 * size]
        assert len(near) == 1, (p, near)
        found.add(near[0])
    return found


def test_the_shape_fills_exactly_the_hinges_that_have_yielded(result):
    ds = result
    assert ds.sizes["plastic_hinge"] == 4
    k = a_time_between(ds, 3.0)
    t = float(ds.time.values[k])
    for magnify in (1.0, 50.0):
        ax = draw(ds, "shape", PlotOptions(choice=Choice(scale=3.0), time=t, magnify=magnify), "portal.nc").axes[0]
        joints = joints_drawn(ds, 3.0, k, magnify)
        filled = hinges_at(markers(ax, "hinge_yielded"), joints, 4.0)
        empty = hinges_at(markers(ax, "hinge_elastic"), joints, 4.0)
        assert filled == yielded_by(ds, 3.0, k) and filled and empty
        assert filled | empty == set(joints) and not filled & empty
    labels = ax.get_legend_handles_labels()[1]
    assert any("yielded" in t for t in labels) and any("not yielded" in t for t in labels)


def test_several_times_each_marked_by_its_own_time(result):
    ds = result
    k = a_time_between(ds, 3.0)
    times = ds.time.values[[0, k, -1]]
    ax = draw(ds, "shape", PlotOptions(choice=Choice(scale=3.0), times=tuple(times), magnify=1.0), "portal.nc").axes[0]
    filled = [ln for ln in ax.lines if ln.get_gid() == "hinge_yielded"]
    empty = [ln for ln in ax.lines if ln.get_gid() == "hinge_elastic"]
    assert len(filled) == len(empty) == 3
    for line, i in zip(filled, [0, k, ds.sizes["time"] - 1]):
        assert hinges_at(line.get_xydata(), joints_drawn(ds, 3.0, i, 1.0), 4.0) == yielded_by(ds, 3.0, i)


def test_an_elastic_run_has_every_hinge_open(result):
    ds = result
    assert not yielded_by(ds, 0.5, ds.sizes["time"] - 1)
    ax = draw(ds, "shape", PlotOptions(choice=Choice(scale=0.5)), "portal.nc").axes[0]
    assert markers(ax, "hinge_yielded").size == 0 and len(markers(ax, "hinge_elastic")) == 4


def test_the_animation_fills_each_hinge_from_the_frame_it_yields_on(result):
    ds = result
    options = PlotOptions(choice=Choice(scale=3.0), magnify=1.0)
    a = animation_data(ds, options, every=5)
    fig, frames = _frames(ds, a, options, "portal.nc")
    full, empty = frames.hinge_markers
    seen = []
    for frame, t in enumerate(a.shape.times):
        frames.show(frame)
        k = int(np.argmin(np.abs(ds.time.values - t)))
        joints = joints_drawn(ds, 3.0, k, 1.0)
        filled = hinges_at(full.get_xydata(), joints, 4.0)
        assert filled == yielded_by(ds, 3.0, k), t
        assert hinges_at(empty.get_xydata(), joints, 4.0) == set(joints) - filled
        seen.append(len(filled))
    assert seen[0] == 0 and seen[-1] == 4 and 0 < max(n for n in seen if n < 4)  # they yield one after another


def test_a_frame_without_plastic_hinges_has_no_marks(tmp_path):
    text = PORTAL.replace(', plastic_hinges = { start = "b" }', "").replace(
        ', plastic_hinges = { start = "b", end = "b" }', "").replace(', plastic_hinges = { end = "b" }', "")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SeisframeWarning)
        ds = xr.load_dataset(run_text(tmp_path, text.replace("sa = [0.5, 3.0]", "sa = [0.5]"), "elastic"))
    ax = draw(ds, "shape", PlotOptions(), "elastic.nc").axes[0]
    assert not [ln for ln in ax.lines if str(ln.get_gid()).startswith("hinge_")]


@pytest.mark.parametrize("drift, yielded", [(0.005, False), (0.02, True)])
def test_a_pushover_shape_marks_its_last_step(tmp_path, drift, yielded):
    """The base hinge of the column of tests/test_pushover_properties.py yields at 1.02 % drift."""
    from seisframe.campaign import run_campaign
    from seisframe.config import load_campaign
    from test_pushover_properties import column

    (tmp_path / "push.toml").write_text(column("elastic-plastic", drift=drift, nodes='["A", "B"]'))
    ds = xr.load_dataset(run_campaign(load_campaign(tmp_path / "push.toml"), tmp_path / "push.nc").path)
    assert (np.abs(ds.hinge_rotation.values[0, -1, 0]) > YIELD_ROTATION) == yielded
    ax = draw(ds, "shape", PlotOptions(), "push.nc").axes[0]
    assert len(markers(ax, "hinge_yielded")) == int(yielded) and len(markers(ax, "hinge_elastic")) == int(not yielded)
