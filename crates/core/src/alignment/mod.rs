//! Plan alignment of a track centre line: tangents, circular arcs and
//! clothoid transitions, with cant (superelevation).
//!
//! Conventions (shared by the bridge mesh, the contacts and the vehicle
//! loads):
//! - global x along the first tangent, y to the left, z up; the alignment
//!   starts at the origin heading along +x and lies in the horizontal plane
//!   (no vertical curve);
//! - `s` is the arc length along the centre line from the alignment start,
//!   the track coordinate the train and the irregularity profiles use;
//!   before the first element and after the last the alignment continues
//!   straight (after the last with the end cant held, so nothing jumps);
//! - curvature κ is signed, κ > 0 turns left (towards +y); an arc of radius
//!   R has κ = ±1/R;
//! - a clothoid's curvature is linear in s from the curvature where it
//!   starts to the curvature where it ends, and the cant ramps linearly
//!   along it between the same neighbours (the straight-line ramp of
//!   EN 13803 §6.3 / the linear superelevation run-off);
//! - cant φ is the bank angle of the running surface: φ > 0 tilts the
//!   section's `up` towards +lateral (left), i.e. raises the right side,
//!   which is the outer side of a left curve.
//!
//! Positions come from the heading θ(s) = θ₀ + ∫κ ds, which is a quadratic
//! in s within an element, integrated exactly to rounding: every element is
//! cut into pieces over which θ changes by at most [`MAX_PIECE_TURN_RAD`],
//! and x(s), y(s) = ∫(cos θ, sin θ) ds over a piece by 16-point
//! Gauss–Legendre quadrature (error below 1e-20 of the piece length for that
//! turn). Clothoid positions are the Fresnel integrals; the unit tests check
//! them against their tables.
//!
//! A parallel alignment ([`Alignment::offset`]) lies at a plan distance d
//! to the left of the base line, with its own arc length s′:
//! ds′ = (1 − κ d) ds, so s′ − s′₀ = u − d(θ(s) − θ(s₀)) (a quadratic in u
//! within a piece, solved exactly), κ′ = κ / (1 − κ d), same heading and
//! cant. The offset is horizontal (the double-track beams stand side by
//! side at the same level).

use std::f64::consts::FRAC_PI_2;

/// Largest change of heading within one quadrature piece (rad).
pub const MAX_PIECE_TURN_RAD: f64 = 0.25;

/// Errors in an alignment's definition.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AlignmentError {
    /// An element's length is not positive and finite.
    #[error("alignment element {index}: length {length_m} m must be positive and finite")]
    Length {
        /// Element index (from 0).
        index: usize,
        /// The length given.
        length_m: f64,
    },
    /// An arc's radius is zero or not finite.
    #[error("alignment element {index}: radius {radius_m} m must be non-zero and finite")]
    Radius {
        /// Element index (from 0).
        index: usize,
        /// The radius given.
        radius_m: f64,
    },
    /// A cant is not finite or not within ±90°.
    #[error("alignment element {index}: cant {cant_rad} rad must be finite and within ±π/2")]
    Cant {
        /// Element index (from 0).
        index: usize,
        /// The cant given.
        cant_rad: f64,
    },
    /// A parallel alignment at this offset would reach or cross the centre
    /// of curvature somewhere (1 − κ d ≤ 0).
    #[error(
        "an offset of {offset_m} m does not fit a curve of radius {radius_m} m (the offset must be smaller than the radius)"
    )]
    Offset {
        /// The total lateral offset asked for.
        offset_m: f64,
        /// The smallest radius on that side.
        radius_m: f64,
    },
}

/// One element of a plan alignment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Element {
    /// Straight, no cant.
    Tangent {
        /// Length (m).
        length_m: f64,
    },
    /// Transition: curvature and cant linear in s from the end values of
    /// the element before to the start values of the element after (a
    /// straight, no cant, at either end of the list).
    Clothoid {
        /// Length (m).
        length_m: f64,
    },
    /// Circular arc with constant cant.
    Arc {
        /// Length along the centre line (m).
        length_m: f64,
        /// Signed radius (m): > 0 turns left.
        radius_m: f64,
        /// Cant (rad), > 0 raises the right side.
        cant_rad: f64,
    },
}

