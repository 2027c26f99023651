//! The sampling remainders of controller.md §7 for the momentum structure, bounded over R, and
//! the ultimate bounds on τ̃d, z2 and z1 that they imply. This is reported beside the
//! conditions of the certificate, never among them: `holds` does not read it.
//!
//! **The plant between samples.** With τ_k held over [t_k, t_k + h), M(q)q̈ + C q̇ + G + τd = τ_k
//! holds exactly, and with (2m), τ_k = u_k − k1 M_k z2,k + τ̂d,k, where u = M q̈r + C q̇r + G is
//! the Slotine–Li torque at the reference acceleration (§3) and a subscript k means "at t_k".
//! Subtracting M q̈r:
//!
//! ```text
//! M ż2 = −C z2 − k1 M_k z2,k + ψ,    ψ = −τ̃d,k − (τd(t) − τd,k) + ρ,    ρ = u_k − u(t)   (a)
//! ```
//!
//! **Norms.** s = ‖z2‖_M = √(z2ᵀM z2), and ‖x‖_{M⁻¹} for torques. Three rates enter: κ ≥
//! ‖M^{-1/2} C M^{-1/2}‖ and μ ≥ ‖M^{-1/2} Ṁ M^{-1/2}‖ over R (certified: the smaller of
//! CM/Mm, sup‖Ṁ‖/Mm and the search of [`crate::bounds::rates::energy_metric`]; sampled:
//! their values at the sampled states), and ϵ = 1/(1 − hμ/2) ≥ e^{hμ/2},
//! which bounds how much any ‖·‖_M or ‖·‖_{M⁻¹} changes within a period
//! (|d/dt xᵀM x| ≤ μ xᵀM x).
//!
//! **Step 1, the acceleration.** From (a), ‖ż2‖_M ≤ κ s + k1 ϵ s_k + ‖ψ‖_{M⁻¹}, and
//! q̈ = q̈r + ż2 with q̈r = q̈d − Λ z2 + Λ² z1.
//!
//! **Step 2, the tracking loop's remainder.** ‖ρ‖ ≤ h sup‖u̇‖, and, splitting q̈ = q̈r + ż2 and
//! q⃛r = q⃛d − Λ(q̈ − q̈d) = [q⃛d + Λ²(z2 − Λ z1)] − Λ ż2, u̇ = u̇_A + (C(q, q̇r) − M Λ) ż2, where
//! u̇_A is the closed form of [`crate::bounds::rates::time_derivatives`] with q̈ in the box
//! of q̈r and q⃛r in that bracket (C(q, q̇)q̇r = C(q, q̇r)q̇ by the symmetry of the Christoffel
//! symbols). Hence
//! ‖ρ‖_{M⁻¹} ≤ ϵ² h (‖U‖/√Mm + (s_r κ + λ̃) ‖ż2‖_M), with U_i ≥ sup|u̇_A,i| certified over R,
//! s_r = sup|q̇r_j|/min v_j and λ̃ = ‖M^{1/2}ΛM^{-1/2}‖ (λ for Λ = λI, √(MM/Mm)‖Λ‖ otherwise).
//! Steps 1 and 2 together give a bound Ż of ‖ż2‖_M (solving the small loop through h(s_rκ + λ̃)).
//! The reference's jerk q⃛d enters here: the envelope bounds only ‖q̇d‖ and ‖q̈d‖, so the
//! bounds are for references with ‖q⃛d‖ ≤ [`REFERENCE_JERK_BANDWIDTH`]·sup‖q̈d‖, stated.
//!
//! **Step 3, the observer's remainder.** Δ_k = ∫(w(t) − w_k) dt with w = Cᵀq̇ − G, so
//! |Δ_k,i| ≤ (h²/2) sup|ẇ_i|, and ẇ = ∂w/∂q q̇ + ∂w/∂q̇ q̈ is the other closed form of
//! [`crate::bounds::rates::time_derivatives`], bounded over R with |q̈_j| ≤ |q̈r|max + Ż/√Mm.
//! With sampled rates (below) the box is q̈r's alone and the ż2 part is added as j_i Ż,
//! j_i = √(J_i M⁻¹ J_iᵀ), J = ∂w/∂q̇, sampled.
//!
//! **Step 4, the estimation error.** For a disturbance with |τ̇d,i| ≤ Ḋ_i and |τ̈d,i| ≤ D̈_i,
//! the exact recursion of §7, extended beyond ramps, is per joint
//!
//! ```text
//! e⁺ = (1 − h a) e + h f + a (Δ − D3) + [h(γ/α) z2,k + D1]
//! f⁺ = f − h b e + b (Δ − D3) + D2
//! ```
//!
//! with D1 = τd,k+1 − τd,k − h τ̇d,k (|D1| ≤ h²D̈/2), D2 = τ̇d,k+1 − τ̇d,k (|D2| ≤ h D̈),
//! D3 = ∫τd dt − h τd,k (|D3| ≤ h²Ḋ/2); for a ramp D1 = D2 = 0 and D3 = h²d1/2, the −(h²/2)A d1 of
//! §7. The gains of [`super::response`] give |e_k,i| ≤ P_τ|τd,i(0)| + P_η|τ̇d,i(0)| + E'_i with
//! E'_i = g_Δ (Δ̄_i + h²Ḋ_i/2) + g_1 (h(γ/α) Z2 + h²D̈_i/2) + g_2 h D̈_i, Z2 ≥ ‖z2‖.
//!
//! **Step 5, the tracking errors.** Integrating σ = M z2, whose rate is
//! −k1 M_k z2,k + Cᵀ z2 + ψ (the first line of (a) with Ṁ = C + Cᵀ), over one period and measuring
//! in M(t)⁻¹: s(t) ≤ ϵ|1 − k1 τ| s_k + ϵ κ ∫ s + τ Ψ (τ = t − t_k ≤ h, Ψ ≥ ‖ψ‖_{M⁻¹}). By
//! Grönwall within the period, sup s ≤ (ϵ s_k + hΨ)/(1 − ϵκh), and at its end
//! s_{k+1} ≤ θ s_k + hΨ/(1 − ϵκh) with the contraction
//! θ = ϵ|1 − h k1| + ϵ²κh/(1 − ϵκh), which must be below 1. So s_k ≤ max(s_0, s_f) with
//! s_f = hΨ/((1 − ϵκh)(1 − θ)), ultimately s ≤ (ϵ s_f + hΨ)/(1 − ϵκh) =: σ' between samples too,
//! ‖z2‖ ≤ σ'/√Mm, and from ż1 = z2 − Λ z1 (exact, continuous), ‖z1‖ ≤ sup‖z2‖/Λm.
//! This is the discrete-time version of ‖z2‖ ≤ ‖τ̃d‖/(k1 Mm): s_f ≈ Ψ/(k1(1 − …)).
//!
//! **The sets, and what is proven.** Steps 1–5 map an a-priori set S of the errors (‖z1‖ ≤ Z1,
//! ‖z2‖_M ≤ σ, |τ̃d,i| ≤ E_i at the samples, ‖τ̃d‖ ≤ E₂), in which the trajectory is assumed to
//! stay, to bounds F(S) of its forced response; a set must keep the state in R (‖z2‖ + ‖Λ‖‖z1‖
//! within v̄ − sup‖q̇d‖, ‖z1‖ within the position margin), since the searches range over R.
//! The certificate's sublevel set V ≤ c* ([`super::Coverage`]) is far too large to start from:
//! inside it ‖z2‖ may be a sizeable part of a rad/s, so the velocity loop asks for accelerations
//! of k1‖z2‖, hundreds of rad/s², and the remainders those give exceed the set's own bound of
//! τ̃d (they do on the 2-link arm), so no round from it shrinks. The rounds go upward
//! from no error, S₀ = 0, S_{j+1} = F(S_j), [`UP_ROUNDS`] at most, towards the least fixed point
//! U of F. Then S* = [`INFLATION`]·U is tested: if F(S*) lies strictly inside S* (and S* in R),
//! the first time a trajectory left S* its errors would be strictly inside it, so every start
//! with ‖z1(0)‖ ≤ Z1*, ‖z2(0)‖_M ≤ s_cap and P_τ‖τd(0)‖ + P_η‖τ̇d(0)‖ within what F(S*)
//! leaves of E* stays in S* ⊂ R, its errors end below F(S*), and from there below each further
//! round min(S*, 1.01·U_j) ↦ U_{j+1} ([`DOWN_ROUNDS`] of them: a limit superior below U_j is
//! eventually below 1.01·U_j). Proven, when every bound used is certified: κ, μ and the
//! searches. Otherwise the same rounds run with every value sampled (κ, μ, j_i and the
//! magnitudes attained at sampled states): estimates, labelled so. Everything is outward
//! rounded; searches are limited by counts of boxes.
//!
//! Assumed throughout, and stated: no joint saturates; the disturbance bounds given (the record
//! uses a constant disturbance, Ḋ = D̈ = 0); the reference's jerk bound.

