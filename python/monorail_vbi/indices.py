"""Ride-comfort indices of acceleration records: :func:`sperling` and
:func:`iso2631`, the same code the engine judges its runs with, and
:func:`comfort_csv` for the records of a CSV file (``monorail-vbi comfort``)."""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from typing import List, Optional

import numpy as np

from . import _monorail_vbi as _native

__all__ = ["sperling", "iso2631", "comfort_csv", "SperlingIndex", "Iso2631Result", "ComfortColumn", "ComfortCsv"]


@dataclass(frozen=True)
class SperlingIndex:
    """The Sperling ride index of a record (GB 5599-85 / UIC).

    Attributes
    ----------
    w : float
        The index W (the largest over segments).
    direction : str
        ``vertical`` or ``lateral``: which frequency correction F(f) was used.
    segments : list of float
        W of each segment, in time order (one segment: the whole record).
    segment_s : float
        Segment duration, s.
    df_hz : float
        Bin spacing of the spectrum, Hz.
    f_max_hz : float
        Highest frequency summed, Hz.
    dominant_frequency_hz : float
        Frequency of the bin contributing most to W¹⁰, Hz (0 when W = 0).
    """

    w: float
    direction: str
    segments: List[float]
    segment_s: float
    df_hz: float
    f_max_hz: float
    dominant_frequency_hz: float


@dataclass(frozen=True)
class Iso2631Result:
    """ISO 2631-1:1997 evaluation of an acceleration record.

    Attributes
    ----------
    weighting : str
        ``Wk`` (vertical) or ``Wd`` (horizontal).
    a_w_mps2 : float
        Frequency-weighted r.m.s. acceleration (ISO 2631-1 eq 1), m/s².
    crest_factor : float
        max |a_w(t)| / a_w (§6.2.1).
    vdv_m_per_s1_75 : float
        Vibration dose value (eq 9), m/s^1.75.
    mtvv_mps2 : float or None
        Largest 1 s running r.m.s. (eqs 7–8), m/s²; None below 1 s.
    peak_weighted_mps2 : float
        max |a_w(t)|, m/s².
    max_abs_mps2 : float
        max |a(t)| of the unweighted record, m/s².
    duration_s : float
        N / fs, s.
    basic_method_adequate : bool
        Whether the basic method suffices (§6.3.3).
    """

    weighting: str
    a_w_mps2: float
    crest_factor: float
    vdv_m_per_s1_75: float
    mtvv_mps2: Optional[float]
    peak_weighted_mps2: float
    max_abs_mps2: float
    duration_s: float
    basic_method_adequate: bool


@dataclass(frozen=True)
class ComfortColumn:
    """Comfort indices of one acceleration column of a CSV file (a row of
    ``monorail-vbi comfort --json``).

    Attributes
    ----------
    column : str
        The column's name in the header.
    sperling_w : float
        Sperling index W of the whole record (see :func:`sperling`).
    iso2631_weighted_rms_mps2 : float
        ISO 2631-1 weighted r.m.s. a_w, m/s² (W_k vertical, W_d lateral).
    crest_factor : float
        Crest factor of a_w(t).
    vdv_m_per_s1_75 : float
        Vibration dose value, m/s^1.75.
    max_abs_mps2 : float
        max |a(t)| of the unweighted record, m/s².
    """

    column: str
    sperling_w: float
    iso2631_weighted_rms_mps2: float
    crest_factor: float
    vdv_m_per_s1_75: float
    max_abs_mps2: float


@dataclass(frozen=True)
class ComfortCsv:
    """The comfort indices of every acceleration column of a CSV file.

    Attributes
    ----------
    fs_hz : float
        Sampling rate found from the time column, Hz.
    columns : list of ComfortColumn
        One per acceleration column, in file order.
    """

    fs_hz: float
    columns: List[ComfortColumn]


def _record(acc) -> np.ndarray:
    a = np.ascontiguousarray(acc, dtype=np.float64)
    if a.ndim != 1:
        raise ValueError(f"acceleration: expected a 1-D array of samples, got shape {a.shape}")
    return a


