//! Contact kinematics of the tyres: each tyre's constant coefficients, its
//! modal participation ψ and ψ′ under the moving contact point, the surface
//! r and ṙ it sees along its normal, the compression Δ, Δ̇ of the module
//! docs, and the active set of unilateral tyres.

use super::super::scheme::NewmarkCoefficients;
use super::linear::dot;
use super::system::CoupledSystem;
use crate::coupling::{SectionPoint, Surface};
use crate::irregularity::TrackPath;
use faer::Mat;

/// One tyre contact, with its constant coefficients.
pub(super) struct Tyre {
    pub(super) car: usize,
    /// Range into the flattened g arrays.
    pub(super) g: std::ops::Range<usize>,
    pub(super) k: f64,
    pub(super) c: f64,
    pub(super) preload: f64,
    /// w_c = (1+α)(k + c₁c).
    pub(super) w: f64,
    beam: usize,
    offset_m: f64,
    point: SectionPoint,
    path: TrackPath,
    /// Index in the caller's contact list.
    pub(super) user: usize,
}

/// Every tyre contact (grouped by car) and its geometry at the current step.
pub(super) struct Contacts {
    nm: usize,
    pub(super) tyres: Vec<Tyre>,
    g_dof: Vec<usize>,
    g_val: Vec<f64>,
    // Per-contact geometry (columns = internal contacts).
    pub(super) psi: Mat<f64>,
    pub(super) dpsi: Mat<f64>,
    pub(super) r: Vec<f64>,
    pub(super) rdot: Vec<f64>,
    /// On-bridge flags in the internal and in the caller's order.
    pub(super) on: Vec<bool>,
    pub(super) on_user: Vec<bool>,
    /// ψ and ψ′ of the moving forces.
    pub(super) fpsi: Mat<f64>,
    fdpsi: Mat<f64>,
    patch_work: Vec<f64>,
    /// Tyres sharing a beam cross-section (same beam and offset, e.g. the
    /// two sides of an axle): they share the section components of ψ.
    sections: Vec<SharedSection>,
    /// Whether each tyre belongs to one of `sections`.
    in_section: Vec<bool>,
    /// ū_y, ū_z, θ̄_x and their slopes of one shared section (6 n_modes).
    parts: Vec<f64>,
    /// Unilateral tyres: which are in contact (internal order).
    pub(super) active: Vec<bool>,
}

/// Two or more tyres at one beam cross-section.
struct SharedSection {
    beam: usize,
    offset_m: f64,
    /// Which of u_y, u_z, θ_x any of them reads.
    need: [bool; 3],
    tyres: Vec<usize>,
}

/// Most active-set passes in one step; a contact still switching after
/// them keeps the last pass's state (a tyre chattering at the instant of
/// touch-down within one step).
pub(super) const MAX_ACTIVE_SET_PASSES: usize = 8;