use super::response::{response, Response};
use crate::bounds::certified::root_box;
use crate::bounds::enclosure::objectives::RateMatrix;
use crate::bounds::rates::energy_metric::{energy_rate, EnergyBound};
use crate::bounds::rates::time_derivatives::{
    rate_magnitudes, rate_samples, Magnitudes, Rate, StateSet,
};
use crate::certificate::Inputs;
use crate::condition::Evidence;
use crate::controller::MomentumGains;
use crate::expr::Interval;
use crate::rbd;
use crate::region::DEFAULT_REF_BANDWIDTH;
use crate::sampled_data::SampledState;
use nalgebra::DVector;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// The bound ‖q⃛d‖ ≤ this × sup‖q̈d‖ assumed of the reference (s⁻¹): the bandwidth at which the
/// default envelope's acceleration follows from its speed, one step further.
pub const REFERENCE_JERK_BANDWIDTH: f64 = DEFAULT_REF_BANDWIDTH;

/// Rounds of the upward iteration from no error, at most.
pub const UP_ROUNDS: usize = 5;

/// Rounds of the downward iteration inside the invariant set, at most.
pub const DOWN_ROUNDS: usize = 2;

/// The share 1/`ENERGY_SHARE` of the remainder's budget for each search of κ and μ.
const ENERGY_SHARE: usize = 3;

