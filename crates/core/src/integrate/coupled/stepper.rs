//! The allocation-free time stepper of the coupled system and the view of
//! its state handed to observers: Newmark / HHT-α predictors and update, the
//! active-set passes of unilateral tyres, initial state and divergence
//! checks.

use super::super::SimError;
use super::super::scheme::NewmarkCoefficients;
use super::contact::{Contacts, MAX_ACTIVE_SET_PASSES};
use super::linear::{StepSolve, col_major, dense_g};
use super::system::{Car, CoupledSystem};
use nalgebra::DVector;

/// The state after a step, handed to observers.
#[derive(Debug)]
pub struct StepView<'a> {
    /// Step index (0 = initial state).
    pub step: usize,
    /// Time, s.
    pub t_s: f64,
    /// Train reference position, m.
    pub position_m: f64,
    /// Train speed, m/s.
    pub speed_mps: f64,
    /// Modal displacement, velocity and acceleration.
    pub q: &'a [f64],
    /// Modal velocity.
    pub qd: &'a [f64],
    /// Modal acceleration.
    pub qdd: &'a [f64],
    /// All car DOFs stacked (car k at `car_offsets[k]..`).
    pub x: &'a [f64],
    /// Car velocities (stacked).
    pub xd: &'a [f64],
    /// Car accelerations (stacked).
    pub xdd: &'a [f64],
    /// Start of each car's DOFs in the stacked vectors (len = cars + 1).
    pub car_offsets: &'a [usize],
    /// Tyre force of every contact, N (compression positive; negative =
    /// tension, i.e. the tyre would lift off).
    pub contact_force_n: &'a [f64],
    /// Whether each contact is on the bridge.
    pub on_bridge: &'a [bool],
}

/// The time stepper.
pub struct CoupledStepper<'a> {
    pub(super) sys: CoupledSystem<'a>,
    pub(super) coef: NewmarkCoefficients,
    pub(super) alpha: f64,
    pub(super) nm: usize,
    pub(super) nv: usize,
    /// Start of each car's DOFs in the stacked vectors (len = cars + 1).
    pub(super) car_offsets: Vec<usize>,
    pub(super) cars: Vec<Car>,
    pub(super) contacts: Contacts,
    pub(super) solver: StepSolve,
    step: usize,
    // State.
    pub(super) q: Vec<f64>,
    pub(super) qd: Vec<f64>,
    qdd: Vec<f64>,
    pub(super) x: Vec<f64>,
    pub(super) xd: Vec<f64>,
    xdd: Vec<f64>,
    /// Tyre forces in the caller's order.
    pub(super) force_user: Vec<f64>,
    /// α(K₀u₀ + C₀v₀ − F₀) of the previous step (HHT only).
    pub(super) g_prev: Vec<f64>,
    // Work arrays.
    rhs: Vec<f64>,
    pub(super) pred_a: Vec<f64>,
    pub(super) pred_v: Vec<f64>,
    fint: Vec<f64>,
    /// Unilateral tyres: which cars need their blocks rebuilt, and the
    /// state saved before a step.
    car_dirty: Vec<bool>,
    saved: Vec<f64>,
}

impl<'a> CoupledStepper<'a> {
    /// Prepares the stepper: checks dimensions, factors the constant car
    /// blocks and sets the initial state (step 0).
    pub fn new(sys: CoupledSystem<'a>) -> Result<Self, SimError> {
        let car_offsets = sys.car_offsets()?;
        let nm = sys.modal.omega.len();
        let nv = *car_offsets.last().unwrap_or(&0);
        let coef = sys.scheme.coefficients(sys.dt_s);
        let alpha = coef.alpha;
        let contacts = Contacts::new(&sys, &coef);
        let mut cars = Vec::with_capacity(sys.cars.len());
        let mut first = 0;
        for (k, car) in sys.cars.iter().enumerate() {
            let n = car.mass.nrows();
            let nc = contacts.tyres[first..]
                .iter()
                .take_while(|t| t.car == k)
                .count();
            cars.push(Car {
                offset: car_offsets[k],
                n,
                first,
                nc,
                mass: col_major(&car.mass),
                damping: col_major(&car.damping),
                stiffness: col_major(&car.stiffness),
            });
            first += nc;
        }
        let solver = StepSolve::new(&sys, &coef, &cars, &contacts)?;
        let nc = contacts.tyres.len();
        let ntot = nm + nv;
        let mut st = CoupledStepper {
            coef,
            alpha,
            nm,
            nv,
            car_offsets,
            cars,
            contacts,
            solver,
            step: 0,
            q: vec![0.0; nm],
            qd: vec![0.0; nm],
            qdd: vec![0.0; nm],
            x: vec![0.0; nv],
            xd: vec![0.0; nv],
            xdd: vec![0.0; nv],
            force_user: vec![0.0; nc],
            g_prev: vec![0.0; ntot],
            rhs: vec![0.0; ntot],
            pred_a: vec![0.0; ntot],
            pred_v: vec![0.0; ntot],
            fint: vec![0.0; ntot],
            car_dirty: vec![false; sys.cars.len()],
            saved: if sys.unilateral {
                vec![0.0; 3 * ntot + ntot]
            } else {
                Vec::new()
            },
            sys,
        };
        st.initialize()?;
        Ok(st)
    }

