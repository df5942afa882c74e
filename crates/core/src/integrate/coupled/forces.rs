//! Force assembly: the external forces F (car loads, tyre preloads and the
//! surface under the tyres, moving forces), the internal forces K u + C v
//! of the coupled system (bridge modes, suspensions, tyre springs and
//! dampers), the tyre forces, and the effective load R of a step.

use super::linear::matvec_add;
use super::stepper::CoupledStepper;

impl CoupledStepper<'_> {
    /// F at the current geometry into `f` (modal then cars).
    pub(super) fn external_forces(&self, f: &mut [f64]) {
        let nm = self.nm;
        f.fill(0.0);
        for (k, car) in self.sys.cars.iter().enumerate() {
            let o = nm + self.car_offsets[k];
            f[o..o + car.load.len()].copy_from_slice(car.load.as_slice());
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
        self.external_forces(rhs);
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
