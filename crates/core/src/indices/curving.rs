//! Indices of a car in a curve: the unbalanced lateral acceleration (cant
//! deficiency), the quasi-static and dynamic guide-tyre forces, and the
//! overturning coefficient of the running-tyre loads, with their default
//! limits and sources.

/// Default limit of the unbalanced lateral acceleration, m/s².
///
/// **Placeholder**: no straddle-monorail standard with a stated value was
/// available to us; 0.65 m/s² is of the order of the comfort limits of
/// railway alignment design. Set `limits.unbalanced_lateral_acceleration_mps2`
/// from the code that applies to the line.
pub const UNBALANCED_LATERAL_ACCELERATION_LIMIT_MPS2: (f64, &str) = (
    0.65,
    "placeholder default (no monorail standard value available; set limits.unbalanced_lateral_acceleration_mps2)",
);

/// Default limit of the overturning coefficient D (GB 5599-85, the railway
/// vehicle limit D < 0.8, borrowed for the running tyres of a monorail car).
pub const OVERTURNING_COEFFICIENT_LIMIT: (f64, &str) = (
    0.8,
    "GB 5599-85 overturning coefficient of railway vehicles (borrowed for the running tyres)",
);

/// Overturning coefficient D = |P₁ − P₂| / (P₁ + P₂) of the summed
/// running-tyre loads on the two sides of a car (GB 5599-85; equal to
/// 1 − min(P₁, P₂)/P̄ with P̄ the mean side load). `None` if the sides carry
/// no load together.
pub fn overturning_coefficient(left_n: f64, right_n: f64) -> Option<f64> {
    let total = left_n + right_n;
    (total > 0.0).then(|| (left_n - right_n).abs() / total)
}

/// One curve index with its limit.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CurveIndex {
    /// The value.
    pub value: f64,
    /// Its limit (`None`: reported without judgement).
    pub limit: Option<f64>,
    /// Source of the limit: a standard, a placeholder, or the case key.
    pub limit_source: Option<String>,
    /// value / limit.
    pub utilisation: Option<f64>,
    /// Whether the value is within its limit.
    pub pass: Option<bool>,
}

impl CurveIndex {
    /// `value` judged against `limit` (its value and source).
    pub fn judged(value: f64, limit: Option<(f64, String)>) -> CurveIndex {
        let (limit, limit_source) = match limit {
            Some((l, s)) => (Some(l), Some(s)),
            None => (None, None),
        };
        CurveIndex {
            value,
            limit,
            limit_source,
            utilisation: limit.map(|l| value.abs() / l),
            pass: limit.map(|l| value.abs() <= l),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference: the definition, by hand; D = 1 − min/mean.
    #[test]
    fn overturning_coefficient_is_the_side_load_imbalance() {
        let d = overturning_coefficient(30e3, 10e3).unwrap();
        assert!((d - 0.5).abs() < 1e-15);
        assert!((d - (1.0 - 10e3 / 20e3)).abs() < 1e-15);
        assert_eq!(overturning_coefficient(0.0, 0.0), None);
        let i = CurveIndex::judged(0.7, Some((0.65, "x".into())));
        assert_eq!(i.pass, Some(false));
        assert!((i.utilisation.unwrap() - 0.7 / 0.65).abs() < 1e-15);
    }
}
