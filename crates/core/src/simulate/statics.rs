//! The static reference: the same train standing at each position along the
//! bridge, solved with the full FE stiffness (not the truncated modes). Its
//! maxima are the R_s,max of the impact coefficient μ = R_d,max / R_s,max
//! (seed 003 §3.4).

use super::prepare::Prepared;
use super::vehicles::section_point;
use crate::Error;
use crate::coupling::SectionPoint;
use crate::fe::StaticSolver;

/// Static responses at the observation points.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StaticReference {
    /// Train-front positions of the standing train, m.
    pub position_m: Vec<f64>,
    /// Per point, vertical displacement at each position, m.
    pub disp_vertical_m: Vec<Vec<f64>>,
    /// Per point, lateral displacement at each position, m.
    pub disp_lateral_m: Vec<Vec<f64>>,
    /// Per point, max |vertical displacement|, m.
    pub disp_vertical_max_abs_m: Vec<f64>,
    /// Per point, max |lateral displacement|, m.
    pub disp_lateral_max_abs_m: Vec<f64>,
}

/// Solves the standing train every `step_m` between its first and last
/// position with a tyre on the bridge (nothing on a rigid track). The loads are the tyres' static
/// forces from each car's equilibrium on a rigid track, distributed to the
/// nodes by the transposed contact interpolation.
pub fn static_reference(p: &Prepared, step_m: f64) -> Result<StaticReference, Error> {
    // A rigid track has no static deflection (and no observation points).
    let Some(bridge) = &p.bridge else {
        return Ok(StaticReference::default());
    };
    let solver = StaticSolver::new(&bridge.model)?;
    let mut ws = solver.workspace();
    let n_full = bridge.model.nodes.len() * 6;
    // Every tyre: offset, section point, static force.
    let mut tyres = Vec::new();
    for car in &p.train.cars {
        let eq = car.model.static_equilibrium()?;
        for (i, t) in car.model.tyres.iter().enumerate() {
            tyres.push((
                -car.offset_m + t.contact_m[0],
                section_point(t.contact_m, t.normal, t.kind, &p.section),
                eq.tyre_forces_n[i],
            ));
        }
    }
    let (rear, front) = p.train.tyre_extent_m();
    let (x0, x1) = p.bridge_x_m;
    let s_first = x0 - front;
    let s_last = x1 - rear;
    let n_pos = ((s_last - s_first) / step_m).ceil().max(0.0) as usize + 1;
    // Per point, the weights that read its vertical and lateral displacement.
    type Weights = [(usize, f64); 10];
    let readers: Vec<(Weights, Weights)> = p
        .points
        .iter()
        .map(|pt| {
            let v = p
                .track
                .load_weights_in_span(pt.beam, pt.span, pt.x_m, &SectionPoint::VERTICAL)
                .unwrap_or([(0, 0.0); 10]);
            let l = p
                .track
                .load_weights_in_span(pt.beam, pt.span, pt.x_m, &SectionPoint::LATERAL)
                .unwrap_or([(0, 0.0); 10]);
            (v, l)
        })
        .collect();
    let mut out = StaticReference {
        position_m: Vec::with_capacity(n_pos),
        disp_vertical_m: vec![Vec::with_capacity(n_pos); p.points.len()],
        disp_lateral_m: vec![Vec::with_capacity(n_pos); p.points.len()],
        disp_vertical_max_abs_m: vec![0.0; p.points.len()],
        disp_lateral_max_abs_m: vec![0.0; p.points.len()],
    };
    let mut f = vec![0.0; n_full];
    let mut u = vec![0.0; n_full];
    for k in 0..n_pos {
        let s = (s_first + k as f64 * step_m).min(s_last);
        f.fill(0.0);
        for (off, point, force) in &tyres {
            if let Some(w) = p.track.load_weights(p.section.beam, s + off, point) {
                // The tyre pushes the beam along −normal.
                for (dof, wv) in w {
                    f[dof] -= force * wv;
                }
            }
        }
        solver.solve_into(&f, &mut u, &mut ws);
        out.position_m.push(s);
        for (i, (rv, rl)) in readers.iter().enumerate() {
            let dv: f64 = rv.iter().map(|&(d, w)| w * u[d]).sum();
            let dl: f64 = rl.iter().map(|&(d, w)| w * u[d]).sum();
            out.disp_vertical_m[i].push(dv);
            out.disp_lateral_m[i].push(dl);
            out.disp_vertical_max_abs_m[i] = out.disp_vertical_max_abs_m[i].max(dv.abs());
            out.disp_lateral_max_abs_m[i] = out.disp_lateral_max_abs_m[i].max(dl.abs());
        }
    }
    Ok(out)
}
