"""Portal of FORMATS.md, `linear`, Newmark, 6000 steps: seisframe against OpenSeesPy in the same run.

    python benchmarks/bench_portal.py [--repeat 5] [--runs 16,64,256]

The model is the same in both codes: three members of 4 elements (12 in all), A fixed, D pinned,
500 kg at B, Newmark average acceleration, dt = 0.005 s, 6000 steps, Rayleigh damping, under El Centro
1940 (180) scaled to 3 m/s^2. seisframe's time is one run after the kernels have compiled (they
compile once per process); OpenSeesPy's is its analysis loop (`analyze` calls only, both with the
default per-step factorisation and with the factor-once option). Prints seconds per run and the ratio.

Many runs of one frame (`run_many` with the record scaled differently in each run) go through the
batched kernel (one factor, the runs stepped together, `seisframe.solvers._batch`) on 1 and on 2
threads; their time is the whole `run_many` call (output arrays included) divided by the runs. Each
figure is the best of --repeat.
"""
import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from seisframe.config import FrameSpec, Section  # noqa: E402
from seisframe.model import build_model  # noqa: E402
from seisframe.records import read_record, on_grid, factor_to_pga  # noqa: E402
from seisframe.solvers import make_outputs, natural_modes, rayleigh_coefficients, run_many  # noqa: E402

SECTION = dict(E=2.05e11, A=5.0e-3, I=5.0e-5, rho=7850.0)
NODES = {"A": (0.0, 0.0), "B": (0.0, 3.0), "C": (4.0, 3.0), "D": (4.0, 0.0)}
PAIRS = [("A", "B"), ("B", "C"), ("C", "D")]
DT, STEPS = 0.005, 6000


def ground():
    record = read_record(ROOT / "data/records/peer-classic/RSN6_IMPVALL.I_I-ELC180-hor1.AT2")
    ag = on_grid(record, DT, STEPS) * factor_to_pga(record, 3.0)
    ag[0] = 0.0  # OpenSees starts from zero acceleration
    return ag


def seisframe_model():
    frame = FrameSpec(nodes=NODES, members=[{"from": a, "to": b, "section": "s", "elements": 4} for a, b in PAIRS],
                      supports={"A": "fixed", "D": "pinned"}, masses={"B": 500.0}, gravity=0.0)
    return build_model(frame, {"s": Section(**SECTION)})


def time_seisframe(model, ag, alpha, beta, repeat, formulation="linear", runs=1, workers=None):
    outputs = make_outputs(model, ["B", "C"])
    grounds = ag[None, :] * np.linspace(0.5, 1.5, runs)[:, None] if runs > 1 else ag[None, :]
    u0 = np.zeros(model.n_coordinates)
    kwargs = dict(alpha=alpha, beta=beta, quantities=("displacement", "acceleration"), workers=workers)
    run_many(model, formulation, "newmark", outputs, grounds[:16], DT, u0, **kwargs)  # compile
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        result = run_many(model, formulation, "newmark", outputs, grounds, DT, u0, **kwargs)
        best = min(best, time.perf_counter() - t0)
    return best / runs, result


def time_opensees(ag, alpha, beta, repeat, factor_once):
    from opensees_reference import linear_ground_motion

    frame = {"nodes": NODES, "members": [{"from": a, "to": b, **SECTION, "elements": 4} for a, b in PAIRS],
             "supports": {"A": "fixed", "D": "pinned"}, "hinges": [], "masses": {"B": 500.0}}
    best, out = np.inf, None
    for _ in range(repeat):
        out = linear_ground_motion(frame, ag, DT, STEPS, alpha=alpha, beta=beta, record_nodes=("B",),
                                   factor_once=factor_once)
        best = min(best, out["seconds"])
    return best, out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--runs", default="16,64,256", help="run counts of the batched figures")
    args = parser.parse_args()
    model = seisframe_model()
    omega, _, rigid = natural_modes(model.mass_matrix, model.stiffness)
    alpha, beta = rayleigh_coefficients(omega[rigid:], 0.05, [1, 2])
    ag = ground()
    ours, result = time_seisframe(model, ag, alpha, beta, args.repeat, workers=1)
    ours_ancf, _ = time_seisframe(model, ag, alpha, beta, args.repeat, "ancf", workers=1)
    many = {(runs, workers): time_seisframe(model, ag, alpha, beta, args.repeat, runs=runs, workers=workers)[0]
            for runs in map(int, args.runs.split(",")) for workers in (1, 2)}
    theirs, ref = time_opensees(ag, alpha, beta, args.repeat, False)
    theirs_once, _ = time_opensees(ag, alpha, beta, args.repeat, True)
    ux = result["displacement"][0, :, 0]
    ux_ref = ref["displacement"]["B"][:, 0]
    diff = np.abs(ux - ux_ref).max() / np.abs(ux_ref).max()
    print(f"portal, 12 elements, {model.n_coordinates} coordinates, Newmark, {STEPS} steps of {DT} s")
    print(f"seisframe linear, one run              {ours * 1e3:8.2f} ms  ({ours / STEPS * 1e6:6.2f} us/step)")
    for (runs, workers), t in many.items():
        label = f"{runs} runs, {workers} thread{'s' * (workers > 1)}"
        print(f"seisframe linear, {label:21s}{t * 1e3:8.2f} ms a run  ({t / STEPS * 1e6:6.3f} us/step a run; "
              f"{theirs / t:5.0f}x OpenSeesPy, {theirs_once / t:4.0f}x factor once)")
    for label, t in (("seisframe ancf (Newton), one run", ours_ancf), ("OpenSeesPy, refactor each step", theirs),
                     ("OpenSeesPy, factor once", theirs_once)):
        print(f"{label:39s}{t * 1e3:8.2f} ms  ({t / STEPS * 1e6:6.2f} us/step)")
    print(f"ratio OpenSeesPy / seisframe linear, one run: {theirs / ours:.1f} (factor once: {theirs_once / ours:.1f})")
    print(f"peak |u_x(B)| differs by {diff:.2e} of its peak between the two codes")


if __name__ == "__main__":
    main()
