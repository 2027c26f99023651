//! What each structure needs on a robot, from the bounds alone (controller.md §5, §6b, §6c):
//! the report's side-by-side comparison, which shows why the momentum structure is the default.
//!
//! * momentum (6m): only λmin(M) ≥ Mm > 0; its loops then run at the rates of §7's constant
//!   maps, which depend on the period alone (h·aᵢ < 4, h·k1 < 2), not on the robot;
//! * paper (27b), with ε/(2γ) → 0: k1 > MM·CM/Mm; its velocity loop then runs at k1/Mm;
//! * paper (27c): αLm > MM²δ/2; its observer then runs at αLm/Mm;
//! * weighted (6w), sufficient for a scalar L: αLm > ½ sup‖Ṁ‖₂; observer rate αLm/Mm.

use crate::bounds::certified::{Bound, RegionBounds};
use serde::Serialize;

/// One requirement from the sampled estimates and from the certified bounds.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Need {
    pub sampled: f64,
    pub certified: f64,
}

/// The requirements of every structure (module documentation).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Requirements {
    /// (6m): the floor of λmin(M), which must be positive.
    pub momentum_m_min: Need,
    /// (27b): the smallest k1, N·m·s/rad.
    pub paper_k1: Need,
    /// k1/Mm at that k1, s⁻¹.
    pub paper_velocity_rate: Need,
    /// (27c): the smallest αLm.
    pub paper_alpha_l: Need,
    /// αLm/Mm at that αLm, s⁻¹.
    pub paper_observer_rate: Need,
    /// (6w), scalar L: the smallest αLm.
    pub weighted_alpha_l: Need,
    /// αLm/Mm at that αLm, s⁻¹.
    pub weighted_observer_rate: Need,
}

/// Reads one kind of value (sampled or certified) from a bound.
type Kind<'a> = &'a dyn Fn(&Bound) -> f64;

/// The requirements from both kinds of bound.
pub fn requirements(bounds: &RegionBounds) -> Requirements {
    let need = |f: &dyn Fn(Kind) -> f64| Need {
        sampled: f(&|b| b.sampled),
        certified: f(&|b| b.certified),
    };
    let b = bounds;
    Requirements {
        momentum_m_min: need(&|v| v(&b.m_eig_min)),
        paper_k1: need(&|v| v(&b.m_eig_max) * v(&b.c_norm_max) / v(&b.m_eig_min)),
        paper_velocity_rate: need(&|v| {
            v(&b.m_eig_max) * v(&b.c_norm_max) / (v(&b.m_eig_min) * v(&b.m_eig_min))
        }),
        paper_alpha_l: need(&|v| v(&b.m_eig_max).powi(2) * v(&b.minv_dot_norm_max) / 2.0),
        paper_observer_rate: need(&|v| {
            v(&b.m_eig_max).powi(2) * v(&b.minv_dot_norm_max) / (2.0 * v(&b.m_eig_min))
        }),
        weighted_alpha_l: need(&|v| v(&b.mdot_norm_max) / 2.0),
        weighted_observer_rate: need(&|v| v(&b.mdot_norm_max) / (2.0 * v(&b.m_eig_min))),
    }
}
