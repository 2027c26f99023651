//! The design record: the JSON contract of `dob design` (read back by `dob certify`,
//! `dob generate` and `dob simulate`). Its keys are fixed; new keys may be added, none renamed.
//!
//! Matrices are full n×n row lists, even when diagonal; `null` marks a continuous joint's
//! missing position limits. The same inputs give a byte-identical record: no times, no
//! host-dependent values (every search is limited by a count of boxes, and the semidefinite
//! programmes run on dob's deterministic LAPACK unless built with the `openblas` feature).

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// f64 fields that may be infinite or NaN (an unbounded certified bound, a failed condition):
/// JSON has no such numbers, so they are written as the strings `"inf"`, `"-inf"` and `"nan"`,
/// and read back as the same values.
mod extended {
    use super::*;

    #[derive(Serialize, Deserialize)]
    #[serde(untagged)]
    enum Number {
        Finite(f64),
        Text(String),
    }

    fn to_number(x: f64) -> Number {
        if x.is_finite() {
            Number::Finite(x)
        } else if x.is_nan() {
            Number::Text("nan".to_string())
        } else if x > 0.0 {
            Number::Text("inf".to_string())
        } else {
            Number::Text("-inf".to_string())
        }
    }

    fn from_number<E: serde::de::Error>(n: Number) -> Result<f64, E> {
        match n {
            Number::Finite(x) => Ok(x),
            Number::Text(t) => match t.as_str() {
                "inf" => Ok(f64::INFINITY),
                "-inf" => Ok(f64::NEG_INFINITY),
                "nan" => Ok(f64::NAN),
                other => Err(E::custom(format!("'{other}' is not a number"))),
            },
        }
    }

    pub fn serialize<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
        to_number(*x).serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        from_number(Number::deserialize(d)?)
    }

    /// The same for arrays of two.
    pub mod pair {
        use super::*;
        pub fn serialize<S: Serializer>(x: &[f64; 2], s: S) -> Result<S::Ok, S::Error> {
            [to_number(x[0]), to_number(x[1])].serialize(s)
        }
        pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 2], D::Error> {
            let [a, b] = <[Number; 2]>::deserialize(d)?;
            Ok([from_number(a)?, from_number(b)?])
        }
    }

    /// The same for optional numbers.
    pub mod option {
        use super::*;
        pub fn serialize<S: Serializer>(x: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
            x.map(to_number).serialize(s)
        }
        pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
            Option::<Number>::deserialize(d)?
                .map(from_number)
                .transpose()
        }
    }

    /// The same for vectors.
    pub mod vec {
        use super::*;
        pub fn serialize<S: Serializer>(x: &[f64], s: S) -> Result<S::Ok, S::Error> {
            x.iter()
                .map(|&v| to_number(v))
                .collect::<Vec<_>>()
                .serialize(s)
        }
        pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
            Vec::<Number>::deserialize(d)?
                .into_iter()
                .map(from_number)
                .collect()
        }
    }

    /// The same for optional arrays of three.
    pub mod triple {
        use super::*;
        pub fn serialize<S: Serializer>(x: &Option<[f64; 3]>, s: S) -> Result<S::Ok, S::Error> {
            x.map(|[a, b, c]| [to_number(a), to_number(b), to_number(c)])
                .serialize(s)
        }
        pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<[f64; 3]>, D::Error> {
            match Option::<[Number; 3]>::deserialize(d)? {
                None => Ok(None),
                Some([a, b, c]) => Ok(Some([from_number(a)?, from_number(b)?, from_number(c)?])),
            }
        }
    }
}

/// `robot`: which URDF the design is for.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RobotRecord {
    pub name: String,
    /// SHA-256 of the URDF file's bytes, lowercase hex.
    pub sha256: String,
    /// dob's joint order.
    pub joints: Vec<String>,
    /// The URDF's path as the design was given it (where `dob generate` finds the robot).
    #[serde(default)]
    pub path: String,
    /// The `--base/--tip/--lock` selection of the design.
    #[serde(default)]
    pub selection: SelectionRecord,
}

/// Which part of the URDF the design is for.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SelectionRecord {
    pub base: Option<String>,
    pub tip: Option<String>,
    /// `JOINT=VALUE` as given.
    pub locks: Vec<String>,
}

/// `region`: R as the design used it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RegionRecord {
    pub q_min: Vec<Option<f64>>,
    pub q_max: Vec<Option<f64>>,
    pub qd_max: Vec<f64>,
    pub ref_qd_max: f64,
    pub ref_qdd_max: f64,
    /// The fraction of each limited joint's range the reference keeps from its limits.
    pub ref_q_margin: f64,
}

/// `gains`, with α = 1 for designs (any positive α for hand-written gains), in the shape of
/// the record's structure: `{"Lambda", "K1", "L", "K2", "gamma", "alpha", "epsilon"}` for the
/// paper's and the weighted structure, `{"Lambda", "k1", "A", "B", "gamma", "alpha",
/// "epsilon"}` for the momentum structure (k1 a number, the rest n×n row lists).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum GainsRecord {
    Observer(ObserverGainsRecord),
    Momentum(MomentumGainsRecord),
}

