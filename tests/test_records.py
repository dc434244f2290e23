"""Tests for seisframe.records: reading, processing, scaling and intensity measures."""

import csv
import math
from pathlib import Path

import numpy as np
import obspy
import pytest

from seisframe import SeisframeError
from seisframe.records import (
    STANDARD_GRAVITY,
    Record,
    bandpass,
    baseline_correct,
    factor_to_pga,
    intensity_measures,
    on_grid,
    pga,
    read_record,
    remove_mean,
    resample,
    scale,
    taper,
    time_scale,
)

G = STANDARD_GRAVITY
DATA = Path(__file__).resolve().parents[1] / "data" / "records"
FAR_FIELD = DATA / "fema-p695-far-field"
EL_CENTRO = DATA / "peer-classic" / "RSN6_IMPVALL.I_I-ELC180-hor1.AT2"
OBSPY_DATA = Path(obspy.__path__[0]) / "io"
KNET = OBSPY_DATA / "nied" / "tests" / "data" / "test.knet"
EVT = OBSPY_DATA / "kinemetrics" / "tests" / "data" / "BI008_MEMA-04823.evt"

VALUES = [0.001, -0.0025, 0.5, -0.75, 1.25e-3, 0.0, 3.0e-5]


def write_at2(path, values, header4, line2="Test Quake, 2001, Some Station, HNE"):
    """An AT2 file with ``values`` (g) written 5 a line after the 4 header lines."""
    rows = [" ".join(f"{v:15.7E}" for v in values[i : i + 5]) for i in range(0, len(values), 5)]
    head = ["PEER NGA STRONG MOTION DATABASE RECORD", line2]
    head += ["ACCELERATION TIME SERIES IN UNITS OF G", header4]
    path.write_text("\n".join(head + rows) + "\n")
    return path


def sine_record(freq, dt, duration, amplitude=1.0, name="sine"):
    t = np.arange(int(round(duration / dt)) + 1) * dt
    return Record(name=name, dt=dt, acceleration=amplitude * np.sin(2 * np.pi * freq * t))


def assert_error(fn, path, *fragments):
    """``fn()`` raises SeisframeError, one line, naming ``path`` and containing ``fragments``."""
    with pytest.raises(SeisframeError) as info:
        fn()
    message = str(info.value)
    assert str(path) in message and "\n" not in message
    for fragment in fragments:
        assert fragment in message
    return message


# --- reading ------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "header4",
    ["NPTS=      7, DT= 0.0050 SEC", "NPTS=  7, DT=   .0050 SEC,   ", "7 0.0050", "  7   .005   NPTS, DT"],
)
def test_at2_both_header_styles(tmp_path, header4):
    path = write_at2(tmp_path / "quake.at2", VALUES, header4)
    record = read_record(path)
    assert record.name == "quake"
    assert record.dt == 0.005
    np.testing.assert_allclose(record.acceleration, np.array(VALUES) * G, rtol=1e-15)
    assert record.acceleration.dtype == np.float64
    meta = record.metadata
    assert (meta["event"], meta["station"], meta["component"]) == ("Test Quake, 2001", "Some Station", "HNE")
    assert (meta["npts"], meta["dt"], meta["units"], meta["source"]) == (7, 0.005, "g", str(path))


def test_at2_detected_by_content_and_named(tmp_path):
    path = write_at2(tmp_path / "quake.dat", VALUES, "7 0.01")
    record = read_record(path, name="custom", units="G")
    assert record.name == "custom" and record.metadata["format"] == "AT2"
    assert record.npts == 7


def test_record_is_read_only_and_validated():
    record = Record("r", 0.01, [1.0, 2.0])
    with pytest.raises(ValueError):
        record.acceleration[0] = 5.0
    assert record.duration == pytest.approx(0.01) and record.npts == 2
    with pytest.raises(SeisframeError, match="'bad'"):
        Record("bad", 0.01, [1.0, np.nan])
    with pytest.raises(SeisframeError, match="time step"):
        Record("bad", 0.0, [1.0])


