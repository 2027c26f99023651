//! The inertia-weighted synthesis (controller.md §6b), with α = 1.
//!
//! 1. **K1** by the [`pencil`] program: rates M(q)⁻¹K1 in [ρ1, ω] at the sampled positions
//!    (and the cuts of the caps below).
//! 2. **L** by the pencil program with the observer LMI of (6w): L + ½Ṁ(q, q̇) ⪰ ρ_o M(q) and
//!    L ⪯ ωM(q), imposed at the sampled positions and, per position, at the two velocity-box
//!    vertices where ½Ṁ is most negative in the inertia metric (Ṁ is linear in q̇, so the worst
//!    q̇ for fixed q is a vertex); ρ_o ≤ 0 means no L exists under the cap. Then the worst
//!    state of R is sought by sampling the numeric reference: while the condition's margin
//!    there (in the metric of αL, where 1 means Ṁ is negligible) is below half of the target
//!    (`MARGIN_TARGET`, 0.85), that state becomes a new constraint and L is solved again
//!    (cutting planes). When there is no L, or the margin stays below the target, the cap ω is
//!    raised (at most three times), up to h·ω = 0.4 (`OBSERVER_CEILING`); with no L at the
//!    ceiling, or when the optimum does not grow with the cap, the design is infeasible at
//!    this rate; so it is when, with the cap at the ceiling and every cut taken, the margin
//!    at the worst sampled state is still ≤ 0 (no certificate could prove those gains:
//!    [`refuted`]). The certificate then proves the condition on all of R, or not.
//!
//!    The caps of K1 and L, too, hold at the sampled positions only, and M(q) can be smaller
//!    elsewhere. So the position of R with the largest gain–period product of §7 is sought by
//!    sampling, and while that product breaks the limit ½ its M becomes one more position of
//!    both programmes (a cut of the same kind), where the caps keep it at the ceiling. (A
//!    stricter threshold costs gains: at 0.45 the Stanford arm has none at its limits, though
//!    the certificate proves the gains of this one.)
//! 3. **Λ** = λI with λ = position_speed/h.
//! 4. **K2** = ¼ L D⁻¹ L with D = diag(max over the samples of M_ii): stage 2 critically damped
//!    on each joint's heaviest inertia (overdamped elsewhere), the fastest stage-2 rates
//!    below the observer's.
//! 5. **γ** (the coupling −γ M z2 of (4w)) and **ε**: V's weights are ε, γMm…γMM, α/MM…α/Mm,
//!    α/λmax(K2)…α/λmin(K2), and r0 grows with the ratio of the smallest to the largest.
//!    γ = Bm'/Mm and ε ∈ [Bm', BM'], with Bm' = min(1/MM, 1/λmax K2) and
//!    BM' = max(1/Mm, 1/λmin K2) the weights γ and ε do not set, keep that ratio at its best;
//!    ε is then the point of a log grid on [Bm', BM'] with the largest tracking decay
//!    min(p/ε, p/(γMM)), p = λmin of the tracking block.
//!
//!    The coupling makes z2 and the observer's error an oscillator at √γ s⁻¹ (M ż2 carries
//!    the error, whose derivative carries −γM z2, so M cancels), damped only by the rates of
//!    K1 and αL against M, which are slow on heavy joints; the explicit step of ζ (§7's
//!    discretisation) makes it grow by about hγ/2 s⁻¹. (On the xArm7 at 0.2 rad/s, γ ≈ 3080
//!    gives a mode at 55.7 rad/s and a spectral radius of 1.0006.) So while the spectral
//!    radius of §7's one-step map is ≥ 1 at a state of the programmes' positions (both
//!    velocity corners of each), γ is halved and ε chosen again; r0 shrinks with γ.

use super::pencil::{self, Lower, PencilError};
use super::{GainNeed, Infeasible, InfeasibleBy, SynthesisSettings};
use crate::bounds::sampled::{
    sample_extremum, Objective, SampledBounds, SamplingSettings, Sense, VelocityShape,
};
use crate::certificate::{
    eigen_range, fastest_search, largest_radius, ConditionName, GainPeriod, SampledState,
    GAIN_PERIOD_LIMIT,
};
use crate::controller::{GainValues, Gains, GainsError, ObserverGains};
use crate::rbd;
use crate::region::{box_vertices, Region};
use crate::robot::Robot;
use crate::structure::Structure;
use nalgebra::DMatrix;
use std::num::NonZeroUsize;

