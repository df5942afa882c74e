//! Streams a run into an MCAP file for Foxglove: bridge points, car DOFs
//! and body-point accelerations, tyre forces, the train's motion, the 3D
//! scene with a frame per car, and at the end the warnings and the indices.

use crate::case::solver::Fidelity;
use crate::case::vehicle::DofName;
use crate::indices::limits::{IndexKind, IndexValue};
use crate::io::OutputError;
use crate::io::foxglove::{
    BeamGeometry, CarGeometry, CarPose, FrameTransform, FrameTransforms, GroundGeometry, Log,
    LogLevel as FoxgloveLogLevel, PierLine, SceneBuilder, SceneStyle, Time,
};
use crate::io::mcap::{
    ChannelHandle, INDICES_METADATA, INDICES_TOPIC, LOG_TOPIC, LogOptions, LogSummary, McapLog,
    SCENE_TOPIC, TF_TOPIC, TRAIN_TOPIC, Throttle, body_topic, bridge_topic, tyres_topic,
};
use crate::io::schema::{
    BodyDof, IndexRow, bridge_point_layout, train_layout, tyre_forces_layout, vehicle_body_layout,
};
use crate::simulate::prepare::Prepared;
use crate::simulate::record::{CarProbe, Frame, FrameSink};
use crate::simulate::summary::Summary;
use crate::simulate::vehicles::static_states;
use std::path::Path;

/// How much a run log holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LogLevel {
    /// Only the case (metadata and TOML attachment) and `/indices`.
    Summary,
    /// Also every time history and the `/scene`.
    Full,
}

/// Options of a run log.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunLogOptions {
    /// What to write.
    pub level: LogLevel,
    /// Rate of the time-history messages, Hz of simulation time (default
    /// 200; every recorded sample when higher than the recording rate).
    pub history_rate_hz: f64,
    /// Rate of `/scene`, Hz (default 30).
    pub scene_rate_hz: f64,
}

impl Default for RunLogOptions {
    fn default() -> Self {
        RunLogOptions {
            level: LogLevel::Full,
            history_rate_hz: 200.0,
            scene_rate_hz: 30.0,
        }
    }
}

struct CarChannels {
    body: ChannelHandle,
    tyres: ChannelHandle,
    dofs: Vec<usize>,
    tyre_contacts: Vec<usize>,
    /// Stacked indices of y, z, roll, pitch, yaw of the car body (if any).
    pose: [Option<usize>; 5],
    /// The same DOFs in the car's static equilibrium (the run's initial
    /// state): the scene draws the motion from it, not the static sag.
    rest: [f64; 5],
    offset_m: f64,
    /// Largest |x| of the car's other bodies (its bogies), m: where the
    /// scene reads the beam's slope under the car in a curve (0: none).
    bogie_x_m: f64,
}

/// The `/scene` channel, its builder, the `/tf` channel and their rate.
struct SceneChannels {
    scene: ChannelHandle,
    builder: SceneBuilder,
    tf: ChannelHandle,
    transforms: FrameTransforms,
    throttle: Throttle,
}

/// A [`FrameSink`] writing an MCAP file.
pub struct RunLog {
    log: McapLog,
    level: LogLevel,
    points: Vec<ChannelHandle>,
    cars: Vec<CarChannels>,
    train: Option<ChannelHandle>,
    indices: ChannelHandle,
    warnings: ChannelHandle,
    label: String,
    scene: Option<SceneChannels>,
    history: Throttle,
    /// Per scene beam: per node, per mode, (u_x, u_y, u_z).
    beam_shapes: Vec<Vec<Vec<[f64; 3]>>>,
    beam_disp: Vec<Vec<[f64; 3]>>,
    values: Vec<f64>,
    beam_y_m: f64,
    beam_z_m: f64,
    /// The alignment of the beam the cars ride (a curved bridge).
    car_line: Option<crate::alignment::Alignment>,
    /// Scene beam the cars ride and the track coordinate of each of its
    /// nodes (a curved bridge: the scene draws the cars on the magnified
    /// beam, [`RunLog::curved_car_pose`]).
    car_beam: Option<(usize, Vec<f64>)>,
    last_t_ns: u64,
}

/// Width of a pier column as drawn, m (a schematic: the line thickness).
const PIER_DRAWN_WIDTH_M: f64 = 1.5;

