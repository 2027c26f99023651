//! Closed-form dynamics: derivation time per example robot, and each lowered quantity (its
//! compiled `Program`) against the numeric reference `rbd` computing the same quantity,
//! side by side in one criterion group. See `benches/README.md` for how to run and the numbers.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use dob_design::dynamics::symbols::StateInputs;
use dob_design::dynamics::{ClosedForm, Quantity};
use dob_design::expr::{Ir, Program};
use dob_design::rbd;
use dob_design::robot::Robot;
use nalgebra::{DMatrix, DVector, Vector3};

#[path = "../tests/common/examples.rs"]
mod examples;

use examples::{example, EXAMPLES};

/// Relative agreement demanded of tape and reference before their times are compared: the
/// bench must time two computations of the same thing.
const AGREEMENT: f64 = 1e-9;

fn gravity() -> Vector3<f64> {
    Vector3::new(0.0, 0.0, -9.81)
}

/// One fixed random state: every input of every quantity.
struct State {
    q: Vec<f64>,
    qd: Vec<f64>,
    qdr: Vec<f64>,
    qddr: Vec<f64>,
    tau: Vec<f64>,
    tau_hat: Vec<f64>,
}

impl State {
    /// Values uniform in [−1, 1] from a fixed-seed SplitMix64, the same on every run.
    fn random(dof: usize) -> State {
        let mut seed: u64 = 0x5eed_d0b0;
        let mut next = move || {
            seed = seed.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = seed;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^= z >> 31;
            2.0 * (z >> 11) as f64 / (1u64 << 53) as f64 - 1.0
        };
        let mut vector = || (0..dof).map(|_| next()).collect::<Vec<f64>>();
        State {
            q: vector(),
            qd: vector(),
            qdr: vector(),
            qddr: vector(),
            tau: vector(),
            tau_hat: vector(),
        }
    }

    fn inputs(&self) -> StateInputs<'_> {
        StateInputs {
            q: &self.q,
            qd: &self.qd,
            qd_r: &self.qdr,
            qdd_r: &self.qddr,
            tau: &self.tau,
            tau_hat: &self.tau_hat,
        }
    }
}

/// What a reference function returns, untouched so that the bench times the call alone.
enum Numeric {
    Matrix(DMatrix<f64>),
    Vector(DVector<f64>),
}

/// The numeric reference of `quantity` at `s`.
fn reference(robot: &Robot, s: &State, quantity: Quantity) -> Numeric {
    match quantity {
        Quantity::Mass => Numeric::Matrix(rbd::mass_matrix(robot, &s.q)),
        Quantity::Coriolis => Numeric::Matrix(rbd::coriolis_matrix(robot, &s.q, &s.qd)),
        Quantity::Gravity => Numeric::Vector(rbd::gravity_torques(robot, &s.q, &gravity())),
        Quantity::TauRef => Numeric::Vector(tau_ref_from_matrices(robot, s)),
        Quantity::Accel => Numeric::Vector(accel(robot, s)),
        Quantity::Momentum => {
            Numeric::Vector(rbd::mass_matrix(robot, &s.q) * DVector::from_column_slice(&s.qd))
        }
        Quantity::CoriolisTranspose => Numeric::Vector(
            rbd::coriolis_matrix(robot, &s.q, &s.qd).transpose()
                * DVector::from_column_slice(&s.qd),
        ),
    }
}

/// τ_ref = M q̈r + C q̇r + G from the reference matrices.
fn tau_ref_from_matrices(robot: &Robot, s: &State) -> DVector<f64> {
    rbd::mass_matrix(robot, &s.q) * DVector::from_column_slice(&s.qddr)
        + rbd::coriolis_matrix(robot, &s.q, &s.qd) * DVector::from_column_slice(&s.qdr)
        + rbd::gravity_torques(robot, &s.q, &gravity())
}

/// â = M⁻¹ (τ − C q̇ − G − τ̂d) of eq. (3): forward dynamics under the torque τ − τ̂d.
fn accel(robot: &Robot, s: &State) -> DVector<f64> {
    let net: Vec<f64> = s.tau.iter().zip(&s.tau_hat).map(|(t, d)| t - d).collect();
    rbd::forward_dynamics(robot, &s.q, &s.qd, &net, &gravity())
}

impl Numeric {
    /// The entries in the order of [`ClosedForm::outputs`]: M's lower triangle and C by rows.
    fn in_output_order(&self, quantity: Quantity) -> Vec<f64> {
        match (self, quantity) {
            (Numeric::Matrix(m), Quantity::Mass) => (0..m.nrows())
                .flat_map(|i| (0..=i).map(move |j| m[(i, j)]))
                .collect(),
            (Numeric::Matrix(m), _) => (0..m.nrows())
                .flat_map(|i| (0..m.ncols()).map(move |j| m[(i, j)]))
                .collect(),
            (Numeric::Vector(v), _) => v.as_slice().to_vec(),
        }
    }
}

/// Panics unless the closed form and the reference agree to [`AGREEMENT`] relative to the largest
/// reference entry (at least 1).
fn check_agreement(name: &str, closed: &[f64], numeric: &[f64]) {
    let scale = numeric.iter().fold(1.0_f64, |a, x| a.max(x.abs()));
    let worst = closed
        .iter()
        .zip(numeric)
        .fold(0.0_f64, |a, (x, y)| a.max((x - y).abs()));
    assert!(
        closed.len() == numeric.len() && worst <= AGREEMENT * scale,
        "{name}: closed form and reference disagree (max error {worst:e}, scale {scale:e})"
    );
}

/// Everything `ClosedForm` delivers: the derivation and every lowered quantity.
fn derive_and_lower(robot: &Robot) -> (ClosedForm, Vec<Ir>) {
    let cf = ClosedForm::derive(robot, &gravity());
    let irs = Quantity::ALL.iter().map(|&q| cf.ir(&[q])).collect();
    (cf, irs)
}

fn bench_derive(c: &mut Criterion) {
    let mut group = c.benchmark_group("derive");
    group.sample_size(10);
    for name in EXAMPLES {
        let robot = example(name);
        group.bench_function(name, |b| b.iter(|| derive_and_lower(black_box(&robot))));
    }
    group.finish();
}

fn bench_eval(c: &mut Criterion) {
    for name in EXAMPLES {
        let robot = example(name);
        let s = State::random(robot.dof());
        let (_, irs) = derive_and_lower(&robot);
        for (quantity, ir) in Quantity::ALL.into_iter().zip(&irs) {
            let input = ir.bind(|v| s.inputs().value(v));
            let program = Program::new(ir);
            let mut scratch = Vec::new();
            let mut out = vec![0.0; ir.results().len()];
            program.run(&input, &mut scratch, &mut out);
            let id = format!("eval/{name}/{}", quantity.key());
            check_agreement(
                &id,
                &out,
                &reference(&robot, &s, quantity).in_output_order(quantity),
            );

            let mut group = c.benchmark_group(&id);
            group.bench_function("closed_form", |b| {
                b.iter(|| {
                    program.run(black_box(&input), &mut scratch, &mut out);
                    black_box(&mut out);
                })
            });
            group.bench_function("numeric", |b| {
                b.iter(|| reference(black_box(&robot), black_box(&s), quantity))
            });
            if quantity == Quantity::TauRef {
                group.bench_function("numeric_rnea", |b| {
                    b.iter(|| {
                        rbd::inverse_dynamics(black_box(&robot), &s.q, &s.qd, &s.qddr, &gravity())
                    })
                });
            }
            group.finish();
        }
    }
}

criterion_group!(benches, bench_derive, bench_eval);
criterion_main!(benches);
