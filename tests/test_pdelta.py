"""`pdelta`: linear about the static state with the geometric stiffness of its axial forces.

References: `ancf` itself (the full element) about the same state, for the frequencies, the statics
and small motions; the shipped crane, whose heavy machinery on the legs softens its first mode."""
from pathlib import Path

import numpy as np
import pytest

from seisframe.campaign import prepare_variant
from seisframe.config import load_campaign
from seisframe.records import on_grid, read_record
from seisframe.solvers import make_outputs, run_many

from campaigns import run_dataset

ROOT = Path(__file__).resolve().parents[1]


def crane(formulation):
    cf = load_campaign(ROOT / "configs" / "crane.toml")
    campaign = cf.variants[0].model_copy(update={"analysis": cf.variants[0].analysis.model_copy(
        update={"formulation": formulation})})
    return prepare_variant(campaign)


def test_pdelta_frequencies_are_ancfs_about_the_static_state_and_softer_than_linear():
    ancf, pdelta, linear = crane("ancf"), crane("pdelta"), crane("linear")
    np.testing.assert_allclose(pdelta.omega[:6], ancf.omega[:6], rtol=1e-12)
    f1 = pdelta.omega[0] / (2 * np.pi)
    assert f1 == pytest.approx(1.690, abs=2e-3)  # the paper's 1.69 Hz (configs/crane.toml tunes ancf to it)
    assert linear.omega[0] / (2 * np.pi) == pytest.approx(1.717, abs=2e-3)  # linear ignores the prestress


def test_at_rest_pdelta_stays_at_the_static_state_with_its_reactions():
    variant = crane("pdelta")
    model = variant.model
    nodes = [model.node_names[0], model.node_names[1]]
    for integrator in ("newmark", "modal"):
        out = run_many(model, "pdelta", integrator, make_outputs(model, nodes), np.zeros((1, 51)), 0.01,
                       variant.initial, quantities=("displacement", "reaction"))
        u = out["displacement"][0]
        np.testing.assert_allclose(u, np.tile(u[0], (51, 1)), rtol=0, atol=1e-12 * np.abs(variant.initial).max())
        total = out["reaction"][0][:, model.reaction_index[:, 1]].sum(axis=1)  # vertical reactions
        ancf_rest = run_many(model, "ancf", "newmark", make_outputs(model, nodes), np.zeros((1, 2)), 0.01,
                             variant.initial, quantities=("reaction",))["reaction"][0][0]
        np.testing.assert_allclose(total, ancf_rest[model.reaction_index[:, 1]].sum(), rtol=1e-9)


def test_small_motions_of_pdelta_follow_ancf_closer_than_linear():
    record = read_record(ROOT / "data/records/peer-classic/RSN6_IMPVALL.I_I-ELC180-hor1.AT2")
    dt, steps = 0.00125, 2400  # 3 s of El Centro at the crane's 1/8 time scale, small: 0.2 m/s^2 PGA
    ground = 0.2 / np.abs(record.acceleration).max() * on_grid(record.__class__(
        name="x", dt=record.dt / 8, acceleration=record.acceleration), dt, steps)[None]
    peaks = {}
    for formulation in ("ancf", "pdelta", "linear"):
        variant = crane(formulation)
        model = variant.model
        omega = variant.omega[0]
        out = run_many(model, formulation, "newmark", make_outputs(model, ["G"]), ground, dt, variant.initial,
                       alpha=2 * 0.0018 * omega, quantities=("displacement",))
        peaks[formulation] = out["displacement"][0][:, 0] - out["displacement"][0][0, 0]
    scale = np.abs(peaks["ancf"]).max()
    gap_pdelta = np.abs(peaks["pdelta"] - peaks["ancf"]).max() / scale
    gap_linear = np.abs(peaks["linear"] - peaks["ancf"]).max() / scale
    assert gap_pdelta < 1e-4  # measured 9.0e-6 of the peak; linear: 0.21 (it ignores the prestress)
    assert gap_linear > 0.1


def test_a_pdelta_campaign_runs_and_needs_the_static_state(tmp_path):
    text = (ROOT / "configs" / "crane.toml").read_text().replace('formulation = "ancf"', 'formulation = "pdelta"')
    text = text.replace("duration = 10.0", "duration = 0.5")
    path = tmp_path / "crane.toml"
    path.write_text(text.replace('path = "../results/crane.nc"', 'path = "crane.nc"').replace(
        '"../data/', f'"{(ROOT / "data").as_posix()}/'))
    ds = run_dataset(load_campaign(path))
    assert ds.attrs["formulation"] == "pdelta" and (ds.status.values == "ok").all()
    assert float(ds.frequency[0, 0]) == pytest.approx(1.690, abs=2e-3)
    from seisframe import SeisframeError

    path.write_text(path.read_text().replace('initial = "static"', 'initial = "undeformed"'))
    with pytest.raises(SeisframeError, match="pdelta.*initial = 'static'"):
        load_campaign(path)
