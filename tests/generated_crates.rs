//! The emitted crates of `generated/` against the workspace: regenerating each one from its
//! design record gives byte-identical files, and its controller matches the reference
//! controller `dob_design::controller` step for step on a closed-loop run with the numeric
//! plant (f64 to 1e-10, f32 within a stated bound).

use dob_codegen::{generate, CrateSpec};
use dob_design::controller::{
    Controller, EffortLimits, NumericDynamics, Observer, Reference, Structure,
};
use dob_design::design::DesignRecord;
use dob_design::rbd;
use dob_design::robot::{load_file, Robot, Selection};
use nalgebra::Vector3;
use std::path::{Path, PathBuf};

/// The crates of `generated/`: directory and crate name.
const CRATES: [(&str, &str); 3] = [
    ("planar_2link", "dob-planar-2link"),
    ("scara", "dob-scara"),
    ("arm_7dof", "dob-arm-7dof"),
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
        }
    };
}

emitted!(TwoLink64, dob_planar_2link, f64);
emitted!(TwoLink32, dob_planar_2link, f32);
emitted!(Scara64, dob_scara, f64);
emitted!(Scara32, dob_scara, f32);
emitted!(Arm64, dob_arm_7dof, f64);
emitted!(Arm32, dob_arm_7dof, f32);

/// A closed-loop run of `steps` periods with the numeric plant (RK4, 4 substeps, zero-order
/// hold) driven by the reference controller; the emitted controllers see the same samples.
/// Returns the largest |τ_ref − τ_f64| and |τ_ref − τ_f32| relative to the largest |τ_ref|.
fn compare<A: Emitted, B: Emitted>(dir: &str, steps: usize) -> (f64, f64) {
    let record = record(dir);
    let robot = robot(&record);
    let n = robot.dof();
    let gravity = Vector3::from(record.gravity);
    let structure = if record.structure == "paper" {
        Structure::Paper
    } else {
        Structure::Weighted
    };
    let gains = record.gains.gains(n, structure).expect("valid gains");
    let h = 1.0 / record.rate_hz;
    let effort = EffortLimits::new(robot.joints.iter().map(|j| j.limits.effort).collect())
        .expect("valid limits");
    let mut reference_controller = Controller::new(
        NumericDynamics {
            robot: robot.clone(),
            gravity,
        },
        gains,
        Observer::TwoStage,
        effort,
        h,
    )
    .expect("a controller");
    let (mut f64c, mut f32c) = (A::new(h), B::new(h));
    // Start off the reference, track a slow sine, under a constant disturbance.
    let centre: Vec<f64> = (0..n)
        .map(|i| match (record.region.q_min[i], record.region.q_max[i]) {
            (Some(lo), Some(hi)) => 0.5 * (lo + hi),
            _ => 0.0,
        })
        .collect();
    let mut q: Vec<f64> = centre.iter().map(|c| c + 0.02).collect();
    let mut qd = vec![0.0; n];
    let disturbance: Vec<f64> = (0..n).map(|i| 0.1 * (i as f64 + 1.0)).collect();
    let (mut worst64, mut worst32, mut scale) = (0.0f64, 0.0f64, 1e-9f64);
    for k in 0..steps {
        let t = k as f64 * h;
        let qr: Vec<f64> = centre.iter().map(|c| c + 0.1 * (2.0 * t).sin()).collect();
        let qdr: Vec<f64> = (0..n).map(|_| 0.2 * (2.0 * t).cos()).collect();
        let qddr: Vec<f64> = (0..n).map(|_| -0.4 * (2.0 * t).sin()).collect();
        let r = Reference {
            q: &qr,
            qd: &qdr,
            qdd: &qddr,
        };
        let tau = reference_controller.step(&q, &qd, &r).expect("a step");
        let a = f64c.step(&q, &qd, &r);
        let b = f32c.step(&q, &qd, &r);
        for i in 0..n {
            scale = scale.max(tau[i].abs());
            worst64 = worst64.max((tau[i] - a[i]).abs());
            worst32 = worst32.max((tau[i] - b[i]).abs());
        }
        let net: Vec<f64> = (0..n).map(|i| tau[i] - disturbance[i]).collect();
        let f = |q: &[f64], qd: &[f64]| rbd::forward_dynamics(&robot, q, qd, &net, &gravity);
        let dt = h / 4.0;
        for _ in 0..4 {
            let add = |x: &[f64], y: &[f64], s: f64| -> Vec<f64> {
                x.iter().zip(y).map(|(a, b)| a + s * b).collect()
            };
            let k1v = f(&q, &qd);
            let k2q = add(&qd, k1v.as_slice(), dt / 2.0);
            let k2v = f(&add(&q, &qd, dt / 2.0), &k2q);
            let k3q = add(&qd, k2v.as_slice(), dt / 2.0);
            let k3v = f(&add(&q, &k2q, dt / 2.0), &k3q);
            let k4q = add(&qd, k3v.as_slice(), dt);
            let k4v = f(&add(&q, &k3q, dt), &k4q);
            for i in 0..n {
                q[i] += dt / 6.0 * (qd[i] + 2.0 * k2q[i] + 2.0 * k3q[i] + k4q[i]);
                qd[i] += dt / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
            }
        }
    }
    (worst64 / scale, worst32 / scale)
}

/// f64: the emitted closed forms and the numeric reference agree to about 1e-13 per
/// evaluation, and the observer integrates those differences over the run; 1e-10 of the
/// largest torque leaves three orders of magnitude for that growth. f32: 2⁻²⁴ ≈ 6e-8 per
/// rounding through a few hundred operations of the step and κ(M) in the solve of â give
/// relative errors of order 1e-4 in τ (the observer feeds â back); the bound is 1e-2.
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
    check::<Arm64, Arm32>("arm_7dof");
}