/// Centre-line point and canted unit frame at one track coordinate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackFrame {
    /// Centre-line point (m, global).
    pub origin_m: [f64; 3],
    /// Unit tangent (direction of increasing s).
    pub tangent: [f64; 3],
    /// Unit lateral axis of the canted section (left).
    pub lateral: [f64; 3],
    /// Unit normal of the canted running surface.
    pub up: [f64; 3],
}

impl TrackFrame {
    /// The global position of a point given in the section frame:
    /// origin + along·tangent + lateral·lateral + up·up.
    pub fn point(&self, along_m: f64, lateral_m: f64, up_m: f64) -> [f64; 3] {
        std::array::from_fn(|i| {
            self.origin_m[i]
                + along_m * self.tangent[i]
                + lateral_m * self.lateral[i]
                + up_m * self.up[i]
        })
    }

    /// The rotation whose rows are (tangent, lateral, up): local = R · global.
    pub fn rows(&self) -> [[f64; 3]; 3] {
        [self.tangent, self.lateral, self.up]
    }
}

/// A piece of an element: κ and φ linear in the local parameter u ∈ [0, len].
#[derive(Debug, Clone, Copy, PartialEq)]
struct Piece {
    /// Base arc length at the piece start.
    s0: f64,
    len: f64,
    kappa0: f64,
    /// dκ/ds.
    kappa_rate: f64,
    cant0: f64,
    /// dφ/ds.
    cant_rate: f64,
    theta0: f64,
    /// Base centre-line point at the piece start.
    x0: f64,
    y0: f64,
}

impl Piece {
    fn kappa(&self, u: f64) -> f64 {
        self.kappa0 + self.kappa_rate * u
    }
    fn theta(&self, u: f64) -> f64 {
        self.theta0 + u * (self.kappa0 + 0.5 * self.kappa_rate * u)
    }
    fn cant(&self, u: f64) -> f64 {
        self.cant0 + self.cant_rate * u
    }
    /// Base position at u ∈ [0, len] (Gauss–Legendre, exact to rounding for
    /// a piece turn ≤ [`MAX_PIECE_TURN_RAD`]).
    fn position(&self, u: f64) -> [f64; 2] {
        let half = 0.5 * u;
        let (mut x, mut y) = (0.0, 0.0);
        for (xi, w) in GAUSS_16 {
            for sign in [-1.0, 1.0] {
                let t = half * (1.0 + sign * xi);
                let th = self.theta(t);
                x += w * th.cos();
                y += w * th.sin();
            }
        }
        [self.x0 + half * x, self.y0 + half * y]
    }
}

/// Positive nodes and weights of the 16-point Gauss–Legendre rule on
/// [−1, 1] (Abramowitz & Stegun Table 25.4).
const GAUSS_16: [(f64, f64); 8] = [
    (0.095_012_509_837_637_44, 0.189_450_610_455_068_5),
    (0.281_603_550_779_258_9, 0.182_603_415_044_923_6),
    (0.458_016_777_657_227_4, 0.169_156_519_395_002_5),
    (0.617_876_244_402_643_7, 0.149_595_988_816_576_7),
    (0.755_404_408_355_003, 0.124_628_971_255_533_9),
    (0.865_631_202_387_831_7, 0.095_158_511_682_492_78),
    (0.944_575_023_073_232_6, 0.062_253_523_938_647_89),
    (0.989_400_934_991_649_9, 0.027_152_459_411_754_09),
];

/// Plan alignment of a track centre line: tangents, circular arcs, clothoid
/// transitions, with cant (module docs: conventions and integration).
#[derive(Debug, Clone, PartialEq)]
pub struct Alignment {
    pieces: Vec<Piece>,
    /// End of the base line: arc length, point, heading, cant.
    end_s: f64,
    end_xy: [f64; 2],
    end_theta: f64,
    end_cant: f64,
    /// Plan offset of this line from the base line (m, left).
    offset_m: f64,
    /// This line's own arc length at each piece start, and at the end.
    piece_s_own: Vec<f64>,
    end_s_own: f64,
}

