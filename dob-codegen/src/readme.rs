//! Cargo.toml and README.md of the emitted crate, from tera templates (`templates/`).

use crate::code::Forms;
use crate::spec::{num, CrateSpec};
use serde::Serialize;
use tera::{Context, Tera};

const CARGO_TOML: &str = include_str!("../templates/Cargo.toml.tera");
const README: &str = include_str!("../templates/README.md.tera");

fn render(name: &str, template: &str, context: &Context) -> Result<String, tera::Error> {
    let mut tera = Tera::default();
    tera.add_raw_template(name, template)?;
    tera.render(name, context)
}

/// `Cargo.toml`.
pub fn cargo_toml(spec: &CrateSpec) -> Result<String, tera::Error> {
    let mut c = Context::new();
    c.insert("name", &spec.name);
    c.insert("version", env!("CARGO_PKG_VERSION"));
    c.insert("urdf", &spec.urdf_name);
    c.insert("robot", &spec.robot.name);
    c.insert("member", &spec.member);
    render("Cargo.toml", CARGO_TOML, &c)
}

#[derive(Serialize)]
struct ConditionRow {
    statement: String,
    value: String,
    relation: String,
    threshold: String,
    margin: String,
    evidence: String,
    result: &'static str,
}

#[derive(Serialize)]
struct JointRow {
    name: String,
    q_min: String,
    q_max: String,
    qd_max: String,
    effort: String,
}

/// `README.md`: the certificate, the region and rate, a firmware loop, the cost.
pub fn readme(spec: &CrateSpec, forms: &Forms) -> Result<String, tera::Error> {
    let r = &spec.record;
    let mut c = Context::new();
    c.insert("name", &spec.name);
    c.insert("lib", &spec.lib_name());
    c.insert("robot", &spec.robot.name);
    c.insert("version", env!("CARGO_PKG_VERSION"));
    c.insert("urdf", &spec.urdf_name);
    c.insert("sha", &r.robot.sha256);
    c.insert("structure", &r.structure);
    let momentum = r.structure == dob_design::structure::Structure::Momentum;
    let law = if momentum {
        "the control law (2m) of dob's\ncontroller.md §6c with the generalised-momentum \
         disturbance observer (4m), driven by the\nmomentum rate (7) and sampled as in §7 \
         (momentum structure: no M⁻¹, no â)"
            .to_string()
    } else {
        format!(
            "the control law (2) of dob's\ncontroller.md with the two-stage disturbance \
             observer ({} structure)",
            r.structure
        )
    };
    c.insert("law", &law);
    c.insert("dof", &spec.robot.dof());
    c.insert("joints", &r.robot.joints.join(", "));
    c.insert(
        "verdict",
        if r.certificate.holds {
            "**The certificate holds**"
        } else {
            "**The certificate does NOT hold**"
        },
    );
    c.insert("rate", &r.rate_hz);
    c.insert("period", &(1.0 / r.rate_hz));
    let rows: Vec<ConditionRow> = r
        .certificate
        .conditions
        .iter()
        .map(|k| ConditionRow {
            statement: k.statement.clone(),
            value: num(k.value),
            relation: k.relation.to_string(),
            threshold: num(k.threshold),
            margin: format!("{:.3}", k.margin),
            evidence: k.evidence.to_string(),
            result: if k.holds { "PASS" } else { "FAIL" },
        })
        .collect();
    c.insert("conditions", &rows);
    c.insert("r0", &num(r.certificate.r0));
    c.insert("rho", &num(r.certificate.decay_rate));
    c.insert("coverage", &r.certificate.coverage);
    let joints: Vec<JointRow> = spec
        .robot
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| JointRow {
            name: j.name.clone(),
            q_min: r.region.q_min[i].map_or("full turn".to_string(), num),
            q_max: r.region.q_max[i].map_or("full turn".to_string(), num),
            qd_max: num(r.region.qd_max[i]),
            effort: j.limits.effort.map_or("none".to_string(), num),
        })
        .collect();
    c.insert("region", &joints);
    c.insert("ref_qd_max", &num(r.region.ref_qd_max));
    c.insert("ref_qdd_max", &num(r.region.ref_qdd_max));
    c.insert("margin", &(r.region.ref_q_margin * 100.0));
    c.insert("step_ops", &forms.step.op_count().total);
    c.insert(
        "gain_products",
        if momentum {
            "per-joint gain products (Λ, A, B diagonal)"
        } else {
            "the gain matrix–vector products"
        },
    );
    c.insert("timing", &"");
    render("README.md", README, &c)
}