    /// Sets the initial state and consistent initial accelerations.
    fn initialize(&mut self) -> Result<(), SimError> {
        let nm = self.nm;
        if let Some(h) = &self.sys.prescribed_bridge {
            let need = self.sys.position_m.len() * nm;
            if h.q.len() != need || h.qd.len() != need || h.qdd.len() != need {
                return Err(SimError::Setup(
                    "the prescribed bridge history does not match the steps and modes".into(),
                ));
            }
        }
        if let Some(q0) = &self.sys.initial_q {
            if q0.len() != nm {
                return Err(SimError::Setup("initial_q has the wrong length".into()));
            }
            self.q.copy_from_slice(q0);
        }
        match &self.sys.initial_cars {
            Some(states) => {
                if states.len() != self.cars.len() {
                    return Err(SimError::Setup("initial_cars has the wrong length".into()));
                }
                for (k, s) in states.iter().enumerate() {
                    let (o, n) = (self.cars[k].offset, self.cars[k].n);
                    if s.len() != n {
                        return Err(SimError::Setup(format!(
                            "initial state of car {k} has the wrong length"
                        )));
                    }
                    self.x[o..o + n].copy_from_slice(s.as_slice());
                }
            }
            None => {
                // Static equilibrium on a smooth rigid track:
                // (K_k + Σ k_c g gᵀ) x = load + Σ P_c g_c (+ curve loads).
                for (k, car) in self.sys.cars.iter().enumerate() {
                    let n = car.mass.nrows();
                    let mut kt = car.stiffness.clone();
                    let mut f = car.load.clone();
                    let cs = &self.cars[k];
                    for t in &self.contacts.tyres[cs.first..cs.first + cs.nc] {
                        let (gd, gv) = self.contacts.g(t);
                        let g = dense_g(gd, gv, n);
                        kt += &g * g.transpose() * t.k;
                        f += g * t.preload;
                    }
                    // The quasi-static curving state where the car stands.
                    if let Some(c) = &self.sys.curving {
                        let (s, v) = (self.sys.position_m[0], self.sys.speed_mps[0]);
                        for (_, offset, body) in c.bodies.iter().filter(|b| b.0 == k) {
                            body.add_load(&c.curve.curve_at(s + offset), v, f.as_mut_slice());
                        }
                    }
                    let xs = kt.lu().solve(&f).ok_or_else(|| {
                        SimError::Setup(format!(
                            "car {k} has no static equilibrium on a rigid track (its stiffness is singular: a DOF is unrestrained)"
                        ))
                    })?;
                    let o = self.cars[k].offset;
                    self.x[o..o + n].copy_from_slice(xs.as_slice());
                }
            }
        }
        // Consistent accelerations: M a₀ = F₀ − K₀u₀ − C₀v₀.
        self.contacts.update(&self.sys, 0);
        let ntot = nm + self.nv;
        let mut f = vec![0.0; ntot];
        self.external_forces(0, &mut f);
        let mut fint = vec![0.0; ntot];
        self.internal_forces(0, false, &mut fint);
        for i in 0..nm {
            self.qdd[i] = f[i] - fint[i];
        }
        if let Some(h) = &self.sys.prescribed_bridge {
            self.q.copy_from_slice(&h.q[..nm]);
            self.qd.copy_from_slice(&h.qd[..nm]);
            self.qdd.copy_from_slice(&h.qdd[..nm]);
        }
        for (k, car) in self.sys.cars.iter().enumerate() {
            let o = self.cars[k].offset;
            let n = self.cars[k].n;
            let rhs = DVector::from_iterator(n, (0..n).map(|j| f[nm + o + j] - fint[nm + o + j]));
            let a = car.mass.clone().lu().solve(&rhs).ok_or_else(|| {
                SimError::Setup(format!("the mass matrix of car {k} is singular"))
            })?;
            self.xdd[o..o + n].copy_from_slice(a.as_slice());
        }
        if self.alpha != 0.0 {
            for i in 0..ntot {
                self.g_prev[i] = self.alpha * (fint[i] - f[i]);
            }
        }
        self.contact_forces(0);
        self.check(0)
    }

