//! One controller step of the 7-DOF example arm (`generated/panda_arm`: the design's certified
//! gains, 1000 Hz, of the structure its record names: momentum (2m), (4m) or weighted (4w))
//! computed three ways in one criterion run:
//!
//! * `emitted_f64`, `emitted_f32`: the step `dob generate` emitted (crate `dob-panda-arm`):
//!   straight-line code of the whole-step closed form;
//! * `interpreted`: the reference controller [`Controller`] over the closed forms run by the IR
//!   interpreter ([`Program`] on [`ClosedForm::ir`], one program each: M, τ_ref, â, Cᵀq̇, G);
//! * `numeric`: the reference controller over [`NumericDynamics`] (the spatial-algebra CRBA,
//!   Christoffel C and ABA of `rbd`).
//!
//! All three implement the discretisation of controller.md §2–§4, §6b, §6c and §7 (the contract
//! in `dob_design::controller`), and the bench checks that their first steps agree before it
//! times them (and prints the emitted one, to compare with Pinocchio's). The same step in
//! Pinocchio is `benches/pinocchio/` (C++). Numbers and how to run: `benches/README.md`.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use dob_design::controller::{
    Controller, Dynamics, EffortLimits, NumericDynamics, Observer, Reference,
};
use dob_design::design::DesignRecord;
use dob_design::dynamics::symbols::StateInputs;
use dob_design::dynamics::{ClosedForm, Quantity};
use dob_design::expr::{Ir, Program};
use dob_design::robot::{load_file, Robot, Selection};
use nalgebra::{DMatrix, DVector, Vector3};
use std::cell::RefCell;
use std::path::PathBuf;

use dob_panda_arm as emitted;

/// Relative agreement of the three first steps before they are timed: the closed forms and the
/// numeric reference agree to about 1e-13 per quantity (tests/generated_crates.rs holds the
/// emitted controller to 1e-10 over a whole run); 1e-9 only rules out timing different work.
const AGREEMENT: f64 = 1e-9;

/// The state of the emitted crates' own benchmark (`generated/*/benches/step.rs`).
const Q: f64 = 0.3;
const QD: f64 = 0.2;
const Q_REF: f64 = 0.25;
const QD_REF: f64 = 0.1;
const QDD_REF: f64 = 0.05;

/// One lowered quantity and its compiled program, with the scratch the interpreter reuses.
#[derive(Clone)]
struct Form {
    ir: Ir,
    program: Program,
    scratch: RefCell<(Vec<f64>, Vec<f64>)>,
}

impl Form {
    fn new(closed: &ClosedForm, quantity: Quantity) -> Form {
        let ir = closed.ir(&[quantity]);
        let program = Program::new(&ir);
        let out = vec![0.0; ir.results().len()];
        Form {
            ir,
            program,
            scratch: RefCell::new((Vec::new(), out)),
        }
    }

    /// The quantity at `inputs`, as a matrix (a vector quantity as one column).
    fn eval(&self, inputs: &StateInputs) -> DMatrix<f64> {
        let input = self.ir.bind(|v| inputs.value(v));
        let (buffer, out) = &mut *self.scratch.borrow_mut();
        self.program.run(&input, buffer, out);
        self.ir.blocks()[0].matrix(out)
    }
}

/// The closed forms behind the reference controller's [`Dynamics`] seam, run by the
/// interpreter.
#[derive(Clone)]
struct Interpreted {
    dof: usize,
    zeros: Vec<f64>,
    mass: Form,
    tau_ref: Form,
    accel: Form,
    coriolis_transpose: Form,
    gravity: Form,
}

