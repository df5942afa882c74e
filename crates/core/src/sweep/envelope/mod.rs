//! Design envelopes (issue 17): over a range of one scalar parameter (the
//! speed, a passenger mass, a roughness scale), the intervals in which every
//! judged index holds its limit, each boundary refined to a tolerance and
//! labelled with the index that governs it.
//!
//! Responses are not monotonic in speed (resonance peaks), so the search
//! scans the range coarsely and refines every change between pass and fail
//! by bisection on the *margin*, the smallest normalised margin
//! (limit − value)/|limit| over the indices (positive: every index passes).
//! Bisection needs no continuity beyond a sign change in the bracket and
//! costs ⌈log₂(step/tol)⌉ runs per boundary: over 20–120 km/h with a 10 km/h
//! scan (11 runs) and a 1 km/h tolerance, 4 runs per boundary. A passing or
//! failing stretch shorter than the scan step between two scan points of
//! the same verdict is not seen: the scan step is the resolution, stated in
//! the result.

mod criterion;

pub use criterion::{Criterion, CriterionError, binomial_cdf, bound_rank, interpolated_confidence};

use crate::indices::limits::IndexValue;
use std::fmt;

/// One evaluation of the design at a parameter value: the normalised
/// margin of every judged index (`(limit − value)/|limit|`; ≥ 0 passes).
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// `(index name, margin)` of every judged index.
    pub margins: Vec<(String, f64)>,
}

impl Evaluation {
    /// The smallest margin and its index (`None` without indices: nothing
    /// is judged, so everything passes).
    pub fn governing(&self) -> Option<(&str, f64)> {
        self.margins
            .iter()
            .filter(|(_, m)| !m.is_nan())
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(n, m)| (n.as_str(), *m))
    }

    /// The margins of the judged indices of a run (`summary.json`'s
    /// `indices` with a limit): 1 − utilisation, named `<kind> at <where>`
    /// (`bridge_vertical_acceleration at beam0.span1`). An index without a
    /// limit judges nothing; a failing index has a negative margin even at
    /// the limit's rounding edge.
    pub fn from_indices(values: &[IndexValue]) -> Evaluation {
        let margins = values
            .iter()
            .filter_map(|v| {
                let (u, pass) = (v.utilisation?, v.pass?);
                let m = 1.0 - u;
                let m = if pass {
                    m.max(0.0)
                } else {
                    m.min(-f64::EPSILON)
                };
                Some((format!("{} at {}", v.kind.name(), v.name), m))
            })
            .collect();
        Evaluation { margins }
    }

    /// Every index holds its limit (a NaN margin fails).
    pub fn passes(&self) -> bool {
        self.margins.iter().all(|(_, m)| *m >= 0.0)
    }
}

/// The searched range and the resolution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchRange {
    /// Lower end of the searched parameter.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
    /// Scan step (the resolution of the scan); the last step may be shorter.
    pub step: f64,
    /// Width of the final bracket of each boundary.
    pub tolerance: f64,
}

/// A bad [`SearchRange`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SearchError {
    /// The range, step or tolerance cannot be searched.
    #[error("{0}")]
    Range(String),
}

impl SearchRange {
    /// Checks the range: finite, lo < hi, 0 < tolerance ≤ step ≤ hi − lo,
    /// and at most [`MAX_SCAN_POINTS`] scan points.
    pub fn checked(
        lo: f64,
        hi: f64,
        step: f64,
        tolerance: f64,
    ) -> Result<SearchRange, SearchError> {
        let bad = |m: String| Err(SearchError::Range(m));
        if ![lo, hi, step, tolerance].iter().all(|x| x.is_finite()) {
            return bad(format!(
                "range {lo}..{hi}, step {step}, tolerance {tolerance}: every value must be a finite number"
            ));
        }
        if lo >= hi {
            return bad(format!(
                "range {lo}..{hi} is empty: the lower end must be below the upper one"
            ));
        }
        if !(tolerance > 0.0 && tolerance <= step && step <= hi - lo) {
            return bad(format!(
                "step {step}, tolerance {tolerance}: need 0 < tolerance <= step <= {} (the range's width)",
                hi - lo
            ));
        }
        let r = SearchRange {
            lo,
            hi,
            step,
            tolerance,
        };
        if r.scan_points().len() > MAX_SCAN_POINTS {
            return bad(format!(
                "step {step} gives more than {MAX_SCAN_POINTS} scan points over {lo}..{hi}: use a larger step"
            ));
        }
        Ok(r)
    }

