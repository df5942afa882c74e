//! From a [`ProfileRequest`] to a [`ProfileSet`]: which spectrum and which
//! random stream feed each tyre path.
//!
//! - `iso8608`: every path gets an independent sample of the same spectrum
//!   (seed 001 applies road roughness both vertically and laterally), or
//!   left = right with `left_right = "identical"`.
//! - `lee-kim`: running, guide and stabilizing paths use their family's
//!   coefficients (seed 003 Fig. 4); left/right as for ISO.
//! - `aar`: four independent samples (vertical, alignment, cross-level,
//!   gauge) combined by seed 001 eq 5 into the running surfaces (z) and the
//!   side faces (y); a stabilizing path equals the guide path on the same
//!   face, since the AAR quantities describe the beam line as a whole.
//!
//! Random streams: path `p` uses stream `p.index()` (0–5); the AAR
//! quantities use streams 8–11. Seeds are per case, so two cases with the
//! same seed and spectrum see the same track.

use super::aar::{AarParams, TrackQuantity, surfaces_from_track};
use super::measured::read_csv;
use super::profile::{GenerationInfo, Grid, Profile, ProfileSet};
use super::request::{LeftRight, MeasuredRequest, ProfileRequest, Sampling, SamplingMethod};
use super::synthesis::{Band, OneSidedPsd, TrigSeries, fft_sample};
use super::{IrregularityError, TrackPath};

/// Margin before and after the bridge of the preview range, m.
pub const PREVIEW_MARGIN_M: f64 = 100.0;

/// The range `monorail-vbi profile` writes by default: x from −100 m to the
/// bridge length (the sum of its spans, `bridge_length_m`) + 100 m. A fixed
/// preview, not the range a run samples (`simulate::prepare` covers the
/// tyres' path over the run's window, ±1 m).
pub fn preview_range_m(bridge_length_m: f64) -> (f64, f64) {
    (-PREVIEW_MARGIN_M, bridge_length_m + PREVIEW_MARGIN_M)
}

/// A grid spacing that resolves the request: 0.05 m, or a tenth of the
/// shortest wavelength if that is finer.
pub fn default_dx_m(request: &ProfileRequest) -> f64 {
    let fine = request
        .sampling()
        .map_or(f64::INFINITY, |s| s.wavelength_min_m / 10.0);
    fine.min(0.05)
}

/// Largest grid accepted (6 paths × 2 arrays × 8 bytes per node).
pub const MAX_NODES: u64 = 10_000_000;

/// Generates one profile per tyre path on the grid x_j = j·dx covering
/// [x_start_m, x_end_m] (j from ⌊x_start/dx⌋ to ⌈x_end/dx⌉, within 1e-9 of
/// an integer counting as that integer).
///
/// The grid is anchored at x = 0, so with `trig-series` two calls with the
/// same `dx_m` give bit-identical values on the nodes they share; with `fft`
/// a different range or spacing gives another, statistically equivalent,
/// sample. `none` returns zero profiles without storage. A measured file is
/// read here; a file that cannot be read or parsed is
/// [`IrregularityError::Measured`] (the user's input: the crate's error
/// reports it as a case error). The request is taken as valid (the case format
/// checks its keys before it builds one).
pub fn generate(
    request: &ProfileRequest,
    x_start_m: f64,
    x_end_m: f64,
    dx_m: f64,
) -> Result<ProfileSet, IrregularityError> {
    let (grid, j0) = lattice(x_start_m, x_end_m, dx_m)?;
    type Psds = [Box<dyn OneSidedPsd>; 6];
    let (sampling, left_right, psds): (&Sampling, LeftRight, Psds) = match request {
        ProfileRequest::None => return Ok(ProfileSet::zero(grid)),
        ProfileRequest::Aar { params, sampling } => {
            return aar_paths(params, sampling, grid, j0);
        }
        ProfileRequest::Measured(m) => return measured_paths(m, grid),
        ProfileRequest::Iso8608 {
            spectrum,
            left_right,
            sampling,
        } => {
            let psd = *spectrum;
            let psds = std::array::from_fn(|_| Box::new(psd) as Box<dyn OneSidedPsd>);
            (sampling, *left_right, psds)
        }
        ProfileRequest::LeeKim {
            running,
            guide,
            stabilizing,
            left_right,
            sampling,
        } => {
            let family = [
                *running,
                *running,
                *guide,
                *guide,
                *stabilizing,
                *stabilizing,
            ];
            let psds = family.map(|p| Box::new(p) as Box<dyn OneSidedPsd>);
            (sampling, *left_right, psds)
        }
    };
    per_path(request.kind(), sampling, left_right, &psds, grid, j0)
}

