//! The human report of a design record (`dob design --report FILE.md`): the region, the
//! bounds with their gap, the gains, every condition with its margin, r0 in words, the
//! momentum structure's sampling remainders (what is and is not proven), what each structure
//! would need and give on the robot, side by side, and the effort: the sampled estimate beside
//! the certified bound. Written from the record alone, so it is as deterministic as the record.

use super::record::{DesignRecord, GainsRecord, NeedRecord, SamplingRemainderRecord};
use crate::condition::Evidence;
use std::fmt::Write;

/// A number for a table: 4 significant digits in scientific notation.
fn num(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.4e}")
    } else {
        format!("{x}")
    }
}

fn matrix_rows(out: &mut String, name: &str, m: &[Vec<f64>]) {
    let _ = writeln!(out, "{name} =");
    for r in m {
        let cells: Vec<String> = r.iter().map(|x| num(*x)).collect();
        let _ = writeln!(out, "    [{}]", cells.join(", "));
    }
}

/// The report of `record`.
pub fn report(record: &DesignRecord) -> String {
    let mut out = String::new();
    let r = &record.robot;
    let _ = writeln!(out, "# dob design: {}\n", r.name);
    let _ = writeln!(
        out,
        "Structure **{}** ({} gains) at **{} Hz**, URDF SHA-256 `{}`.\n",
        record.structure, record.gain_form, record.rate_hz, r.sha256
    );
    let verdict = if record.certificate.holds {
        "**The certificate holds.**"
    } else {
        "**The certificate does not hold.**"
    };
    let _ = writeln!(out, "{verdict}\n\n{}\n", record.certificate.coverage);

    let _ = writeln!(out, "## Region R\n");
    let _ = writeln!(out, "| joint | q min | q max | q̇ max |\n|---|---|---|---|");
    for (i, j) in r.joints.iter().enumerate() {
        let show = |v: Option<f64>| v.map_or("full turn".to_string(), num);
        let _ = writeln!(
            out,
            "| {j} | {} | {} | {} |",
            show(record.region.q_min[i]),
            show(record.region.q_max[i]),
            num(record.region.qd_max[i])
        );
    }
    let _ = writeln!(
        out,
        "\nReference envelope: ‖q̇d‖ ≤ {}, ‖q̈d‖ ≤ {}, {}% of each limited range from the limits.\n",
        num(record.region.ref_qd_max),
        num(record.region.ref_qdd_max),
        record.region.ref_q_margin * 100.0
    );

    let _ = writeln!(out, "## Bounds over R\n");
    let _ = writeln!(
        out,
        "Certified bounds hold at every state of R; sampled values are attained at sampled \
         states (estimates). The gap is |certified − sampled| / sampled.\n"
    );
    let _ = writeln!(
        out,
        "| bound | certified | sampled | gap | boxes | converged |\n|---|---|---|---|---|---|"
    );
    let b = &record.bounds;
    for (name, x) in [
        ("Mm = min λmin(M)", &b.M_eig_min),
        ("MM = max λmax(M)", &b.M_eig_max),
        ("CM = max ‖C‖₂", &b.C_norm_max),
        ("max ‖Ṁ‖₂", &b.Mdot_norm_max),
        ("δ = max ‖d/dt M⁻¹‖₂", &b.Minv_dot_norm_max),
    ] {
        let _ = writeln!(
            out,
            "| {name} | {} | {} | {:.1}% | {} | {} |",
            num(x.certified),
            num(x.sampled),
            x.gap * 100.0,
            x.boxes,
            if x.converged {
                "yes"
            } else {
                "no (box budget)"
            }
        );
    }

    let _ = writeln!(out, "\n## Gains\n\n```text");
    let (gamma, alpha, epsilon) = match &record.gains {
        GainsRecord::Observer(g) => {
            matrix_rows(&mut out, "Λ", &g.Lambda);
            matrix_rows(&mut out, "K1", &g.K1);
            matrix_rows(&mut out, "L", &g.L);
            matrix_rows(&mut out, "K2", &g.K2);
            (g.gamma, g.alpha, g.epsilon)
        }
        GainsRecord::Momentum(g) => {
            matrix_rows(&mut out, "Λ", &g.Lambda);
            let _ = writeln!(out, "k1 = {} s⁻¹ (K1 = k1 M(q))", num(g.k1));
            matrix_rows(&mut out, "A", &g.A);
            matrix_rows(&mut out, "B", &g.B);
            (g.gamma, g.alpha, g.epsilon)
        }
    };
    let _ = writeln!(
        out,
        "γ = {}, α = {}, ε = {} (ε is analysis only)\n```\n",
        num(gamma),
        num(alpha),
        num(epsilon)
    );

    let _ = writeln!(out, "## Conditions\n");
    let _ = writeln!(
        out,
        "| condition | value | relation | threshold | margin | evidence | sampled value | result |\n|---|---|---|---|---|---|---|---|"
    );
    for c in &record.certificate.conditions {
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} | {} | {} |",
            c.statement,
            c.value_text(),
            c.relation,
            num(c.threshold),
            num(c.margin),
            c.evidence,
            c.sampled.map_or_else(|| "".to_string(), num),
            if c.holds { "PASS" } else { "FAIL" }
        );
    }
    let (rate, r0) = (
        num(record.certificate.decay_rate),
        num(record.certificate.r0),
    );
    let _ = if record.certificate.holds {
        writeln!(
            out,
            "\nDecay rate ρ = {rate} s⁻¹ (V̇ ≤ −2ρV₀, V₀ the part of V in z1, z2, τ̃d); r0 = {r0}.\n"
        )
    } else {
        writeln!(
            out,
            "\nThe certificate does not hold, so its decay rate ρ = {rate} s⁻¹ and r0 = {r0} prove nothing.\n"
        )
    };
    if let Some([l1, l2, l3]) = record.certificate.lambdas {
        let _ = writeln!(
            out,
            "λ1 = {}, λ2 = {}, λ3 = {}.\n",
            num(l1),
            num(l2),
            num(l3)
        );
    }

    if let Some(r) = &record.certificate.sampling_remainder {
        remainder_section(&mut out, r, &record.robot.joints);
    }

    structures(&mut out, record);

    let _ = writeln!(out, "## Effort\n");
    if record.effort.iter().any(|e| e.certified.is_some()) {
        let _ = writeln!(
            out,
            "The torque the reference envelope needs on the tracking manifold (no disturbance), \
             per joint: certified over R (it proves the no-saturation assumption of the coverage \
             when every joint is within its limit) beside the \
             largest value at sampled positions (an estimate).\n"
        );
        let _ = writeln!(
            out,
            "| joint | certified | sampled | limit | certified within limit |\n|---|---|---|---|---|"
        );
        for e in &record.effort {
            let certified = e.certified.unwrap_or(f64::INFINITY);
            let _ = writeln!(
                out,
                "| {} | {} | {} | {} | {} |",
                e.joint,
                num(certified),
                num(e.needed),
                e.limit.map_or("none in the URDF".to_string(), num),
                match e.limit {
                    Some(l) if certified < l => "yes",
                    Some(_) => "**no**",
                    None => "not checked",
                }
            );
        }
        let _ = writeln!(out);
    }
    let over: Vec<_> = record.effort.iter().filter(|e| e.exceeds).collect();
    if over.is_empty() {
        let _ = writeln!(
            out,
            "The reference envelope needs no more than the URDF's effort limits (sampled estimate)."
        );
    } else {
        for e in over {
            let limit = e.limit.unwrap_or(f64::INFINITY);
            let _ = writeln!(
                out,
                "* joint `{}`: the reference envelope needs up to {} but its limit is {} ({:.0}% over; sampled estimate).",
                e.joint,
                num(e.needed),
                num(limit),
                (e.needed / limit - 1.0) * 100.0
            );
        }
    }
    out
}

