//! Curved track beams (`[bridge.curve]`, `fe::bridge` on a plan
//! alignment) against independent references.
//!
//! - A curve of radius 10⁶ m is the straight beam: the benchmark's
//!   frequencies and its moving-force response within 1e-4.
//! - Out-of-plane (vertical bending–torsion) modes of a circular arc with
//!   fork supports: the closed form of the coupled equations derived below,
//!   within 1 % for subtended angles up to 60°, converging with the mesh.
//!
//! Closed form (Euler–Bernoulli bending, Saint-Venant torsion, no warping;
//! e.g. Ojalvo, Newman & Zorowski 1962 without warping). On an arc of
//! radius R and arc length L, with vertical deflection w(s) and twist β(s)
//! about the tangent, the strains are the change of bending curvature
//! χ = w″ − β/R and the twist rate τ = β′ + w′/R (a rigid rotation of the
//! arc about a diameter, w = αR sin(s/R), β = −α sin(s/R), gives χ = τ = 0:
//! that fixes the signs). With U = ½∫(EI χ² + GJ τ²) ds and
//! T = ½∫(m ẇ² + I_m β̇²) ds, fork supports (w = β = 0, M = EIχ = 0 at both
//! ends) admit w = W sin λs, β = B sin λs, λ = nπ/L exactly, and the
//! energies give the 2 × 2 problem
//!
//! | EIλ⁴ + GJλ²/R²     (EI + GJ)λ²/R |       | m  0  |
//! | (EI + GJ)λ²/R      EI/R² + GJλ²  | = ω²  | 0  I_m|,
//!
//! two branches per n (bending- and torsion-dominated).

use monorail_vbi_core::internals::case::overrides::parse_value;
use monorail_vbi_core::internals::fe::{
    BeamProperties, Group, MassMatrix, ModelBuilder, SectionProperties, Vec3,
};
use monorail_vbi_core::internals::modal::eigen;
use monorail_vbi_verification::ss_beam::CASE as BENCH;
use monorail_vbi_verification::{assert_rel, case_path, load_case, modes_of};
use std::f64::consts::{PI, TAU};

fn f(v: f64) -> toml::Value {
    toml::Value::Float(v)
}

#[test]
fn a_very_large_radius_gives_the_straight_benchmark_frequencies() {
    // Heading change over the 22 m span: 2.2e-5 rad, so the chords and the
    // local frames differ from the straight beam by ~1e-10; 1e-4 is the
    // brief's tolerance.
    let (_, straight) = modes_of(&load_case(BENCH, &[]));
    let (bridge, curved) = modes_of(&load_case(BENCH, &[("bridge.curve.radius_m", f(1e6))]));
    // The mesh really follows the curve: mid-span node off the x axis by
    // the sagitta-like offset y = x²/(2R) ≈ 6e-5 m.
    let g = &bridge.track_beams[0];
    assert!(g.alignment.is_some());
    let mid = g.spans[0].nodes[g.spans[0].nodes.len() / 2];
    let y = bridge.model.nodes[mid].y;
    assert!((y - 11.0f64.powi(2) / 2e6).abs() < 1e-8, "{y}");
    assert_eq!(straight.n_modes(), curved.n_modes());
    for (a, b) in straight.modes.iter().zip(&curved.modes) {
        assert_rel(
            &format!("mode {} [Hz]", a.index),
            b.frequency_hz,
            a.frequency_hz,
            1e-4,
        );
    }
}

#[test]
fn a_very_large_radius_gives_the_straight_moving_force_response() {
    use monorail_vbi_core::internals::app::job::run_case;
    use monorail_vbi_core::internals::case::Case;
    let case = |sets: &[(&str, &str)]| {
        Case::from_file(case_path("benchmarks/moving-force-ss-beam.toml"))
            .unwrap()
            .with_overrides(sets.iter().map(|(k, v)| (*k, parse_value(v))))
            .unwrap()
    };
    let a = run_case(&case(&[]), None).unwrap().result;
    let b = run_case(&case(&[("bridge.curve.radius_m", "1e6")]), None)
        .unwrap()
        .result;
    let i = a.points.iter().position(|q| q.name == "s0-mid").unwrap();
    let (wa, wb) = (
        &a.point_series[i].disp_vertical_m,
        &b.point_series[i].disp_vertical_m,
    );
    assert_eq!(wa.len(), wb.len());
    let peak = wa.iter().fold(0.0f64, |m, w| m.max(w.abs()));
    assert!(peak > 1e-4, "{peak}");
    let worst = wa
        .iter()
        .zip(wb)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(worst <= 1e-4 * peak, "{worst} vs peak {peak}");
}