    /// [`SearchRange::checked`] with the defaults of the CLI and Python:
    /// a scan step of a tenth of the range and a tolerance of a tenth of
    /// the step.
    pub fn with_defaults(
        lo: f64,
        hi: f64,
        step: Option<f64>,
        tolerance: Option<f64>,
    ) -> Result<SearchRange, SearchError> {
        let step = step.unwrap_or((hi - lo) / 10.0);
        SearchRange::checked(lo, hi, step, tolerance.unwrap_or(step / 10.0))
    }

    /// The scan points: lo, lo + step, …, and hi.
    pub fn scan_points(&self) -> Vec<f64> {
        let n = ((self.hi - self.lo) / self.step - 1e-9).ceil().max(1.0) as usize;
        let mut x: Vec<f64> = (0..n).map(|i| self.lo + i as f64 * self.step).collect();
        x.push(self.hi);
        x
    }
}

/// The most scan points a search makes.
pub const MAX_SCAN_POINTS: usize = 10_000;

/// One end of a passing interval.
#[derive(Debug, Clone, PartialEq)]
pub enum Boundary {
    /// The end of the searched range (the design passes there).
    RangeEnd(f64),
    /// A change from pass to fail refined to a bracket.
    Limit {
        /// The passing side of the final bracket: the boundary value
        /// reported (conservative).
        value: f64,
        /// The failing side of the bracket.
        failing_value: f64,
        /// The index with the smallest margin at the failing side.
        governing: String,
        /// Its margin there (negative).
        margin: f64,
    },
}

impl Boundary {
    /// The boundary value (the last passing value found).
    pub fn value(&self) -> f64 {
        match self {
            Boundary::RangeEnd(x) => *x,
            Boundary::Limit { value, .. } => *value,
        }
    }
}

impl fmt::Display for Boundary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Boundary::RangeEnd(x) => write!(f, "{x} (end of the range)"),
            Boundary::Limit {
                value, governing, ..
            } => write!(f, "{value} (limit: {governing})"),
        }
    }
}

/// An interval in which every index passes.
#[derive(Debug, Clone, PartialEq)]
pub struct PassInterval {
    /// Lower end.
    pub start: Boundary,
    /// Upper end.
    pub end: Boundary,
}

/// What [`search`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct Envelope {
    /// Every passing interval, in increasing order.
    pub intervals: Vec<PassInterval>,
    /// Every evaluation made, in the order made: `(value, evaluation)`.
    pub evaluations: Vec<(f64, Evaluation)>,
    /// The range searched.
    pub range: SearchRange,
}

impl Envelope {
    /// Number of runs the search made.
    pub fn runs(&self) -> usize {
        self.evaluations.len()
    }
}