/// The factor by which the ultimate set is inflated for the invariance test.
pub const INFLATION: f64 = 2.0;

/// The inflation of each round's bounds before they become the next set (module
/// documentation).
const ROUND_INFLATION: f64 = 1.01;

/// The relative change below which the downward iteration stops early.
const SETTLED: f64 = 0.01;

/// The disturbances the bounds are for: |τ̇d,i| ≤ `rate[i]`, |τ̈d,i| ≤ `acceleration[i]`.
#[derive(Clone, Debug, PartialEq)]
pub struct DisturbanceBounds {
    pub rate: Vec<f64>,
    pub acceleration: Vec<f64>,
}

impl DisturbanceBounds {
    /// A constant disturbance on `n` joints.
    pub fn constant(n: usize) -> DisturbanceBounds {
        DisturbanceBounds {
            rate: vec![0.0; n],
            acceleration: vec![0.0; n],
        }
    }
}

/// Why the ultimate bounds are not proven (none when they are).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Limitation {
    /// With the certified κ and μ (ratios of Euclidean bounds to Mm) the sampled velocity loop
    /// is not proven to contract; the bounds use the sampled rates instead: estimates.
    CertifiedRatesTooLoose,
    /// Even with the sampled rates the contraction θ is not below 1.
    NoContraction,
    /// The inflated ultimate set is not proven invariant: the bounds rest on the sampled loop
    /// staying in the sublevel set.
    NotInvariant,
    /// The ultimate bounds leave the room R has around the reference.
    OutsideRegion,
}

/// A rate of the energy metric, certified and sampled.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct EnergyRate {
    pub certified: f64,
    pub sampled: f64,
}

/// The starts the proof covers (each alone for the disturbance and its rate; together,
/// P_τ‖τd(0)‖ + P_η‖τ̇d(0)‖ shares what the two give alone).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RemainderStarts {
    /// ‖z1(0)‖, rad or m.
    pub position_error: f64,
    /// ‖z2(0)‖, rad/s or m/s.
    pub velocity_error: f64,
    /// ‖τd(0)‖ with τ̇d(0) = 0, N·m or N.
    pub disturbance: f64,
    /// ‖τ̇d(0)‖ with τd(0) = 0, N·m/s or N/s.
    pub disturbance_rate: f64,
}

/// The sampling-remainder section (module documentation).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SamplingRemainder {
    /// Every step certified, the inflated ultimate set invariant, and the ultimate bounds in R.
    pub proven: bool,
    /// Whether the energy-metric rates used are certified bounds or sampled estimates.
    pub evidence: Evidence,
    pub limitations: Vec<Limitation>,
    /// The assumed bound of ‖q⃛d‖, rad/s³.
    pub reference_jerk: f64,
    /// κ ≥ ‖M^{-1/2} C M^{-1/2}‖ over R, s⁻¹.
    pub coriolis_rate: EnergyRate,
    /// μ ≥ ‖M^{-1/2} Ṁ M^{-1/2}‖ over R, s⁻¹.
    pub mass_rate: EnergyRate,
    /// θ of the sampled velocity loop (step 5).
    pub contraction: f64,
    /// The set of the last round, over which the remainders below are bounded: ‖q̇‖ ≤ `speed`
    /// and ‖q̈‖ ≤ `acceleration` (positions: R's).
    pub speed: f64,
    pub acceleration: f64,
    /// sup|ẇ_i| over that set, N·m/s: certified, and attained at sampled states.
    pub momentum_rate: Vec<f64>,
    pub momentum_rate_sampled: Vec<f64>,
    /// Δ̄_i ≥ |Δ_k,i|, N·m·s: (h²/2)(sup|ẇ_i| + the ż2 part with sampled rates).
    pub observer_remainder: Vec<f64>,
    /// h·sup|u̇_A,i|, N·m: how far the held feedforward torque drifts in one period.
    pub tracking_remainder: Vec<f64>,
    pub tracking_remainder_sampled: Vec<f64>,
    /// Ultimately |τ̃d,i| ≤ this at the samples, N·m or N.
    pub estimation_error: Vec<f64>,
    /// Ultimately ‖z2‖ ≤ this, rad/s or m/s.
    pub velocity_error: f64,
    /// Ultimately ‖z1‖ ≤ this, rad or m.
    pub position_error: f64,
    /// The room of R the coverage uses: v̄ − sup‖q̇d‖ for ‖z2‖ + ‖Λ‖‖z1‖, and the smallest
    /// position margin for ‖z1‖ (∞ without a limited joint).
    pub velocity_room: f64,
    pub position_room: f64,
    /// Whether the ultimate bounds fit that room.
    pub in_region: bool,
    /// The starts proven to stay in the inflated set, when it is invariant.
    pub starts: Option<RemainderStarts>,
    pub rounds: usize,
    pub boxes: usize,
}