/// Read by its keys, so that a missing, unknown or mistyped key is named (an untagged enum
/// would only say that neither shape matched).
impl<'de> Deserialize<'de> for GainsRecord {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<GainsRecord, D::Error> {
        #[derive(Deserialize)]
        #[serde(deny_unknown_fields)]
        #[allow(non_snake_case)]
        struct Keys {
            Lambda: Vec<Vec<f64>>,
            K1: Option<Vec<Vec<f64>>>,
            L: Option<Vec<Vec<f64>>>,
            K2: Option<Vec<Vec<f64>>>,
            k1: Option<f64>,
            A: Option<Vec<Vec<f64>>>,
            B: Option<Vec<Vec<f64>>>,
            gamma: f64,
            alpha: f64,
            epsilon: f64,
        }
        let k = Keys::deserialize(d)?;
        match (k.K1, k.L, k.K2, k.k1, k.A, k.B) {
            (Some(k1_matrix), Some(l), Some(k2), None, None, None) => {
                Ok(GainsRecord::Observer(ObserverGainsRecord {
                    Lambda: k.Lambda,
                    K1: k1_matrix,
                    L: l,
                    K2: k2,
                    gamma: k.gamma,
                    alpha: k.alpha,
                    epsilon: k.epsilon,
                }))
            }
            (None, None, None, Some(k1), Some(a), Some(b)) => {
                Ok(GainsRecord::Momentum(MomentumGainsRecord {
                    Lambda: k.Lambda,
                    k1,
                    A: a,
                    B: b,
                    gamma: k.gamma,
                    alpha: k.alpha,
                    epsilon: k.epsilon,
                }))
            }
            _ => Err(serde::de::Error::custom(
                "the gains have neither exactly the keys K1, L, K2 (the paper's and the weighted \
                 structure) nor exactly k1, A, B (the momentum structure)",
            )),
        }
    }
}

/// The gains of (2), (4)/(4w), (5).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct ObserverGainsRecord {
    pub Lambda: Vec<Vec<f64>>,
    pub K1: Vec<Vec<f64>>,
    pub L: Vec<Vec<f64>>,
    pub K2: Vec<Vec<f64>>,
    pub gamma: f64,
    pub alpha: f64,
    pub epsilon: f64,
}

/// The gains of (2m), (4m) (controller.md §6c).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct MomentumGainsRecord {
    pub Lambda: Vec<Vec<f64>>,
    pub k1: f64,
    pub A: Vec<Vec<f64>>,
    pub B: Vec<Vec<f64>>,
    pub gamma: f64,
    pub alpha: f64,
    pub epsilon: f64,
}

/// One bound beside its estimate.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BoundRecord {
    #[serde(with = "extended")]
    pub certified: f64,
    #[serde(with = "extended")]
    pub sampled: f64,
    /// |certified − sampled| / |sampled|.
    #[serde(with = "extended")]
    pub gap: f64,
    pub boxes: usize,
    pub converged: bool,
}

/// `bounds`: the five bounds of controller.md §5 over R.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[allow(non_snake_case)]
pub struct BoundsRecord {
    pub M_eig_min: BoundRecord,
    pub M_eig_max: BoundRecord,
    pub C_norm_max: BoundRecord,
    pub Mdot_norm_max: BoundRecord,
    pub Minv_dot_norm_max: BoundRecord,
}

/// One condition of the certificate.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ConditionRecord {
    pub name: String,
    pub statement: String,
    #[serde(with = "extended")]
    pub value: f64,
    #[serde(with = "extended")]
    pub threshold: f64,
    /// `>` or `<`.
    pub relation: Relation,
    #[serde(with = "extended")]
    pub margin: f64,
    pub holds: bool,
    /// `certified` or `sampled`.
    pub evidence: Evidence,
    /// For a certified condition, its value at the worst sampled state (an estimate), where
    /// the certificate computes one.
    #[serde(default, with = "extended::option")]
    pub sampled: Option<f64>,
}

impl ConditionRecord {
    /// The value beside its threshold: 4 significant digits, or more (up to 16) while the two
    /// would read the same, so that a spectral radius of 0.99999984 does not print as the
    /// threshold 1.0000e0 it is below.
    pub fn value_text(&self) -> String {
        value_beside(self.value, self.threshold)
    }

    /// The failed condition in words, for a one-sentence message: its statement, value and
    /// threshold and, for a certified condition with a sampled value, what that value says.
    /// When it holds, tighter bounds may still prove the condition (a larger `--budget`); when
    /// it fails too, the condition fails at a state of R, so no bound can prove it.
    pub fn failure(&self) -> String {
        let at_sample = match self.sampled {
            Some(s) if self.satisfied_by(s) => {
                format!("; sampled {s:.4e} holds, so a larger --budget may prove it")
            }
            Some(s) => format!("; sampled {s:.4e} fails too, so no budget proves it"),
            None => String::new(),
        };
        format!(
            "{} ({} {} {:.4e}{at_sample})",
            self.statement,
            self.value_text(),
            self.relation,
            self.threshold
        )
    }

