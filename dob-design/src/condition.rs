//! One condition of a certificate: what is compared with what, how it was established, and
//! whether it holds.
//!
//! Below both the certificate, which checks the conditions, and the gain synthesis
//! ([`crate::gains`]), which names the condition it cannot meet.

use serde::{Deserialize, Serialize};
use std::fmt;

/// The conditions a certificate can check (controller.md §5, §6b, §7).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ConditionName {
    /// (27a): Λm > ½.
    PositionGain,
    /// (27b): K1m/MM > ε/(2γ) + CM/Mm, with K1 = k1·I.
    VelocityGain,
    /// (27c): α Lm / MM² > δ/2.
    ObserverGain,
    /// The paper's certificate needs a scalar K1 (§5).
    ScalarVelocityGain,
    /// (6w), first part: [[εΛ, −ε/2·I], [−ε/2·I, γK1]] ≻ 0.
    TrackingBlock,
    /// (6w), second part: αL + ½Ṁ(q, q̇) ≻ 0 on R.
    ObserverLmi,
    /// r0 > 0: some start is proven to keep the state in R (§5).
    RegionOfAttraction,
    /// §7: every mode of the controller stays within half a sample period, h·ω ≤ ½.
    GainPeriod,
    /// §7: the linearised one-step map has spectral radius below 1.
    SampledDataStability,
    /// (6m): [[εΛ, −ε/2·I], [−ε/2·I, γ k1 M(q)]] ≻ 0 for every q, from the certified Mm.
    MomentumBlock,
    /// §7 for (4m): the constant one-step map of each joint's observer error,
    /// [[1 − h aᵢ, h], [−h bᵢ, 1]], has spectral radius below 1 with a margin (exact).
    ObserverMap,
    /// §7 for (2m): the constant one-step map of the tracking loop, 1 − h λᵢ and 1 − h k1 per
    /// direction, has spectral radius below 1 with a margin (exact).
    TrackingMap,
}

impl ConditionName {
    /// The identifier of the design record.
    pub fn key(self) -> &'static str {
        match self {
            ConditionName::PositionGain => "position_gain_27a",
            ConditionName::VelocityGain => "velocity_gain_27b",
            ConditionName::ObserverGain => "observer_gain_27c",
            ConditionName::ScalarVelocityGain => "scalar_K1",
            ConditionName::TrackingBlock => "tracking_block_6w",
            ConditionName::ObserverLmi => "observer_lmi_6w",
            ConditionName::RegionOfAttraction => "region_of_attraction",
            ConditionName::GainPeriod => "gain_period_products",
            ConditionName::SampledDataStability => "sampled_data_stability",
            ConditionName::MomentumBlock => "tracking_block_6m",
            ConditionName::ObserverMap => "observer_map_7",
            ConditionName::TrackingMap => "tracking_map_7",
        }
    }

    /// Every condition, in the order of the record.
    pub const ALL: [ConditionName; 12] = [
        ConditionName::PositionGain,
        ConditionName::VelocityGain,
        ConditionName::ObserverGain,
        ConditionName::ScalarVelocityGain,
        ConditionName::TrackingBlock,
        ConditionName::ObserverLmi,
        ConditionName::RegionOfAttraction,
        ConditionName::GainPeriod,
        ConditionName::SampledDataStability,
        ConditionName::MomentumBlock,
        ConditionName::ObserverMap,
        ConditionName::TrackingMap,
    ];

    /// What the condition says, in words and symbols.
    pub fn statement(self) -> &'static str {
        match self {
            ConditionName::PositionGain => "(27a) λmin(Λ) > 1/2",
            ConditionName::VelocityGain => "(27b) k1/MM > ε/(2γ) + CM/Mm",
            ConditionName::ObserverGain => "(27c) α λmin(L)/MM² > δ/2",
            ConditionName::ScalarVelocityGain => "(27b) needs K1 = k1·I",
            ConditionName::TrackingBlock => "(6w) [[εΛ, −ε/2 I], [−ε/2 I, γK1]] ≻ 0",
            ConditionName::ObserverLmi => "(6w) αL + ½Ṁ(q, q̇) ≻ 0 on R",
            ConditionName::RegionOfAttraction => "r0 > 0",
            ConditionName::GainPeriod => "h·(fastest mode) ≤ 1/2",
            ConditionName::SampledDataStability => "ρ(one-step map) < 1",
            ConditionName::MomentumBlock => "(6m) [[εΛ, −ε/2 I], [−ε/2 I, γ k1 M(q)]] ≻ 0",
            ConditionName::ObserverMap => "§7 ρ([[1 − h aᵢ, h], [−h bᵢ, 1]]) < 1 − margin",
            ConditionName::TrackingMap => "§7 ρ(1 − h λᵢ, 1 − h k1) < 1 − margin",
        }
    }
}

impl fmt::Display for ConditionName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.key())
    }
}

/// How a condition's value was obtained.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Evidence {
    /// From certified bounds and exact (outward-rounded) arithmetic: holds on all of R.
    Certified,
    /// From sampled states only: an estimate. It can refute a certificate, never prove one.
    Sampled,
}

/// Which side of the threshold the value must be on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Relation {
    #[serde(rename = ">")]
    Above,
    #[serde(rename = "<")]
    Below,
}

impl Evidence {
    /// Its name in records and tables.
    pub fn name(self) -> &'static str {
        match self {
            Evidence::Certified => "certified",
            Evidence::Sampled => "sampled",
        }
    }
}

impl Relation {
    /// Its sign in records and tables.
    pub fn sign(self) -> &'static str {
        match self {
            Relation::Above => ">",
            Relation::Below => "<",
        }
    }
}

impl fmt::Display for Evidence {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(self.name())
    }
}

impl fmt::Display for Relation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(self.sign())
    }
}

/// One checked condition.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Condition {
    pub name: ConditionName,
    pub value: f64,
    pub threshold: f64,
    pub relation: Relation,
    /// The slack: (value − threshold)/|threshold| for `Above` (the other way for `Below`),
    /// and value − threshold when the threshold is 0. Positive when the condition holds.
    pub margin: f64,
    pub holds: bool,
    pub evidence: Evidence,
    /// For a certified condition, the same value at the worst state met by sampling, where the
    /// certificate computes one: an estimate of how far the certified value could still move
    /// with tighter bounds. It never decides the condition.
    pub sampled: Option<f64>,
}

impl Condition {
    /// The condition `value relation threshold`, with its margin.
    pub fn new(
        name: ConditionName,
        value: f64,
        relation: Relation,
        threshold: f64,
        evidence: Evidence,
    ) -> Condition {
        let slack = match relation {
            Relation::Above => value - threshold,
            Relation::Below => threshold - value,
        };
        let margin = if threshold == 0.0 {
            slack
        } else {
            slack / threshold.abs()
        };
        let holds = slack > 0.0 && value.is_finite();
        Condition {
            name,
            value,
            threshold,
            relation,
            margin,
            holds,
            evidence,
            sampled: None,
        }
    }

    /// The condition with its sampled value (see [`Condition::sampled`]).
    pub fn with_sampled(self, sampled: f64) -> Condition {
        Condition {
            sampled: Some(sampled),
            ..self
        }
    }
}
