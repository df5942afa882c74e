"""monorail-vbi: straddle-monorail vehicle-bridge interaction engine.

The engine is written in Rust; this package is a thin layer over its
compiled extension module ``monorail_vbi._monorail_vbi``. Every long call
(modes, runs, sweeps, indices) releases the GIL. No thread pool is built at
import; a sweep builds its own and drops it when it returns, so the module
is safe to use in processes started with ``spawn`` or ``forkserver`` (use
those, not ``fork``, for process pools: see ``docs/python.md``).

>>> import monorail_vbi as mv
>>> case = mv.Case.from_toml("cases/chongqing-pc-22m.toml")     # doctest: +SKIP
>>> r = mv.run(case.with_overrides({"train.speed_kmh": 80}))      # doctest: +SKIP
>>> r.point("s1-mid").disp_vertical_m.min()                      # doctest: +SKIP
>>> df = mv.sweep({"base_case": case, "axes": {"train.speed_kmh": [40, 60, 80]}},
...               as_frame=True)                                  # doctest: +SKIP

``monorail_vbi.distributed.sweep(grid, client)`` runs a sweep on a Dask
cluster (``pip install ".[dask]"`` from the clone; not imported by this package).
"""

from __future__ import annotations

import os
from typing import Any, Dict, Union

from . import _monorail_vbi as _native
from ._monorail_vbi import Case, CaseError, Grid, __version__
from ._envelope import envelope
from ._sweep import as_grid, statistics, sweep
from .indices import ComfortColumn, ComfortCsv, Iso2631Result, SperlingIndex, comfort_csv, iso2631, sperling
from .result import POINT_QUANTITIES, Car, Point, Result

__all__ = [
    "Case",
    "CaseError",
    "__version__",
    "Grid",
    "as_grid",
    "sweep",
    "statistics",
    "envelope",
    "modes",
    "run",
    "Result",
    "Point",
    "Car",
    "POINT_QUANTITIES",
    "sperling",
    "iso2631",
    "SperlingIndex",
    "Iso2631Result",
    "comfort_csv",
    "ComfortCsv",
    "ComfortColumn",
]

CaseLike = Union[Case, str, "os.PathLike[str]"]


def _as_case(case: CaseLike) -> Case:
    """A :class:`Case`, read from a file when given a path."""
    if isinstance(case, Case):
        return case
    if isinstance(case, (str, os.PathLike)):
        return Case.from_toml(case)
    raise TypeError(f"expected a monorail_vbi.Case or the path of a case file, got {type(case).__name__}")


def modes(case: CaseLike) -> Dict[str, Any]:
    """Natural modes of the bridge of a case.

    Builds the FE model of ``[bridge]`` and keeps the modes ``[modal]`` asks
    for, mass-normalised (Φᵀ M Φ = I) on the full DOFs (6 per node: ux, uy,
    uz, rx, ry, rz; x along the track, y left, z up).

    Parameters
    ----------
    case : Case or str or os.PathLike
        The case, or the path of its TOML file.

    Returns
    -------
    dict
        ``frequencies_hz`` (n,), ``omega`` (n,) in rad/s, ``damping_ratio``
        (n,), ``effective_mass_fraction`` (n, 3) and
        ``cumulative_mass_fraction`` (n, 3) along x, y, z, ``shapes``
        (n_full, n), ``node_xyz`` (n_nodes, 3) in m, ``kinds`` and
        ``components`` (lists of n str), ``total_mass_kg``, ``dofs`` (free
        DOFs) and ``warnings`` (list of str). Arrays are float64.

    Raises
    ------
    CaseError
        The case is invalid; the message names the file, key and value, and
        the exception has ``file``, ``path`` (the dotted key) and ``detail``.
    """
    return _native.modes(_as_case(case))


def run(case: CaseLike) -> Result:
    """Simulates the train crossing the bridge, as ``monorail-vbi run`` does.

    The GIL is released while the case runs, so other Python threads go on
    meanwhile (and several runs can go on in threads at once).

    Parameters
    ----------
    case : Case or str or os.PathLike
        The case (needs ``[train]`` and a vehicle), or the path of its file.

    Returns
    -------
    Result
        Time histories as numpy arrays, the cars, the static reference and
        ``indices``, the content of ``summary.json``.

    Raises
    ------
    CaseError
        The case is invalid (e.g. it has no train).
    RuntimeError
        The computation failed (divergence, a singular system).
    """
    c = _as_case(case)
    return Result(c, _native.run(c))
