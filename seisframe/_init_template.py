"""``seisframe init``: a commented starting campaign file, the portal frame under two shipped records.

The record paths of the file are relative to its folder, like every path of a campaign file: they are
computed when the file is written, from its folder to the records shipped in the repository's
``data/records``, and the file's comments give that folder's absolute path, to fix them by if the file
is moved without the records.
"""
from __future__ import annotations

import os
from pathlib import Path
from string import Template

from ._errors import SeisframeError

__all__ = ["RECORDS", "records_folder", "starting_campaign", "write_starting_campaign"]

RECORDS = {
    "elcentro-180": "peer-classic/RSN6_IMPVALL.I_I-ELC180-hor1.AT2",
    "corralitos-000": "peer-classic/RSN753_LOMAP_CLS000-hor1.AT2",
}
"""The records of the starting campaign: name -> file under ``data/records``."""

_TEMPLATE = Template('''\
# A starting campaign written by `seisframe init` (seisframe $version): the portal frame of
# docs/campaign-file.md (two steel columns and a beam, 4 elements a member) under El Centro 1940 (180)
# and Loma Prieta Corralitos 1989 (000) at three PGAs, two damping ratios and two beam inertias:
# 2 x 2 x 3 x 2 = 24 runs.  Units are SI throughout; every key is described, with its default, in
# docs/campaign-file.md.  Next:
#   seisframe check $name    # validate; print the model, its frequencies and the run plan
#   seisframe run $name      # run; write [output] path
#
# Paths (the record files, [output] path) are relative to this file's folder.  `seisframe init`
# computed the record paths from where it wrote this file to the records shipped with seisframe, in
#   $records
# If you move this file without them, write the new relative (or absolute) paths.

title = "Portal frame, El Centro and Corralitos"   # free text, kept in the result (default "")

[sections.column]           # a named cross section; members refer to it by its name (required)
E = 2.05e11                 # Young's modulus, Pa (required)
A = 5.0e-3                  # area, m^2 (required)
I = 5.0e-5                  # second moment of area, m^4 (required)
rho = 7850.0                # density, kg/m^3 (required)

[sections.beam]             # the beam's own section (the same steel), so that [variants] varies it alone
E = 2.05e11
A = 5.0e-3
I = 5.0e-5
rho = 7850.0

# [hinge_laws.base]        # optional: the moment-rotation law of a plastic hinge, named like a section
# law = "bilinear"          # elastic-plastic | bilinear (OpenSees Steel01) | imk (OpenSees IMKBilin)
# yield_moment = 1.6e5      # M_y, N m (a steel section of this size: Z F_y ~ 4.7e-4 m^3 x 355 MPa)
# stiffness = 2.05e8        # K, N m/rad: a spring in series with the member: n 6EI/L, n = 10 (here 6EI/L = 2.05e7)
# hardening = 0.02          # post-yield / elastic stiffness (bilinear); imk takes theta_p, theta_pc, capping...
# and in a member's table: plastic_hinges = { start = "base" }   # a hinge at its `from` end (`end` = its `to`)

[frame]
nodes = { A = [0.0, 0.0], B = [0.0, 3.0], C = [4.0, 3.0], D = [4.0, 0.0] }   # name = [x, y], m (required)
members = [                 # straight members, each meshed into `elements` equal elements (default 1)
  { from = "A", to = "B", section = "column", elements = 4 },
  { from = "B", to = "C", section = "beam", elements = 4 },
  { from = "C", to = "D", section = "column", elements = 4 },
]
supports = { A = "fixed", D = "pinned" }   # fixed | pinned | roller (y held); default: none
hinges = []                 # nodes whose members meet through a revolute joint (default: none)
masses = { B = 500.0 }      # lumped masses, kg (default: none)
loads = { C = [0.0, -1000.0] }   # nodal forces [Fx, Fy], N: the static load, held during the dynamics (default: none)
gravity = 9.81              # m/s^2 along -y; 0 switches it off (default 9.81)

[variants]                  # optional: a grid over dotted paths of this file, one variant per combination
"sections.beam.I" = [5.0e-5, 1.0e-4]       # m^4: the beam's inertia, twice (the columns keep theirs)

[damping]                   # optional (default: undamped)
zeta = [0.02, 0.05]         # damping ratios (0.02 is 2 %), Rayleigh-fitted at `modes`
modes = [1, 2]              # flexible modes the ratios are fitted at, counted from 1 (default [1, 2])
# alpha = [0.5]  beta = [1e-4]   instead of zeta: explicit Rayleigh pairs, 1/s and s

[[records]]                 # one table a ground-motion component: the record axis
name = "elcentro-180"       # the record's name in the result (required)
file = "$elcentro"
# units = "g"               # g | m/s2 | gal: only where the file does not say (AT2 files are in g)
# channel = "EW"            # picks one trace of a multi-trace ObsPy file
# direction = "x"           # x, horizontal (default) | y, vertical

[[records]]
name = "corralitos-000"
file = "$corralitos"

[processing]                # optional, applied to every record in this order; every step off by default
# remove_mean = false       # subtract the mean
# baseline = 1              # degree of the polynomial baseline removed (default: none)
# taper = 0.05              # fraction cosine-tapered at each end (default 0)
# bandpass = [0.1, 25.0]    # zero-phase Butterworth corners, Hz (default: none)
# filter_order = 4          # of the band-pass (default 4)
# resample = true           # anti-aliased resampling onto a coarser analysis step (default true)

[scale]                     # the scale axis: one of pga | factor | sa (default: factor = [1.0])
pga = [0.5, 1.0, 1.69]      # target peak ground acceleration, m/s^2
# factor = [0.5, 1.0, 2.0]  # plain factors
# sa = [1.0, 2.0]           # target Sa(T, 5 %), m/s^2, at `period`, s (default: each variant's first period)
time = 1.0                  # time-axis factor (default 1.0; 0.125 for a 1/8-scale model)

[analysis]
type = "dynamic"            # dynamic (default) | static | modal
formulation = "ancf"        # ancf, large displacement (default) | linear | pdelta (linear about the static state)
integrator = "newmark"      # newmark (default) | hht | central-difference | modal (linear and pdelta only)
dt = 0.005                  # step, s (default: the smallest record step after time scaling)
duration = 30.0             # s (default: the longest record)
initial = "static"          # static, from equilibrium under gravity and loads (default) | undeformed
modes = 6                   # modes computed and stored (default 6)
# hht_alpha = -0.05         # alpha of HHT, in [-1/3, 0] (default -0.05)
# tolerance = 1e-8          # Newton: residual below tolerance x force level (default 1e-8)
# max_iterations = 25       # Newton iterations a step may take (default 25)

[output]
path = "$output"            # the result file (default "results/<this file's stem>.nc")
nodes = ["B", "C"]          # named nodes kept (default: every named node; "all": every mesh node)
quantities = ["displacement", "acceleration"]   # also "velocity", "reaction" (default: these two)
every = 1                   # keep every n-th step (default 1)
histories = true            # false: only what has no time axis (peaks, status...) (default true)
''')