    /// Whether `value` is on the good side of the threshold.
    fn satisfied_by(&self, value: f64) -> bool {
        match self.relation {
            Relation::Below => value < self.threshold,
            Relation::Above => value > self.threshold,
        }
    }
}

/// `certificate`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CertificateRecord {
    pub holds: bool,
    /// ρ with V̇ ≤ −2ρV₀ (V₀: V without its η̃ term).
    #[serde(with = "extended")]
    pub decay_rate: f64,
    #[serde(with = "extended")]
    pub r0: f64,
    pub conditions: Vec<ConditionRecord>,
    /// Bm, BM with ½Bm‖E‖² ≤ V ≤ ½BM‖E‖².
    #[serde(with = "extended::pair")]
    pub lyapunov_range: [f64; 2],
    /// λ1, λ2, λ3 of (27a–c) (paper structure).
    #[serde(with = "extended::triple")]
    pub lambdas: Option<[f64; 3]>,
    /// In plain words: which starts, errors and disturbances the certificate covers.
    pub coverage: String,
    /// The momentum structure's coverage in physical units (controller.md §6c): the largest
    /// ‖z1(0)‖, ‖z2(0)‖, ‖τd(0)‖, ‖τ̇d(0)‖, each alone, whose starts stay in R (all four at once:
    /// half of each), and the level of V whose sublevel set stays in R.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub starts: Option<Coverage>,
    /// The momentum structure's sampling remainders of controller.md §7 and the ultimate bounds
    /// they imply: beside the conditions, not among them (`holds` does not read it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sampling_remainder: Option<SamplingRemainderRecord>,
}

/// A bound beside the value attained at sampled states.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct EstimatedRecord {
    #[serde(with = "extended")]
    pub certified: f64,
    #[serde(with = "extended")]
    pub sampled: f64,
}

/// Per-joint bounds beside the values attained at sampled states.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PerJointRecord {
    #[serde(with = "extended::vec")]
    pub certified: Vec<f64>,
    #[serde(with = "extended::vec")]
    pub sampled: Vec<f64>,
}

/// `certificate.sampling_remainder`: see [`crate::certificate::SamplingRemainder`], whose
/// fields it carries (units there).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SamplingRemainderRecord {
    pub proven: bool,
    /// Of the energy-metric rates the bounds use.
    pub evidence: Evidence,
    pub limitations: Vec<Limitation>,
    #[serde(with = "extended")]
    pub reference_jerk: f64,
    pub coriolis_rate: EstimatedRecord,
    pub mass_rate: EstimatedRecord,
    #[serde(with = "extended")]
    pub contraction: f64,
    /// The last round's set: ‖q̇‖ ≤ speed, ‖q̈‖ ≤ acceleration.
    #[serde(with = "extended")]
    pub speed: f64,
    #[serde(with = "extended")]
    pub acceleration: f64,
    pub momentum_rate: PerJointRecord,
    #[serde(with = "extended::vec")]
    pub observer_remainder: Vec<f64>,
    pub tracking_remainder: PerJointRecord,
    #[serde(with = "extended::vec")]
    pub estimation_error: Vec<f64>,
    #[serde(with = "extended")]
    pub velocity_error: f64,
    #[serde(with = "extended")]
    pub position_error: f64,
    #[serde(with = "extended")]
    pub velocity_room: f64,
    #[serde(with = "extended")]
    pub position_room: f64,
    pub in_region: bool,
    pub starts: Option<RemainderStarts>,
    pub rounds: usize,
    pub boxes: usize,
}

impl SamplingRemainderRecord {
    fn new(r: &SamplingRemainder) -> SamplingRemainderRecord {
        SamplingRemainderRecord {
            proven: r.proven,
            evidence: r.evidence,
            limitations: r.limitations.clone(),
            reference_jerk: r.reference_jerk,
            coriolis_rate: EstimatedRecord {
                certified: r.coriolis_rate.certified,
                sampled: r.coriolis_rate.sampled,
            },
            mass_rate: EstimatedRecord {
                certified: r.mass_rate.certified,
                sampled: r.mass_rate.sampled,
            },
            contraction: r.contraction,
            speed: r.speed,
            acceleration: r.acceleration,
            momentum_rate: PerJointRecord {
                certified: r.momentum_rate.clone(),
                sampled: r.momentum_rate_sampled.clone(),
            },
            observer_remainder: r.observer_remainder.clone(),
            tracking_remainder: PerJointRecord {
                certified: r.tracking_remainder.clone(),
                sampled: r.tracking_remainder_sampled.clone(),
            },
            estimation_error: r.estimation_error.clone(),
            velocity_error: r.velocity_error,
            position_error: r.position_error,
            velocity_room: r.velocity_room,
            position_room: r.position_room,
            in_region: r.in_region,
            starts: r.starts,
            rounds: r.rounds,
            boxes: r.boxes,
        }
    }
}

