//! A synthetic MCAP log with every topic type the solver writes, for the
//! reader tests, the write benchmark and for trying Foxglove before a real
//! run exists.
//!
//! **Synthetic, not a simulation**: two simply supported 22 m spans under the
//! quasi-static deflection of moving axle loads (Euler–Bernoulli influence
//! line, e.g. Timoshenko & Young, *Theory of Structures*) plus a decaying
//! first-mode oscillation; car DOFs and tyre forces are sums of sinusoids.
//! Shapes and magnitudes look like real output (mm deflections, kN tyre
//! forces); the values mean nothing physically.

use std::f64::consts::PI;
use std::path::Path;

use super::run_log::{index_kinds, index_rows};
use crate::indices::limits::{IndexKind, Limits};
use crate::io::OutputError;
use crate::io::foxglove::{BeamGeometry, CarGeometry, CarPose, SceneBuilder, SceneStyle};
use crate::io::mcap::{
    INDICES_TOPIC, LogOptions, LogSummary, McapLog, SCENE_TOPIC, Throttle, body_topic,
    bridge_topic, ns_to_s, step_time_ns, tyres_topic,
};
use crate::io::schema::{
    BodyDof, BridgePointSample, bridge_point_layout, tyre_forces_layout, vehicle_body_layout,
};

/// What the example contains and how it is written.
#[derive(Debug, Clone, PartialEq)]
pub struct ExampleOptions {
    /// Simulated duration, s (default 2).
    pub duration_s: f64,
    /// Output rate of the time histories, Hz (default 1000).
    pub rate_hz: f64,
    /// Rate of `/scene`, Hz of simulation time (default 30).
    pub scene_rate_hz: f64,
    /// Number of cars (default 2).
    pub cars: usize,
    /// File options.
    pub log: LogOptions,
}

impl Default for ExampleOptions {
    fn default() -> Self {
        ExampleOptions {
            duration_s: 2.0,
            rate_hz: 1000.0,
            scene_rate_hz: 30.0,
            cars: 2,
            log: LogOptions::default(),
        }
    }
}

impl ExampleOptions {
    /// Step of the time histories, ns.
    pub fn dt_ns(&self) -> u64 {
        (1e9 / self.rate_hz).round() as u64
    }

    /// Number of samples per time-history topic (t = 0 to the duration).
    pub fn steps(&self) -> u64 {
        (self.duration_s * self.rate_hz).round() as u64 + 1
    }
}

/// Span, m.
const SPAN_M: f64 = 22.0;
/// Height of the running surface above ground, m.
const DECK_Z_M: f64 = 10.0;
/// Bending stiffness of a 0.85 m × 1.5 m C50 PC beam: 34.5 GPa × 0.239 m⁴.
const EI_NM2: f64 = 34.5e9 * 0.85 * 1.5 * 1.5 * 1.5 / 12.0;
/// Axle load, N (a 40 t car on four axles).
const AXLE_N: f64 = 98_100.0;
/// Car body length, width, height, m.
const CAR_SIZE_M: [f64; 3] = [14.8, 2.98, 3.5];
/// Axle positions relative to the car centre, m.
const AXLES_M: [f64; 4] = [-5.75, -4.25, 4.25, 5.75];
/// Train speed, m/s (60 km/h).
const SPEED_M_PER_S: f64 = 60.0 / 3.6;
/// Centre of the first car at t = 0, m.
const X0_M: f64 = 8.0;
/// Bridge points: (beam index, point name, position along the beam, m).
const POINTS: [(usize, &str, f64); 3] = [(0, "quarter", 5.5), (0, "mid", 11.0), (1, "mid", 11.0)];
/// Body and bogie DOFs of one car (seed 002's 15-DOF vehicle layout).
const BODIES: [&str; 3] = ["body", "bogie1", "bogie2"];
const MOTIONS: [(&str, bool); 5] = [
    ("y", false),
    ("z", false),
    ("roll", true),
    ("pitch", true),
    ("yaw", true),
];

/// Static deflection (down positive) at `x` of a simply supported span
/// under a unit load at `a`: `b x (L² − b² − x²) / (6 L EI)` for `x ≤ a`,
/// `b = L − a`, mirrored for `x > a`.
fn influence(x: f64, a: f64) -> f64 {
    if !(0.0..=SPAN_M).contains(&a) {
        return 0.0;
    }
    let (x, a) = if x <= a {
        (x, a)
    } else {
        (SPAN_M - x, SPAN_M - a)
    };
    let b = SPAN_M - a;
    b * x * (SPAN_M * SPAN_M - b * b - x * x) / (6.0 * SPAN_M * EI_NM2)
}