/// Where a track coordinate falls on the base line.
enum Place<'a> {
    Before(f64),
    In(&'a Piece, f64),
    After(f64),
}

impl Alignment {
    /// The x axis, no cant.
    pub fn straight() -> Self {
        Self {
            pieces: Vec::new(),
            end_s: 0.0,
            end_xy: [0.0, 0.0],
            end_theta: 0.0,
            end_cant: 0.0,
            offset_m: 0.0,
            piece_s_own: Vec::new(),
            end_s_own: 0.0,
        }
    }

    /// The alignment made of `elements` in order, starting at the origin
    /// along +x.
    pub fn new(elements: &[Element]) -> Result<Self, AlignmentError> {
        // End (curvature, cant) of each element, for the clothoids.
        let mut ends = Vec::with_capacity(elements.len());
        for (index, e) in elements.iter().enumerate() {
            let length_m = match *e {
                Element::Tangent { length_m } | Element::Clothoid { length_m } => length_m,
                Element::Arc { length_m, .. } => length_m,
            };
            if !(length_m.is_finite() && length_m > 0.0) {
                return Err(AlignmentError::Length { index, length_m });
            }
            ends.push(match *e {
                Element::Tangent { .. } => Some((0.0, 0.0)),
                Element::Clothoid { .. } => None,
                Element::Arc {
                    radius_m, cant_rad, ..
                } => {
                    if !(radius_m.is_finite() && radius_m != 0.0) {
                        return Err(AlignmentError::Radius { index, radius_m });
                    }
                    if !(cant_rad.is_finite() && cant_rad.abs() < FRAC_PI_2) {
                        return Err(AlignmentError::Cant { index, cant_rad });
                    }
                    Some((1.0 / radius_m, cant_rad))
                }
            });
        }
        let mut pieces = Vec::new();
        let (mut s, mut xy, mut theta) = (0.0, [0.0, 0.0], 0.0);
        let mut last_cant = 0.0;
        for (index, e) in elements.iter().enumerate() {
            let (len, (k0, c0), (k1, c1)) = match *e {
                Element::Tangent { length_m } => (length_m, (0.0, 0.0), (0.0, 0.0)),
                Element::Arc {
                    length_m,
                    radius_m,
                    cant_rad,
                } => (
                    length_m,
                    (1.0 / radius_m, cant_rad),
                    (1.0 / radius_m, cant_rad),
                ),
                Element::Clothoid { length_m } => {
                    let before = ends[..index]
                        .iter()
                        .rev()
                        .find_map(|x| *x)
                        .unwrap_or((0.0, 0.0));
                    let after = ends[index + 1..]
                        .iter()
                        .find_map(|x| *x)
                        .unwrap_or((0.0, 0.0));
                    (length_m, before, after)
                }
            };
            let kappa_rate = (k1 - k0) / len;
            let cant_rate = (c1 - c0) / len;
            // Pieces with a turn ≤ MAX_PIECE_TURN_RAD each (|θ′| ≤ max |κ|).
            let turn = len * k0.abs().max(k1.abs());
            let n = ((turn / MAX_PIECE_TURN_RAD).ceil() as usize).max(1);
            for i in 0..n {
                let a = len * i as f64 / n as f64;
                let b = len * (i + 1) as f64 / n as f64;
                let kappa0 = k0 + kappa_rate * a;
                let piece = Piece {
                    s0: s + a,
                    len: b - a,
                    kappa0,
                    kappa_rate,
                    cant0: c0 + cant_rate * a,
                    cant_rate,
                    theta0: theta,
                    x0: xy[0],
                    y0: xy[1],
                };
                xy = piece.position(piece.len);
                theta = piece.theta(piece.len);
                pieces.push(piece);
            }
            s += len;
            last_cant = c1;
        }
        let mut out = Self {
            pieces,
            end_s: s,
            end_xy: xy,
            end_theta: theta,
            end_cant: last_cant,
            offset_m: 0.0,
            piece_s_own: Vec::new(),
            end_s_own: 0.0,
        };
        out.set_offset(0.0);
        Ok(out)
    }