/// What the weighted synthesis found besides the gains.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct WeightedInfo {
    /// ρ1: the slowest velocity-loop rate at the samples, s⁻¹.
    pub velocity_rate: f64,
    /// ρ_o: the slowest observer rate of (6w) at the samples, s⁻¹.
    pub observer_rate: f64,
    /// The cap ω of the observer's rates, s⁻¹.
    pub observer_cap: f64,
    /// The smallest λmin(T(αL + ½Ṁ)T) found by sampling R (an estimate of the condition's
    /// margin).
    pub sampled_margin: f64,
    /// Constraints added by the cutting planes.
    pub cuts: usize,
    /// Times γ was halved for the stability of the discretised loop ([`synthesize`], 5).
    pub coupling_halvings: usize,
    /// LMIs of the last observer program.
    pub observer_lmis: usize,
}

/// Why the weighted synthesis failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum WeightedError {
    #[error("{0}")]
    Infeasible(Infeasible),
    #[error("the semidefinite program failed: {0}")]
    Solver(#[from] PencilError),
    #[error("the synthesised gains are invalid: {0}")]
    Gains(#[from] GainsError),
}

/// The velocity vertices searched for the worst ½Ṁ: all 2^n corners for n ≤ 8 (2^n ≤ 256),
/// from the all-negative one up ([`box_vertices`] in reverse), otherwise 256 corners picked by
/// a fixed pseudo-random sequence (bit i of a draw gives +q̇ᵢ).
fn corners(qd_max: &[f64]) -> Vec<Vec<f64>> {
    let n = qd_max.len();
    if n <= 8 {
        let mut all: Vec<Vec<f64>> = box_vertices(qd_max).collect();
        all.reverse();
        return all;
    }
    let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
    (0..256)
        .map(|_| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let bits = state >> 11;
            (0..n)
                .map(|i| {
                    if (bits >> (i % 53)) & 1 == 1 {
                        qd_max[i]
                    } else {
                        -qd_max[i]
                    }
                })
                .collect()
        })
        .collect()
}

/// The two corners at q whose ½Ṁ is most negative in the inertia metric, as lower
/// constraints of the observer program.
fn worst_corners(robot: &Robot, q: &[f64], qd_max: &[f64]) -> Vec<Lower> {
    let m = rbd::mass_matrix(robot, q);
    let dm = rbd::mass_matrix_derivatives(robot, q);
    let Some(chol) = m.clone().cholesky() else {
        return Vec::new();
    };
    let l_inv = chol
        .l()
        .try_inverse()
        .unwrap_or_else(|| DMatrix::identity(m.nrows(), m.nrows()));
    let mut scored: Vec<(f64, DMatrix<f64>)> = corners(qd_max)
        .into_iter()
        .map(|v| {
            let half = dm
                .iter()
                .zip(&v)
                .fold(DMatrix::zeros(m.nrows(), m.ncols()), |acc, (d, x)| {
                    acc + d * (0.5 * x)
                });
            let relative = pencil::sym(&(&l_inv * &half * l_inv.transpose()));
            (relative.symmetric_eigenvalues().min(), half)
        })
        .collect();
    scored.sort_by(|a, b| a.0.total_cmp(&b.0));
    scored
        .into_iter()
        .take(2)
        .map(|(_, f)| Lower { f, g: m.clone() })
        .collect()
}

