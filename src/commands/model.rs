//! `dob model`: load a robot and show it, evaluate its dynamics, or print its closed forms.

use crate::args::{DynamicsPath, Format, ModelArgs};
use crate::error::CliError;
use crate::output::emit;
use crate::parse::{parse_gravity, parse_selection};
use crate::states::{read_states, EvalOutput, EvaluatedState, State};
use dob_design::dynamics::symbols::StateInputs;
use dob_design::dynamics::{AccelMethod, ClosedForm, MomentumMethod, Quantity};
use dob_design::rbd;
use dob_design::robot::{self, Coord, JointKind, Robot};
use nalgebra::{DMatrix, DVector, Vector3};
use std::fmt::Write;
use std::time::Instant;

pub fn run(args: &ModelArgs) -> Result<(), CliError> {
    let gravity = parse_gravity(&args.gravity)?;
    let selection = parse_selection(&args.selection)?;
    if !(args.snap.is_finite() && (0.0..0.5).contains(&args.snap)) {
        return Err(CliError::new(format!(
            "--snap {}: expected a tolerance in [0, 0.5)",
            args.snap
        )));
    }
    let robot = robot::load_file(&args.urdf, &selection)?;
    for warning in &robot.warnings {
        eprintln!("warning: {warning}");
    }
    let text = if let Some(states_path) = &args.eval {
        if matches!(args.format, Some(Format::Text | Format::Latex)) {
            return Err(CliError::new(
                "--eval writes JSON: leave out --format or use --format json",
            ));
        }
        let states = read_states(states_path, robot.dof())?;
        evaluate(&robot, &gravity, args.snap, &states, args.path)?
    } else if args.stats {
        stats(
            &robot,
            &gravity,
            args.snap,
            args.format == Some(Format::Json),
        )?
    } else {
        match args.format {
            None => summary_text(&robot),
            Some(Format::Json) => summary_json(&robot),
            Some(Format::Text) => closed_forms(&robot, &gravity, args.snap, false),
            Some(Format::Latex) => closed_forms(&robot, &gravity, args.snap, true),
        }
    };
    emit(args.output.as_deref(), &text)
}

fn evaluate(
    robot: &Robot,
    gravity: &Vector3<f64>,
    snap: f64,
    states: &[State],
    path: DynamicsPath,
) -> Result<String, CliError> {
    let evaluated = match path {
        DynamicsPath::Numeric => states
            .iter()
            .map(|state| {
                let m = rbd::mass_matrix(robot, &state.q);
                let c = rbd::coriolis_matrix(robot, &state.q, &state.qd);
                let g = rbd::gravity_torques(robot, &state.q, gravity);
                let tau = state
                    .qdd
                    .as_ref()
                    .map(|qdd| rbd::inverse_dynamics(robot, &state.q, &state.qd, qdd, gravity));
                evaluated_state(state, &m, &c, &g, tau.as_ref())
            })
            .collect(),
        DynamicsPath::Symbolic => {
            let closed = ClosedForm::derive_snapped(robot, gravity, snap);
            let quantities = [
                Quantity::Mass,
                Quantity::Coriolis,
                Quantity::Gravity,
                Quantity::TauRef,
            ];
            let ir = closed.ir(&quantities);
            let block = |q: Quantity| *ir.block(q.label()).expect("every quantity is lowered");
            let n = robot.dof();
            let zeros = vec![0.0; n];
            states
                .iter()
                .map(|state| {
                    // τ = τ_ref(q, q̇, q̇r = q̇, q̈r = q̈) = M q̈ + C q̇ + G.
                    let inputs = StateInputs {
                        q: &state.q,
                        qd: &state.qd,
                        qd_r: &state.qd,
                        qdd_r: state.qdd.as_deref().unwrap_or(&zeros),
                        ..StateInputs::default()
                    };
                    let values = ir.eval_with(|v| inputs.value(v));
                    let m = block(Quantity::Mass).matrix(&values);
                    let c = block(Quantity::Coriolis).matrix(&values);
                    let g = block(Quantity::Gravity).vector(&values);
                    let tau = state
                        .qdd
                        .as_ref()
                        .map(|_| block(Quantity::TauRef).vector(&values));
                    evaluated_state(state, &m, &c, &g, tau.as_ref())
                })
                .collect()
        }
    };
    let output = EvalOutput {
        joints: robot.joints.iter().map(|j| j.name.clone()).collect(),
        gravity: [gravity.x, gravity.y, gravity.z],
        states: evaluated,
    };
    let mut text = serde_json::to_string(&output)
        .map_err(|e| CliError::new(format!("cannot encode the results as JSON ({e})")))?;
    text.push('\n');
    Ok(text)
}

