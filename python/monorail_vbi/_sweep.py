"""Parameter sweeps from Python: the grid points run in parallel in Rust,
with the GIL released, and come back as the rows ``monorail-vbi sweep``
writes to ``results.jsonl``.

Grid parsing, expansion, validation, execution and the rows all come from
the Rust core (the same code as the CLI); this module only turns the rows'
JSON text into dicts or a DataFrame.
"""

from __future__ import annotations

import json
import os
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

from ._monorail_vbi import Grid
from ._monorail_vbi import sweep_rows as _sweep_rows
from ._monorail_vbi import sweep_statistics as _sweep_statistics

__all__ = ["Grid", "GridLike", "sweep", "statistics", "as_grid", "rows_frame"]

#: What :func:`sweep` accepts as a grid.
GridLike = Union[Grid, str, "os.PathLike[str]", Mapping[str, Any]]


def as_grid(grid: GridLike, base_dir: Optional[Union[str, "os.PathLike[str]"]] = None) -> Grid:
    """A :class:`Grid` from a grid, the path of a grid file, grid TOML text
    or a dict shaped like the grid file.

    A ``str`` is TOML text when it contains a newline or ``=`` and a path
    otherwise. Relative paths in TOML text or a dict (``base_case``) are
    taken from ``base_dir`` (default: the current directory); in a dict,
    ``base_case`` may be a :class:`Case`.

    Raises :class:`CaseError` naming the grid key (an unknown key, a bad
    axis or zip group, a base case that cannot be read).
    """
    if isinstance(grid, Grid):
        return grid
    if isinstance(grid, Mapping):
        return Grid.from_dict(dict(grid), base_dir=base_dir)
    if isinstance(grid, str) and ("\n" in grid or "=" in grid):
        return Grid.from_toml_str(grid, base_dir=base_dir)
    if isinstance(grid, (str, os.PathLike)):
        return Grid.from_toml(grid)
    raise TypeError(
        "expected a monorail_vbi.Grid, the path of a grid file, grid TOML text or a dict, "
        f"got {type(grid).__name__}"
    )


def _decode(native: Dict[str, Any]) -> Tuple[List[str], List[Tuple[int, Dict[str, Any]]]]:
    """Columns and ``(index, row dict)`` pairs of a native result."""
    return native["columns"], [(k, json.loads(text)) for k, text in native["rows"]]


def rows_frame(columns: Sequence[str], rows: Sequence[Mapping[str, Any]]) -> Any:
    """The rows as a pandas DataFrame with the results' columns in order
    (one row per case; JSON ``null``, i.e. missing or non-finite, as NaN
    in numeric columns)."""
    import pandas as pd

    return pd.DataFrame.from_records(list(rows), columns=list(columns))


