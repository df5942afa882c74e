"""Sweeps on a Dask cluster: the grid is split into chunks of grid points,
each chunk runs in Rust on a Dask worker (as :func:`monorail_vbi.sweep`
runs a whole grid), and the rows come back as one DataFrame, equal bit for
bit to the local sweep's.

Needs ``dask[distributed]`` and ``pandas`` (``pip install ".[dask]"`` in
the clone); ``import monorail_vbi`` does not import them, nor
does this module until :func:`sweep` is called.

>>> from dask.distributed import Client, LocalCluster               # doctest: +SKIP
>>> import monorail_vbi.distributed as mvd                         # doctest: +SKIP
>>> with LocalCluster(n_workers=4, threads_per_worker=1) as cluster, Client(cluster) as client:
...     df = mvd.sweep("studies/speed.toml", client)                # doctest: +SKIP

Each task carries the grid pickled as its TOML text and its resolved base
case (vehicle inlined, data-file paths absolute: such a file must exist on
the workers), so the workers read no grid or case file. Start worker
processes with ``spawn`` or ``forkserver`` (the default of ``distributed``
is ``spawn``): rayon thread pools do not survive ``fork``.
"""

from __future__ import annotations

from typing import Any, Dict, List, Optional, Tuple

from ._monorail_vbi import Grid
from ._monorail_vbi import sweep_rows as _sweep_rows
from ._sweep import GridLike, _decode, as_grid, rows_frame

__all__ = ["sweep", "split_points", "run_chunk"]

#: Chunks per worker thread by default: enough for the scheduler to balance
#: cases of unequal cost, few enough that per-task overhead stays small.
CHUNKS_PER_THREAD = 4


def split_points(n_points: int, n_chunks: int) -> List[List[int]]:
    """Grid points ``0..n_points`` in ``n_chunks`` interleaved chunks, as
    ``monorail-vbi sweep --shard i/n`` splits a grid: chunk ``i`` holds the
    points ``k`` with ``k % n_chunks == i``. Interleaving balances the chunks
    when run time grows along an axis. Empty chunks are left out."""
    if n_chunks < 1:
        raise ValueError(f"n_chunks = {n_chunks}: at least 1")
    return [list(range(i, n_points, n_chunks)) for i in range(min(n_chunks, n_points))]


def run_chunk(grid: Grid, points: List[int], jobs: int = 1) -> Tuple[List[str], List[Tuple[int, Dict[str, Any]]]]:
    """Runs grid points ``points`` of ``grid`` in this process (on ``jobs``
    threads, GIL released) and returns ``(columns, [(index, row), ...])``:
    one Dask task. The columns are the whole grid's, whichever points."""
    return _decode(_sweep_rows(grid, list(points), jobs, False))


def sweep(
    grid: GridLike,
    client: Any,
    chunks: Optional[int] = None,
    jobs_per_task: int = 1,
    as_frame: bool = True,
) -> Any:
    """Runs a sweep on the Dask cluster of ``client`` and gathers the rows.

    The grid is parsed and every grid point checked here, on the client,
    before anything is submitted, as :func:`monorail_vbi.sweep` does (a bad
    axis key path or a value of the wrong type raises :class:`CaseError`;
    a point the case's checks reject becomes a failed row).
    It is then split into ``chunks`` interleaved chunks of grid points
    (:func:`split_points`); each is one task (:func:`run_chunk`) that runs
    its points in Rust on a worker. The rows are sorted by grid point, so
    the result is the local :func:`monorail_vbi.sweep`'s, bit for bit,
    whatever the cluster, the chunks and the threads.

    Parameters
    ----------
    grid : Grid, str, os.PathLike or dict
        As for :func:`monorail_vbi.sweep`.
    client : distributed.Client
        A client of the cluster (``LocalCluster``, dask-jobqueue's
        ``SLURMCluster``/``PBSCluster``, dask-kubernetes, ...).
    chunks : int, optional
        Number of tasks (default: 4 per worker thread of the cluster, at
        most one per grid point).
    jobs_per_task : int
        Threads of the rayon pool each task builds (default 1). A worker
        with ``nthreads`` threads runs that many tasks at once, so 1 keeps
        one solver per worker thread; raise it with fewer, larger chunks
        and workers started with ``nthreads=1``.
    as_frame : bool
        A pandas DataFrame (default) or a list of dicts.

    Returns
    -------
    pandas.DataFrame or list of dict
        The rows of :func:`monorail_vbi.sweep`, in grid-point order.
    """
    if not isinstance(jobs_per_task, int) or jobs_per_task < 1:
        raise ValueError(f"jobs_per_task = {jobs_per_task!r}: a whole number of threads >= 1")
    g = as_grid(grid)
    g.validate(strict=False)
    n = len(g)
    if chunks is None:
        threads = sum(client.nthreads().values()) or 1
        chunks = CHUNKS_PER_THREAD * threads
    parts = split_points(n, chunks)
    futures = [client.submit(run_chunk, g, part, jobs_per_task, pure=False) for part in parts]
    try:
        results = client.gather(futures)
    except BaseException:
        # Ctrl-C or a failed task: nothing more runs for this sweep.
        client.cancel(futures)
        raise
    columns = results[0][0]
    if any(c != columns for c, _ in results):
        raise RuntimeError("the tasks returned different columns (workers on different monorail-vbi versions?)")
    rows = sorted((pair for _, part in results for pair in part), key=lambda p: p[0])
    if [k for k, _ in rows] != list(range(n)):
        raise RuntimeError(f"the tasks returned {len(rows)} rows for the {n} grid points")
    plain = [r for _, r in rows]
    return rows_frame(columns, plain) if as_frame else plain