/// Vertical displacement (up positive) of beam `beam` at `x`, time `t`.
fn deflection(beam: usize, x: f64, t: f64, cars: usize) -> f64 {
    let mut w = 0.0;
    let start = beam as f64 * SPAN_M;
    for car in 0..cars {
        let centre = X0_M - car as f64 * (CAR_SIZE_M[0] + 0.7) + SPEED_M_PER_S * t;
        for axle in AXLES_M {
            w += AXLE_N * influence(x, centre + axle - start);
        }
    }
    // First bending mode ringing (3.6 Hz, 2 % damping, 4 % of the static).
    let ring = 0.04 * (-0.02 * 2.0 * PI * 3.6 * t).exp() * (2.0 * PI * 3.6 * t).sin();
    -w * (1.0 + ring) - ring * 2e-4 * (PI * x / SPAN_M).sin()
}

/// Sample of bridge point `p` at `t`; rates by central differences.
fn bridge_sample(p: usize, t: f64, cars: usize) -> BridgePointSample {
    let (beam, _, x) = POINTS[p];
    let h = 1e-4;
    let w = |t: f64| deflection(beam, x, t, cars);
    let w_at = |xx: f64| deflection(beam, xx, t, cars);
    let (wm, w0, wp) = (w(t - h), w(t), w(t + h));
    let torsion = |t: f64| 1.5e-4 * (2.0 * PI * 5.1 * t).sin() * (PI * x / SPAN_M).sin();
    let (rm, r0, rp) = (torsion(t - h), torsion(t), torsion(t + h));
    BridgePointSample {
        disp_lateral_m: 0.08 * w0,
        disp_vertical_m: w0,
        torsion_rad: r0,
        // Bending rotation dw/dx of the example's influence-line response.
        rotation_rad: (w_at(x + h) - w_at(x - h)) / (2.0 * h),
        vel_lateral_mps: 0.08 * (wp - wm) / (2.0 * h),
        vel_vertical_mps: (wp - wm) / (2.0 * h),
        vel_torsion_radps: (rp - rm) / (2.0 * h),
        acc_lateral_mps2: 0.08 * (wp - 2.0 * w0 + wm) / (h * h),
        acc_vertical_mps2: (wp - 2.0 * w0 + wm) / (h * h),
        acc_torsion_radps2: (rp - 2.0 * r0 + rm) / (h * h),
    }
}

/// Car DOFs `[u.., v.., a..]` at `t`: one sinusoid per DOF.
fn body_values(car: usize, t: f64, out: &mut [f64]) {
    let n = BODIES.len() * MOTIONS.len();
    for k in 0..n {
        let amp = if MOTIONS[k % MOTIONS.len()].1 {
            2e-3
        } else {
            4e-3
        } / (1.0 + (k / 5) as f64);
        let omega = 2.0 * PI * (0.9 + 0.37 * k as f64);
        let phase = 0.5 * car as f64 + 0.3 * k as f64;
        let s = (omega * t + phase).sin();
        out[k] = amp * s;
        out[n + k] = amp * omega * (omega * t + phase).cos();
        out[2 * n + k] = -amp * omega * omega * s;
    }
}

fn tyre_names() -> Vec<String> {
    let mut names = Vec::new();
    for bogie in ["b1", "b2"] {
        for kind in ["run", "guide"] {
            for corner in ["fl", "fr", "rl", "rr"] {
                names.push(format!("{kind}_{bogie}_{corner}"));
            }
        }
        for side in ["l", "r"] {
            names.push(format!("stab_{bogie}_{side}"));
        }
    }
    names
}

/// Tyre forces at `t`: static preload plus a dynamic part, N.
fn tyre_values(car: usize, t: f64, names: &[String], out: &mut [f64]) {
    for (k, (name, f)) in names.iter().zip(out.iter_mut()).enumerate() {
        let preload = if name.starts_with("run") {
            AXLE_N / 2.0
        } else if name.starts_with("guide") {
            25_000.0
        } else {
            20_000.0
        };
        let omega = 2.0 * PI * (1.3 + 0.21 * k as f64);
        *f = preload * (1.0 + 0.06 * (omega * t + car as f64).sin());
    }
}