impl Contacts {
    /// The contacts of `sys` in the internal order (grouped by car, stable)
    /// with w_c from the scheme's coefficients; geometry zero, all active.
    pub(super) fn new(sys: &CoupledSystem<'_>, coef: &NewmarkCoefficients) -> Self {
        let nm = sys.modal.omega.len();
        let fa = 1.0 + coef.alpha;

        // Internal order: contacts grouped by car (stable).
        let mut order: Vec<usize> = (0..sys.contacts.len()).collect();
        order.sort_by_key(|&i| sys.contacts[i].car);
        let (mut g_dof, mut g_val, mut tyres) = (Vec::new(), Vec::new(), Vec::new());
        for &u in &order {
            let c = &sys.contacts[u];
            let start = g_dof.len();
            for &(d, w) in &c.g {
                g_dof.push(d);
                g_val.push(w);
            }
            tyres.push(Tyre {
                car: c.car,
                g: start..g_dof.len(),
                k: c.stiffness_n_per_m,
                c: c.damping_n_s_per_m,
                preload: c.preload_n,
                w: fa * (c.stiffness_n_per_m + coef.c1 * c.damping_n_s_per_m),
                beam: c.beam,
                offset_m: c.offset_m,
                point: c.point,
                path: c.path,
                user: u,
            });
        }
        let nc = tyres.len();
        let nf = sys.forces.len();
        let mut sections: Vec<SharedSection> = Vec::new();
        for (i, t) in tyres.iter().enumerate() {
            let w = t.point.weights();
            let need = w.map(|v| v != 0.0);
            match sections
                .iter_mut()
                .find(|g| g.beam == t.beam && g.offset_m == t.offset_m)
            {
                Some(g) => {
                    g.tyres.push(i);
                    for (n, m) in g.need.iter_mut().zip(need) {
                        *n |= m;
                    }
                }
                None => sections.push(SharedSection {
                    beam: t.beam,
                    offset_m: t.offset_m,
                    need,
                    tyres: vec![i],
                }),
            }
        }
        sections.retain(|g| g.tyres.len() > 1);
        let mut in_section = vec![false; nc];
        for g in &sections {
            for &i in &g.tyres {
                in_section[i] = true;
            }
        }
        Contacts {
            nm,
            tyres,
            g_dof,
            g_val,
            psi: Mat::zeros(nm, nc),
            dpsi: Mat::zeros(nm, nc),
            r: vec![0.0; nc],
            rdot: vec![0.0; nc],
            on: vec![false; nc],
            on_user: vec![false; nc],
            fpsi: Mat::zeros(nm, nf),
            fdpsi: Mat::zeros(nm, nf),
            patch_work: vec![0.0; 2 * nm],
            parts: if sections.is_empty() {
                Vec::new()
            } else {
                vec![0.0; 6 * nm]
            },
            sections,
            in_section,
            active: vec![true; nc],
        }
    }

    /// The generalized direction g_c of a tyre: (DOF indices, weights).
    #[inline]
    pub(super) fn g(&self, t: &Tyre) -> (&[usize], &[f64]) {
        (&self.g_dof[t.g.clone()], &self.g_val[t.g.clone()])
    }

    /// The flattened g arrays (DOF indices, weights) that [`Tyre::g`]
    /// ranges index.
    pub(super) fn g_arrays(&self) -> (&[usize], &[f64]) {
        (&self.g_dof, &self.g_val)
    }

