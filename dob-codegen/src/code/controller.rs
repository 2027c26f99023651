//! The controller of the emitted crate: the discretisation of `dob_design::controller`
//! (controller.md §2–§4, §6b, §7) written out for one robot.
//!
//! The step is one function: the torque phase of the whole-step closed form (the reference
//! torque and M·z2, with every sin/cos and rotation computed once), the control law and the
//! saturation, then the acceleration phase (â of eq. (3) for the applied torque, reusing the
//! torque phase's subexpressions), then the observer update. The phases are the operations of
//! one lowered form split by whether they read the applied torque
//! (`dob_design::expr::Ir::depends_on`).
//!
//! The momentum structure's step (controller.md §6c, §7) is one pass of one lowered form too:
//! the reference torque read at the acceleration q̈r − k1 z2 (law (2m)), p, Cᵀq̇ and G; then the
//! estimates and the update of the observer (4m) with the momentum rate r of eq. (7). It forms
//! no â and no product with M.

use super::dynamics::state_input;
use super::straight_line::Lines;
use dob_design::dynamics::symbols::{
    ACCEL, CORIOLIS_TRANSPOSE, GRAVITY, MASS_Z2, MOMENTUM, QDD_R, TAU, TAU_HAT, TAU_REF,
};
use dob_design::expr::{Ir, Label, Var};
use proc_macro2::{Literal, TokenStream};
use quote::quote;

/// The fixed items: `Structure`, `Reference`, `Gains` with `cast`, and the array helpers.
pub fn items() -> TokenStream {
    let reference = reference();
    let helpers = helpers();
    quote! {
        /// Which observer coupling ζ̇ carries: −(γ/α)·z2 (the paper's, eq. (4)) or
        /// −(γ/α)·M(q)·z2 (the inertia-weighted one, eq. (4w)).
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum Structure {
            Paper,
            Weighted,
        }

        #reference

        /// The gains of the control law (2) and of the observer (4)/(4w), (5), and the effort
        /// limits (±effort per joint; infinity for none). K2 = 0 gives the stage-1 observer.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Gains<T> {
            pub lambda: [[T; DOF]; DOF],
            pub k1: [[T; DOF]; DOF],
            pub l: [[T; DOF]; DOF],
            pub k2: [[T; DOF]; DOF],
            pub gamma: T,
            pub alpha: T,
            pub effort: [T; DOF],
            pub structure: Structure,
        }

        impl<T: Real> Gains<T> {
            /// The same gains in another precision.
            pub fn cast<U: Real>(&self) -> Gains<U> {
                let m = |a: &[[T; DOF]; DOF]| a.map(|row| row.map(|x| U::from_f64(x.to_f64())));
                Gains {
                    lambda: m(&self.lambda),
                    k1: m(&self.k1),
                    l: m(&self.l),
                    k2: m(&self.k2),
                    gamma: U::from_f64(self.gamma.to_f64()),
                    alpha: U::from_f64(self.alpha.to_f64()),
                    effort: self.effort.map(|x| U::from_f64(x.to_f64())),
                    structure: self.structure,
                }
            }
        }

        #helpers

        /// What the last step left to correct when the drive reports another torque.
        #[derive(Clone, Copy, Debug)]
        struct Last<T> {
            q: [T; DOF],
            qd: [T; DOF],
            tau_hat: [T; DOF],
            drift: [T; DOF],
            zeta: [T; DOF],
            chi: [T; DOF],
        }
    }
}

/// `Reference`.
fn reference() -> TokenStream {
    quote! {
        /// The reference trajectory at one instant: q_d, q̇_d, q̈_d.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Reference<T> {
            pub q: [T; DOF],
            pub qd: [T; DOF],
            pub qdd: [T; DOF],
        }
    }
}

