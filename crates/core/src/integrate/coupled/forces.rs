//! Force assembly: the external forces F (car loads, tyre preloads and the
//! surface under the tyres, moving forces), the internal forces K u + C v
//! of the coupled system (bridge modes, suspensions, tyre springs and
//! dampers), the tyre forces, and the effective load R of a step.

use super::linear::matvec_add;
use super::stepper::CoupledStepper;

impl CoupledStepper<'_> {
    /// F at the current geometry (that of step `n`) into `f` (modal then
    /// cars).
    pub(super) fn external_forces(&self, n: usize, f: &mut [f64]) {
        let nm = self.nm;
        f.fill(0.0);
        for (k, car) in self.sys.cars.iter().enumerate() {
            let o = nm + self.car_offsets[k];
            f[o..o + car.load.len()].copy_from_slice(car.load.as_slice());
        }
        if let Some(c) = &self.sys.curving {
            let (s, v) = (self.sys.position_m[n], self.sys.speed_mps[n]);
            for (car, offset, body) in &c.bodies {
                let o = nm + self.car_offsets[*car];
                body.add_load(&c.curve.curve_at(s + offset), v, &mut f[o..]);
            }
        }
        let ct = &self.contacts;
        for (i, t) in ct.tyres.iter().enumerate() {
            if !ct.active[i] {
                continue;
            }
            let base = t.preload + t.k * ct.r[i] + t.c * ct.rdot[i];
            if ct.on[i] {
                for (fm, p) in f[..nm].iter_mut().zip(ct.psi.col_as_slice(i)) {
                    *fm -= p * base;
                }
            }
            let o = nm + self.car_offsets[t.car];
            let (gd, gv) = ct.g(t);
            for (&d, &w) in gd.iter().zip(gv) {
                f[o + d] += w * base;
            }
        }
        for (i, fc) in self.sys.forces.iter().enumerate() {
            for (fm, p) in f[..nm].iter_mut().zip(ct.fpsi.col_as_slice(i)) {
                *fm -= p * fc.force_n;
            }
        }
    }

    /// K u + C v with the geometry of step n, for the current displacements
    /// and either the current velocities or (`predicted`) the predictor ṽ.
    pub(super) fn internal_forces(&self, n: usize, predicted: bool, out: &mut [f64]) {
        let nm = self.nm;
        let v = self.sys.speed_mps[n];
        let (qd, xd): (&[f64], &[f64]) = if predicted {
            let (a, b) = self.pred_v.split_at(nm);
            (a, b)
        } else {
            (&self.qd, &self.xd)
        };
        for m in 0..nm {
            let om = self.sys.modal.omega[m];
            out[m] = om * om * self.q[m] + 2.0 * self.sys.modal.zeta[m] * om * qd[m];
        }
        for car in &self.cars {
            let (o, n) = (car.offset, car.n);
            let y = &mut out[nm + o..nm + o + n];
            y.fill(0.0);
            matvec_add(&car.stiffness, n, &self.x[o..o + n], y);
            matvec_add(&car.damping, n, &xd[o..o + n], y);
        }
        let ct = &self.contacts;
        for (i, t) in ct.tyres.iter().enumerate() {
            if !ct.active[i] {
                continue;
            }
            let o = self.car_offsets[t.car];
            let (gd, gv) = ct.g(t);
            let (d, dd) = ct.compression(i, o, (0.0, 0.0), &self.q, qd, &self.x, xd, v);
            let fc = t.k * d + t.c * dd;
            if ct.on[i] {
                for (om, p) in out[..nm].iter_mut().zip(ct.psi.col_as_slice(i)) {
                    *om += p * fc;
                }
            }
            for (&j, &w) in gd.iter().zip(gv) {
                out[nm + o + j] -= w * fc;
            }
        }
    }

    /// Tyre forces of the current state (geometry of step n).
    pub(super) fn contact_forces(&mut self, n: usize) {
        let v = self.sys.speed_mps[n];
        let ct = &self.contacts;
        for (i, t) in ct.tyres.iter().enumerate() {
            let o = self.car_offsets[t.car];
            let (d, dd) = ct.compression(
                i,
                o,
                (ct.r[i], ct.rdot[i]),
                &self.q,
                &self.qd,
                &self.x,
                &self.xd,
                v,
            );
            self.force_user[t.user] = t.preload + t.k * d + t.c * dd;
        }
    }

    /// The effective load of step n1 into `rhs` (`fint` is a work array),
    /// with the predictors set:
    /// R = (1+α)(F₁ − K₁u₀ − C₁ṽ) − M ã + α(K₀u₀ + C₀v₀ − F₀).
    pub(super) fn effective_load(&self, n1: usize, rhs: &mut [f64], fint: &mut [f64]) {
        let nm = self.nm;
        let ntot = nm + self.nv;
        let fa = 1.0 + self.alpha;
        self.external_forces(n1, rhs);
        self.internal_forces(n1, true, fint);
        for i in 0..ntot {
            rhs[i] = fa * (rhs[i] - fint[i]) + self.g_prev[i];
        }
        for i in 0..nm {
            rhs[i] -= self.pred_a[i];
        }
        for car in &self.cars {
            let (o, n) = (car.offset, car.n);
            // fint is free now: use it for M ã.
            let ma = &mut fint[..n];
            ma.fill(0.0);
            matvec_add(&car.mass, n, &self.pred_a[nm + o..nm + o + n], ma);
            for (r, m) in rhs[nm + o..nm + o + n].iter_mut().zip(ma.iter()) {
                *r -= m;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::fixtures::{assert_close, linear_modes};
    use super::super::system::{CarBlock, ContactSpec, CoupledSystem, ModalBlock, MovingForce};
    use super::*;
    use crate::coupling::{FnSurface, SectionPoint};
    use crate::irregularity::TrackPath;
    use nalgebra::{DMatrix, DVector};

    #[test]
    fn force_assembly_matches_a_hand_built_two_tyre_car() {
        // Reference: hand calculation. One mode with u_z = 0.5 + 0.1 x
        // (ω = 20 rad/s, ξ = 0.05), a 2-DOF car (bounce, pitch) on two
        // vertical tyres A at x = 6 m and B at x = 4 m (train at s = 5 m,
        // v = 10 m/s), surface r = 0.001 x, and a 1 kN moving force at 5 m:
        //   ψ_A = 1.1, ψ_B = 0.9, ψ′ = 0.1; r_A = 0.006, r_B = 0.004, ṙ = 0.01;
        //   g_A = (1, 1.5), g_B = (1, −1.5); k_A = 1e6, c_A = 2e3, P_A = 100;
        //   k_B = 8e5, c_B = 1e3, P_B = 200;
        //   q = 0.002, q̇ = 0.03, x = (−0.01, 0.001), ẋ = (0.02, −0.005).
        // Tolerance 1e-12 relative (the numbers are exact to round-off).
        let shapes = linear_modes(10.0, &[(0.5, 0.1)]);
        let surface = FnSurface(|_: TrackPath, x: f64| (1e-3 * x, 1e-3));
        let contact = |g: [(usize, f64); 2], k: f64, c: f64, p: f64, offset_m: f64| ContactSpec {
            car: 0,
            g: g.to_vec(),
            stiffness_n_per_m: k,
            damping_n_s_per_m: c,
            preload_n: p,
            beam: 0,
            offset_m,
            point: SectionPoint::VERTICAL,
            path: TrackPath::RunningLeft,
        };
        let sys = CoupledSystem {
            cars: vec![CarBlock {
                mass: DMatrix::from_diagonal(&DVector::from_vec(vec![1000.0, 500.0])),
                damping: DMatrix::from_row_slice(2, 2, &[100.0, 10.0, 10.0, 200.0]),
                stiffness: DMatrix::from_row_slice(2, 2, &[2e4, 1e3, 1e3, 3e4]),
                load: DVector::from_vec(vec![-9810.0, 50.0]),
            }],
            contacts: vec![
                contact([(0, 1.0), (1, 1.5)], 1e6, 2e3, 100.0, 1.0),
                contact([(0, 1.0), (1, -1.5)], 8e5, 1e3, 200.0, -1.0),
            ],
            forces: vec![MovingForce {
                beam: 0,
                offset_m: 0.0,
                point: SectionPoint::VERTICAL,
                force_n: 1000.0,
            }],
            ..CoupledSystem::new(
                ModalBlock {
                    omega: vec![20.0],
                    zeta: vec![0.05],
                },
                &shapes,
                &surface,
                vec![5.0, 5.1],
                vec![10.0, 10.0],
                0.01,
            )
        };
        let mut st = CoupledStepper::new(sys).unwrap();
        st.q = vec![0.002];
        st.qd = vec![0.03];
        st.x = vec![-0.01, 0.001];
        st.xd = vec![0.02, -0.005];
        let close = |what: &str, a: &[f64], b: &[f64]| {
            for (i, (a, b)) in a.iter().zip(b).enumerate() {
                assert_close(&format!("{what}[{i}]"), *a, *b, 1e-12, 1.0);
            }
        };

        // F: preload + k r + c ṙ per tyre (A 6120 N, B 3410 N), on the beam
        // along −ψ, on the car along g; the moving force along −ψ = −1.
        let mut f = vec![0.0; 3];
        st.external_forces(0, &mut f);
        close(
            "F",
            &f,
            &[
                -(1.1 * 6120.0 + 0.9 * 3410.0) - 1000.0,
                -9810.0 + 6120.0 + 3410.0,
                50.0 + 1.5 * (6120.0 - 3410.0),
            ],
        );

        // K u + C v: the linear part of the compressions,
        // Δ_A = ψ_A q − g_A·x = 0.0107, Δ̇_A = ψ_A q̇ + v ψ′ q − g_A·ẋ = 0.0225,
        // Δ_B = 0.0133, Δ̇_B = 0.0015; k Δ + c Δ̇ = 10745 N (A), 10641.5 N (B).
        let fint_ref = [
            400.0 * 0.002 + 2.0 * 0.05 * 20.0 * 0.03 + 1.1 * 10745.0 + 0.9 * 10641.5,
            (2e4 * -0.01 + 1e3 * 0.001) + (100.0 * 0.02 + 10.0 * -0.005) - (10745.0 + 10641.5),
            (1e3 * -0.01 + 3e4 * 0.001) + (10.0 * 0.02 + 200.0 * -0.005)
                - 1.5 * (10745.0 - 10641.5),
        ];
        let mut fint = vec![0.0; 3];
        st.internal_forces(0, false, &mut fint);
        close("K u + C v", &fint, &fint_ref);
        // With `predicted`, the velocities are the predictor ṽ.
        st.pred_v = vec![0.03, 0.02, -0.005];
        st.qd = vec![99.0];
        st.xd = vec![99.0, 99.0];
        fint.fill(0.0);
        st.internal_forces(0, true, &mut fint);
        close("K u + C ṽ", &fint, &fint_ref);
        st.qd = vec![0.03];
        st.xd = vec![0.02, -0.005];

        // Tyre forces P + k(Δ + r) + c(Δ̇ + ṙ): A 16865 N, B 14051.5 N.
        st.contact_forces(0);
        close("tyre forces", &st.force_user, &[16865.0, 14051.5]);
        // Balance: F − (K u + C v) is the modal and suspension forces plus
        // the tyre forces, −ψ on the beam and +g on the car.
        let (fa, fb) = (st.force_user[0], st.force_user[1]);
        let net = [
            -(1.1 * fa + 0.9 * fb) - 1000.0 - (400.0 * 0.002 + 2.0 * 0.05 * 20.0 * 0.03),
            -9810.0 + fa + fb - (-199.0 + 1.95),
            50.0 + 1.5 * (fa - fb) - (20.0 - 0.8),
        ];
        let diff: Vec<f64> = f.iter().zip(&fint).map(|(a, b)| a - b).collect();
        close("F − K u − C v", &diff, &net);

        // A tyre off the surface (unilateral, lifted) carries nothing.
        st.contacts.active[1] = false;
        st.external_forces(0, &mut f);
        close(
            "F, B lifted",
            &f,
            &[
                -1.1 * 6120.0 - 1000.0,
                -9810.0 + 6120.0,
                50.0 + 1.5 * 6120.0,
            ],
        );
        st.internal_forces(0, false, &mut fint);
        close(
            "K u + C v, B lifted",
            &fint,
            &[
                400.0 * 0.002 + 2.0 * 0.05 * 20.0 * 0.03 + 1.1 * 10745.0,
                -199.0 + 1.95 - 10745.0,
                20.0 - 0.8 - 1.5 * 10745.0,
            ],
        );
    }
}
