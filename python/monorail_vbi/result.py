"""Time histories and indices of one run: :class:`Result`, :class:`Point`,
:class:`Car`.

Every array is ``float64``. Histories are ``(n_samples,)``; stacks of
channels are ``(n_samples, n_channels)`` with one column per channel, in the
order of the matching ``*_names`` list. Sample ``i`` of every history is at
``time_s[i]``.
"""

from __future__ import annotations

import json
import os
import warnings
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Union

import numpy as np

from . import _monorail_vbi as _native
from ._monorail_vbi import Case

__all__ = ["Result", "Point", "Car", "POINT_QUANTITIES"]

#: The histories recorded at every observation point (:class:`Point`
#: attributes, and the last part of the ``bridge/...`` series names).
POINT_QUANTITIES = (
    "disp_vertical_m",
    "disp_lateral_m",
    "torsion_rad",
    "rotation_rad",
    "vel_vertical_mps",
    "vel_lateral_mps",
    "acc_vertical_mps2",
    "acc_lateral_mps2",
)


@dataclass(frozen=True)
class Point:
    """An observation point on a track beam and its histories.

    Attributes
    ----------
    beam, span : int
        Track-beam and span index (0-based).
    name : str
        Unique on its beam: ``s<span>-start``, ``-q1``, ``-mid``, ``-q3``,
        ``-end`` for the default points, or the name given in ``[output]``.
    x_m, span_length_m : float
        Position along the track and length of its span, m.
    role : str
        ``start``, ``quarter``, ``mid``, ``three-quarter``, ``end`` or
        ``user``.
    disp_vertical_m, disp_lateral_m : numpy.ndarray
        Displacement of the shear centre, m, ``(n_samples,)``.
    torsion_rad : numpy.ndarray
        Torsion angle about the beam axis, rad.
    rotation_rad : numpy.ndarray
        Vertical bending rotation, rad (the beam-end rotation at the ends).
    vel_vertical_mps, vel_lateral_mps : numpy.ndarray
        Velocities, m/s.
    acc_vertical_mps2, acc_lateral_mps2 : numpy.ndarray
        Accelerations, m/s² (unfiltered).
    """

    beam: int
    span: int
    name: str
    x_m: float
    span_length_m: float
    role: str
    disp_vertical_m: np.ndarray = field(repr=False)
    disp_lateral_m: np.ndarray = field(repr=False)
    torsion_rad: np.ndarray = field(repr=False)
    rotation_rad: np.ndarray = field(repr=False)
    vel_vertical_mps: np.ndarray = field(repr=False)
    vel_lateral_mps: np.ndarray = field(repr=False)
    acc_vertical_mps2: np.ndarray = field(repr=False)
    acc_lateral_mps2: np.ndarray = field(repr=False)


@dataclass(frozen=True)
class Car:
    """One car of the train and its histories.

    Attributes
    ----------
    name : str
        ``car0``, ``car1``, … from the front.
    dof_names : list of str
        The car's degrees of freedom, ``<body>.<component>`` (multibody:
        e.g. ``car_body.z``, ``car_body.roll``; sprung mass: one vertical
        DOF per axle).
    dof_disp, dof_acc : numpy.ndarray
        ``(n_samples, len(dof_names))``: displacement (m or rad) and
        acceleration (m/s² or rad/s²) of each DOF.
    body_point_names : list of str
        Points of the car body where accelerations are read: ``centre``
        and ``above-<bogie>``.
    body_acc_vertical_mps2, body_acc_lateral_mps2 : numpy.ndarray
        ``(n_samples, len(body_point_names))``, m/s².
    tyre_names : list of str
        Every tyre (running, guide and stabilising).
    tyre_force_n : numpy.ndarray
        ``(n_samples, len(tyre_names))``: contact force, N, compression
        positive.
    lateral_modelled : bool
        False for the sprung-mass model, which has no lateral motion (its
        lateral body accelerations are zero).
    window : slice
        The samples the car's indices in ``summary.json`` are judged over
        (``output.car_window``, docs/outputs.md): with ``"bridge"`` (the
        default) the samples while a tyre of the car is on the bridge; with
        ``"record"`` the whole record. ``np.abs(a[car.window]).max()`` is the
        summary's maximum; ``sperling(a[car.window], …)`` and
        ``iso2631(a, …, window=car.window)`` are its comfort indices.
    """

    name: str
    dof_names: List[str]
    dof_disp: np.ndarray = field(repr=False)
    dof_acc: np.ndarray = field(repr=False)
    body_point_names: List[str]
    body_acc_vertical_mps2: np.ndarray = field(repr=False)
    body_acc_lateral_mps2: np.ndarray = field(repr=False)
    tyre_names: List[str]
    tyre_force_n: np.ndarray = field(repr=False)
    lateral_modelled: bool
    window: slice

    def dof(self, name: str) -> np.ndarray:
        """Displacement history of DOF ``name`` (a column view)."""
        return self.dof_disp[:, _index(self.dof_names, name, "DOF", self.name)]

    def tyre_force(self, name: str) -> np.ndarray:
        """Contact-force history of tyre ``name``, N (a column view)."""
        return self.tyre_force_n[:, _index(self.tyre_names, name, "tyre", self.name)]