/// The array helpers `mat_vec`, `zip_with`, `finite`.
fn helpers() -> TokenStream {
    let entrywise = entrywise_helpers();
    quote! {
        /// A·x.
        fn mat_vec<T: Real>(a: &[[T; DOF]; DOF], x: &[T; DOF]) -> [T; DOF] {
            let mut out = [T::from_f64(0.0); DOF];
            for (o, row) in out.iter_mut().zip(a.iter()) {
                *o = row
                    .iter()
                    .zip(x.iter())
                    .fold(T::from_f64(0.0), |acc, (&r, &v)| acc + r * v);
            }
            out
        }

        #entrywise
    }
}

/// The entrywise array helpers `zip_with`, `finite`.
fn entrywise_helpers() -> TokenStream {
    quote! {
        /// The entrywise combination f(a_i, b_i).
        fn zip_with<T: Real>(a: &[T; DOF], b: &[T; DOF], f: impl Fn(T, T) -> T) -> [T; DOF] {
            let mut out = [T::from_f64(0.0); DOF];
            for ((o, &x), &y) in out.iter_mut().zip(a.iter()).zip(b.iter()) {
                *o = f(x, y);
            }
            out
        }

        /// Whether every entry is finite (every entry tested, no early exit: the test
        /// vectorises).
        fn finite<T: Real>(x: &[T; DOF]) -> bool {
            x.iter().fold(true, |all, v| all & v.is_finite())
        }
    }
}

/// The fixed items of a momentum crate: `Reference`, `Gains` (the diagonal of Λ, the scalar
/// k1, the diagonals of A and B, γ, α, the effort limits) with `cast`, and the entrywise array
/// helpers (every gain of the structure is diagonal or scalar: no matrix product is formed).
pub fn momentum_items() -> TokenStream {
    let reference = reference();
    let helpers = entrywise_helpers();
    quote! {
        #reference

        /// The gains of the control law (2m) (K1 = k1·M(q)) and of the momentum observer (4m),
        /// and the effort limits (±effort per joint; infinity for none). `lambda`, `a` and `b`
        /// are the diagonals of Λ (s⁻¹), A (s⁻¹) and B (s⁻²); B = 0 gives the stage-1 observer.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Gains<T> {
            pub lambda: [T; DOF],
            pub k1: T,
            pub a: [T; DOF],
            pub b: [T; DOF],
            pub gamma: T,
            pub alpha: T,
            pub effort: [T; DOF],
        }

        impl<T: Real> Gains<T> {
            /// The same gains in another precision.
            pub fn cast<U: Real>(&self) -> Gains<U> {
                let v = |a: &[T; DOF]| a.map(|x| U::from_f64(x.to_f64()));
                Gains {
                    lambda: v(&self.lambda),
                    k1: U::from_f64(self.k1.to_f64()),
                    a: v(&self.a),
                    b: v(&self.b),
                    gamma: U::from_f64(self.gamma.to_f64()),
                    alpha: U::from_f64(self.alpha.to_f64()),
                    effort: v(&self.effort),
                }
            }
        }

        #helpers

        /// diag(d)·x.
        fn scale<T: Real>(d: &[T; DOF], x: &[T; DOF]) -> [T; DOF] {
            zip_with(d, x, |a, b| a * b)
        }

        /// What the last step left to correct when the drive reports another torque: the
        /// momentum rate r = τ + (Cᵀq̇ − G − τ̂d) of eq. (7) is τ plus a part the torque does not
        /// change.
        #[derive(Clone, Copy, Debug)]
        struct Last<T> {
            /// Cᵀ(q, q̇) q̇ − G(q) − τ̂d at the step's measurement.
            unforced: [T; DOF],
            drift: [T; DOF],
            zeta: [T; DOF],
            chi: [T; DOF],
        }
    }
}

