//! The momentum structure's certificate, controller.md §6c and §7.
//!
//! Along the closed loop of (1), (2m), (4m) the error dynamics are exact, linear and the same
//! at every state; with V = ½ε z1ᵀz1 + ½γ z2ᵀM(q)z2 + ½α τ̃dᵀτ̃d + ½α η̃ᵀB⁻¹η̃ every cross term
//! cancels and, for τ̈d = 0,
//!
//! ```text
//! V̇ = −[z1; z2]ᵀ [[εΛ, −ε/2·I], [−ε/2·I, γ k1 M(q)]] [z1; z2] − α τ̃dᵀ A τ̃d        (6m)
//! ```
//!
//! The conditions:
//! * **(6m)** the block is positive definite for every q. With Λ diagonal and M(q) ⪰ Mm·I the
//!   block is ⪰ [[εΛm, −ε/2], [−ε/2, γ k1 Mm]] ⊗ I in the sense of its quadratic form, which is
//!   positive definite when Λm > ε / (4 γ k1 Mm): a number, from the certified Mm, proven for
//!   every q, with no search of R;
//! * **§7, the observer's map**: with τ held over the period, the errors e_k = τ̃d(t_k),
//!   f_k = η̃(t_k) of each joint obey e⁺ = (1 − h aᵢ) e + h f + …, f⁺ = f − h bᵢ e + …: the
//!   constant map [[1 − h aᵢ, h], [−h bᵢ, 1]] plus inputs. Its spectral radius is decided
//!   exactly (outward-rounded): with T = 2 − h aᵢ and D = 1 − h aᵢ + h² bᵢ its eigenvalues are
//!   (T ± √(T² − 4D))/2, whose largest modulus is max((|T| + √max(T² − 4D, 0))/2, √|D|)
//!   (for real roots √|D| is the geometric mean of their moduli, for complex ones their modulus);
//! * **§7, the tracking loop's map**: 1 − h λᵢ (the position loop) and 1 − h k1 (the velocity
//!   loop) per direction, likewise exact.
//!
//! Both maps must have a spectral radius below 1 − [`MAP_MARGIN`]. The coupled map at sampled
//! states (`sampled_data`) is checked beside them, labelled sampled.
//!
//! *The decay rate.* V̇ ≤ −2ρV₀ (V₀ = V − ½α η̃ᵀB⁻¹η̃) needs ρ ≤ min aᵢ for the τ̃d term and, for
//! the block, (Λm − ρ)(k1 − ρ) ≥ ε/(4γ Mm) with ρ < Λm, k1: ρ is the smaller root of that
//! quadratic, ((Λm + k1) − √((Λm − k1)² + ε/(γ Mm)))/2, rounded down.
//!
//! *The coverage* ([`Coverage`]): the largest starts, in physical units, whose sublevel set of
//! V keeps the state in R.
//!
//! *The effort limits.* Every one of these arguments assumes that no joint saturates: the
//! torque of (2m) is the torque applied. The certificate checks the part of that assumption
//! the design controls, the torque the reference envelope needs on the tracking manifold,
//! with a certified bound over R ([`crate::bounds::envelope_torque`]), beside the conditions
//! ([`EffortCheck`]): `holds` is the mathematics of §6c and §7 and does not read it, while the
//! coverage states the assumption and says whether this check proves it (every bound below its
//! URDF effort limit), refutes it (a sampled value already above one) or leaves it open. A joint
//! without an effort limit is not checked, and the coverage says so.
//!
//! *The sampling remainders* ([`remainder`]): bounded beside the conditions, never among them.

pub mod remainder;
mod response;

pub use response::{response, Response};

use super::{Conditions, Inputs};
use crate::bounds::envelope_torque::{envelope_torque, EnvelopeTorque};
use crate::condition::{Condition, ConditionName, Evidence, Relation};

use crate::controller::MomentumGains;
use crate::expr::Interval;
use rayon::prelude::*;

/// The momentum structure's [`Conditions`].
pub struct Momentum;

/// The margin below 1 that the spectral radius of each constant one-step map of §7 must keep.
pub const MAP_MARGIN: f64 = 1e-3;

fn p(x: f64) -> Interval {
    Interval::point(x)
}

/// An upper bound of |x| over the interval.
fn abs_hi(x: Interval) -> f64 {
    x.lo.abs().max(x.hi.abs())
}

/// An upper bound of the spectral radius of [[1 − h a, h], [−h b, 1]] (module documentation).
pub fn observer_map_radius(h: f64, a: f64, b: f64) -> f64 {
    let t = p(2.0) - p(h) * p(a);
    let d = p(1.0) - p(h) * p(a) + p(h) * p(h) * p(b);
    let discriminant = t * t - p(4.0) * d;
    let real = (p(abs_hi(t)) + p(discriminant.hi.max(0.0)).sqrt()) / p(2.0);
    real.hi.max(p(abs_hi(d)).sqrt().hi)
}