impl Interpreted {
    fn new(robot: &Robot, gravity: &Vector3<f64>) -> Interpreted {
        let closed = ClosedForm::derive(robot, gravity);
        Interpreted {
            dof: robot.dof(),
            zeros: vec![0.0; robot.dof()],
            mass: Form::new(&closed, Quantity::Mass),
            tau_ref: Form::new(&closed, Quantity::TauRef),
            accel: Form::new(&closed, Quantity::Accel),
            coriolis_transpose: Form::new(&closed, Quantity::CoriolisTranspose),
            gravity: Form::new(&closed, Quantity::Gravity),
        }
    }

    /// The inputs of one evaluation, zero where a quantity does not read them.
    fn inputs<'a>(
        &'a self,
        q: &'a [f64],
        qd: Option<&'a [f64]>,
        reference: Option<(&'a [f64], &'a [f64])>,
        torque: Option<(&'a [f64], &'a [f64])>,
    ) -> StateInputs<'a> {
        let z = self.zeros.as_slice();
        let (qd_r, qdd_r) = reference.unwrap_or((z, z));
        let (tau, tau_hat) = torque.unwrap_or((z, z));
        StateInputs {
            q,
            qd: qd.unwrap_or(z),
            qd_r,
            qdd_r,
            tau,
            tau_hat,
        }
    }
}

impl Dynamics for Interpreted {
    fn dof(&self) -> usize {
        self.dof
    }

    fn mass(&self, q: &[f64]) -> DMatrix<f64> {
        self.mass.eval(&self.inputs(q, None, None, None))
    }

    fn reference_torque(&self, q: &[f64], qd: &[f64], qd_r: &[f64], qdd_r: &[f64]) -> DVector<f64> {
        let inputs = self.inputs(q, Some(qd), Some((qd_r, qdd_r)), None);
        self.tau_ref.eval(&inputs).column(0).into_owned()
    }

    fn acceleration(&self, q: &[f64], qd: &[f64], tau: &[f64], tau_hat: &[f64]) -> DVector<f64> {
        let inputs = self.inputs(q, Some(qd), None, Some((tau, tau_hat)));
        self.accel.eval(&inputs).column(0).into_owned()
    }

