use super::*;
use std::f64::consts::PI;

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[test]
fn straight_is_the_x_axis() {
    let a = Alignment::straight();
    for s in [-3.0, 0.0, 12.5] {
        let f = a.frame(s);
        assert_eq!(f.origin_m, [s, 0.0, 0.0]);
        assert_eq!(f.tangent, [1.0, 0.0, 0.0]);
        assert_eq!(f.lateral, [0.0, 1.0, 0.0]);
        assert_eq!(f.up, [0.0, 0.0, 1.0]);
        assert_eq!(a.curvature_1_per_m(s), 0.0);
        assert_eq!(a.cant_rad(s), 0.0);
    }
    let b = a.offset(-2.5);
    assert_eq!(b.frame(4.0).origin_m, [4.0, -2.5, 0.0]);
}

#[test]
fn a_full_circle_closes() {
    // One arc of 2πR: back at the start point, heading 2π (to 1e-12 R).
    for r in [100.0f64, -37.0, 5000.0] {
        let a = Alignment::new(&[Element::Arc {
            length_m: 2.0 * PI * r.abs(),
            radius_m: r,
            cant_rad: 0.0,
        }])
        .unwrap();
        let end = a.frame(a.length_m());
        assert!(dist(end.origin_m, [0.0, 0.0, 0.0]) < 1e-12 * r.abs(), "{r}");
        assert!((a.heading_rad(a.length_m()) - 2.0 * PI * r.signum()).abs() < 1e-13);
        // Half way: the point opposite the start, 2R to the side.
        let half = a.frame(PI * r.abs());
        assert!(dist(half.origin_m, [0.0, 2.0 * r, 0.0]) < 1e-12 * r.abs());
        // Every point at distance |R| from the centre (0, R).
        for i in 0..50 {
            let s = a.length_m() * i as f64 / 50.0;
            let p = a.frame(s).origin_m;
            assert!((dist(p, [0.0, r, 0.0]) - r.abs()).abs() < 1e-11 * r.abs());
        }
    }
}

#[test]
fn heading_is_the_integral_of_curvature() {
    let a = Alignment::new(&[
        Element::Tangent { length_m: 10.0 },
        Element::Clothoid { length_m: 30.0 },
        Element::Arc {
            length_m: 40.0,
            radius_m: 150.0,
            cant_rad: 0.08,
        },
        Element::Clothoid { length_m: 20.0 },
        Element::Arc {
            length_m: 25.0,
            radius_m: -300.0,
            cant_rad: -0.04,
        },
        Element::Clothoid { length_m: 25.0 },
    ])
    .unwrap();
    // Trapezoidal ∫κ ds on a fine grid (κ piecewise linear: exact except
    // at the kinks, which lie on grid points here).
    let n = 15_000;
    let ds = 150.0 / n as f64;
    let mut integral = 0.0;
    for i in 0..n {
        let s = i as f64 * ds;
        integral += 0.5 * ds * (a.curvature_1_per_m(s) + a.curvature_1_per_m(s + ds));
        let h = a.heading_rad(s + ds);
        assert!(
            (h - integral).abs() < 1e-12,
            "s = {}: {h} vs {integral}",
            s + ds
        );
    }
    // dφ/ds is the slope of φ.
    for s in [15.0, 50.0, 90.0, 140.0] {
        let fd = (a.cant_rad(s + 1e-4) - a.cant_rad(s - 1e-4)) / 2e-4;
        assert!((fd - a.cant_rate_rad_per_m(s)).abs() < 1e-9, "{s}");
    }
    assert!((a.cant_rate_rad_per_m(20.0) - 0.08 / 30.0).abs() < 1e-15);
    // Position is the integral of the tangent (central differences).
    for s in [5.0, 25.0, 61.0, 99.0, 128.0, 160.0] {
        let h = 1e-3;
        let (p, q) = (a.frame(s + h).origin_m, a.frame(s - h).origin_m);
        let t = a.frame(s).tangent;
        for i in 0..3 {
            assert!(((p[i] - q[i]) / (2.0 * h) - t[i]).abs() < 1e-7);
        }
    }
}