/// Λm, the smallest entry of the diagonal Λ.
fn lambda_min(g: &MomentumGains) -> f64 {
    g.lambda().diagonal().min()
}

/// The threshold ε / (4 γ k1 Mm) of (6m), rounded up; +∞ when the certified Mm is not a
/// positive number.
fn block_threshold(g: &MomentumGains, m_min: f64) -> f64 {
    if !(m_min.is_finite() && m_min > 0.0) {
        return f64::INFINITY;
    }
    (p(g.epsilon()) / (p(4.0) * p(g.gamma()) * p(g.k1()) * p(m_min))).hi
}

impl Conditions<MomentumGains> for Momentum {
    fn conditions(&self, inputs: &Inputs<MomentumGains>, h: f64) -> Vec<Condition> {
        let g = inputs.gains;
        let observer = g
            .rates()
            .iter()
            .zip(g.stage_two_rates().iter())
            .map(|(&a, &b)| observer_map_radius(h, a, b))
            .fold(0.0, f64::max);
        let tracking = g
            .lambda()
            .diagonal()
            .iter()
            .chain(std::iter::once(&g.k1()))
            .map(|&rate| abs_hi(p(1.0) - p(h) * p(rate)))
            .fold(0.0, f64::max);
        let limit = 1.0 - MAP_MARGIN;
        vec![
            Condition::new(
                ConditionName::MomentumBlock,
                lambda_min(g),
                Relation::Above,
                block_threshold(g, inputs.bounds.m_eig_min.certified),
                Evidence::Certified,
            ),
            Condition::new(
                ConditionName::ObserverMap,
                observer,
                Relation::Below,
                limit,
                Evidence::Certified,
            ),
            Condition::new(
                ConditionName::TrackingMap,
                tracking,
                Relation::Below,
                limit,
                Evidence::Certified,
            ),
        ]
    }

    fn decay_rate(&self, inputs: &Inputs<MomentumGains>, conditions: &[Condition]) -> f64 {
        let certified_hold = conditions
            .iter()
            .filter(|c| c.evidence == Evidence::Certified)
            .all(|c| c.holds);
        if !certified_hold {
            return 0.0;
        }
        let g = inputs.gains;
        let m_min = inputs.bounds.m_eig_min.certified;
        let (lm, k1) = (p(lambda_min(g)), p(g.k1()));
        let c = p(g.epsilon()) / (p(g.gamma()) * p(m_min));
        let spread = lm - k1;
        let root = (spread * spread + c).sqrt();
        let block = ((lm + k1) - root) / p(2.0);
        block.lo.min(g.rates().min()).max(0.0)
    }
}

/// The torque the reference envelope needs, certified over R, against the URDF's effort
/// limits (`None`: the joint has none).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct EffortCheck {
    pub torque: EnvelopeTorque,
    pub limits: Vec<Option<f64>>,
}

/// What the effort check decides about the no-saturation assumption.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EffortVerdict {
    /// No joint has an effort limit: nothing to check.
    NoLimits,
    /// Every certified bound is below its joint's limit: the envelope never saturates.
    Proven,
    /// A sampled value is already above a limit: the envelope saturates at a real state.
    Exceeded,
    /// The sampled values are within the limits but some certified bound is not.
    Open,
}

impl EffortCheck {
    /// The largest ratio of `values` to the limits over the joints with one (0 when none has
    /// one), rounded up.
    fn ratio(&self, values: &[f64]) -> f64 {
        values
            .iter()
            .zip(&self.limits)
            .filter_map(|(&t, l)| l.map(|l| (p(t) / p(l)).hi))
            .fold(0.0, f64::max)
    }

    /// The largest certified bound / limit.
    pub fn certified_ratio(&self) -> f64 {
        self.ratio(&self.torque.certified)
    }

    /// The largest sampled value / limit.
    pub fn sampled_ratio(&self) -> f64 {
        self.ratio(&self.torque.sampled)
    }

    pub fn verdict(&self) -> EffortVerdict {
        if self.limits.iter().all(Option::is_none) {
            EffortVerdict::NoLimits
        } else if self.certified_ratio() < 1.0 {
            EffortVerdict::Proven
        } else if self.sampled_ratio() > 1.0 {
            EffortVerdict::Exceeded
        } else {
            EffortVerdict::Open
        }
    }
}

