//! Tyres: contacts between a body and a surface of the track beam.

use crate::irregularity::TrackPath;
use nalgebra::DVector;
use serde::Deserialize;

/// Which surface of the track beam a tyre runs on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum TyreKind {
    /// Running (walking, traveling) tyre on the top surface: vertical.
    Running,
    /// Guide (steering) tyre on an upper side face: lateral.
    Guide,
    /// Stabilizing tyre on a lower side face: lateral.
    Stabilizing,
}

impl TyreKind {
    /// The name as written in files.
    pub fn name(self) -> &'static str {
        match self {
            TyreKind::Running => "running",
            TyreKind::Guide => "guide",
            TyreKind::Stabilizing => "stabilizing",
        }
    }
}

/// One tyre of a car, as the coupled solver sees it.
///
/// Its displacement along the normal is `d = gᵀx`. With `s` the
/// displacement of the beam surface along the normal at the contact (bridge
/// deflection plus irregularity, see [`Tyre::surface_displacement`]) the
/// compression increment is `Δ = s − d` and the force on the vehicle is
/// `(preload + k Δ + c Δ̇) · normal`. The linear model keeps every tyre in
/// contact; a negative force means the tyre would lift off.
#[derive(Debug, Clone, PartialEq)]
pub struct Tyre {
    /// Unique name (`guide_front_1_left`).
    pub name: String,
    /// Running, guide or stabilizing.
    pub kind: TyreKind,
    /// The track path whose profile it runs over.
    pub path: TrackPath,
    /// Index of the body it is mounted on.
    pub body: usize,
    /// Contact point in the car frame, m.
    pub contact_m: [f64; 3],
    /// Unit normal from the beam surface towards the tyre: +z for running
    /// tyres, +y on the left side face, −y on the right side face.
    pub normal: [f64; 3],
    /// Radial stiffness, N/m.
    pub stiffness_n_per_m: f64,
    /// Radial damping, N·s/m.
    pub damping_n_s_per_m: f64,
    /// Force in the reference state (x = 0, s = 0), N.
    pub preload_n: f64,
    /// Generalized direction: `gᵀx` is the contact point's displacement
    /// along the normal (`g = Jᵀ n`).
    pub g: DVector<f64>,
    /// `+1` or `−1`: the surface displacement along the normal is
    /// `path_sign · r` for a profile value `r` of [`Tyre::path`] (profiles
    /// are +z for running paths and +y for side paths).
    pub path_sign: f64,
}

impl Tyre {
    /// Surface displacement along the normal for a profile value `r` (m) of
    /// this tyre's path.
    #[inline]
    pub fn surface_displacement(&self, r: f64) -> f64 {
        self.path_sign * r
    }

    /// Displacement of the contact point along the normal, `gᵀx`, m.
    #[inline]
    pub fn displacement(&self, x: &DVector<f64>) -> f64 {
        self.g.dot(x)
    }

    /// Force on the vehicle along the normal, N:
    /// `preload + k (s − gᵀx) + c (ṡ − gᵀẋ)`.
    #[inline]
    pub fn force(&self, x: &DVector<f64>, v: &DVector<f64>, s: f64, s_dot: f64) -> f64 {
        self.preload_n
            + self.stiffness_n_per_m * (s - self.g.dot(x))
            + self.damping_n_s_per_m * (s_dot - self.g.dot(v))
    }
}