def sperling(acc_mps2, fs_hz: float, direction: str = "vertical") -> SperlingIndex:
    """Sperling ride index W of an acceleration record.

    W = (Σ W_i¹⁰)^{1/10} over the bins of the single-sided amplitude
    spectrum of the whole record (mean removed, no window), with
    W_i = 0.896 (A_i³ F(f_i) / f_i)^{1/10}, A_i in cm/s², for
    0.5 Hz < f_i ≤ 40 Hz (seed 001 eq 9, Tables 6–7; GB 5599-85).

    Parameters
    ----------
    acc_mps2 : array_like
        Car-body acceleration, m/s², uniformly sampled (1-D; at least 4
        samples).
    fs_hz : float
        Sampling rate, Hz.
    direction : {"vertical", "lateral"}
        Selects the frequency correction F(f).

    Raises
    ------
    ValueError
        The record is too short, holds a NaN or infinity, the rate is not
        positive, or ``direction`` is unknown.
    """
    return SperlingIndex(**json.loads(_native.sperling(_record(acc_mps2), float(fs_hz), direction)))


def iso2631(acc_mps2, fs_hz: float, weighting: str = "Wk", window: Optional[slice] = None) -> Iso2631Result:
    """ISO 2631-1 frequency-weighted r.m.s. acceleration and the related
    values (crest factor, VDV, MTVV) of an acceleration record.

    The weighting (ISO 2631-1 Annex A: band limiting, a–v transition,
    upward step) is applied exactly in the frequency domain on the
    zero-padded record.

    Parameters
    ----------
    acc_mps2 : array_like
        Acceleration, m/s², uniformly sampled (1-D).
    fs_hz : float
        Sampling rate, Hz.
    weighting : {"Wk", "Wd"}
        ``Wk`` for vertical, ``Wd`` for horizontal acceleration (comfort of
        seated or standing persons, ISO 2631-1 Table 1).
    window : slice, optional
        Samples to judge (``Car.window``: the car on the bridge). The whole
        record is weighted, from rest at its first sample, and the
        statistics are taken over the window, as the engine does: weighting
        the window alone would add the 0.56 s transient of the band-limiting
        high-pass at its start.

    Raises
    ------
    ValueError
        The record is empty, holds a NaN or infinity, the rate is not
        positive, ``weighting`` is unknown, or ``window`` is empty, has a
        step or lies outside the record.
    """
    acc = _record(acc_mps2)
    if window is None:
        return Iso2631Result(**json.loads(_native.iso2631(acc, float(fs_hz), weighting)))
    start, stop, step = window.indices(len(acc))
    if step != 1:
        raise ValueError(f"window {window}: expected a slice without a step")
    return Iso2631Result(**json.loads(_native.iso2631(acc, float(fs_hz), weighting, (start, stop))))


def comfort_csv(path, direction: str = "vertical") -> ComfortCsv:
    """Comfort indices of the accelerations recorded in a CSV file, as
    ``monorail-vbi comfort FILE --direction DIRECTION`` computes them.

    The file has a header; its first column is time in seconds (uniformly
    sampled), every other column an acceleration in m/s² (quoted names such
    as ``"car 1"`` allowed). Each column gets the Sperling index in
    ``direction`` and the ISO 2631-1 values with its weighting (W_k
    vertical, W_d lateral).

    Parameters
    ----------
    path : str or os.PathLike
        The CSV file.
    direction : {"vertical", "lateral"}
        Direction of the accelerations.

    Raises
    ------
    CaseError
        The file cannot be read, a field is not a finite number (naming its
        column and line), time is not uniformly sampled, or a record is too
        short.
    ValueError
        ``direction`` is unknown.
    """
    d = json.loads(_native.comfort_csv(os.fspath(path), direction))
    return ComfortCsv(d["fs_hz"], [ComfortColumn(**c) for c in d["columns"]])