    /// Contact geometry at step n: ψ, ψ′, r, ṙ and on-bridge flags of the
    /// tyres, ψ of the moving forces.
    pub(super) fn update(&mut self, sys: &CoupledSystem<'_>, n: usize) {
        let nm = self.nm;
        let s = sys.position_m[n];
        let v = sys.speed_mps[n];
        // Tyres at a shared section: ψ = n_y ū_y + n_z ū_z + arm θ̄_x from
        // the section's components, evaluated once.
        for g in &self.sections {
            let on = nm > 0
                && sys.shapes.patch_components(
                    g.beam,
                    s + g.offset_m,
                    sys.patch_half_m,
                    g.need,
                    &mut self.parts,
                    &mut self.patch_work,
                );
            for &i in &g.tyres {
                self.on[i] = on;
                let w = self.tyres[i].point.weights();
                for (col, base) in [
                    (self.psi.col_as_slice_mut(i), 0),
                    (self.dpsi.col_as_slice_mut(i), 3),
                ] {
                    col.fill(0.0);
                    if !on {
                        continue;
                    }
                    for (c, &wc) in w.iter().enumerate() {
                        if wc != 0.0 {
                            let part = &self.parts[(base + c) * nm..(base + c + 1) * nm];
                            for (p, &u) in col.iter_mut().zip(part) {
                                *p += wc * u;
                            }
                        }
                    }
                }
            }
        }
        for (i, t) in self.tyres.iter().enumerate() {
            let xc = s + t.offset_m;
            let on = if self.in_section[i] {
                self.on[i]
            } else {
                nm > 0
                    && sys.shapes.contact_patch(
                        t.beam,
                        xc,
                        sys.patch_half_m,
                        &t.point,
                        self.psi.col_as_slice_mut(i),
                        self.dpsi.col_as_slice_mut(i),
                        &mut self.patch_work,
                    )
            };
            self.on[i] = on;
            self.on_user[t.user] = on;
            if !sys.convective {
                self.dpsi.col_as_slice_mut(i).fill(0.0);
            }
            let (mut r, mut dr) = patch_surface(sys.surface, t.path, xc, sys.patch_half_m);
            let (taper, dtaper) = fade(xc, sys.fade_in_start_m, sys.fade_in_m);
            dr = dr * taper + r * dtaper;
            r *= taper;
            // The surface value is in global +y/+z; the tyre sees its
            // component along its normal.
            let proj = if t.path.is_vertical() {
                t.point.normal_z
            } else {
                t.point.normal_y
            };
            self.r[i] = r * proj;
            self.rdot[i] = v * dr * proj;
            if on && let Some(h) = &sys.prescribed_bridge {
                // The beam motion under the tyre becomes part of the surface.
                let (q, qd) = (&h.q[n * nm..(n + 1) * nm], &h.qd[n * nm..(n + 1) * nm]);
                let psi = self.psi.col_as_slice(i);
                let dpsi = self.dpsi.col_as_slice(i);
                self.r[i] += dot(psi, q);
                self.rdot[i] += dot(psi, qd) + v * dot(dpsi, q);
                self.on[i] = false;
                self.on_user[t.user] = false;
            }
        }
        if nm > 0 {
            for (i, f) in sys.forces.iter().enumerate() {
                let psi = self.fpsi.col_as_slice_mut(i);
                let dpsi = self.fdpsi.col_as_slice_mut(i);
                sys.shapes.contact_patch(
                    f.beam,
                    s + f.offset_m,
                    sys.patch_half_m,
                    &f.point,
                    psi,
                    dpsi,
                    &mut self.patch_work,
                );
            }
        }
    }

    /// Compression Δ_c = d0 + ψ_cᵀq − g_cᵀx and its rate
    /// Δ̇_c = dd0 + ψ_cᵀq̇ + v ψ_c′ᵀq − g_cᵀẋ of contact `i` (the ψ terms
    /// only on the bridge); `o` is the first DOF of its car, and (d0, dd0)
    /// are (r_c, ṙ_c) for the full compression or zero for its part linear
    /// in the state.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn compression(
        &self,
        i: usize,
        o: usize,
        (d0, dd0): (f64, f64),
        q: &[f64],
        qd: &[f64],
        x: &[f64],
        xd: &[f64],
        v: f64,
    ) -> (f64, f64) {
        let (gd, gv) = self.g(&self.tyres[i]);
        let mut d = d0;
        let mut dd = dd0;
        for (&j, &w) in gd.iter().zip(gv) {
            d -= w * x[o + j];
            dd -= w * xd[o + j];
        }
        if self.on[i] {
            let psi = self.psi.col_as_slice(i);
            let dpsi = self.dpsi.col_as_slice(i);
            d += dot(psi, q);
            dd += dot(psi, qd) + v * dot(dpsi, q);
        }
        (d, dd)
    }

    /// One active-set pass of unilateral tyres: a tyre is in contact when
    /// its force (computed as if it were, in the caller's order) is
    /// compressive. Marks the cars whose set changed in `car_dirty`;
    /// returns whether any changed.
    pub(super) fn update_active_set(&mut self, force_user: &[f64], car_dirty: &mut [bool]) -> bool {
        let mut changed = false;
        for (i, t) in self.tyres.iter().enumerate() {
            let touching = force_user[t.user] > 0.0;
            if touching != self.active[i] {
                changed = true;
                self.active[i] = touching;
                car_dirty[t.car] = true;
            }
        }
        changed
    }

    /// Zeroes the force of every tyre off the surface.
    pub(super) fn release_inactive(&self, force_user: &mut [f64]) {
        for (i, t) in self.tyres.iter().enumerate() {
            if !self.active[i] {
                force_user[t.user] = 0.0;
            }
        }
    }
}

