//! How the Monte Carlo samples of one envelope evaluation combine (issue 17
//! item 3): with random roughness every evaluation runs the design over N
//! irregularity seeds, and an index "holds" when a high quantile of its
//! utilisation over the seeds stays below 1.
//!
//! Two rules, both on the utilisation u = value / limit of each index:
//! - [`Criterion::Quantile`]: the sample p-quantile (linear interpolation,
//!   Hyndman & Fan definition 7, as `stats.csv`). A point estimate: with N
//!   samples it bounds the true p-quantile only with the confidence of
//!   [`interpolated_confidence`], 26 % for the 95 % value of 20 seeds.
//! - [`Criterion::Bound`]: a distribution-free upper confidence bound of
//!   the p-quantile, the k-th smallest utilisation u₍ₖ₎ with the least k
//!   for which P(q_p ≤ u₍ₖ₎) = P(Bin(N, p) ≤ k − 1) ≥ C (order statistics
//!   of any continuous distribution; e.g. Hahn & Meeker, *Statistical
//!   Intervals*, 1991, §5.3). With k = N this is Wilks' formula
//!   1 − p^N ≥ C: the 95 % value with 95 % confidence needs N ≥ 59.

use super::Evaluation;
use std::fmt;

/// The rule that turns the samples of one evaluation into one margin per
/// index.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Criterion {
    /// One run per evaluation (a grid without sample axes).
    Single,
    /// The sample `p`-quantile of each index's utilisation.
    Quantile {
        /// Probability level, 0 < p < 1 (0.95: the 95 % value).
        p: f64,
    },
    /// The upper `confidence` bound of the `p`-quantile (an order
    /// statistic).
    Bound {
        /// Probability level, 0 < p < 1.
        p: f64,
        /// Confidence level, 0 < C < 1.
        confidence: f64,
    },
}

/// A criterion that cannot be applied to the samples at hand.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CriterionError {
    /// A probability or confidence outside (0, 1).
    #[error("{what} = {value}: must lie strictly between 0 and 1")]
    Level {
        /// `quantile` or `confidence`.
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// Too few samples for the confidence asked.
    #[error(
        "the {p_pct} % value with {c_pct} % confidence needs at least {needed} samples per evaluation; the grid gives {n}: add seeds or lower --confidence"
    )]
    TooFewSamples {
        /// p in percent.
        p_pct: f64,
        /// C in percent.
        c_pct: f64,
        /// The least sample count that reaches C.
        needed: usize,
        /// The sample count given.
        n: usize,
    },
}

impl Criterion {
    /// Checks the levels and, for a bound, that `n` samples reach its
    /// confidence.
    pub fn checked(self, n: usize) -> Result<Criterion, CriterionError> {
        let level = |what, value: f64| {
            if value > 0.0 && value < 1.0 {
                Ok(())
            } else {
                Err(CriterionError::Level { what, value })
            }
        };
        match self {
            Criterion::Single => {}
            Criterion::Quantile { p } => level("quantile", p)?,
            Criterion::Bound { p, confidence } => {
                level("quantile", p)?;
                level("confidence", confidence)?;
                if bound_rank(n, p, confidence).is_none() {
                    // 1 − p^N ≥ C ⇔ N ≥ ln(1 − C) / ln p (the sample maximum).
                    let needed = ((1.0 - confidence).ln() / p.ln()).ceil() as usize;
                    return Err(CriterionError::TooFewSamples {
                        p_pct: 100.0 * p,
                        c_pct: 100.0 * confidence,
                        needed: needed.max(1),
                        n,
                    });
                }
            }
        }
        Ok(self)
    }

    /// The confidence with which the combined value of `n` samples bounds
    /// the true quantile (`None` for one run, which states none).
    pub fn confidence(&self, n: usize) -> Option<f64> {
        match *self {
            Criterion::Single => None,
            Criterion::Quantile { p } => Some(interpolated_confidence(n, p)),
            Criterion::Bound { p, confidence } => {
                bound_rank(n, p, confidence).map(|k| binomial_cdf(n, p, k - 1))
            }
        }
    }