/// The section of the eigen-solver tests (a 22 m-class box), no shear
/// deformation and no rotary inertia of bending (the closed form's beam);
/// torsional inertia I_m kept.
fn arc_props() -> BeamProperties {
    let s = SectionProperties {
        area_m2: 0.825,
        i_y_m4: 0.2016,
        i_z_m4: 0.0692,
        torsion_constant_m4: 0.1486,
        shear_area_y_m2: 0.325,
        shear_area_z_m2: 0.5,
        width_m: None,
        height_m: None,
        top_above_axis_m: None,
        bottom_below_axis_m: None,
    };
    let mut p = BeamProperties::new(34.5e9, 14.4e9, 2500.0, s, 2062.5, None);
    p.rotary_y_kg_m = 0.0;
    p.rotary_z_kg_m = 0.0;
    p
}

/// Lowest out-of-plane frequencies (Hz) of an arc of length `l`, angle
/// `phi`, `n` chord elements, fork supports; in-plane DOFs (u_x, u_y, θ_z)
/// held, which is exact for a plane structure (the two families decouple).
fn fe_arc(l: f64, phi: f64, n: usize) -> Vec<f64> {
    let r = l / phi;
    let p = arc_props();
    let mut mb = ModelBuilder::new();
    let nodes: Vec<usize> = (0..=n)
        .map(|i| {
            let th = phi * i as f64 / n as f64;
            mb.add_node(Vec3::new(r * th.sin(), r * (1.0 - th.cos()), 0.0))
        })
        .collect();
    for w in nodes.windows(2) {
        mb.add_beam(
            monorail_vbi_core::internals::fe::NodeRef::at(w[0]),
            monorail_vbi_core::internals::fe::NodeRef::at(w[1]),
            p,
            false,
            MassMatrix::Consistent,
            Group::Other,
        )
        .unwrap();
    }
    for &k in &nodes {
        for d in [0, 1, 5] {
            mb.fix(k, d).unwrap();
        }
    }
    for (k, th) in [(nodes[0], 0.0f64), (nodes[n], phi)] {
        mb.fix(k, 2).unwrap();
        // Fork: no twist about the arc tangent (cos θ, sin θ, 0).
        mb.add_constraint(vec![(6 * k + 3, th.cos()), (6 * k + 4, th.sin())]);
    }
    let model = mb.build().unwrap();
    let modes = eigen::dense_modes(&model.k, &model.m).unwrap();
    modes.eigenvalues.iter().map(|x| x.sqrt() / TAU).collect()
}

/// Closed-form out-of-plane spectrum (Hz), both branches of n = 1..=nmax,
/// ascending.
fn exact_arc(l: f64, phi: f64, nmax: usize) -> Vec<f64> {
    let p = arc_props();
    let r = l / phi;
    let ei = p.youngs_modulus_pa * p.section.i_y_m4;
    let gj = p.shear_modulus_pa * p.section.torsion_constant_m4;
    let (m, im) = (p.mass_per_length_kg_per_m, p.polar_mass_moment_kg_m);
    let mut out = Vec::new();
    for n in 1..=nmax {
        let lam = n as f64 * PI / l;
        let k11 = ei * lam.powi(4) + gj * lam * lam / (r * r);
        let k12 = (ei + gj) * lam * lam / r;
        let k22 = ei / (r * r) + gj * lam * lam;
        // det(K − x M) = 0: m I_m x² − (k11 I_m + k22 m) x + k11 k22 − k12² = 0.
        let a = m * im;
        let b = -(k11 * im + k22 * m);
        let c = k11 * k22 - k12 * k12;
        let d = (b * b - 4.0 * a * c).sqrt();
        out.push(((-b - d) / (2.0 * a)).sqrt() / TAU);
        out.push(((-b + d) / (2.0 * a)).sqrt() / TAU);
    }
    out.sort_by(f64::total_cmp);
    out
}

