"""Type stubs of the compiled extension module ``monorail_vbi._monorail_vbi``.

The public names are re-exported by ``monorail_vbi``; the functions without
a leading ``Case`` here are the raw bindings that ``monorail_vbi``'s Python
layer wraps (use those: ``monorail_vbi.run``, ``monorail_vbi.sperling``, …).
"""

import os
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping, Optional, Tuple, Union, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "__version__",
    "CaseError",
    "Case",
    "Grid",
    "sweep_rows",
    "sweep_statistics",
    "sweep_envelope",
    "modes",
    "run",
    "write_run_log",
    "sperling",
    "iso2631",
    "comfort_csv",
]

__version__: str

_Path = Union[str, "os.PathLike[str]"]
_Value = Union[bool, int, float, str, list, tuple, dict, np.generic, np.ndarray]

class CaseError(ValueError):
    """Invalid input; the message names the file, key path and value.

    Attributes
    ----------
    file : str
        The file label (path as given, ``<string>``, or the case label with
        the overrides applied).
    path : str or None
        The dotted key path (``train.speed_kmh``, ``bridge.spans_m[0]``);
        None for syntax and I/O errors.
    detail : str
        The message without the file label.
    """

    file: str
    path: Optional[str]
    detail: str

@final
class Case:
    """A validated case: the typed spec and its resolved TOML tree
    (``train.vehicle_file`` inlined as ``[vehicle]``, data-file paths made
    absolute). Immutable: :meth:`with_overrides` returns a new case.

    A case pickles through its resolved TOML text, label and base directory,
    so it can be shipped to other processes and machines (Dask workers).
    ``Case(text, label, base_dir)`` is :meth:`from_toml_str`.
    """

    def __new__(cls, text: str, label: str = "<string>", base_dir: Optional[_Path] = None) -> "Case": ...
    @classmethod
    def from_toml(cls, path: _Path) -> "Case":
        """Reads, resolves and validates a case file; the path as given is the
        case's label (it is the ``case`` field of ``summary.json``).

        Raises :class:`CaseError` naming the file, key and value."""
        ...
    @classmethod
    def from_toml_str(cls, text: str, label: str = "<string>", base_dir: Optional[_Path] = None) -> "Case":
        """Parses and validates a case given as TOML text. Relative paths in it
        (``train.vehicle_file``, ``irregularity.file``) are taken relative to
        ``base_dir`` (default: the current directory); ``label`` names the
        source in error messages and in ``summary.json``."""
        ...
    def with_overrides(self, overrides: Union[Mapping[str, _Value], Iterable[Tuple[str, _Value]]]) -> "Case":
        """A copy with values set by dotted key path, re-validated, e.g.
        ``case.with_overrides({"train.speed_kmh": 60, "bridge.spans_m[1]": 24.0})``.

        Values are Python bool, int, float, str, lists and dicts (numpy
        scalars and arrays too). Overrides apply to the case as written, so
        overriding ``train.vehicle_file`` re-reads the vehicle. Tyres and
        suspension elements are addressed by name or group:
        ``vehicle.tyres.guide_front.preload_n``,
        ``vehicle.tyres.running.stiffness_n_per_m`` (every running tyre),
        ``vehicle.connections.air_spring.stiffness_n_per_m.y``; a name holds
        over a group. Raises :class:`CaseError` naming the key (unknown key
        or vehicle part with a suggestion, wrong type, value out of range)."""
        ...
    def to_toml(self) -> str:
        """The resolved case as self-contained TOML text
        (``Case.from_toml_str(case.to_toml())`` is the same case)."""
        ...
    def get(self, path: str) -> Any:
        """The value at a dotted key path of the resolved case, a vehicle
        part by its name (``vehicle.tyres.guide_front.preload_n``); ``None``
        when the case does not set it or a group selects several entries
        (defaults are not filled in)."""
        ...
    @property
    def input_hash(self) -> str:
        """SHA-256 (hex) of the resolved case, independent of key order and
        formatting; the ``input_hash`` of ``summary.json``."""
        ...
    @property
    def label(self) -> str:
        """The source label: the path as given, or ``<string>``."""
        ...
    @property
    def base_dir(self) -> Path:
        """Directory against which relative paths are resolved."""
        ...
    @property
    def title(self) -> str:
        """The case title (may be empty)."""
        ...
    def __reduce__(self) -> Tuple[Any, Tuple[str, str, Path]]: ...
    def __eq__(self, other: object, /) -> bool:
        """Same resolved tree, label and base directory."""
        ...
    def __hash__(self) -> int: ...

def modes(case: Case) -> dict[str, Any]:
    """Natural modes of the bridge (see ``monorail_vbi.modes``)."""
    ...

def run(case: Case) -> dict[str, Any]:
    """Runs a case; a dict of arrays and ``summary_json`` (see
    ``monorail_vbi.run``, which wraps it in a ``Result``)."""
    ...

def write_run_log(
    case: Case, path: _Path, level: str = "full", history_rate_hz: float = 200.0
) -> Tuple[str, Optional[dict[str, Any]]]:
    """Runs a case with an MCAP log; the summary JSON text and the log's
    counts (see ``monorail_vbi.Result.write_mcap``)."""
    ...

