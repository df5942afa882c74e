//! The static reference: the same train standing at each position along the
//! bridge, solved with the full FE stiffness (not the truncated modes). Its
//! maxima are the R_s,max of the impact coefficient μ = R_d,max / R_s,max
//! (seed 003 §3.4); the same solutions give the static step of the running
//! and guiding surfaces at every joint.

use super::prepare::Prepared;
use super::vehicles::section_point;
use crate::Error;
use crate::coupling::SectionPoint;
use crate::fe::StaticSolver;
use crate::vehicle::TyreKind;
use serde::Serialize;

/// The largest static step of one contact surface at a joint.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SurfaceStep {
    /// The surface: `running-left`, `running-right` (`running` on the
    /// centre line), `guide-left`, `guide-right`, `stabilizing-left`,
    /// `stabilizing-right`.
    pub surface: String,
    /// The tyre (of the first car) on that surface whose step is largest.
    pub tyre: String,
    /// The step, m: displacement along the tyre's normal (from the beam to
    /// the tyre) of the surface after the joint minus that before it, at
    /// the standing position where its magnitude is largest; positive: the
    /// surface ahead stands proud towards the tyre.
    pub step_m: f64,
    /// Train-front position of that standing train, m.
    pub train_front_m: f64,
}

/// The static steps at one joint of the train's track beam: a support line
/// between two spans, or a modelled end next to rigid ground.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JointStep {
    /// Position along the track, m.
    pub x_m: f64,
    /// What lies before it: `ground`, `approach` or a judged span `s0`, ….
    pub before: String,
    /// What lies after it.
    pub after: String,
    /// Whether it bounds a judged span.
    pub judged: bool,
    /// Per contact surface, the largest step under the standing train.
    pub surfaces: Vec<SurfaceStep>,
}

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
    /// Per joint of the train's track beam, the static steps.
    pub joints: Vec<JointStep>,
}

/// The contact surface of a tyre, by kind and side.
fn surface_name(kind: TyreKind, point: &SectionPoint) -> String {
    let side = match kind {
        TyreKind::Running => point.lever_y_m,
        TyreKind::Guide | TyreKind::Stabilizing => point.normal_y,
    };
    let side = if side > 0.0 {
        "-left"
    } else if side < 0.0 {
        "-right"
    } else {
        ""
    };
    format!("{}{side}", kind.name())
}

/// The train's speed when its front first reaches `front_m` (the last speed
/// if it never does), m/s.
fn speed_at(p: &Prepared, front_m: f64) -> f64 {
    let w = &p.window;
    let i = w.position_m.partition_point(|&x| x < front_m);
    w.speed_mps[i.min(w.speed_mps.len() - 1)]
}