    /// A symmetric curve: `tangent_m` straight, a clothoid of
    /// `transition_m` (none if 0), an arc of `arc_m` with signed radius and
    /// cant, the mirror clothoid and `tangent_m` straight again.
    pub fn curve(
        tangent_m: f64,
        transition_m: f64,
        arc_m: f64,
        radius_m: f64,
        cant_rad: f64,
    ) -> Result<Self, AlignmentError> {
        let mut e = Vec::new();
        if tangent_m > 0.0 {
            e.push(Element::Tangent {
                length_m: tangent_m,
            });
        }
        if transition_m > 0.0 {
            e.push(Element::Clothoid {
                length_m: transition_m,
            });
        }
        e.push(Element::Arc {
            length_m: arc_m,
            radius_m,
            cant_rad,
        });
        if transition_m > 0.0 {
            e.push(Element::Clothoid {
                length_m: transition_m,
            });
        }
        if tangent_m > 0.0 {
            e.push(Element::Tangent {
                length_m: tangent_m,
            });
        }
        Self::new(&e)
    }

    /// Whether the line is the straight x axis shifted sideways by
    /// [`Self::offset_m`] (no element).
    pub fn is_straight(&self) -> bool {
        self.pieces.is_empty()
    }

    /// Plan offset of this line from the base line it was built from (m,
    /// left).
    pub fn offset_m(&self) -> f64 {
        self.offset_m
    }

    /// This line's own arc length over the elements (0 for [`Self::straight`]).
    pub fn length_m(&self) -> f64 {
        self.end_s_own
    }

    /// Smallest radius over the elements (m, unsigned; infinite if none).
    pub fn min_radius_m(&self) -> f64 {
        let k = self
            .pieces
            .iter()
            .map(|p| p.kappa0.abs().max(p.kappa(p.len).abs()))
            .fold(0.0, f64::max);
        let k = k / (1.0 - k * self.offset_m.abs()).max(f64::MIN_POSITIVE);
        1.0 / k
    }

    fn set_offset(&mut self, d: f64) {
        self.offset_m = d;
        self.piece_s_own.clear();
        let mut own = 0.0;
        for p in &self.pieces {
            self.piece_s_own.push(own);
            own += p.len - d * (p.theta(p.len) - p.theta0);
        }
        self.end_s_own = own;
    }

    /// Parallel alignment at `lateral_m` to the left (in plan); its track
    /// coordinate is its own arc length. See [`Self::try_offset`].
    ///
    /// # Panics
    /// If the offset reaches a centre of curvature (|d| ≥ R on the inner
    /// side); the case check rejects such a track spacing first.
    pub fn offset(&self, lateral_m: f64) -> Alignment {
        match self.try_offset(lateral_m) {
            Ok(a) => a,
            Err(e) => panic!("{e}"),
        }
    }

    /// Parallel alignment at `lateral_m` to the left, or an error if
    /// 1 − κ d ≤ 0 anywhere (d the total offset from the base line).
    pub fn try_offset(&self, lateral_m: f64) -> Result<Alignment, AlignmentError> {
        let d = self.offset_m + lateral_m;
        for p in &self.pieces {
            for k in [p.kappa0, p.kappa(p.len)] {
                if !d.is_finite() || 1.0 - k * d <= 0.0 {
                    return Err(AlignmentError::Offset {
                        offset_m: d,
                        radius_m: 1.0 / k,
                    });
                }
            }
        }
        let mut out = self.clone();
        out.set_offset(d);
        Ok(out)
    }

