//! Retained bridge mode shapes along the track beams, tabulated at the
//! beam-axis nodes and interpolated at moving contact points.
//!
//! For a point at lever arm (l_y, l_z) from the shear centre, the small
//! rotation θ moves it by u + θ × l, so its displacement along a unit normal
//! n = (0, n_y, n_z) is
//!
//! ψ = n_y u_y + n_z u_z + (n_z l_y − n_y l_z) θ_x,
//!
//! with u_y, u_z interpolated by Hermite cubics from the nodal displacements
//! and slopes (θ_z = ∂u_y/∂x, θ_y = −∂u_z/∂x) and θ_x linearly. Torsion
//! therefore enters through the lever arms of eccentric tyres (running
//! surface above the shear centre, guide and stabilizing tyres on the sides).

use super::hermite::ElementWeights;

/// Where a tyre touches the beam cross-section, and in which direction it
/// pushes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionPoint {
    /// Lateral lever arm from the shear centre, m (left positive).
    pub lever_y_m: f64,
    /// Vertical lever arm from the shear centre, m (up positive).
    pub lever_z_m: f64,
    /// y component of the unit normal from the beam surface to the tyre.
    pub normal_y: f64,
    /// z component of the unit normal from the beam surface to the tyre.
    pub normal_z: f64,
}

impl SectionPoint {
    /// Weight of the torsion angle θ_x in ψ.
    #[inline]
    fn torsion_arm(&self) -> f64 {
        self.normal_z * self.lever_y_m - self.normal_y * self.lever_z_m
    }

    /// The weights (n_y, n_z, arm) of u_y, u_z and θ_x in ψ.
    #[inline]
    pub fn weights(&self) -> [f64; 3] {
        [self.normal_y, self.normal_z, self.torsion_arm()]
    }

    /// A vertical reading at the shear centre (beam deflection).
    pub const VERTICAL: SectionPoint = SectionPoint {
        lever_y_m: 0.0,
        lever_z_m: 0.0,
        normal_y: 0.0,
        normal_z: 1.0,
    };

    /// A lateral reading at the shear centre.
    pub const LATERAL: SectionPoint = SectionPoint {
        lever_y_m: 0.0,
        lever_z_m: 0.0,
        normal_y: 1.0,
        normal_z: 0.0,
    };
}

/// Number of tabulated components per node and mode: u_y, θ_z, u_z, θ_y, θ_x.
pub const NODE_COMPONENTS: usize = 5;

/// One span of one track beam: its axis nodes and their mode values.
#[derive(Debug, Clone, PartialEq)]
pub struct SpanTable {
    /// Node x coordinates, strictly ascending, from span start to end.
    pub x_m: Vec<f64>,
    /// Mode values, node-major then component then mode:
    /// `values[(node * 5 + c) * n_modes + mode]` with
    /// c = (u_y, θ_z, u_z, θ_y, θ_x), so that loops over modes are
    /// contiguous.
    pub values: Vec<f64>,
    /// FE node of each table node (empty when the table is not from an FE
    /// model); used to distribute point loads onto the model.
    pub nodes: Vec<usize>,
}

/// The full-DOF indices (6 per node: u_x, u_y, u_z, θ_x, θ_y, θ_z) of the
/// tabulated components (u_y, θ_z, u_z, θ_y, θ_x) of node `n`.
pub fn component_dofs(n: usize) -> [usize; NODE_COMPONENTS] {
    [6 * n + 1, 6 * n + 5, 6 * n + 2, 6 * n + 4, 6 * n + 3]
}

/// A span of a track beam by its FE axis nodes and their x.
#[derive(Debug, Clone, PartialEq)]
pub struct SpanNodes {
    /// FE node indices along the span (x ascending).
    pub nodes: Vec<usize>,
    /// Their track coordinates (arc length along the beam's alignment), m.
    pub x_m: Vec<f64>,
    /// Per node, the local track frame as rows (tangent, lateral, up) in
    /// global coordinates (a curved, canted beam), or empty: the global
    /// axes (a straight beam along x). The tables hold the nodal motion in
    /// this frame, so the lever arms and normals of [`SectionPoint`] are in
    /// the local canted section.
    pub frames: Vec<[[f64; 3]; 3]>,
}

/// Nodal weights of a point force or reading: (full DOF, weight) pairs, 10
/// on a straight beam (5 components at 2 nodes), 30 on a curved one (each
/// local component a combination of three global DOFs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadWeights {
    terms: [(usize, f64); 30],
    len: usize,
}

impl LoadWeights {
    /// Ten zero weights on DOF 0 (a point that reads nothing).
    pub const ZERO: LoadWeights = LoadWeights {
        terms: [(0, 0.0); 30],
        len: 10,
    };

    /// The (DOF, weight) pairs.
    pub fn iter(&self) -> std::slice::Iter<'_, (usize, f64)> {
        self.terms[..self.len].iter()
    }
}

impl IntoIterator for LoadWeights {
    type Item = (usize, f64);
    type IntoIter = std::iter::Take<std::array::IntoIter<(usize, f64), 30>>;
    fn into_iter(self) -> Self::IntoIter {
        self.terms.into_iter().take(self.len)
    }
}

/// Tabulated mode shapes of every track beam.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackModes {
    n_modes: usize,
    /// Per beam, its spans in ascending x.
    beams: Vec<Vec<SpanTable>>,
    /// Per beam and span: the integral ∫u dx from the span start to each
    /// node of u_y, u_z, θ_x, per mode: `[(node * 3 + f) * n_modes + mode]`
    /// (for contact patches).
    cum: Vec<Vec<Vec<f64>>>,
    /// Per beam and span, the local frame of each node (empty: global).
    frames: Vec<Vec<Vec<[[f64; 3]; 3]>>>,
}

/// Antiderivatives ∫₀ˢ of the Hermite weights [w_a, slope_a, w_b, slope_b]
/// and of the linear weights [a, b] on an element of length `len`.
#[inline]
fn integrated_weights(s: f64, len: f64) -> ([f64; 4], [f64; 2]) {
    let xi = s / len;
    let (x2, x3, x4) = (xi * xi, xi * xi * xi, xi * xi * xi * xi);
    (
        [
            len * (xi - x3 + 0.5 * x4),
            len * len * (0.5 * x2 - 2.0 / 3.0 * x3 + 0.25 * x4),
            len * (x3 - 0.5 * x4),
            len * len * (-x3 / 3.0 + 0.25 * x4),
        ],
        [len * (xi - 0.5 * x2), 0.5 * len * x2],
    )
}

/// Position of a point on a beam: span, element and local coordinate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Location {
    /// Span index within the beam.
    pub span: usize,
    /// Element (node interval) index within the span.
    pub element: usize,
    /// Distance from the element's first node, m.
    pub s_m: f64,
    /// Element length, m.
    pub len_m: f64,
}

