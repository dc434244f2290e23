"""Bad input that used to pass: NaN and infinity anywhere in a campaign file, nodes and sections with
numeric names under [variants], values of the right type in the wrong units, frames too large for
the dense solver. A refusal is one line naming the key, exit 1, and nothing left behind; an
implausible value is one warning line naming the value and the likely slip."""
import subprocess
import sys
import time
import warnings
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from seisframe import SeisframeError
from seisframe.config import FrameSpec, ImplausibleValueWarning, Section, load_campaign
from seisframe.model import MAX_COORDINATES, build_model, coordinate_count
from seisframe.records import UNITS, read_record

from campaigns import PORTAL_FRAME, run_cli, stderr_lines

ROOT = Path(__file__).resolve().parents[1]
RECORD = ROOT / "data" / "records" / "peer-classic" / "RSN6_IMPVALL.I_I-ELC180-hor1.AT2"

PORTAL = PORTAL_FRAME + f"""
[damping]
zeta = [0.02]
[[records]]
name = "elcentro"
file = "{RECORD.as_posix()}"
[scale]
pga = [1.0]
[analysis]
dt = 0.01
duration = 1.0
[output]
path = "out.nc"
"""


def _mutate(old, new, text=PORTAL):
    assert old in text, old
    return text.replace(old, new, 1)