#[test]
fn clothoid_positions_are_the_fresnel_integrals() {
    // κ = s/A² with A² = R L: x = a C(s/a), y = a S(s/a), a = A√π, with
    // C, S the Fresnel integrals ∫₀ᶻ cos/sin(πτ²/2) dτ. Reference values:
    // Abramowitz & Stegun (1964) Table 7.7 (checked against mpmath 1.3's
    // fresnelc/fresnels to 17 digits).
    let table = [
        (0.5, 0.492_344_225_871_446_4, 0.064_732_432_859_999_27),
        (1.0, 0.779_893_400_376_822_9, 0.438_259_147_390_354_8),
        (2.0, 0.488_253_406_075_340_7, 0.343_415_678_363_698_2),
        (3.0, 0.605_720_789_297_685_6, 0.496_312_998_967_375),
    ];
    let (r, l) = (50.0, 3.0f64.powi(2) * PI * 50.0); // reaches z = 3
    let scale = (r * l * PI).sqrt();
    let a = Alignment::new(&[
        Element::Clothoid { length_m: l },
        Element::Arc {
            length_m: 1.0,
            radius_m: r,
            cant_rad: 0.0,
        },
    ])
    .unwrap();
    for (z, c, s) in table {
        let p = a.frame(z * scale).origin_m;
        assert!((p[0] - scale * c).abs() < 1e-12 * scale, "x at z = {z}");
        assert!((p[1] - scale * s).abs() < 1e-12 * scale, "y at z = {z}");
    }
    assert!((a.curvature_1_per_m(l / 2.0) - 0.5 / r).abs() < 1e-15);
}

#[test]
fn offset_curve_has_radius_r_minus_d() {
    let r = 300.0;
    let d = 4.2;
    let base = Alignment::curve(20.0, 30.0, 80.0, r, 0.06).unwrap();
    let inner = base.offset(d);
    let outer = base.offset(-d);
    // Mid-arc: the inner (left) line of a left curve has radius R − d.
    let mid_base = 20.0 + 30.0 + 40.0;
    let mid = |a: &Alignment| {
        // Own coordinate of the base mid-arc: by bisection on the plan angle.
        let target = base.heading_rad(mid_base);
        let (mut lo, mut hi) = (0.0, a.length_m());
        for _ in 0..100 {
            let m = 0.5 * (lo + hi);
            if a.heading_rad(m) < target {
                lo = m;
            } else {
                hi = m;
            }
        }
        0.5 * (lo + hi)
    };
    let si = mid(&inner);
    assert!((1.0 / inner.curvature_1_per_m(si) - (r - d)).abs() < 1e-9);
    assert!((1.0 / outer.curvature_1_per_m(mid(&outer)) - (r + d)).abs() < 1e-9);
    // The offset point is d to the left of the base point, in plan.
    let fb = base.frame(mid_base);
    let fi = inner.frame(si);
    let expected = fb.point(0.0, 0.0, 0.0);
    let n = [-fb.tangent[1], fb.tangent[0], 0.0];
    for k in 0..3 {
        assert!((fi.origin_m[k] - (expected[k] + d * n[k])).abs() < 1e-9);
    }
    // Its length is shorter by d · (total turn).
    let turn = base.heading_rad(base.length_m());
    assert!((inner.length_m() - (base.length_m() - d * turn)).abs() < 1e-10);
    // Own arc length: ds′/ds = |dp/ds| = 1 (central differences).
    for s in [10.0, 35.0, 70.0, 120.0, 150.0] {
        let h = 1e-4;
        let v = dist(inner.frame(s + h).origin_m, inner.frame(s - h).origin_m) / (2.0 * h);
        assert!((v - 1.0).abs() < 1e-8, "{s}: {v}");
    }
    // The station abreast of a base station lies on the base normal.
    for sb in [-4.0, 12.0, 44.0, 95.0, 140.0, 170.0] {
        let so = inner.station_from_base_m(sb);
        let (fb, fo) = (base.frame(sb), inner.frame(so));
        let n = [-fb.tangent[1], fb.tangent[0], 0.0];
        for k in 0..3 {
            assert!(
                (fo.origin_m[k] - fb.origin_m[k] - d * n[k]).abs() < 1e-9,
                "{sb}"
            );
        }
    }
    // An offset of an offset is the offset by the sum.
    let twice = inner.offset(1.0);
    let once = base.offset(d + 1.0);
    assert!(dist(twice.frame(77.0).origin_m, once.frame(77.0).origin_m) < 1e-12);
    // Too far inside: an error, not a curve through its centre.
    assert!(matches!(
        base.try_offset(r),
        Err(AlignmentError::Offset { .. })
    ));
}