/// The grid covering the range, anchored at x = 0, and its first index.
fn lattice(x_start_m: f64, x_end_m: f64, dx_m: f64) -> Result<(Grid, i64), IrregularityError> {
    let bad = |reason: &str| IrregularityError::Grid {
        x_start_m,
        x_end_m,
        dx_m,
        reason: reason.into(),
    };
    if !(x_start_m.is_finite() && x_end_m.is_finite() && dx_m.is_finite()) {
        return Err(bad("start, end and spacing must be finite"));
    }
    if dx_m <= 0.0 || x_end_m <= x_start_m {
        return Err(bad("need a positive spacing and an end after the start"));
    }
    let snap = |t: f64, up: bool| {
        let r = t.round();
        if (t - r).abs() <= 1e-9 * t.abs().max(1.0) {
            r
        } else if up {
            t.ceil()
        } else {
            t.floor()
        }
    };
    let (a, b) = (snap(x_start_m / dx_m, false), snap(x_end_m / dx_m, true));
    let nodes = b - a + 1.0;
    if nodes.is_nan() || nodes > MAX_NODES as f64 || a.abs() > 9e15 || b.abs() > 9e15 {
        return Err(IrregularityError::TooManyNodes {
            nodes,
            limit: MAX_NODES,
        });
    }
    let j0 = a as i64;
    Ok((
        Grid {
            x0_m: j0 as f64 * dx_m,
            dx_m,
            n: nodes as usize,
        },
        j0,
    ))
}

/// The band and the checks that the grid resolves it.
fn band_for(
    s: &Sampling,
    grid: Grid,
    info: &mut GenerationInfo,
) -> Result<Band, IrregularityError> {
    if grid.dx_m > 0.5 * s.wavelength_min_m {
        return Err(IrregularityError::TooCoarse {
            dx_m: grid.dx_m,
            wavelength_min_m: s.wavelength_min_m,
        });
    }
    if grid.dx_m > s.wavelength_min_m / 8.0 {
        info.notes.push(format!(
            "grid spacing {} m is coarser than 1/8 of the shortest wavelength ({} m): \
             values at the nodes are exact, but the cubic interpolation between them \
             loses accuracy on the shortest waves",
            grid.dx_m, s.wavelength_min_m
        ));
    }
    let band = Band::from_wavelengths(s.wavelength_min_m, s.wavelength_max_m);
    info.method = Some(s.method.name().into());
    info.band_cycle_per_m = Some((band.n_min, band.n_max));
    Ok(band)
}

/// One random component (values and slopes on the grid).
fn sample(
    psd: &dyn OneSidedPsd,
    s: &Sampling,
    band: Band,
    grid: Grid,
    j0: i64,
    stream: u64,
    info: &mut GenerationInfo,
) -> (Vec<f64>, Vec<f64>) {
    let mut v = vec![0.0; grid.n];
    let mut d = vec![0.0; grid.n];
    match s.method {
        SamplingMethod::TrigSeries => {
            TrigSeries::new(psd, band, s.n_frequencies as usize, s.seed, stream)
                .eval_lattice(grid.dx_m, j0, &mut v, &mut d);
        }
        SamplingMethod::Fft => {
            let f = fft_sample(psd, band, grid.dx_m, s.seed, stream, &mut v, &mut d);
            let note = format!(
                "fft: {} lines, period {} m; another range or spacing gives another sample",
                f.n_fft / 2 - 1,
                f.period_m
            );
            if !info.notes.contains(&note) {
                info.notes.push(note);
            }
        }
    }
    (v, d)
}