/// One joint's torque for the reference envelope against its effort limit: `needed` and
/// `exceeds` from sampled positions (an estimate), `certified` a bound over R (the momentum
/// certificate's, which decides whether the no-saturation assumption is proven).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EffortRecord {
    pub joint: String,
    pub needed: f64,
    pub limit: Option<f64>,
    pub exceeds: bool,
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        with = "extended::option"
    )]
    pub certified: Option<f64>,
}

/// The whole record.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DesignRecord {
    pub robot: RobotRecord,
    pub structure: Structure,
    pub rate_hz: f64,
    pub gain_form: GainForm,
    pub gravity: [f64; 3],
    pub region: RegionRecord,
    pub gains: GainsRecord,
    pub bounds: BoundsRecord,
    pub certificate: CertificateRecord,
    /// What each structure needs on this robot (controller.md §6b).
    pub requirements: RequirementsRecord,
    pub effort: Vec<EffortRecord>,
    /// What the synthesis was asked for and found (rates of the loops at the samples, cutting
    /// planes).
    pub synthesis: SynthesisRecord,
    pub solver: SolverRecord,
    pub versions: VersionsRecord,
}

/// An f64 that the record writes as `null` when it is not finite (serde_json's way), read
/// back as NaN.
fn nullable<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// One requirement: the sampled estimate and the certified bound (NaN, written `null`, where
/// none was computed).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct NeedRecord {
    #[serde(deserialize_with = "nullable")]
    pub certified: f64,
    #[serde(deserialize_with = "nullable")]
    pub sampled: f64,
}

/// `requirements`: what each structure needs on the robot (crate::gains::requirements), keys
/// in alphabetical order.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RequirementsRecord {
    pub momentum_m_min: NeedRecord,
    pub paper_alpha_l: NeedRecord,
    pub paper_k1: NeedRecord,
    pub paper_observer_rate: NeedRecord,
    pub paper_velocity_rate: NeedRecord,
    pub weighted_alpha_l: NeedRecord,
    pub weighted_observer_rate: NeedRecord,
}

/// `synthesis`: the synthesis settings and, for the weighted structure, what it found; keys in
/// alphabetical order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SynthesisRecord {
    pub check_samples: usize,
    pub position_speed: f64,
    pub samples: usize,
    pub speed: f64,
    pub weighted: Option<WeightedRecord>,
}

/// What the weighted synthesis found besides the gains (crate::gains::weighted::WeightedInfo),
/// keys in alphabetical order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WeightedRecord {
    pub coupling_halvings: usize,
    pub cuts: usize,
    #[serde(deserialize_with = "nullable")]
    pub observer_cap: f64,
    pub observer_lmis: usize,
    #[serde(deserialize_with = "nullable")]
    pub observer_rate: f64,
    #[serde(deserialize_with = "nullable")]
    pub sampled_margin: f64,
    #[serde(deserialize_with = "nullable")]
    pub velocity_rate: f64,
}

/// `solver`: which solver solved the semidefinite programmes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SolverRecord {
    pub name: String,
    pub version: String,
}

/// `versions`: the version of dob-design that made the record.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct VersionsRecord {
    pub dob_design: String,
}

use super::effort::effort_records;
use super::json::JsonError;
use super::{Design, DesignSettings};
use crate::bounds::certified::Bound;
use crate::certificate::{
    Certificate, Coverage, EffortCheck, EffortVerdict, Limitation, RemainderStarts,
    SamplingRemainder,
};
use crate::condition::{Evidence, Relation};
use crate::controller::{
    GainMatrix, GainValues, Gains, GainsError, MomentumGains, MomentumValues, ObserverGains,
};
use crate::controller::{GainsShape, Structure};
use crate::gains::form::GainForm;
use crate::gains::requirements::{Need, Requirements};
use crate::gains::weighted::WeightedInfo;
use crate::region::{JointRange, Region};
use crate::robot::Robot;
use crate::sdp::solver_info;
use nalgebra::DMatrix;
use sha2::{Digest, Sha256};

/// SHA-256 of some bytes, lowercase hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// A matrix as row lists.
pub fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    m.row_iter().map(|r| r.iter().copied().collect()).collect()
}

/// Row lists as a matrix (`None` unless square of size n).
pub fn matrix(rows: &[Vec<f64>], n: usize) -> Option<DMatrix<f64>> {
    (rows.len() == n && rows.iter().all(|r| r.len() == n))
        .then(|| DMatrix::from_fn(n, n, |i, j| rows[i][j]))
}

/// Row lists as the n×n gain `which`, or the error naming it with the lengths of its rows.
fn gain_matrix(which: GainMatrix, rows: &[Vec<f64>], n: usize) -> Result<DMatrix<f64>, GainsError> {
    matrix(rows, n).ok_or_else(|| GainsError::Rows {
        matrix: which,
        lengths: rows.iter().map(Vec::len).collect(),
        expected: n,
    })
}