/// Writes the synthetic example to `path`; see the [module docs](self).
pub fn write_example(
    path: impl AsRef<Path>,
    options: &ExampleOptions,
) -> Result<LogSummary, OutputError> {
    let path = path.as_ref();
    let finite_positive = |x: f64| x.is_finite() && x > 0.0;
    if !(finite_positive(options.duration_s)
        && finite_positive(options.rate_hz)
        && finite_positive(options.scene_rate_hz)
        && options.cars > 0)
    {
        return Err(OutputError::Mismatch {
            path: path.display().to_string(),
            what: "example options".into(),
            expected: "positive duration, rates and number of cars".into(),
            got: format!("{options:?}"),
        });
    }
    let mut log = McapLog::create(path, &options.log)?;

    let point_layout = bridge_point_layout();
    let mut point_channels = Vec::new();
    for (beam, name, _) in POINTS {
        let topic = bridge_topic(&format!("beam{}", beam + 1), name);
        point_channels.push(log.add_flat_channel(&topic, &point_layout)?);
    }
    let dofs: Vec<BodyDof> = BODIES
        .iter()
        .flat_map(|b| {
            MOTIONS.iter().map(move |(m, rot)| {
                let name = format!("{b}_{m}");
                if *rot {
                    BodyDof::rotation(&name)
                } else {
                    BodyDof::translation(&name)
                }
            })
        })
        .collect();
    let body_layout = vehicle_body_layout(&dofs, &[]);
    let names = tyre_names();
    let name_refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let tyre_layout = tyre_forces_layout(&name_refs);
    let mut car_channels = Vec::new();
    for car in 0..options.cars {
        let id = format!("car{}", car + 1);
        let body = log.add_flat_channel(&body_topic(&id), &body_layout)?;
        let tyres = log.add_flat_channel(&tyres_topic(&id), &tyre_layout)?;
        car_channels.push((body, tyres));
    }
    let scene_channel = log.add_scene_channel(SCENE_TOPIC)?;
    let indices_channel = log.add_indices_channel(INDICES_TOPIC, &index_kinds(false))?;

    let nodes_per_beam = 23;
    let beams: Vec<BeamGeometry> = (0..2)
        .map(|b| BeamGeometry {
            id: format!("beam{}", b + 1),
            nodes_m: (0..nodes_per_beam)
                .map(|i| {
                    let x = b as f64 * SPAN_M + SPAN_M * i as f64 / (nodes_per_beam - 1) as f64;
                    [x, 0.0, DECK_Z_M]
                })
                .collect(),
            width_m: 0.85,
        })
        .collect();
    let car_geometry: Vec<CarGeometry> = (0..options.cars)
        .map(|c| CarGeometry {
            id: format!("car{}", c + 1),
            size_m: CAR_SIZE_M,
        })
        .collect();
    let mut scene = SceneBuilder::new(SceneStyle::default(), beams.clone(), &car_geometry);
    let mut scene_clock = Throttle::hz(options.scene_rate_hz);
    let mut node_disp = vec![[0.0; 3]; nodes_per_beam];

    let n_body = body_layout.len();
    let mut body = vec![0.0; n_body];
    let mut tyres = vec![0.0; names.len()];
    let mut max_defl = [0.0f64; POINTS.len()];
    let mut max_body_az = 0.0f64;
    let mut min_run = f64::INFINITY;
    let dt_ns = options.dt_ns();
    let body_z = 1; // index of body_z among the DOFs
    let mut t_ns = 0;
    for step in 0..options.steps() {
        t_ns = step_time_ns(step, dt_ns);
        let t = ns_to_s(t_ns);
        for (p, ch) in point_channels.iter().enumerate() {
            let s = bridge_sample(p, t, options.cars);
            max_defl[p] = max_defl[p].max(-s.disp_vertical_m);
            log.write_values(ch, t_ns, &s.values())?;
        }
        for (car, (body_ch, tyre_ch)) in car_channels.iter().enumerate() {
            body_values(car, t, &mut body);
            max_body_az = max_body_az.max(body[2 * n_body / 3 + body_z].abs());
            log.write_values(body_ch, t_ns, &body)?;
            tyre_values(car, t, &names, &mut tyres);
            for (n, f) in names.iter().zip(&tyres) {
                if n.starts_with("run") {
                    min_run = min_run.min(*f);
                }
            }
            log.write_values(tyre_ch, t_ns, &tyres)?;
        }
        if scene_clock.due(t_ns) {
            for (b, geometry) in beams.iter().enumerate() {
                for (d, node) in node_disp.iter_mut().zip(&geometry.nodes_m) {
                    let w = deflection(b, node[0] - b as f64 * SPAN_M, t, options.cars);
                    *d = [0.0, 0.08 * w, w];
                }
                scene.set_beam(b, &node_disp)?;
            }
            for car in 0..options.cars {
                body_values(car, t, &mut body);
                let x = X0_M - car as f64 * (CAR_SIZE_M[0] + 0.7) + SPEED_M_PER_S * t;
                scene.set_car(
                    car,
                    &CarPose {
                        position_m: [x, 0.0, DECK_Z_M + 1.2 + CAR_SIZE_M[2] / 2.0],
                        heading_rad: 0.0,
                        displacement_m: [0.0, body[0], body[1]],
                        rotation_rad: [body[2], body[3], body[4]],
                    },
                )?;
            }
            log.write(&scene_channel, t_ns, scene.frame(t_ns))?;
        }
    }
    // The summary as the indices layer judges it (default limits).
    let limits = Limits::defaults();
    let mut rows: Vec<_> = POINTS
        .iter()
        .zip(max_defl)
        .map(|((beam, name, _), w)| {
            let at = format!("span{}.{name}", beam + 1);
            limits.judge(IndexKind::BridgeVerticalDeflection, at, w, Some(SPAN_M))
        })
        .collect();
    rows.push(limits.judge(
        IndexKind::BodyVerticalAcceleration,
        "car1.centre",
        max_body_az,
        None,
    ));
    rows.push(limits.judge(IndexKind::ImpactCoefficient, "span1.mid", 1.04, None));
    // Synthetic: the drop of the smallest running-tyre force below its
    // static share, standing in for ΔP/P.
    let reduction = 1.0 - min_run / (AXLE_N / 2.0);
    rows.push(limits.judge(
        IndexKind::WheelLoadReductionRate,
        "car1.b1",
        reduction,
        None,
    ));
    log.write_indices(&indices_channel, t_ns, index_rows(&rows))?;

    let case_text = format!(
        "title = \"synthetic MCAP example (not a simulation)\"\n\n[example]\nduration_s = {:?}\nrate_hz = {:?}\nscene_rate_hz = {:?}\ncars = {}\nspan_m = {SPAN_M:?}\nspeed_kmh = 60.0\n",
        options.duration_s, options.rate_hz, options.scene_rate_hz, options.cars
    );
    let tree: toml::Table = toml::from_str(&case_text)
        .map_err(|e| OutputError::write(path.display(), "example case", e))?;
    let hash = crate::case::hash_table(&tree);
    log.write_case("synthetic-example", &tree, &case_text, &hash)?;
    log.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn influence_line_matches_the_midspan_closed_form() {
        // Reference: P L³ / (48 EI) at midspan for a load at midspan, and
        // Maxwell–Betti reciprocity w(x; a) = w(a; x).
        let mid = influence(SPAN_M / 2.0, SPAN_M / 2.0);
        let reference = SPAN_M.powi(3) / (48.0 * EI_NM2);
        assert!((mid - reference).abs() <= 1e-14 * reference);
        let (x, a) = (3.0, 15.0);
        assert!((influence(x, a) - influence(a, x)).abs() <= 1e-14 * influence(x, a));
        assert_eq!(influence(5.0, -1.0), 0.0);
    }

    #[test]
    fn example_counts_match_the_options() {
        let dir = tempfile::tempdir().unwrap();
        let options = ExampleOptions {
            duration_s: 0.2,
            ..ExampleOptions::default()
        };
        let s = write_example(dir.path().join("e.mcap"), &options).unwrap();
        let steps = options.steps();
        assert_eq!(steps, 201);
        assert_eq!(s.messages_per_topic["/bridge/beam1/mid"], steps);
        assert_eq!(s.messages_per_topic["/vehicle/car2/tyres"], steps);
        assert_eq!(s.messages_per_topic["/indices"], 1);
        // 30 Hz over 0..=200 ms: t = 0, 34, 67, 100, 134, 167, 200 ms.
        assert_eq!(s.messages_per_topic["/scene"], 7);
        let total: u64 = s.messages_per_topic.values().sum();
        assert_eq!(s.message_count, total);
        assert_eq!(total, 3 * steps + 4 * steps + 7 + 1);
    }
}