#[test]
fn curved_arc_out_of_plane_modes_match_the_coupled_bending_torsion_closed_form() {
    // 30 m of arc at 15°, 30° and 60°; the lowest 4 modes (bending- and
    // torsion-dominated) within 1 % on 64 chord elements, the error
    // shrinking by refinement (16 → 32 → 64 elements, chords converge as
    // h²). Measured errors are printed with --nocapture.
    let l = 30.0;
    for deg in [15.0f64, 30.0, 60.0] {
        let phi = deg.to_radians();
        let exact = exact_arc(l, phi, 20);
        // The curvature matters: the first mode differs from the straight
        // beam's by more than the tolerance at 30° and beyond.
        let straight = (PI / l).powi(2)
            * (arc_props().youngs_modulus_pa * arc_props().section.i_y_m4
                / arc_props().mass_per_length_kg_per_m)
                .sqrt()
            / TAU;
        if deg >= 30.0 {
            assert!((exact[0] / straight - 1.0).abs() > 0.01, "{deg}°");
        }
        let mut prev = f64::INFINITY;
        for n in [16, 32, 64] {
            let fe = fe_arc(l, phi, n);
            let err = (0..4)
                .map(|j| (fe[j] / exact[j] - 1.0).abs())
                .fold(0.0, f64::max);
            println!("{deg}° arc, {n} elements: worst error of 4 modes {err:.2e}");
            assert!(err < prev, "{deg}°, {n} elements: {err} not below {prev}");
            prev = err;
        }
        assert!(prev < 0.01, "{deg}°: {prev}");
        for j in 0..4 {
            assert_rel(
                &format!("{deg}° arc, mode {} [Hz]", j + 1),
                fe_arc(l, phi, 64)[j],
                exact[j],
                0.01,
            );
        }
    }
}

#[test]
fn the_shipped_curved_case_is_the_straight_24m_viaduct_as_the_radius_grows() {
    // cases/chongqing-curved-24m.toml at R = 10⁶ m against the straight
    // Chongqing viaduct with the same 24 m spans: the same modes (1e-4);
    // at its own R = 300 m it builds, every track-beam node on its radius
    // (R ∓ 1.85 m from the centre (0, R) over the judged spans), and its
    // first modes move by less than a few per cent (a gentle curve).
    let straight = load_case(
        "chongqing-pc-22m.toml",
        &[(
            "bridge.spans_m",
            toml::Value::Array(vec![f(24.0), f(24.0), f(24.0)]),
        )],
    );
    let (_, s) = modes_of(&straight);
    let (_, c) = modes_of(&load_case(
        "chongqing-curved-24m.toml",
        &[("bridge.curve.radius_m", f(1e6))],
    ));
    for (a, b) in s.modes.iter().zip(&c.modes).take(40) {
        assert_rel(
            &format!("mode {} [Hz]", a.index),
            b.frequency_hz,
            a.frequency_hz,
            1e-4,
        );
    }
    let (bridge, curved) = modes_of(&load_case("chongqing-curved-24m.toml", &[]));
    let r = 300.0;
    for (g, radius) in bridge.track_beams.iter().zip([r - 1.85, r + 1.85]) {
        // Judged spans: 1..=3 (one approach span per end).
        for sp in &g.spans[1..4] {
            for &n in &sp.nodes {
                let v = bridge.model.nodes[n];
                let d = (v.x * v.x + (v.y - r).powi(2)).sqrt();
                assert!((d - radius).abs() < 1e-9, "{d} vs {radius}");
            }
        }
    }
    for (a, b) in s.modes.iter().zip(&curved.modes).take(5) {
        assert_rel(
            &format!("R = 300 m, mode {} [Hz]", a.index),
            b.frequency_hz,
            a.frequency_hz,
            0.05,
        );
    }
}

#[test]
fn the_curved_case_is_roughened_as_the_straight_one() {
    // Seed 000's curve-radius study runs on the curved case, its speed and
    // load studies on the straight one: both must see the same track, seed
    // 001's reading of AAR 6 (on the running surfaces only, guide and
    // stabilizing faces smooth; docs/validation.md "Where the AAR profile
    // acts on Chongqing"). The whole `[irregularity]` tables are compared, so
    // a change to either case's roughness fails here until the other follows.
    let read = |rel: &str| -> toml::Table {
        std::fs::read_to_string(case_path(rel))
            .unwrap()
            .parse()
            .unwrap()
    };
    let (straight, curved) = (
        read("chongqing-pc-22m.toml"),
        read("chongqing-curved-24m.toml"),
    );
    let rough = curved.get("irregularity").expect("a rough curved case");
    assert_eq!(Some(rough), straight.get("irregularity"));
    assert_eq!(
        rough.get("paths"),
        Some(&toml::Value::Array(vec![
            "running_left".into(),
            "running_right".into()
        ]))
    );
}