impl NeedRecord {
    fn new(n: &Need) -> NeedRecord {
        NeedRecord {
            certified: n.certified,
            sampled: n.sampled,
        }
    }
}

impl RequirementsRecord {
    /// The record of what each structure needs.
    pub fn new(r: &Requirements) -> RequirementsRecord {
        RequirementsRecord {
            momentum_m_min: NeedRecord::new(&r.momentum_m_min),
            paper_alpha_l: NeedRecord::new(&r.paper_alpha_l),
            paper_k1: NeedRecord::new(&r.paper_k1),
            paper_observer_rate: NeedRecord::new(&r.paper_observer_rate),
            paper_velocity_rate: NeedRecord::new(&r.paper_velocity_rate),
            weighted_alpha_l: NeedRecord::new(&r.weighted_alpha_l),
            weighted_observer_rate: NeedRecord::new(&r.weighted_observer_rate),
        }
    }
}

impl WeightedRecord {
    fn new(w: &WeightedInfo) -> WeightedRecord {
        WeightedRecord {
            coupling_halvings: w.coupling_halvings,
            cuts: w.cuts,
            observer_cap: w.observer_cap,
            observer_lmis: w.observer_lmis,
            observer_rate: w.observer_rate,
            sampled_margin: w.sampled_margin,
            velocity_rate: w.velocity_rate,
        }
    }
}

impl RegionRecord {
    /// The record of R.
    pub fn new(region: &Region, margin: f64) -> RegionRecord {
        let limit = |f: fn(f64, f64) -> f64| {
            region
                .joints()
                .iter()
                .map(|j| match j.range() {
                    JointRange::Limited { lower, upper } => Some(f(lower, upper)),
                    JointRange::FullTurn => None,
                })
                .collect()
        };
        RegionRecord {
            q_min: limit(|lo, _| lo),
            q_max: limit(|_, hi| hi),
            qd_max: region.joints().iter().map(|j| j.qd_max()).collect(),
            ref_qd_max: region.ref_qd_max(),
            ref_qdd_max: region.ref_qdd_max(),
            ref_q_margin: margin,
        }
    }
}

impl GainsRecord {
    /// The record of validated gains.
    pub fn new(gains: &Gains) -> GainsRecord {
        match gains {
            Gains::Observer(g) => GainsRecord::Observer(ObserverGainsRecord {
                Lambda: rows(g.lambda()),
                K1: rows(g.k1()),
                L: rows(g.l()),
                K2: rows(g.k2()),
                gamma: g.gamma(),
                alpha: g.alpha(),
                epsilon: g.epsilon(),
            }),
            Gains::Momentum(g) => GainsRecord::Momentum(MomentumGainsRecord {
                Lambda: rows(g.lambda()),
                k1: g.k1(),
                A: rows(g.a()),
                B: rows(g.b()),
                gamma: g.gamma(),
                alpha: g.alpha(),
                epsilon: g.epsilon(),
            }),
        }
    }

    /// The gains of this record for a robot with `n` joints and the given structure: its keys
    /// must be those of the structure's shape, and every matrix n×n.
    pub fn gains(&self, n: usize, structure: Structure) -> Result<Gains, GainsError> {
        match (self, structure.shape()) {
            (GainsRecord::Observer(r), GainsShape::Observer) => {
                Ok(Gains::Observer(ObserverGains::new(GainValues {
                    lambda: gain_matrix(GainMatrix::Lambda, &r.Lambda, n)?,
                    k1: gain_matrix(GainMatrix::K1, &r.K1, n)?,
                    l: gain_matrix(GainMatrix::L, &r.L, n)?,
                    k2: gain_matrix(GainMatrix::K2, &r.K2, n)?,
                    gamma: r.gamma,
                    alpha: r.alpha,
                    epsilon: r.epsilon,
                    structure,
                })?))
            }
            (GainsRecord::Momentum(r), GainsShape::Momentum) => {
                Ok(Gains::Momentum(MomentumGains::new(MomentumValues {
                    lambda: gain_matrix(GainMatrix::Lambda, &r.Lambda, n)?,
                    k1: r.k1,
                    a: gain_matrix(GainMatrix::A, &r.A, n)?,
                    b: gain_matrix(GainMatrix::B, &r.B, n)?,
                    gamma: r.gamma,
                    alpha: r.alpha,
                    epsilon: r.epsilon,
                })?))
            }
            (_, _) => Err(GainsError::Shape { structure }),
        }
    }
}

impl BoundRecord {
    fn new(b: &Bound) -> BoundRecord {
        BoundRecord {
            certified: b.certified,
            sampled: b.sampled,
            gap: b.gap(),
            boxes: b.boxes,
            converged: b.converged,
        }
    }
}

