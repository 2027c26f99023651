//! The human report of a design record (`dob design --report FILE.md`): the region, the
//! bounds with their gap, the gains, every condition with its margin, r0 in words, what each
//! structure would need and give on the robot, side by side, and the effort warnings. Written from the record alone, so it
//! is as deterministic as the record.

use super::record::{DesignRecord, GainsRecord, NeedRecord};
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

    structures(&mut out, record);

    let over: Vec<_> = record.effort.iter().filter(|e| e.exceeds).collect();
    let _ = writeln!(out, "## Effort\n");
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