/// Weighted gains for `robot` on `region` (module documentation), from the numeric reference
/// and the `sampled` estimates of R alone: the certified bounds are the certificate's, so an
/// infeasible design is known before they are computed.
pub fn synthesize(
    robot: &Robot,
    region: &Region,
    sampled: &SampledBounds,
    settings: &SynthesisSettings,
) -> Result<(Gains, WeightedInfo), WeightedError> {
    let n = robot.dof();
    let h = 1.0 / settings.rate_hz;
    let qd_max: Vec<f64> = region.joints().iter().map(|j| j.qd_max()).collect();
    let mut positions = region.sample_positions(settings.samples, 0x9a1);
    let mut masses: Vec<DMatrix<f64>> = positions
        .iter()
        .map(|q| rbd::mass_matrix(robot, q))
        .collect();
    let mut observer_lower: Vec<Lower> = positions
        .iter()
        .flat_map(|q| worst_corners(robot, q, &qd_max))
        .collect();
    let lambda = DMatrix::identity(n, n) * (settings.position_speed * settings.rate_hz);
    let mut cap = Cap {
        omega: settings.omega(),
        ceiling: OBSERVER_CEILING * settings.rate_hz,
        raises: 0,
    };
    // Cuts of the observer LMI and of the caps, counted apart: a raise of the cap after the
    // LMI's cuts are spent still needs the caps' cuts.
    let (mut cuts, mut period_cuts) = (0, 0);
    // K1 and stage 2's D⁻¹ depend on the positions only: solved again after a cut of the caps.
    let mut k1 = velocity_gain(settings, n, &masses)?;
    let mut heaviest_inv = heaviest_inverse(n, &masses);
    // The cap and ρ_o of the last programme with the same constraints, for needed_cap.
    let mut previous = None;
    loop {
        let observer = |lower: &[Lower], omega: f64| {
            let upper: Vec<DMatrix<f64>> = masses.iter().map(|m| m * omega).collect();
            pencil::solve(settings.gain_form, n, lower, &upper)
        };
        let l = observer(&observer_lower, cap.omega)?;
        let solved = (cap.omega, l.rho);
        if l.rho <= 0.0 {
            // With the raises spent below the ceiling, the ceiling itself is tried: no L is
            // only ever the ceiling's answer (where infeasible's remedies are computed).
            let raised = needed_cap(previous, cap.omega, l.rho).is_some_and(|needed| {
                cap.raise(1.5 * needed / cap.omega) || cap.raise_to_ceiling()
            });
            if raised {
                previous = Some(solved);
                continue;
            }
            return Err(WeightedError::Infeasible(infeasible(
                &observer_lower,
                observer,
                previous,
                cap.omega,
                l.rho,
            )?));
        }
        let k2 = pencil::sym(&(&l.x * &heaviest_inv * &l.x * 0.25));
        let observer_gains = scalars(&lambda, &k1.x, &l.x, &k2, sampled, 1.0)?;
        let observer_gain = observer_gains.l() * observer_gains.alpha();
        let gains = Gains::from(observer_gains);
        // The caps hold at the programmes' positions; the position of R where the fastest
        // mode is fastest, by sampling, becomes a new position of both programmes when the
        // mode breaks the limit of §7 there.
        let fastest = sample_extremum(
            region,
            &GainPeriod {
                robot,
                gains: &gains,
                h,
            },
            &fastest_search(0x9e7 + period_cuts as u64),
        );
        if fastest.value >= GAIN_PERIOD_LIMIT && period_cuts < MAX_CUTS {
            masses.push(rbd::mass_matrix(robot, &fastest.q));
            positions.push(fastest.q);
            k1 = velocity_gain(settings, n, &masses)?;
            heaviest_inv = heaviest_inverse(n, &masses);
            period_cuts += 1;
            previous = None;
            continue;
        }
        // The LMI holds at the programme's samples; the worst state of R by sampling the
        // numeric reference (with local refinement) becomes a new constraint while its
        // margin is below half the target.
        let worst = sample_extremum(
            region,
            &ObserverMargin::new(robot, observer_gain),
            &SamplingSettings {
                samples: REFUTATION_SAMPLES,
                refinements: 4,
                seed: 0x0b5 + cuts as u64,
            },
        );
        if worst.value < 0.5 * MARGIN_TARGET && cuts < MAX_CUTS {
            observer_lower.extend(worst_corners(robot, &worst.q, &qd_max));
            cuts += 1;
            previous = None;
            continue;
        }
        let raised = worst.value < MARGIN_TARGET
            && (cap.raise((1.0 - worst.value) / (1.0 - MARGIN_TARGET))
                || (worst.value <= 0.0 && cap.raise_to_ceiling()));
        if raised {
            previous = Some(solved);
            continue;
        }
        if worst.value <= 0.0 {
            return Err(WeightedError::Infeasible(refuted(worst.value, cap.omega)));
        }
        // The coupling of (4w) is weakened until the discretised loop of §7 is stable at the
        // programmes' positions (module documentation, 5).
        let states: Vec<SampledState> = positions
            .iter()
            .flat_map(|q| SampledState::corners(robot, region, q.clone()))
            .collect();
        let mut gains = gains;
        let mut coupling_halvings = 0;
        while coupling_halvings < MAX_COUPLING_HALVINGS && largest_radius(&gains, h, &states) >= 1.0
        {
            coupling_halvings += 1;
            let scale = 0.5_f64.powi(coupling_halvings);
            gains = scalars(&lambda, &k1.x, &l.x, &k2, sampled, scale)?.into();
        }
        let info = WeightedInfo {
            velocity_rate: k1.rho,
            observer_rate: l.rho,
            observer_cap: cap.omega,
            sampled_margin: worst.value,
            cuts: cuts + period_cuts,
            coupling_halvings: coupling_halvings as usize,
            observer_lmis: observer_lower.len() + masses.len(),
        };
        return Ok((gains, info));
    }
}