def sweep(
    grid_or_path: GridLike,
    jobs: Optional[int] = None,
    progress: Union[bool, Callable[[int, int], Any]] = True,
    as_frame: bool = False,
    points: Optional[Sequence[int]] = None,
) -> Any:
    """Runs a parameter sweep with the coupled solver, as
    ``monorail-vbi sweep`` does, and returns its result rows.

    The cases run in parallel in Rust on a thread pool built for this call
    (and dropped when it returns), with the GIL released. Every grid point
    is built and validated first: a bad axis key path or a value of the
    wrong type raises :class:`CaseError` naming its axis before anything
    runs. A point the case's checks reject (out of range, a bad
    combination) and a case that fails (divergence, a singular system) are
    rows with ``status = "failed"`` and their ``error``; the sweep goes on.
    (``Grid.validate()`` is the strict check that refuses such points.)

    Parameters
    ----------
    grid_or_path : Grid, str, os.PathLike or dict
        A grid (:func:`as_grid`): the path of a grid file, grid TOML text,
        or a dict shaped like the grid file, e.g. ``{"base_case": case,
        "axes": {"train.speed_kmh": [40, 60, 80]}, "zip": [...]}``.
    jobs : int, optional
        Worker threads (default: all cores). Rows do not depend on it.
    progress : bool or callable
        ``True``: a progress report on stderr, a bar (rate, ETA) when it is
        a terminal, plain lines (every 5 % of the cases or 30 s) when it is
        not. A callable: ``progress(done, total)`` is called on the calling
        thread as cases finish (at most every 0.1 s, and once at the end)
        and nothing is drawn, e.g. to drive tqdm in Jupyter::

            from tqdm.auto import tqdm
            with tqdm(total=len(grid), unit="case") as bar:
                rows = mv.sweep(grid, progress=lambda done, total: bar.update(done - bar.n))

        An exception raised by the callable stops the sweep as Ctrl-C does
        and is raised. ``False``: nothing.
    as_frame : bool
        Return a pandas DataFrame (needs pandas: ``pip install pandas``)
        instead of a list of dicts.
    points : sequence of int, optional
        Only these grid points (zero-based indices, expansion order).

    Returns
    -------
    list of dict or pandas.DataFrame
        One row per case in grid-point order, exactly the objects of
        ``results.jsonl`` (``json.loads`` of each line): ``case_id``, each
        axis by its key path, the solver's columns (headline indices,
        ``beam<b>.span<s>.*``, ``car<k>.*``, ``n_steps``, ``dt_s``;
        ``docs/sweeps.md``), ``status`` (``ok`` or ``failed``) and
        ``error``. Missing and non-finite values are ``None``.

    Raises
    ------
    CaseError
        The grid or one of its points is invalid.
    KeyboardInterrupt
        Ctrl-C: the running cases finish, no other starts, and nothing is
        returned (within about 0.1 s of the last running case).
    """
    if jobs is not None and (not isinstance(jobs, int) or jobs < 1):
        raise ValueError(f"jobs = {jobs!r}: a whole number of threads >= 1 (or None for all cores)")
    g = as_grid(grid_or_path)
    pts = None if points is None else [int(k) for k in points]
    if callable(progress):
        native = _sweep_rows(g, pts, jobs or 0, False, progress)
    else:
        native = _sweep_rows(g, pts, jobs or 0, bool(progress))
    columns, rows = _decode(native)
    plain = [r for _, r in rows]
    return rows_frame(columns, plain) if as_frame else plain


def statistics(grid_or_path: GridLike, rows: Any, as_frame: bool = False) -> Any:
    """Monte Carlo statistics of a sweep's rows, per group of grid points
    that share every axis value except the sample axes
    (``Grid.statistics_over``: the grid's ``statistics_over``, by default
    ``irregularity.seed`` when it has several values) — what the CLI
    writes to ``stats.csv`` / ``stats.jsonl`` (``docs/sweeps.md``).

    For every numeric column: ``<column>_mean``, ``_std`` (sample, n − 1),
    ``_p05``, ``_p50``, ``_p95`` (linear interpolation between order
    statistics, NumPy's default), ``_min``, ``_max`` over the cases with
    status ``ok`` and a finite value; for a boolean column (``lift_off``)
    ``<column>_fraction`` of true. Each group also gives ``n_cases``,
    ``n_ok`` and ``n_failed``.

    Parameters
    ----------
    grid_or_path : Grid, str, os.PathLike or dict
        The grid the rows come from (:func:`as_grid`).
    rows : list of dict or pandas.DataFrame
        The rows of :func:`sweep` (or of ``results.jsonl``).
    as_frame : bool
        Return a pandas DataFrame instead of a list of dicts.

    Returns
    -------
    list of dict or pandas.DataFrame
        One row per group, groups in the order of their first case; a
        statistic without samples (or the ``std`` of one) is ``None``.
        Without sample axes, every grid point is its own group.
    """
    g = as_grid(grid_or_path)
    if hasattr(rows, "to_dict") and hasattr(rows, "columns"):
        columns = [str(c) for c in rows.columns]
        records = rows.to_dict("records")
    else:
        records = list(rows)
        columns = list(records[0].keys()) if records else []

    def plain(v: Any) -> Any:
        # A frame holds missing values as NaN, which JSON cannot carry.
        if isinstance(v, float) and v != v:
            return None
        return v.item() if hasattr(v, "item") else v

    texts = [json.dumps({k: plain(v) for k, v in r.items()}) for r in records]
    t = json.loads(_sweep_statistics(g, columns, texts))
    out = [dict(zip(t["columns"], r)) for r in t["rows"]]
    return rows_frame(t["columns"], out) if as_frame else out
