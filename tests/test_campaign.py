"""The campaign: the grid, the record pipeline behind [[records]], [processing] and [scale], the store."""
from pathlib import Path

import numpy as np
import pytest

from seisframe.config import load_campaign
from seisframe.records import read_record, time_scale

from campaigns import run_dataset

ROOT = Path(__file__).resolve().parents[1]
FAR = ROOT / "data" / "records" / "fema-p695-far-field"
RECORDS = ["RSN953_NORTHR_MUL009.AT2", "RSN1787_HECTOR_HEC000.AT2"]


def campaign(tmp_path, scale, processing="", analysis="", variants=""):
    records = "\n".join(f'[[records]]\nname = "r{i}"\nfile = "{(FAR / f).as_posix()}"\n' for i, f in enumerate(RECORDS))
    text = f"""
[sections.s]
E = 2.05e11
A = 2.0e-3
I = 2.0e-6
rho = 7850.0
[frame]
nodes = {{ A = [0.0, 0.0], B = [0.0, 2.0] }}
members = [{{ from = "A", to = "B", section = "s", elements = 2 }}]
supports = {{ A = "fixed" }}
masses = {{ B = 200.0 }}
{variants}
[damping]
zeta = [0.05]
modes = [1]
{records}
{processing}
[scale]
{scale}
[analysis]
formulation = "linear"
dt = 0.01
duration = 3.0
{analysis}
[output]
path = "out.nc"
"""
    path = tmp_path / "c.toml"
    path.write_text(text)
    return load_campaign(path)


def sdof_sa(acceleration, dt, period, zeta=0.05):
    """Sa = ω² max |u| of u'' + 2ζωu' + ω²u = −a_g from rest, by scipy.signal.lsim (a state-space
    matrix exponential with the input linear between samples, as the campaign takes it): a reference
    independent of seisframe's spectrum kernel."""
    from scipy.signal import lsim

    omega = 2 * np.pi / period
    t = np.arange(acceleration.size) * dt
    _, u, _ = lsim(([-1.0], [1.0, 2 * zeta * omega, omega**2]), acceleration, t)
    return omega**2 * np.abs(u).max()


def test_sa_scaling_hits_the_target_at_each_variants_first_period(tmp_path):
    cf = campaign(tmp_path, "sa = [1.0, 3.0]", variants='[variants]\n"frame.masses.B" = [100.0, 400.0]')
    ds = run_dataset(cf)
    assert ds.scale.attrs["kind"] == "sa"
    for iv in range(2):
        period = 1.0 / ds.frequency.values[iv, 0]
        for j, name in enumerate(RECORDS):
            record = read_record(FAR / name)
            achieved = ds.scale_factor.values[iv, :, j] * sdof_sa(record.acceleration, record.dt, period)
            np.testing.assert_allclose(achieved, [1.0, 3.0], rtol=1e-12)  # the two agree to 3e-15
    # the heavier variant has the longer period, so the factors differ by variant
    assert not np.allclose(ds.scale_factor.values[0], ds.scale_factor.values[1])


def test_intensity_measures_scale_with_the_input(tmp_path):
    ds = run_dataset(campaign(tmp_path, "factor = [1.0, 2.0]"))
    np.testing.assert_allclose(ds.pga.values[0, 1], 2 * ds.pga.values[0, 0], rtol=1e-12)
    np.testing.assert_allclose(ds.arias_intensity.values[0, 1], 4 * ds.arias_intensity.values[0, 0], rtol=1e-12)
    np.testing.assert_allclose(ds.significant_duration.values[0, 1], ds.significant_duration.values[0, 0])
    # PGA of the inputs against the metadata shipped with the far-field set (g, six digits)
    import pandas as pd

    meta = pd.read_csv(FAR / "metadata.csv").set_index("file")
    expected = [meta.loc[f, "pga_g"] * 9.80665 for f in RECORDS]
    np.testing.assert_allclose(ds.pga.values[0, 0], expected, rtol=2e-6)
    assert ds.spectrum.dims == ("record", "period") and ds.spectrum.sizes["period"] == 100
    # the spectrum at the shortest period tends to the PGA
    np.testing.assert_allclose(ds.spectrum.values[:, 0], expected, rtol=0.02)


def test_processing_is_applied_and_recorded(tmp_path):
    plain = run_dataset(campaign(tmp_path, "factor = [1.0]"))
    cf = campaign(tmp_path, "factor = [1.0]", processing="[processing]\nremove_mean = true\ntaper = 0.05\n"
                  "bandpass = [0.2, 20.0]")
    ds = run_dataset(cf)
    note = ds.attrs["record_processing"]
    assert "mean removed" in note and "taper of 0.05" in note and "band-pass 0.2-20 Hz" in note
    assert not np.allclose(ds.ground_acceleration.values, plain.ground_acceleration.values)
    # a taper alone brings the ends of the record to zero (the band-pass after it would smear them)
    tapered = run_dataset(campaign(tmp_path, "factor = [1.0]", processing="[processing]\ntaper = 0.05"))
    assert tapered.ground_acceleration.values[0, 0, 0] == 0.0
    assert plain.ground_acceleration.values[0, 0, 0] != 0.0


def test_time_axis_factor_compresses_the_record(tmp_path):
    cf = campaign(tmp_path, "factor = [1.0]\ntime = 0.5", analysis="")
    ds = run_dataset(cf)
    record = time_scale(read_record(FAR / RECORDS[0]), 0.5)
    # with dt = 0.01 s (the halved record's step is 0.005 s) the input is anti-alias resampled:
    # the PGA survives within the low-pass's effect, and the significant duration halves
    full = run_dataset(campaign(tmp_path, "factor = [1.0]"))
    ratio = ds.significant_duration.values[0, 0, 0] / full.significant_duration.values[0, 0, 0]
    assert ratio == pytest.approx(0.5, rel=1e-9)
    assert record.dt == pytest.approx(0.005)


def test_status_marks_every_run_and_axes_of_length_one_stay(tmp_path):
    ds = run_dataset(campaign(tmp_path, "pga = [1.0]"))
    assert ds.status.dims == ("variant", "damping", "scale", "record")
    assert ds.status.shape == (1, 1, 1, 2)
    assert set(ds.status.values.ravel()) == {"ok"}


def test_record_metadata_is_kept(tmp_path):
    import pandas as pd

    ds = run_dataset(campaign(tmp_path, "factor = [1.0]"))
    meta = pd.read_csv(FAR / "metadata.csv").set_index("file").loc[RECORDS]
    assert list(ds.record_npts.values) == list(meta.npts)
    assert list(ds.record_dt.values) == list(meta.dt)
    assert list(ds.record_units.values) == ["g", "g"]
    assert "Northridge" in str(ds.record_event.values[0])
    assert str(ds.record_file.values[1]).endswith("RSN1787_HECTOR_HEC000.AT2")


def test_kernels_compile_once_for_every_run(tmp_path):
    """Two campaigns of different frames, formulations and integrators reuse the same compiled kernels."""
    from seisframe.solvers import implicit_run

    run_dataset(campaign(tmp_path, "factor = [1.0, 2.0]"))
    run_dataset(campaign(tmp_path, "pga = [1.0]", variants='[variants]\n"frame.members.0.elements" = [1, 3]'))
    run_dataset(campaign(tmp_path, "pga = [1.0]", analysis='integrator = "hht"'))
    assert len(implicit_run.signatures) == 1