    fn momentum_bias(&self, q: &[f64], qd: &[f64]) -> DVector<f64> {
        let inputs = self.inputs(q, Some(qd), None, None);
        (self.coriolis_transpose.eval(&inputs) - self.gravity.eval(&inputs))
            .column(0)
            .into_owned()
    }
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The emitted crate's design record and its robot.
fn design() -> (DesignRecord, Robot) {
    let text = std::fs::read_to_string(root().join("generated/panda_arm/DESIGN.json"))
        .expect("the 7-DOF crate's design record");
    let record: DesignRecord = serde_json::from_str(&text).expect("a design record");
    let robot = load_file(&root().join(&record.robot.path), &Selection::default())
        .expect("the robot loads");
    (record, robot)
}

/// The reference controller of the design over `dynamics`.
fn reference_controller<D: Dynamics>(
    record: &DesignRecord,
    robot: &Robot,
    dynamics: D,
) -> Controller<D> {
    let gains = record
        .gains
        .gains(robot.dof(), record.structure)
        .expect("valid gains");
    let effort = EffortLimits::new(robot.joints.iter().map(|j| j.limits.effort).collect())
        .expect("valid limits");
    Controller::new(
        dynamics,
        gains,
        Observer::TwoStage,
        effort,
        1.0 / record.rate_hz,
    )
    .expect("a controller")
}

/// Panics unless `got` agrees with `expected` to [`AGREEMENT`] of its largest entry.
fn check_agreement(name: &str, got: &[f64], expected: &[f64]) {
    let scale = expected.iter().fold(1.0_f64, |a, x| a.max(x.abs()));
    let worst = got
        .iter()
        .zip(expected)
        .fold(0.0_f64, |a, (x, y)| a.max((x - y).abs()));
    assert!(
        got.len() == expected.len() && worst <= AGREEMENT * scale,
        "{name}: the first step differs from the numeric reference by {worst:e} (scale {scale:e})"
    );
}

fn bench_step(c: &mut Criterion) {
    let (record, robot) = design();
    let n = robot.dof();
    assert_eq!(n, emitted::DOF);
    let gravity = Vector3::from(record.gravity);
    let (q, qd) = (vec![Q; n], vec![QD; n]);
    let (q_ref, qd_ref, qdd_ref) = (vec![Q_REF; n], vec![QD_REF; n], vec![QDD_REF; n]);
    let reference = Reference {
        q: &q_ref,
        qd: &qd_ref,
        qdd: &qdd_ref,
    };
    let numeric = NumericDynamics {
        robot: robot.clone(),
        gravity,
    };
    let mut numeric = reference_controller(&record, &robot, numeric);
    let mut interpreted = reference_controller(&record, &robot, Interpreted::new(&robot, &gravity));
    numeric.reset(&q, &qd).expect("a start");
    interpreted.reset(&q, &qd).expect("a start");

    let array = |x: f64| [x; emitted::DOF];
    let emitted_reference = emitted::Reference {
        q: array(Q_REF),
        qd: array(QD_REF),
        qdd: array(QDD_REF),
    };
    let period = 1.0 / record.rate_hz;
    let mut emitted64 = emitted::Controller::new(emitted::GAINS, period);
    emitted64.reset(&array(Q), &array(QD));
    let mut emitted32 = emitted::Controller::new(emitted::GAINS.cast::<f32>(), period as f32);
    let (q32, qd32) = ([Q as f32; emitted::DOF], [QD as f32; emitted::DOF]);
    emitted32.reset(&q32, &qd32);
    let emitted_reference32 = emitted::Reference {
        q: emitted_reference.q.map(|x| x as f32),
        qd: emitted_reference.qd.map(|x| x as f32),
        qdd: emitted_reference.qdd.map(|x| x as f32),
    };

    let expected = numeric.clone().step(&q, &qd, &reference).expect("a step");
    let first = interpreted
        .clone()
        .step(&q, &qd, &reference)
        .expect("a step");
    check_agreement("interpreted", first.as_slice(), expected.as_slice());
    let first = emitted64
        .clone()
        .step(&array(Q), &array(QD), &emitted_reference);
    check_agreement("emitted", &first, expected.as_slice());
    let digits: Vec<String> = first.iter().map(|x| format!("{x:?}")).collect();
    println!(
        "{} step, emitted first-step torque: {}",
        record.structure,
        digits.join(" ")
    );

    // The steps repeat at one frozen state, as in the emitted crates' own benchmark, and the
    // observer state evolves from step to step; the fault counts checked at the end show that
    // every step stayed finite, so no variant timed its (cheaper) fault path.
    let mut group = c.benchmark_group("controller_step/panda_arm");
    let (q64, qd64) = (array(Q), array(QD));
    group.bench_function("emitted_f64", |b| {
        b.iter(|| {
            emitted64.step(
                black_box(&q64),
                black_box(&qd64),
                black_box(&emitted_reference),
            )
        })
    });
    group.bench_function("emitted_f32", |b| {
        b.iter(|| {
            emitted32.step(
                black_box(&q32),
                black_box(&qd32),
                black_box(&emitted_reference32),
            )
        })
    });
    group.bench_function("interpreted", |b| {
        b.iter(|| interpreted.step(black_box(&q), black_box(&qd), black_box(&reference)))
    });
    group.bench_function("numeric", |b| {
        b.iter(|| numeric.step(black_box(&q), black_box(&qd), black_box(&reference)))
    });
    group.finish();
    let faults = [
        u64::from(emitted64.fault_count()),
        u64::from(emitted32.fault_count()),
        interpreted.fault_count(),
        numeric.fault_count(),
    ];
    assert_eq!(
        faults, [0; 4],
        "a timed step faulted: the bench timed the fault path"
    );
}

criterion_group!(benches, bench_step);
criterion_main!(benches);