impl CertificateRecord {
    /// The record of a certificate on `region`.
    pub fn new(c: &Certificate, region: &Region, margin: f64) -> CertificateRecord {
        CertificateRecord {
            holds: c.holds,
            decay_rate: c.decay_rate,
            r0: c.r0,
            conditions: c
                .conditions
                .iter()
                .map(|k| ConditionRecord {
                    name: k.name.key().to_string(),
                    statement: k.name.statement().to_string(),
                    value: k.value,
                    threshold: k.threshold,
                    relation: k.relation,
                    margin: k.margin,
                    holds: k.holds,
                    evidence: k.evidence,
                    sampled: k.sampled,
                })
                .collect(),
            lyapunov_range: [c.lyapunov.lower, c.lyapunov.upper],
            lambdas: c.lambdas,
            coverage: coverage(c, region, margin),
            starts: c.coverage,
            sampling_remainder: c.remainder.as_ref().map(SamplingRemainderRecord::new),
        }
    }
}

/// What the certificate covers, in plain words (controller.md §5, and §6c for the momentum
/// structure).
pub fn coverage(c: &Certificate, region: &Region, margin: f64) -> String {
    if !c.holds {
        return "Nothing: the certificate does not hold, so no start is proven to track."
            .to_string();
    }
    if let Some(s) = &c.coverage {
        let main =
            format!(
            "Every start with a tracking error ‖z1(0)‖ ≤ {z1:.3e} (rad or m), or a velocity error \
             ‖z2(0)‖ ≤ {z2:.3e} (rad/s or m/s), or an initial disturbance ‖τd(0)‖ ≤ {d:.3e} (N·m \
             or N), or an initial disturbance rate ‖τ̇d(0)‖ ≤ {dd:.3e} (N·m/s or N/s), each alone \
             (all four at once: half of each), keeps the state in R, for every reference with \
             ‖q̇d‖ ≤ {v} and ‖q̈d‖ ≤ {a} that keeps {pct}% of each limited joint's range from its \
             limits, for every disturbance with τ̈d = 0 (constant or ramp), which the two-stage \
             observer then estimates exactly, and as long as no joint saturates (the torque the \
             loop asks for stays within the effort limits){effort}; V₀ decays at least as \
             e^(−2·{rho:.3e}·t). Faster disturbances leave errors bounded by τ̈d but are not \
             covered by these numbers. The conditions hold at every state: (6m) from the \
             certified Mm, and the constant one-step maps of the observer and of the tracking \
             loop (controller.md §7) exactly; the coupled sampled loop is checked at {states} \
             sampled states, an estimate.",
            z1 = s.position_error,
            z2 = s.velocity_error,
            d = s.disturbance,
            dd = s.disturbance_rate,
            v = region.ref_qd_max(),
            a = region.ref_qdd_max(),
            pct = margin * 100.0,
            rho = c.decay_rate,
            states = c.sampled_states,
            effort = c.effort.as_ref().map_or_else(String::new, |e| effort_words(e, region)),
        );
        return match &c.remainder {
            Some(r) => format!("{main} {}", remainder_words(r)),
            None => main,
        };
    }
    format!(
        "Every start whose tracking error z1, velocity error z2, initial disturbance τd(0) and \
         initial disturbance rate τ̇d(0) together satisfy ‖[z1; z2; τd(0); τ̇d(0)]‖₂ ≤ {r0:.3e} \
         (units mixed: rad or m, rad/s or m/s, N·m or N, N·m/s or N/s) keeps the state in R and \
         its errors bounded by {growth:.3e} times their start, for every reference with \
         ‖q̇d‖ ≤ {v} and ‖q̈d‖ ≤ {a} that keeps {pct}% of each limited joint's range from its \
         limits, and for every disturbance with τ̈d = 0 (constant or ramp), which the two-stage \
         observer then estimates exactly; V₀ decays at least as e^(−2·{rho:.3e}·t). Faster \
         disturbances leave errors bounded by τ̈d but are not covered by this number. The \
         conditions of this continuous-time proof are certified on all of R; that the loop \
         sampled at the rate behaves like it (controller.md §7) is checked at {states} sampled \
         states only (among them the position of R where a search finds the fastest mode), an \
         estimate.",
        r0 = c.r0,
        states = c.sampled_states,
        growth = c.attraction.growth,
        v = region.ref_qd_max(),
        a = region.ref_qdd_max(),
        pct = margin * 100.0,
        rho = c.decay_rate,
    )
}

/// What the effort check decided about the no-saturation assumption, for the coverage
/// sentence (controller.md §6c: every argument assumes the torque of (2m) is the torque
/// applied), and which joints have no limit to check.
fn effort_words(e: &EffortCheck, region: &Region) -> String {
    let unlimited: Vec<&str> = region
        .names()
        .zip(&e.limits)
        .filter(|(_, l)| l.is_none())
        .map(|(n, _)| n)
        .collect();
    let none = match unlimited.as_slice() {
        [] => String::new(),
        names => format!(
            "; {} {} no effort limit in the URDF, so {} torque is not checked",
            names.join(", "),
            if names.len() == 1 { "has" } else { "have" },
            if names.len() == 1 { "its" } else { "their" },
        ),
    };
    let percent = |ratio: f64| (ratio * 100.0).ceil();
    match e.verdict() {
        EffortVerdict::NoLimits => {
            ": no joint has an effort limit in the URDF, so the torque is not checked".to_string()
        }
        EffortVerdict::Proven => format!(
            ": the torque the reference envelope needs on the tracking manifold is certified over \
             R at most {:.0}% of each joint's limit{none}, and the feedback and the disturbance \
             estimate it adds are not checked",
            percent(e.certified_ratio())
        ),
        EffortVerdict::Exceeded => format!(
            ", which this envelope does not meet: at sampled positions its torque on the tracking \
             manifold already reaches {:.0}% of a joint's effort limit (see the effort table), so \
             the covered references are those whose torque stays within the limits{none}",
            percent(e.sampled_ratio())
        ),
        EffortVerdict::Open => format!(
            ", which is not proven here: the torque the reference envelope needs reaches {:.0}% of \
             a joint's limit at sampled positions, but its certified bound over R is {:.0}%{none}",
            percent(e.sampled_ratio()),
            percent(e.certified_ratio())
        ),
    }
}