    /// Combines the evaluations of the samples (in sample order) into one:
    /// per index (named as in the first sample), the margin 1 − u of the
    /// criterion's utilisation. An index missing from a sample gives a NaN
    /// margin (it fails). One sample under [`Criterion::Single`] is
    /// returned as it is.
    pub fn combine(&self, samples: &[Evaluation]) -> Evaluation {
        let Some(first) = samples.first() else {
            return Evaluation {
                margins: Vec::new(),
            };
        };
        if samples.len() == 1 && *self == Criterion::Single {
            return first.clone();
        }
        let n = samples.len();
        let margins = first
            .margins
            .iter()
            .map(|(name, _)| {
                let mut m: Vec<f64> = samples
                    .iter()
                    .map(|s| {
                        s.margins
                            .iter()
                            .find(|(n2, _)| n2 == name)
                            .map_or(f64::NAN, |(_, m)| *m)
                    })
                    .collect();
                if m.iter().any(|x| x.is_nan()) {
                    return (name.clone(), f64::NAN);
                }
                // Margins fall as utilisations rise: the p-quantile of u is
                // the (1 − p)-quantile of the margins (definition 7 is
                // symmetric), the k-th smallest u the (n + 1 − k)-th
                // smallest margin.
                m.sort_by(f64::total_cmp);
                let v = match *self {
                    Criterion::Single => m[0],
                    Criterion::Quantile { p } => crate::sweep::stats::quantile_sorted(&m, 1.0 - p),
                    Criterion::Bound { p, confidence } => {
                        let k = bound_rank(n, p, confidence).unwrap_or(n);
                        m[n - k]
                    }
                };
                (name.clone(), v)
            })
            .collect();
        Evaluation { margins }
    }
}

impl fmt::Display for Criterion {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Criterion::Single => write!(f, "single"),
            Criterion::Quantile { p } => write!(f, "p{}", 100.0 * p),
            Criterion::Bound { p, confidence } => {
                write!(f, "p{}@{}%", 100.0 * p, 100.0 * confidence)
            }
        }
    }
}

/// The least rank k (1-based) with P(Bin(n, p) ≤ k − 1) ≥ `confidence`,
/// or `None` when even the sample maximum does not reach it.
pub fn bound_rank(n: usize, p: f64, confidence: f64) -> Option<usize> {
    (1..=n).find(|&k| binomial_cdf(n, p, k - 1) >= confidence)
}

/// A lower bound of the confidence with which the interpolated sample
/// p-quantile of n samples lies above the true one: the estimate is at
/// least the order statistic x₍ⱼ₊₁₎, j = ⌊(n − 1) p⌋, which bounds the
/// quantile with confidence P(Bin(n, p) ≤ j).
pub fn interpolated_confidence(n: usize, p: f64) -> f64 {
    if n == 0 {
        return 0.0;
    }
    let j = ((n - 1) as f64 * p).floor() as usize;
    binomial_cdf(n, p, j)
}

