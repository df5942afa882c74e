//! Observation points and the recorder that turns solver states into time
//! histories: bridge responses at points, car DOFs, car-body accelerations at
//! the body centre and above each bogie, tyre forces.

use crate::case::CaseError;
use crate::case::Validator;
use crate::case::output::OutputSpec;
use crate::coupling::TrackModes;
use crate::coupling::track::PointFields;
use crate::integrate::coupled::StepView;

/// Which point of a span an observation point is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PointRole {
    /// Span start (beam end): end rotation is read here.
    Start,
    /// Quarter point.
    Quarter,
    /// Mid-span: deflection, torsion, impact coefficient.
    Mid,
    /// Three-quarter point.
    ThreeQuarter,
    /// Span end (beam end).
    End,
    /// A point given in `[output]`.
    User,
}

/// One observation point on a track beam.
#[derive(Debug, Clone, PartialEq)]
pub struct PointDef {
    /// Track beam index.
    pub beam: usize,
    /// Span index among the judged spans (the span of `s0-mid` is 0).
    pub span: usize,
    /// Span index in the track tables (approach spans included).
    pub track_span: usize,
    /// Name, unique per beam (e.g. `s0-mid`).
    pub name: String,
    /// Position along the track, m.
    pub x_m: f64,
    /// Length of its span, m.
    pub span_length_m: f64,
    /// Role.
    pub role: PointRole,
}

/// The default points: each judged span's ends, quarter points and
/// mid-span, on every beam; plus the `[output]` points. `judged` are the
/// judged spans as indices of the track tables (the others are modelled
/// approach spans, which get no points); span indices and positions in
/// `[output]` refer to the judged spans.
pub fn observation_points(
    track: &TrackModes,
    out: &OutputSpec,
    v: &Validator<'_>,
    judged: std::ops::Range<usize>,
) -> Result<Vec<PointDef>, CaseError> {
    let mut pts = Vec::new();
    let offset = judged.start;
    let judged_ranges = |beam: usize| -> Vec<(f64, f64)> {
        let all = track.span_ranges(beam);
        all[judged.start.min(all.len())..judged.end.min(all.len())].to_vec()
    };
    if out.default_points {
        for beam in 0..track.n_beams() {
            for (span, (x0, x1)) in judged_ranges(beam).into_iter().enumerate() {
                let l = x1 - x0;
                for (f, role, label) in [
                    (0.0, PointRole::Start, "start"),
                    (0.25, PointRole::Quarter, "q1"),
                    (0.5, PointRole::Mid, "mid"),
                    (0.75, PointRole::ThreeQuarter, "q3"),
                    (1.0, PointRole::End, "end"),
                ] {
                    pts.push(PointDef {
                        beam,
                        span,
                        track_span: span + offset,
                        name: format!("s{span}-{label}"),
                        x_m: x0 + f * l,
                        span_length_m: l,
                        role,
                    });
                }
            }
        }
    }
    for (i, p) in out.points.iter().enumerate() {
        let path = format!("output.points[{i}]");
        if p.beam >= track.n_beams() {
            return Err(v.error(
                &format!("{path}.beam"),
                p.beam,
                format!("the bridge has {} track beam(s) (0-based)", track.n_beams()),
            ));
        }
        let ranges = judged_ranges(p.beam);
        let (span, x) = match (p.x_m, p.span, p.fraction) {
            (Some(x), _, _) => {
                let end = ranges.last().map_or(f64::NAN, |r| r.1);
                let span = track
                    .locate(p.beam, x)
                    .map(|l| l.span)
                    // The end of the last judged span is on the bridge even
                    // where an approach span starts there.
                    .map(|s| if x == end { s.min(judged.end - 1) } else { s })
                    .filter(|s| judged.contains(s))
                    .ok_or_else(|| {
                        v.error(
                            &format!("{path}.x_m"),
                            x,
                            format!(
                                "must lie on the bridge, between {} and {} m",
                                ranges[0].0,
                                ranges[ranges.len() - 1].1
                            ),
                        )
                    })?;
                (span - offset, x)
            }
            (None, Some(s), Some(f)) => {
                let (x0, x1) = *ranges.get(s).ok_or_else(|| {
                    v.error(
                        &format!("{path}.span"),
                        s,
                        format!("the bridge has {} span(s) (0-based)", ranges.len()),
                    )
                })?;
                (s, x0 + f * (x1 - x0))
            }
            _ => unreachable_point(),
        };
        let (x0, x1) = ranges[span];
        let name = p.name.clone().unwrap_or_else(|| format!("x{x:.3}"));
        if pts
            .iter()
            .any(|q: &PointDef| q.beam == p.beam && q.name == name)
        {
            return Err(v.error(
                &format!("{path}.name"),
                format!("\"{name}\""),
                "must be unique on its beam",
            ));
        }
        pts.push(PointDef {
            beam: p.beam,
            span,
            track_span: span + offset,
            name,
            x_m: x,
            span_length_m: x1 - x0,
            role: PointRole::User,
        });
    }
    Ok(pts)
}