fn evaluated_state(
    state: &State,
    m: &DMatrix<f64>,
    c: &DMatrix<f64>,
    g: &DVector<f64>,
    tau: Option<&DVector<f64>>,
) -> EvaluatedState {
    let rows = |a: &DMatrix<f64>| -> Vec<Vec<f64>> {
        a.row_iter().map(|r| r.iter().copied().collect()).collect()
    };
    EvaluatedState {
        q: state.q.clone(),
        qd: state.qd.clone(),
        qdd: state.qdd.clone(),
        M: rows(m),
        C: rows(c),
        G: g.iter().copied().collect(),
        tau: tau.map(|t| t.iter().copied().collect()),
    }
}

fn kind_name(kind: JointKind) -> &'static str {
    match kind {
        JointKind::Revolute { continuous: false } => "revolute",
        JointKind::Revolute { continuous: true } => "continuous",
        JointKind::Prismatic => "prismatic",
    }
}

fn optional(value: Option<f64>) -> String {
    value.map_or_else(|| "-".to_string(), |v| format!("{v}"))
}

/// The human summary: joints in order with type, axis and limits; total mass; mimic joints.
fn summary_text(robot: &Robot) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "robot '{}': {} joints, base link '{}', moving mass {:.6} kg",
        robot.name,
        robot.dof(),
        robot.base,
        robot.moving_mass()
    );
    let _ = writeln!(
        out,
        "{:>3}  {:<24} {:<10} {:<26} {:>12} {:>12} {:>10} {:>10}",
        "#", "joint", "type", "axis (joint frame)", "lower", "upper", "velocity", "effort"
    );
    for (i, joint) in robot.joints.iter().enumerate() {
        let axis = robot.bodies[joint.body].axis;
        let (lower, upper) = match joint.limits.position {
            Some((lo, hi)) => (format!("{lo}"), format!("{hi}")),
            None => ("-".to_string(), "-".to_string()),
        };
        let _ = writeln!(
            out,
            "{:>3}  {:<24} {:<10} {:<26} {:>12} {:>12} {:>10} {:>10}",
            i + 1,
            joint.name,
            kind_name(joint.kind),
            format!("({:.4}, {:.4}, {:.4})", axis.x, axis.y, axis.z),
            lower,
            upper,
            optional(joint.limits.velocity),
            optional(joint.limits.effort),
        );
    }
    for body in &robot.bodies {
        if let Coord::Mimic {
            master,
            multiplier,
            offset,
        } = body.coord
        {
            let _ = writeln!(
                out,
                "mimic: {} = {multiplier} * {} + {offset}",
                body.joint, robot.joints[master].name
            );
        }
    }
    out
}

/// The summary as JSON, for scripts.
fn summary_json(robot: &Robot) -> String {
    let joints: Vec<serde_json::Value> = robot
        .joints
        .iter()
        .map(|joint| {
            let axis = robot.bodies[joint.body].axis;
            serde_json::json!({
                "name": joint.name,
                "type": kind_name(joint.kind),
                "axis": [axis.x, axis.y, axis.z],
                "position": joint.limits.position.map(|(lo, hi)| [lo, hi]),
                "velocity": joint.limits.velocity,
                "effort": joint.limits.effort,
            })
        })
        .collect();
    let mimic: Vec<serde_json::Value> = robot
        .bodies
        .iter()
        .filter_map(|body| match body.coord {
            Coord::Mimic {
                master,
                multiplier,
                offset,
            } => Some(serde_json::json!({
                "joint": body.joint,
                "master": robot.joints[master].name,
                "multiplier": multiplier,
                "offset": offset,
            })),
            Coord::Independent(_) => None,
        })
        .collect();
    let summary = serde_json::json!({
        "name": robot.name,
        "base": robot.base,
        "moving_mass": robot.moving_mass(),
        "joints": joints,
        "mimic": mimic,
        "warnings": robot.warnings,
    });
    format!("{summary:#}\n")
}