/// The surface under a contact patch of half-length `h`: the patch mean
/// of r (3-point Gauss–Legendre; the profiles are smooth on the patch
/// scale) and the exact slope of that mean, (r(x+h) − r(x−h)) / 2h.
fn patch_surface(surface: &dyn Surface, path: TrackPath, x: f64, h: f64) -> (f64, f64) {
    if h <= 0.0 {
        return surface.value_slope(path, x);
    }
    let g = h * (0.6f64).sqrt();
    let r = (5.0 * surface.value_slope(path, x - g).0
        + 8.0 * surface.value_slope(path, x).0
        + 5.0 * surface.value_slope(path, x + g).0)
        / 18.0;
    let dr = (surface.value_slope(path, x + h).0 - surface.value_slope(path, x - h).0) / (2.0 * h);
    (r, dr)
}

/// Half-cosine taper from 0 at `start` to 1 at `start + len` and its
/// x-derivative.
fn fade(x: f64, start: f64, len: f64) -> (f64, f64) {
    if len <= 0.0 || x >= start + len {
        (1.0, 0.0)
    } else if x <= start {
        (0.0, 0.0)
    } else {
        let u = (x - start) / len;
        let pi = std::f64::consts::PI;
        (0.5 - 0.5 * (pi * u).cos(), 0.5 * pi / len * (pi * u).sin())
    }
}

#[cfg(test)]
mod tests {
    use super::super::fixtures::assert_close;
    use super::super::stepper::CoupledStepper;
    use super::super::system::{CarBlock, ContactSpec, ModalBlock};
    use super::*;
    use crate::coupling::{FnSurface, Smooth, TrackModes};
    use nalgebra::{DMatrix, DVector};

    #[test]
    fn a_unilateral_tyre_releases_a_bouncing_mass_as_the_hand_calculation() {
        // Reference: hand calculation. A mass m on a tyre k (rigid track,
        // 1 DOF, g = 1) released from rest at 3× its static compression
        // oscillates about x_s = −mg/k with amplitude A = 2mg/k until the
        // tyre force −k x vanishes at x = 0, i.e. cos ωt = −½:
        // t_off = 2π/(3ω), upward speed v_off = Aω sin(2π/3). It then flies
        // ballistically (tyre force 0, ẍ = −g) to the apex v_off²/2g and
        // lands at t_off + 2 v_off/g. Newmark with Δt = T/4000 (period
        // error ~(ωΔt)²/12 = 2e-7) must give: the instants within 2 Δt (the
        // active set switches at step boundaries; measured 0.7 and 0.4 Δt),
        // the apex within 1e-5 relative (measured 5e-7), ẍ = −g to 1e-12
        // relative in flight, force 0 off the surface and never tensile.
        let (m, k, g) = (1000.0f64, 1e6, 9.81);
        let om = (k / m).sqrt();
        let dt = 2.0 * std::f64::consts::PI / om / 4000.0;
        let amp = 2.0 * m * g / k;
        let t_off = 2.0 * std::f64::consts::PI / (3.0 * om);
        let v_off = amp * om * (2.0 * std::f64::consts::PI / 3.0).sin();
        let t_land = t_off + 2.0 * v_off / g;
        let apex = v_off * v_off / (2.0 * g);
        let n = ((t_land + 0.02) / dt) as usize;
        let shapes = TrackModes::new(0, vec![]).unwrap();
        let sys = CoupledSystem {
            cars: vec![CarBlock {
                mass: DMatrix::from_element(1, 1, m),
                damping: DMatrix::zeros(1, 1),
                stiffness: DMatrix::zeros(1, 1),
                load: DVector::from_element(1, -m * g),
            }],
            contacts: vec![ContactSpec {
                car: 0,
                g: vec![(0, 1.0)],
                stiffness_n_per_m: k,
                damping_n_s_per_m: 0.0,
                preload_n: 0.0,
                beam: 0,
                offset_m: 0.0,
                point: SectionPoint::VERTICAL,
                path: TrackPath::RunningLeft,
            }],
            initial_cars: Some(vec![DVector::from_element(1, -3.0 * m * g / k)]),
            unilateral: true,
            ..CoupledSystem::new(
                ModalBlock {
                    omega: vec![],
                    zeta: vec![],
                },
                &shapes,
                &Smooth,
                vec![0.0; n + 1],
                vec![0.0; n + 1],
                dt,
            )
        };
        let mut st = CoupledStepper::new(sys).unwrap();
        let (mut lift, mut land, mut top) = (None, None, f64::NEG_INFINITY);
        st.run(|view| {
            let f = view.contact_force_n[0];
            assert!(f >= 0.0, "tensile tyre force {f} at t = {}", view.t_s);
            if lift.is_none() && f == 0.0 {
                lift = Some(view.t_s);
            }
            if lift.is_some() && land.is_none() {
                if f > 0.0 {
                    land = Some(view.t_s);
                } else {
                    assert_close("ẍ in flight", view.xdd[0], -g, 1e-12, 0.0);
                    top = top.max(view.x[0]);
                }
            }
        })
        .unwrap();
        let (lift, land) = (lift.unwrap(), land.unwrap());
        assert!(
            (lift - t_off).abs() <= 2.0 * dt,
            "lift-off at {lift} s, hand {t_off} s"
        );
        assert!(
            (land - t_land).abs() <= 2.0 * dt,
            "touch-down at {land} s, hand {t_land} s"
        );
        assert_close("apex", top, apex, 1e-5, 0.0);
    }