// `OutputSpec::validate` has already rejected any other combination.
fn unreachable_point() -> (usize, f64) {
    (0, 0.0)
}

/// Histories at one observation point (per recorded step).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PointSeries {
    /// Vertical displacement of the shear centre, m.
    pub disp_vertical_m: Vec<f64>,
    /// Lateral displacement, m.
    pub disp_lateral_m: Vec<f64>,
    /// Torsion angle θ_x, rad.
    pub torsion_rad: Vec<f64>,
    /// Vertical bending rotation θ_y, rad (the beam-end rotation at ends).
    pub rotation_rad: Vec<f64>,
    /// Vertical velocity, m/s.
    pub vel_vertical_mps: Vec<f64>,
    /// Lateral velocity, m/s.
    pub vel_lateral_mps: Vec<f64>,
    /// Vertical acceleration, m/s².
    pub acc_vertical_mps2: Vec<f64>,
    /// Lateral acceleration, m/s².
    pub acc_lateral_mps2: Vec<f64>,
}

/// Which histories a [`Recorder`] keeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Histories {
    /// Every channel (the Python `run`, which returns them all).
    #[default]
    All,
    /// What the summary's indices read: the points' velocities and the
    /// cars' DOF histories, which no index reads, stay empty (a log still
    /// streams them, from each frame). `run`, `sweep` and `envelope`
    /// keep no more: a small run's recorder was a fifth of its process,
    /// half of it the first touch of the records' memory.
    ForIndices,
}

impl Histories {
    /// Room to reserve, samples, for a history that only [`Histories::All`]
    /// keeps: `capacity`, or none.
    fn optional_room(self, capacity: usize) -> usize {
        match self {
            Histories::All => capacity,
            Histories::ForIndices => 0,
        }
    }
}

impl PointSeries {
    /// Empty histories with room for `capacity` samples each (a run's
    /// histories are pushed every recorded step: no regrowth copies).
    pub fn with_capacity(capacity: usize) -> Self {
        Self::for_histories(capacity, Histories::All)
    }

    /// [`PointSeries::with_capacity`] for the histories `keep` keeps (the
    /// others get no room).
    pub fn for_histories(capacity: usize, keep: Histories) -> Self {
        let v = || Vec::with_capacity(capacity);
        let vel = || Vec::with_capacity(keep.optional_room(capacity));
        PointSeries {
            disp_vertical_m: v(),
            disp_lateral_m: v(),
            torsion_rad: v(),
            rotation_rad: v(),
            vel_vertical_mps: vel(),
            vel_lateral_mps: vel(),
            acc_vertical_mps2: v(),
            acc_lateral_mps2: v(),
        }
    }

    /// Every history with its name, in one order: the names are the MCAP
    /// fields and the Python `Point` arrays (docs/outputs.md, *One name per
    /// quantity*).
    pub fn named(&self) -> [(&'static str, &[f64]); 8] {
        [
            ("disp_vertical_m", &self.disp_vertical_m),
            ("disp_lateral_m", &self.disp_lateral_m),
            ("torsion_rad", &self.torsion_rad),
            ("rotation_rad", &self.rotation_rad),
            ("vel_vertical_mps", &self.vel_vertical_mps),
            ("vel_lateral_mps", &self.vel_lateral_mps),
            ("acc_vertical_mps2", &self.acc_vertical_mps2),
            ("acc_lateral_mps2", &self.acc_lateral_mps2),
        ]
    }
}

/// A point of a car body where accelerations are read.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyProbe {
    /// Name (`centre`, `above-<bogie>`).
    pub name: String,
    /// Rows of the point Jacobian (lateral, vertical) over the stacked DOFs
    /// (sparse: stacked index, weight).
    pub lateral: Vec<(usize, f64)>,
    /// Vertical row.
    pub vertical: Vec<(usize, f64)>,
}

