//! The emitted crates of `generated/` against the workspace: regenerating each one from its
//! design record gives byte-identical files; its controller matches the reference controller
//! `dob_design::controller` step for step on a closed-loop run with the numeric plant (f64 to
//! 1e-10, f32 within a stated bound); and the simulator, with the emitted controller in the
//! loop, reproduces the reference controller's run of the paper's scenarios.

use dob_codegen::{generate, CrateSpec};
use dob_design::controller::{
    Controller, ControllerError, EffortLimits, NumericDynamics, Observer, Reference,
};
use dob_design::design::DesignRecord;
use dob_design::robot::{load_file, Robot, Selection};
use dob_design::sim::disturbance::Disturbance;
use dob_design::sim::model::PolarisedDynamics;
use dob_design::sim::plant::State;
use dob_design::sim::reference::Trajectory;
use dob_design::sim::{self, Comparison, ControllerKind, Run, SampledController, Setup};
use nalgebra::{DVector, Vector3};
use std::path::{Path, PathBuf};

/// The crates of `generated/`: directory and crate name.
const CRATES: [(&str, &str); 3] = [
    ("planar_2link", "dob-planar-2link"),
    ("scara", "dob-scara"),
    ("panda_arm", "dob-panda-arm"),
];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn record(dir: &str) -> DesignRecord {
    let path = root().join("generated").join(dir).join("DESIGN.json");
    let text = std::fs::read_to_string(&path).expect("the crate has its design record");
    serde_json::from_str(&text).expect("a design record")
}

fn robot(record: &DesignRecord) -> Robot {
    load_file(&root().join(&record.robot.path), &Selection::default()).expect("the robot loads")
}

/// Every file under `dir`, by relative path.
fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).expect("readable") {
            let path = entry.expect("entry").path();
            if path.is_dir() {
                stack.push(path);
            } else {
                let rel = path
                    .strip_prefix(dir)
                    .expect("inside")
                    .to_string_lossy()
                    .into_owned();
                out.push((rel, std::fs::read(&path).expect("readable")));
            }
        }
    }
    out.sort();
    out
}

#[test]
fn regenerating_each_crate_gives_the_same_bytes() {
    for (dir, name) in CRATES {
        let record = record(dir);
        let robot = robot(&record);
        let spec = CrateSpec::from_record(record, robot, Some(name.to_string()), true);
        let generated = generate(&spec).expect("generates");
        let committed = files(&root().join("generated").join(dir));
        let names: Vec<&String> = committed.iter().map(|(p, _)| p).collect();
        let expected: Vec<&String> = generated.keys().collect();
        assert_eq!(names, expected, "{dir}: the files differ");
        for (path, bytes) in &committed {
            assert!(
                generated[path].as_bytes() == bytes.as_slice(),
                "{dir}/{path} differs from a regeneration: run `dob generate generated/{dir}/DESIGN.json -o generated/{dir} --name {name} --member --force`"
            );
        }
    }
}

/// One emitted crate's controller behind a common face, in f64 and f32.
trait Emitted {
    fn new(dt: f64) -> Self;
    fn step(&mut self, q: &[f64], qd: &[f64], r: &Reference) -> Vec<f64>;
    fn disturbance_estimate(&self) -> Vec<f64>;
}

macro_rules! emitted {
    ($name:ident, $krate:ident, $t:ty) => {
        struct $name($krate::Controller<$t>);
        impl Emitted for $name {
            fn new(dt: f64) -> Self {
                $name($krate::Controller::new(
                    $krate::GAINS.cast::<$t>(),
                    dt as $t,
                ))
            }
            fn step(&mut self, q: &[f64], qd: &[f64], r: &Reference) -> Vec<f64> {
                let a = |x: &[f64]| -> [$t; $krate::DOF] { core::array::from_fn(|i| x[i] as $t) };
                let reference = $krate::Reference {
                    q: a(r.q),
                    qd: a(r.qd),
                    qdd: a(r.qdd),
                };
                self.0
                    .step(&a(q), &a(qd), &reference)
                    .iter()
                    .map(|&x| x as f64)
                    .collect()
            }
            fn disturbance_estimate(&self) -> Vec<f64> {
                self.0
                    .disturbance_estimate()
                    .iter()
                    .map(|&x| x as f64)
                    .collect()
            }
        }
    };
}