/// An a-priori set of the errors (module documentation).
#[derive(Clone, Debug, PartialEq)]
struct ErrorSet {
    z1: f64,
    sigma: f64,
    e: Vec<f64>,
    e2: f64,
}

impl ErrorSet {
    fn scaled(&self, k: f64) -> ErrorSet {
        let up = |x: f64| (Interval::point(x) * Interval::point(k)).hi;
        ErrorSet {
            z1: up(self.z1),
            sigma: up(self.sigma),
            e: self.e.iter().map(|&x| up(x)).collect(),
            e2: up(self.e2),
        }
    }

    fn min(&self, o: &ErrorSet) -> ErrorSet {
        ErrorSet {
            z1: self.z1.min(o.z1),
            sigma: self.sigma.min(o.sigma),
            e: self.e.iter().zip(&o.e).map(|(a, b)| a.min(*b)).collect(),
            e2: self.e2.min(o.e2),
        }
    }

    /// The largest relative change from `o`.
    fn change(&self, o: &ErrorSet) -> f64 {
        let rel = |a: f64, b: f64| {
            if b > 0.0 {
                (a - b).abs() / b
            } else if a == b {
                0.0
            } else {
                f64::INFINITY
            }
        };
        self.e
            .iter()
            .zip(&o.e)
            .map(|(a, b)| rel(*a, *b))
            .chain([
                rel(self.z1, o.z1),
                rel(self.sigma, o.sigma),
                rel(self.e2, o.e2),
            ])
            .fold(0.0, f64::max)
    }

    fn finite(&self) -> bool {
        self.z1.is_finite()
            && self.sigma.is_finite()
            && self.e2.is_finite()
            && self.e.iter().all(|x| x.is_finite())
    }
}

/// The energy-metric rates the steps use.
struct Rates {
    kappa: f64,
    mu: f64,
    /// j_i of step 3, with sampled rates only.
    jacobian: Option<Vec<f64>>,
}

/// What one round gives (module documentation, steps 1–5).
struct Round {
    /// F(S), the limit superior of the forced response.
    next: ErrorSet,
    speed: f64,
    acceleration: f64,
    momentum_rate: Magnitudes,
    observer_remainder: Vec<f64>,
    tracking: Magnitudes,
    /// s_f and s_cap with the a-priori τ̃d bound of S (the invariance test).
    s_forced: f64,
    s_cap: f64,
}

/// The constants of the chain.
struct Chain<'a> {
    inputs: &'a Inputs<'a, MomentumGains>,
    h: f64,
    /// Certified: every bound by the searches; sampled: every value attained at sampled states.
    evidence: Evidence,
    rates: Rates,
    disturbance: &'a DisturbanceBounds,
    responses: Vec<Response>,
    m_min: f64,
    eps: Interval,
    theta: Interval,
    /// 1 − ϵκh, from below.
    within: Interval,
    budget: usize,
}

fn p(x: f64) -> Interval {
    Interval::point(x)
}

/// The Euclidean norm of a vector of bounds, from above.
fn norm(x: &[f64]) -> f64 {
    x.iter().fold(p(0.0), |s, &v| s + p(v) * p(v)).sqrt().hi
}

/// An upper bound of a/b for b > 0 known from below by `b.lo`; ∞ otherwise.
fn over(a: Interval, b: Interval) -> f64 {
    if b.lo > 0.0 {
        (a / b).hi
    } else {
        f64::INFINITY
    }
}