def sperling(acc: npt.NDArray[np.float64], fs_hz: float, direction_name: str) -> str:
    """Sperling index as JSON (see ``monorail_vbi.sperling``)."""
    ...

def iso2631(
    acc: npt.NDArray[np.float64],
    fs_hz: float,
    weighting_name: str,
    window: Optional[Tuple[int, int]] = None,
) -> str:
    """ISO 2631-1 evaluation as JSON (see ``monorail_vbi.iso2631``)."""
    ...

def comfort_csv(path: _Path, direction_name: str) -> str:
    """Comfort indices of a CSV file as JSON (see ``monorail_vbi.comfort_csv``)."""
    ...

@final
class Grid:
    """A parsed sweep grid: the base case and the axes (``docs/sweeps.md``).

    Pickles through its text and its resolved base case, so a grid read
    from a file is rebuilt on another machine without reading files there.
    ``Grid(text, label, base_dir, base_case)`` is :meth:`from_toml_str`.
    """

    def __new__(
        cls,
        text: str,
        label: str = "<string>",
        base_dir: Optional[_Path] = None,
        base_case: Optional[Case] = None,
    ) -> "Grid": ...
    @classmethod
    def from_toml(cls, path: _Path) -> "Grid":
        """Reads a grid file; its ``base_case`` is read relative to it.
        Raises :class:`CaseError` naming the grid key."""
        ...
    @classmethod
    def from_toml_str(
        cls,
        text: str,
        label: str = "<string>",
        base_dir: Optional[_Path] = None,
        base_case: Optional[Case] = None,
    ) -> "Grid":
        """Parses grid TOML text; ``base_case`` is relative to ``base_dir``
        (default: the current directory) unless a :class:`Case` is given."""
        ...
    @classmethod
    def from_dict(cls, grid: Mapping[str, Any], base_dir: Optional[_Path] = None) -> "Grid":
        """A grid from a dict shaped like the grid file (``base_case`` a
        :class:`Case` or a path, ``axes`` by dotted key path, ``zip``,
        ``title``); axes keep the dict's order."""
        ...
    def validate(self, strict: bool = True) -> int:
        """Checks every grid point against the base case; raises
        :class:`CaseError` naming the axis of the first invalid point. With
        ``strict=False``, the check a sweep makes: only bad key paths and
        values of the wrong type raise, and the number of points the case's
        semantic checks reject (out of range, a bad combination; a sweep
        records them as failed rows) is returned (0 when strict)."""
        ...
    def __len__(self) -> int:
        """The number of grid points."""
        ...
    @property
    def axes(self) -> list[Tuple[str, list[Any]]]:
        """``(key path, values)`` of each axis, in order."""
        ...
    def point(self, k: int) -> dict[str, Any]:
        """Axis values at grid point ``k`` (zero-based, expansion order)."""
        ...
    def case(self, k: int) -> Case:
        """The case at grid point ``k``."""
        ...
    @property
    def base_case(self) -> Case:
        """The base case."""
        ...
    @property
    def label(self) -> str:
        """The file path as given, ``<string>`` or ``<dict>``."""
        ...
    @property
    def title(self) -> str:
        """The grid's title."""
        ...
    @property
    def hash(self) -> str:
        """SHA-256 (hex) of the resolved grid (``grid_hash`` of the manifest)."""
        ...
    @property
    def statistics_over(self) -> list[str]:
        """The sample axes of the Monte Carlo statistics (``statistics_over``;
        by default ``irregularity.seed`` when it has several values)."""
        ...
    def to_toml(self) -> str:
        """The grid text (for a dict, the text made from it)."""
        ...
    def __reduce__(self) -> Tuple[Any, Tuple[str, str, Path, Case]]: ...

def sweep_envelope(
    grid: Grid,
    key: str,
    lo: float,
    hi: float,
    step: Optional[float] = None,
    tolerance: Optional[float] = None,
    quantile: Optional[float] = None,
    confidence: Optional[float] = None,
    jobs: int = 0,
    out: Optional[_Path] = None,
    resume: bool = False,
) -> str:
    """The design-envelope search of every variant of ``grid`` as JSON
    ``{"columns", "rows"}`` (see ``monorail_vbi.envelope``)."""
    ...

def sweep_statistics(grid: Grid, columns: list[str], rows_json: list[str]) -> str:
    """Monte Carlo statistics of results rows (JSON objects) grouped over the
    grid's sample axes, as JSON ``{"columns", "rows"}`` (see
    ``monorail_vbi.statistics``)."""
    ...

def sweep_rows(
    grid: Grid,
    points: Optional[list[int]] = None,
    jobs: int = 0,
    progress: bool = False,
    callback: Optional[Callable[[int, int], object]] = None,
) -> dict[str, Any]:
    """Runs grid points (all for None) on ``jobs`` threads (0: all cores),
    GIL released, Ctrl-C honoured; ``callback(done, total)`` as cases
    finish; ``columns``, ``rows`` (``(index, JSON text)`` pairs in index
    order), ``state``, ``counts``, ``warnings`` (see
    ``monorail_vbi.sweep``)."""
    ...