    fn check(&self, n: usize) -> Result<(), SimError> {
        let t = n as f64 * self.sys.dt_s;
        let bound = self.sys.divergence_bound;
        let bad = |what: &str, i: usize, v: f64| SimError::Diverged {
            t_s: t,
            step: n,
            what: format!("{what}[{i}]"),
            value: v,
        };
        for (i, &v) in self.q.iter().enumerate() {
            let peak = self.sys.modal_peak.get(i).copied().unwrap_or(1.0);
            if !v.is_finite() || (v * peak).abs() > bound {
                return Err(match self.sys.modal_peak.get(i) {
                    Some(_) => SimError::Diverged {
                        t_s: t,
                        step: n,
                        what: format!(
                            "largest bridge displacement of mode {} (m or rad, bound {bound})",
                            i + 1
                        ),
                        value: v * peak,
                    },
                    None => bad("modal displacement", i, v),
                });
            }
        }
        for (i, &v) in self.x.iter().enumerate() {
            if !v.is_finite() || v.abs() > bound {
                return Err(bad("vehicle DOF", i, v));
            }
        }
        for (i, &v) in self.qdd.iter().chain(self.xdd.iter()).enumerate() {
            if !v.is_finite() {
                return Err(bad("acceleration", i, v));
            }
        }
        Ok(())
    }

    /// Number of steps the histories allow (N; steps 1..=N can be taken).
    pub fn n_steps(&self) -> usize {
        self.sys.position_m.len() - 1
    }

    /// Index of the current step.
    pub fn step_index(&self) -> usize {
        self.step
    }

    /// Advances one step. Fails on divergence or a singular step matrix.
    ///
    /// With unilateral tyres, the step is repeated with the tyres whose
    /// force came out tensile released and those of released tyres that
    /// came out compressive back in contact, until the set no longer
    /// changes (at most `MAX_ACTIVE_SET_PASSES` = 8 passes).
    pub fn step(&mut self) -> Result<(), SimError> {
        if !self.sys.unilateral {
            return self.step_once();
        }
        self.save_state();
        for pass in 0..MAX_ACTIVE_SET_PASSES {
            self.step_once()?;
            // force_user holds every tyre's force as if it were in contact.
            let changed = self
                .contacts
                .update_active_set(&self.force_user, &mut self.car_dirty);
            if !changed || pass + 1 == MAX_ACTIVE_SET_PASSES {
                break;
            }
            self.restore_state();
            self.rebuild_dirty_cars()?;
        }
        self.contacts.release_inactive(&mut self.force_user);
        // A set changed on the last pass is taken into the next step.
        self.rebuild_dirty_cars()
    }

    fn save_state(&mut self) {
        let (nm, nv) = (self.nm, self.nv);
        let mut o = 0;
        for src in [&self.q, &self.qd, &self.qdd] {
            self.saved[o..o + nm].copy_from_slice(src);
            o += nm;
        }
        for src in [&self.x, &self.xd, &self.xdd] {
            self.saved[o..o + nv].copy_from_slice(src);
            o += nv;
        }
        self.saved[o..o + nm + nv].copy_from_slice(&self.g_prev);
    }

    fn restore_state(&mut self) {
        let (nm, nv) = (self.nm, self.nv);
        let mut o = 0;
        for dst in [&mut self.q, &mut self.qd, &mut self.qdd] {
            dst.copy_from_slice(&self.saved[o..o + nm]);
            o += nm;
        }
        for dst in [&mut self.x, &mut self.xd, &mut self.xdd] {
            dst.copy_from_slice(&self.saved[o..o + nv]);
            o += nv;
        }
        self.g_prev.copy_from_slice(&self.saved[o..o + nm + nv]);
        self.step -= 1;
    }

    /// Rebuilds the constant blocks of the cars whose contact set changed
    /// (allocates; only when a tyre lifts off or touches down).
    fn rebuild_dirty_cars(&mut self) -> Result<(), SimError> {
        for k in 0..self.cars.len() {
            if !std::mem::take(&mut self.car_dirty[k]) {
                continue;
            }
            self.solver.rebuild_car(
                k,
                &self.sys.cars[k],
                &self.coef,
                &self.cars[k],
                &self.contacts,
            )?;
        }
        Ok(())
    }