/// Scales, filters by `paths` and records targets.
fn finish(
    kind: &str,
    s: &Sampling,
    grid: Grid,
    mut profiles: [Profile; 6],
    variances: [f64; 6],
    mut info: GenerationInfo,
) -> ProfileSet {
    let mut rms = [0.0; 6];
    for p in TrackPath::ALL {
        let i = p.index();
        if s.paths.contains(&p) {
            profiles[i].scale(s.amplitude_scale);
            rms[i] = s.amplitude_scale * variances[i].sqrt();
        } else {
            profiles[i] = Profile::zero();
        }
    }
    info.kind = kind.into();
    info.target_rms_m = Some(rms);
    ProfileSet::from_profiles(grid, profiles, info)
}

fn make(grid: Grid, (v, d): (Vec<f64>, Vec<f64>)) -> Profile {
    // The grid was checked by `lattice`, and lengths match by construction.
    Profile::new(grid.x0_m, grid.dx_m, v, d).unwrap_or_default()
}

/// ISO and Lee–Kim: one sample per path (right = left if identical).
fn per_path(
    kind: &str,
    s: &Sampling,
    left_right: LeftRight,
    psds: &[Box<dyn OneSidedPsd>; 6],
    grid: Grid,
    j0: i64,
) -> Result<ProfileSet, IrregularityError> {
    let mut info = GenerationInfo::default();
    let band = band_for(s, grid, &mut info)?;
    let mut profiles: [Profile; 6] = Default::default();
    let mut variances = [0.0; 6];
    for p in TrackPath::ALL {
        let i = p.index();
        variances[i] = band.variance_m2(&*psds[i]);
        if !s.paths.contains(&p) {
            continue;
        }
        // Left paths have even indices; an identical right path reuses the
        // left one's stream (and its sample, if already drawn).
        let stream = match left_right {
            LeftRight::Identical => (i & !1) as u64,
            LeftRight::Independent => i as u64,
        };
        if stream != i as u64 && !profiles[i - 1].is_zero() {
            profiles[i] = profiles[i - 1].clone();
            continue;
        }
        profiles[i] = make(
            grid,
            sample(&*psds[i], s, band, grid, j0, stream, &mut info),
        );
    }
    Ok(finish(kind, s, grid, profiles, variances, info))
}

/// AAR: four track quantities → six paths by seed 001 eq 5.
fn aar_paths(
    params: &AarParams,
    s: &Sampling,
    grid: Grid,
    j0: i64,
) -> Result<ProfileSet, IrregularityError> {
    let mut info = GenerationInfo::default();
    let band = band_for(s, grid, &mut info)?;
    // Only the quantities some requested path needs are sampled: vertical
    // and cross-level feed the running paths, alignment and gauge the rest.
    let wanted = |p: TrackPath| s.paths.contains(&p);
    let need_z = wanted(TrackPath::RunningLeft) || wanted(TrackPath::RunningRight);
    let need_y = TrackPath::ALL[2..].iter().any(|&p| wanted(p));
    let mut var = [0.0; 4];
    let mut q: Vec<(Vec<f64>, Vec<f64>)> = Vec::with_capacity(4);
    for (i, c) in TrackQuantity::ALL.into_iter().enumerate() {
        let psd = params.spectrum(c);
        var[i] = band.variance_m2(&psd);
        let lateral = matches!(c, TrackQuantity::Alignment | TrackQuantity::Gauge);
        q.push(if (lateral && need_y) || (!lateral && need_z) {
            sample(&psd, s, band, grid, j0, 8 + i as u64, &mut info)
        } else {
            (vec![0.0; grid.n], vec![0.0; grid.n])
        });
    }
    let [vz, vy, vphi, vg] = var;
    let n = grid.n;
    let mut out: [(Vec<f64>, Vec<f64>); 4] = Default::default();
    for o in &mut out {
        *o = (vec![0.0; n], vec![0.0; n]);
    }
    for k in 0..n {
        let (a, b, c, d) = surfaces_from_track(q[0].0[k], q[1].0[k], q[2].0[k], q[3].0[k]);
        let (sa, sb, sc, sd) = surfaces_from_track(q[0].1[k], q[1].1[k], q[2].1[k], q[3].1[k]);
        for (o, (v, sl)) in out.iter_mut().zip([(a, sa), (b, sb), (c, sc), (d, sd)]) {
            o.0[k] = v;
            o.1[k] = sl;
        }
    }
    let [zl, zr, yl, yr] = out;
    let (yl, yr) = (make(grid, yl), make(grid, yr));
    let profiles = [
        make(grid, zl),
        make(grid, zr),
        yl.clone(),
        yr.clone(),
        yl,
        yr,
    ];
    // Independent quantities: var(u ± w/2) = var u + var w / 4.
    let (vzz, vyy) = (vz + 0.25 * vphi, vy + 0.25 * vg);
    let variances = [vzz, vzz, vyy, vyy, vyy, vyy];
    Ok(finish("aar", s, grid, profiles, variances, info))
}

