//! Sampled profiles on a uniform grid, with O(1) value and slope lookup.

use super::{IrregularityError, TrackPath};
use std::io::Write;

/// A uniform grid x_i = x0 + i·dx, i < n.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// First node, m.
    pub x0_m: f64,
    /// Spacing, m (> 0).
    pub dx_m: f64,
    /// Number of nodes.
    pub n: usize,
}

impl Grid {
    /// Node `i`, m.
    pub fn x(&self, i: usize) -> f64 {
        self.x0_m + i as f64 * self.dx_m
    }

    /// Last node, m.
    pub fn x_end_m(&self) -> f64 {
        self.x(self.n.saturating_sub(1))
    }
}

/// One irregularity profile r(x) (m) on a uniform grid, with its slope
/// dr/dx stored at the nodes.
///
/// Between nodes the profile is the cubic Hermite interpolant of the node
/// values and slopes, so [`Profile::value`] and [`Profile::slope`] are
/// consistent (the slope is the interpolant's derivative, continuous
/// across nodes). Outside the grid the profile holds its end value with zero
/// slope. An empty profile ([`Profile::zero`]) is zero everywhere.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    x0_m: f64,
    dx_m: f64,
    inv_dx: f64,
    values_m: Vec<f64>,
    slopes: Vec<f64>,
}

impl Default for Profile {
    fn default() -> Self {
        Profile::zero()
    }
}

impl Profile {
    /// The zero profile (no storage).
    pub fn zero() -> Profile {
        Profile {
            x0_m: 0.0,
            dx_m: 1.0,
            inv_dx: 1.0,
            values_m: Vec::new(),
            slopes: Vec::new(),
        }
    }

    /// A profile from node values (m) and slopes (m/m) on `x0_m + i·dx_m`.
    pub fn new(
        x0_m: f64,
        dx_m: f64,
        values_m: Vec<f64>,
        slopes: Vec<f64>,
    ) -> Result<Profile, IrregularityError> {
        let n = values_m.len();
        if !(x0_m.is_finite() && dx_m.is_finite() && dx_m > 0.0) {
            return Err(IrregularityError::Grid {
                x_start_m: x0_m,
                x_end_m: x0_m + dx_m * n as f64,
                dx_m,
                reason: "the start must be finite and the spacing finite and positive".into(),
            });
        }
        if slopes.len() != n || n == 1 {
            return Err(IrregularityError::Grid {
                x_start_m: x0_m,
                x_end_m: x0_m + dx_m * n.saturating_sub(1) as f64,
                dx_m,
                reason: format!(
                    "{n} values and {} slopes: need as many slopes as values, and 0 or at least 2 nodes",
                    slopes.len()
                ),
            });
        }
        Ok(Profile {
            x0_m,
            dx_m,
            inv_dx: 1.0 / dx_m,
            values_m,
            slopes,
        })
    }

    /// Samples `f(x) -> (value, slope)` at the `n` nodes `x0_m + i·dx_m`.
    pub fn sampled(
        x0_m: f64,
        dx_m: f64,
        n: usize,
        f: impl Fn(f64) -> (f64, f64),
    ) -> Result<Profile, IrregularityError> {
        let (values, slopes) = (0..n).map(|i| f(x0_m + i as f64 * dx_m)).unzip();
        Profile::new(x0_m, dx_m, values, slopes)
    }

    /// Whether the profile is zero everywhere by construction.
    pub fn is_zero(&self) -> bool {
        self.values_m.is_empty()
    }

    /// Its grid (`n = 0` for the zero profile).
    pub fn grid(&self) -> Grid {
        Grid {
            x0_m: self.x0_m,
            dx_m: self.dx_m,
            n: self.values_m.len(),
        }
    }

    /// Node values, m.
    pub fn values_m(&self) -> &[f64] {
        &self.values_m
    }

    /// Node slopes dr/dx.
    pub fn slopes(&self) -> &[f64] {
        &self.slopes
    }

    /// Cell index and local coordinate t ∈ [0, 1] of `x`, or the end node
    /// outside the grid.
    #[inline]
    fn locate(&self, x_m: f64) -> Located {
        let n = self.values_m.len();
        if n == 0 {
            return Located::Zero;
        }
        let t = (x_m - self.x0_m) * self.inv_dx;
        if t.is_nan() {
            return Located::Zero;
        }
        if t < 0.0 {
            return Located::Outside(0);
        }
        if t > (n - 1) as f64 {
            return Located::Outside(n - 1);
        }
        let i = (t as usize).min(n - 2);
        Located::Cell(i, t - i as f64)
    }

    /// r(x), m.
    #[inline]
    pub fn value(&self, x_m: f64) -> f64 {
        self.value_and_slope(x_m).0
    }

