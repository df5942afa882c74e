//! `[irregularity]`: defaults, errors that name key, value and what is
//! allowed, and the profiles of specs (read from TOML or built in code).

use super::*;
use crate::Error;
use crate::case::{Case, CaseError};
use crate::irregularity::{IrregularityError, ProfileSet, TrackPath};

/// The profiles of a spec, as [`IrregularitySpec::generate`].
fn generate(spec: &IrregularitySpec, x0: f64, x1: f64, dx: f64) -> Result<ProfileSet, Error> {
    spec.generate(x0, x1, dx)
}

fn spec(irr: &str) -> IrregularitySpec {
    let text = format!(
        "{}[irregularity]\n{irr}\n",
        crate::case::bridge::MINIMAL_BRIDGE_TOML
    );
    Case::from_toml_str(&text, "case.toml", "/tmp")
        .unwrap()
        .spec()
        .irregularity
        .clone()
}

fn load(irr: &str) -> Result<Case, CaseError> {
    let text = format!(
        "{}[irregularity]\n{irr}\n",
        crate::case::bridge::MINIMAL_BRIDGE_TOML
    );
    Case::from_toml_str(&text, "case.toml", "/tmp")
}

#[test]
fn default_is_none_and_keys_have_their_documented_defaults() {
    let c =
        Case::from_toml_str(crate::case::bridge::MINIMAL_BRIDGE_TOML, "c.toml", "/tmp").unwrap();
    assert_eq!(c.spec().irregularity, IrregularitySpec::default());
    let c = load("kind = \"iso8608\"\nclass = \"A\"").unwrap();
    let s = c.spec().irregularity.sampling().unwrap();
    assert_eq!(s.seed, 1);
    assert_eq!(s.amplitude_scale, 1.0);
    assert_eq!((s.wavelength_min_m, s.wavelength_max_m), (0.5, 100.0));
    assert_eq!(s.method, SamplingMethod::TrigSeries);
    assert_eq!(s.paths.len(), 6);
}

#[test]
fn unknown_spectrum_class_and_kind_are_named_with_suggestions() {
    let e = load("kind = \"iso8608\"\nclass = \"I\"").unwrap_err();
    assert_eq!(e.path(), Some("irregularity.class"), "{e}");
    assert!(e.to_string().contains("\"A\""), "{e}");
    let e = load("kind = \"aar\"\nclass = 7").unwrap_err();
    assert_eq!(e.path(), Some("irregularity.class"), "{e}");
    assert!(e.to_string().contains("1, 2, 3, 4, 5 or 6"), "{e}");
    let e = load("kind = \"iso8068\"\nclass = \"A\"").unwrap_err();
    assert!(e.to_string().contains("did you mean \"iso8608\""), "{e}");
    let e = load("kind = \"lee-kim\"\nmethod = \"fft2\"").unwrap_err();
    assert_eq!(e.path(), Some("irregularity.method"), "{e}");
    assert!(e.to_string().contains("did you mean \"fft\""), "{e}");
}

#[test]
fn bad_values_name_key_value_and_range() {
    let cases = [
        ("kind = \"iso8608\"", "irregularity.class"),
        (
            "kind = \"iso8608\"\nclass = \"A\"\ngd_n0_m3 = 1e-6",
            "irregularity.gd_n0_m3",
        ),
        (
            "kind = \"iso8608\"\nclass = \"A\"\namplitude_scale = -1.0",
            "irregularity.amplitude_scale",
        ),
        (
            "kind = \"iso8608\"\nclass = \"A\"\nwavelength_max_m = 0.2",
            "irregularity.wavelength_max_m",
        ),
        (
            "kind = \"lee-kim\"\nn_frequencies = 0",
            "irregularity.n_frequencies",
        ),
        (
            "kind = \"lee-kim\"\npaths = [\"guide_lft\"]",
            "irregularity.paths[0]",
        ),
        (
            "kind = \"lee-kim\"\nguide = { beta = -0.5 }",
            "irregularity.guide.beta",
        ),
        (
            "kind = \"lee-kim\"\nguide = { bta = 0.5 }",
            "irregularity.guide.bta",
        ),
        (
            "kind = \"aar\"\nclass = 6\nomega_c_rad_per_m = 0.0",
            "irregularity.omega_c_rad_per_m",
        ),
    ];
    for (src, path) in cases {
        let e = load(src).unwrap_err();
        assert_eq!(e.path(), Some(path), "{src}: {e}");
    }
    let e = load("kind = \"lee-kim\"\npaths = [\"guide_lft\"]").unwrap_err();
    assert!(e.to_string().contains("did you mean \"guide_left\""), "{e}");
}