/// Height of the box drawn for a car body, m: it stands on the running
/// surface (a schematic; the real body straddles the beam).
const CAR_BOX_HEIGHT_M: f64 = 3.0;

fn t_ns(t_s: f64) -> u64 {
    (t_s * 1e9).round().max(0.0) as u64
}

impl RunLog {
    /// Creates the log for a prepared case whose recorder uses `probes`.
    pub fn create(
        path: &Path,
        p: &Prepared,
        probes: &[CarProbe],
        opts: &RunLogOptions,
    ) -> Result<RunLog, crate::Error> {
        let mut log = McapLog::create(path, &LogOptions::default())?;
        let case = &p.case;
        log.write_case(
            case.label(),
            case.tree(),
            &case.to_toml(),
            &case.input_hash(),
        )?;
        let indices = log.add_indices_channel(INDICES_TOPIC, &index_kinds(p.curve.is_some()))?;
        let warnings = log.add_log_channel(LOG_TOPIC)?;
        let mut train = None;
        let mut points = Vec::new();
        let mut cars = Vec::new();
        let mut scene = None;
        let mut beam_shapes: Vec<Vec<Vec<[f64; 3]>>> = Vec::new();
        // Where the cars ride in the scene: on the beam's running surface,
        // or on a rigid track along y = 0 with its running surface at z = 0.
        let (beam_y_m, beam_z_m) = match &p.bridge {
            Some(b) => {
                let g = &b.track_beams[p.section.beam];
                (g.y_m, g.z_axis_m + g.running_surface_height_m)
            }
            None => (0.0, 0.0),
        };
        let car_line = p
            .bridge
            .as_ref()
            .and_then(|b| b.track_beams[p.section.beam].alignment.clone());
        let multibody = matches!(p.fidelity, Fidelity::Multibody | Fidelity::Decoupled);
        if opts.level == LogLevel::Full {
            // Every multibody run starts from each car's static equilibrium.
            let rest_states = if multibody {
                static_states(&p.train)?
            } else {
                Vec::new()
            };
            train = Some(log.add_flat_channel(TRAIN_TOPIC, &train_layout())?);
            let layout = bridge_point_layout();
            for pt in &p.points {
                points.push(
                    log.add_flat_channel(&bridge_topic(&pt.beam.to_string(), &pt.name), &layout)?,
                );
            }
            let mut stacked = 0;
            for (k, probe) in probes.iter().enumerate() {
                let dofs: Vec<BodyDof> = probe
                    .dofs
                    .iter()
                    .map(|(n, _)| {
                        let rot = [".roll", ".pitch", ".yaw"].iter().any(|s| n.ends_with(s));
                        let name = n.replace(['.', '@', '-'], "_");
                        if rot {
                            BodyDof::rotation(&name)
                        } else {
                            BodyDof::translation(&name)
                        }
                    })
                    .collect();
                let body_points: Vec<&str> =
                    probe.body_points.iter().map(|b| b.name.as_str()).collect();
                let body = log.add_flat_channel(
                    &body_topic(&probe.name),
                    &vehicle_body_layout(&dofs, &body_points),
                )?;
                let names: Vec<String> = probe
                    .tyres
                    .iter()
                    .map(|t| t.0.replace(['.', '-'], "_"))
                    .collect();
                let refs: Vec<&str> = names.iter().map(String::as_str).collect();
                let tyres =
                    log.add_flat_channel(&tyres_topic(&probe.name), &tyre_forces_layout(&refs))?;
                let mut pose = [None; 5];
                let mut rest = [0.0; 5];
                let mut offset_m = 0.0;
                let mut bogie_x_m = 0.0f64;
                if multibody
                    && let (Some(car), Some(x_rest)) = (p.train.cars.get(k), rest_states.get(k))
                {
                    let m = &car.model;
                    let body = &m.bodies[m.car_body];
                    for (slot, c) in [
                        DofName::Y,
                        DofName::Z,
                        DofName::Roll,
                        DofName::Pitch,
                        DofName::Yaw,
                    ]
                    .into_iter()
                    .enumerate()
                    {
                        if let Some(i) = m.dof_index(&body.name, c) {
                            pose[slot] = Some(stacked + i);
                            rest[slot] = x_rest[i];
                        }
                    }
                    offset_m = car.offset_m;
                    bogie_x_m = m
                        .bodies
                        .iter()
                        .enumerate()
                        .filter(|(i, _)| *i != m.car_body)
                        .map(|(_, b)| b.cg_m[0].abs())
                        .fold(0.0, f64::max);
                    stacked += m.n_dofs();
                } else if let Some(car) = p.train.cars.get(k) {
                    offset_m = car.offset_m;
                }
                cars.push(CarChannels {
                    body,
                    tyres,
                    dofs: probe.dofs.iter().map(|d| d.1).collect(),
                    tyre_contacts: probe.tyres.iter().map(|t| t.1).collect(),
                    pose,
                    rest,
                    offset_m,
                    bogie_x_m,
                });
            }
            // Scene: every track beam as a line along its running surface
            // (the axis nodes lifted by the running-surface height), a rigid
            // track as one straight line at z = 0; the cars stand on it.
            let mut beams = Vec::new();
            if p.bridge.is_none() {
                let (x0, x1) = p.bridge_x_m;
                beams.push(BeamGeometry {
                    id: "0".into(),
                    nodes_m: vec![[x0, 0.0, 0.0], [x1, 0.0, 0.0]],
                    width_m: 2.0 * p.section.half_width_m,
                });
                beam_shapes.push(vec![Vec::new(), Vec::new()]);
            }
            let track_beams = p
                .bridge
                .iter()
                .flat_map(|m| m.track_beams.iter().map(move |g| (m, g)));
            for (b, (bridge, g)) in track_beams.enumerate() {
                let nodes: Vec<usize> = g
                    .spans
                    .iter()
                    .flat_map(|s| s.nodes.iter().copied())
                    .collect();
                let xyz: Vec<[f64; 3]> = nodes
                    .iter()
                    .map(|&n| {
                        let v = bridge.model.nodes[n];
                        [v.x, v.y, v.z + g.running_surface_height_m]
                    })
                    .collect();
                beam_shapes.push(
                    nodes
                        .iter()
                        .map(|&n| {
                            (0..p.modal.n_modes())
                                .map(|j| {
                                    let s = &p.modal.shapes;
                                    [s[(6 * n, j)], s[(6 * n + 1, j)], s[(6 * n + 2, j)]]
                                })
                                .collect()
                        })
                        .collect(),
                );
                beams.push(BeamGeometry {
                    id: format!("{b}"),
                    nodes_m: xyz,
                    width_m: 2.0 * g.half_width_m,
                });
            }
            let car_geoms: Vec<CarGeometry> = p
                .train
                .cars
                .iter()
                .enumerate()
                .map(|(k, c)| CarGeometry {
                    id: format!("car{k}"),
                    size_m: [c.model.length_m * 0.95, 2.9, CAR_BOX_HEIGHT_M],
                })
                .collect();
            // Piers from their foot to the bearing seats, at rest; the
            // ground under the modelled spans at the lowest pier foot (z = 0
            // without piers), widened by 10 m on each side.
            let mut pier_lines = Vec::new();
            let mut ground = None;
            if let Some(b) = &p.bridge {
                for pier in &b.piers {
                    let foot = b.model.nodes[pier.base_node];
                    pier_lines.push(PierLine {
                        base_m: [foot.x, foot.y, foot.z],
                        top_m: [foot.x, foot.y, b.z_seat_m],
                        width_m: PIER_DRAWN_WIDTH_M,
                    });
                }
                let z = b
                    .piers
                    .iter()
                    .map(|pier| b.model.nodes[pier.base_node].z)
                    .fold(0.0_f64, f64::min);
                let (x0, x1) = b
                    .support_x_m
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, c), &x| {
                        (a.min(x), c.max(x))
                    });
                if x0 < x1 {
                    let half = b
                        .track_beams
                        .iter()
                        .map(|g| g.y_m.abs() + g.half_width_m)
                        .fold(0.0_f64, f64::max);
                    ground = Some(GroundGeometry {
                        x_m: [x0 - 10.0, x1 + 10.0],
                        width_m: 2.0 * half + 20.0,
                        z_m: z,
                    });
                }
            }
            let transforms = FrameTransforms {
                transforms: car_geoms
                    .iter()
                    .map(|c| FrameTransform {
                        timestamp: Time::default(),
                        parent_frame_id: SceneStyle::default().frame_id,
                        child_frame_id: c.id.clone(),
                        translation: Default::default(),
                        rotation: Default::default(),
                    })
                    .collect(),
            };
            scene = Some(SceneChannels {
                scene: log.add_scene_channel(SCENE_TOPIC)?,
                builder: SceneBuilder::new(SceneStyle::default(), beams, &car_geoms)
                    .with_surroundings(&pier_lines, ground),
                tf: log.add_transforms_channel(TF_TOPIC)?,
                transforms,
                throttle: Throttle::hz(opts.scene_rate_hz),
            });
        }
        let beam_disp = beam_shapes
            .iter()
            .map(|b| vec![[0.0; 3]; b.len()])
            .collect();
        let car_beam = match (&p.bridge, &car_line) {
            (Some(b), Some(_)) => b.track_beams.get(p.section.beam).map(|g| {
                let stations = g.spans.iter().flat_map(|s| s.stations_m.iter().copied());
                (p.section.beam, stations.collect())
            }),
            _ => None,
        };
        Ok(RunLog {
            log,
            level: opts.level,
            points,
            cars,
            train,
            indices,
            warnings,
            label: case.label().to_string(),
            scene,
            history: Throttle::hz(opts.history_rate_hz),
            beam_shapes,
            beam_disp,
            values: Vec::with_capacity(64),
            beam_y_m,
            beam_z_m,
            car_line,
            car_beam,
            last_t_ns: 0,
        })
    }

    /// Writes the warnings (`/log`), `/indices` and the `indices`
    /// metadata, and closes the file (atomically renamed into place).
    ///
    /// The metadata comes after the last message: a metadata record closes
    /// the open chunk, and written first it closed one holding only the
    /// schema and channel records of a summary-only log without warnings
    /// (a chunk without messages, hence without a message index).
    pub fn finish(mut self, summary: &Summary) -> Result<LogSummary, OutputError> {
        let t = self.last_t_ns;
        for w in &summary.warnings {
            let msg = Log {
                timestamp: Time::from_ns(t),
                level: FoxgloveLogLevel::Warning,
                message: w.clone(),
                name: "monorail-vbi".into(),
                file: self.label.clone(),
                line: 0,
            };
            self.log.write(&self.warnings, t, &msg)?;
        }
        let rows = index_rows(&summary.indices);
        let metadata = indices_metadata(&rows);
        self.log.write_indices(&self.indices, t, rows)?;
        self.log.metadata(INDICES_METADATA, &metadata)?;
        self.log.finish()
    }
}