/// The sampling-remainder part of the coverage sentence (controller.md §7).
fn remainder_words(r: &SamplingRemainder) -> String {
    let worst = r.estimation_error.iter().copied().fold(0.0, f64::max);
    let ultimate = format!(
        "|τ̃d,i| ≤ {worst:.3e} (N·m or N), ‖z2‖ ≤ {:.3e} (rad/s or m/s) and ‖z1‖ ≤ {:.3e} (rad or \
         m) under a constant disturbance",
        r.velocity_error, r.position_error
    );
    let reasons: Vec<String> = r
        .limitations
        .iter()
        .map(|l| match l {
            Limitation::CertifiedRatesTooLoose => format!(
                "the certified rates of C and Ṁ in the metric of M, κ ≤ {:.3e} and μ ≤ {:.3e} s⁻¹ \
                 (sampled: {:.3e} and {:.3e}), are too large to prove that the sampled velocity \
                 loop contracts",
                r.coriolis_rate.certified,
                r.mass_rate.certified,
                r.coriolis_rate.sampled,
                r.mass_rate.sampled
            ),
            Limitation::NoContraction => {
                "even the sampled rates do not make the sampled velocity loop contract".to_string()
            }
            Limitation::NotInvariant => "the bounds do not close: no set of errors around \
                                         their ultimate values is proven to be kept"
                .to_string(),
            Limitation::OutsideRegion => {
                "the ultimate bounds leave the room R has around the reference".to_string()
            }
        })
        .collect();
    match (
        r.proven,
        r.starts,
        r.estimation_error.iter().all(|x| x.is_finite()),
    ) {
        (true, Some(s), _) => format!(
            "Sampled at the rate, the remainders of controller.md §7 are bounded over R \
             (certified): every start with ‖z1(0)‖ ≤ {:.3e}, ‖z2(0)‖ ≤ {:.3e} and ‖τd(0)‖ ≤ \
             {:.3e} (or ‖τ̇d(0)‖ ≤ {:.3e}) stays in R and its errors end within {ultimate}, for \
             references with ‖q⃛d‖ ≤ {:.3e}; the other starts above are proven in continuous time \
             only.",
            s.position_error, s.velocity_error, s.disturbance, s.disturbance_rate, r.reference_jerk
        ),
        (_, _, true) => format!(
            "Sampled at the rate, the remainders of controller.md §7 are not proven bounded \
             ({}); the same chain with values sampled at states of R in place of certified \
             bounds leaves {ultimate}{}: not proven, and not a prediction either, since its \
             norms are conservative.",
            reasons.join("; "),
            if r.in_region {
                ", inside R"
            } else {
                ", outside R"
            }
        ),
        _ => format!(
            "Sampled at the rate, the remainders of controller.md §7 are not bounded ({}).",
            reasons.join("; ")
        ),
    }
}

impl DesignRecord {
    /// The record of a design of `robot`, whose URDF had the bytes' SHA-256 `sha256`.
    pub fn new(
        robot: &Robot,
        sha256: String,
        settings: &DesignSettings,
        design: &Design,
    ) -> DesignRecord {
        let a = &design.analysis;
        let margin = settings.region.position_margin;
        let b = &a.bounds;
        DesignRecord {
            robot: RobotRecord {
                name: robot.name.clone(),
                sha256,
                joints: robot.joints.iter().map(|j| j.name.clone()).collect(),
                path: String::new(),
                selection: SelectionRecord::default(),
            },
            structure: design.gains.structure(),
            rate_hz: settings.synthesis.rate_hz,
            gain_form: settings.synthesis.gain_form,
            gravity: [settings.gravity.x, settings.gravity.y, settings.gravity.z],
            region: RegionRecord::new(&a.region, margin),
            gains: GainsRecord::new(&design.gains),
            bounds: BoundsRecord {
                M_eig_min: BoundRecord::new(&b.m_eig_min),
                M_eig_max: BoundRecord::new(&b.m_eig_max),
                C_norm_max: BoundRecord::new(&b.c_norm_max),
                Mdot_norm_max: BoundRecord::new(&b.mdot_norm_max),
                Minv_dot_norm_max: BoundRecord::new(&b.minv_dot_norm_max),
            },
            certificate: CertificateRecord::new(&design.certificate, &a.region, margin),
            requirements: RequirementsRecord::new(&a.requirements),
            effort: effort_records(robot, &design.effort, design.certificate.effort.as_ref()),
            synthesis: SynthesisRecord {
                check_samples: settings.check_samples,
                position_speed: settings.synthesis.position_speed,
                samples: settings.synthesis.samples,
                speed: settings.synthesis.speed,
                weighted: design.weighted.as_ref().map(WeightedRecord::new),
            },
            solver: SolverRecord {
                name: solver_info().name.to_string(),
                version: solver_info().version.to_string(),
            },
            versions: VersionsRecord {
                dob_design: env!("CARGO_PKG_VERSION").to_string(),
            },
        }
    }
}