impl Chain<'_> {
    fn gains(&self) -> &MomentumGains {
        self.inputs.gains
    }

    /// The magnitudes of `rate` over `set`: searched, or (sampled evidence) attained only, the
    /// values used standing in the certified slot.
    fn magnitudes(&self, rate: Rate, set: &StateSet) -> Magnitudes {
        let forms = self.inputs.whole.rates();
        match self.evidence {
            Evidence::Certified => rate_magnitudes(forms, rate, set, self.budget),
            Evidence::Sampled => {
                let sampled = rate_samples(forms, rate, set);
                Magnitudes {
                    certified: sampled.clone(),
                    sampled,
                    boxes: 0,
                }
            }
        }
    }

    fn lambda(&self) -> (f64, f64, f64) {
        let d = self.gains().lambda().diagonal();
        let (lo, hi) = (d.min(), d.max());
        let tilde = if lo == hi {
            hi
        } else {
            (p(self.inputs.bounds.m_eig_max.certified) / p(self.m_min))
                .sqrt()
                .hi
                * hi
        };
        (lo, hi, tilde)
    }

    fn round(&self, s: &ErrorSet) -> Round {
        let g = self.gains();
        let region = self.inputs.region;
        let (h, k1) = (p(self.h), p(g.k1()));
        let (lam_min, lam_max, lam_tilde) = self.lambda();
        let (lm, lt) = (p(lam_max), p(lam_tilde));
        let root_m = p(self.m_min).sqrt();
        let kappa = p(self.rates.kappa);
        let eps = self.eps;
        let z2 = over(p(s.sigma), root_m);
        let qddr = (p(region.ref_qdd_max()) + lm * p(z2) + lm * lm * p(s.z1)).hi;
        let vr = (p(region.ref_qd_max()) + lm * p(s.z1)).hi;
        let speed = (p(region.ref_qd_max()) + p(z2) + lm * p(s.z1)).hi;
        let jerk = (p(REFERENCE_JERK_BANDWIDTH) * p(region.ref_qdd_max())
            + lm * lm * (p(z2) + lm * p(s.z1)))
        .hi;
        let s_r = over(p(vr), p(region.velocity_ball_radius()));
        let positions = region.bound_box();
        let tracking = self.magnitudes(
            Rate::ReferenceTorque,
            &StateSet {
                positions: positions.clone(),
                speed,
                reference_velocity: vr,
                reference_acceleration: qddr,
                acceleration: qddr,
                reference_jerk: jerk,
            },
        );
        let u = p(norm(&tracking.certified));
        let rate_sum = norm(&self.disturbance.rate);
        let coupling = p(s_r) * kappa + lt;
        let zdot = over(
            (kappa + k1 * eps) * p(s.sigma)
                + p(over(p(s.e2) + h * p(rate_sum) + eps * h * u, root_m)),
            p(1.0) - eps * h * coupling,
        );
        let rho = (eps * eps * h * (p(over(u, root_m)) + coupling * p(zdot))).hi;
        let acceleration = match self.rates.jacobian {
            None => (p(qddr) + p(over(p(zdot), root_m))).hi,
            Some(_) => qddr,
        };
        let momentum_rate = self.magnitudes(
            Rate::Momentum,
            &StateSet {
                positions,
                speed,
                reference_velocity: 0.0,
                reference_acceleration: 0.0,
                acceleration,
                reference_jerk: 0.0,
            },
        );
        let half_h2 = h * h / p(2.0);
        let observer_remainder: Vec<f64> = momentum_rate
            .certified
            .iter()
            .enumerate()
            .map(|(i, &w)| {
                let extra = self
                    .rates
                    .jacobian
                    .as_ref()
                    .map_or(p(0.0), |j| p(j[i]) * p(zdot));
                (half_h2 * (p(w) + extra)).hi
            })
            .collect();
        let couple = (h * p(g.gamma()) / p(g.alpha()) * p(z2)).hi;
        let e: Vec<f64> = self
            .responses
            .iter()
            .enumerate()
            .map(|(i, r)| {
                let (rate, accel) = (
                    p(self.disturbance.rate[i]),
                    p(self.disturbance.acceleration[i]),
                );
                (p(r.remainder) * (p(observer_remainder[i]) + half_h2 * rate)
                    + p(r.first) * (p(couple) + half_h2 * accel)
                    + p(r.second) * h * accel)
                    .hi
            })
            .collect();
        let e2 = norm(&e);
        let psi = |e2: f64| p(over(p(e2) + h * p(rate_sum), root_m)) + p(rho);
        let forced = |psi: Interval| over(h * psi, self.within * (p(1.0) - self.theta));
        let (psi_s, psi_next) = (psi(s.e2), psi(e2));
        let s_forced = forced(psi_s);
        let cap_by = p(s.sigma.min((root_m * p(lam_min) * p(s.z1)).lo));
        let s_cap = ((self.within * cap_by - h * psi_s) / eps).lo;
        let s_next = forced(psi_next);
        let sigma = over(eps * p(s_next) + h * psi_next, self.within);
        let z1 = over(p(sigma), root_m * p(lam_min));
        Round {
            next: ErrorSet { z1, sigma, e, e2 },
            speed,
            acceleration,
            momentum_rate,
            observer_remainder,
            tracking,
            s_forced,
            s_cap,
        }
    }
}

