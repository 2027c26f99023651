//! `dob simulate`: the design's controller and the baselines in closed loop on a scenario;
//! given a URDF, the design is made first with the design flags, as `dob generate` does.
//!
//! DIR receives `trajectory_<controller>.csv`, `summary.json`, `summary.md` and the plots
//! (`tracking_error`, `disturbance`, `estimation_error`, `torque`, each as PNG and SVG). A design whose certificate
//! does not hold is still simulated, with its designed gains, and stderr says so.

use super::design::{design_input, failed, load, DesignInput};
use crate::args::{SelectionArgs, SimulateArgs};
use crate::error::CliError;
use crate::output::emit;
use crate::plots;
use crate::Outcome;
use dob_design::design::DesignRecord;
use dob_design::robot::Robot;
use dob_design::sim::matching::Matched;
use dob_design::sim::{parse, Comparison, ControllerSummary, Run, Scenario};
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;
use std::fmt::Write;
use std::path::Path;

pub fn run(args: &SimulateArgs) -> Result<Outcome, CliError> {
    let DesignInput {
        record,
        urdf,
        robot,
        selection,
        ..
    } = match design_input(&args.input, &args.flags)? {
        Ok(input) => input,
        Err(why) => return Ok(Outcome::Failed(why)),
    };
    if !record.certificate.holds {
        eprintln!(
            "warning: {}; simulating with the designed gains all the same",
            failed(&urdf, &record.certificate)
        );
    }
    let scenario_path = &args.scenario;
    let text = std::fs::read_to_string(scenario_path)
        .map_err(|e| CliError::new(format!("{}: cannot read ({e})", scenario_path.display())))?;
    let scenario = parse(&text, &robot)
        .map_err(|e| CliError::new(format!("{}: {e}", scenario_path.display())))?;
    let plant = plant_robot(&scenario, scenario_path, &selection, &robot)?;
    let comparison = Comparison::from_record(&robot, &record)
        .map_err(|e| CliError::new(format!("{}: {e}", args.input.display())))?;
    let matched = comparison
        .matched(&scenario)
        .map_err(|e| CliError::new(format!("{}: {e}", scenario_path.display())))?;
    if matched.ndo.capped
        && scenario
            .controllers
            .contains(&dob_design::sim::ControllerKind::Ndo)
    {
        let guarantee = if matched.ndo.guaranteed_rate > 0.0 {
            format!("guaranteed rate {:.4e} s⁻¹", matched.ndo.guaranteed_rate)
        } else {
            "below ξ/2, so Mohammadi's convergence guarantee does not hold".to_string()
        };
        eprintln!(
            "note: the NDO's gain y is capped at Mm/h = {:.4e} ({guarantee}; asked for the design's \
             rate {:.4e} s⁻¹) so that its forward-Euler observer does not oscillate on the lightest \
             joint",
            matched.ndo.y, matched.ndo.beta
        );
    }
    let steps = scenario.duration / comparison.period();
    if steps > MAX_STEPS {
        return Err(CliError::new(format!(
            "{}: key 'duration': {} s is {steps:.3e} controller periods at {} Hz, more than {MAX_STEPS:e}",
            scenario_path.display(),
            scenario.duration,
            comparison.rate_hz
        )));
    }
    let total = scenario.steps(comparison.period()) * scenario.controllers.len();
    let bar = ProgressBar::new(total as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {percent}% [{elapsed}] simulating")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let outcomes = comparison
        .run(&scenario, &plant, &|done| bar.set_position(done as u64))
        .map_err(|e| CliError::new(format!("{}: {e}", scenario_path.display())));
    bar.finish_and_clear();
    let outcomes = outcomes?;
    let dir = &args.output;
    std::fs::create_dir_all(dir)
        .map_err(|e| CliError::new(format!("{}: cannot create ({e})", dir.display())))?;
    let names: Vec<String> = robot.joints.iter().map(|j| j.name.clone()).collect();
    for o in &outcomes {
        let path = dir.join(format!("trajectory_{}.csv", o.kind.name()));
        emit(Some(&path), &csv(&o.run, robot.dof()))?;
    }
    let summaries: Vec<ControllerSummary> = outcomes.iter().map(|o| o.summary.clone()).collect();
    let summary = Summary {
        robot: robot.name.clone(),
        joints: names,
        scenario: scenario_path.display().to_string(),
        duration: scenario.duration,
        settle: scenario.settle,
        rate_hz: record.rate_hz,
        certificate_holds: record.certificate.holds,
        matching: MatchingRecord::new(&matched),
        controllers: summaries,
    };
    let mut json = serde_json::to_string_pretty(&summary)
        .map_err(|e| CliError::new(format!("cannot encode the summary ({e})")))?;
    json.push('\n');
    emit(Some(&dir.join("summary.json")), &json)?;
    let markdown = markdown(&summary, &record);
    emit(Some(&dir.join("summary.md")), &markdown)?;
    plots::draw_all(dir, &outcomes, &robot, scenario.settle)?;
    print!("{markdown}");
    Ok(Outcome::Success)
}

/// The most controller periods a scenario may last: a day at 1 kHz is below it, and a
/// duration beyond it would run for days (or overflow the step count).
const MAX_STEPS: f64 = 1e9;

/// The plant's robot before the scenario's mass scale and payload: the URDF of `[plant] urdf`
/// (relative to the scenario file, with the design's selection) or the model itself.
fn plant_robot(
    scenario: &Scenario,
    scenario_path: &Path,
    selection: &SelectionArgs,
    model: &Robot,
) -> Result<Robot, CliError> {
    let Some(urdf) = &scenario.plant.urdf else {
        return Ok(model.clone());
    };
    let line = urdf.line;
    let full = scenario_path
        .parent()
        .unwrap_or(Path::new(""))
        .join(&urdf.path);
    let at = |message: String| {
        CliError::new(format!(
            "{}: line {line}, key `plant.urdf`: {message}",
            scenario_path.display()
        ))
    };
    let (robot, _) = load(&full, selection).map_err(|e| at(e.to_string()))?;
    let names = |r: &Robot| r.joints.iter().map(|j| j.name.clone()).collect::<Vec<_>>();
    if names(&robot) != names(model) {
        return Err(at(format!(
            "{} has the joints ({}), the model has ({})",
            full.display(),
            names(&robot).join(", "),
            names(model).join(", ")
        )));
    }
    Ok(robot)
}

/// `summary.json` (the `controllers` list and its keys are a contract).
#[derive(Serialize)]
struct Summary {
    robot: String,
    joints: Vec<String>,
    scenario: String,
    duration: f64,
    settle: f64,
    rate_hz: f64,
    certificate_holds: bool,
    /// The baselines' gains (README: how they are matched to the design).
    matching: MatchingRecord,
    controllers: Vec<ControllerSummary>,
}

#[derive(Serialize)]
struct MatchingRecord {
    ctc_kp: Vec<Vec<f64>>,
    ctc_kd: Vec<Vec<f64>>,
    ndo: dob_design::sim::matching::NdoGain,
    exosystem_omega: f64,
}

impl MatchingRecord {
    fn new(m: &Matched) -> MatchingRecord {
        MatchingRecord {
            ctc_kp: dob_design::design::record::rows(&m.ctc.kp),
            ctc_kd: dob_design::design::record::rows(&m.ctc.kd),
            ndo: m.ndo,
            exosystem_omega: m.omega,
        }
    }
}

/// `summary.md`: the table and what it shows, in one sentence.
fn markdown(summary: &Summary, record: &DesignRecord) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# {} on {}: {} s at {} Hz, errors from t = {} s\n",
        summary.scenario, summary.robot, summary.duration, summary.rate_hz, summary.settle
    );
    let _ = writeln!(
        s,
        "| controller | RMS ‖q − q_d‖ | max ‖q − q_d‖ | final ‖q − q_d‖ | RMS ‖τd − τ̂d‖ | RMS ‖τ_k − τ_k−1‖ | peak torque per joint | saturated | left R |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|");
    for c in &summary.controllers {
        let estimation = c
            .rms_estimation_error
            .map_or_else(|| "—".to_string(), |e| format!("{e:.3e}"));
        let peaks: Vec<String> = c.peak_torque.iter().map(|p| format!("{p:.3}")).collect();
        let _ = writeln!(
            s,
            "| {} | {:.3e} | {:.3e} | {:.3e} | {} | {:.3e} | {} | {:.1} % | {} |",
            c.name,
            c.rms_error,
            c.max_error,
            c.final_error,
            estimation,
            c.rms_torque_increment,
            peaks.join(", "),
            100.0 * c.saturated_fraction,
            if c.left_region { "yes" } else { "no" }
        );
    }
    let _ = writeln!(s, "\n{}", verdict(&summary.controllers));
    if !record.certificate.holds {
        let _ = writeln!(
            s,
            "\nThe design's certificate does not hold: these gains are simulated, not proven."
        );
    }
    s
}