#[test]
fn measured_file_is_made_absolute() {
    let c = load("kind = \"measured\"\nfile = \"p.csv\"").unwrap();
    let IrregularitySpec::Measured(m) = &c.spec().irregularity else {
        panic!("not measured")
    };
    assert_eq!(m.file, "/tmp/p.csv");
}

#[test]
fn none_is_zero_and_paths_and_scale_apply() {
    let z = generate(&IrregularitySpec::default(), 0.0, 10.0, 0.1).unwrap();
    assert!(z.iter().all(|(_, p)| p.is_zero()));
    assert_eq!(z.grid().n, 101);
    let s = spec(
        "kind = \"iso8608\"\nclass = \"B\"\npaths = [\"running_left\"]\namplitude_scale = 0.5",
    );
    let set = generate(&s, 0.0, 50.0, 0.05).unwrap();
    assert!(!set.profile(TrackPath::RunningLeft).is_zero());
    assert!(set.profile(TrackPath::RunningRight).is_zero());
    let full = generate(&spec("kind = \"iso8608\"\nclass = \"B\""), 0.0, 50.0, 0.05).unwrap();
    let (a, b) = (
        set.profile(TrackPath::RunningLeft).values_m(),
        full.profile(TrackPath::RunningLeft).values_m(),
    );
    assert!(a.iter().zip(b).all(|(x, y)| *x == 0.5 * y));
}

#[test]
fn identical_left_right_and_aar_stabilizing_equals_guide() {
    let set = generate(
        &spec("kind = \"lee-kim\"\nleft_right = \"identical\""),
        0.0,
        30.0,
        0.05,
    )
    .unwrap();
    for (l, r) in [
        (TrackPath::RunningLeft, TrackPath::RunningRight),
        (TrackPath::GuideLeft, TrackPath::GuideRight),
    ] {
        assert_eq!(set.profile(l), set.profile(r));
    }
    assert_ne!(
        set.profile(TrackPath::GuideLeft),
        set.profile(TrackPath::StabilizingLeft)
    );
    let aar = generate(&spec("kind = \"aar\"\nclass = 6"), 0.0, 30.0, 0.05).unwrap();
    assert_eq!(
        aar.profile(TrackPath::GuideLeft),
        aar.profile(TrackPath::StabilizingLeft)
    );
    assert_ne!(
        aar.profile(TrackPath::RunningLeft),
        aar.profile(TrackPath::RunningRight)
    );
}

#[test]
fn specs_built_in_code_are_validated() {
    let IrregularitySpec::Aar(mut a) = spec("kind = \"aar\"\nclass = 6") else {
        panic!("aar")
    };
    a.class = 0;
    let e = generate(&IrregularitySpec::Aar(a), 0.0, 1.0, 0.1).unwrap_err();
    assert!(e.is_input_error(), "{e}");
}

#[test]
fn too_coarse_grid_is_an_error_and_fine_enough_is_noted() {
    let s = spec("kind = \"iso8608\"\nclass = \"A\"");
    let e = generate(&s, 0.0, 10.0, 0.3).unwrap_err();
    assert!(
        matches!(e, Error::Irregularity(IrregularityError::TooCoarse { .. })),
        "{e}"
    );
    let ok = generate(&s, 0.0, 10.0, 0.1).unwrap();
    assert!(
        ok.info.notes.iter().any(|n| n.contains("1/8")),
        "{:?}",
        ok.info.notes
    );
}
