//! The inputs and output quantities of the closed forms (controller.md §2–§4, §6c).

use crate::expr::{Symbol, SymbolInfo, Var};

/// Joint positions q (an angle for revolute joints: sin q_i and cos q_i print as s_i, c_i).
pub const Q: Symbol = Symbol::new(&SymbolInfo {
    text: "q",
    latex: "q",
    latex_subscript: "",
    angle: true,
});

/// Joint velocities q̇.
pub const QD: Symbol = Symbol::new(&SymbolInfo {
    text: "qd",
    latex: "\\dot q",
    latex_subscript: "",
    angle: false,
});

/// Reference velocities q̇r = q̇d − Λ z1 (controller.md §2).
pub const QD_R: Symbol = Symbol::new(&SymbolInfo {
    text: "qdr",
    latex: "\\dot q",
    latex_subscript: "r,",
    angle: false,
});

/// Reference accelerations q̈r = q̈d − Λ (q̇ − q̇d) (controller.md §2).
pub const QDD_R: Symbol = Symbol::new(&SymbolInfo {
    text: "qddr",
    latex: "\\ddot q",
    latex_subscript: "r,",
    angle: false,
});

/// Applied joint torques τ.
pub const TAU: Symbol = Symbol::new(&SymbolInfo {
    text: "tau",
    latex: "\\tau",
    latex_subscript: "",
    angle: false,
});

/// The disturbance estimate τ̂d of eq. (4).
pub const TAU_HAT: Symbol = Symbol::new(&SymbolInfo {
    text: "tauhat",
    latex: "\\hat\\tau",
    latex_subscript: "d,",
    angle: false,
});

/// The filtered velocity error z2 of controller.md §2, an input of the product M(q)·z2 that the
/// weighted observer (4w) needs.
pub const Z2: Symbol = Symbol::new(&SymbolInfo {
    text: "z2_",
    latex: "z",
    latex_subscript: "2,",
    angle: false,
});

/// M(q)·z2.
pub const MASS_Z2: Symbol = Symbol::new(&SymbolInfo {
    text: "Mz2",
    latex: "(M z_2)",
    latex_subscript: "",
    angle: false,
});

/// M(q).
pub const MASS: Symbol = Symbol::new(&SymbolInfo {
    text: "M",
    latex: "M",
    latex_subscript: "",
    angle: false,
});

/// M(q)⁻¹.
pub const MASS_INVERSE: Symbol = Symbol::new(&SymbolInfo {
    text: "Minv",
    latex: "M^{-1}",
    latex_subscript: "",
    angle: false,
});

/// C(q, q̇).
pub const CORIOLIS: Symbol = Symbol::new(&SymbolInfo {
    text: "C",
    latex: "C",
    latex_subscript: "",
    angle: false,
});

/// G(q).
pub const GRAVITY: Symbol = Symbol::new(&SymbolInfo {
    text: "G",
    latex: "G",
    latex_subscript: "",
    angle: false,
});

/// τ_ref = M q̈r + C q̇r + G.
pub const TAU_REF: Symbol = Symbol::new(&SymbolInfo {
    text: "tau_ref",
    latex: "\\tau",
    latex_subscript: "\\mathrm{ref},",
    angle: false,
});

/// â of eq. (3).
pub const ACCEL: Symbol = Symbol::new(&SymbolInfo {
    text: "accel",
    latex: "\\hat a",
    latex_subscript: "",
    angle: false,
});

/// The generalised momentum p = M(q) q̇ (controller.md §6c).
pub const MOMENTUM: Symbol = Symbol::new(&SymbolInfo {
    text: "momentum",
    latex: "p",
    latex_subscript: "",
    angle: false,
});

/// Cᵀ(q, q̇) q̇ = ∂T/∂q of controller.md eq. (7).
pub const CORIOLIS_TRANSPOSE: Symbol = Symbol::new(&SymbolInfo {
    text: "coriolis_transpose",
    latex: "(C^\\top \\dot q)",
    latex_subscript: "",
    angle: false,
});

/// Values of the robot-state inputs, one slice per symbol (empty slices for inputs a closed
/// form does not use).
#[derive(Clone, Copy, Debug, Default)]
pub struct StateInputs<'a> {
    pub q: &'a [f64],
    pub qd: &'a [f64],
    pub qd_r: &'a [f64],
    pub qdd_r: &'a [f64],
    pub tau: &'a [f64],
    pub tau_hat: &'a [f64],
}

impl StateInputs<'_> {
    /// The value of input `v`.
    ///
    /// # Panics
    /// If `v` is not a robot-state input or its slice is too short (a bug of the caller).
    pub fn value(&self, v: Var) -> f64 {
        let slices = [
            (Q, self.q),
            (QD, self.qd),
            (QD_R, self.qd_r),
            (QDD_R, self.qdd_r),
            (TAU, self.tau),
            (TAU_HAT, self.tau_hat),
        ];
        let (_, values) = slices
            .iter()
            .find(|(s, _)| *s == v.symbol())
            .unwrap_or_else(|| panic!("{v} is not a robot-state input"));
        values[v.index()]
    }
}