    /// This line's own track coordinate at the point abreast of the base
    /// line's coordinate `base_s_m` (on the same normal): s′ = s − d(θ(s) −
    /// θ(0)). The identity on the base line and before the start.
    pub fn station_from_base_m(&self, base_s_m: f64) -> f64 {
        let d = self.offset_m;
        if self.pieces.is_empty() || base_s_m <= 0.0 || d == 0.0 {
            return base_s_m;
        }
        if base_s_m >= self.end_s {
            return self.end_s_own + (base_s_m - self.end_s);
        }
        let i = self.pieces.partition_point(|p| p.s0 <= base_s_m) - 1;
        let p = &self.pieces[i];
        let u = (base_s_m - p.s0).clamp(0.0, p.len);
        self.piece_s_own[i] + u - d * (p.theta(u) - p.theta0)
    }

    /// Base-line place of this line's coordinate `s_m`.
    fn place(&self, s_m: f64) -> Place<'_> {
        if self.pieces.is_empty() || s_m <= 0.0 {
            return Place::Before(s_m);
        }
        if s_m >= self.end_s_own {
            return Place::After(s_m - self.end_s_own);
        }
        let i = self.piece_s_own.partition_point(|&x| x <= s_m) - 1;
        let p = &self.pieces[i];
        let c = s_m - self.piece_s_own[i];
        let d = self.offset_m;
        // c = u − d(κ₀u + ½κ′u²)  ⇔  a u² − b u + c = 0 (stable root).
        let a = 0.5 * d * p.kappa_rate;
        let b = 1.0 - d * p.kappa0;
        let disc = (b * b - 4.0 * a * c).max(0.0);
        let u = 2.0 * c / (b + disc.sqrt());
        Place::In(p, u.clamp(0.0, p.len))
    }

    /// (base κ, θ, φ, dφ/ds of the base, base point) at this line's `s_m`.
    fn base_state(&self, s_m: f64) -> (f64, f64, f64, f64, [f64; 2]) {
        match self.place(s_m) {
            Place::Before(s) => (0.0, 0.0, 0.0, 0.0, [s, 0.0]),
            Place::In(p, u) => (
                p.kappa(u),
                p.theta(u),
                p.cant(u),
                p.cant_rate,
                p.position(u),
            ),
            Place::After(e) => {
                let (c, sn) = (self.end_theta.cos(), self.end_theta.sin());
                (
                    0.0,
                    self.end_theta,
                    self.end_cant,
                    0.0,
                    [self.end_xy[0] + e * c, self.end_xy[1] + e * sn],
                )
            }
        }
    }

    /// Signed curvature at `s_m` (1/m): > 0 turns left (towards +y).
    pub fn curvature_1_per_m(&self, s_m: f64) -> f64 {
        let (k, ..) = self.base_state(s_m);
        k / (1.0 - k * self.offset_m)
    }

    /// Bank angle at `s_m` (rad): > 0 tilts `up` towards +lateral (left).
    pub fn cant_rad(&self, s_m: f64) -> f64 {
        self.base_state(s_m).2
    }

    /// d(cant)/ds at `s_m` (rad/m), per metre of this line.
    pub fn cant_rate_rad_per_m(&self, s_m: f64) -> f64 {
        let (k, _, _, rate, _) = self.base_state(s_m);
        rate / (1.0 - k * self.offset_m)
    }

    /// Plan angle of the tangent from global x at `s_m` (rad).
    pub fn heading_rad(&self, s_m: f64) -> f64 {
        self.base_state(s_m).1
    }

    /// Centre-line point and canted unit frame at arc length `s_m`.
    pub fn frame(&self, s_m: f64) -> TrackFrame {
        let (_, theta, phi, _, xy) = self.base_state(s_m);
        let (c, sn) = (theta.cos(), theta.sin());
        let (cp, sp) = (phi.cos(), phi.sin());
        let d = self.offset_m;
        // Plan normal n = (−sin θ, cos θ, 0); up = cos φ z + sin φ n,
        // lateral = cos φ n − sin φ z, so tangent × lateral = up.
        TrackFrame {
            origin_m: [xy[0] - d * sn, xy[1] + d * c, 0.0],
            tangent: [c, sn, 0.0],
            lateral: [-cp * sn, cp * c, -sp],
            up: [-sp * sn, sp * c, cp],
        }
    }
}

#[cfg(test)]
mod tests;