/// K1 (n×n) by the pencil programme: rates M⁻¹K1 in [ρ1, ω] at the inertias `masses`.
fn velocity_gain(
    settings: &SynthesisSettings,
    n: usize,
    masses: &[DMatrix<f64>],
) -> Result<pencil::Pencil, PencilError> {
    let lower: Vec<Lower> = masses
        .iter()
        .map(|m| Lower {
            f: DMatrix::zeros(n, n),
            g: m.clone(),
        })
        .collect();
    let upper: Vec<DMatrix<f64>> = masses.iter().map(|m| m * settings.omega()).collect();
    pencil::solve(settings.gain_form, n, &lower, &upper)
}

/// D⁻¹ (n×n) with D = diag(max over `masses` of M_ii): each joint's heaviest inertia, for K2.
fn heaviest_inverse(n: usize, masses: &[DMatrix<f64>]) -> DMatrix<f64> {
    let heaviest = DMatrix::from_diagonal(&nalgebra::DVector::from_fn(n, |i, _| {
        masses.iter().map(|m| m[(i, i)]).fold(0.0, f64::max)
    }));
    heaviest
        .try_inverse()
        .unwrap_or_else(|| DMatrix::identity(n, n))
}

/// The cap at which the observer programme's optimum ρ_o(ω) would reach 0, from its value
/// `rho` at the cap `omega` and, when there is one, at a `previous` lower cap with the same
/// constraints; `None` when ρ_o does not grow with the cap. ρ_o is concave in ω (the
/// programme's constraints are jointly linear in ω, L and ρ_o), so the secant through two caps
/// reaches 0 no later than ρ_o does: its root is a lower bound of the cap needed, and a secant
/// that does not rise means no cap is enough. With one programme, the estimate takes ρ_o to
/// grow as fast as the cap (L = ωM would).
fn needed_cap(previous: Option<(f64, f64)>, omega: f64, rho: f64) -> Option<f64> {
    match previous {
        Some((w, r)) if w < omega => (rho > r).then(|| omega - rho * (omega - w) / (rho - r)),
        _ => Some(omega - rho),
    }
}

