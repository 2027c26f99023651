//! Numeric spatial (6-D) vector algebra for rigid bodies, after R. Featherstone, *Rigid Body
//! Dynamics Algorithms* (Springer 2008), ch. 2, with Pinocchio's frame-action vocabulary.
//!
//! Kept apart from the algorithms of [`crate::rbd`], which are written in terms of these types.
//!
//! Conventions:
//! * a 6-vector stacks (angular; linear), Featherstone's order: a [`Motion`] is (ω; v), v the
//!   velocity of the body-fixed point at the frame origin; a [`Force`] is (n; f), n the moment
//!   about the frame origin;
//! * a [`Transform`] is the pose of a frame b in a frame a (`x_a = R x_b + p`, Pinocchio's `aMb`);
//!   its `act_*` methods re-express a quantity given in b in a, its `inv_act_*` methods go back;
//! * a [`SpatialInertia`] is stored by its ten linear parameters (mass, first moment, rotational
//!   inertia about the frame origin), so sums and derivatives of inertias stay in the same type.

mod force;
mod inertia;
mod motion;
mod transform;

pub use force::Force;
pub use inertia::SpatialInertia;
pub use motion::Motion;
pub use transform::Transform;

use nalgebra::{Matrix3, Vector3};

/// The cross-product matrix `[a]×` with `[a]× b = a × b`.
pub fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}
