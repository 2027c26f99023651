//! The rates of C and Ṁ in the energy metric of M, certified over R: κ ≥ ‖M^{-1/2} C M^{-1/2}‖
//! and μ ≥ ‖M^{-1/2} Ṁ M^{-1/2}‖ (the sampled velocity loop of controller.md §7 contracts
//! when k1 beats them, [`crate::certificate::SamplingRemainder`]).
//!
//! Both matrices are linear in q̇ and the norm is convex in it, so for fixed q the maximum over
//! the velocity box is at a vertex, taken up to sign ([`VelocityNorm`]'s rule), for matrices of
//! at most [`VERTEX_JOINTS`] joints' velocities; beyond, the velocity box enters as one
//! interval. On a box of positions, with any nonsingular point matrix T (the inverse Cholesky factor of M at the
//! box's centre, so that T M Tᵀ ≈ I),
//!
//! ```text
//! ‖M^{-1/2} A M^{-1/2}‖ = ‖(TMTᵀ)^{-1/2} (TATᵀ) (TMTᵀ)^{-1/2}‖ ≤ ‖TATᵀ‖ / λmin(TMTᵀ)
//! ```
//!
//! evaluated on the interval matrices of M and A (centred enclosures, [`BoundForms`]): the
//! congruence is exact, so only the enclosures' widths and λmin's lower bound are lost, and
//! both shrink with the box. Ratios of Euclidean bounds, ‖A‖/λmin(M), are the one-box limit of
//! this without T; they lose the ratio of M's extreme eigenvalues.

use crate::bounds::enclosure::centred::Offsets;
use crate::bounds::enclosure::forms::{BoundForms, Form, QBox};
use crate::bounds::enclosure::interval_matrix::{
    lambda_min_lower, spectral_norm_upper, IntervalMatrix, SymmetricIntervalMatrix,
};
use crate::bounds::enclosure::objectives::{
    affordable_boxes, lower, rate_matrix, symmetric, vertices, with_lanes, RateMatrix, VelocityNorm,
};
use crate::bounds::enclosure::search::{search, BoxBound, BoxObjective, SearchSettings, Sense};
use crate::expr::Interval;
use nalgebra::DMatrix;

/// The relative gap at which a search stops.
const TOLERANCE: f64 = 0.02;

/// Velocity vertices are enumerated for matrices of at most this many joints' velocities
/// (2^(n−1) = 8 of them).
pub const VERTEX_JOINTS: usize = 4;

/// A certified rate beside the value at the worst box centre met.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnergyBound {
    pub certified: f64,
    pub sampled: f64,
}

/// sup over R of ‖M^{-1/2} A M^{-1/2}‖ for A = C ([`RateMatrix::Coriolis`]) or Ṁ
/// ([`RateMatrix::MassRate`]), with at most `budget` reference boxes ([`affordable_boxes`])
/// over `root` (the position box of
/// the joints M depends on), velocities |q̇_j| ≤ `qd_max[j]`.
pub fn energy_rate(
    forms: &BoundForms,
    matrix: RateMatrix,
    qd_max: &[f64],
    root: QBox,
    budget: usize,
) -> EnergyBound {
    let objective = EnergyNorm {
        norm: VelocityNorm {
            forms,
            matrix,
            qd_max: qd_max.to_vec(),
        },
    };
    let result = search(
        &objective,
        root,
        Sense::Max,
        &SearchSettings {
            tolerance: TOLERANCE,
            absolute: 0.0,
            max_boxes: affordable_boxes(forms, budget),
            seed: None,
            decide: None,
        },
        &|_| {},
    );
    EnergyBound {
        certified: result.certified,
        sampled: result.sampled,
    }
}

struct EnergyNorm<'a> {
    norm: VelocityNorm<'a>,
}

fn energy_norm<const D: usize>(o: &EnergyNorm, b: &QBox) -> BoxBound {
    let forms = o.norm.forms;
    let n = forms.dof();
    let offsets: Offsets<D> = forms.offsets(b);
    let c = b.centre();
    let mass = &forms.eval::<D>(Form::Mass, b, &offsets)[0];
    let slopes = forms.eval::<D>(Form::MassSlopes, b, &offsets);
    let centre_mass = symmetric(n, &forms.at(Form::Mass, &c)[0]);
    let centre_slopes = forms.at(Form::MassSlopes, &c);
    let unbounded = BoxBound {
        certified: f64::INFINITY,
        sampled: 0.0,
        split: None,
    };
    let Some(t) = centre_mass
        .clone()
        .cholesky()
        .and_then(|l| l.l().try_inverse())
    else {
        return unbounded;
    };
    let tt = t.transpose();
    let m =
        SymmetricIntervalMatrix::from_lower_fn(n, |i, j| mass[lower(i, j)].range).congruence(&tt);
    let floor = lambda_min_lower(&m);
    if floor.is_nan() || floor <= 0.0 {
        return unbounded;
    }
    let joints = o.norm.velocity_joints();
    let velocities = if joints.len() > VERTEX_JOINTS {
        Vec::new()
    } else {
        vertices(&o.norm.qd_max, &joints)
    };
    let ratio = |a: &IntervalMatrix| {
        let congruent = &(&t * a) * &tt;
        (Interval::point(spectral_norm_upper(&congruent)) / Interval::point(floor)).hi
    };
    let point = |v: &[f64]| {
        let a = DMatrix::from_row_slice(n, n, &rate_matrix(&o.norm, &centre_slopes, v));
        (&t * a * &tt).singular_values().max()
    };
    let (certified, sampled) = if velocities.is_empty() {
        // The whole velocity box at once: Σ_k [−v_k, v_k] A_k.
        let mut sum = IntervalMatrix::from_fn(n, n, |_, _| Interval::point(0.0));
        for &k in &joints {
            let mut unit = vec![0.0; n];
            unit[k] = 1.0;
            let a = rate_matrix(&o.norm, &slopes, &unit);
            let v = o.norm.qd_max[k];
            let term =
                IntervalMatrix::from_fn(n, n, |i, j| a[i * n + j].range * Interval::new(-v, v));
            sum = &sum + &term;
        }
        let corner: Vec<f64> = o.norm.qd_max.clone();
        (ratio(&sum), point(&corner))
    } else {
        velocities.iter().fold((0.0f64, 0.0f64), |(cert, samp), v| {
            let a = rate_matrix(&o.norm, &slopes, v);
            let a = IntervalMatrix::from_fn(n, n, |i, j| a[i * n + j].range);
            (cert.max(ratio(&a)), samp.max(point(v)))
        })
    };
    BoxBound {
        certified,
        sampled,
        split: None,
    }
}

impl BoxObjective for EnergyNorm<'_> {
    fn bound(&self, b: &QBox) -> BoxBound {
        with_lanes!(b.dims(), energy_norm(self, b))
    }
}