/// The `Controller` with its step, from the whole-step lowered form `step` (blocks τ_ref,
/// M·z2 and â); `Controller::applied_torque` calls the crate's `forward_dynamics`.
pub fn controller(step: &Ir) -> TokenStream {
    let late = step.depends_on(|v| v.symbol() == TAU || v.symbol() == TAU_HAT);
    let mut lines = Lines::new(step, &state_input);
    let torque_phase = lines.statements((0..late.len()).filter(|&k| !late[k]));
    let accel_phase = lines.statements((0..late.len()).filter(|&k| late[k]));
    let block = |symbol| {
        step.block(Label::of(symbol))
            .expect("the step computes τ_ref, M·z2 and â")
    };
    let torque_provenance = [block(TAU_REF), block(MASS_Z2)].map(|b| lines.block_provenance(b));
    let accel_provenance = lines.block_provenance(block(ACCEL));
    let (tau_ref, mass_z2, a_hat) = (
        lines.block(block(TAU_REF)),
        lines.block(block(MASS_Z2)),
        lines.block(block(ACCEL)),
    );
    let shared = shared_methods();
    quote! {
        /// The discrete-time controller of controller.md §2–§4 and §6b (see the crate
        /// documentation for the discretisation, the start, the applied torque and faults).
        #[derive(Clone, Debug)]
        pub struct Controller<T> {
            gains: Gains<T>,
            /// α·L, formed once.
            alpha_l: [[T; DOF]; DOF],
            dt: T,
            zeta: [T; DOF],
            chi: [T; DOF],
            started: bool,
            tau_hat: [T; DOF],
            held: [T; DOF],
            last: Option<Last<T>>,
            faults: u32,
        }

        impl<T: Real> Controller<T> {
            /// A controller with these gains and sampling period `dt` (s); not started: the
            /// first `step` starts it from its own velocity, as `reset` would.
            pub fn new(gains: Gains<T>, dt: T) -> Self {
                let alpha_l = gains.l.map(|row| row.map(|x| gains.alpha * x));
                let zero = [T::from_f64(0.0); DOF];
                Controller {
                    gains,
                    alpha_l,
                    dt,
                    zeta: zero,
                    chi: zero,
                    started: false,
                    tau_hat: zero,
                    held: zero,
                    last: None,
                    faults: 0,
                }
            }

            /// The start of §4 at the measured state: ζ = αL q̇, χ = K2 q̇, so that τ̂d = η̂ = 0
            /// and the next step returns M q̈r + C q̇r + G − K1 z2 (saturated). The start
            /// depends on q̇ alone; `q` is accepted for symmetry with `step`.
            pub fn reset(&mut self, _q: &[T; DOF], qd: &[T; DOF]) {
                if finite(qd) {
                    self.zeta = mat_vec(&self.alpha_l, qd);
                    self.chi = mat_vec(&self.gains.k2, qd);
                    self.started = true;
                    self.last = None;
                }
            }

            /// One sampling step: the torque to apply (saturated to the effort limits), and
            /// the observer advanced by one period. A non-finite measurement, reference or
            /// result is a fault: the last returned torque (zero before any) is returned
            /// again and the observer state is left untouched.
            pub fn step(&mut self, q: &[T; DOF], qd: &[T; DOF], reference: &Reference<T>) -> [T; DOF] {
                if !(finite(q) && finite(qd) && finite(&reference.q) && finite(&reference.qd) && finite(&reference.qdd)) {
                    return self.fault();
                }
                let g = &self.gains;
                let (zeta, chi) = if self.started {
                    (self.zeta, self.chi)
                } else {
                    (mat_vec(&self.alpha_l, qd), mat_vec(&g.k2, qd))
                };
                __dob_comment!("1. The errors z1, z2 and the reference signals q̇r, q̈r (controller.md §2).");
                let z1 = zip_with(q, &reference.q, |a, b| a - b);
                let velocity_error = zip_with(qd, &reference.qd, |a, b| a - b);
                let lambda_z1 = mat_vec(&g.lambda, &z1);
                let z2 = zip_with(&velocity_error, &lambda_z1, |a, b| a + b);
                let qd_r = zip_with(&reference.qd, &lambda_z1, |a, b| a - b);
                let qdd_r = zip_with(&reference.qdd, &mat_vec(&g.lambda, &velocity_error), |a, b| a - b);
                __dob_comment!("2. The estimates τ̂d = ζ − αL q̇ and η̂ = χ − K2 q̇ (controller.md eqs. (4), (5)).");
                let tau_hat = zip_with(&zeta, &mat_vec(&self.alpha_l, qd), |a, b| a - b);
                let eta_hat = zip_with(&chi, &mat_vec(&g.k2, qd), |a, b| a - b);
                __dob_comment!("3. The control law (2), τ = M q̈r + C q̇r + G − K1 z2 + τ̂d, then the saturation; the closed forms of τ_ref = M q̈r + C q̇r + G and M z2 (controller.md eq. (4w)) in one pass.");
                #torque_phase
                __dob_comment!("τ_ref and M z2.");
                #(#torque_provenance)*
                let tau_ref: [T; DOF] = #tau_ref;
                let mass_z2: [T; DOF] = #mass_z2;
                let k1_z2 = mat_vec(&g.k1, &z2);
                let commanded = zip_with(&zip_with(&tau_ref, &k1_z2, |a, b| a - b), &tau_hat, |a, b| a + b);
                let tau = zip_with(&commanded, &g.effort, |t, e| {
                    if t > e { e } else if t < -e { -e } else { t }
                });
                __dob_comment!("4. â = M⁻¹(τ − C q̇ − G − τ̂d) (controller.md eq. (3)) for the torque actually applied, reusing the subexpressions of step 3.");
                #accel_phase
                __dob_comment!("â.");
                #accel_provenance
                let a_hat: [T; DOF] = #a_hat;
                __dob_comment!("5. One forward-Euler period of the observer (controller.md eqs. (4), (4w), (5) and §7).");
                let coupling = g.gamma / g.alpha;
                let weighted = match g.structure {
                    Structure::Paper => z2,
                    Structure::Weighted => mass_z2,
                };
                let drift = zip_with(&eta_hat, &weighted, |e, w| e - w * coupling);
                let (next_zeta, next_chi) = self.advance(&zeta, &chi, &drift, &a_hat);
                if !(finite(&commanded) && finite(&a_hat) && finite(&next_zeta) && finite(&next_chi)) {
                    return self.fault();
                }
                self.last = Some(Last { q: *q, qd: *qd, tau_hat, drift, zeta, chi });
                self.zeta = next_zeta;
                self.chi = next_chi;
                self.started = true;
                self.tau_hat = tau_hat;
                self.held = tau;
                tau
            }

            /// ζ + h(d + αL â), χ + h K2 â.
            fn advance(&self, zeta: &[T; DOF], chi: &[T; DOF], drift: &[T; DOF], a_hat: &[T; DOF]) -> ([T; DOF], [T; DOF]) {
                let dt = self.dt;
                let rate = zip_with(drift, &mat_vec(&self.alpha_l, a_hat), |a, b| a + b);
                (
                    zip_with(zeta, &rate, |z, r| z + r * dt),
                    zip_with(chi, &mat_vec(&self.gains.k2, a_hat), |c, r| c + r * dt),
                )
            }

            /// Tells the controller that the drive applied `tau` instead of the torque its
            /// last step returned (its own limits, a measured current): the last observer
            /// update is redone with â (3) at `tau`, exactly as if the step had applied it.
            /// Returns false, changing nothing, when there is no update to correct (before
            /// any step, after a reset or a fault) or `tau` is not finite.
            pub fn applied_torque(&mut self, tau: &[T; DOF]) -> bool {
                let Some(last) = self.last else {
                    return false;
                };
                if !finite(tau) {
                    return false;
                }
                __dob_comment!("â of eq. (3) is the forward dynamics at the torque less the disturbance estimate.");
                let applied = zip_with(tau, &last.tau_hat, |t, d| t - d);
                let a_hat = forward_dynamics(&last.q, &last.qd, &applied);
                let (zeta, chi) = self.advance(&last.zeta, &last.chi, &last.drift, &a_hat);
                if !(finite(&zeta) && finite(&chi)) {
                    return false;
                }
                self.zeta = zeta;
                self.chi = chi;
                true
            }

            #shared
        }
    }
}