impl DesignRecord {
    /// What the record's types do not say: one entry of each list of `region` per joint of
    /// `robot.joints` (the report and the region read them side by side), and bounds that are
    /// numbers or ±inf, never NaN (the baselines are matched to them). The first key at fault
    /// is the error.
    pub fn check(&self) -> Result<(), JsonError> {
        let n = self.robot.joints.len();
        let r = &self.region;
        for (key, len) in [
            ("region.q_min", r.q_min.len()),
            ("region.q_max", r.q_max.len()),
            ("region.qd_max", r.qd_max.len()),
        ] {
            if len != n {
                return Err(JsonError::Shape {
                    key: key.to_string(),
                    message: format!("{len} entries for the {n} joints of robot.joints"),
                });
            }
        }
        let b = &self.bounds;
        for (name, bound) in [
            ("M_eig_min", &b.M_eig_min),
            ("M_eig_max", &b.M_eig_max),
            ("C_norm_max", &b.C_norm_max),
            ("Mdot_norm_max", &b.Mdot_norm_max),
            ("Minv_dot_norm_max", &b.Minv_dot_norm_max),
        ] {
            for (part, value) in [("certified", bound.certified), ("sampled", bound.sampled)] {
                if value.is_nan() {
                    return Err(JsonError::Shape {
                        key: format!("bounds.{name}.{part}"),
                        message: "NaN, where a bound is a number or ±inf".to_string(),
                    });
                }
            }
        }
        Ok(())
    }
}

/// [`ConditionRecord::value_text`] of `value` beside `threshold`.
fn value_beside(value: f64, threshold: f64) -> String {
    if !value.is_finite() {
        return format!("{value}");
    }
    if value == threshold {
        return format!("{value:.4e}");
    }
    (4..16)
        .map(|digits| {
            (
                format!("{value:.digits$e}"),
                format!("{threshold:.digits$e}"),
            )
        })
        .find(|(v, t)| v != t)
        .map_or_else(|| format!("{value:e}"), |(v, _)| v)
}

#[cfg(test)]
mod tests {
    use super::{value_beside, ConditionRecord};
    use crate::condition::{Evidence, Relation};

    /// Four digits when they tell the value from the threshold; more when they do not.
    #[test]
    fn a_value_is_printed_apart_from_its_threshold() {
        assert_eq!(value_beside(0.40467815587358663, 0.5), "4.0468e-1");
        assert_eq!(value_beside(0.9999998449276117, 1.0), "9.999998e-1");
        assert_eq!(value_beside(1.000637827768214, 1.0), "1.0006e0");
        assert_eq!(value_beside(1.0, 1.0), "1.0000e0");
        assert_eq!(value_beside(f64::INFINITY, 1.0), "inf");
    }

    fn observer(value: f64, sampled: Option<f64>) -> ConditionRecord {
        ConditionRecord {
            name: "observer_lmi".into(),
            statement: "(6w) αL + ½Ṁ(q, q̇) ≻ 0 on R".into(),
            value,
            threshold: 0.0,
            relation: Relation::Above,
            margin: value,
            holds: value > 0.0,
            evidence: Evidence::Certified,
            sampled,
        }
    }

    #[test]
    fn a_failure_says_whether_a_larger_budget_may_prove_it() {
        let loose = observer(-0.73, Some(0.62)).failure();
        assert_eq!(
            loose,
            "(6w) αL + ½Ṁ(q, q̇) ≻ 0 on R (-7.3000e-1 > 0.0000e0; sampled 6.2000e-1 holds, \
             so a larger --budget may prove it)"
        );
        let refuted = observer(-17.0, Some(-0.2)).failure();
        assert!(refuted.ends_with("sampled -2.0000e-1 fails too, so no budget proves it)"));
        let below = ConditionRecord {
            relation: Relation::Below,
            threshold: 1.0,
            ..observer(1.0002, Some(0.99))
        };
        assert!(below.failure().contains("holds, so a larger --budget"));
        assert_eq!(
            observer(-1.0, None).failure(),
            "(6w) αL + ½Ṁ(q, q̇) ≻ 0 on R (-1.0000e0 > 0.0000e0)"
        );
    }
}