    /// dr/dx (m/m), the derivative of [`Profile::value`].
    #[inline]
    pub fn slope(&self, x_m: f64) -> f64 {
        self.value_and_slope(x_m).1
    }

    /// (r(x), dr/dx) in one lookup: O(1), no allocation.
    #[inline]
    pub fn value_and_slope(&self, x_m: f64) -> (f64, f64) {
        match self.locate(x_m) {
            Located::Zero => (0.0, 0.0),
            Located::Outside(i) => (self.values_m[i], 0.0),
            Located::Cell(i, t) => hermite(
                t,
                self.dx_m,
                [self.values_m[i], self.values_m[i + 1]],
                [self.slopes[i], self.slopes[i + 1]],
            ),
        }
    }

    /// Multiplies values and slopes by `factor`.
    pub fn scale(&mut self, factor: f64) {
        self.values_m.iter_mut().for_each(|v| *v *= factor);
        self.slopes.iter_mut().for_each(|v| *v *= factor);
    }

    /// Root mean square of the node values, m (0 for the zero profile).
    pub fn rms_m(&self) -> f64 {
        if self.values_m.is_empty() {
            return 0.0;
        }
        (self.values_m.iter().map(|v| v * v).sum::<f64>() / self.values_m.len() as f64).sqrt()
    }

    /// Largest |value| at the nodes, m.
    pub fn max_abs_m(&self) -> f64 {
        self.values_m.iter().fold(0.0, |m, v| m.max(v.abs()))
    }
}

/// Cubic Hermite interpolation on a cell of length `h` at t ∈ [0, 1] from
/// end values `y` and end slopes `m` (per unit x): (value, d/dx).
#[inline]
pub(crate) fn hermite(t: f64, h: f64, y: [f64; 2], m: [f64; 2]) -> (f64, f64) {
    let (m0, m1) = (m[0] * h, m[1] * h);
    let t2 = t * t;
    let t3 = t2 * t;
    let v = (2.0 * t3 - 3.0 * t2 + 1.0) * y[0]
        + (t3 - 2.0 * t2 + t) * m0
        + (3.0 * t2 - 2.0 * t3) * y[1]
        + (t3 - t2) * m1;
    let d = (6.0 * t2 - 6.0 * t) * (y[0] - y[1])
        + (3.0 * t2 - 4.0 * t + 1.0) * m0
        + (3.0 * t2 - 2.0 * t) * m1;
    (v, d / h)
}

enum Located {
    Zero,
    Outside(usize),
    Cell(usize, f64),
}

/// One profile per [`TrackPath`], generated on a common grid, with what the
/// generator did.
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileSet {
    grid: Grid,
    profiles: [Profile; 6],
    /// How the profiles were made, and soft warnings.
    pub info: GenerationInfo,
}

/// A record of how a [`ProfileSet`] was generated.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct GenerationInfo {
    /// The model ([`ProfileRequest::kind`](super::ProfileRequest::kind)).
    pub kind: String,
    /// Sampling method name, for random spectra.
    pub method: Option<String>,
    /// Band generated, cycle/m, for random spectra.
    pub band_cycle_per_m: Option<(f64, f64)>,
    /// Target r.m.s. of each path (√ of the PSD integral over the band,
    /// times the amplitude scale), m, in [`TrackPath::ALL`] order; `None`
    /// for measured profiles.
    pub target_rms_m: Option<[f64; 6]>,
    /// Things the user should know (e.g. a measured file extended by its
    /// end values, an FFT sample's period).
    pub notes: Vec<String>,
}

impl ProfileSet {
    /// Zero profiles on `grid`.
    pub fn zero(grid: Grid) -> ProfileSet {
        ProfileSet {
            grid,
            profiles: Default::default(),
            info: GenerationInfo {
                kind: "none".into(),
                ..GenerationInfo::default()
            },
        }
    }

    /// A set from explicit profiles (in [`TrackPath::ALL`] order); `grid` is
    /// where [`ProfileSet::write_csv`] samples them.
    pub fn from_profiles(grid: Grid, profiles: [Profile; 6], info: GenerationInfo) -> ProfileSet {
        ProfileSet {
            grid,
            profiles,
            info,
        }
    }

    /// The common grid.
    pub fn grid(&self) -> Grid {
        self.grid
    }

    /// The profile of `path`.
    pub fn profile(&self, path: TrackPath) -> &Profile {
        &self.profiles[path.index()]
    }

    /// Replaces the profile of `path`.
    pub fn set_profile(&mut self, path: TrackPath, profile: Profile) {
        self.profiles[path.index()] = profile;
    }