def records_folder() -> Path:
    """The records shipped with seisframe: ``data/records`` of the repository the package is in.

    Raises
    ------
    SeisframeError
        When they are not there (an install without the repository's ``data`` folder).
    """
    folder = Path(__file__).resolve().parents[1] / "data" / "records"
    missing = [f for f in RECORDS.values() if not (folder / f).is_file()]
    if missing:
        raise SeisframeError(f"{folder / missing[0]}: the records shipped with seisframe are not there "
                             "(an install without the repository's data/records folder)")
    return folder


def _relative(target: Path, folder: Path) -> str:
    """`target` relative to `folder`, in TOML-safe forward slashes (absolute across drives)."""
    try:
        return Path(os.path.relpath(target, folder)).as_posix()
    except ValueError:  # another drive (Windows): no relative path
        return target.as_posix()


def starting_campaign(path) -> str:
    """The text of the starting campaign, its record paths relative to the folder of `path`.

    Parameters
    ----------
    path : str or Path
        Where the file will be written.
    """
    from . import __version__

    path = Path(path).absolute()
    folder, records = path.parent, records_folder()
    files = {name: _relative(records / file, folder) for name, file in RECORDS.items()}
    return _TEMPLATE.substitute(version=__version__, name=path.name, records=records,
                                elcentro=files["elcentro-180"], corralitos=files["corralitos-000"],
                                output=f"{path.stem}.nc")


def write_starting_campaign(path, force: bool = False) -> Path:
    """Write the starting campaign to `path` (its folder made if missing).

    Parameters
    ----------
    path : str or Path
        The campaign file to write.
    force : bool
        Overwrite an existing file.

    Raises
    ------
    SeisframeError
        The file exists and `force` is false, or it cannot be written.
    """
    path = Path(path)
    if path.is_dir():
        raise SeisframeError(f"{path}: is a folder, not a campaign file")
    if path.exists() and not force:
        raise SeisframeError(f"{path}: exists; use --force to overwrite it")
    text = starting_campaign(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
    except OSError as error:
        raise SeisframeError(f"{path}: cannot write the campaign file ({error.strerror})") from None
    return path