impl FrameSink for RunLog {
    fn frame(&mut self, f: &Frame<'_>) -> Result<(), crate::Error> {
        let t = t_ns(f.t_s);
        self.last_t_ns = t;
        if self.level == LogLevel::Summary {
            return Ok(());
        }
        if self.history.due(t) {
            if let Some(ch) = &self.train {
                self.log
                    .write_values(ch, t, &[f.position_m, f.view.speed_mps])?;
            }
            for (ch, v) in self.points.iter().zip(f.points) {
                // [u_y, u_z, θ_x, θ_y, v_y, v_z, θ̇_x, a_y, a_z, θ̈_x]: the
                // layout's order.
                self.log.write_values(ch, t, v)?;
            }
            for (k, c) in self.cars.iter().enumerate() {
                self.values.clear();
                self.values.extend(c.dofs.iter().map(|&i| f.view.x[i]));
                self.values.extend(c.dofs.iter().map(|&i| f.view.xd[i]));
                self.values.extend(c.dofs.iter().map(|&i| f.view.xdd[i]));
                if let Some(points) = f.body_acc.get(k) {
                    for &(ay, az) in points {
                        self.values.extend([az, ay]);
                    }
                }
                self.log.write_values(&c.body, t, &self.values)?;
                self.values.clear();
                self.values
                    .extend(c.tyre_contacts.iter().map(|&i| f.view.contact_force_n[i]));
                self.log.write_values(&c.tyres, t, &self.values)?;
            }
        }
        if let Some(sc) = self.scene.as_mut()
            && sc.throttle.due(t)
        {
            let builder = &mut sc.builder;
            for (b, shapes) in self.beam_shapes.iter().enumerate() {
                let disp = &mut self.beam_disp[b];
                for (node, modes) in shapes.iter().enumerate() {
                    let mut d = [0.0; 3];
                    for (phi, q) in modes.iter().zip(f.view.q) {
                        d[0] += phi[0] * q;
                        d[1] += phi[1] * q;
                        d[2] += phi[2] * q;
                    }
                    disp[node] = d;
                }
                builder.set_beam(b, disp)?;
            }
            for (k, c) in self.cars.iter().enumerate() {
                // Motion from the static equilibrium: it holds the beam's
                // deflection under the car, drawn magnified like the beam.
                let get = |s: usize| c.pose[s].map(|i| f.view.x[i] - c.rest[s]).unwrap_or(0.0);
                let s = f.position_m - c.offset_m;
                let z = self.beam_z_m + 0.5 * CAR_BOX_HEIGHT_M;
                // In a curve the box stands on its beam's alignment at the
                // car's track coordinate, turned to its heading (cant not
                // drawn).
                let (position_m, heading_rad) = match &self.car_line {
                    None => ([s, self.beam_y_m, z], 0.0),
                    Some(line) => {
                        let o = line.frame(s).origin_m;
                        ([o[0], o[1], z], line.heading_rad(s))
                    }
                };
                let mut pose = CarPose {
                    position_m,
                    heading_rad,
                    displacement_m: [0.0, get(0), get(1)],
                    rotation_rad: [get(2), get(3), get(4)],
                };
                if let Some((b, stations)) = &self.car_beam {
                    curved_car_pose(&mut pose, &self.beam_disp[*b], stations, s, c.bogie_x_m);
                }
                builder.set_car(k, &pose)?;
            }
            let stamp = Time::from_ns(t);
            for (k, tf) in sc.transforms.transforms.iter_mut().enumerate() {
                if let Some(pose) = builder.car_pose(k) {
                    tf.timestamp = stamp;
                    tf.translation = pose.position;
                    tf.rotation = pose.orientation;
                }
            }
            let msg = builder.frame(t);
            self.log.write(&sc.scene, t, msg)?;
            self.log.write(&sc.tf, t, &sc.transforms)?;
        }
        Ok(())
    }
}

