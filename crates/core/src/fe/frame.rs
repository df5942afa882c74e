//! Element local axes and rigid offsets.
//!
//! A local frame is a rotation R whose rows are the local axes (e_x, e_y,
//! e_z) in global coordinates: local = R · global. A rigid offset r from a
//! node to a point P moves P by u_P = u_n + θ_n × r (small rotations), i.e.
//! \[u_P; θ_P\] = E(r) \[u_n; θ_n\] with E(r) = \[I −\[r\]×; 0 I\].

use nalgebra::{Matrix3, SMatrix, Vector3};

/// 3-vector in global coordinates.
pub type Vec3 = Vector3<f64>;
/// 6 × 6 block.
pub type Mat6 = SMatrix<f64, 6, 6>;

/// Local frame of a member along `axis` (need not be unit). The local z
/// axis lies in the plane of the axis and the global vertical; for members
/// within 1° of vertical (piers) local y is global y and local z global −x,
/// so a pier section's `width_m` is lateral. For horizontal members along
/// +x the frame is the global one.
pub fn member_frame(axis: Vec3) -> Matrix3<f64> {
    let ex = axis.normalize();
    let up = Vec3::z();
    let reference = if ex.cross(&up).norm() < (1.0f64.to_radians()).sin() {
        -Vec3::x()
    } else {
        up
    };
    let ey = reference.cross(&ex).normalize();
    let ez = ex.cross(&ey);
    Matrix3::from_rows(&[ex.transpose(), ey.transpose(), ez.transpose()])
}

/// Skew matrix \[r\]× with \[r\]× a = r × a.
pub fn skew(r: &Vec3) -> Matrix3<f64> {
    Matrix3::new(0.0, -r.z, r.y, r.z, 0.0, -r.x, -r.y, r.x, 0.0)
}

/// The rigid-offset map E(r): node DOFs → DOFs of the point at offset `r`.
pub fn offset_map(r: &Vec3) -> Mat6 {
    let mut e = Mat6::identity();
    e.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-skew(r)));
    e
}

/// Block-diagonal rotation of one node's six DOFs.
pub fn rotate6(r: &Matrix3<f64>) -> Mat6 {
    let mut t = Mat6::zeros();
    t.fixed_view_mut::<3, 3>(0, 0).copy_from(r);
    t.fixed_view_mut::<3, 3>(3, 3).copy_from(r);
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_of_the_bridge_members() {
        // Track beam along +x: the global frame.
        let r = member_frame(Vec3::new(3.0, 0.0, 0.0));
        assert!((r - Matrix3::identity()).norm() < 1e-15);
        // Pier along +z: local y = global y, local z = −x.
        let r = member_frame(Vec3::new(0.0, 0.0, 7.0));
        assert!((r.row(1).transpose() - Vec3::y()).norm() < 1e-15);
        assert!((r.row(2).transpose() + Vec3::x()).norm() < 1e-15);
        // Cross-beam along −y: local z stays vertical.
        let r = member_frame(Vec3::new(0.0, -3.7, 0.0));
        assert!((r.row(2).transpose() - Vec3::z()).norm() < 1e-15);
        // Always a proper rotation.
        for a in [Vec3::new(1.0, 2.0, 3.0), Vec3::new(0.0, 0.0, -1.0)] {
            let r = member_frame(a);
            assert!((r * r.transpose() - Matrix3::identity()).norm() < 1e-14);
            assert!((r.determinant() - 1.0).abs() < 1e-14);
        }
    }

    #[test]
    fn offset_map_is_the_small_rotation_kinematics() {
        let r = Vec3::new(0.3, -0.2, 1.5);
        let theta = Vec3::new(1e-3, -2e-3, 0.5e-3);
        let mut q = nalgebra::SVector::<f64, 6>::zeros();
        q.fixed_rows_mut::<3>(3).copy_from(&theta);
        let p = offset_map(&r) * q;
        let expected = theta.cross(&r);
        assert!((p.fixed_rows::<3>(0) - expected).norm() < 1e-18);
    }
}
