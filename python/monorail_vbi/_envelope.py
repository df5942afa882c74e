"""Design envelopes from Python: the search of ``monorail-vbi envelope``
(the Rust core's, with the GIL released), returned as the rows of
``envelope.jsonl``."""

from __future__ import annotations

import json
import os
from typing import Any, Optional, Tuple, Union

from ._monorail_vbi import sweep_envelope as _sweep_envelope
from ._sweep import GridLike, as_grid, rows_frame

__all__ = ["envelope"]


def envelope(
    grid_or_path: GridLike,
    key: str,
    over: Tuple[float, float],
    step: Optional[float] = None,
    tolerance: Optional[float] = None,
    quantile: Optional[float] = None,
    confidence: Optional[float] = None,
    jobs: Optional[int] = None,
    out: Optional[Union[str, "os.PathLike[str]"]] = None,
    resume: bool = False,
    as_frame: bool = False,
) -> Any:
    """The design envelope of every variant of a grid: the intervals of the
    scalar ``key`` (``"train.speed_kmh"``) in which every judged index holds
    its limit, and the index that governs each boundary — what
    ``monorail-vbi envelope GRID --search KEY=LO..HI`` writes to
    ``envelope.jsonl`` (``docs/sweeps.md``, *Design envelopes*).

    The range is scanned every ``step`` and each change between pass and
    fail refined by bisection to ``tolerance``; every passing interval is
    reported (responses are not monotonic in speed). A grid with Monte
    Carlo sample axes (an ``irregularity.seed`` axis or
    ``statistics_over``) groups its points into variants; each evaluation
    runs every sample and judges the ``quantile`` (default 0.95) of each
    index's utilisation, or with ``confidence`` a distribution-free upper
    bound of it (59 samples for the 95 % value at 95 % confidence).

    Parameters
    ----------
    grid_or_path : Grid, str, os.PathLike or dict
        The grid (:func:`as_grid`); ``key`` must not be one of its axes.
    key : str
        The searched key path, a number in the case.
    over : (float, float)
        Lower and upper end of the search.
    step, tolerance : float, optional
        Scan step (default a tenth of the range) and final bracket width
        (default a tenth of the step).
    quantile, confidence : float, optional
        The Monte Carlo criterion (only for a grid with sample axes).
    jobs : int, optional
        Worker threads (default: all cores).
    out : str or os.PathLike, optional
        Also write ``envelope.csv``, ``envelope.jsonl`` and the run journal
        there; ``resume=True`` continues a search killed in ``out``.
    as_frame : bool
        Return a pandas DataFrame instead of a list of dicts.

    Returns
    -------
    list of dict or pandas.DataFrame
        One row per passing interval of each variant (``from``, ``to``,
        their governing indices, the margin past the upper boundary,
        ``runs``, ``samples``, ``criterion``, ``confidence``, ``status``);
        a variant passing nowhere has one row with status ``none-passes``,
        one whose run failed status ``failed`` and its ``error``.

    Raises
    ------
    ValueError
        An empty or unsearchable range.
    CaseError
        An unknown or non-numeric key, a key that is an axis, a criterion
        the samples cannot support.
    """
    g = as_grid(grid_or_path)
    lo, hi = (float(x) for x in over)
    text = _sweep_envelope(
        g,
        key,
        lo,
        hi,
        step=None if step is None else float(step),
        tolerance=None if tolerance is None else float(tolerance),
        quantile=quantile,
        confidence=confidence,
        jobs=int(jobs or 0),
        out=None if out is None else os.fspath(out),
        resume=resume,
    )
    t = json.loads(text)
    rows = [dict(zip(t["columns"], r)) for r in t["rows"]]
    return rows_frame(t["columns"], rows) if as_frame else rows