/// The energy-metric rates at the sampled states: κ, μ and j_i of step 3.
fn sampled_rates(inputs: &Inputs<MomentumGains>, states: &[SampledState]) -> Rates {
    let n = inputs.gains.dof();
    let mut rates = Rates {
        kappa: 0.0,
        mu: 0.0,
        jacobian: Some(vec![0.0; n]),
    };
    for s in states {
        let Some(chol) = s.mass.clone().cholesky() else {
            continue;
        };
        let Some(l_inv) = chol.l().try_inverse() else {
            continue;
        };
        let k = &l_inv * &s.coriolis * l_inv.transpose();
        rates.kappa = rates.kappa.max(k.singular_values().max());
        let mdot = &s.coriolis + s.coriolis.transpose();
        let m = &l_inv * mdot * l_inv.transpose();
        rates.mu = rates.mu.max(m.singular_values().max());
        let dm = rbd::mass_matrix_derivatives(inputs.robot, &s.q);
        let qd = DVector::from_column_slice(&s.qd);
        if let Some(j) = rates.jacobian.as_mut() {
            for (i, ji) in j.iter_mut().enumerate() {
                let row: DVector<f64> = &dm[i] * &qd;
                *ji = ji.max((&l_inv * row).norm());
            }
        }
    }
    rates
}

/// θ and 1 − ϵκh for the rates, and ϵ.
fn contraction(h: f64, k1: f64, rates: &Rates) -> (Interval, Interval, Interval) {
    let h = p(h);
    let eps = {
        let d = p(1.0) - h * p(rates.mu) / p(2.0);
        if d.lo > 0.0 {
            p(1.0) / d
        } else {
            p(f64::INFINITY)
        }
    };
    let within = p(1.0) - eps * p(rates.kappa) * h;
    let step = p(1.0) - h * p(k1);
    let step = p(step.lo.abs().max(step.hi.abs()));
    let theta = if within.lo > 0.0 {
        eps * step + eps * eps * p(rates.kappa) * h / within
    } else {
        p(f64::INFINITY)
    };
    (eps, theta, within)
}

/// One chain run to its end: the ultimate set, the last round, and what is proven.
struct Attempt {
    ultimate: ErrorSet,
    last: Round,
    starts: Option<RemainderStarts>,
    limitations: Vec<Limitation>,
    rounds: usize,
    boxes: usize,
}