    /// r(x) on `path`, m (+z for running paths, +y for the others).
    #[inline]
    pub fn value(&self, path: TrackPath, x_m: f64) -> f64 {
        self.profiles[path.index()].value(x_m)
    }

    /// dr/dx on `path`.
    #[inline]
    pub fn slope(&self, path: TrackPath, x_m: f64) -> f64 {
        self.profiles[path.index()].slope(x_m)
    }

    /// (r(x), dr/dx) on `path`: the signature of
    /// `coupling::Surface::value_slope`.
    #[inline]
    pub fn value_slope(&self, path: TrackPath, x_m: f64) -> (f64, f64) {
        self.profiles[path.index()].value_and_slope(x_m)
    }

    /// The paths with their profiles, in [`TrackPath::ALL`] order.
    pub fn iter(&self) -> impl Iterator<Item = (TrackPath, &Profile)> {
        TrackPath::ALL.into_iter().zip(self.profiles.iter())
    }

    /// Writes the CSV of `monorail-vbi profile`: header `x_m` and the six
    /// path names, then one row per grid node, values in metres, every
    /// number in the shortest form that reads back to the same f64.
    pub fn write_csv<W: Write>(&self, mut w: W) -> std::io::Result<()> {
        write!(w, "x_m")?;
        // Every column carries its unit (metres), as the MCAP fields do.
        for p in TrackPath::ALL {
            write!(w, ",{}_m", p.name())?;
        }
        writeln!(w)?;
        for i in 0..self.grid.n {
            let x = self.grid.x(i);
            // Nodes are multiples of dx; printing the rounded value avoids
            // 0.15000000000000002-style noise in the x column.
            write!(w, "{}", round_to(x, 1e-9))?;
            for p in &self.profiles {
                let v = if p.is_zero() {
                    0.0
                } else if p.grid() == self.grid {
                    p.values_m[i]
                } else {
                    p.value(x)
                };
                write!(w, ",{v}")?;
            }
            writeln!(w)?;
        }
        w.flush()
    }
}

/// `x` rounded to a multiple of `q`.
fn round_to(x: f64, q: f64) -> f64 {
    let r = (x / q).round() * q;
    if r == 0.0 { 0.0 } else { r }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hermite_reproduces_cubics_and_slope_is_the_derivative() {
        let f = |x: f64| {
            (
                0.3 * x * x * x - x * x + 2.0 * x - 1.0,
                0.9 * x * x - 2.0 * x + 2.0,
            )
        };
        let p = Profile::sampled(-1.0, 0.25, 17, f).unwrap();
        for k in 0..=400 {
            let x = -1.0 + k as f64 * 0.01;
            let (v, s) = p.value_and_slope(x);
            assert!((v - f(x).0).abs() < 1e-12, "{x}");
            assert!((s - f(x).1).abs() < 1e-11, "{x}");
            // Slope is the derivative of value (central difference, inside).
            if k > 0 && k < 400 {
                let h = 1e-6;
                let fd = (p.value(x + h) - p.value(x - h)) / (2.0 * h);
                assert!((fd - s).abs() < 1e-6, "{x}");
            }
        }
        // Outside: end values held, zero slope.
        assert_eq!(p.value_and_slope(-5.0), (p.values_m()[0], 0.0));
        assert_eq!(p.value_and_slope(10.0), (p.values_m()[16], 0.0));
        assert_eq!(Profile::zero().value_and_slope(1.0), (0.0, 0.0));
    }

    #[test]
    fn bad_grids_are_errors() {
        assert!(Profile::new(0.0, 0.0, vec![0.0; 3], vec![0.0; 3]).is_err());
        assert!(Profile::new(0.0, 0.1, vec![0.0; 3], vec![0.0; 2]).is_err());
        assert!(Profile::new(f64::NAN, 0.1, vec![0.0; 3], vec![0.0; 3]).is_err());
    }

    #[test]
    fn csv_has_header_and_one_row_per_node() {
        let grid = Grid {
            x0_m: -0.1,
            dx_m: 0.05,
            n: 4,
        };
        let mut set = ProfileSet::zero(grid);
        set.set_profile(
            TrackPath::GuideRight,
            Profile::sampled(-0.1, 0.05, 4, |x| (2.0 * x, 2.0)).unwrap(),
        );
        let mut out = Vec::new();
        set.write_csv(&mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(
            lines[0],
            "x_m,running_left_m,running_right_m,guide_left_m,guide_right_m,stabilizing_left_m,stabilizing_right_m"
        );
        assert_eq!(lines.len(), 5);
        assert_eq!(lines[1], "-0.1,0,0,0,-0.2,0,0");
        assert!(lines[4].starts_with("0.05,0,0,0,0.1"), "{}", lines[4]);
    }
}