/// "What each structure needs on this robot": one row per structure, from the record's
/// `requirements` (crate::gains::requirements), sampled and certified. A bound the design's
/// own structure does not need may not have been searched; its row says so instead of
/// printing a number that was never bounded.
fn structures(out: &mut String, record: &DesignRecord) {
    let req = &record.requirements;
    let rate = record.rate_hz;
    let finite = |x: f64| Some(x).filter(|x| x.is_finite());
    let pair = |n: &NeedRecord| match (finite(n.sampled), finite(n.certified)) {
        (Some(s), Some(c)) => format!("{} / {}", num(s), num(c)),
        (Some(s), None) => format!("{} / not bounded by this design", num(s)),
        _ => "not estimated".to_string(),
    };
    // A loop of rate ω sampled at h is within reach when h·ω stays below ½ (§7's gain–period
    // limit). The sampled need is met at a real state, so beyond the limit it rules the
    // structure out; only the certified need proves it within reach.
    let limit = 0.5 * rate;
    let reach = |n: &NeedRecord| match (finite(n.sampled), finite(n.certified)) {
        (Some(s), _) if s >= limit => "no",
        (_, Some(c)) if c < limit => "yes",
        (Some(_), _) => "not decided: the sampled need is within reach, the certified bound is not",
        (None, _) => "not estimated",
    };
    let momentum_reach = match finite(req.momentum_m_min.certified) {
        Some(m) if m > 0.0 => "yes",
        _ => "no",
    };
    let fast = num(0.25 * rate);
    let _ = writeln!(out, "## What each structure needs on this robot\n");
    let _ = writeln!(
        out,
        "Sampled estimate / certified bound. A loop of rate ω is within reach at {rate} Hz when \
         h·ω < ½ (controller.md §7).\n"
    );
    let _ = writeln!(
        out,
        "| structure | condition | needs | its loop then runs at (s⁻¹) | within reach |\n|---|---|---|---|---|"
    );
    let _ = writeln!(
        out,
        "| momentum (§6c) | (6m): λmin(M) > 0 | Mm = {} | {fast} (h·aᵢ = h·k1 = ¼, for every robot) | {momentum_reach} |",
        pair(&req.momentum_m_min)
    );
    let rows = [
        (
            "weighted (§6b)",
            "(6w), scalar L: αLm >",
            &req.weighted_alpha_l,
            &req.weighted_observer_rate,
        ),
        (
            "paper (§5)",
            "(27b): k1 >",
            &req.paper_k1,
            &req.paper_velocity_rate,
        ),
        (
            "paper (§5)",
            "(27c): αLm >",
            &req.paper_alpha_l,
            &req.paper_observer_rate,
        ),
    ];
    for (structure, condition, need, loop_rate) in rows {
        let _ = writeln!(
            out,
            "| {structure} | {condition} | {} | {} | {} |",
            pair(need),
            pair(loop_rate),
            reach(loop_rate)
        );
    }
    let _ = writeln!(out);
}