    fn step_once(&mut self) -> Result<(), SimError> {
        let n1 = self.step + 1;
        if n1 >= self.sys.position_m.len() {
            return Err(SimError::Setup(
                "no more steps in the position history".into(),
            ));
        }
        let nm = self.nm;
        let nv = self.nv;
        let ntot = nm + nv;
        let c = self.coef;
        let fa = 1.0 + self.alpha;
        let v = self.sys.speed_mps[n1];
        self.contacts.update(&self.sys, n1);

        // Predictors: a₁ = c₀Δu + ã, v₁ = c₁Δu + ṽ, modes then cars.
        let (pa_m, pa_x) = self.pred_a.split_at_mut(nm);
        let (pv_m, pv_x) = self.pred_v.split_at_mut(nm);
        predict(&c, pa_m, pv_m, &self.qd, &self.qdd);
        predict(&c, pa_x, pv_x, &self.xd, &self.xdd);
        // R = (1+α)(F₁ − K₁u₀ − C₁ṽ) − M ã + α(K₀u₀ + C₀v₀ − F₀).
        let mut rhs = std::mem::take(&mut self.rhs);
        let mut fint = std::mem::take(&mut self.fint);
        self.effective_load(n1, &mut rhs, &mut fint);
        if !self
            .solver
            .solve(&mut rhs, &self.cars, &self.contacts, v, fa)
        {
            self.rhs = rhs;
            self.fint = fint;
            return Err(SimError::Singular {
                t_s: n1 as f64 * self.sys.dt_s,
            });
        }
        // Newmark update.
        let parts = [
            (&mut self.q, &mut self.qd, &mut self.qdd, 0..nm),
            (&mut self.x, &mut self.xd, &mut self.xdd, nm..nm + nv),
        ];
        for (u, ud, udd, r) in parts {
            let (du, pa, pv) = (&rhs[r.clone()], &self.pred_a[r.clone()], &self.pred_v[r]);
            for (((((u, ud), udd), &du), &pa), &pv) in u
                .iter_mut()
                .zip(ud.iter_mut())
                .zip(udd.iter_mut())
                .zip(du)
                .zip(pa)
                .zip(pv)
            {
                *u += du;
                *udd = c.c0 * du + pa;
                *ud = c.c1 * du + pv;
            }
        }
        if let Some(h) = &self.sys.prescribed_bridge {
            self.q.copy_from_slice(&h.q[n1 * nm..(n1 + 1) * nm]);
            self.qd.copy_from_slice(&h.qd[n1 * nm..(n1 + 1) * nm]);
            self.qdd.copy_from_slice(&h.qdd[n1 * nm..(n1 + 1) * nm]);
        }
        if self.alpha != 0.0 {
            self.external_forces(n1, &mut rhs);
            self.internal_forces(n1, false, &mut fint);
            for i in 0..ntot {
                self.g_prev[i] = self.alpha * (fint[i] - rhs[i]);
            }
        }
        self.rhs = rhs;
        self.fint = fint;
        self.step = n1;
        self.contact_forces(n1);
        self.check(n1)
    }

    /// The current state.
    pub fn view(&self) -> StepView<'_> {
        let n = self.step;
        StepView {
            step: n,
            t_s: n as f64 * self.sys.dt_s,
            position_m: self.sys.position_m[n],
            speed_mps: self.sys.speed_mps[n],
            q: &self.q,
            qd: &self.qd,
            qdd: &self.qdd,
            x: &self.x,
            xd: &self.xd,
            xdd: &self.xdd,
            car_offsets: &self.car_offsets,
            contact_force_n: &self.force_user,
            on_bridge: &self.contacts.on_user,
        }
    }

    /// The system being integrated.
    pub fn system(&self) -> &CoupledSystem<'a> {
        &self.sys
    }

    /// Runs all remaining steps, calling `observe` after each (and once for
    /// the initial state).
    pub fn run(&mut self, mut observe: impl FnMut(&StepView<'_>)) -> Result<(), SimError> {
        if self.step == 0 {
            observe(&self.view());
        }
        while self.step < self.n_steps() {
            self.step()?;
            observe(&self.view());
        }
        Ok(())
    }
}

/// Newmark predictors ã = −(c₂v + c₃a), ṽ = −(c₄v + c₅a) of one block
/// (zipped: no bounds checks, so the loop vectorizes).
#[inline]
fn predict(c: &NewmarkCoefficients, pa: &mut [f64], pv: &mut [f64], v: &[f64], a: &[f64]) {
    for (((pa, pv), &d), &dd) in pa.iter_mut().zip(pv).zip(v).zip(a) {
        *pa = -(c.c2 * d + c.c3 * dd);
        *pv = -(c.c4 * d + c.c5 * dd);
    }
}