def write(tmp_path, text, name="campaign.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def assert_refused(tmp_path, text, key, *fragments, command="run"):
    """`seisframe run` exits 1 with one line on stderr naming the key, and leaves no result, no
    `.partial` checkpoint folder, no temporary file."""
    result = run_cli(command, write(tmp_path, text))
    assert result.exit_code == 1, result.output
    lines = stderr_lines(result.stderr)
    assert len(lines) == 1, result.stderr
    assert key in lines[0] and "Traceback" not in result.output, lines[0]
    for fragment in fragments:
        assert fragment in lines[0], lines[0]
    assert not (tmp_path / "out.nc").exists()
    assert not list(tmp_path.glob("*.partial")) and not list(tmp_path.glob("*.tmp"))
    return lines[0]


# ----------------------------------------------------------------------------- NaN and infinity

NOT_FINITE = {
    "zeta": (("zeta = [0.02]", "zeta = [nan]"), "damping.zeta[0]"),
    "zeta of two": (("zeta = [0.02]", "zeta = [0.02, -inf]"), "damping.zeta[1]"),
    "alpha": (("zeta = [0.02]", "alpha = [nan]\nbeta = [0.0]"), "damping.alpha[0]"),
    "beta": (("zeta = [0.02]", "alpha = [0.1]\nbeta = [inf]"), "damping.beta[0]"),
    "load": (("loads = { C = [0.0, -1000.0] }", "loads = { C = [0.0, inf] }"), "frame.loads.C[1]"),
    "load x": (("loads = { C = [0.0, -1000.0] }", "loads = { C = [nan, -1000.0] }"), "frame.loads.C[0]"),
    "mass": (("masses = { B = 500.0 }", "masses = { B = nan }"), "frame.masses.B"),
    "E": (("E = 2.05e11", "E = inf"), "sections.steel.E"),
    "A": (("A = 5.0e-3", "A = nan"), "sections.steel.A"),
    "rho": (("rho = 7850.0", "rho = inf"), "sections.steel.rho"),
    "node": (("C = [4.0, 3.0]", "C = [4.0, nan]"), "frame.nodes.C[1]"),
    "gravity": (("supports =", "gravity = inf\nsupports ="), "frame.gravity"),
    "variant value": (("[5.0e-5, 1.0e-4]", "[5.0e-5, nan]"), "sections.steel.I"),
    "scale period": (("pga = [1.0]", "sa = [1.0]\nperiod = inf"), "scale.period"),
    "scale period nan": (("pga = [1.0]", "sa = [1.0]\nperiod = nan"), "scale.period"),
    "scale target": (("pga = [1.0]", "pga = [1.0, inf]"), "scale.pga"),
    "time factor": (("pga = [1.0]", "pga = [1.0]\ntime = inf"), "scale.time"),
    "bandpass": (("[scale]", "[processing]\nbandpass = [0.1, inf]\n[scale]"), "processing.bandpass[1]"),
    "taper": (("[scale]", "[processing]\ntaper = nan\n[scale]"), "processing.taper"),
    "dt": (("dt = 0.01", "dt = nan"), "analysis.dt"),
    "duration": (("duration = 1.0", "duration = inf"), "analysis.duration"),
    "hht_alpha": (("dt = 0.01", "dt = 0.01\nhht_alpha = nan"), "analysis.hht_alpha"),
    "tolerance": (("dt = 0.01", "dt = 0.01\ntolerance = nan"), "analysis.tolerance"),
    "spectrum periods": (('path = "out.nc"', 'path = "out.nc"\nspectrum_periods = [0.1, inf]'),
                         "output.spectrum_periods[1]"),
    "study step": (("[output]", "[study]\ndt = [nan]\n[output]"), "study.dt[0]"),
}


@pytest.mark.parametrize("name", list(NOT_FINITE))
def test_nan_or_infinity_is_refused_naming_the_key(tmp_path, name):
    (old, new), key = NOT_FINITE[name]
    line = assert_refused(tmp_path, _mutate(old, new), key)
    assert "finite" in line or "positive" in line, line


def test_nan_in_the_campaign_is_refused_by_check_too(tmp_path):
    assert_refused(tmp_path, _mutate("zeta = [0.02]", "zeta = [nan]"), "damping.zeta[0]", "nan is not a finite number",
                   command="check")


# ----------------------------------------------------------------------------- numeric names

NUMBERED = """
[sections.1]
E = 2.05e11
A = 5.0e-3
I = 5.0e-5
rho = 7850.0
[frame]
nodes = { 1 = [0.0, 0.0], 2 = [0.0, 3.0], 3 = [4.0, 3.0], 4 = [4.0, 0.0] }
members = [
  { from = "1", to = "2", section = "1", elements = 2 },
  { from = "2", to = "3", section = "1", elements = 2 },
  { from = "3", to = "4", section = "1", elements = 2 },
]
supports = { 1 = "fixed", 4 = "fixed" }
masses = { 2 = 500.0 }
[variants]
"frame.masses.2" = [100.0, 2000.0]
"sections.1.I" = [5.0e-5, 1.0e-4]
"frame.nodes.3.1" = [3.0, 3.5]
[analysis]
type = "modal"
[output]
path = "out.nc"
"""


def test_nodes_and_sections_with_numeric_names_can_be_varied(tmp_path):
    """TOML keys are strings: node "2", section "1". A digit names a key in a table and an index in an
    array ("frame.nodes.3.1": the y of node 3)."""
    result = run_cli("run", write(tmp_path, NUMBERED))
    assert result.exit_code == 0, result.output
    with xr.open_dataset(tmp_path / "out.nc") as ds:
        assert ds.sizes["variant"] == 8
        np.testing.assert_array_equal(ds["frame.masses.2"].values, np.repeat([100.0, 2000.0], 4))
        np.testing.assert_array_equal(ds["sections.1.I"].values, np.tile(np.repeat([5e-5, 1e-4], 2), 2))
        np.testing.assert_array_equal(ds["frame.nodes.3.1"].values, np.tile([3.0, 3.5], 4))
        f1 = ds.frequency.values[:, 0]
    # what was varied reached the model: a heavier mass lowers, a stiffer beam raises the first frequency
    assert np.all(f1[4:] < f1[:4]) and np.all(f1[[2, 3, 6, 7]] > f1[[0, 1, 4, 5]])
    cf = load_campaign(tmp_path / "campaign.toml")
    assert [v.frame.nodes["3"][1] for v in cf.variants[:2]] == [3.0, 3.5]
    assert cf.variants[4].frame.masses == {"2": 2000.0} and cf.variants[2].sections["1"].I == 1e-4


@pytest.mark.parametrize("path, missing", [("frame.masses.3", "frame.masses.3"),  # a key absent from a table
                                           ("frame.members.3.elements", "frame.members.3"),  # index past the end
                                           ("frame.nodes.3.2", "frame.nodes.3.2"),  # a pair has indices 0 and 1
                                           ("frame.members.first", "frame.members.first")])  # no key in an array
def test_a_variant_path_that_names_nothing_is_refused(tmp_path, path, missing):
    text = NUMBERED.replace('"frame.masses.2" = [100.0, 2000.0]', f'"{path}" = [1.0, 2.0]')
    assert_refused(tmp_path, text, f"variants: {path!r} names no value of this file (no {missing!r})")


# ----------------------------------------------------------------------------- too large a frame


def test_a_frame_too_large_for_the_dense_solver_is_refused_with_its_size(tmp_path):
    """The 10 000 elements a member the schema allows: refused before anything n x n is allocated (at
    120 000 coordinates one dense matrix is 115 GB), with its size and the limit."""
    text = PORTAL.replace("elements = 2", "elements = 10000")
    start = time.perf_counter()
    frame = load_campaign(write(tmp_path, text)).campaign.frame
    assert coordinate_count(frame) == 4 * (4 + 3 * 9999) - 5  # A fixed (x, y, slope), D pinned (x, y)
    line = assert_refused(tmp_path, text, "frame.members", f"limit of {MAX_COORDINATES}", "119999 free coordinates",
                          "30000 elements")
    assert time.perf_counter() - start < 10, line
    # just above the limit: 4 coordinates an interior node, 3 members
    elements = MAX_COORDINATES // 12 + 2
    assert_refused(tmp_path, PORTAL.replace("elements = 2", f"elements = {elements}"), "frame.members",
                   f"{MAX_COORDINATES}")


FRAMES = [  # (nodes, members (from, to, elements), supports, hinges)
    ({"A": (0, 0), "B": (0, 3), "C": (4, 3), "D": (4, 0)}, [("A", "B", 3), ("B", "C", 1), ("C", "D", 5)],
     {"A": "fixed", "D": "pinned"}, []),
    ({"A": (0, 0), "B": (0, 3), "C": (4, 3), "D": (4, 0)}, [("A", "B", 2), ("B", "C", 2), ("C", "D", 2)],
     {"A": "fixed", "D": "fixed"}, ["B", "C"]),
    ({"A": (0, 0), "B": (0, 3), "C": (4, 3), "D": (4, 0), "E": (-2, 3)},
     [("A", "B", 4), ("B", "C", 3), ("D", "C", 2), ("B", "E", 1)], {"A": "fixed", "D": "roller"}, ["B"]),
    ({"O": (0, 0), "K": (0.3, 0), "T": (0.3, -0.3)}, [("O", "K", 3), ("K", "T", 3)], {"O": "pinned"}, ["O", "K"]),
    ({"A": (0, 0), "B": (1, 0)}, [("A", "B", 7)], {"A": "fixed"}, ["A"]),
]


@pytest.mark.parametrize("nodes, members, supports, hinges", FRAMES)
def test_the_size_is_counted_without_meshing(nodes, members, supports, hinges):
    frame = FrameSpec(nodes=nodes, members=[{"from": a, "to": b, "section": "s", "elements": e} for a, b, e in members],
                      supports=supports, hinges=hinges, gravity=0.0)
    model = build_model(frame, {"s": Section(E=2.05e11, A=5e-3, I=5e-5, rho=7850.0)})
    assert coordinate_count(frame) == model.n_coordinates


# ----------------------------------------------------------------------------- implausible values


def test_a_plausible_campaign_and_its_records_raise_no_warning():
    with warnings.catch_warnings():
        warnings.simplefilter("error", ImplausibleValueWarning)
        for path in sorted((ROOT / "configs").glob("*.toml")):
            cf = load_campaign(path)
            for spec in cf.campaign.records:
                read_record(cf.resolve(spec.file), units=spec.units)
        for path in sorted((ROOT / "data" / "records").glob("*/*.AT2")):
            read_record(path)


IMPLAUSIBLE = {
    "E in MPa": (("E = 2.05e11", "E = 2.05e5"), "sections.steel.E = 2.05e+05 Pa", "MPa"),
    "E far too stiff": (("E = 2.05e11", "E = 2.05e14"), "sections.steel.E = 2.05e+14 Pa", "rigid member"),
    "rho in t/mm^3": (("rho = 7850.0", "rho = 7.85e-9"), "sections.steel.rho = 7.85e-09", "t/mm^3"),
    "rho too dense": (("rho = 7850.0", "rho = 7.85e6"), "sections.steel.rho = 7.85e+06", "g/m^3"),
    "A and I in mm": (("A = 5.0e-3\nI = 5.0e-5", "A = 5.0e3\nI = 5.0e7"),
                      "sections.steel: its radius of gyration sqrt(I/A) = 100 m exceeds the 3 m of member A-B", "mm^4"),
    "A in mm^2": (("A = 5.0e-3", "A = 5.0e3"), "sections.steel: member B-C of 4 m has L/r = 4e+04", "mm^2"),
    "coordinates in mm": (("C = [4.0, 3.0], D = [4.0, 0.0]", "C = [4000.0, 3.0], D = [4000.0, 0.0]"),
                          "frame.nodes: the frame spans 4000 m", "mm?"),
    "gravity in cm/s^2": (("supports =", "gravity = 981.0\nsupports ="), "frame.gravity = 981", "cm/s^2"),
    "zeta in percent": (("zeta = [0.02]", "zeta = [0.02, 0.5]"), "damping.zeta[1] = 0.5", "percentage"),
    "pga in gal": (("pga = [1.0]", "pga = [1.0, 300.0]"), "scale.pga[1] = 300 m/s^2", "gal"),
    "sa in gal": (("pga = [1.0]", "sa = [500.0]"), "scale.sa[0] = 500 m/s^2", "gal"),
}


@pytest.mark.parametrize("name", list(IMPLAUSIBLE))
def test_an_implausible_value_warns_once_naming_it(tmp_path, name):
    """Each slip, on the portal's two variants (a mass varied, the section the same): one warning naming
    the value and the slip, given once for both variants, from the campaign file."""
    (old, new), value, slip = IMPLAUSIBLE[name]
    text = _mutate('"sections.steel.I" = [5.0e-5, 1.0e-4]', '"frame.masses.B" = [500.0, 600.0]', _mutate(old, new))
    path = write(tmp_path, text)
    with pytest.warns(ImplausibleValueWarning) as caught:
        load_campaign(path)
    messages = [str(w.message) for w in caught if w.category is ImplausibleValueWarning]
    assert len(set(messages)) == len(messages), messages
    named = [m for m in messages if m.startswith(value)]
    assert len(named) == 1 and slip in named[0], messages
    assert all(w.filename == str(path) for w in caught)


HINGED = _mutate('"sections.steel.I" = [5.0e-5, 1.0e-4]\n', "", _mutate(
    '{ from = "A", to = "B", section = "steel", elements = 2 }',
    '{ from = "A", to = "B", section = "steel", elements = 2, plastic_hinges = { start = "column" } }')).replace(
    "[frame]", """[hinge_laws.column]
law = "imk"
yield_moment = 5.0e4
stiffness = 2.05e8
capping = 1.1
theta_p = 0.03
theta_pc = 0.1
theta_u = 0.2
residual = 0.4
deterioration = 800.0
[frame]""")
"""The portal with an IMK hinge at its fixed base: column A-B's 6EI/L = 2.05e7 N m/rad, so a stiffness
10 x that, a yield rotation M_y L/(6EI) = 2.4e-3 rad, Lignos & Krawinkler's rotations."""

HINGE_IMPLAUSIBLE = {
    "stiffness in kN m/rad": (("stiffness = 2.05e8", "stiffness = 2.05e5"), "hinge_laws.column.stiffness = 2.05e+05",
                              "kN m/rad"),
    "yield moment in kN m": (("yield_moment = 5.0e4", "yield_moment = 50.0"), "hinge_laws.column.yield_moment = 50 N m",
                             "kN m"),
    "yield moment in N mm": (("yield_moment = 5.0e4", "yield_moment = 5.0e7"),
                             "hinge_laws.column.yield_moment = 5e+07 N m", "N mm"),
    "theta_p in percent": (("theta_p = 0.03", "theta_p = 3.0"), "hinge_laws.column.theta_p = 3 rad", "percent"),
    "theta_pc in degrees": (("theta_pc = 0.1", "theta_pc = 5.7"), "hinge_laws.column.theta_pc = 5.7 rad", "degrees"),
    "theta_u in degrees": (("theta_u = 0.2", "theta_u = 11.5"), "hinge_laws.column.theta_u = 11.5 rad", "degrees"),
    "theta_u past capping": (("theta_u = 0.2", "theta_u = 0.02"), "hinge_laws.column.theta_u = 0.02 rad is below",
                             "past the capping point"),
    "capping in N m": (("capping = 1.1", "capping = 5.5e4"), "hinge_laws.column.capping = 5.5e+04", "in N m"),
    "hardening of the member": (("capping = 1.1", "hardening = 0.03"), "hinge_laws.column.hardening = 0.03 gives",
                                "hardening ratio of the member"),
    "Lambda in rad": (("deterioration = 800.0", "deterioration = 0.72"), "hinge_laws.column.deterioration = 0.72",
                      "dividing by theta_y"),
}


def test_a_plausible_hinge_raises_no_warning(tmp_path):
    with warnings.catch_warnings():
        warnings.simplefilter("error", ImplausibleValueWarning)
        load_campaign(write(tmp_path, HINGED))


@pytest.mark.parametrize("name", list(HINGE_IMPLAUSIBLE))
def test_an_implausible_hinge_value_warns_once_naming_it(tmp_path, name):
    """Each slip in a hinge law: one warning line naming the key, its value and the likely slip."""
    (old, new), value, slip = HINGE_IMPLAUSIBLE[name]
    path = write(tmp_path, _mutate(old, new, HINGED))
    with pytest.warns(ImplausibleValueWarning) as caught:
        load_campaign(path)
    messages = [str(w.message) for w in caught if w.category is ImplausibleValueWarning]
    named = [m for m in messages if m.startswith(value)]
    assert len(named) == 1 and slip in named[0] and "\n" not in named[0], messages


def _text_record(tmp_path, factor, step=None):
    """El Centro as a two-column text file, its samples (in g) times `factor`."""
    record = read_record(RECORD)
    g = record.acceleration / 9.80665 * factor
    dt = record.dt if step is None else step
    path = tmp_path / "record.txt"
    path.write_text("".join(f"{k * dt:.6f} {a:.8g}\n" for k, a in enumerate(g)))
    return path


@pytest.mark.parametrize("factor, units, slip", [
    (980.665, "g", "above 30 m/s^2 (3 g), beyond recorded horizontal motions (~2.7 g at most): is the file in "
                   "gal (cm/s^2) or m/s^2, not g?"),  # a file in gal declared g: the PGA of thousands of m/s^2
    (30.0, "g", "above 30 m/s^2"),  # 8.4 g
    (9.80665, "g", None),  # m/s^2 declared g: 2.75 g is below 3 g, a plausible record, nothing to say
    (1.0, "gal", "below 0.01 m/s^2 (1 gal): a weak motion, or a file in g or m/s^2, not gal?"),  # g declared gal
    (1.0, "m/s2", None),  # g declared m/s^2: 0.28 m/s^2 is a plausible record too
])
def test_a_record_in_the_wrong_units_warns_with_its_pga(tmp_path, factor, units, slip):
    path = _text_record(tmp_path, factor)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        record = read_record(path, units=units, name="elcentro")
    messages = [str(w.message) for w in caught if w.category is ImplausibleValueWarning]
    if slip is None:
        assert messages == []
        return
    peak = np.abs(record.acceleration).max()
    assert peak == pytest.approx(2.7536 / 9.80665 * factor * UNITS[units], rel=1e-4)  # El Centro's 0.281 g
    value = f"record 'elcentro': PGA {peak:.4g} m/s^2 ({peak / 9.80665:.3g} g) read in {units} is "
    assert len(messages) == 1 and messages[0].startswith(value + slip), messages
    assert caught[0].filename == str(path)


def test_a_time_column_in_milliseconds_warns(tmp_path):
    path = _text_record(tmp_path, 1.0, step=10.0)
    with pytest.warns(ImplausibleValueWarning, match=r"record 'record': a step of 10 s .* a time column in ms\?"):
        read_record(path, units="g")


def _cli(*args, cwd):
    return subprocess.run([sys.executable, "-m", "seisframe", *map(str, args)], capture_output=True, text=True,
                          cwd=cwd, timeout=300)


def test_the_user_sees_one_warning_line_and_the_run_goes_on(tmp_path):
    """What a user sees (a subprocess: pytest captures warnings in-process): E in MPa gives a frame of
    0.1 Hz and one line on stderr that says why; `check` still exits 0."""
    text = _mutate("E = 2.05e11", "E = 2.05e5").replace("[variants]", "# [variants]").replace(
        '"sections.steel.I"', '# "sections.steel.I"')
    done = _cli("check", write(tmp_path, text), cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    lines = stderr_lines(done.stderr)
    # the cause, then its consequence: a frame of E in MPa sags beyond the element's small strain
    assert len(lines) == 2 and "(chord strain)" in lines[1], done.stderr
    assert lines[0].startswith("seisframe: warning: ") and "MPa" in lines[0]
    assert ": sections.steel.E = 2.05e+05 Pa" in lines[0]
    first = float(done.stdout.split("frequencies (Hz): ")[1].split()[0])
    assert first < 0.2  # what the slip does to this portal (10.96 Hz at the right E)


def test_a_record_in_gal_declared_g_is_one_warning_line(tmp_path):
    record = _text_record(tmp_path, 980.665)
    text = _mutate(f'file = "{RECORD.as_posix()}"', f'file = "{record.as_posix()}"\nunits = "g"')
    done = _cli("check", write(tmp_path, text), cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    lines = stderr_lines(done.stderr)
    assert len(lines) == 1, done.stderr
    assert lines[0].startswith("seisframe: warning: ") and ": record 'elcentro': PGA 2700 m/s^2 (275 g)" in lines[0], lines[0]
    assert "gal (cm/s^2)" in lines[0]
    with pytest.raises(SeisframeError):  # and an error stays an error
        read_record(record)