/// What is recorded of one car.
#[derive(Debug, Clone, PartialEq)]
pub struct CarProbe {
    /// Car name (`car0`, …).
    pub name: String,
    /// DOF labels and their index in the stacked DOF vector.
    pub dofs: Vec<(String, usize)>,
    /// Body points.
    pub body_points: Vec<BodyProbe>,
    /// Tyres: name and contact index.
    pub tyres: Vec<(String, usize)>,
    /// Whether lateral body motion is represented at all.
    pub lateral_modelled: bool,
}

/// Histories of one car.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CarSeries {
    /// Car name.
    pub name: String,
    /// DOF names.
    pub dof_names: Vec<String>,
    /// DOF displacement histories (per DOF).
    pub dof_disp: Vec<Vec<f64>>,
    /// DOF acceleration histories (per DOF).
    pub dof_acc: Vec<Vec<f64>>,
    /// Body point names.
    pub body_point_names: Vec<String>,
    /// Lateral accelerations per body point, m/s².
    pub body_acc_lateral_mps2: Vec<Vec<f64>>,
    /// Vertical accelerations per body point, m/s².
    pub body_acc_vertical_mps2: Vec<Vec<f64>>,
    /// Tyre names.
    pub tyre_names: Vec<String>,
    /// Tyre forces, N (compression positive).
    pub tyre_force_n: Vec<Vec<f64>>,
    /// Whether lateral body motion is represented.
    pub lateral_modelled: bool,
}

/// The current recorded sample, for streaming sinks.
#[derive(Debug)]
pub struct Frame<'a> {
    /// Time, s.
    pub t_s: f64,
    /// Step index.
    pub step: usize,
    /// Train reference position, m.
    pub position_m: f64,
    /// Per point: [u_y, u_z, θ_x, θ_y, v_y, v_z, θ̇_x, a_y, a_z, θ̈_x].
    pub points: &'a [[f64; 10]],
    /// The raw solver state.
    pub view: &'a StepView<'a>,
    /// Per car, per body point: (a_y, a_z).
    pub body_acc: &'a [Vec<(f64, f64)>],
}

/// Receives every recorded sample (MCAP logging, progress).
pub trait FrameSink {
    /// Called once per recorded sample.
    fn frame(&mut self, frame: &Frame<'_>) -> Result<(), crate::Error>;
}

/// Turns solver states into histories.
pub struct Recorder {
    fields: Vec<Vec<PointFields>>,
    cars: Vec<CarProbe>,
    decimate: usize,
    keep: Histories,
    /// Recorded times, positions, speeds.
    pub time_s: Vec<f64>,
    /// Train reference positions.
    pub position_m: Vec<f64>,
    /// Speeds.
    pub speed_mps: Vec<f64>,
    /// Point histories.
    pub points: Vec<PointSeries>,
    /// Car histories.
    pub car_series: Vec<CarSeries>,
    cur_points: Vec<[f64; 10]>,
    cur_body: Vec<Vec<(f64, f64)>>,
}

impl Recorder {
    /// A recorder for `points` (fields tabulated from `track`) and `cars`,
    /// keeping every `decimate`-th step; `capacity` is the expected number of
    /// recorded samples.
    pub fn new(
        track: &TrackModes,
        points: &[PointDef],
        cars: Vec<CarProbe>,
        decimate: usize,
        capacity: usize,
    ) -> Self {
        Self::keeping(track, points, cars, decimate, capacity, Histories::All)
    }