#[test]
fn continuous_at_the_tangent_points() {
    let a = Alignment::curve(15.0, 25.0, 50.0, -120.0, -0.1).unwrap();
    let eps = 1e-9;
    for s in [0.0, 15.0, 40.0, 90.0, 115.0, 130.0] {
        let (f0, f1) = (a.frame(s - eps), a.frame(s + eps));
        assert!(dist(f0.origin_m, f1.origin_m) < 3.0 * eps, "{s}");
        for (u, v) in [
            (f0.tangent, f1.tangent),
            (f0.lateral, f1.lateral),
            (f0.up, f1.up),
        ] {
            assert!(dist(u, v) < 1e-8, "{s}");
        }
        assert!((a.heading_rad(s - eps) - a.heading_rad(s + eps)).abs() < 1e-10);
        assert!((a.curvature_1_per_m(s - eps) - a.curvature_1_per_m(s + eps)).abs() < 1e-10);
        assert!((a.cant_rad(s - eps) - a.cant_rad(s + eps)).abs() < 1e-10);
    }
    // Curvature ramps linearly along the transition.
    assert!((a.curvature_1_per_m(15.0 + 12.5) - (-0.5 / 120.0)).abs() < 1e-15);
    assert!((a.cant_rad(15.0 + 12.5) - (-0.05)).abs() < 1e-15);
    // Symmetric curve: end heading = total turn = −(L_arc + L_tr)/R.
    let turn = -(50.0 + 25.0) / 120.0;
    assert!((a.heading_rad(200.0) - turn).abs() < 1e-13);
    // After the end: straight along the end heading.
    let (e, f) = (a.frame(130.0), a.frame(140.0));
    for k in 0..3 {
        assert!((f.origin_m[k] - e.origin_m[k] - 10.0 * e.tangent[k]).abs() < 1e-12);
    }
}

#[test]
fn frames_are_right_handed_and_canted() {
    let a = Alignment::curve(10.0, 20.0, 30.0, 200.0, 0.1).unwrap();
    for s in [-5.0, 5.0, 20.0, 45.0, 65.0, 90.0] {
        let f = a.frame(s);
        for v in [f.tangent, f.lateral, f.up] {
            assert!((dot(v, v) - 1.0).abs() < 1e-15);
        }
        assert!(dot(f.tangent, f.lateral).abs() < 1e-15);
        assert!(dot(f.up, f.lateral).abs() < 1e-15);
        assert!(dist(cross(f.tangent, f.lateral), f.up) < 1e-15);
        // Cant: the angle of `up` from the vertical, towards +lateral.
        let phi = a.cant_rad(s);
        assert!((f.up[2] - phi.cos()).abs() < 1e-15);
        assert!((f.lateral[2] + phi.sin()).abs() < 1e-15);
    }
    // Mid-arc of a left curve with positive cant: up leans to the left
    // (towards the centre of the curve), lateral dips there.
    let f = a.frame(45.0);
    let n = [-f.tangent[1], f.tangent[0], 0.0];
    assert!(dot(f.up, n) > 0.09);
}

#[test]
fn bad_elements_are_errors() {
    assert!(matches!(
        Alignment::new(&[Element::Tangent { length_m: 0.0 }]),
        Err(AlignmentError::Length { index: 0, .. })
    ));
    assert!(matches!(
        Alignment::new(&[
            Element::Tangent { length_m: 1.0 },
            Element::Arc {
                length_m: 1.0,
                radius_m: 0.0,
                cant_rad: 0.0
            }
        ]),
        Err(AlignmentError::Radius { index: 1, .. })
    ));
    assert!(matches!(
        Alignment::curve(1.0, 1.0, 1.0, 100.0, 2.0),
        Err(AlignmentError::Cant { .. })
    ));
}
