//! The robot's numbers as they enter the closed forms.
//!
//! URDF files carry values that are zero or one up to rounding: `rpy="1.5707963267948966 0 0"`
//! gives cos = 6·10⁻¹⁷ in a rotation matrix, composed fixed joints and xacro arithmetic leave
//! 10⁻¹⁷ m offsets. Kept, they would keep dead terms alive in every expression downstream, so
//! they are snapped before they become graph constants:
//!
//! * a rotation matrix whose every entry is within the unit tolerance of 0 or ±1 becomes that
//!   signed permutation, and a joint axis whose every component is becomes that coordinate
//!   axis — all or nothing, so that what is snapped stays exactly orthonormal;
//! * components of a position (origin, centre of mass) within the tolerance times the
//!   vector's length of 0 become 0, and so do entries of a body's rotational inertia within the
//!   tolerance times its largest entry (a frame rotated by a rounded right angle leaves them).
//!
//! The default tolerance [`ROUND_OFF_SNAP`] removes round-off only, so the closed forms
//! agree with the numeric reference (and with any other rigid-body library reading the same
//! file) to 10⁻⁹ relative, entry by entry. A URDF written with π/2 ≈ 1.5707963 (cos = 2.7·10⁻⁸)
//! keeps its dead terms under it; a larger tolerance (`dob model --snap 1e-7`) removes them
//! and changes the robot by about the tolerance, which is then the closed forms' accuracy.

use nalgebra::{Matrix3, Vector3};

/// The default tolerance: a few ulps of 1.
pub const ROUND_OFF_SNAP: f64 = 1e-15;

/// The nearest of 0, ±1 when within `tol`.
fn nearest_unit(x: f64, tol: f64) -> Option<f64> {
    [0.0, 1.0, -1.0]
        .into_iter()
        .find(|target| (x - target).abs() <= tol)
}

/// A joint axis: a coordinate axis when every component is within `tol` of 0 or ±1.
pub fn axis(v: &Vector3<f64>, tol: f64) -> Vector3<f64> {
    match (
        nearest_unit(v.x, tol),
        nearest_unit(v.y, tol),
        nearest_unit(v.z, tol),
    ) {
        (Some(x), Some(y), Some(z)) if x.abs() + y.abs() + z.abs() == 1.0 => Vector3::new(x, y, z),
        _ => *v,
    }
}

/// A rotation: a signed permutation when every entry is within `tol` of 0 or ±1.
pub fn rotation(m: &Matrix3<f64>, tol: f64) -> Matrix3<f64> {
    let snapped = m.map(|x| nearest_unit(x, tol).unwrap_or(f64::NAN));
    let is_signed_permutation = snapped.iter().all(|x| !x.is_nan())
        && (0..3)
            .all(|i| snapped.row(i).abs().sum() == 1.0 && snapped.column(i).abs().sum() == 1.0);
    if is_signed_permutation {
        snapped
    } else {
        *m
    }
}

/// A position with its negligible components (relative to its length) zeroed.
pub fn position(v: &Vector3<f64>, tol: f64) -> Vector3<f64> {
    let scale = v.norm();
    v.map(|x| if x.abs() <= tol * scale { 0.0 } else { x })
}

/// A rotational inertia with its negligible entries (relative to its largest) zeroed, kept
/// symmetric.
pub fn inertia(m: &Matrix3<f64>, tol: f64) -> Matrix3<f64> {
    let scale = m.amax();
    let sym = (m + m.transpose()) * 0.5;
    sym.map(|x| if x.abs() <= tol * scale { 0.0 } else { x })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;

    #[test]
    // The rounded values of π/2 are the point of the test: URDF files are written with them.
    #[allow(clippy::approx_constant)]
    fn snaps_right_angles_all_or_nothing() {
        let exact = Rotation3::from_euler_angles(std::f64::consts::FRAC_PI_2, 0.0, 0.0);
        let snapped = rotation(exact.matrix(), ROUND_OFF_SNAP);
        assert_eq!(
            snapped,
            Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0)
        );
        // 1.5708: sin is within 1e-9 of 1 but cos = −3.7e-6 is not: nothing is snapped.
        let rounded = Rotation3::from_euler_angles(1.5708, 0.0, 0.0);
        assert_eq!(rotation(rounded.matrix(), 1e-9), *rounded.matrix());
        let seven_digits = Rotation3::from_euler_angles(1.5707963, 0.0, 0.0);
        assert_eq!(
            rotation(seven_digits.matrix(), ROUND_OFF_SNAP),
            *seven_digits.matrix()
        );
        assert_eq!(rotation(seven_digits.matrix(), 1e-7), snapped);
    }

    #[test]
    fn snaps_axes_lengths_and_relative_inertia_entries() {
        assert_eq!(
            axis(&Vector3::new(1e-17, 0.0, 1.0), ROUND_OFF_SNAP),
            Vector3::z()
        );
        let tilted = Vector3::new(0.6, 0.0, 0.8);
        assert_eq!(axis(&tilted, ROUND_OFF_SNAP), tilted);
        let p = position(&Vector3::new(3e-17, 1e-6, 0.2), ROUND_OFF_SNAP);
        assert_eq!(p, Vector3::new(0.0, 1e-6, 0.2));
        let m = Matrix3::new(2.0, 1e-17, 0.0, 1e-17, 2.0, 0.3, 0.0, 0.3, 1.0);
        let s = inertia(&m, ROUND_OFF_SNAP);
        assert_eq!(s[(0, 1)], 0.0);
        assert_eq!(s[(1, 2)], 0.3);
    }
}