    /// [`Recorder::new`] keeping the histories `keep`.
    pub fn keeping(
        track: &TrackModes,
        points: &[PointDef],
        cars: Vec<CarProbe>,
        decimate: usize,
        capacity: usize,
        keep: Histories,
    ) -> Self {
        let fields = points
            .iter()
            .map(|p| {
                track
                    .fields_in_span(p.beam, p.track_span, p.x_m)
                    .unwrap_or_else(|| vec![PointFields::default(); track.n_modes()])
            })
            .collect();
        let series = |n: usize| {
            (0..n)
                .map(|_| Vec::with_capacity(capacity))
                .collect::<Vec<_>>()
        };
        let dof_series = |n: usize| {
            (0..n)
                .map(|_| Vec::with_capacity(keep.optional_room(capacity)))
                .collect::<Vec<_>>()
        };
        let car_series = cars
            .iter()
            .map(|c| CarSeries {
                name: c.name.clone(),
                dof_names: c.dofs.iter().map(|d| d.0.clone()).collect(),
                dof_disp: dof_series(c.dofs.len()),
                dof_acc: dof_series(c.dofs.len()),
                body_point_names: c.body_points.iter().map(|b| b.name.clone()).collect(),
                body_acc_lateral_mps2: series(c.body_points.len()),
                body_acc_vertical_mps2: series(c.body_points.len()),
                tyre_names: c.tyres.iter().map(|t| t.0.clone()).collect(),
                tyre_force_n: series(c.tyres.len()),
                lateral_modelled: c.lateral_modelled,
            })
            .collect();
        let cur_body = cars
            .iter()
            .map(|c| vec![(0.0, 0.0); c.body_points.len()])
            .collect();
        Recorder {
            fields,
            decimate: decimate.max(1),
            keep,
            time_s: Vec::with_capacity(capacity),
            position_m: Vec::with_capacity(capacity),
            speed_mps: Vec::with_capacity(capacity),
            points: (0..points.len())
                .map(|_| PointSeries::for_histories(capacity, keep))
                .collect(),
            car_series,
            cur_points: vec![[0.0; 10]; points.len()],
            cur_body,
            cars,
        }
    }

    /// Records the state if its step is due; passes the sample to `sink`.
    pub fn observe(
        &mut self,
        view: &StepView<'_>,
        sink: Option<&mut dyn FrameSink>,
    ) -> Result<(), crate::Error> {
        if !view.step.is_multiple_of(self.decimate) {
            return Ok(());
        }
        self.time_s.push(view.t_s);
        self.position_m.push(view.position_m);
        self.speed_mps.push(view.speed_mps);
        // The ten readings of a point in one pass over the modes: ten
        // independent sums, each accumulated in mode order as a plain
        // `sum()` would (so the values are unchanged), but without the
        // latency of ten dependent chains run one after another.
        let zero: f64 = std::iter::empty::<f64>().sum();
        let all = self.keep == Histories::All;
        for (i, f) in self.fields.iter().enumerate() {
            let mut acc = [zero; 10];
            for (((pf, &q), &qd), &qdd) in f.iter().zip(view.q).zip(view.qd).zip(view.qdd) {
                acc[0] += pf.uy * q;
                acc[1] += pf.uz * q;
                acc[2] += pf.rx * q;
                acc[3] += pf.ry * q;
                acc[4] += pf.uy * qd;
                acc[5] += pf.uz * qd;
                acc[6] += pf.rx * qd;
                acc[7] += pf.uy * qdd;
                acc[8] += pf.uz * qdd;
                acc[9] += pf.rx * qdd;
            }
            let c = &mut self.cur_points[i];
            c[..10].copy_from_slice(&acc);
            let s = &mut self.points[i];
            s.disp_lateral_m.push(c[0]);
            s.disp_vertical_m.push(c[1]);
            s.torsion_rad.push(c[2]);
            s.rotation_rad.push(c[3]);
            if all {
                s.vel_lateral_mps.push(c[4]);
                s.vel_vertical_mps.push(c[5]);
            }
            s.acc_lateral_mps2.push(c[7]);
            s.acc_vertical_mps2.push(c[8]);
        }
        let row = |r: &[(usize, f64)], x: &[f64]| -> f64 { r.iter().map(|&(i, w)| w * x[i]).sum() };
        for (k, probe) in self.cars.iter().enumerate() {
            let s = &mut self.car_series[k];
            if all {
                for (j, (_, idx)) in probe.dofs.iter().enumerate() {
                    s.dof_disp[j].push(view.x[*idx]);
                    s.dof_acc[j].push(view.xdd[*idx]);
                }
            }
            for (j, b) in probe.body_points.iter().enumerate() {
                let ay = row(&b.lateral, view.xdd);
                let az = row(&b.vertical, view.xdd);
                self.cur_body[k][j] = (ay, az);
                s.body_acc_lateral_mps2[j].push(ay);
                s.body_acc_vertical_mps2[j].push(az);
            }
            for (j, (_, ci)) in probe.tyres.iter().enumerate() {
                s.tyre_force_n[j].push(view.contact_force_n[*ci]);
            }
        }
        if let Some(sink) = sink {
            sink.frame(&Frame {
                t_s: view.t_s,
                step: view.step,
                position_m: view.position_m,
                points: &self.cur_points,
                view,
                body_acc: &self.cur_body,
            })?;
        }
        Ok(())
    }

    /// The car probes.
    pub fn probes(&self) -> &[CarProbe] {
        &self.cars
    }
}