/// The beam's displacement (global x, y, z) at track coordinate `s_m` by
/// linear interpolation between its nodes (`stations` ascending, one per
/// node); zero off the beam.
fn beam_displacement_at(disp: &[[f64; 3]], stations: &[f64], s_m: f64) -> [f64; 3] {
    let n = stations.len().min(disp.len());
    if n < 2 || !(stations[0]..=stations[n - 1]).contains(&s_m) {
        return [0.0; 3];
    }
    let i = stations[..n].partition_point(|&x| x <= s_m).clamp(1, n - 1);
    let (s0, s1) = (stations[i - 1], stations[i]);
    let f = if s1 > s0 { (s_m - s0) / (s1 - s0) } else { 0.0 };
    std::array::from_fn(|c| disp[i - 1][c] + f * (disp[i][c] - disp[i - 1][c]))
}

/// A car's drawn pose in a curve: its motion relative to the beam true to
/// scale on the beam's motion magnified like the drawn beam. `pose` holds
/// the car's motion from rest (displacement in its heading frame, roll,
/// pitch, yaw), which [`SceneBuilder::set_car`] magnifies; it is replaced
/// by w + (u − w)/scale, w the beam under the car (the chord between its
/// displacements at the bogies, ±`bogie_x_m`: its middle for the
/// translations, its slope for pitch and yaw; the beam's torsion is not
/// drawn, so roll is the car's own). In a
/// curve the quasi-static sway and roll of the cars under the curving load
/// are centimetres and degrees: magnified 200 times they would put the box
/// metres off the drawn beam. Straight runs keep the magnified motion
/// (their drawing and MCAP bytes unchanged).
fn curved_car_pose(
    pose: &mut CarPose,
    disp: &[[f64; 3]],
    stations: &[f64],
    s_m: f64,
    bogie_x_m: f64,
) {
    let style = SceneStyle::default();
    let (ds, rs) = (style.deflection_scale, style.rotation_scale);
    let (sin, cos) = pose.heading_rad.sin_cos();
    // A global displacement in the car's heading frame (lateral, vertical).
    let local = |w: [f64; 3]| (-sin * w[0] + cos * w[1], w[2]);
    // The beam's chord between the bogies: its middle (the box centre
    // over it) and its pitch (about y, nose down > 0) and yaw. The box, a
    // rigid chord, then meets the drawn (magnified, curved) beam at both
    // bogies; without bogies, the beam at the centre.
    let ((wy, wz), pitch, yaw) = if bogie_x_m > 0.0 {
        let (yf, zf) = local(beam_displacement_at(disp, stations, s_m + bogie_x_m));
        let (yr, zr) = local(beam_displacement_at(disp, stations, s_m - bogie_x_m));
        let l = 2.0 * bogie_x_m;
        (
            (0.5 * (yf + yr), 0.5 * (zf + zr)),
            -(zf - zr) / l,
            (yf - yr) / l,
        )
    } else {
        (local(beam_displacement_at(disp, stations, s_m)), 0.0, 0.0)
    };
    let d = &mut pose.displacement_m;
    d[1] = wy + (d[1] - wy) / ds;
    d[2] = wz + (d[2] - wz) / ds;
    let r = &mut pose.rotation_rad;
    r[0] /= rs;
    r[1] = pitch + (r[1] - pitch) / rs;
    r[2] = yaw + (r[2] - yaw) / rs;
}