    #[test]
    fn the_patch_surface_is_the_exact_patch_mean_of_a_quintic() {
        // Reference: for r = x⁵ the patch mean over [x − h, x + h] is
        // ((x+h)⁶ − (x−h)⁶)/(12h), which 3-point Gauss–Legendre integrates
        // exactly, and its slope ((x+h)⁵ − (x−h)⁵)/(2h). Tolerance 1e-12
        // relative. A point contact (h = 0) reads r and r′ themselves.
        let surface = FnSurface(|_: TrackPath, x: f64| (x.powi(5), 5.0 * x.powi(4)));
        for &(x, h) in &[(1.3, 0.1), (-0.7, 0.25), (2.0, 1.0)] {
            let (r, dr) = patch_surface(&surface, TrackPath::RunningLeft, x, h);
            let (a, b): (f64, f64) = (x + h, x - h);
            assert_close(
                "patch mean",
                r,
                (a.powi(6) - b.powi(6)) / (12.0 * h),
                1e-12,
                0.0,
            );
            assert_close(
                "patch slope",
                dr,
                (a.powi(5) - b.powi(5)) / (2.0 * h),
                1e-12,
                0.0,
            );
        }
        assert_eq!(
            patch_surface(&surface, TrackPath::GuideLeft, 1.3, 0.0),
            (1.3f64.powi(5), 5.0 * 1.3f64.powi(4))
        );
    }

    #[test]
    fn the_fade_in_is_a_half_cosine_and_its_derivative() {
        // Reference: ½ − ½ cos(π(x − x₀)/L) on [x₀, x₀ + L], 0 before, 1
        // after; its slope against a central difference (h = 1e-6 m,
        // error ~h² f‴ = 1e-12 relative, tolerance 1e-8).
        let (x0, len) = (3.0, 4.0);
        assert_eq!(fade(2.0, x0, len), (0.0, 0.0));
        assert_eq!(fade(7.5, x0, len), (1.0, 0.0));
        assert_eq!(fade(-1.0, x0, 0.0), (1.0, 0.0));
        assert_close("mid-fade value", fade(5.0, x0, len).0, 0.5, 1e-15, 0.0);
        for &x in &[3.3, 5.0, 6.1] {
            let h = 1e-6;
            let slope = (fade(x + h, x0, len).0 - fade(x - h, x0, len).0) / (2.0 * h);
            assert_close("fade slope", fade(x, x0, len).1, slope, 1e-8, 0.0);
        }
    }
}