#[cfg(test)]
mod tests {
    use super::super::fixtures::{assert_close, linear_modes};
    use super::super::system::{CarBlock, ModalBlock};
    use super::*;
    use crate::coupling::Smooth;
    use crate::integrate::scheme::Scheme;
    use nalgebra::DMatrix;

    /// One step of m ü + c u̇ + k u = f (constant f) from (u₀, v₀, a₀) by
    /// the scheme's definitions: u₁ = u₀ + Δt v₀ + Δt²((½ − β)a₀ + βa₁),
    /// v₁ = v₀ + Δt((1 − γ)a₀ + γa₁) and the HHT-α balance
    /// m a₁ + (1+α)(c v₁ + k u₁) − α(c v₀ + k u₀) = f, solved for a₁.
    fn closed_form_step(
        (m, c, k, f): (f64, f64, f64, f64),
        (u0, v0, a0): (f64, f64, f64),
        scheme: Scheme,
        dt: f64,
    ) -> (f64, f64, f64) {
        let (beta, gamma) = scheme.beta_gamma();
        let alpha = scheme.alpha();
        let u_pred = u0 + dt * v0 + dt * dt * (0.5 - beta) * a0;
        let v_pred = v0 + dt * (1.0 - gamma) * a0;
        let a1 = (f + alpha * (c * v0 + k * u0) - (1.0 + alpha) * (c * v_pred + k * u_pred))
            / (m + (1.0 + alpha) * (c * gamma * dt + k * beta * dt * dt));
        (u_pred + beta * dt * dt * a1, v_pred + gamma * dt * a1, a1)
    }

    #[test]
    fn steps_are_newmarks_closed_form_update_of_an_sdof() {
        // Reference: the closed-form Newmark / HHT-α step above, for a
        // bridge mode (m = 1, c = 2ξω, k = ω², no load) and a one-DOF car
        // (m = 800 kg, c = 900 N·s/m, k = 5e5 N/m under a 7848 N weight),
        // uncoupled (no tyres), two steps from a displaced rest (consistent
        // a₀), for average acceleration, linear acceleration and HHT-α.
        // Tolerance 1e-12 relative (the same arithmetic in another order;
        // measured 2e-15).
        let shapes = linear_modes(10.0, &[(1.0, 0.0)]);
        let (om, zeta, dt) = (20.0, 0.05, 0.01);
        let car = (800.0, 900.0, 5e5, -7848.0);
        let mode = (1.0, 2.0 * zeta * om, om * om, 0.0);
        for scheme in [
            Scheme::average_acceleration(),
            Scheme::Newmark {
                beta: 1.0 / 6.0,
                gamma: 0.5,
            },
            Scheme::Hht { alpha: -0.2 },
        ] {
            let sys = CoupledSystem {
                cars: vec![CarBlock {
                    mass: DMatrix::from_element(1, 1, car.0),
                    damping: DMatrix::from_element(1, 1, car.1),
                    stiffness: DMatrix::from_element(1, 1, car.2),
                    load: DVector::from_element(1, car.3),
                }],
                scheme,
                initial_q: Some(vec![0.01]),
                initial_cars: Some(vec![DVector::from_element(1, 0.02)]),
                ..CoupledSystem::new(
                    ModalBlock {
                        omega: vec![om],
                        zeta: vec![zeta],
                    },
                    &shapes,
                    &Smooth,
                    vec![0.0; 3],
                    vec![0.0; 3],
                    dt,
                )
            };
            let mut st = CoupledStepper::new(sys).unwrap();
            let mut q = (0.01, 0.0, -om * om * 0.01);
            let mut x = (0.02, 0.0, (car.3 - car.2 * 0.02) / car.0);
            for step in 1..=2 {
                st.step().unwrap();
                q = closed_form_step(mode, q, scheme, dt);
                x = closed_form_step(car, x, scheme, dt);
                let view = st.view();
                for (what, got, want) in [
                    ("q", view.q[0], q.0),
                    ("q̇", view.qd[0], q.1),
                    ("q̈", view.qdd[0], q.2),
                    ("x", view.x[0], x.0),
                    ("ẋ", view.xd[0], x.1),
                    ("ẍ", view.xdd[0], x.2),
                ] {
                    assert_close(
                        &format!("{scheme:?} step {step}: {what}"),
                        got,
                        want,
                        1e-12,
                        0.0,
                    );
                }
            }
        }
    }
}