/// P(X ≤ j) for X ~ Bin(n, p), summed in log space (no underflow for large
/// n or extreme p).
pub fn binomial_cdf(n: usize, p: f64, j: usize) -> f64 {
    if j >= n {
        return 1.0;
    }
    let (lp, lq) = (p.ln(), (1.0 - p).ln());
    // ln of the terms C(n, i) p^i (1 − p)^(n − i), by recurrence from i = 0.
    let mut ln_t = n as f64 * lq;
    let mut terms = Vec::with_capacity(j + 1);
    for i in 0..=j {
        terms.push(ln_t);
        ln_t += (((n - i) as f64) / ((i + 1) as f64)).ln() + lp - lq;
    }
    let top = terms.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let sum: f64 = terms.iter().map(|t| (t - top).exp()).sum();
    (top + sum.ln()).exp().min(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eval(m: f64) -> Evaluation {
        Evaluation {
            margins: vec![("deck".into(), m), ("ride".into(), 0.5)],
        }
    }

    #[test]
    fn binomial_cdf_against_hand_values() {
        // Bin(20, 0.95): P(X = 20) = 0.95^20, P(X = 19) = 20 · 0.95^19 · 0.05.
        let p20 = 0.95f64.powi(20);
        let p19 = 20.0 * 0.95f64.powi(19) * 0.05;
        assert!((binomial_cdf(20, 0.95, 19) - (1.0 - p20)).abs() < 1e-12);
        assert!((binomial_cdf(20, 0.95, 18) - (1.0 - p20 - p19)).abs() < 1e-12);
        assert_eq!(binomial_cdf(20, 0.95, 20), 1.0);
        // Symmetric case: Bin(10, 0.5) ≤ 4 = 386 / 1024.
        assert!((binomial_cdf(10, 0.5, 4) - 386.0 / 1024.0).abs() < 1e-12);
        // No underflow: Bin(2000, 0.95) ≤ 1900 is about one half.
        let c = binomial_cdf(2000, 0.95, 1900);
        assert!(c > 0.4 && c < 0.6, "{c}");
    }

    #[test]
    fn wilks_59_samples_for_the_95_percent_value_with_95_percent_confidence() {
        assert_eq!(bound_rank(59, 0.95, 0.95), Some(59));
        assert_eq!(bound_rank(58, 0.95, 0.95), None);
        let e = Criterion::Bound {
            p: 0.95,
            confidence: 0.95,
        }
        .checked(20)
        .unwrap_err();
        assert_eq!(
            e,
            CriterionError::TooFewSamples {
                p_pct: 95.0,
                c_pct: 95.0,
                needed: 59,
                n: 20
            }
        );
        assert!(e.to_string().contains("at least 59 samples"));
        // 20 seeds: the maximum bounds the 95 % value with 1 − 0.95^20 = 64 %.
        let c = Criterion::Bound {
            p: 0.95,
            confidence: 0.6,
        };
        assert!((c.confidence(20).unwrap() - (1.0 - 0.95f64.powi(20))).abs() < 1e-12);
        assert!((interpolated_confidence(20, 0.95) - 0.2642).abs() < 1e-4);
    }

    #[test]
    fn combine_takes_the_quantile_of_each_index_utilisation() {
        // Margins 1 − u for u = 0.1, 0.2, …, 1.0 (in shuffled order).
        let us = [0.5, 0.1, 0.9, 0.3, 0.7, 1.0, 0.2, 0.8, 0.4, 0.6];
        let samples: Vec<Evaluation> = us.iter().map(|u| eval(1.0 - u)).collect();
        // Definition 7: Q_0.9(u) = u₍₉₎ + 0.1 (u₍₁₀₎ − u₍₉₎) = 0.91.
        let q = Criterion::Quantile { p: 0.9 }.combine(&samples);
        assert!((q.margins[0].1 - (1.0 - 0.91)).abs() < 1e-12, "{q:?}");
        assert_eq!(q.margins[1], ("ride".into(), 0.5));
        // Bound: Bin(10, 0.5) ≤ k − 1 ≥ 0.9 first at k = 8 (0.9453).
        let b = Criterion::Bound {
            p: 0.5,
            confidence: 0.9,
        };
        assert_eq!(bound_rank(10, 0.5, 0.9), Some(8));
        assert!((b.combine(&samples).margins[0].1 - (1.0 - 0.8)).abs() < 1e-12);
        // A missing index fails.
        let mut s2 = samples.clone();
        s2[3].margins.truncate(1);
        assert!(
            Criterion::Quantile { p: 0.9 }.combine(&s2).margins[1]
                .1
                .is_nan()
        );
        assert_eq!(Criterion::Single.combine(&samples[..1]), samples[0]);
    }

    #[test]
    fn levels_outside_zero_one_are_refused() {
        for bad in [0.0, 1.0, -0.5, f64::NAN] {
            assert!(Criterion::Quantile { p: bad }.checked(20).is_err());
            assert!(
                Criterion::Bound {
                    p: 0.9,
                    confidence: bad
                }
                .checked(20)
                .is_err()
            );
        }
        assert_eq!(Criterion::Quantile { p: 0.95 }.to_string(), "p95");
    }
}