def test_two_column_text(tmp_path):
    t = np.arange(6) * 0.02
    a = np.array([0.0, 12.5, -30.0, 7.0, 1.0, -2.0])
    lines = ["# time (s), acceleration (gal)", "time, acc"] + [f"{ti:.2f}, {ai:g}" for ti, ai in zip(t, a)]
    path = tmp_path / "motion.csv"
    path.write_text("\n".join(lines) + "\n\n")
    record = read_record(path, units="cm/s^2")
    assert record.dt == pytest.approx(0.02, rel=1e-12)
    np.testing.assert_allclose(record.acceleration, a * 0.01, rtol=1e-15)
    assert record.metadata["units"] == "gal" and record.metadata["format"] == "text"

    blank = tmp_path / "motion.txt"
    blank.write_text("".join(f"{ti:.3f} {ai:g}\n" for ti, ai in zip(t + 1.0, a)))
    np.testing.assert_array_equal(read_record(blank, units="m/s2").acceleration, a)


def test_knet_pga_matches_header():
    record = read_record(KNET)
    assert record.dt == 0.01 and record.npts == 5900
    assert record.metadata["station"] == "AKT013" and record.metadata["component"] == "EW"
    assert record.metadata["units"] == "m/s2" and record.metadata["event"].startswith("1996-08-10")
    accmax_gal = 4.383
    assert pga(remove_mean(record)) * 100.0 == pytest.approx(accmax_gal, rel=0.01)


def test_evt_channel_pick():
    record = read_record(EVT, channel="1")
    assert record.dt == pytest.approx(0.004) and record.metadata["component"] == "1"
    assert 0.0 < pga(record) < 5.0  # m/s^2, a functional test record
    others = [read_record(EVT, channel=c).acceleration for c in ("0", "2")]
    assert not any(np.array_equal(record.acceleration, o) for o in others)


def test_obspy_format_that_does_not_say_units(tmp_path):
    counts = np.array([0, 120, -300, 50, 7], dtype=np.int32)
    trace = obspy.Trace(counts, header={"delta": 0.02, "station": "XYZ", "channel": "HNE"})
    path = tmp_path / "one.mseed"  # MiniSEED keeps no calib: 1 on reading
    trace.write(str(path), format="MSEED")
    assert_error(lambda: read_record(path), path, "MSEED", "units")
    record = read_record(path, units="gal")
    np.testing.assert_allclose(record.acceleration, counts * 0.01, rtol=1e-15)
    assert (record.dt, record.metadata["station"], record.metadata["units"]) == (0.02, "XYZ", "gal")


def _far_field_rows():
    with open(FAR_FIELD / "metadata.csv", newline="") as f:
        return list(csv.DictReader(f))


def test_far_field_pgas_match_metadata():
    rows = _far_field_rows()
    assert len(rows) == 44
    for row in rows:
        record = read_record(FAR_FIELD / row["file"])
        assert record.npts == int(row["npts"]) and record.dt == float(row["dt"])
        decimals = len(row["pga_g"].split(".")[1])
        assert abs(pga(record) / G - float(row["pga_g"])) <= 0.5 * 10.0**-decimals + 1e-12, row["file"]


def test_peer_classic_all_read():
    files = sorted((DATA / "peer-classic").glob("*.AT2"))
    assert len(files) == 12
    for path in files:
        record = read_record(path)
        assert record.npts == record.metadata["npts"] > 900
        assert 0.01 < pga(record) / G < 1.5


# --- read errors --------------------------------------------------------------------------------


def test_error_missing_and_empty(tmp_path):
    assert_error(lambda: read_record(tmp_path / "nope.AT2"), tmp_path / "nope.AT2", "no such file")
    empty = tmp_path / "empty.AT2"
    empty.write_text("  \n")
    assert_error(lambda: read_record(empty), empty, "empty")


@pytest.mark.parametrize("bad, what", [("nan", "not finite"), ("inf", "not finite"), ("abc", "not a number")])
def test_error_bad_sample_names_line(tmp_path, bad, what):
    values = [f"{v:.6E}" for v in VALUES * 3]
    values[12] = bad  # 5 a line: line 4 + 3
    path = tmp_path / "x.AT2"
    rows = [" ".join(values[i : i + 5]) for i in range(0, len(values), 5)]
    header = "PEER\nE, S, C\nACCELERATION TIME SERIES IN UNITS OF G\nNPTS= 21, DT= 0.01\n"
    path.write_text(header + "\n".join(rows))
    assert_error(lambda: read_record(path), path, "line 7", repr(bad), what)