/// Every index kind a run can write, by name: the values `/indices`
/// allows for `kind` (the curve kinds only in a run on a curved alignment,
/// so that a straight run's schema is unchanged by them).
pub(crate) fn index_kinds(curved: bool) -> Vec<serde_json::Value> {
    IndexKind::of_run(curved)
        .filter_map(|k| serde_json::to_value(k).ok())
        .collect()
}

/// The `indices` metadata record: `n_fail`, and per index
/// `<name>/<kind>` → the row as JSON (the `/indices` row), so that the
/// verdict is in the file's summary section, readable before playback.
pub(crate) fn indices_metadata(
    rows: &[IndexRow<'_, IndexKind>],
) -> std::collections::BTreeMap<String, String> {
    let mut out = std::collections::BTreeMap::new();
    let n_fail = rows.iter().filter(|r| r.pass == Some(false)).count();
    out.insert("n_fail".to_string(), n_fail.to_string());
    for r in rows {
        let kind = serde_json::to_value(r.kind)
            .ok()
            .and_then(|v| v.as_str().map(str::to_string))
            .unwrap_or_default();
        let row = serde_json::to_string(r).unwrap_or_default();
        out.insert(format!("{}/{kind}", r.name), row);
    }
    out
}

/// The rows of the `/indices` message: the summary's indices as judged.
pub(crate) fn index_rows(rows: &[IndexValue]) -> Vec<IndexRow<'_, IndexKind>> {
    rows.iter()
        .map(|r| IndexRow {
            name: &r.name,
            kind: r.kind,
            value: r.value,
            unit: r.unit,
            limit: r.limit,
            utilisation: r.utilisation,
            pass: r.pass,
            grade: r.grade,
            source: &r.source,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::schema::{IndicesMessage, indices_schema};

    #[test]
    fn indices_message_leaves_out_absent_and_non_finite_numbers() {
        let limits = crate::indices::limits::Limits::defaults();
        let rows = [
            limits.judge(
                IndexKind::BridgeVerticalDeflection,
                "span1.mid",
                0.03,
                Some(22.0),
            ),
            limits.judge(IndexKind::ImpactCoefficient, "span1.mid", f64::NAN, None),
        ];
        let v = serde_json::to_value(IndicesMessage::new(2.0, index_rows(&rows))).unwrap();
        // 30 mm > L/800 = 27.5 mm: one failure.
        assert_eq!(v["n_fail"], 1);
        assert_eq!(v["indices"][0]["kind"], "bridge_vertical_deflection");
        assert_eq!(v["indices"][0]["pass"], false);
        let second = v["indices"][1].as_object().unwrap();
        for key in ["value", "limit", "utilisation", "pass"] {
            assert!(!second.contains_key(key), "{key} should be left out");
        }
        let kinds = &indices_schema(&index_kinds(true))["properties"]["indices"]["items"]["properties"]
            ["kind"]["enum"];
        assert_eq!(kinds.as_array().unwrap().len(), IndexKind::ALL.len());
        let straight = &indices_schema(&index_kinds(false))["properties"]["indices"]["items"]["properties"]
            ["kind"]["enum"];
        assert_eq!(
            straight.as_array().unwrap().len(),
            IndexKind::ALL.len() - IndexKind::CURVE.len()
        );
    }
}