/// The quantities printed by `--format text|latex`.
const PRINTED: [Quantity; 4] = [
    Quantity::Mass,
    Quantity::Coriolis,
    Quantity::Gravity,
    Quantity::TauRef,
];

/// M, C, G and τ_ref as one straight-line listing with named intermediates.
fn closed_forms(robot: &Robot, gravity: &Vector3<f64>, snap: f64, latex: bool) -> String {
    let closed = ClosedForm::derive_snapped(robot, gravity, snap);
    let ir = closed.ir(&PRINTED);
    let mut out = String::new();
    let comment = if latex { "%" } else { "#" };
    let _ = writeln!(
        out,
        "{comment} closed-form dynamics of '{}' ({} joints: {}), gravity ({}, {}, {}) m/s^2",
        robot.name,
        robot.dof(),
        robot
            .joints
            .iter()
            .enumerate()
            .map(|(i, j)| format!("q{} = {}", i + 1, j.name))
            .collect::<Vec<_>>()
            .join(", "),
        gravity.x,
        gravity.y,
        gravity.z
    );
    let _ = writeln!(
        out,
        "{comment} M is symmetric (lower triangle shown); tau_ref = M qdd_r + C qd_r + G"
    );
    out.push_str(&if latex { ir.to_latex() } else { ir.to_text() });
    out
}

/// `--stats`: derivation time and operation counts of each quantity.
fn stats(robot: &Robot, gravity: &Vector3<f64>, snap: f64, json: bool) -> Result<String, CliError> {
    let start = Instant::now();
    let closed = ClosedForm::derive_snapped(robot, gravity, snap);
    let counts: Vec<_> = Quantity::ALL
        .iter()
        .map(|&q| (q, closed.ir(&[q]).op_count()))
        .collect();
    let seconds = start.elapsed().as_secs_f64();
    if json {
        let ops: serde_json::Map<String, serde_json::Value> = counts
            .iter()
            .map(|(q, count)| {
                let value = serde_json::to_value(count)
                    .map_err(|e| CliError::new(format!("cannot encode the counts ({e})")))?;
                Ok((q.key().to_string(), value))
            })
            .collect::<Result<_, CliError>>()?;
        let report = serde_json::json!({ "derive_seconds": seconds, "ops": ops });
        return Ok(format!("{report}\n"));
    }
    let mut out = String::new();
    let method = match closed.accel_method {
        AccelMethod::Ltdl => "an LTDL factorisation of M",
        AccelMethod::ArticulatedBody => "an articulated-body pass",
    };
    let from = |m: MomentumMethod| match m {
        MomentumMethod::Mass => "from M",
        MomentumMethod::Pass => "by a momentum pass",
    };
    let _ = writeln!(
        out,
        "robot '{}': {} joints, derived in {:.4} s; accel by {method}, momentum {}, \
         coriolis_transpose {} (each the cheaper)",
        robot.name,
        robot.dof(),
        seconds,
        from(closed.momentum_method),
        from(closed.coriolis_transpose_method),
    );
    let _ = writeln!(
        out,
        "{:<18} {:>8} {:>8} {:>8} {:>8} {:>8}",
        "quantity", "add", "mul", "div", "trig", "total"
    );
    for (q, c) in &counts {
        let _ = writeln!(
            out,
            "{:<18} {:>8} {:>8} {:>8} {:>8} {:>8}",
            q.key(),
            c.add,
            c.mul,
            c.div,
            c.trig,
            c.total
        );
    }
    Ok(out)
}