/// The torque the reference envelope needs, certified over R with `budget` boxes, against the
/// URDF effort limits (module documentation). A tree of independent subtrees is bounded block
/// by block, `budget` shared equally: a joint's row of M and entry of G, and so its torque,
/// depend on its own subtree alone. A class of equal blocks shares G only when its members are
/// mounted alike with respect to gravity; otherwise the whole robot is bounded at once.
pub fn effort_check(inputs: &Inputs<MomentumGains>, budget: usize) -> EffortCheck {
    let torque = match inputs.blocks.filter(|b| b.gravity_alike) {
        None => envelope_torque(
            inputs.robot,
            inputs.whole.forms(),
            inputs.whole.rates(),
            inputs.region,
            budget,
        ),
        Some(blocks) => {
            let share = budget / blocks.distinct.len();
            let parts: Vec<EnvelopeTorque> = blocks
                .distinct
                .par_iter()
                .map(|b| envelope_torque(&b.subtree.robot, &b.forms, &b.rates, &b.region, share))
                .collect();
            let n = inputs.gains.dof();
            let join = |pick: fn(&EnvelopeTorque) -> &Vec<f64>| {
                let per_class: Vec<Vec<f64>> = parts.iter().map(|t| pick(t).clone()).collect();
                blocks.scattered(n, &per_class)
            };
            EnvelopeTorque {
                certified: join(|t| &t.certified),
                sampled: join(|t| &t.sampled),
            }
        }
    };
    let limits = inputs
        .robot
        .joints
        .iter()
        .map(|j| j.limits.effort)
        .collect();
    EffortCheck { torque, limits }
}

/// The largest starts that the momentum certificate covers, in physical units (controller.md
/// §6c): each alone, and all four at once (a box inside the same sublevel set of V).
///
/// While V does not increase (τ̈d = 0, no joint saturating), the state stays in the sublevel
/// set {V ≤ c} it starts in, where ‖z1‖ ≤ √(2c/ε) and ‖z2‖ ≤ √(2c/(γ Mm)). Since
/// q̇ = q̇d + z2 − Λz1 and q = qd + z1, that set stays in R when
/// √(2c/(γ Mm)) + ‖Λ‖ √(2c/ε) ≤ v̄ − sup‖q̇d‖ (the velocity ball inside the box) and
/// √(2c/ε) ≤ min mᵢ (the reference's margin from each limited joint's limits): the largest such
/// c is c*. The start has τ̂d = η̂ = 0, so τ̃d(0) = τd(0) and η̃(0) = τ̇d(0), and
/// V(0) ≤ ½ε‖z1‖² + ½γ MM‖z2‖² + ½α‖τd‖² + ½(α/min bᵢ)‖τ̇d‖². Each alone may fill c*; all four
/// at once may each fill c*/4, half the radius. Everything is rounded down.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Coverage {
    /// The sublevel c* of V whose set stays in R.
    pub level: f64,
    /// ‖z1(0)‖ alone, rad or m.
    pub position_error: f64,
    /// ‖z2(0)‖ alone, rad/s or m/s.
    pub velocity_error: f64,
    /// ‖τd(0)‖ alone, N·m or N.
    pub disturbance: f64,
    /// ‖τ̇d(0)‖ alone, N·m/s or N/s.
    pub disturbance_rate: f64,
}

impl Coverage {
    /// The coverage of the gains on the region with the certified Mm and MM (zero when the
    /// bounds or the reference leave no room).
    pub fn new(inputs: &Inputs<MomentumGains>) -> Coverage {
        let g = inputs.gains;
        let region = inputs.region;
        let (m_min, m_max) = (
            inputs.bounds.m_eig_min.certified,
            inputs.bounds.m_eig_max.certified,
        );
        let zero = Coverage {
            level: 0.0,
            position_error: 0.0,
            velocity_error: 0.0,
            disturbance: 0.0,
            disturbance_rate: 0.0,
        };
        if !(m_min.is_finite() && m_min > 0.0 && m_max.is_finite()) {
            return zero;
        }
        let lambda_max = g.lambda().diagonal().max();
        let (eps, gamma, alpha) = (p(g.epsilon()), p(g.gamma()), p(g.alpha()));
        let velocity_room = region.velocity_ball_radius() - region.ref_qd_max();
        let position_room = (0..region.dof())
            .filter_map(|i| region.position_margin(i))
            .fold(f64::INFINITY, f64::min);
        if !(velocity_room > 0.0 && position_room > 0.0) {
            return zero;
        }
        // √(2c) ≤ room / (1/√(γ Mm) + ‖Λ‖/√ε), and √(2c) ≤ √ε · min mᵢ.
        let per_root = p(1.0) / (gamma * p(m_min)).sqrt() + p(lambda_max) / eps.sqrt();
        let by_velocity = (p(velocity_room) / per_root).lo;
        let by_position = (eps.sqrt() * p(position_room)).lo;
        let root = by_velocity.min(by_position).max(0.0);
        let level = (p(root) * p(root) / p(2.0)).lo;
        let radius = |weight: Interval| (p(root) / weight.sqrt()).lo.max(0.0);
        Coverage {
            level,
            position_error: radius(eps),
            velocity_error: radius(gamma * p(m_max)),
            disturbance: radius(alpha),
            disturbance_rate: radius(alpha / p(g.stage_two_rates().min())),
        }
    }
}