def test_error_npts_disagrees(tmp_path):
    path = write_at2(tmp_path / "x.AT2", VALUES, "NPTS=  8, DT= 0.01 SEC")
    assert_error(lambda: read_record(path), path, "line 4", "NPTS=8", "7 samples")


def test_error_bad_header(tmp_path):
    path = write_at2(tmp_path / "x.AT2", VALUES, "NPTS and DT missing")
    assert_error(lambda: read_record(path), path, "line 4")
    velocity = path.read_text().replace("ACCELERATION TIME SERIES IN UNITS OF G", "VELOCITY IN UNITS OF CM/S")
    path.write_text(velocity)
    assert_error(lambda: read_record(path), path, "line 3")


def test_error_two_column(tmp_path):
    path = tmp_path / "a.txt"
    path.write_text("0.0 1.0\n0.01 2.0\n0.02 3.0\n0.04 1.0\n0.05 0.0\n")
    assert_error(lambda: read_record(path, units="g"), path, "not uniform")
    assert_error(lambda: read_record(path), path, "units")
    path.write_text("0.0 1.0\n0.01 2.0\n0.02 x\n")
    assert_error(lambda: read_record(path, units="g"), path, "line 3", "'x'")
    path.write_text("0.0 1.0\n0.01 2.0 5.0\n")
    assert_error(lambda: read_record(path, units="g"), path, "line 2", "2 columns")


def test_error_units(tmp_path):
    at2 = write_at2(tmp_path / "x.AT2", VALUES, "7 0.01")
    assert_error(lambda: read_record(at2, units="furlongs"), at2, "'furlongs'")
    assert_error(lambda: read_record(at2, units="gal"), at2, "units of g")


def test_error_channels():
    assert_error(lambda: read_record(KNET, channel="NS"), KNET, "'NS'", "EW")
    assert_error(lambda: read_record(EVT), EVT, "channel", "0, 1, 2")


def test_error_unreadable(tmp_path):
    path = tmp_path / "blob.bin"
    path.write_bytes(bytes(range(256)) * 4)
    assert_error(lambda: read_record(path), path, "not an AT2")


# --- processing ---------------------------------------------------------------------------------


def test_remove_mean_and_baseline():
    t = np.arange(500) * 0.01
    record = Record("poly", 0.01, 0.3 - 0.2 * t + 0.05 * t**2)
    assert abs(remove_mean(record).acceleration.mean()) < 1e-14
    assert np.max(np.abs(baseline_correct(record, order=2).acceleration)) < 1e-12
    assert np.max(np.abs(baseline_correct(record, order=1).acceleration)) > 1e-2
    assert record.acceleration[0] == 0.3  # the input is left alone
    with pytest.raises(SeisframeError):
        baseline_correct(record, order=-1)


def test_taper():
    record = Record("ones", 0.01, np.ones(1001))
    tapered = taper(record, 0.1).acceleration
    assert tapered[0] == 0.0 and tapered[-1] == 0.0
    np.testing.assert_array_equal(tapered[101:900], 1.0)
    assert 0.0 < tapered[50] < 1.0 and tapered[50] == pytest.approx(tapered[950])
    np.testing.assert_array_equal(taper(record, 0.0).acceleration, 1.0)


def test_bandpass():
    inside = sine_record(2.0, 0.005, 40.0)
    kept = bandpass(inside, 0.2, 10.0).acceleration
    middle = slice(2000, 6000)
    np.testing.assert_allclose(kept[middle], inside.acceleration[middle], atol=0.01)
    for freq in (0.01, 40.0):
        removed = bandpass(sine_record(freq, 0.005, 40.0), 0.2, 10.0).acceleration
        assert np.max(np.abs(removed[middle])) < 0.01, freq
    with pytest.raises(SeisframeError, match="Nyquist"):
        bandpass(inside, 0.2, 150.0)