impl Chain<'_> {
    /// The rounds of the module documentation: upward from no error, the invariance test of
    /// the inflated set, downward inside it.
    fn attempt(&self) -> Attempt {
        let g = self.gains();
        let n = g.dof();
        let b = self.inputs.bounds;
        let (velocity_room, position_room) = rooms(self.inputs);
        let lam_max = g.lambda().diagonal().max();
        let root_m = p(self.m_min).sqrt();
        // Whether a set keeps the state in R: the boxes of the searches assume it.
        let fits = |s: &ErrorSet| {
            s.finite()
                && (p(over(p(s.sigma), root_m)) + p(lam_max) * p(s.z1)).hi <= velocity_room
                && s.z1 <= position_room
        };
        let mut rounds = 0;
        let mut boxes = 0;
        let mut run = |s: &ErrorSet| {
            let r = self.round(s);
            rounds += 1;
            boxes += r.momentum_rate.boxes + r.tracking.boxes;
            r
        };
        let mut limitations = Vec::new();
        let mut set = ErrorSet {
            z1: 0.0,
            sigma: 0.0,
            e: vec![0.0; n],
            e2: 0.0,
        };
        let mut last = run(&set);
        for _ in 1..UP_ROUNDS {
            if !fits(&last.next) {
                break;
            }
            let settled = last.next.change(&set) < SETTLED;
            set = last.next.clone();
            if settled {
                break;
            }
            last = run(&set);
        }
        let mut ultimate = last.next.clone();
        let candidate = ultimate.scaled(INFLATION);
        let mut starts = None;
        let invariant = fits(&candidate) && {
            let r = run(&candidate);
            let invariant = r.s_forced < r.s_cap
                && r.next.e2 < candidate.e2
                && r.next.e.iter().zip(&candidate.e).all(|(a, b)| a < b);
            if invariant {
                starts = Some(self.starts(&candidate, &r, b.m_eig_max.certified));
                ultimate = r.next.clone();
                last = r;
            }
            invariant
        };
        if invariant {
            // Downward inside the invariant set: each limit superior is eventually below
            // 1.01 times itself.
            for _ in 0..DOWN_ROUNDS {
                let s = candidate.min(&ultimate.scaled(ROUND_INFLATION));
                let r = run(&s);
                let next = ultimate.min(&r.next);
                let settled = next.change(&ultimate) < SETTLED;
                ultimate = next;
                last = r;
                if settled {
                    break;
                }
            }
        } else {
            limitations.push(Limitation::NotInvariant);
        }
        let velocity_error = over(p(ultimate.sigma), root_m);
        let in_region = ultimate.finite()
            && (p(velocity_error) + p(lam_max) * p(ultimate.z1)).hi <= velocity_room
            && ultimate.z1 <= position_room;
        if !in_region {
            limitations.push(Limitation::OutsideRegion);
        }
        Attempt {
            ultimate,
            last,
            starts,
            limitations,
            rounds,
            boxes,
        }
    }

    /// The starts the invariant set `candidate` admits, from its round `r`.
    fn starts(&self, candidate: &ErrorSet, r: &Round, m_max: f64) -> RemainderStarts {
        let spare = |total: f64, used: f64, peak: f64| over(p(total) - p(used), p(peak)).max(0.0);
        let alone = |peak_of: &dyn Fn(&Response) -> f64| {
            let peak = self.responses.iter().map(peak_of).fold(0.0, f64::max);
            let by_joint = self
                .responses
                .iter()
                .enumerate()
                .map(|(i, resp)| spare(candidate.e[i], r.next.e[i], peak_of(resp)))
                .fold(f64::INFINITY, f64::min);
            by_joint.min(spare(candidate.e2, r.next.e2, peak))
        };
        RemainderStarts {
            position_error: candidate.z1,
            velocity_error: (p(r.s_cap) / p(m_max).sqrt()).lo.max(0.0),
            disturbance: alone(&|x: &Response| x.peak_disturbance),
            disturbance_rate: alone(&|x: &Response| x.peak_rate),
        }
    }
}

/// The room of R the coverage uses: v̄ − sup‖q̇d‖, and the smallest position margin (∞ without
/// a limited joint).
fn rooms(inputs: &Inputs<MomentumGains>) -> (f64, f64) {
    let region = inputs.region;
    (
        region.velocity_ball_radius() - region.ref_qd_max(),
        (0..region.dof())
            .filter_map(|i| region.position_margin(i))
            .fold(f64::INFINITY, f64::min),
    )
}

