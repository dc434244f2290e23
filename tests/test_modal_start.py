"""The modal integrator about the static state: at rest it stays there, its reactions carry the weight,
and with every mode it is Newmark's solution to Newmark's own integration error."""
from pathlib import Path

import numpy as np
import pytest

from seisframe.config import FrameSpec, Section
from seisframe.model import build_model
from seisframe.records import on_grid, read_record
from seisframe.solvers import Outputs, equilibrium, make_outputs, run_many

ROOT = Path(__file__).resolve().parents[1]
SECTION = Section(E=2.05e11, A=5.0e-3, I=5.0e-5, rho=7850.0)
WEIGHT = 7850.0 * 5.0e-3 * 9.81 * (3.0 + 4.0 + 3.0) + 500.0 * 9.81 + 1000.0  # members, mass at B, load at C: N


def portal(elements=4):
    frame = FrameSpec(nodes={"A": (0.0, 0.0), "B": (0.0, 3.0), "C": (4.0, 3.0), "D": (4.0, 0.0)},
                      members=[{"from": a, "to": b, "section": "s", "elements": elements} for a, b in ("AB", "BC", "CD")],
                      supports={"A": "fixed", "D": "pinned"}, masses={"B": 500.0}, loads={"C": (0.0, -1000.0)},
                      gravity=9.81)
    return build_model(frame, {"s": SECTION})


def every_coordinate(model):
    return Outputs(index=np.arange(model.n_coordinates, dtype=np.int64),
                   ground=np.ascontiguousarray(model.ground_direction, dtype=float), every=1)


@pytest.mark.parametrize("modes", [2, 6])
def test_at_rest_the_modal_run_is_the_static_state_and_carries_the_weight(modes):
    model = portal()
    u0 = equilibrium(model, "linear")
    out = run_many(model, "linear", "modal", every_coordinate(model), np.zeros((1, 101)), 0.01, u0, modes=modes,
                   quantities=("displacement", "reaction"))
    assert out["status"][0] == "ok"
    np.testing.assert_allclose(out["displacement"][0], np.tile(u0, (101, 1)), rtol=0, atol=1e-12 * np.abs(u0).max())
    vertical = model.reaction_index[:, 1]
    assert out["reaction"][0][:, vertical].sum(axis=1) == pytest.approx(np.full(101, WEIGHT), rel=1e-9)


def test_with_every_mode_the_modal_run_is_newmarks_to_its_integration_error():
    model = portal(elements=2)
    u0 = equilibrium(model, "linear")
    record = read_record(ROOT / "data/records/peer-classic/RSN6_IMPVALL.I_I-ELC180-hor1.AT2")
    outputs = make_outputs(model, ["B", "C"])
    errors = []
    for dt in (0.001, 0.0005):
        ground = on_grid(record, dt, int(round(3.0 / dt)))[None]
        kwargs = dict(alpha=0.5, beta=1e-4, quantities=("displacement",))
        modal = run_many(model, "linear", "modal", outputs, ground, dt, u0, modes=model.n_coordinates, **kwargs)
        newmark = run_many(model, "linear", "newmark", outputs, ground, dt, u0, **kwargs)
        dynamic = newmark["displacement"][0] - newmark["displacement"][0][0]
        errors.append(np.abs(modal["displacement"][0] - newmark["displacement"][0]).max() / np.abs(dynamic).max())
    assert errors[1] < 3e-3  # measured 2.5e-3 at 0.5 ms (1.0e-2 at 1 ms): the gap shrinks as dt²
    assert errors[0] / errors[1] == pytest.approx(4.0, rel=0.05)  # Newmark's second order: the gap is its error  # Newmark's second order: the gap is its error