emitted!(TwoLink64, dob_planar_2link, f64);
emitted!(TwoLink32, dob_planar_2link, f32);
emitted!(Scara64, dob_scara, f64);
emitted!(Scara32, dob_scara, f32);
emitted!(Arm64, dob_panda_arm, f64);
emitted!(Arm32, dob_panda_arm, f32);

/// The reference controller drives the loop; the emitted controllers are given the same
/// measurements and references, and the largest differences of their torques are kept.
struct Tee<A, B> {
    reference: Controller<NumericDynamics>,
    f64c: A,
    f32c: B,
    worst64: f64,
    worst32: f64,
    scale: f64,
}

impl<A: Emitted, B: Emitted> SampledController for Tee<A, B> {
    fn step(
        &mut self,
        q: &[f64],
        qd: &[f64],
        r: &Reference,
    ) -> Result<DVector<f64>, ControllerError> {
        let tau = self.reference.step(q, qd, r)?;
        let a = self.f64c.step(q, qd, r);
        let b = self.f32c.step(q, qd, r);
        for i in 0..tau.len() {
            self.scale = self.scale.max(tau[i].abs());
            self.worst64 = self.worst64.max((tau[i] - a[i]).abs());
            self.worst32 = self.worst32.max((tau[i] - b[i]).abs());
        }
        Ok(tau)
    }

    fn disturbance_estimate(&self) -> Option<&DVector<f64>> {
        self.reference.disturbance_estimate()
    }
}

/// A closed-loop run of `steps` periods with the numeric plant (RK4, 4 substeps, zero-order
/// hold) driven by the reference controller; the emitted controllers see the same samples.
/// Returns the largest |τ_ref − τ_f64| and |τ_ref − τ_f32| relative to the largest |τ_ref|.
fn compare<A: Emitted, B: Emitted>(dir: &str, steps: usize) -> (f64, f64) {
    let record = record(dir);
    let robot = robot(&record);
    let n = robot.dof();
    let gravity = Vector3::from(record.gravity);
    let gains = record
        .gains
        .gains(n, record.structure)
        .expect("valid gains");
    let h = 1.0 / record.rate_hz;
    let effort = EffortLimits::new(robot.joints.iter().map(|j| j.limits.effort).collect())
        .expect("valid limits");
    // Start off the reference, track a slow sine, under a constant disturbance.
    let centre: Vec<f64> = (0..n)
        .map(|i| match (record.region.q_min[i], record.region.q_max[i]) {
            (Some(lo), Some(hi)) => 0.5 * (lo + hi),
            _ => 0.0,
        })
        .collect();
    let setup = Setup {
        model: robot.clone(),
        plant: robot.clone(),
        payload_changes: Vec::new(),
        gravity,
        period: h,
        substeps: 4,
        steps,
        trajectory: Trajectory::Sine {
            amplitude: vec![0.1; n],
            omega: vec![2.0; n],
            offset: centre.clone(),
        },
        initial: State {
            q: centre.iter().map(|c| c + 0.02).collect(),
            qd: vec![0.0; n],
        },
        disturbances: vec![Disturbance::Constant {
            value: (0..n).map(|i| 0.1 * (i as f64 + 1.0)).collect(),
        }],
        noise: None,
    };
    let mut tee = Tee {
        reference: Controller::new(
            NumericDynamics { robot, gravity },
            gains,
            Observer::TwoStage,
            effort,
            h,
        )
        .expect("a controller"),
        f64c: A::new(h),
        f32c: B::new(h),
        worst64: 0.0,
        worst32: 0.0,
        scale: 1e-9,
    };
    let run = sim::run(&setup, &mut tee, &|_| {}).expect("a run");
    assert_eq!(run.diverged_at, None, "{dir}: the loop diverged");
    (tee.worst64 / tee.scale, tee.worst32 / tee.scale)
}