/// The sampling-remainder section for the momentum gains of `inputs` at period `h`, with the
/// energy-metric rates sampled at `states`, for the disturbances `disturbance`, each search
/// limited to `budget` boxes (module documentation). The certified chain runs when its rates
/// contract; if it proves nothing, the same chain with every value sampled gives the numbers,
/// labelled estimates.
pub fn sampling_remainder(
    inputs: &Inputs<MomentumGains>,
    h: f64,
    states: &[SampledState],
    disturbance: &DisturbanceBounds,
    budget: usize,
) -> SamplingRemainder {
    let g = inputs.gains;
    let n = g.dof();
    let b = inputs.bounds;
    let m_min = b.m_eig_min.certified;
    let region = inputs.region;
    let qd_max: Vec<f64> = region.joints().iter().map(|j| j.qd_max()).collect();
    // A tree of independent subtrees has block-diagonal M, C and Ṁ, so the norm in the metric
    // of M is the largest of the blocks' (crate::bounds::subtrees), each over its part of R.
    let energy = |matrix: RateMatrix| match inputs.blocks {
        None => energy_rate(
            inputs.whole.forms(),
            matrix,
            &qd_max,
            root_box(inputs.whole.forms(), region),
            budget / ENERGY_SHARE,
        ),
        Some(blocks) => {
            let share = budget / ENERGY_SHARE / blocks.distinct.len();
            blocks
                .distinct
                .par_iter()
                .map(|b| {
                    let qd_max: Vec<f64> = b.region.joints().iter().map(|j| j.qd_max()).collect();
                    energy_rate(
                        &b.forms,
                        matrix.clone(),
                        &qd_max,
                        root_box(&b.forms, &b.region),
                        share,
                    )
                })
                .collect::<Vec<EnergyBound>>()
                .into_iter()
                .fold(
                    EnergyBound {
                        certified: 0.0,
                        sampled: 0.0,
                    },
                    |a, b| EnergyBound {
                        certified: a.certified.max(b.certified),
                        sampled: a.sampled.max(b.sampled),
                    },
                )
        }
    };
    let (coriolis, mass) = (energy(RateMatrix::Coriolis), energy(RateMatrix::MassRate));
    let certified = Rates {
        kappa: over(p(b.c_norm_max.certified), p(m_min)).min(coriolis.certified),
        mu: over(p(b.mdot_norm_max.certified), p(m_min)).min(mass.certified),
        jacobian: None,
    };
    let mut sampled = sampled_rates(inputs, states);
    sampled.kappa = sampled.kappa.max(coriolis.sampled);
    sampled.mu = sampled.mu.max(mass.sampled);
    let coriolis_rate = EnergyRate {
        certified: certified.kappa,
        sampled: sampled.kappa,
    };
    let mass_rate = EnergyRate {
        certified: certified.mu,
        sampled: sampled.mu,
    };
    let responses: Vec<Response> = g
        .rates()
        .iter()
        .zip(g.stage_two_rates().iter())
        .map(|(&a, &b)| response(h, a, b))
        .collect();
    let chain = |evidence: Evidence, rates: Rates| {
        let (eps, theta, within) = contraction(h, g.k1(), &rates);
        Chain {
            inputs,
            h,
            evidence,
            rates,
            disturbance,
            responses: responses.clone(),
            m_min,
            eps,
            theta,
            within,
            budget,
        }
    };
    let (velocity_room, position_room) = rooms(inputs);
    let section = |evidence: Evidence,
                   limitations: Vec<Limitation>,
                   contraction: f64,
                   attempt: Option<Attempt>| {
        let h_times = |x: &[f64]| -> Vec<f64> { x.iter().map(|&u| (p(h) * p(u)).hi).collect() };
        let infinite = vec![f64::INFINITY; n];
        let (ultimate, last) = match &attempt {
            Some(a) => (Some(&a.ultimate), Some(&a.last)),
            None => (None, None),
        };
        SamplingRemainder {
            proven: evidence == Evidence::Certified && limitations.is_empty(),
            evidence,
            reference_jerk: REFERENCE_JERK_BANDWIDTH * region.ref_qdd_max(),
            coriolis_rate,
            mass_rate,
            contraction,
            speed: last.map_or(f64::INFINITY, |r| r.speed),
            acceleration: last.map_or(f64::INFINITY, |r| r.acceleration),
            momentum_rate: last.map_or(infinite.clone(), |r| r.momentum_rate.certified.clone()),
            momentum_rate_sampled: last.map_or(vec![0.0; n], |r| r.momentum_rate.sampled.clone()),
            observer_remainder: last.map_or(infinite.clone(), |r| r.observer_remainder.clone()),
            tracking_remainder: last.map_or(infinite.clone(), |r| h_times(&r.tracking.certified)),
            tracking_remainder_sampled: last.map_or(vec![0.0; n], |r| h_times(&r.tracking.sampled)),
            estimation_error: ultimate.map_or(infinite.clone(), |u| u.e.clone()),
            velocity_error: ultimate.map_or(f64::INFINITY, |u| over(p(u.sigma), p(m_min).sqrt())),
            position_error: ultimate.map_or(f64::INFINITY, |u| u.z1),
            velocity_room,
            position_room,
            in_region: attempt
                .as_ref()
                .is_some_and(|a| !a.limitations.contains(&Limitation::OutsideRegion)),
            starts: attempt
                .as_ref()
                .and_then(|a| a.starts)
                .filter(|_| evidence == Evidence::Certified),
            rounds: attempt.as_ref().map_or(0, |a| a.rounds),
            boxes: attempt.as_ref().map_or(0, |a| a.boxes),
            limitations,
        }
    };
    let mut limitations = Vec::new();
    let certified_chain = chain(Evidence::Certified, certified);
    if certified_chain.theta.hi < 1.0 {
        let a = certified_chain.attempt();
        if a.limitations.is_empty() {
            return section(
                Evidence::Certified,
                Vec::new(),
                certified_chain.theta.hi,
                Some(a),
            );
        }
        limitations.extend(a.limitations);
    } else {
        limitations.push(Limitation::CertifiedRatesTooLoose);
    }
    let estimate = chain(Evidence::Sampled, sampled);
    if estimate.theta.hi >= 1.0 {
        limitations.push(Limitation::NoContraction);
        return section(Evidence::Sampled, limitations, estimate.theta.hi, None);
    }
    let a = estimate.attempt();
    section(Evidence::Sampled, limitations, estimate.theta.hi, Some(a))
}