/// Searches `range` with `evaluate` (one run of the design at a parameter
/// value): the scan, then bisection of every pass/fail change to
/// `range.tolerance`. An error of `evaluate` stops the search.
pub fn search<E>(
    range: SearchRange,
    mut evaluate: impl FnMut(f64) -> Result<Evaluation, E>,
) -> Result<Envelope, E> {
    let xs = range.scan_points();
    let mut evaluations = Vec::new();
    let mut scan = Vec::with_capacity(xs.len());
    for &x in &xs {
        let e = evaluate(x)?;
        scan.push(e.passes());
        evaluations.push((x, e));
    }
    // Refines the change between a passing `pass` and a failing `fail`.
    let mut refine = |mut pass: f64,
                      mut fail: f64,
                      fail_eval: Evaluation,
                      evaluations: &mut Vec<(f64, Evaluation)>|
     -> Result<Boundary, E> {
        let mut fail_eval = fail_eval;
        while (fail - pass).abs() > range.tolerance {
            let mid = 0.5 * (pass + fail);
            let e = evaluate(mid)?;
            if e.passes() {
                pass = mid;
            } else {
                fail = mid;
                fail_eval = e.clone();
            }
            evaluations.push((mid, e));
        }
        let (governing, margin) = fail_eval
            .governing()
            .map_or((String::new(), f64::NAN), |(n, m)| (n.to_string(), m));
        Ok(Boundary::Limit {
            value: pass,
            failing_value: fail,
            governing,
            margin,
        })
    };
    let mut intervals = Vec::new();
    let mut start: Option<Boundary> = scan[0].then_some(Boundary::RangeEnd(xs[0]));
    for i in 1..xs.len() {
        match (scan[i - 1], scan[i]) {
            (false, true) => {
                let fe = evaluations[i - 1].1.clone();
                start = Some(refine(xs[i], xs[i - 1], fe, &mut evaluations)?);
            }
            (true, false) => {
                let fe = evaluations[i].1.clone();
                let end = refine(xs[i - 1], xs[i], fe, &mut evaluations)?;
                if let Some(s) = start.take() {
                    intervals.push(PassInterval { start: s, end });
                }
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        intervals.push(PassInterval {
            start: s,
            end: Boundary::RangeEnd(xs[xs.len() - 1]),
        });
    }
    Ok(Envelope {
        intervals,
        evaluations,
        range,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eval(margins: &[(&str, f64)]) -> Evaluation {
        Evaluation {
            margins: margins.iter().map(|(n, m)| (n.to_string(), *m)).collect(),
        }
    }

    #[test]
    fn one_crossing_is_found_to_the_tolerance_in_about_15_runs() {
        // An index growing with speed, v² / 95²: the limit 1 is reached at
        // 95 km/h exactly.
        let r = SearchRange::checked(20.0, 120.0, 10.0, 1.0).unwrap();
        let env = search(r, |v| {
            Ok::<_, ()>(eval(&[("deck_acc", 1.0 - (v / 95.0).powi(2))]))
        })
        .unwrap();
        assert_eq!(env.intervals.len(), 1);
        let iv = &env.intervals[0];
        assert_eq!(iv.start, Boundary::RangeEnd(20.0));
        let Boundary::Limit {
            value,
            failing_value,
            governing,
            margin,
        } = &iv.end
        else {
            panic!("{:?}", iv.end)
        };
        assert!(*value <= 95.0 && *failing_value > 95.0 && failing_value - value <= 1.0);
        assert_eq!(governing, "deck_acc");
        assert!(*margin < 0.0);
        // 11 scan runs + ⌈log2(10 / 1)⌉ = 4 bisections.
        assert_eq!(env.runs(), 15);
    }

    #[test]
    fn a_resonance_peak_gives_two_passing_intervals_with_their_governing_index() {
        // A resonance of the deck acceleration between 50 and 60 km/h (above
        // its limit there) and the ride index failing above 100 km/h.
        let f = |v: f64| {
            let peak = 1.0 - 2.0 * (-((v - 55.0) / 3.0).powi(2)).exp();
            let ride = (100.0 - v) / 100.0;
            Ok::<_, ()>(eval(&[("deck_acc", peak), ("sperling", ride)]))
        };
        let r = SearchRange::checked(20.0, 120.0, 5.0, 0.25).unwrap();
        let env = search(r, f).unwrap();
        assert_eq!(env.intervals.len(), 2, "{:?}", env.intervals);
        // The peak exceeds the limit where 2 exp(-((v-55)/3)²) > 1:
        // |v − 55| < 3 √ln 2 = 2.4977.
        let half = 3.0 * 2f64.ln().sqrt();
        let (a, b) = (&env.intervals[0], &env.intervals[1]);
        assert_eq!(a.start, Boundary::RangeEnd(20.0));
        assert!((a.end.value() - (55.0 - half)).abs() <= 0.25);
        assert!((b.start.value() - (55.0 + half)).abs() <= 0.25);
        assert!((b.end.value() - 100.0).abs() <= 0.25 && b.end.value() <= 100.0);
        let gov = |x: &Boundary| match x {
            Boundary::Limit { governing, .. } => governing.clone(),
            Boundary::RangeEnd(_) => String::new(),
        };
        assert_eq!(
            (gov(&a.end), gov(&b.start), gov(&b.end)),
            ("deck_acc".into(), "deck_acc".into(), "sperling".into())
        );
    }

    #[test]
    fn failing_at_the_start_and_passing_nowhere() {
        let r = SearchRange::checked(0.0, 10.0, 1.0, 0.1).unwrap();
        let env = search(r, |v| Ok::<_, ()>(eval(&[("x", v - 3.0)]))).unwrap();
        assert_eq!(env.intervals.len(), 1);
        assert!((env.intervals[0].start.value() - 3.0).abs() <= 0.1);
        assert_eq!(env.intervals[0].end, Boundary::RangeEnd(10.0));
        let never = search(r, |_| Ok::<_, ()>(eval(&[("x", -1.0)]))).unwrap();
        assert!(never.intervals.is_empty());
        assert_eq!(never.runs(), 11);
        // A NaN margin fails; no index at all passes.
        assert!(!eval(&[("x", f64::NAN)]).passes());
        assert!(eval(&[]).passes());
        // An error of a run stops the search.
        assert_eq!(
            search(r, |v| if v > 4.0 {
                Err("diverged")
            } else {
                Ok(eval(&[]))
            }),
            Err("diverged")
        );
    }

    #[test]
    fn margins_of_judged_indices() {
        use crate::indices::limits::IndexKind;
        let iv = |kind, name: &str, u: Option<f64>, pass: Option<bool>| IndexValue {
            name: name.into(),
            kind,
            value: 0.0,
            unit: "m",
            limit: u.map(|_| 1.0),
            utilisation: u,
            pass,
            grade: None,
            source: String::new(),
        };
        let e = Evaluation::from_indices(&[
            iv(
                IndexKind::BridgeVerticalDeflection,
                "beam0.span0",
                Some(0.25),
                Some(true),
            ),
            iv(
                IndexKind::BridgeVerticalAcceleration,
                "beam0.span1",
                Some(1.5),
                Some(false),
            ),
            iv(
                IndexKind::ImpactCoefficient,
                "beam0.span0.midspan",
                None,
                None,
            ),
        ]);
        assert_eq!(e.margins.len(), 2);
        assert_eq!(
            e.margins[0],
            (
                "bridge_vertical_deflection at beam0.span0".to_string(),
                0.75
            )
        );
        assert_eq!(
            e.governing(),
            Some(("bridge_vertical_acceleration at beam0.span1", -0.5))
        );
        assert!(!e.passes());
    }

    #[test]
    fn bad_ranges_are_refused_with_the_reason() {
        for (lo, hi, step, tol, what) in [
            (50.0, 20.0, 5.0, 1.0, "empty"),
            (20.0, 20.0, 5.0, 1.0, "empty"),
            (20.0, 120.0, 0.0, 0.0, "tolerance"),
            (20.0, 120.0, 5.0, 10.0, "tolerance"),
            (20.0, f64::INFINITY, 5.0, 1.0, "finite"),
            (0.0, 1.0, 1e-5, 1e-6, "scan points"),
        ] {
            let e = SearchRange::checked(lo, hi, step, tol)
                .unwrap_err()
                .to_string();
            assert!(e.contains(what), "{e}");
        }
        let r = SearchRange::checked(20.0, 120.0, 30.0, 1.0).unwrap();
        assert_eq!(r.scan_points(), [20.0, 50.0, 80.0, 110.0, 120.0]);
    }
}