/// The ends of a contact patch, located once for the section components
/// that share them (`TrackModes::patch_components`).
struct PatchEnds {
    lo: f64,
    hi: f64,
    /// 1 / (2 half_m).
    inv: f64,
    /// Whether any part of the patch is on the bridge.
    on: bool,
    at_lo: Option<Location>,
    at_hi: Option<Location>,
}

/// Interpolated fields of every mode at one point (per mode: value and
/// x-derivative).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PointFields {
    /// Lateral displacement u_y.
    pub uy: f64,
    /// Vertical displacement u_z.
    pub uz: f64,
    /// Torsion angle θ_x.
    pub rx: f64,
    /// Bending rotation θ_y = −∂u_z/∂x (vertical bending, "end rotation").
    pub ry: f64,
    /// Bending rotation θ_z = ∂u_y/∂x.
    pub rz: f64,
}

impl TrackModes {
    /// Builds the tables; every span needs ≥ 2 nodes in strictly ascending
    /// x and `n_nodes * n_modes * 5` values.
    pub fn new(n_modes: usize, beams: Vec<Vec<SpanTable>>) -> Result<Self, String> {
        for (b, spans) in beams.iter().enumerate() {
            let mut prev_end = f64::NEG_INFINITY;
            for (s, t) in spans.iter().enumerate() {
                if t.x_m.len() < 2 {
                    return Err(format!("beam {b} span {s}: fewer than two nodes"));
                }
                if t.x_m
                    .windows(2)
                    .any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
                {
                    return Err(format!("beam {b} span {s}: node x not strictly ascending"));
                }
                if t.x_m[0] < prev_end {
                    return Err(format!("beam {b} span {s}: overlaps the previous span"));
                }
                prev_end = *t.x_m.last().unwrap_or(&prev_end);
                if t.values.len() != t.x_m.len() * n_modes * NODE_COMPONENTS {
                    return Err(format!("beam {b} span {s}: wrong number of mode values"));
                }
                if !t.nodes.is_empty() && t.nodes.len() != t.x_m.len() {
                    return Err(format!("beam {b} span {s}: node list and x disagree"));
                }
            }
        }
        // Cumulative integrals of u_y, u_z, θ_x along each span.
        let nm = n_modes;
        let cum = beams
            .iter()
            .map(|spans| {
                spans
                    .iter()
                    .map(|t| {
                        let n = t.x_m.len();
                        let mut c = vec![0.0; n * 3 * nm];
                        let stride = NODE_COMPONENTS * nm;
                        for k in 0..n - 1 {
                            let len = t.x_m[k + 1] - t.x_m[k];
                            let (hi, li) = integrated_weights(len, len);
                            let a = &t.values[k * stride..(k + 1) * stride];
                            let b = &t.values[(k + 1) * stride..(k + 2) * stride];
                            for m in 0..nm {
                                let v = |arr: &[f64], comp: usize| arr[comp * nm + m];
                                let iy = hi[0] * v(a, 0)
                                    + hi[1] * v(a, 1)
                                    + hi[2] * v(b, 0)
                                    + hi[3] * v(b, 1);
                                let iz = hi[0] * v(a, 2) - hi[1] * v(a, 3) + hi[2] * v(b, 2)
                                    - hi[3] * v(b, 3);
                                let ix = li[0] * v(a, 4) + li[1] * v(b, 4);
                                for (f, inc) in [iy, iz, ix].into_iter().enumerate() {
                                    c[((k + 1) * 3 + f) * nm + m] = c[(k * 3 + f) * nm + m] + inc;
                                }
                            }
                        }
                        c
                    })
                    .collect()
            })
            .collect();
        let frames = beams
            .iter()
            .map(|spans| vec![Vec::new(); spans.len()])
            .collect();
        Ok(TrackModes {
            n_modes,
            beams,
            cum,
            frames,
        })
    }

    /// A rigid track: one beam with one span from 0 to `length_m` and no
    /// modes, so every contact reads zero beam motion (vehicle-only runs and
    /// the vehicle check). `length_m` must be positive.
    pub fn rigid(length_m: f64) -> Result<Self, String> {
        Self::new(
            0,
            vec![vec![SpanTable {
                x_m: vec![0.0, length_m],
                values: Vec::new(),
                nodes: Vec::new(),
            }]],
        )
    }