/// The `Controller` of a momentum crate, from the lowered form `step` with the blocks τ_ref, p,
/// Cᵀq̇ and G (its q̈r input is read from the array `acceleration` = q̈r − k1 z2).
pub fn momentum_controller(step: &Ir) -> TokenStream {
    let input = |v: Var| {
        if v.symbol() == QDD_R {
            let i = Literal::usize_unsuffixed(v.index());
            quote!(acceleration[#i])
        } else {
            state_input(v)
        }
    };
    let mut lines = Lines::new(step, &input);
    let body = lines.all();
    let blocks = [TAU_REF, MOMENTUM, CORIOLIS_TRANSPOSE, GRAVITY].map(|symbol| {
        step.block(Label::of(symbol))
            .expect("the momentum step computes τ_ref, p, Cᵀq̇ and G")
    });
    let provenance = blocks.map(|b| lines.block_provenance(b));
    let [tau_ref, momentum, coriolis_t, gravity] = blocks.map(|b| lines.block(b));
    let shared = shared_methods();
    quote! {
        /// The discrete-time controller of the momentum structure, controller.md §6c and §7:
        /// the law (2m), τ = M(q)(q̈r − k1 z2) + C(q, q̇) q̇r + G(q) + τ̂d, with the momentum
        /// observer (4m) on p = M(q) q̇ driven by the momentum rate r = τ + Cᵀq̇ − G − τ̂d of
        /// eq. (7) (see the crate documentation for the start, the applied torque and faults).
        #[derive(Clone, Debug)]
        pub struct Controller<T> {
            gains: Gains<T>,
            /// γ/α, the weight of the coupling term of (4m), formed once.
            coupling: T,
            dt: T,
            zeta: [T; DOF],
            chi: [T; DOF],
            started: bool,
            tau_hat: [T; DOF],
            held: [T; DOF],
            last: Option<Last<T>>,
            faults: u32,
        }

        impl<T: Real> Controller<T> {
            /// A controller with these gains and sampling period `dt` (s); not started: the
            /// first `step` starts it from its own measurement, as `reset` would.
            pub fn new(gains: Gains<T>, dt: T) -> Self {
                let zero = [T::from_f64(0.0); DOF];
                Controller {
                    coupling: gains.gamma / gains.alpha,
                    gains,
                    dt,
                    zeta: zero,
                    chi: zero,
                    started: false,
                    tau_hat: zero,
                    held: zero,
                    last: None,
                    faults: 0,
                }
            }

            /// The start of §6c at the measured state: ζ = A p, χ = B p with p = M(q) q̇, so
            /// that τ̂d = η̂ = 0 and the next step returns M(q̈r − k1 z2) + C q̇r + G (saturated).
            /// A non-finite measurement is ignored.
            pub fn reset(&mut self, q: &[T; DOF], qd: &[T; DOF]) {
                if finite(q) && finite(qd) {
                    let p = momentum(q, qd);
                    if finite(&p) {
                        self.zeta = scale(&self.gains.a, &p);
                        self.chi = scale(&self.gains.b, &p);
                        self.started = true;
                        self.last = None;
                    }
                }
            }

            /// One sampling step (§7): the torque to apply (saturated to the effort limits),
            /// and the observer advanced by one period. A non-finite measurement, reference or
            /// result is a fault: the last returned torque (zero before any) is returned again
            /// and the observer state is left untouched.
            pub fn step(&mut self, q: &[T; DOF], qd: &[T; DOF], reference: &Reference<T>) -> [T; DOF] {
                if !(finite(q) && finite(qd) && finite(&reference.q) && finite(&reference.qd) && finite(&reference.qdd)) {
                    return self.fault();
                }
                let g = &self.gains;
                __dob_comment!("1. The errors z1, z2 and the reference signals q̇r, q̈r (controller.md §2), Λ = diag(λ).");
                let z1 = zip_with(q, &reference.q, |a, b| a - b);
                let velocity_error = zip_with(qd, &reference.qd, |a, b| a - b);
                let lambda_z1 = scale(&g.lambda, &z1);
                let z2 = zip_with(&velocity_error, &lambda_z1, |a, b| a + b);
                let qd_r = zip_with(&reference.qd, &lambda_z1, |a, b| a - b);
                let qdd_r = zip_with(&reference.qdd, &scale(&g.lambda, &velocity_error), |a, b| a - b);
                __dob_comment!("2. The acceleration the law (2m) asks for: q̈r − k1 z2 (controller.md §6c).");
                let k1 = g.k1;
                let acceleration = zip_with(&qdd_r, &z2, |a, z| a - k1 * z);
                __dob_comment!("3. One pass of the closed forms, sharing their subexpressions: τ_ref = M(q̈r − k1 z2) + C q̇r + G (the Slotine–Li pass of controller.md §3 at that acceleration, law (2m)), p = M q̇ (§6c), Cᵀq̇ (eq. (7)) and G.");
                #body
                __dob_comment!("τ_ref, p, Cᵀq̇ and G.");
                #(#provenance)*
                let tau_ref: [T; DOF] = #tau_ref;
                let p: [T; DOF] = #momentum;
                let coriolis_t: [T; DOF] = #coriolis_t;
                let gravity_q: [T; DOF] = #gravity;
                __dob_comment!("4. The estimates of (4m): τ̂d = ζ − A p, η̂ = χ − B p, with A p and B p formed once; the start ζ = A p, χ = B p makes them exactly zero.");
                let a_p = scale(&g.a, &p);
                let b_p = scale(&g.b, &p);
                let (zeta, chi) = if self.started { (self.zeta, self.chi) } else { (a_p, b_p) };
                let tau_hat = zip_with(&zeta, &a_p, |z, x| z - x);
                let eta_hat = zip_with(&chi, &b_p, |c, x| c - x);
                __dob_comment!("5. The law (2m), τ = τ_ref + τ̂d, then the saturation to the effort limits.");
                let commanded = zip_with(&tau_ref, &tau_hat, |a, b| a + b);
                let tau = zip_with(&commanded, &g.effort, |t, e| {
                    if t > e { e } else if t < -e { -e } else { t }
                });
                __dob_comment!("6. The momentum rate r = τ + Cᵀq̇ − G − τ̂d of eq. (7) for the torque actually applied, and one forward-Euler period of the observer (4m) (controller.md §7).");
                let bias = zip_with(&coriolis_t, &gravity_q, |c, gr| c - gr);
                let unforced = zip_with(&bias, &tau_hat, |b, d| b - d);
                let rate = zip_with(&unforced, &tau, |u, t| u + t);
                let coupling = self.coupling;
                let drift = zip_with(&eta_hat, &z2, |e, z| e - z * coupling);
                let (next_zeta, next_chi) = self.advance(&zeta, &chi, &drift, &rate);
                __dob_comment!("r needs no check of its own: χ⁺ = χ + h B r is finite only where r is.");
                if !(finite(&commanded) && finite(&next_zeta) && finite(&next_chi)) {
                    return self.fault();
                }
                self.last = Some(Last { unforced, drift, zeta, chi });
                self.zeta = next_zeta;
                self.chi = next_chi;
                self.started = true;
                self.tau_hat = tau_hat;
                self.held = tau;
                tau
            }

            /// ζ + h(d + A r), χ + h B r.
            fn advance(&self, zeta: &[T; DOF], chi: &[T; DOF], drift: &[T; DOF], rate: &[T; DOF]) -> ([T; DOF], [T; DOF]) {
                let dt = self.dt;
                let zeta_rate = zip_with(drift, &scale(&self.gains.a, rate), |a, b| a + b);
                (
                    zip_with(zeta, &zeta_rate, |z, r| z + r * dt),
                    zip_with(chi, &scale(&self.gains.b, rate), |c, r| c + r * dt),
                )
            }

            /// Tells the controller that the drive applied `tau` instead of the torque its
            /// last step returned (its own limits, a measured current): the last observer
            /// update is redone with the momentum rate r (7) at `tau`, exactly as if the step
            /// had applied it. Returns false, changing nothing, when there is no update to
            /// correct (before any step, after a reset or a fault) or `tau` is not finite.
            pub fn applied_torque(&mut self, tau: &[T; DOF]) -> bool {
                let Some(last) = self.last else {
                    return false;
                };
                if !finite(tau) {
                    return false;
                }
                let rate = zip_with(&last.unforced, tau, |u, t| u + t);
                let (zeta, chi) = self.advance(&last.zeta, &last.chi, &last.drift, &rate);
                if !(finite(&zeta) && finite(&chi)) {
                    return false;
                }
                self.zeta = zeta;
                self.chi = chi;
                true
            }

            #shared
        }
    }
}

/// The methods every structure's `Controller` has alike: the fault path, the disturbance
/// estimate and the fault count.
fn shared_methods() -> TokenStream {
    quote! {
        /// The fault path: the held torque, nothing else changes but the count.
        fn fault(&mut self) -> [T; DOF] {
            self.faults = self.faults.saturating_add(1);
            self.last = None;
            self.held
        }

        /// τ̂d of the last normal step: the disturbance its torque compensated (zero
        /// before the first).
        pub fn disturbance_estimate(&self) -> [T; DOF] {
            self.tau_hat
        }

        /// Faulted steps so far.
        pub fn fault_count(&self) -> u32 {
            self.faults
        }
    }
}

#[cfg(test)]
mod tests {
    use dob_design::dynamics::symbols::{TAU, TAU_HAT};
    use dob_design::dynamics::{ClosedForm, Quantity};
    use dob_design::expr::{Op, Operand};
    use dob_design::robot::{load_file, Selection};
    use nalgebra::Vector3;
    use std::path::Path;

    /// `Controller::applied_torque` of the weighted and paper crates takes â(τ, τ̂d) of eq. (3)
    /// from `forward_dynamics` at τ − τ̂d, which gives the bits of the step's â only if τ and
    /// τ̂d enter â as τ_i − τ̂d_i and nowhere else: on every example robot (ABA and LᵀDL, a
    /// mimic gripper, a prismatic chain), each operation that reads either reads exactly the
    /// pair (τ_i, τ̂d_i).
    #[test]
    fn the_torque_and_the_estimate_enter_the_forward_dynamics_as_their_difference() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/urdf");
        for name in [
            "planar_2link",
            "scara",
            "gripper_mimic",
            "stanford_arm",
            "puma560",
        ] {
            let path = dir.join(format!("{name}.urdf"));
            let robot = load_file(&path, &Selection::default()).expect("the example loads");
            let closed = ClosedForm::derive(&robot, &Vector3::new(0.0, 0.0, -9.81));
            let ir = closed.ir(&[Quantity::Accel]);
            let input = |o: Operand| match o {
                Operand::Input(i) => Some(ir.inputs()[i]),
                _ => None,
            };
            let mut differences = 0;
            for op in ir.ops() {
                let forces: Vec<_> = op
                    .operands()
                    .filter_map(input)
                    .filter(|v| v.symbol() == TAU || v.symbol() == TAU_HAT)
                    .collect();
                if forces.is_empty() {
                    continue;
                }
                let is_difference = match *op {
                    Op::Sub(a, b) => match (input(a), input(b)) {
                        (Some(t), Some(d)) => {
                            t.symbol() == TAU && d.symbol() == TAU_HAT && t.index() == d.index()
                        }
                        _ => false,
                    },
                    _ => false,
                };
                assert!(is_difference, "{name}: {op:?} reads {forces:?}");
                differences += 1;
            }
            assert_eq!(differences, robot.dof(), "{name}: one τ_i − τ̂d_i per joint");
        }
    }
}