/// The momentum structure's sampling remainders (controller.md §7): what is proven, the
/// remainders and the ultimate bounds, labelled by how they were obtained.
fn remainder_section(out: &mut String, r: &SamplingRemainderRecord, joints: &[String]) {
    let _ = writeln!(out, "## Sampling remainders (controller.md §7)\n");
    let (kind, verdict) = match (r.proven, r.evidence) {
        (true, _) => (
            "certified",
            "**Proven**: every step below is certified over R, the set around the ultimate \
             bounds is kept, and the ultimate bounds stay in R.",
        ),
        (false, Evidence::Certified) => (
            "certified bounds, not closed",
            "**Not proven**: the bounds are certified, but they do not close (see the coverage \
             above for why).",
        ),
        (false, Evidence::Sampled) => (
            "sampled estimates",
            "**Not proven**: the numbers below are the chain's bounds computed from values \
             sampled at states of R in place of certified bounds (see the coverage above for why \
             the certified ones do not close): not proven, and not a prediction either, since \
             its norms are conservative.",
        ),
    };
    let _ = writeln!(
        out,
        "{verdict} They are for a constant disturbance, no saturation and references with \
         ‖q⃛d‖ ≤ {} (not part of `holds`).\n",
        num(r.reference_jerk)
    );
    let _ = writeln!(
        out,
        "Rates of C and Ṁ in the metric of M: κ = {} (certified), {} (sampled); μ = {} \
         (certified), {} (sampled) s⁻¹; contraction of the sampled velocity loop θ = {}. The \
         remainders are over ‖q̇‖ ≤ {}, ‖q̈‖ ≤ {} ({kind}).\n",
        num(r.coriolis_rate.certified),
        num(r.coriolis_rate.sampled),
        num(r.mass_rate.certified),
        num(r.mass_rate.sampled),
        num(r.contraction),
        num(r.speed),
        num(r.acceleration)
    );
    let _ = writeln!(
        out,
        "| joint | sup‖d/dt(Cᵀq̇ − G)‖ | sampled | Δ bound (N·m·s) | tracking remainder (N·m) | sampled | ultimate \\|τ̃d\\| |\n|---|---|---|---|---|---|---|"
    );
    for (i, j) in joints.iter().enumerate() {
        let at = |v: &[f64]| v.get(i).copied().map_or("".to_string(), num);
        let _ = writeln!(
            out,
            "| {j} | {} | {} | {} | {} | {} | {} |",
            at(&r.momentum_rate.certified),
            at(&r.momentum_rate.sampled),
            at(&r.observer_remainder),
            at(&r.tracking_remainder.certified),
            at(&r.tracking_remainder.sampled),
            at(&r.estimation_error)
        );
    }
    let _ = writeln!(
        out,
        "\nUltimately ‖z2‖ ≤ {} and ‖z1‖ ≤ {}, against the room {} for ‖z2‖ + ‖Λ‖‖z1‖ and {} \
         for ‖z1‖: {}.\n",
        num(r.velocity_error),
        num(r.position_error),
        num(r.velocity_room),
        num(r.position_room),
        if r.in_region {
            "inside R"
        } else {
            "**outside R**"
        }
    );
}