/// f64: the emitted closed forms and the numeric reference agree to about 1e-13 per
/// evaluation, and the observer integrates those differences over the run; 1e-10 of the
/// largest torque leaves three orders of magnitude for that growth. f32: 2⁻²⁴ ≈ 6e-8 per
/// rounding through a few hundred operations of the step; the momentum observer's states
/// ζ = τ̂d + A p and χ = η̂ + B p (4m) are much larger than the estimates they carry (B p with
/// b = a²/4), so f32 keeps fewer digits of τ̂d and η̂ than of ζ and χ, and the observer feeds
/// them back: of order 1e-3 of the largest torque on these crates; the bound is 1e-2.
fn check<A: Emitted, B: Emitted>(dir: &str) {
    let (e64, e32) = compare::<A, B>(dir, 2000);
    assert!(
        e64 <= 1e-10,
        "{dir}: f64 differs by {e64:e} of the largest torque"
    );
    assert!(
        e32 <= 1e-2,
        "{dir}: f32 differs by {e32:e} of the largest torque"
    );
}

#[test]
fn the_two_link_crate_matches_the_reference_controller() {
    check::<TwoLink64, TwoLink32>("planar_2link");
}

#[test]
fn the_scara_crate_matches_the_reference_controller() {
    check::<Scara64, Scara32>("scara");
}

#[test]
fn the_seven_joint_crate_matches_the_reference_controller() {
    check::<Arm64, Arm32>("panda_arm");
}

/// An emitted controller as the simulator's controller: it runs its own closed loop.
struct InLoop<A> {
    controller: A,
    estimate: DVector<f64>,
}

impl<A: Emitted> SampledController for InLoop<A> {
    fn step(
        &mut self,
        q: &[f64],
        qd: &[f64],
        r: &Reference,
    ) -> Result<DVector<f64>, ControllerError> {
        let tau = self.controller.step(q, qd, r);
        self.estimate = DVector::from_vec(self.controller.disturbance_estimate());
        Ok(DVector::from_vec(tau))
    }

    fn disturbance_estimate(&self) -> Option<&DVector<f64>> {
        Some(&self.estimate)
    }
}

/// The largest difference of q (rad or m), of τ and of τ̂d (relative to the largest |τ| of
/// the reference run) between two runs of the same loop.
fn difference(reference: &Run, emitted: &Run) -> (f64, f64, f64) {
    assert_eq!(reference.samples.len(), emitted.samples.len());
    let scale = reference
        .samples
        .iter()
        .flat_map(|s| &s.tau)
        .fold(1e-9f64, |m, x| m.max(x.abs()));
    let worst = |f: &dyn Fn(&sim::Sample) -> Vec<f64>| {
        reference
            .samples
            .iter()
            .zip(&emitted.samples)
            .flat_map(|(a, b)| f(a).into_iter().zip(f(b)).map(|(x, y)| (x - y).abs()))
            .fold(0.0f64, f64::max)
    };
    (
        worst(&|s| s.q.clone()),
        worst(&|s| s.tau.clone()) / scale,
        worst(&|s| s.tau_d_hat.clone().expect("an observer")) / scale,
    )
}

/// `dob simulate`'s run of the design's controller on `scenario` (a scenario file's text),
/// against the same loop with the emitted f64 controller in it: the two runs differ only by
/// the rounding of closed forms against the numeric reference (1e-13 per evaluation), which
/// the stable loop does not amplify past 1e-9.
fn in_the_loop<A: Emitted>(dir: &str, scenario: &str) {
    let record = record(dir);
    let robot = robot(&record);
    let scenario = sim::parse(scenario, &robot).expect("a valid scenario");
    let comparison = Comparison::from_record(&robot, &record).expect("a comparison");
    let setup = comparison.setup(&scenario, &robot).expect("a setup");
    let mut reference = sim::build(
        ControllerKind::Dob,
        PolarisedDynamics {
            robot: robot.clone(),
            gravity: comparison.gravity,
        },
        &comparison.gains,
        &comparison.matched(&scenario).expect("matched baselines"),
        comparison.effort.clone(),
        comparison.period(),
    )
    .expect("the reference controller");
    let reference = sim::run(&setup, reference.as_mut(), &|_| {}).expect("a run");
    let mut emitted = InLoop {
        controller: A::new(comparison.period()),
        estimate: DVector::zeros(robot.dof()),
    };
    let emitted = sim::run(&setup, &mut emitted, &|_| {}).expect("a run");
    assert_eq!(reference.diverged_at, None, "{dir}: the reference diverged");
    assert_eq!(emitted.diverged_at, None, "{dir}: the emitted diverged");
    let (q, tau, estimate) = difference(&reference, &emitted);
    assert!(q <= 1e-9, "{dir}: q differs by {q:e}");
    assert!(
        tau <= 1e-9,
        "{dir}: τ differs by {tau:e} of the largest torque"
    );
    assert!(
        estimate <= 1e-9,
        "{dir}: τ̂d differs by {estimate:e} of the largest torque"
    );
}