def _dof_units(dof: str) -> tuple:
    """Unit suffixes of a DOF's displacement and acceleration names
    (``("m", "mps2")``, or ``("rad", "radps2")`` for a rotation), as in the
    MCAP log's ``<dof>_disp_m`` / ``<dof>_acc_mps2``."""
    if dof.endswith((".roll", ".pitch", ".yaw")):
        return ("rad", "radps2")
    return ("m", "mps2")


def _window(w: Optional[Dict[str, Any]], time_s: np.ndarray) -> slice:
    """The samples of a ``summary.json`` car window (its first time is one
    of the record's times, so the search is exact)."""
    if w is None:
        return slice(0, len(time_s))
    if w["samples"] == 0 or w["t_start_s"] is None:
        return slice(0, 0)
    start = int(np.searchsorted(time_s, w["t_start_s"]))
    return slice(start, start + int(w["samples"]))


def _index(names: List[str], name: str, what: str, owner: str) -> int:
    try:
        return names.index(name)
    except ValueError:
        raise KeyError(f"{owner} has no {what} {name!r}; it has {names}") from None


class Result:
    """The outcome of :func:`monorail_vbi.run`.

    Attributes
    ----------
    case : Case
        The case that was run.
    time_s, position_m, speed_mps : numpy.ndarray
        ``(n_samples,)``: recorded times, s; train-front position, m; speed,
        m/s.
    dt_s, sample_dt_s : float
        Time step and recording interval, s.
    n_steps : int
        Steps taken.
    fidelity : str
        ``multibody``, ``sprung-mass``, ``force`` or ``decoupled``.
    warnings : list of str
        Soft events (modes cut, tyre lift-off, a coarse time step, …).
    points : list of Point
        The observation points with their histories.
    cars : list of Car
        The cars with their histories (empty with the moving-force model).
    statics : dict
        The static reference (the train standing at each position, full FE
        stiffness): ``position_m`` ``(n_positions,)``, ``disp_vertical_m``
        and ``disp_lateral_m`` ``(n_positions, n_points)``,
        ``disp_vertical_max_abs_m`` and ``disp_lateral_max_abs_m``
        ``(n_points,)``.
    indices : dict
        Headline responses and every judged index: exactly the content of
        the ``summary.json`` that ``monorail-vbi run`` writes for this case
        (``json.loads(result.summary_json)``).
    summary_json : str
        The text of that ``summary.json``, byte for byte.
    """

    def __init__(self, case: Case, native: Dict[str, Any]):
        self.case = case
        self.summary_json: str = native["summary_json"]
        self.indices: Dict[str, Any] = json.loads(self.summary_json)
        self.time_s: np.ndarray = native["time_s"]
        self.position_m: np.ndarray = native["position_m"]
        self.speed_mps: np.ndarray = native["speed_mps"]
        self.dt_s: float = native["dt_s"]
        self.sample_dt_s: float = native["sample_dt_s"]
        self.n_steps: int = native["n_steps"]
        self.fidelity: str = native["fidelity"]
        self.warnings: List[str] = list(native["warnings"])
        self.points: List[Point] = [Point(**p) for p in native["points"]]
        judged = {c["car"]: c.get("window") for c in self.indices.get("cars", [])}
        self.cars: List[Car] = [Car(**c, window=_window(judged.get(c["name"]), self.time_s)) for c in native["cars"]]
        self.statics: Dict[str, np.ndarray] = dict(native["statics"])
        self._series: Optional[Dict[str, np.ndarray]] = None

    def __repr__(self) -> str:
        return (
            f"<monorail_vbi.Result {self.case.label!r}: {self.fidelity}, "
            f"{len(self.time_s)} samples, {len(self.points)} points, {len(self.cars)} cars>"
        )

    def point(self, name: str, beam: int = 0) -> Point:
        """The observation point ``name`` (e.g. ``"s0-mid"``) on ``beam``."""
        for p in self.points:
            if p.name == name and p.beam == beam:
                return p
        names = [p.name for p in self.points if p.beam == beam]
        raise KeyError(f"no point {name!r} on beam {beam}; it has {names}")

    def car(self, name: str) -> Car:
        """The car ``name`` (``"car0"`` is the front car)."""
        for c in self.cars:
            if c.name == name:
                return c
        raise KeyError(f"no car {name!r}; the train has {[c.name for c in self.cars]}")

    def _all_series(self) -> Dict[str, np.ndarray]:
        if self._series is None:
            s: Dict[str, np.ndarray] = {
                "time_s": self.time_s,
                "position_m": self.position_m,
                "speed_mps": self.speed_mps,
            }
            for p in self.points:
                for q in POINT_QUANTITIES:
                    s[f"bridge/{p.beam}/{p.name}/{q}"] = getattr(p, q)
            for c in self.cars:
                for j, d in enumerate(c.dof_names):
                    disp, acc = _dof_units(d)
                    s[f"vehicle/{c.name}/dof/{d}/disp_{disp}"] = c.dof_disp[:, j]
                    s[f"vehicle/{c.name}/dof/{d}/acc_{acc}"] = c.dof_acc[:, j]
                for j, b in enumerate(c.body_point_names):
                    s[f"vehicle/{c.name}/body/{b}/acc_vertical_mps2"] = c.body_acc_vertical_mps2[:, j]
                    s[f"vehicle/{c.name}/body/{b}/acc_lateral_mps2"] = c.body_acc_lateral_mps2[:, j]
                for j, t in enumerate(c.tyre_names):
                    s[f"vehicle/{c.name}/tyre/{t}/force_n"] = c.tyre_force_n[:, j]
            self._series = s
        return self._series

    def names(self) -> List[str]:
        """Names of every history, the keys of ``result[name]``:

        * ``time_s``, ``position_m``, ``speed_mps``;
        * ``bridge/<beam>/<point>/<quantity>`` with a quantity of
          :data:`POINT_QUANTITIES`;
        * ``vehicle/<car>/dof/<dof>/disp_m`` and ``.../acc_mps2``
          (``disp_rad``, ``acc_radps2`` for a roll, pitch or yaw DOF);
        * ``vehicle/<car>/body/<point>/acc_vertical_mps2`` and
          ``.../acc_lateral_mps2``;
        * ``vehicle/<car>/tyre/<tyre>/force_n``.
        """
        return list(self._all_series())

    def __getitem__(self, name: str) -> np.ndarray:
        """The history ``name`` (see :meth:`names`), ``(n_samples,)``; columns
        of the car arrays are views."""
        series = self._all_series()
        if name in series:
            return series[name]
        # Before units were in every name: ``.../dof/<dof>/disp`` and ``/acc``.
        head, _, last = name.rpartition("/")
        if head.startswith("vehicle/") and "/dof/" in head and last in ("disp", "acc"):
            disp, acc = _dof_units(head.rsplit("/", 1)[-1])
            new = f"{head}/disp_{disp}" if last == "disp" else f"{head}/acc_{acc}"
            if new in series:
                warnings.warn(
                    f"history name {name!r} is deprecated: use {new!r} (units in every name)",
                    DeprecationWarning,
                    stacklevel=2,
                )
                return series[new]
        raise KeyError(f"no history {name!r}; see Result.names()")

    def to_pandas(self):
        """Every history as a ``pandas.DataFrame``: one column per name of
        :meth:`names` except ``time_s``, which is the index.

        Needs pandas (``pip install pandas``, or ``pip install ".[pandas]"`` from the clone).
        """
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the install
            raise ImportError(
                'Result.to_pandas needs pandas: pip install pandas (or pip install ".[pandas]" in the monorail-vbi clone)'
            ) from e
        cols = {k: v for k, v in self._all_series().items() if k != "time_s"}
        return pd.DataFrame(cols, index=pd.Index(self.time_s, name="time_s"))

    def write_mcap(
        self,
        path: Union[str, "os.PathLike[str]"],
        level: str = "full",
        history_rate_hz: float = 200.0,
    ) -> Dict[str, Any]:
        """Writes the run as an MCAP file for Foxglove, as ``monorail-vbi run
        --out`` does.

        The log is streamed while the case is simulated, so this **runs the
        case again** (with the GIL released) with the log attached; a run is
        deterministic, and the summary of the second run is checked to be
        identical to this one's. The file is written to a temporary beside
        ``path`` and renamed when complete.

        Parameters
        ----------
        path : str or os.PathLike
            The ``.mcap`` file to write.
        level : {"full", "summary"}
            ``full``: every time history and the 3D scene; ``summary``: the
            case and the indices only.
        history_rate_hz : float
            Rate of the time-history messages, Hz of simulation time.

        Returns
        -------
        dict
            ``path``, ``bytes``, ``message_count``, ``messages_per_topic``,
            ``chunk_count``, ``attachment_count``, ``metadata_count``.
        """
        summary, log = _native.write_run_log(self.case, os.fspath(path), level, float(history_rate_hz))
        if summary != self.summary_json:
            raise RuntimeError(
                "the case ran differently when run again to write the MCAP log: "
                "the run is not deterministic (please report this)"
            )
        return log