/// One sentence: which controller tracked best and by how much against the others.
fn verdict(controllers: &[ControllerSummary]) -> String {
    let finite: Vec<&ControllerSummary> = controllers
        .iter()
        .filter(|c| c.rms_error.is_finite() && c.diverged_at.is_none())
        .collect();
    let Some(best) = finite
        .iter()
        .min_by(|a, b| a.rms_error.total_cmp(&b.rms_error))
    else {
        return "No controller finished the run.".to_string();
    };
    let others: Vec<String> = controllers
        .iter()
        .filter(|c| c.name != best.name)
        .map(|c| match c.diverged_at {
            Some(t) => format!("{} diverged at t = {t:.3} s", c.name),
            None => format!("{} {:.2}× larger", c.name, c.rms_error / best.rms_error),
        })
        .collect();
    if others.is_empty() {
        format!(
            "{} tracked with an RMS error of {:.3e}.",
            best.name, best.rms_error
        )
    } else {
        format!(
            "{} tracked best (RMS error {:.3e}); {}.",
            best.name,
            best.rms_error,
            others.join(", ")
        )
    }
}

/// `trajectory_<controller>.csv`: t, then q, q_ref, qd, tau, tau_d, tau_d_hat with one column
/// per joint (`q_1` … `q_n`, joints numbered from 1 in dob's order); `tau_d_hat` is empty for a
/// controller without an observer. Numbers are Rust's shortest round-trip form.
fn csv(run: &Run, n: usize) -> String {
    let mut s = String::from("t");
    for name in ["q", "q_ref", "qd", "tau", "tau_d", "tau_d_hat"] {
        for i in 1..=n {
            let _ = write!(s, ",{name}_{i}");
        }
    }
    s.push('\n');
    for sample in &run.samples {
        let _ = write!(s, "{}", sample.t);
        let blank = vec![None; n];
        let hat: Vec<Option<f64>> = match &sample.tau_d_hat {
            Some(h) => h.iter().map(|&v| Some(v)).collect(),
            None => blank,
        };
        for column in [
            &sample.q,
            &sample.q_ref,
            &sample.qd,
            &sample.tau,
            &sample.tau_d,
        ] {
            for v in column {
                let _ = write!(s, ",{v}");
            }
        }
        for v in hat {
            match v {
                Some(v) => {
                    let _ = write!(s, ",{v}");
                }
                None => s.push(','),
            }
        }
        s.push('\n');
    }
    s
}