    /// Tabulates `n_cols` full-DOF vectors (mode shapes, or static
    /// solutions) at the axis nodes of every span of every beam;
    /// `column(j)` is the j-th vector over full DOFs (6 per node).
    pub fn from_full_vectors<'v>(
        beams: &[Vec<SpanNodes>],
        n_cols: usize,
        column: impl Fn(usize) -> &'v [f64],
    ) -> Result<Self, String> {
        let cols: Vec<&[f64]> = (0..n_cols).map(column).collect();
        let tables = beams
            .iter()
            .map(|spans| {
                spans
                    .iter()
                    .map(|sp| {
                        let mut values =
                            Vec::with_capacity(sp.nodes.len() * NODE_COMPONENTS * n_cols);
                        for (k, &n) in sp.nodes.iter().enumerate() {
                            if let Some(r) = sp.frames.get(k) {
                                // Local (u_lat, θ_up, u_up, θ_lat, θ_tan).
                                let g =
                                    |c: &[f64], d: usize| c.get(6 * n + d).copied().unwrap_or(0.0);
                                for (row, rot) in [(1, 0), (2, 3), (2, 0), (1, 3), (0, 3)] {
                                    values.extend(cols.iter().map(|c| {
                                        (0..3).map(|i| r[row][i] * g(c, rot + i)).sum::<f64>()
                                    }));
                                }
                                continue;
                            }
                            for dof in component_dofs(n) {
                                values.extend(
                                    cols.iter().map(|c| c.get(dof).copied().unwrap_or(0.0)),
                                );
                            }
                        }
                        SpanTable {
                            x_m: sp.x_m.clone(),
                            values,
                            nodes: sp.nodes.clone(),
                        }
                    })
                    .collect()
            })
            .collect();
        let mut out = TrackModes::new(n_cols, tables)?;
        for (b, spans) in beams.iter().enumerate() {
            for (i, sp) in spans.iter().enumerate() {
                if !sp.frames.is_empty() {
                    if sp.frames.len() != sp.nodes.len() {
                        return Err(format!("beam {b} span {i}: node frames and nodes disagree"));
                    }
                    out.frames[b][i] = sp.frames.clone();
                }
            }
        }
        Ok(out)
    }

    /// Generalized nodal weights of a unit force along `point`'s normal at
    /// `x` on `beam` — the transpose of the interpolation, so that a load
    /// vector f with f\[dof\] += F·w does the same virtual work as the point
    /// force. `None` off the bridge or without FE node numbers.
    pub fn load_weights(&self, beam: usize, x: f64, point: &SectionPoint) -> Option<LoadWeights> {
        let loc = self.locate(beam, x)?;
        self.weights_at(beam, loc, point)
    }

    /// [`TrackModes::load_weights`] inside a given span (`x` clamped to it):
    /// also the weights that read a full-DOF field at a point of that span.
    pub fn load_weights_in_span(
        &self,
        beam: usize,
        span: usize,
        x: f64,
        point: &SectionPoint,
    ) -> Option<LoadWeights> {
        let t = self.beams.get(beam)?.get(span)?;
        let n = t.x_m.len();
        let x = x.clamp(t.x_m[0], t.x_m[n - 1]);
        let k = t
            .x_m
            .partition_point(|&xn| xn <= x)
            .saturating_sub(1)
            .min(n - 2);
        let loc = Location {
            span,
            element: k,
            s_m: x - t.x_m[k],
            len_m: t.x_m[k + 1] - t.x_m[k],
        };
        self.weights_at(beam, loc, point)
    }

    fn weights_at(&self, beam: usize, loc: Location, point: &SectionPoint) -> Option<LoadWeights> {
        let t = &self.beams[beam][loc.span];
        if t.nodes.is_empty() {
            return None;
        }
        let w = ElementWeights::at(loc.s_m, loc.len_m);
        let (ny, nz, arm) = (point.normal_y, point.normal_z, point.torsion_arm());
        let (h, l) = (w.h, w.l);
        let ca = [ny * h[0], ny * h[1], nz * h[0], -nz * h[1], arm * l[0]];
        let cb = [ny * h[2], ny * h[3], nz * h[2], -nz * h[3], arm * l[1]];
        let (na, nb) = (t.nodes[loc.element], t.nodes[loc.element + 1]);
        let mut out = LoadWeights::ZERO;
        let frames = &self.frames[beam][loc.span];
        if frames.is_empty() {
            let (da, db) = (component_dofs(na), component_dofs(nb));
            for c in 0..NODE_COMPONENTS {
                out.terms[c] = (da[c], ca[c]);
                out.terms[NODE_COMPONENTS + c] = (db[c], cb[c]);
            }
            return Some(out);
        }
        // Local component = row of R times the global translation or
        // rotation, so its weight spreads over three global DOFs.
        out.len = 30;
        for (k, (n, w)) in [(na, ca), (nb, cb)].into_iter().enumerate() {
            let r = &frames[loc.element + k];
            for (c, (row, rot)) in [(1, 0), (2, 3), (2, 0), (1, 3), (0, 3)]
                .into_iter()
                .enumerate()
            {
                for i in 0..3 {
                    out.terms[15 * k + 3 * c + i] = (6 * n + rot + i, w[c] * r[row][i]);
                }
            }
        }
        Some(out)
    }

    /// Number of retained modes.
    pub fn n_modes(&self) -> usize {
        self.n_modes
    }

    /// Number of track beams.
    pub fn n_beams(&self) -> usize {
        self.beams.len()
    }

    /// The spans of a beam.
    pub fn spans(&self, beam: usize) -> &[SpanTable] {
        &self.beams[beam]
    }

    /// x range of each span of `beam`.
    pub fn span_ranges(&self, beam: usize) -> Vec<(f64, f64)> {
        self.beams[beam]
            .iter()
            .map(|t| (t.x_m[0], t.x_m[t.x_m.len() - 1]))
            .collect()
    }

    /// Locates `x` on `beam`; `None` off the bridge. A point exactly at a
    /// joint belongs to the span that starts there (spans are half-open,
    /// the last one closed).
    pub fn locate(&self, beam: usize, x: f64) -> Option<Location> {
        let spans = self.beams.get(beam)?;
        let n = spans.len();
        for (i, t) in spans.iter().enumerate() {
            let x0 = t.x_m[0];
            let x1 = t.x_m[t.x_m.len() - 1];
            let inside = x >= x0 && (x < x1 || (i + 1 == n && x <= x1));
            if inside {
                // Element k covers [x_k, x_{k+1}).
                let k = t.x_m.partition_point(|&xn| xn <= x).saturating_sub(1);
                let k = k.min(t.x_m.len() - 2);
                let len = t.x_m[k + 1] - t.x_m[k];
                return Some(Location {
                    span: i,
                    element: k,
                    s_m: x - t.x_m[k],
                    len_m: len,
                });
            }
        }
        None
    }

    /// ψ and ∂ψ/∂x of every mode for a contact at `x` on `beam` (see module
    /// docs). Returns `false` (and zeros) off the bridge.
    ///
    /// At a span joint or a bridge end ψ may have a kink (the beam-end
    /// rotations of two simply supported spans) or a step (elastic bearings,
    /// a pier-borne end next to rigid ground). ∂ψ/∂x is then the one-sided
    /// derivative of the surface the point lies on — the span starting at a
    /// joint, zero on the ground — so the contact rate v ∂ψ/∂x of a point
    /// contact jumps by v\[∂ψ/∂x\] there (a finite force step c v \[∂ψ/∂x\]ᵀq on
    /// a damped tyre), and a step \[ψ\] contributes no distributional term
    /// v\[ψ\]δ(x − x_j): a point contact gets no impulse (velocity kick) at a
    /// joint, only the force step k\[ψ\]ᵀq of its spring.
    pub fn contact(
        &self,
        beam: usize,
        x: f64,
        point: &SectionPoint,
        psi: &mut [f64],
        dpsi: &mut [f64],
    ) -> bool {
        self.contact_weighted(beam, x, point.weights(), psi, dpsi)
    }

    /// [`TrackModes::contact`] for ψ = w₀ u_y + w₁ u_z + w₂ θ_x.
    fn contact_weighted(
        &self,
        beam: usize,
        x: f64,
        [ny, nz, arm]: [f64; 3],
        psi: &mut [f64],
        dpsi: &mut [f64],
    ) -> bool {
        let Some(loc) = self.locate(beam, x) else {
            psi.fill(0.0);
            dpsi.fill(0.0);
            return false;
        };
        let t = &self.beams[beam][loc.span];
        let w = ElementWeights::at(loc.s_m, loc.len_m);
        let nm = self.n_modes;
        let stride = NODE_COMPONENTS * nm;
        let a = &t.values[loc.element * stride..(loc.element + 1) * stride];
        let b = &t.values[(loc.element + 1) * stride..(loc.element + 2) * stride];
        // Combined weights per tabulated component: u_y carries θ_z slopes,
        // u_z carries −θ_y slopes.
        let (h, dh, l, dl) = (w.h, w.dh, w.l, w.dl);
        let ca = [ny * h[0], ny * h[1], nz * h[0], -nz * h[1], arm * l[0]];
        let cb = [ny * h[2], ny * h[3], nz * h[2], -nz * h[3], arm * l[1]];
        let da = [ny * dh[0], ny * dh[1], nz * dh[0], -nz * dh[1], arm * dl[0]];
        let db = [ny * dh[2], ny * dh[3], nz * dh[2], -nz * dh[3], arm * dl[1]];
        let psi = &mut psi[..nm];
        let dpsi = &mut dpsi[..nm];
        psi.fill(0.0);
        dpsi.fill(0.0);
        for comp in 0..NODE_COMPONENTS {
            let va = &a[comp * nm..(comp + 1) * nm];
            let vb = &b[comp * nm..(comp + 1) * nm];
            let (wa, wb, wda, wdb) = (ca[comp], cb[comp], da[comp], db[comp]);
            if wa == 0.0 && wb == 0.0 && wda == 0.0 && wdb == 0.0 {
                continue;
            }
            for (((p, dp), &x), &y) in psi.iter_mut().zip(dpsi.iter_mut()).zip(va).zip(vb) {
                *p += wa * x + wb * y;
                *dp += wda * x + wdb * y;
            }
        }
        true
    }

    /// ψ alone of [`TrackModes::contact`] (same arithmetic, so the same
    /// values) at the location `loc` of a patch end (`None`: off the
    /// bridge), where ∂ψ/∂x is not needed.
    fn point_value(
        &self,
        beam: usize,
        loc: Option<Location>,
        [ny, nz, arm]: [f64; 3],
        psi: &mut [f64],
    ) {
        let nm = self.n_modes;
        let psi = &mut psi[..nm];
        psi.fill(0.0);
        let Some(loc) = loc else {
            return;
        };
        let t = &self.beams[beam][loc.span];
        let w = ElementWeights::at(loc.s_m, loc.len_m);
        let stride = NODE_COMPONENTS * nm;
        let a = &t.values[loc.element * stride..(loc.element + 1) * stride];
        let b = &t.values[(loc.element + 1) * stride..(loc.element + 2) * stride];
        let (h, dh, l, dl) = (w.h, w.dh, w.l, w.dl);
        let ca = [ny * h[0], ny * h[1], nz * h[0], -nz * h[1], arm * l[0]];
        let cb = [ny * h[2], ny * h[3], nz * h[2], -nz * h[3], arm * l[1]];
        let da = [ny * dh[0], ny * dh[1], nz * dh[0], -nz * dh[1], arm * dl[0]];
        let db = [ny * dh[2], ny * dh[3], nz * dh[2], -nz * dh[3], arm * dl[1]];
        for comp in 0..NODE_COMPONENTS {
            let (wa, wb) = (ca[comp], cb[comp]);
            // The same components as `contact` skips, so that ψ sums the
            // same terms (down to the sign of a zero).
            if wa == 0.0 && wb == 0.0 && da[comp] == 0.0 && db[comp] == 0.0 {
                continue;
            }
            let va = &a[comp * nm..(comp + 1) * nm];
            let vb = &b[comp * nm..(comp + 1) * nm];
            for ((p, &x), &y) in psi.iter_mut().zip(va).zip(vb) {
                *p += wa * x + wb * y;
            }
        }
    }

    /// ∫ψ dx over one element from the point `from` to the local
    /// coordinate `to_s_m` (same element), per mode, into `out`.
    fn element_integral(
        &self,
        beam: usize,
        from: Location,
        to_s_m: f64,
        [ny, nz, arm]: [f64; 3],
        out: &mut [f64],
    ) {
        let nm = self.n_modes;
        let out = &mut out[..nm];
        out.fill(0.0);
        let t = &self.beams[beam][from.span];
        let (h0, l0) = integrated_weights(from.s_m, from.len_m);
        let (h1, l1) = integrated_weights(to_s_m, from.len_m);
        let h: [f64; 4] = std::array::from_fn(|i| h1[i] - h0[i]);
        let l = [l1[0] - l0[0], l1[1] - l0[1]];
        let stride = NODE_COMPONENTS * nm;
        let a = &t.values[from.element * stride..(from.element + 1) * stride];
        let b = &t.values[(from.element + 1) * stride..(from.element + 2) * stride];
        let ca = [ny * h[0], ny * h[1], nz * h[0], -nz * h[1], arm * l[0]];
        let cb = [ny * h[2], ny * h[3], nz * h[2], -nz * h[3], arm * l[1]];
        for comp in 0..NODE_COMPONENTS {
            let (wa, wb) = (ca[comp], cb[comp]);
            if wa == 0.0 && wb == 0.0 {
                continue;
            }
            let va = &a[comp * nm..(comp + 1) * nm];
            let vb = &b[comp * nm..(comp + 1) * nm];
            for ((o, p), q) in out.iter_mut().zip(va).zip(vb) {
                *o += wa * p + wb * q;
            }
        }
    }

    /// ∫ψ dx from the start of the beam line to `x` (spans before `x`
    /// entirely, the span holding `x` up to it; off the bridge ψ = 0), per
    /// mode, added into `out`.
    fn integral_to(&self, beam: usize, x: f64, w3: [f64; 3], out: &mut [f64]) {
        let nm = self.n_modes;
        let [ny, nz, arm] = w3;
        for (si, t) in self.beams[beam].iter().enumerate() {
            let n = t.x_m.len();
            let (x0, x1) = (t.x_m[0], t.x_m[n - 1]);
            if x <= x0 {
                break;
            }
            let cum = &self.cum[beam][si];
            if x >= x1 {
                for (f, wf) in w3.iter().enumerate() {
                    if *wf == 0.0 {
                        continue;
                    }
                    let c = &cum[((n - 1) * 3 + f) * nm..((n - 1) * 3 + f + 1) * nm];
                    for (o, v) in out.iter_mut().zip(c) {
                        *o += wf * v;
                    }
                }
                continue;
            }
            let k = t
                .x_m
                .partition_point(|&xn| xn <= x)
                .saturating_sub(1)
                .min(n - 2);
            let len = t.x_m[k + 1] - t.x_m[k];
            let (hi, li) = integrated_weights(x - t.x_m[k], len);
            let stride = NODE_COMPONENTS * nm;
            let a = &t.values[k * stride..(k + 1) * stride];
            let b = &t.values[(k + 1) * stride..(k + 2) * stride];
            // Per tabulated component (u_y, θ_z, u_z, θ_y, θ_x): its weight.
            let ca = [ny * hi[0], ny * hi[1], nz * hi[0], -nz * hi[1], arm * li[0]];
            let cb = [ny * hi[2], ny * hi[3], nz * hi[2], -nz * hi[3], arm * li[1]];
            for comp in 0..NODE_COMPONENTS {
                let (wa, wb) = (ca[comp], cb[comp]);
                if wa == 0.0 && wb == 0.0 {
                    continue;
                }
                let va = &a[comp * nm..(comp + 1) * nm];
                let vb = &b[comp * nm..(comp + 1) * nm];
                for ((o, p), q) in out.iter_mut().zip(va).zip(vb) {
                    *o += wa * p + wb * q;
                }
            }
            for (f, wf) in w3.iter().enumerate() {
                if *wf == 0.0 {
                    continue;
                }
                let c = &cum[(k * 3 + f) * nm..(k * 3 + f + 1) * nm];
                for (o, v) in out.iter_mut().zip(c) {
                    *o += wf * v;
                }
            }
            break;
        }
    }

    /// ψ and ∂ψ/∂x of a tyre whose contact patch of length `2 half_m` is
    /// centred at `x`: the patch average ψ̄ = (Ψ(x+h) − Ψ(x−h)) / 2h of the
    /// point values (Ψ the integral along the beam), whose derivative is
    /// exactly (ψ(x+h) − ψ(x−h)) / 2h. Each part of a patch that straddles
    /// a joint is averaged over the span it lies on (Ψ integrates span by
    /// span), and the part beyond a bridge end over the rigid ground (ψ = 0).
    /// Where ψ is continuous (kinks at joints and nodes), ψ̄ has a continuous
    /// slope, so crossing does not jump the contact rate. Where ψ has a step
    /// \[ψ\] (a displaced beam end next to the ground, two elastic bearings
    /// compressed differently), ψ̄ ramps over the patch length and its slope
    /// is \[ψ\]/2h while an edge of the patch is beyond the step: a damped tyre
    /// feels c v \[ψ\]ᵀq / 2h for the time 2h/v the patch takes to cross — the
    /// impulse c \[ψ\]ᵀq of a real step, spread over the patch. `work` needs
    /// 2 n_modes values. Returns whether any part of the patch is on the
    /// bridge.
    #[allow(clippy::too_many_arguments)]
    pub fn contact_patch(
        &self,
        beam: usize,
        x: f64,
        half_m: f64,
        point: &SectionPoint,
        psi: &mut [f64],
        dpsi: &mut [f64],
        work: &mut [f64],
    ) -> bool {
        self.patch_weighted(beam, x, half_m, point.weights(), psi, dpsi, work)
    }

    /// The patch averages of the three section components u_y, u_z, θ_x
    /// at `x` (those with `need`; the others are left as they are): `parts`
    /// holds 6 n_modes values, ψ̄ of the three then their slopes ∂ψ̄/∂x.
    /// A tyre's ψ̄ is n_y ū_y + n_z ū_z + arm θ̄_x (module docs), so tyres
    /// sharing a cross-section (the two sides of an axle) share these.
    /// Returns whether any part of the patch is on the bridge.
    pub fn patch_components(
        &self,
        beam: usize,
        x: f64,
        half_m: f64,
        need: [bool; 3],
        parts: &mut [f64],
        work: &mut [f64],
    ) -> bool {
        let nm = self.n_modes;
        let (vals, slopes) = parts[..6 * nm].split_at_mut(3 * nm);
        // The patch ends are located once for the three components.
        let ends = if half_m > 0.0 {
            let Some(ends) = self.patch_ends(beam, x, half_m) else {
                return false;
            };
            Some(ends)
        } else {
            None
        };
        let mut on = false;
        for (c, &needed) in need.iter().enumerate() {
            if needed {
                let mut w = [0.0; 3];
                w[c] = 1.0;
                let (psi, dpsi) = (
                    &mut vals[c * nm..(c + 1) * nm],
                    &mut slopes[c * nm..(c + 1) * nm],
                );
                on |= match &ends {
                    Some(ends) => self.patch_at(beam, ends, w, psi, dpsi, work),
                    None => self.contact_weighted(beam, x, w, psi, dpsi),
                };
            }
        }
        on
    }

    /// The ends of a patch of half-length `half_m > 0` centred at `x` on
    /// `beam`, located; `None` for a beam that does not exist.
    fn patch_ends(&self, beam: usize, x: f64, half_m: f64) -> Option<PatchEnds> {
        let spans = self.beams.get(beam)?;
        let (lo, hi) = (x - half_m, x + half_m);
        let on = spans
            .iter()
            .any(|t| lo < t.x_m[t.x_m.len() - 1] && hi > t.x_m[0]);
        Some(PatchEnds {
            lo,
            hi,
            inv: 1.0 / (2.0 * half_m),
            on,
            at_lo: if on { self.locate(beam, lo) } else { None },
            at_hi: if on { self.locate(beam, hi) } else { None },
        })
    }

    /// [`TrackModes::contact_patch`] for ψ = w₀ u_y + w₁ u_z + w₂ θ_x.
    #[allow(clippy::too_many_arguments)]
    fn patch_weighted(
        &self,
        beam: usize,
        x: f64,
        half_m: f64,
        point: [f64; 3],
        psi: &mut [f64],
        dpsi: &mut [f64],
        work: &mut [f64],
    ) -> bool {
        if half_m <= 0.0 {
            return self.contact_weighted(beam, x, point, psi, dpsi);
        }
        match self.patch_ends(beam, x, half_m) {
            Some(ends) => self.patch_at(beam, &ends, point, psi, dpsi, work),
            None => false,
        }
    }

    /// The patch average ψ̄ and its slope ([`TrackModes::contact_patch`])
    /// for ψ = w₀ u_y + w₁ u_z + w₂ θ_x over the located patch `ends`.
    fn patch_at(
        &self,
        beam: usize,
        ends: &PatchEnds,
        point: [f64; 3],
        psi: &mut [f64],
        dpsi: &mut [f64],
        work: &mut [f64],
    ) -> bool {
        let nm = self.n_modes;
        let psi = &mut psi[..nm];
        let dpsi = &mut dpsi[..nm];
        if !ends.on {
            psi.fill(0.0);
            dpsi.fill(0.0);
            return false;
        }
        let inv = ends.inv;
        let wa = &mut work[..nm];
        match (ends.at_lo, ends.at_hi) {
            (Some(a), Some(b)) if a.span == b.span && a.element == b.element => {
                // The whole patch on one element: Ψ(hi) − Ψ(lo) is the
                // integral over the element alone (the integrals up to the
                // element's start cancel), one pass over its end values.
                self.element_integral(beam, a, b.s_m, point, psi);
                for p in psi.iter_mut() {
                    *p *= inv;
                }
            }
            _ => {
                // ψ̄ from the integrals at both ends.
                psi.fill(0.0);
                self.integral_to(beam, ends.hi, point, psi);
                wa.fill(0.0);
                self.integral_to(beam, ends.lo, point, wa);
                for (p, a) in psi.iter_mut().zip(wa.iter()) {
                    *p = (*p - a) * inv;
                }
            }
        }
        // ∂ψ̄/∂x from the point values at both ends.
        self.point_value(beam, ends.at_hi, point, dpsi);
        self.point_value(beam, ends.at_lo, point, wa);
        for (d, a) in dpsi.iter_mut().zip(wa.iter()) {
            *d = (*d - a) * inv;
        }
        true
    }

    /// All interpolated fields of every mode at `x` on `beam` (for
    /// observation points); `None` off the bridge.
    pub fn fields(&self, beam: usize, x: f64) -> Option<Vec<PointFields>> {
        let loc = self.locate(beam, x)?;
        self.fields_at(beam, loc)
    }

    /// Like [`TrackModes::fields`] but inside a given span, so that a point
    /// at a span's end reads that span (not the next one starting there);
    /// `x` is clamped to the span.
    pub fn fields_in_span(&self, beam: usize, span: usize, x: f64) -> Option<Vec<PointFields>> {
        let t = self.beams.get(beam)?.get(span)?;
        let n = t.x_m.len();
        let x = x.clamp(t.x_m[0], t.x_m[n - 1]);
        let k = t
            .x_m
            .partition_point(|&xn| xn <= x)
            .saturating_sub(1)
            .min(n - 2);
        let loc = Location {
            span,
            element: k,
            s_m: x - t.x_m[k],
            len_m: t.x_m[k + 1] - t.x_m[k],
        };
        self.fields_at(beam, loc)
    }

    fn fields_at(&self, beam: usize, loc: Location) -> Option<Vec<PointFields>> {
        let t = &self.beams[beam][loc.span];
        let w = ElementWeights::at(loc.s_m, loc.len_m);
        let nm = self.n_modes;
        let mut out = vec![PointFields::default(); nm];
        let stride = NODE_COMPONENTS * nm;
        let va = |c: usize, m: usize| t.values[loc.element * stride + c * nm + m];
        let vb = |c: usize, m: usize| t.values[(loc.element + 1) * stride + c * nm + m];
        for (m, f) in out.iter_mut().enumerate() {
            f.uy = w.h[0] * va(0, m) + w.h[1] * va(1, m) + w.h[2] * vb(0, m) + w.h[3] * vb(1, m);
            f.rz =
                w.dh[0] * va(0, m) + w.dh[1] * va(1, m) + w.dh[2] * vb(0, m) + w.dh[3] * vb(1, m);
            f.uz = w.h[0] * va(2, m) - w.h[1] * va(3, m) + w.h[2] * vb(2, m) - w.h[3] * vb(3, m);
            f.ry = -(w.dh[0] * va(2, m) - w.dh[1] * va(3, m) + w.dh[2] * vb(2, m)
                - w.dh[3] * vb(3, m));
            f.rx = w.l[0] * va(4, m) + w.l[1] * vb(4, m);
        }
        Some(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One span of length `l` with `ne` elements and one mode given by
    /// closed-form fields.
    fn table(l: f64, ne: usize, f: impl Fn(f64) -> [f64; 5]) -> SpanTable {
        let x_m: Vec<f64> = (0..=ne).map(|i| l * i as f64 / ne as f64).collect();
        let values = x_m.iter().flat_map(|&x| f(x)).collect();
        SpanTable {
            x_m,
            values,
            nodes: vec![],
        }
    }

    #[test]
    fn interpolates_bending_and_torsion_with_lever_arms() {
        let l = 20.0;
        let k = std::f64::consts::PI / l;
        // u_z = sin(kx) (θ_y = −k cos), u_y = 0.5 sin, θ_x = 0.01 sin.
        let f = |x: f64| {
            let (s, c) = (k * x).sin_cos();
            [0.5 * s, 0.5 * k * c, s, -k * c, 0.01 * s]
        };
        let tm = TrackModes::new(1, vec![vec![table(l, 40, f)]]).unwrap();
        let p = SectionPoint {
            lever_y_m: 0.2,
            lever_z_m: 0.75,
            normal_y: 0.0,
            normal_z: 1.0,
        };
        let (mut psi, mut dpsi) = ([0.0], [0.0]);
        for &x in &[0.0, 3.3, 10.0, 17.1, 20.0] {
            assert!(tm.contact(0, x, &p, &mut psi, &mut dpsi));
            let (s, c) = (k * x).sin_cos();
            // ψ = u_z + l_y θ_x for an upward normal.
            assert!((psi[0] - (s + 0.2 * 0.01 * s)).abs() < 2e-6, "{x}");
            assert!((dpsi[0] - k * c * (1.0 + 0.002)).abs() < 2e-3 * k, "{x}");
        }
        // A guide tyre on the left face (normal +y), 0.5 m above the shear
        // centre, reads u_y − l_z θ_x.
        let g = SectionPoint {
            lever_y_m: 0.425,
            lever_z_m: 0.5,
            normal_y: 1.0,
            normal_z: 0.0,
        };
        tm.contact(0, 7.0, &g, &mut psi, &mut dpsi);
        let s = (k * 7.0).sin();
        assert!((psi[0] - (0.5 * s - 0.5 * 0.01 * s)).abs() < 2e-6);
        assert!(!tm.contact(0, -0.1, &p, &mut psi, &mut dpsi));
        assert!(!tm.contact(0, 20.1, &p, &mut psi, &mut dpsi));
        assert_eq!(psi[0], 0.0);
    }

    #[test]
    fn joints_belong_to_the_following_span() {
        let f = |_x: f64| [0.0; 5];
        let tm = TrackModes::new(
            1,
            vec![vec![table(10.0, 4, f), {
                let mut t = table(10.0, 4, f);
                t.x_m.iter_mut().for_each(|x| *x += 10.0);
                t
            }]],
        )
        .unwrap();
        assert_eq!(tm.locate(0, 10.0).unwrap().span, 1);
        assert_eq!(tm.locate(0, 20.0).unwrap().span, 1);
        assert_eq!(tm.locate(0, 9.999).unwrap().span, 0);
        assert!(tm.locate(0, 20.001).is_none());
        assert!(TrackModes::new(1, vec![vec![table(10.0, 4, f), table(10.0, 4, f)]]).is_err());
    }

    #[test]
    fn load_weights_are_the_transpose_of_the_interpolation() {
        // Virtual work: Σ w·u over the nodal DOFs equals the interpolated
        // displacement of the point along its normal, for any field u.
        let nodes = vec![3, 7, 8, 12];
        let x_m = vec![0.0, 1.5, 4.0, 6.0];
        let u: Vec<f64> = (0..6 * 13)
            .map(|i| ((i * 37 % 11) as f64 - 5.0) * 1e-3)
            .collect();
        let tm = TrackModes::from_full_vectors(
            &[vec![SpanNodes {
                nodes: nodes.clone(),
                x_m: x_m.clone(),
                frames: Vec::new(),
            }]],
            1,
            |_| &u,
        )
        .unwrap();
        let p = SectionPoint {
            lever_y_m: -0.425,
            lever_z_m: 0.3,
            normal_y: -1.0,
            normal_z: 0.0,
        };
        for &x in &[0.0, 0.7, 2.2, 5.9] {
            let (mut psi, mut dpsi) = ([0.0], [0.0]);
            tm.contact(0, x, &p, &mut psi, &mut dpsi);
            let w = tm.load_weights(0, x, &p).unwrap();
            let work: f64 = w.iter().map(|&(d, wv)| wv * u[d]).sum();
            assert!((work - psi[0]).abs() < 1e-15, "{x}: {work} vs {}", psi[0]);
        }
        assert!(tm.load_weights(0, 6.1, &p).is_none());
        // Curved, canted beam: node frames rotated about z by a heading and
        // about the tangent by a cant; the same identity through the
        // rotated tables.
        let frames: Vec<[[f64; 3]; 3]> = (0..4)
            .map(|k| {
                let (h, c) = (0.1 * k as f64, 0.05 + 0.02 * k as f64);
                let (t, n) = ([h.cos(), h.sin(), 0.0], [-h.sin(), h.cos(), 0.0]);
                let lat = [c.cos() * n[0], c.cos() * n[1], -c.sin()];
                let up = [c.sin() * n[0], c.sin() * n[1], c.cos()];
                [t, lat, up]
            })
            .collect();
        let curved =
            TrackModes::from_full_vectors(&[vec![SpanNodes { nodes, x_m, frames }]], 1, |_| &u)
                .unwrap();
        for &x in &[0.0, 0.7, 2.2, 5.9] {
            let (mut psi, mut dpsi) = ([0.0], [0.0]);
            curved.contact(0, x, &p, &mut psi, &mut dpsi);
            let w = curved.load_weights(0, x, &p).unwrap();
            assert_eq!(w.iter().count(), 30);
            let work: f64 = w.iter().map(|&(d, wv)| wv * u[d]).sum();
            assert!((work - psi[0]).abs() < 1e-15, "{x}: {work} vs {}", psi[0]);
        }
    }

    /// Two spans meeting at x = 10 with linear vertical fields that differ
    /// at the joint: u_z = 1 + 0.1 x on [0, 10], u_z = 3 − 0.2 (x − 10) on
    /// [10, 20] (a step of 1 and a kink at the joint, a step of 1 at x = 20
    /// and of 1 at x = 0 to the ground). Hermite interpolation is exact for
    /// linear fields, so every value below is a hand calculation.
    fn stepped_spans() -> TrackModes {
        let span = |x0: f64, f: &dyn Fn(f64) -> (f64, f64)| {
            let x_m: Vec<f64> = (0..=4).map(|i| x0 + 2.5 * i as f64).collect();
            let values = x_m
                .iter()
                .flat_map(|&x| {
                    let (w, dw) = f(x);
                    // (u_y, θ_z, u_z, θ_y = −∂u_z/∂x, θ_x)
                    [0.0, 0.0, w, -dw, 0.0]
                })
                .collect();
            SpanTable {
                x_m,
                values,
                nodes: vec![],
            }
        };
        TrackModes::new(
            1,
            vec![vec![
                span(0.0, &|x| (1.0 + 0.1 * x, 0.1)),
                span(10.0, &|x| (3.0 - 0.2 * (x - 10.0), -0.2)),
            ]],
        )
        .unwrap()
    }

    fn patch(tm: &TrackModes, x: f64, h: f64) -> (f64, f64) {
        let (mut psi, mut dpsi, mut work) = ([0.0], [0.0], [0.0; 2]);
        tm.contact_patch(
            0,
            x,
            h,
            &SectionPoint::VERTICAL,
            &mut psi,
            &mut dpsi,
            &mut work,
        );
        (psi[0], dpsi[0])
    }

    #[test]
    fn a_patch_straddling_a_joint_averages_each_part_over_its_own_span() {
        // Hand calculation, h = 0.1 m (0.2 m patch): ∫(1 + 0.1x) dx over
        // [a, b] = (b − a) + 0.05(b² − a²); ∫(3 − 0.2(x − 10)) dx =
        // 3(b − a) − 0.1((b − 10)² − (a − 10)²).
        let tm = stepped_spans();
        let h = 0.1;
        let ia = |a: f64, b: f64| (b - a) + 0.05 * (b * b - a * a);
        let ib =
            |a: f64, b: f64| 3.0 * (b - a) - 0.1 * ((b - 10.0f64).powi(2) - (a - 10.0f64).powi(2));
        for &c in &[9.93, 9.97, 10.0, 10.04, 10.09] {
            let want = (ia(c - h, 10.0) + ib(10.0, c + h)) / (2.0 * h);
            let (psi, dpsi) = patch(&tm, c, h);
            assert!((psi - want).abs() < 1e-13, "{c}: {psi} vs {want}");
            // Slope: (ψ(c + h) − ψ(c − h)) / 2h, each end on its own span.
            let want_d = ((3.0 - 0.2 * (c + h - 10.0)) - (1.0 + 0.1 * (c - h))) / (2.0 * h);
            assert!((dpsi - want_d).abs() < 1e-12, "{c}: {dpsi} vs {want_d}");
        }
        // Half on each span: the mean of the two half-patch means,
        // (1.995 + 2.99) / 2.
        assert!((patch(&tm, 10.0, h).0 - 2.4925).abs() < 1e-13);
        // Half on the last span, half on the ground: half the mean over
        // [19.9, 20] of 1.01, i.e. 0.505; the slope is (0 − 1.02)/0.2.
        let (psi, dpsi) = patch(&tm, 20.0, h);
        assert!((psi - 0.505).abs() < 1e-13, "{psi}");
        assert!((dpsi + 5.1).abs() < 1e-12, "{dpsi}");
        // Entering from the ground at x = 0: a quarter on the beam.
        let (psi, _) = patch(&tm, -0.05, h);
        assert!((psi - ia(0.0, 0.05) / (2.0 * h)).abs() < 1e-13, "{psi}");
    }

    /// The force of a tyre (preload P, stiffness k, damping c) on a body
    /// held still, riding at speed v over a frozen bridge state q = 1: the
    /// coupled stepper's F = P + k ψ̄ᵀq + c v ψ̄′ᵀq.
    fn frozen_force(tm: &TrackModes, x: f64, h: f64) -> f64 {
        let (p, k, c, v) = (5000.0, 1.0e6, 2.0e4, 16.0);
        let (psi, dpsi) = if h > 0.0 {
            patch(tm, x, h)
        } else {
            let (mut a, mut b) = ([0.0], [0.0]);
            tm.contact(0, x, &SectionPoint::VERTICAL, &mut a, &mut b);
            (a[0], b[0])
        };
        p + k * psi * 1e-3 + c * v * dpsi * 1e-3
    }

    #[test]
    fn patch_force_is_continuous_where_the_surface_is_and_steps_only_at_a_step() {
        // A continuous surface with kinks (0 → 0.1 at x = 0, 0.1 → −0.1 at
        // the joint, −0.1 → 0 at x = 20): the patch force is continuous,
        // with |dF/dx| ≤ k max|ψ′| + c v max|ψ′(x+h) − ψ′(x−h)|/2h =
        // (k·0.1 + c v·0.2/2h) q, while a point contact's force steps by
        // c v [∂ψ/∂x] q at every kink, with no impulse.
        let tm = {
            let span = |x0: f64, f: &dyn Fn(f64) -> (f64, f64)| {
                let x_m: Vec<f64> = (0..=4).map(|i| x0 + 2.5 * i as f64).collect();
                let values = x_m
                    .iter()
                    .flat_map(|&x| {
                        let (w, dw) = f(x);
                        [0.0, 0.0, w, -dw, 0.0]
                    })
                    .collect();
                SpanTable {
                    x_m,
                    values,
                    nodes: vec![],
                }
            };
            TrackModes::new(
                1,
                vec![vec![
                    span(0.0, &|x| (0.1 * x, 0.1)),
                    span(10.0, &|x| (1.0 - 0.1 * (x - 10.0), -0.1)),
                ]],
            )
            .unwrap()
        };
        let h = 0.1;
        let (k, c, v) = (1.0e6, 2.0e4, 16.0);
        let lipschitz = (k * 0.1 + c * v * 0.2 / (2.0 * h)) * 1e-3;
        let e = 1e-4;
        let mut x = -0.5;
        while x < 20.5 {
            let jump = (frozen_force(&tm, x + e, h) - frozen_force(&tm, x, h)).abs();
            assert!(
                jump <= lipschitz * e * (1.0 + 1e-9),
                "patch force jumps {jump} N at {x}"
            );
            x += 0.0137;
        }
        // Point contact: a step of c v [∂ψ/∂x] q at each kink (q = 1 mm).
        for (xk, dslope) in [(0.0, 0.1), (10.0, -0.2), (20.0, 0.1)] {
            let step = frozen_force(&tm, xk + 1e-9, 0.0) - frozen_force(&tm, xk - 1e-9, 0.0);
            let want = c * v * dslope * 1e-3;
            assert!((step - want).abs() < 1e-3, "kink at {xk}: {step} vs {want}");
        }
        // A step of the surface (the stepped spans: [ψ] = +1 at x = 0, +1 at
        // the joint, −1 at x = 20): a patch's stiffness part stays
        // continuous and its damping part steps by +c v [ψ] q / 2h when the
        // leading edge passes the step and back by as much when the
        // trailing edge does; a point contact's force steps by k [ψ] q.
        let tm = stepped_spans();
        for (xs, dpsi) in [(0.0, 1.0), (10.0, 1.0), (20.0, -1.0)] {
            for (xe, sign) in [(xs - h, 1.0), (xs + h, -1.0)] {
                let step = frozen_force(&tm, xe + 1e-9, h) - frozen_force(&tm, xe - 1e-9, h);
                let want = sign * c * v * dpsi / (2.0 * h) * 1e-3;
                assert!(
                    (step - want).abs() < 1e-2,
                    "step at {xs}, edge at {xe}: {step} vs {want}"
                );
            }
            let step = frozen_force(&tm, xs + 1e-9, 0.0) - frozen_force(&tm, xs - 1e-9, 0.0);
            // The kink at the step adds c v [∂ψ/∂x] q.
            let kink = match xs {
                0.0 => 0.1,
                10.0 => -0.3,
                _ => 0.2,
            };
            let want = (k * dpsi + c * v * kink) * 1e-3;
            assert!(
                (step - want).abs() < 1e-2,
                "point contact at {xs}: {step} vs {want}"
            );
        }
    }

    #[test]
    fn a_point_at_a_joint_takes_the_slope_of_the_span_it_enters() {
        let tm = stepped_spans();
        let (mut psi, mut dpsi) = ([0.0], [0.0]);
        let p = SectionPoint::VERTICAL;
        assert!(tm.contact(0, 10.0, &p, &mut psi, &mut dpsi));
        assert!((psi[0] - 3.0).abs() < 1e-14 && (dpsi[0] + 0.2).abs() < 1e-14);
        tm.contact(0, 10.0 - 1e-12, &p, &mut psi, &mut dpsi);
        assert!((psi[0] - 2.0).abs() < 1e-10 && (dpsi[0] - 0.1).abs() < 1e-12);
        // On the ground beyond the end: zero value and slope.
        assert!(!tm.contact(0, 20.0 + 1e-12, &p, &mut psi, &mut dpsi));
        assert_eq!((psi[0], dpsi[0]), (0.0, 0.0));
    }

    #[test]
    fn patch_average_is_the_integral_mean_and_its_slope_is_consistent() {
        // Two spans meeting at x = 10 with different end slopes (a kink):
        // ψ̄ must equal the numerical mean of the point values over the
        // patch, and ∂ψ̄/∂x the derivative of ψ̄, also across the joint.
        let mk = |x0: f64, amp: f64| {
            let x_m: Vec<f64> = (0..=8).map(|i| x0 + 10.0 * i as f64 / 8.0).collect();
            let k = std::f64::consts::PI / 10.0;
            let mut values = Vec::new();
            for &x in &x_m {
                let (sn, c) = (k * (x - x0)).sin_cos();
                values.extend_from_slice(&[
                    0.3 * amp * sn,
                    0.3 * amp * k * c,
                    amp * sn,
                    -amp * k * c,
                    0.01 * sn,
                ]);
            }
            SpanTable {
                x_m,
                values,
                nodes: vec![],
            }
        };
        let tm = TrackModes::new(1, vec![vec![mk(0.0, 1.0), mk(10.0, 0.5)]]).unwrap();
        let p = SectionPoint {
            lever_y_m: 0.2,
            lever_z_m: 0.75,
            normal_y: 0.0,
            normal_z: 1.0,
        };
        let h = 0.15;
        let mut work = [0.0; 2];
        let point = |x: f64| {
            let (mut a, mut b) = ([0.0], [0.0]);
            tm.contact(0, x, &p, &mut a, &mut b);
            a[0]
        };
        for &x in &[-0.1, 0.05, 3.3, 9.95, 10.0, 10.1, 19.9] {
            let (mut psi, mut dpsi) = ([0.0], [0.0]);
            assert!(tm.contact_patch(0, x, h, &p, &mut psi, &mut dpsi, &mut work));
            let n = 20_000;
            let mean: f64 = (0..n)
                .map(|i| point(x - h + 2.0 * h * (i as f64 + 0.5) / n as f64))
                .sum::<f64>()
                / n as f64;
            assert!((psi[0] - mean).abs() < 1e-7, "{x}: {} vs {mean}", psi[0]);
            let e = 1e-5;
            let (mut p1, mut p2, mut d) = ([0.0], [0.0], [0.0]);
            tm.contact_patch(0, x + e, h, &p, &mut p1, &mut d, &mut work);
            tm.contact_patch(0, x - e, h, &p, &mut p2, &mut d, &mut work);
            assert!(
                ((p1[0] - p2[0]) / (2.0 * e) - dpsi[0]).abs() < 1e-6,
                "{x}: slope"
            );
        }
        let (mut psi, mut dpsi) = ([1.0], [1.0]);
        assert!(!tm.contact_patch(0, 20.2, h, &p, &mut psi, &mut dpsi, &mut work));
        assert_eq!(psi[0], 0.0);
    }
}