/// One reader of a joint: a surface's displacement just before (`before`)
/// and just after the joint, `None` on rigid ground.
struct JointReader {
    joint: usize,
    surface: usize,
    tyre: String,
    before: Option<crate::coupling::track::LoadWeights>,
    after: Option<crate::coupling::track::LoadWeights>,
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
    // Every tyre: offset, section point, static force (in a curve, the
    // quasi-static curving force, set at each position below).
    let mut tyres = Vec::new();
    let mut curving = Vec::new();
    for car in &p.train.cars {
        let eq = car.model.static_equilibrium()?;
        if p.curve.is_some() {
            curving.push((tyres.len(), car.offset_m, car.model.curving_tyre_forces()?));
        }
        for (i, t) in car.model.tyres.iter().enumerate() {
            tyres.push((
                -car.offset_m + t.contact_m[0],
                section_point(t.contact_m, t.normal, t.kind, &p.section),
                eq.tyre_forces_n[i],
            ));
        }
    }
    let mut curving_forces = vec![0.0; tyres.len()];
    // Joints of the train's beam and, per surface of the first car's tyres,
    // the weights that read it on either side.
    let beam = p.section.beam;
    let ranges = p.track.span_ranges(beam);
    let label = |i: usize| {
        if p.judged_spans.contains(&i) {
            format!("s{}", i - p.judged_spans.start)
        } else {
            "approach".to_string()
        }
    };
    let mut joints = Vec::new();
    for j in 0..=ranges.len() {
        let (before, after) = (j.checked_sub(1), (j < ranges.len()).then_some(j));
        joints.push(JointStep {
            x_m: after.map_or_else(|| ranges[j - 1].1, |a| ranges[a].0),
            before: before.map_or("ground".into(), label),
            after: after.map_or("ground".into(), label),
            judged: [before, after]
                .iter()
                .flatten()
                .any(|i| p.judged_spans.contains(i)),
            surfaces: Vec::new(),
        });
    }
    let mut joint_readers = Vec::new();
    if let Some(car) = p.train.cars.first() {
        for t in &car.model.tyres {
            let sp = section_point(t.contact_m, t.normal, t.kind, &p.section);
            let name = surface_name(t.kind, &sp);
            for (j, joint) in joints.iter_mut().enumerate() {
                let surface = match joint.surfaces.iter().position(|s| s.surface == name) {
                    Some(k) => k,
                    None => {
                        joint.surfaces.push(SurfaceStep {
                            surface: name.clone(),
                            tyre: t.name.clone(),
                            step_m: 0.0,
                            train_front_m: f64::NAN,
                        });
                        joint.surfaces.len() - 1
                    }
                };
                let read = |span: Option<usize>| {
                    span.and_then(|i| p.track.load_weights_in_span(beam, i, joint.x_m, &sp))
                };
                joint_readers.push(JointReader {
                    joint: j,
                    surface,
                    tyre: t.name.clone(),
                    before: read(j.checked_sub(1)),
                    after: read((j < ranges.len()).then_some(j)),
                });
            }
        }
    }
    let (rear, front) = p.train.tyre_extent_m();
    // Every position with a tyre on a modelled span (approach spans too, for
    // their joints; the judged points' maxima are where the train is on them).
    let (x0, x1) = p.modelled_x_m;
    let s_first = x0 - front;
    let s_last = x1 - rear;
    let n_pos = ((s_last - s_first) / step_m).ceil().max(0.0) as usize + 1;
    // Per point, the weights that read its vertical and lateral displacement.
    type Weights = crate::coupling::track::LoadWeights;
    let readers: Vec<(Weights, Weights)> = p
        .points
        .iter()
        .map(|pt| {
            let v = p
                .track
                .load_weights_in_span(pt.beam, pt.track_span, pt.x_m, &SectionPoint::VERTICAL)
                .unwrap_or(Weights::ZERO);
            let l = p
                .track
                .load_weights_in_span(pt.beam, pt.track_span, pt.x_m, &SectionPoint::LATERAL)
                .unwrap_or(Weights::ZERO);
            (v, l)
        })
        .collect();
    let mut out = StaticReference {
        position_m: Vec::with_capacity(n_pos),
        disp_vertical_m: vec![Vec::with_capacity(n_pos); p.points.len()],
        disp_lateral_m: vec![Vec::with_capacity(n_pos); p.points.len()],
        disp_vertical_max_abs_m: vec![0.0; p.points.len()],
        disp_lateral_max_abs_m: vec![0.0; p.points.len()],
        joints,
    };
    let mut f = vec![0.0; n_full];
    let mut u = vec![0.0; n_full];
    for k in 0..n_pos {
        let s = (s_first + k as f64 * step_m).min(s_last);
        if let Some(curve) = p.curve.as_deref() {
            // The standing train in the curve carries the quasi-static
            // curving loads of the speed it runs at there.
            let v = speed_at(p, s);
            for (first, offset, map) in &curving {
                let n = map.n_tyres();
                map.at(
                    curve,
                    s - offset,
                    v,
                    &mut curving_forces[*first..*first + n],
                );
            }
            for (t, f) in tyres.iter_mut().zip(&curving_forces) {
                t.2 = *f;
            }
        }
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
        let read = |w: &Option<crate::coupling::track::LoadWeights>| {
            w.as_ref()
                .map_or(0.0, |w| w.iter().map(|&(d, wv)| wv * u[d]).sum::<f64>())
        };
        for r in &joint_readers {
            let step = read(&r.after) - read(&r.before);
            let slot = &mut out.joints[r.joint].surfaces[r.surface];
            if step.abs() > slot.step_m.abs() || slot.train_front_m.is_nan() {
                slot.step_m = step;
                slot.tyre.clone_from(&r.tyre);
                slot.train_front_m = s;
            }
        }
    }
    Ok(out)
}