/// Why the observer programme has no L at the last cap `omega`, where its optimum is
/// `rho` ≤ 0: the cap needed, by [`needed_cap`]'s secant (through `previous`, or a programme
/// at [`SECANT_CAP`]·ω), and a velocity scale s that is enough at the samples. Ṁ is linear in
/// q̇, so scaling the velocity box by s scales the F of the lower constraints by s, and ρ_o(s)
/// is concave in s like ρ_o(ω) in ω: above the chord from ρ_o(0) (the programme without Ṁ) to
/// ρ_o(1) = `rho`, so positive for s < ρ_o(0)/(ρ_o(0) − `rho`).
fn infeasible<P>(
    lower: &[Lower],
    observer: P,
    previous: Option<(f64, f64)>,
    omega: f64,
    rho: f64,
) -> Result<Infeasible, PencilError>
where
    P: Fn(&[Lower], f64) -> Result<pencil::Pencil, PencilError>,
{
    let second = match previous {
        Some(p) if p.0 < omega => p,
        _ => {
            let lower_cap = SECANT_CAP * omega;
            (lower_cap, observer(lower, lower_cap)?.rho)
        }
    };
    let gain = match needed_cap(Some(second), omega, rho) {
        Some(cap) => GainNeed::AtLeast {
            gain: cap,
            rate_hz: cap / OBSERVER_CEILING,
        },
        None => GainNeed::NoGain,
    };
    let still: Vec<Lower> = lower
        .iter()
        .map(|c| Lower {
            f: DMatrix::zeros(c.f.nrows(), c.f.ncols()),
            g: c.g.clone(),
        })
        .collect();
    let rho_still = observer(&still, omega)?.rho;
    Ok(Infeasible {
        condition: ConditionName::ObserverLmi,
        allowed: omega,
        gain,
        velocity_scale: (rho_still / (rho_still - rho)).max(0.0),
        try_weighted: false,
        shown_by: InfeasibleBy::Constraints,
    })
}

/// Why gains whose condition fails at a sampled state of R, with `margin` ≤ 0 in the metric
/// of αL, are the best at the cap `omega`: what that state needs with them. There
/// λmin(T(cαL + ½Ṁ)T) = c − (1 − margin), so L needs a factor c > 1 − margin (a cap of
/// c·ω, a rate c times the rate at the ceiling); and λmin(I + s·T½ṀT) is concave in the
/// velocity scale s, 1 at s = 0 and `margin` at s = 1, so it is positive for
/// s < 1/(1 − margin).
fn refuted(margin: f64, omega: f64) -> Infeasible {
    let factor = 1.0 - margin;
    Infeasible {
        condition: ConditionName::ObserverLmi,
        allowed: omega,
        gain: GainNeed::AtLeast {
            gain: factor * omega,
            rate_hz: factor * omega / OBSERVER_CEILING,
        },
        velocity_scale: 1.0 / factor,
        try_weighted: false,
        shown_by: InfeasibleBy::SampledState { margin },
    }
}

/// The cap ω of the observer's rates, raised at most [`MAX_RAISES`] times (see
/// [`synthesize`]): raising it to c·ω lets L grow by c, which divides the part of Ṁ in the
/// condition by c.
struct Cap {
    omega: f64,
    ceiling: f64,
    raises: usize,
}

impl Cap {
    /// Raises the cap by `factor` up to the ceiling, unless it was raised [`MAX_RAISES`] times
    /// or is there.
    fn raise(&mut self, factor: f64) -> bool {
        let can = self.raises < MAX_RAISES && self.omega < self.ceiling;
        if can {
            self.raises += 1;
            self.omega = (factor * self.omega).min(self.ceiling);
        }
        can
    }

    /// Sets the cap to the ceiling, unless it is there.
    fn raise_to_ceiling(&mut self) -> bool {
        let below = self.omega < self.ceiling;
        self.omega = self.ceiling;
        below
    }
}

/// The second cap of [`needed_cap`]'s secant at the ceiling, as a fraction of it.
const SECANT_CAP: f64 = 0.8;

/// Raises of the cap at most: a raise by the estimated factor can fall just short when the
/// samples of the next programme are less favourable.
const MAX_RAISES: usize = 3;

/// λmin(T(αL + ½Ṁ(q, q̇))T) with T = (αL)^(−1/2), the observer condition of (6w) in the metric
/// of αL (1 without Ṁ), from the numeric reference: minimised over R to refute a candidate L.
struct ObserverMargin<'a> {
    robot: &'a Robot,
    scaling: DMatrix<f64>,
}

impl ObserverMargin<'_> {
    /// The margin of the observer gain αL = `alpha_l`.
    fn new(robot: &Robot, alpha_l: DMatrix<f64>) -> ObserverMargin<'_> {
        let al = alpha_l;
        let e = al.symmetric_eigen();
        let d = DMatrix::from_diagonal(&e.eigenvalues.map(|x| 1.0 / x.sqrt()));
        ObserverMargin {
            robot,
            scaling: &e.eigenvectors * d * e.eigenvectors.transpose(),
        }
    }
}

