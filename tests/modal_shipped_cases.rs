//! The shipped bridge cases: identities of the modal basis (mass and
//! stiffness orthogonality), sparse against dense eigensolver, determinism,
//! the model's mass by hand, the JSON contract, and the modes of the
//! structures the seed papers model (without the modelled approach spans)
//! beside their tables (target ±10 %, docs/validation.md).

use monorail_vbi_core::internals::case::build;
use monorail_vbi_core::internals::fe::BridgeModel;
use monorail_vbi_core::internals::modal::{
    self, BeamPhase, Direction, ModalBasis, ModeKind, eigen,
};
use monorail_vbi_verification::{assert_rel, load_case, modes_of, rel_diff};

const CHONGQING: &str = "chongqing-pc-22m.toml";
const WUHU: &str = "wuhu-composite-28.71m.toml";

/// The override that removes the modelled approach spans: the structure
/// the seed paper models (seed 001: the three spans on four piers; seed
/// 003: the span on its two piers).
fn paper_structure() -> [(&'static str, toml::Value); 1] {
    [("bridge.approach.spans_per_end", toml::Value::Integer(0))]
}

/// max |ΦᵀMΦ − I| and max |ΦᵀKΦ − Λ| / λ_max, from element matrices on the
/// full DOFs (an assembly path independent of the free-DOF K and M).
fn orthogonality(bridge: &BridgeModel, basis: &ModalBasis) -> (f64, f64) {
    let m = &bridge.model;
    let n = basis.n_modes();
    let shapes: Vec<Vec<f64>> = (0..n).map(|j| basis.shape(j)).collect();
    let lmax = basis.omega_rad_s.iter().fold(0.0f64, |a, w| a.max(w * w));
    // ΦᵀMΦ element by element (FeModel::mass_gram: the sums of mass_inner,
    // independent of the assembled M the eigensolver used); ΦᵀKΦ on the
    // free DOFs with the assembled K, one mat-vec per mode.
    let gram = m.mass_gram(&shapes);
    let nf = m.dofs.n_free();
    let mut free = vec![vec![0.0; nf]; n];
    let mut k_free = vec![vec![0.0; nf]; n];
    for j in 0..n {
        m.dofs.free_values(&shapes[j], &mut free[j]);
        monorail_vbi_core::internals::fe::sparse::mat_vec(&m.k, &free[j], &mut k_free[j]);
    }
    let (mut em, mut ek) = (0.0f64, 0.0f64);
    for j in 0..n {
        for i in 0..n {
            let e = if i == j { 1.0 } else { 0.0 };
            em = em.max((gram[(i, j)] - e).abs());
            let kij: f64 = free[i].iter().zip(&k_free[j]).map(|(a, b)| a * b).sum();
            let l = if i == j {
                basis.omega_rad_s[j].powi(2)
            } else {
                0.0
            };
            ek = ek.max((kij - l).abs() / lmax);
        }
    }
    (em, ek)
}

#[test]
fn chongqing_modes_are_mass_and_stiffness_orthonormal() {
    let (bridge, basis) = modes_of(&load_case(CHONGQING, &[]));
    assert_eq!(basis.n_modes(), 200);
    let (em, ek) = orthogonality(&bridge, &basis);
    assert!(em < 1e-8, "|ΦᵀMΦ − I| = {em:.2e}");
    assert!(ek < 1e-8, "|ΦᵀKΦ − Λ|/λmax = {ek:.2e}");
    for m in &basis.modes {
        assert!(
            m.residual < 1e-8,
            "mode {}: residual {:.2e}",
            m.index,
            m.residual
        );
    }
}

#[test]
fn wuhu_modes_are_mass_orthonormal() {
    let (bridge, basis) = modes_of(&load_case(WUHU, &[]));
    assert_eq!(basis.n_modes(), 320);
    let (em, ek) = orthogonality(&bridge, &basis);
    assert!(em < 1e-8 && ek < 1e-8, "{em:.2e} {ek:.2e}");
}

#[test]
fn chongqing_total_mass_by_hand() {
    // Beams 2 x 5 x 22 m x 0.825 m² x 2600 (three judged spans and one
    // approach span at each end); diaphragms, solid where they fill the
    // 0.45 m x 1.0 m void: 10 x 0.45 x 2600 x (3 x 0.25 + 2 x 0.78);
    // piers 4 x 7 m x 1.7² x 2500; caps 4 x 31 875 kg.
    let hand = 2.0 * 5.0 * 22.0 * 0.825 * 2600.0
        + 10.0 * 0.45 * 2600.0 * (3.0 * 0.25 + 2.0 * 0.78)
        + 4.0 * 7.0 * 1.7 * 1.7 * 2500.0
        + 4.0 * 31875.0;
    let (bridge, basis) = modes_of(&load_case(CHONGQING, &[]));
    assert_rel("model mass [kg]", bridge.total_mass_kg(), hand, 1e-12);
    assert_rel(
        "rigid-translation mass [kg]",
        basis.total_mass_kg,
        hand,
        1e-10,
    );
    // Effective masses never exceed the total, and accumulate.
    for m in &basis.modes {
        for d in 0..3 {
            assert!(m.cumulative_mass_fraction[d] <= 1.0 + 1e-12);
        }
    }
}

#[test]
fn sparse_solver_matches_the_dense_reference_on_a_coarse_bridge() {
    // Coarse mesh (≈ 1000 DOFs): the dense generalized eigenproblem as
    // reference, in its shift-inverted form (Cholesky of K − σM, all of
    // L⁻¹ M L⁻ᵀ): the low modes are its largest eigenvalues, accurate to
    // rounding, where the direct form L⁻¹ K L⁻ᵀ (M = L Lᵀ) loses
    // ε λ_max/λ to the short stiff diaphragm segments (5e-9 on mode 2).
    let case = load_case(
        CHONGQING,
        &[("bridge.element_length_m", toml::Value::Float(2.75))],
    );
    let (bridge, basis) = modes_of(&case);
    let dense = eigen::dense_shift_invert(
        &bridge.model.k,
        &bridge.model.m,
        basis.n_modes(),
        eigen::DEFAULT_SHIFT,
    )
    .unwrap();
    for (j, w) in basis.omega_rad_s.iter().enumerate() {
        let d = dense.eigenvalues[j];
        assert!(
            rel_diff(w * w, d) < 1e-9,
            "mode {}: {} vs dense {d}",
            j + 1,
            w * w
        );
    }
}

#[test]
fn many_modes_of_a_small_model_match_the_dense_reference() {
    // The Wuhu span alone (656 free DOFs): 160 modes (Krylov–Schur; before
    // the inverse-iteration refinement mode 2 came out with a residual of
    // 1.2e-5 and the case was refused) and 400 (more than half the model:
    // the dense path; faer's Krylov–Schur panicked there). Reference: the
    // dense shift-inverted eigenproblem; every residual below the 1e-6
    // acceptance limit.
    for n in [160, 400] {
        let mut sets = paper_structure().to_vec();
        sets.push(("modal.n_modes", toml::Value::Integer(n)));
        let (bridge, basis) = modes_of(&load_case(WUHU, &sets));
        assert_eq!(basis.n_modes(), n as usize);
        let dense = eigen::dense_shift_invert(
            &bridge.model.k,
            &bridge.model.m,
            basis.n_modes(),
            eigen::DEFAULT_SHIFT,
        )
        .unwrap();
        for (j, w) in basis.omega_rad_s.iter().enumerate() {
            let d = dense.eigenvalues[j];
            assert!(
                rel_diff(w * w, d) < 1e-9,
                "{n} modes, mode {}: {} vs dense {d}",
                j + 1,
                w * w
            );
        }
        assert!(basis.modes.iter().all(|m| m.residual < 1e-6));
    }
}

#[test]
fn results_are_bit_identical_run_to_run() {
    let case = load_case(WUHU, &[]);
    let (_, a) = modes_of(&case);
    let (_, b) = modes_of(&case);
    assert_eq!(a.frequencies_hz, b.frequencies_hz);
    assert_eq!(a.shapes, b.shapes);
}

#[test]
fn cut_off_frequency_keeps_only_the_modes_below_it() {
    let case = load_case(
        WUHU,
        &[
            ("modal.n_modes", toml::Value::Integer(30)),
            ("modal.cutoff_hz", toml::Value::Float(6.0)),
        ],
    );
    let (_, basis) = modes_of(&case);
    assert!(basis.n_modes() >= 3 && basis.frequencies_hz.iter().all(|f| *f <= 6.0));
    assert!(
        basis.warnings.iter().any(|w| w.contains("cutoff_hz")),
        "{:?}",
        basis.warnings
    );
    // Cut-off alone: every mode below it, the next one above it.
    let only = load_case(WUHU, &[]).with_overrides([("modal.cutoff_hz", toml::Value::Float(15.0))]);
    let only = only.unwrap();
    let mut spec = only.spec().clone();
    spec.modal.n_modes = None;
    let v = only.validator();
    let bridge = build::bridge_model(&spec, &v).unwrap();
    let basis = build::modal_basis(&bridge, &spec, &v).unwrap();
    let all = eigen::dense_modes(&bridge.model.k, &bridge.model.m).unwrap();
    let below = all
        .eigenvalues
        .iter()
        .filter(|l| l.sqrt() / std::f64::consts::TAU <= 15.0)
        .count();
    assert_eq!(basis.n_modes(), below);
}

fn first(basis: &ModalBasis, pred: impl Fn(&modal::ModeInfo) -> bool) -> f64 {
    basis
        .modes
        .iter()
        .find(|m| pred(m))
        .map(|m| m.frequency_hz)
        .unwrap_or(f64::NAN)
}

#[test]
fn chongqing_modes_beside_seed_001_table_3() {
    // Seed 001 Table 3 (ANSYS SOLID73 model of the three spans on four
    // piers): 3.07 Hz pier lateral (mode 1), 3.69 Hz first track-beam
    // lateral, 4.50 Hz piers longitudinal with the beams "floating", 6.42 Hz
    // first track-beam vertical. Target ±10 % (dynamic moduli; the pier-
    // lateral group 10–12 is out of it, docs/validation.md).
    let (_, b) = modes_of(&load_case(CHONGQING, &paper_structure()));
    let lateral_first = b.frequencies_hz[0];
    assert!(
        b.modes[0].effective_mass_fraction[1] > 0.4,
        "mode 1 is the lateral sway"
    );
    assert_rel("first lateral (pier) mode [Hz]", lateral_first, 3.07, 0.10);
    let beam_lateral = first(&b, |m| {
        m.class.kind == ModeKind::LateralBending && m.class.beam_phase == Some(BeamPhase::AntiPhase)
    });
    assert_rel("track-beam lateral bending [Hz]", beam_lateral, 3.69, 0.10);
    let longitudinal = first(&b, |m| {
        m.class.kind == ModeKind::Pier && m.class.direction == Direction::Longitudinal
    });
    assert_rel("piers longitudinal [Hz]", longitudinal, 4.50, 0.10);
    let vertical = first(&b, |m| {
        m.class.kind == ModeKind::VerticalBending && m.class.beam_phase == Some(BeamPhase::InPhase)
    });
    assert_rel("track-beam vertical bending [Hz]", vertical, 6.42, 0.10);
}

/// Correlation of the vertical displacements of the two track beams' axis
/// nodes in the full-DOF shape `phi`: +1 in phase, −1 in anti-phase.
fn vertical_correlation(bridge: &BridgeModel, phi: &[f64]) -> f64 {
    let nodes = |b: usize| -> Vec<usize> {
        bridge.track_beams[b]
            .spans
            .iter()
            .flat_map(|s| s.nodes.iter().copied())
            .collect()
    };
    let (a, c) = (nodes(0), nodes(1));
    let (mut s01, mut s00, mut s11) = (0.0, 0.0, 0.0);
    for (i, j) in a.iter().zip(&c) {
        let (x, y) = (phi[6 * i + 2], phi[6 * j + 2]);
        s01 += x * y;
        s00 += x * x;
        s11 += y * y;
    }
    s01 / (s00 * s11).sqrt().max(f64::MIN_POSITIVE)
}

#[test]
fn wuhu_modes_beside_seed_003_table_3() {
    // Seed 003 Table 3 (one span on two piers): 3.323 Hz transverse, piers
    // in phase (mode 1); 4.256 transverse, piers in reverse phase; 5.771
    // vertical; 7.338 torsional; 8.853 transverse (track beams only).
    // Target ±10 % (the plate thicknesses and the mid-span cross-frame are
    // readings of seed 003 Fig. 2, docs/validation.md).
    let (bridge, b) = modes_of(&load_case(WUHU, &paper_structure()));
    assert!(
        b.modes[0].effective_mass_fraction[1] > 0.4,
        "mode 1 is the lateral sway"
    );
    assert_rel(
        "transverse, piers in phase [Hz]",
        b.frequencies_hz[0],
        3.323,
        0.10,
    );
    // Piers in reverse phase: the next lateral pier mode, whose pier tops
    // move in opposite directions.
    let tops: Vec<usize> = bridge.piers.iter().map(|p| p.top_node).collect();
    let reverse = first(&b, |m| {
        let phi = b.shape(m.index - 1);
        m.class.kind == ModeKind::Pier
            && m.class.direction == Direction::Lateral
            && phi[6 * tops[0] + 1] * phi[6 * tops[1] + 1] < 0.0
    });
    assert_rel(
        "transverse, piers in reverse phase [Hz]",
        reverse,
        4.256,
        0.10,
    );
    let vertical = first(&b, |m| {
        m.class.kind == ModeKind::VerticalBending && m.class.beam_phase == Some(BeamPhase::InPhase)
    });
    assert_rel("vertical [Hz]", vertical, 5.771, 0.10);
    // Torsion of the twin-girder deck: the track beams bend vertically in
    // anti-phase (the deck also sways, so the shape, not the dominant
    // kinetic direction, says it).
    let torsion = first(&b, |m| {
        m.class.kind == ModeKind::VerticalBending
            && vertical_correlation(&bridge, &b.shape(m.index - 1)) < -0.5
    });
    assert_rel("torsional [Hz]", torsion, 7.338, 0.10);
    // Transverse bending of the braced deck (bracing stores most strain).
    // It mixes lateral and vertical anti-phase motion about equally (52/46 %
    // of the kinetic energy with seed 003's literal 1e8 N/m bearings, 42/56 %
    // with the shipped 1.5e9 N/m): identified by a lateral share of at least
    // 40 %, not by the larger of the two.
    let deck_lateral = first(&b, |m| {
        m.class.kind == ModeKind::CrossBeam && m.class.kinetic_energy_fraction[1] >= 0.4
    });
    assert_rel(
        "transverse, track beams only [Hz]",
        deck_lateral,
        8.853,
        0.10,
    );
}

#[test]
fn modes_json_follows_the_contract() {
    let case = load_case(WUHU, &[]);
    let (bridge, basis) = modes_of(&case);
    let j = modal::modes_json(&bridge, &basis);
    let model = &j["model"];
    assert_eq!(model["dofs"].as_u64(), Some(bridge.n_free() as u64));
    assert_eq!(model["nodes"].as_u64(), Some(bridge.model.n_nodes() as u64));
    assert_eq!(
        model["elements"].as_u64(),
        Some(bridge.model.n_elements() as u64)
    );
    assert!(model["total_mass_kg"].as_f64().unwrap() > 0.0);
    let modes = j["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 320);
    for (i, m) in modes.iter().enumerate() {
        assert_eq!(m["index"].as_u64(), Some(i as u64 + 1));
        assert!(m["frequency_hz"].as_f64().is_some());
        assert!(m["kind"].as_str().is_some() && m["component"].as_str().is_some());
        for d in ["x", "y", "z"] {
            let f = m["effective_mass_fraction"][d].as_f64().unwrap();
            assert!((0.0..=1.0).contains(&f));
        }
    }
}

#[test]
fn a_mechanism_gives_a_zero_mode_a_warning_and_no_static_solution() {
    // Both bearings free longitudinally: the beam can slide (rigid-body mode).
    let case = load_case(
        "benchmarks/ss-beam-22m.toml",
        &[(
            "bridge.bearings.longitudinal_fixed_n_per_m",
            toml::Value::String("free".into()),
        )],
    );
    let (bridge, basis) = modes_of(&case);
    assert!(
        basis.frequencies_hz[0] < 1e-3,
        "{}",
        basis.frequencies_hz[0]
    );
    assert!(basis.modes[0].effective_mass_fraction[0] > 0.999);
    assert!(
        basis.warnings.iter().any(|w| w.contains("mechanism")),
        "{:?}",
        basis.warnings
    );
    // The elastic modes are unchanged: lateral and vertical as with the fixed bearing.
    let (_, fixed) = modes_of(&load_case("benchmarks/ss-beam-22m.toml", &[]));
    assert_rel(
        "first elastic mode [Hz]",
        basis.frequencies_hz[1],
        fixed.frequencies_hz[0],
        1e-9,
    );
    assert!(monorail_vbi_core::internals::fe::StaticSolver::new(&bridge.model).is_err());
}

#[test]
fn assembled_matrices_are_symmetric_and_positive_definite() {
    // Coarse meshes of both shipped bridges; dense copies of K and M.
    for (case, h) in [(CHONGQING, 2.75), (WUHU, 2.871)] {
        let c = load_case(case, &[("bridge.element_length_m", toml::Value::Float(h))]);
        let bridge = build::bridge_model(c.spec(), &c.validator()).unwrap();
        for (name, a) in [("K", &bridge.model.k), ("M", &bridge.model.m)] {
            let d = a.to_dense();
            let scale = (0..d.nrows()).fold(0.0f64, |s, i| s.max(d[(i, i)].abs()));
            let mut asym = 0.0f64;
            for i in 0..d.nrows() {
                for j in 0..i {
                    asym = asym.max((d[(i, j)] - d[(j, i)]).abs());
                }
            }
            assert!(
                asym <= 1e-12 * scale,
                "{case} {name}: asymmetry {asym:.2e} of {scale:.2e}"
            );
            assert!(
                d.llt(faer::Side::Lower).is_ok(),
                "{case} {name} is not positive definite"
            );
        }
    }
}