#[test]
fn a_car_standing_in_the_curve_conserves_energy() {
    // Conservation law, as for the straight viaduct
    // (coupled_cases::multibody_train_standing_on_the_fe_bridge_conserves_energy):
    // undamped car and bridge released from a perturbed state on the judged
    // spans of the curved case (R = 300 m; the contacts read the
    // rotated, canted mode tables): T + U − F·u constant within 1e-6 of the
    // kinetic-energy scale (average-acceleration Newmark conserves it).
    let (worst, scale) =
        crate::coupled_cases::standing_car_energy_drift("chongqing-curved-24m.toml", 40.0);
    assert!(scale > 0.0);
    assert!(
        worst / scale < 1e-6,
        "energy drift {worst} J on a kinetic scale {scale} J"
    );
}

#[test]
fn in_plane_modes_of_a_ring_match_the_inextensional_closed_form() {
    // Independent calculation for in-plane bending of a curved beam: the
    // free circular ring, whose flexural modes (inextensional, Hoppe 1871;
    // Blevins, Formulas for Natural Frequency and Mode Shape, Table 9-1)
    // are ω_k = k(k² − 1)/√(k² + 1) · √(EI_z/(m R⁴)), k = 2, 3, …, each a
    // degenerate pair. R = 30 m with the box (radius of gyration 0.29 m):
    // extensibility shifts them by ~(r/R)² ≈ 1e-4. 120 chord elements,
    // out-of-plane DOFs held (the families decouple), the three in-plane
    // rigid motions skipped. Tolerance 1 % for k = 2..4.
    let (r, n) = (30.0, 120);
    let p = arc_props();
    let mut mb = ModelBuilder::new();
    let nodes: Vec<usize> = (0..n)
        .map(|i| {
            let th = TAU * i as f64 / n as f64;
            mb.add_node(Vec3::new(r * th.cos(), r * th.sin(), 0.0))
        })
        .collect();
    for i in 0..n {
        mb.add_beam(
            monorail_vbi_core::internals::fe::NodeRef::at(nodes[i]),
            monorail_vbi_core::internals::fe::NodeRef::at(nodes[(i + 1) % n]),
            p,
            false,
            MassMatrix::Consistent,
            Group::Other,
        )
        .unwrap();
    }
    for &k in &nodes {
        for d in [2, 3, 4] {
            mb.fix(k, d).unwrap();
        }
    }
    let model = mb.build().unwrap();
    let modes = eigen::dense_modes(&model.k, &model.m).unwrap();
    let fe: Vec<f64> = modes.eigenvalues[3..]
        .iter()
        .map(|x| x.sqrt() / TAU)
        .collect();
    // The three rigid motions are (numerically) zero.
    let f_rigid = modes.eigenvalues[2].abs().sqrt() / TAU;
    let scale =
        (p.youngs_modulus_pa * p.section.i_z_m4 / (p.mass_per_length_kg_per_m * r.powi(4))).sqrt();
    assert!(f_rigid < 1e-3 * scale, "{f_rigid}");
    for (j, k) in [2.0f64, 3.0, 4.0].into_iter().enumerate() {
        let exact = k * (k * k - 1.0) / (k * k + 1.0).sqrt() * scale / TAU;
        for m in [2 * j, 2 * j + 1] {
            println!("ring k = {k}: {} Hz vs {exact} Hz", fe[m]);
            assert_rel(&format!("ring k = {k} [Hz]"), fe[m], exact, 0.01);
        }
    }
}

#[test]
fn seed_000_studies_run_seed_000_s_car() {
    // Seed 000's three studies (speed, load, curve radius) are one paper's
    // and use its 18-DOF car; the curved case ships seed 001's 15-DOF car,
    // so its grid names the car as the straight grids do. A grid that drops
    // the axis or names another car fails here.
    for grid in ["seed000-speed", "seed000-load", "seed000-curve-radius"] {
        let text = std::fs::read_to_string(case_path(&format!("studies/{grid}.toml"))).unwrap();
        let table: toml::Table = text.parse().unwrap();
        let car = table
            .get("axes")
            .and_then(|a| a.get("train"))
            .and_then(|t| t.get("vehicle_file"))
            .and_then(|v| v.as_array())
            .cloned();
        assert_eq!(
            car,
            Some(vec!["vehicles/seed000_double_axle_18dof.toml".into()]),
            "{grid}"
        );
    }
}