def test_resample_down_keeps_low_and_drops_high_frequencies():
    low = sine_record(1.0, 0.005, 20.0)
    down = resample(low, 0.02)
    assert down.dt == 0.02 and down.npts == 1001
    expected = np.sin(2 * np.pi * down.time)
    np.testing.assert_allclose(down.acceleration[100:900], expected[100:900], atol=1e-6)
    aliased = resample(sine_record(40.0, 0.005, 20.0), 0.02).acceleration  # would alias to 10 Hz
    assert np.max(np.abs(aliased[100:900])) < 0.01


def test_resample_real_record_pga_and_up():
    record = read_record(EL_CENTRO)
    down = resample(record, 0.02)
    assert pga(down) == pytest.approx(pga(record), rel=0.01)
    assert down.duration == pytest.approx(record.duration, abs=0.02)
    up = resample(record, 0.005)
    np.testing.assert_allclose(up.acceleration[::2], record.acceleration, rtol=1e-13, atol=1e-15)
    midpoints = 0.5 * (record.acceleration[1:] + record.acceleration[:-1])
    np.testing.assert_allclose(up.acceleration[1::2], midpoints)
    assert_error(lambda: resample(record, 0.0), record.name, "not positive")


def test_time_scale_halves_duration():
    record = read_record(EL_CENTRO)
    half = time_scale(record, 0.5)
    assert half.duration == pytest.approx(0.5 * record.duration, rel=1e-14)
    assert half.dt == 0.005 and half.name == record.name
    np.testing.assert_array_equal(half.acceleration, record.acceleration)
    with pytest.raises(SeisframeError):
        time_scale(record, -1.0)


def test_on_grid():
    record = Record("ramp", 0.1, [0.0, 1.0, 3.0, 2.0])  # ends at t = 0.3
    grid = on_grid(record, 0.05, 10)
    assert grid.shape == (11,) and grid.dtype == np.float64
    np.testing.assert_allclose(grid[:7], [0.0, 0.5, 1.0, 2.0, 3.0, 2.5, 2.0], rtol=1e-14)
    np.testing.assert_array_equal(grid[7:], 0.0)
    np.testing.assert_array_equal(on_grid(record, 0.1, 3), record.acceleration)
    assert on_grid(record, 1.0, 0).shape == (1,)


def test_factor_to_pga():
    record = read_record(EL_CENTRO)
    factor = factor_to_pga(record, 3.0)
    assert pga(scale(record, factor)) == pytest.approx(3.0, rel=1e-14)
    with pytest.raises(SeisframeError, match="PGA is 0"):
        factor_to_pga(Record("zero", 0.01, np.zeros(10)), 1.0)


# --- intensity measures -------------------------------------------------------------------------


def test_intensity_of_constant_acceleration():
    a0, dt, n = 0.8, 0.01, 1001  # 10 s
    duration = (n - 1) * dt
    im = intensity_measures(Record("step", dt, np.full(n, a0)))
    assert im["pga"] == a0
    assert im["pgv"] == pytest.approx(a0 * duration, rel=1e-12)
    assert im["pgd"] == pytest.approx(a0 * duration**2 / 2, rel=1e-12)
    assert im["cav"] == pytest.approx(a0 * duration, rel=1e-12)
    assert im["arias"] == pytest.approx(math.pi / (2 * G) * a0**2 * duration, rel=1e-12)
    assert im["d5_95"] == pytest.approx(0.9 * duration, rel=1e-12)


def test_intensity_of_sine():
    amplitude, freq = 2.0, 1.0
    record = sine_record(freq, 0.01, 10.0, amplitude)  # whole cycles
    im = intensity_measures(record)
    assert im["arias"] == pytest.approx(math.pi / (2 * G) * amplitude**2 * 10.0 / 2, rel=1e-10)
    assert im["pgv"] == pytest.approx(amplitude / (np.pi * freq), rel=1e-3)  # v = A (1 - cos) / omega
    assert im["cav"] == pytest.approx(2 * amplitude / np.pi * 10.0, rel=1e-3)
    assert im["d5_95"] == pytest.approx(9.0, abs=0.1)
    zero = intensity_measures(Record("zero", 0.01, np.zeros(5)))
    assert zero["arias"] == zero["d5_95"] == 0.0