/// A scenario file of `examples/scenarios/`.
fn scenario_file(name: &str) -> String {
    std::fs::read_to_string(root().join("examples/scenarios").join(name))
        .expect("the scenario is readable")
}

#[test]
fn the_two_link_crate_in_the_loop_reproduces_the_sinusoid_experiment() {
    in_the_loop::<TwoLink64>("planar_2link", &scenario_file("two_link_sine.toml"));
}

#[test]
fn the_two_link_crate_in_the_loop_reproduces_the_ramp_experiment() {
    in_the_loop::<TwoLink64>("planar_2link", &scenario_file("two_link_ramp.toml"));
}

/// The SCARA's cycloid of the friction experiment under smooth disturbances. Not the Stribeck
/// friction itself: its sgn(q̇) jumps by 2 fs where q̇ changes sign, and the SCARA starts at
/// rest, so a difference of 1e-13 in q̇ there is a different torque of up to 7 N·m for one
/// substep (measured: 1.7e-4 rad apart after 10 s). That is the plant's discontinuity, not the
/// controller's.
#[test]
fn the_scara_crate_in_the_loop_reproduces_the_reference_run() {
    let text = scenario_file("scara_friction.toml");
    let cycloid = &text[..text.find("[[disturbance]]").expect("the friction")];
    let smooth = "[[disturbance]]\nkind = \"sine\"\namplitude = [0.5, 0.3, 0.2, 0.1]\nomega = 2.0\nphase = 1.0\n\n\
                  [[disturbance]]\nkind = \"ramp\"\nslope = [0.05, -0.05, 0.1, 0.02]\n";
    in_the_loop::<Scara64>("scara", &format!("{cycloid}{smooth}"));
}

#[test]
fn the_seven_joint_crate_in_the_loop_reproduces_the_payload_experiment() {
    in_the_loop::<Arm64>("panda_arm", &scenario_file("panda_arm_payload.toml"));
}

/// The temporaries of the first `let` of `line`: `let t4 = …` gives [4], `let (t5, t6) = …`
/// gives [5, 6]; none for any other line.
fn temporaries(line: &str) -> Vec<usize> {
    let Some(rest) = line.trim_start().strip_prefix("let ") else {
        return Vec::new();
    };
    let names = rest.split(" = ").next().unwrap_or_default();
    let names: Vec<&str> = names
        .trim_matches(|c| c == '(' || c == ')')
        .split(", ")
        .collect();
    let numbers: Option<Vec<usize>> = names
        .iter()
        .map(|n| n.strip_prefix('t').and_then(|k| k.parse().ok()))
        .collect();
    numbers.unwrap_or_default()
}

/// As a reader audits it: in every function of each crate the temporaries are t0, t1, … in
/// the order their statements appear, the first of them is introduced by a comment saying
/// what the code computes, and no comment marker of the emitter is left.
#[test]
fn every_function_numbers_its_temporaries_in_order_under_comments() {
    for (dir, _) in CRATES {
        let path = root().join("generated").join(dir).join("src/lib.rs");
        let lib = std::fs::read_to_string(&path).expect("the crate has its library");
        assert!(
            !lib.contains("__dob_comment"),
            "{dir}: a comment marker is left"
        );
        let mut next = 0;
        let mut previous = "";
        let mut functions = 0;
        for line in lib.lines() {
            if line.trim_start().starts_with("pub fn ") || line.trim_start().starts_with("fn ") {
                next = 0;
            }
            let temps = temporaries(line);
            if temps.first() == Some(&0) {
                functions += 1;
                assert!(
                    previous.trim_start().starts_with("// "),
                    "{dir}: the straight-line code after `{previous}` starts without a comment"
                );
            }
            for t in temps {
                assert_eq!(t, next, "{dir}: `{}` out of order", line.trim());
                next += 1;
            }
            previous = line;
        }
        // M, C, τ_ref, the forward dynamics, p, Cᵀq̇ and the step at least (G may be constant).
        assert!(
            functions >= 6,
            "{dir}: {functions} functions of straight-line code"
        );
    }
}