impl Objective for ObserverMargin<'_> {
    fn sense(&self) -> Sense {
        Sense::Min
    }

    fn velocity_shape(&self) -> VelocityShape {
        // λmin of a matrix affine in q̇ is concave: its minimum is at a vertex.
        VelocityShape::Vertices { even: false }
    }

    fn at(&self, q: &[f64]) -> impl Fn(&[f64]) -> f64 {
        let t = &self.scaling;
        let e: Vec<DMatrix<f64>> = rbd::mass_matrix_derivatives(self.robot, q)
            .iter()
            .map(|d| t * d * t * 0.5)
            .collect();
        let n = t.nrows();
        move |qd: &[f64]| {
            let m = e
                .iter()
                .zip(qd)
                .fold(DMatrix::identity(n, n), |acc, (d, v)| acc + d * *v);
            pencil::sym(&m).symmetric_eigenvalues().min()
        }
    }
}

/// Rounds of cutting planes at most, of the observer LMI and of the caps each.
const MAX_CUTS: usize = 6;

/// The margin the observer condition is designed for, in the metric of αL (where 1 means
/// Ṁ is negligible): a proof over wide boxes of many joints needs most of it.
const MARGIN_TARGET: f64 = 0.85;

/// Quasi-random positions of each refutation search.
const REFUTATION_SAMPLES: NonZeroUsize = match NonZeroUsize::new(512) {
    Some(n) => n,
    None => unreachable!(),
};

/// Halvings of γ at most for the stability of the discretised loop ([`synthesize`], 5): down
/// to γ/1024. The oscillator's growth falls with γ, so a loop still unstable then is so for
/// another reason, which the certificate reports.
const MAX_COUPLING_HALVINGS: i32 = 10;

/// The largest h·ω the observer may be given when the default speed is not enough: below the
/// gain-period limit ½ of controller.md §7, with room for the spectral-radius check.
const OBSERVER_CEILING: f64 = 0.4;

/// The gains with α = 1 and γ, ε chosen as in the module documentation, γ times
/// `coupling_scale` (≤ 1).
fn scalars(
    lambda: &DMatrix<f64>,
    k1: &DMatrix<f64>,
    l: &DMatrix<f64>,
    k2: &DMatrix<f64>,
    sampled: &SampledBounds,
    coupling_scale: f64,
) -> Result<ObserverGains, GainsError> {
    // The scalars only shape V, so they come from the sampled extremes of M, the best
    // estimates of the true ones; the certificate recomputes everything from the certified
    // bounds. (A loose certified Mm would make γ = Bm'/Mm needlessly large, and with it the
    // coupling γM z2 of (4w), which the sampled loop then cannot bear.)
    let (m_min, m_max) = (sampled.m_eig_min.value, sampled.m_eig_max.value);
    let (k2_min, k2_max) = eigen_range(k2);
    let low = (1.0 / m_max).min(1.0 / k2_max);
    let high = (1.0 / m_min).max(1.0 / k2_min);
    let gamma = coupling_scale * low / m_min;
    let lambda_min = eigen_range(lambda).0;
    let k1_min = eigen_range(k1).0;
    // The tracking block's smallest eigenvalue for diagonal-like gains: per joint the 2×2
    // [[ελ, −ε/2], [−ε/2, γk]], at the extreme eigenvalues of Λ and K1.
    let block = |eps: f64| {
        let (a, c, b) = (eps * lambda_min, gamma * k1_min, eps / 2.0);
        ((a + c) - ((a - c).powi(2) + 4.0 * b * b).sqrt()) / 2.0
    };
    let steps = 48;
    let epsilon = (0..=steps)
        .map(|k| low * (high / low).powf(k as f64 / steps as f64))
        .filter(|e| e.is_finite() && *e > 0.0)
        .map(|e| {
            let p = block(e);
            (e, (p / e).min(p / (gamma * m_max)))
        })
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map_or(low, |(e, _)| e);
    ObserverGains::new(GainValues {
        lambda: lambda.clone(),
        k1: k1.clone(),
        l: l.clone(),
        k2: k2.clone(),
        gamma,
        alpha: 1.0,
        epsilon,
        structure: Structure::Weighted,
    })
}