/// Measured: read, resample, scale.
fn measured_paths(m: &MeasuredRequest, grid: Grid) -> Result<ProfileSet, IrregularityError> {
    let data = read_csv(&m.file)?;
    let mut info = GenerationInfo {
        kind: "measured".into(),
        ..GenerationInfo::default()
    };
    let (first, last) = (
        data.x_m()[0] + m.x_offset_m,
        data.x_m()[data.x_m().len() - 1] + m.x_offset_m,
    );
    if grid.x0_m < first || grid.x_end_m() > last {
        info.notes.push(format!(
            "the measured file covers x = {first} … {last} m; outside, each profile holds its end value"
        ));
    }
    if grid.dx_m > data.max_spacing_m() {
        info.notes.push(format!(
            "grid spacing {} m is coarser than the file's station spacing ({} m at most): \
             waves shorter than two grid steps are not represented",
            grid.dx_m,
            data.max_spacing_m()
        ));
    }
    let mut profiles: [Profile; 6] = Default::default();
    for p in TrackPath::ALL {
        if let Some(mut prof) = data.resample(p, m.x_offset_m, grid) {
            prof.scale(m.amplitude_scale);
            profiles[p.index()] = prof;
        }
    }
    Ok(ProfileSet::from_profiles(grid, profiles, info))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::irregularity::iso8608::{Iso8608, IsoClass, class_gd_n0_m3};
    use crate::irregularity::lee_kim::{FrequencyUnit, LeeKim};

    fn sampling(paths: &[TrackPath], amplitude_scale: f64) -> Sampling {
        Sampling {
            seed: 7,
            amplitude_scale,
            wavelength_min_m: 0.5,
            wavelength_max_m: 100.0,
            method: SamplingMethod::TrigSeries,
            n_frequencies: 1000,
            paths: paths.to_vec(),
        }
    }

    fn iso_b(paths: &[TrackPath], amplitude_scale: f64, left_right: LeftRight) -> ProfileRequest {
        ProfileRequest::Iso8608 {
            spectrum: Iso8608 {
                gd_n0_m3: class_gd_n0_m3(IsoClass::B),
                waviness: 2.0,
            },
            left_right,
            sampling: sampling(paths, amplitude_scale),
        }
    }

    #[test]
    fn grid_is_anchored_at_zero_and_covers_the_range() {
        let (g, j0) = lattice(-100.0, 22.0, 0.05).unwrap();
        assert_eq!((j0, g.n), (-2000, 2441));
        assert_eq!(g.x0_m, -100.0);
        let (g, j0) = lattice(0.01, 0.12, 0.05).unwrap();
        assert_eq!((j0, g.n), (0, 4));
        assert!(lattice(0.0, 1.0, 0.0).is_err());
        assert!(lattice(1.0, 0.0, 0.1).is_err());
        assert!(matches!(
            lattice(0.0, 1e9, 0.01),
            Err(IrregularityError::TooManyNodes { .. })
        ));
    }

    /// An ISO 8608 request: the target r.m.s. is the closed-form band
    /// integral of G_d(n) = G_d(n0) (n/n0)⁻², G_d(n0) n0² (1/n₁ − 1/n₂)
    /// (to the 1e-6 of the numerical band integral), and a 10 km sample
    /// has that r.m.s. within 5 % (the scatter of one sample of a spectrum
    /// whose variance sits in its longest waves: the first bin of 1000 holds
    /// a sixth of it).
    #[test]
    fn iso_request_samples_the_closed_form_variance() {
        let set = generate(
            &iso_b(&TrackPath::ALL, 1.0, LeftRight::Independent),
            0.0,
            10_000.0,
            0.05,
        )
        .unwrap();
        let (n1, n2, n0) = (1.0 / 100.0, 1.0 / 0.5, 0.1);
        let exact = 64e-6 * n0 * n0 * (1.0 / n1 - 1.0 / n2);
        let target = set.info.target_rms_m.unwrap();
        for p in TrackPath::ALL {
            let t = target[p.index()];
            assert!((t * t / exact - 1.0).abs() < 1e-6, "{p}: {t}² vs {exact}");
            let rms = set.profile(p).rms_m();
            assert!((rms / t - 1.0).abs() < 0.05, "{p}: r.m.s. {rms} vs {t}");
        }
        assert_eq!(set.info.kind, "iso8608");
        assert_eq!(set.info.method.as_deref(), Some("trig-series"));
    }

    /// Paths not asked for are zero; the amplitude scale multiplies every
    /// value exactly; identical left and right paths are one sample.
    #[test]
    fn paths_scale_and_identical_sides_apply_to_a_request() {
        let half = generate(
            &iso_b(&[TrackPath::RunningLeft], 0.5, LeftRight::Independent),
            0.0,
            50.0,
            0.05,
        )
        .unwrap();
        let full = generate(
            &iso_b(&TrackPath::ALL, 1.0, LeftRight::Independent),
            0.0,
            50.0,
            0.05,
        )
        .unwrap();
        assert!(half.profile(TrackPath::RunningRight).is_zero());
        let (a, b) = (
            half.profile(TrackPath::RunningLeft).values_m(),
            full.profile(TrackPath::RunningLeft).values_m(),
        );
        assert!(a.iter().zip(b).all(|(x, y)| *x == 0.5 * y));
        assert_eq!(half.info.target_rms_m.unwrap()[1], 0.0);

        let unit = FrequencyUnit::CyclePerM;
        let lee_kim = ProfileRequest::LeeKim {
            running: LeeKim::from_coefficients(super::super::lee_kim::RUNNING, unit),
            guide: LeeKim::from_coefficients(super::super::lee_kim::GUIDE, unit),
            stabilizing: LeeKim::from_coefficients(super::super::lee_kim::STABILIZING, unit),
            left_right: LeftRight::Identical,
            sampling: sampling(&TrackPath::ALL, 1.0),
        };
        let set = generate(&lee_kim, 0.0, 30.0, 0.05).unwrap();
        assert_eq!(
            set.profile(TrackPath::GuideLeft),
            set.profile(TrackPath::GuideRight)
        );
        assert_ne!(
            set.profile(TrackPath::GuideLeft),
            set.profile(TrackPath::StabilizingLeft)
        );
    }

    /// AAR class 6: the stabilizing path is the guide path on the same face
    /// (seed 001 eq 5 describes the beam line as a whole), and a grid too
    /// coarse for the shortest wave is an error.
    #[test]
    fn aar_request_shares_the_side_faces_and_rejects_a_coarse_grid() {
        let request = ProfileRequest::Aar {
            params: AarParams::class(6).unwrap(),
            sampling: sampling(&TrackPath::ALL, 1.0),
        };
        let set = generate(&request, 0.0, 30.0, 0.05).unwrap();
        assert_eq!(
            set.profile(TrackPath::GuideRight),
            set.profile(TrackPath::StabilizingRight)
        );
        assert!(matches!(
            generate(&request, 0.0, 30.0, 0.3),
            Err(IrregularityError::TooCoarse { .. })
        ));
        assert!(
            generate(&ProfileRequest::None, 0.0, 10.0, 0.1)
                .unwrap()
                .iter()
                .all(|(_, p)| p.is_zero())
        );
    }
}
