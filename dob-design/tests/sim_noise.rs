//! Sensor noise and quantisation on the paper's experiments (`examples/scenarios/*_noise.toml`:
//! q noise 1e-5, q̇ noise 1e-3, a 20-bit encoder), the momentum design (controller.md §6c): the
//! torque noise each controller makes (`rms_torque_increment`, the RMS of ‖τ_k − τ_{k−1}‖) and
//! the noise floor of the two-stage's tracking error, against the linear closed loop's
//! prediction.
//!
//! The prediction. Linearised about the reference, with C q̇ and ∂G/∂q left out of the noise
//! path, every gain of the momentum design and of its matched CTC acts on the acceleration
//! u = M⁻¹(τ − the noise-free torque), and joint by joint: with the measured ẽ = e + n_q,
//! ṽ = v + n_v (e, v the true position and velocity errors, n_q and n_v the noise, the
//! quantisation's rounding error adding δ²/12 to n_q's variance), step (§7, (2m), (4m)) is
//!
//!     τ̂/M = ζ − a ṽ,  η̂/M = χ − b ṽ,  z2 = ṽ + λ ẽ,  u = −λ ṽ − k1 z2 + τ̂/M,
//!     ζ += h(η̂/M + a (u − τ̂/M)),  χ += h b (u − τ̂/M)
//!
//! (ζ, χ the observer's states divided by M; b = 0 for stage 1; CTC: u = −kd ṽ − kp ẽ), and the
//! plant, τ held: v += h u, e += h v + h² u/2. The noise is white, so the stationary covariance
//! of this linear recursion gives E[(u_k − u_{k−1})²] and E[e²] per joint, and
//! E‖τ_k − τ_{k−1}‖² = Σ_j E[(Δu_j)²] ‖M_{:,j}‖², E‖e‖² = Σ_j E[e_j²].
//!
//! What that neglects: C(q, q̇) and ∂G/∂q on the noise, below 1 % of the weight M(λ + k1 + a)
//! at these speeds; the observer's coupling (γ/α) z2, by design 1 % of the product of its rates
//! (README, the momentum structure); M's change over the noise's correlation time (a few
//! periods); the smooth torque's own change per period (4e-3 against 2.5 N·m); and on the
//! SCARA the friction's response to the velocity's jitter (h u ≈ 1e-3 rad/s). The statistics:
//! 8,000 increments after settle, a relative standard error of the RMS of about 1 %; the
//! position error is correlated over about 1/λ = 50 ms, 160 independent stretches in 8 s, a
//! relative standard error of its RMS of about 3 %. So the torque noise is asserted to 5 % and
//! the tracking error, whose noise-free part (at most 2.4e-7 against 8e-6) adds in quadrature,
//! to 10 %.

mod sim_support;

use std::fs;
use std::path::PathBuf;

use dob_design::rbd;
use dob_design::sim::noise::NoiseSpec;
use dob_design::sim::{parse, ControllerKind};
use dob_design::structure::Structure;
use nalgebra::{DMatrix, SMatrix, SVector};
use sim_support::{comparison, example, outcomes};

/// One joint's loop: the controller's gains (s⁻¹, s⁻²) and the period.
#[derive(Clone, Copy)]
enum Loop {
    /// The momentum design's law and observer, b = 0 for stage 1.
    Momentum {
        lambda: f64,
        k1: f64,
        a: f64,
        b: f64,
    },
    /// Computed torque, ë + kd ė + kp e = 0.
    Ctc { kd: f64, kp: f64 },
}

/// The state [e, v, ζ, χ, u_prev] before a step.
type State = SVector<f64, 5>;

/// One step of the module documentation's recursion from `x` with the noise (n_q, n_v): the
/// next state (whose last entry is this step's u) and Δu = u − u_prev.
fn step(lp: Loop, h: f64, x: &State, n_q: f64, n_v: f64) -> (State, f64) {
    let (e, v, zeta, chi, u_prev) = (x[0], x[1], x[2], x[3], x[4]);
    let (e_m, v_m) = (e + n_q, v + n_v);
    let (u, zeta, chi) = match lp {
        Loop::Momentum { lambda, k1, a, b } => {
            let tau_hat = zeta - a * v_m;
            let eta_hat = chi - b * v_m;
            let z2 = v_m + lambda * e_m;
            let u = -lambda * v_m - k1 * z2 + tau_hat;
            let r = u - tau_hat;
            (u, zeta + h * (eta_hat + a * r), chi + h * b * r)
        }
        Loop::Ctc { kd, kp } => (-kd * v_m - kp * e_m, 0.0, 0.0),
    };
    let next = State::from([e + h * v + h * h / 2.0 * u, v + h * u, zeta, chi, u]);
    (next, u - u_prev)
}

/// E[(Δu)²] and E[e²] in the stationary state, for white n_q and n_v of variances `var_q` and
/// `var_v`: the covariance P of the state iterated to its fixed point P = F P Fᵀ + G W Gᵀ.
fn stationary(lp: Loop, h: f64, var_q: f64, var_v: f64) -> (f64, f64) {
    let zero = State::zeros();
    // The recursion is linear: its matrices, column by column.
    let f = SMatrix::<f64, 5, 5>::from_columns(
        &(0..5)
            .map(|j| step(lp, h, &State::from_fn(|i, _| f64::from(i == j)), 0.0, 0.0).0)
            .collect::<Vec<_>>(),
    );
    let g = SMatrix::<f64, 5, 2>::from_columns(&[
        step(lp, h, &zero, 1.0, 0.0).0,
        step(lp, h, &zero, 0.0, 1.0).0,
    ]);
    let c = SMatrix::<f64, 1, 5>::from_fn(|_, j| {
        step(lp, h, &State::from_fn(|i, _| f64::from(i == j)), 0.0, 0.0).1
    });
    let d = SMatrix::<f64, 1, 2>::from([
        [step(lp, h, &zero, 1.0, 0.0).1],
        [step(lp, h, &zero, 0.0, 1.0).1],
    ]);
    let w = SMatrix::<f64, 2, 2>::from_diagonal(&SVector::<f64, 2>::from([var_q, var_v]));
    let mut p = SMatrix::<f64, 5, 5>::zeros();
    // The slowest mode decays as 1 − hλ = 0.98 per step: 20,000 steps leave e^{−400}.
    for _ in 0..20_000 {
        p = f * p * f.transpose() + g * w * g.transpose();
    }
    let increment = (c * p * c.transpose() + d * w * d.transpose())[(0, 0)];
    (increment, p[(0, 0)])
}

/// Per joint: (E[(Δu_j)²], E[e_j²]) of the loop `loop_of(j)` under the scenario's noise.
fn per_joint(noise: &NoiseSpec, h: f64, loop_of: impl Fn(usize) -> Loop) -> Vec<(f64, f64)> {
    (0..noise.q_std.len())
        .map(|j| {
            let var_q = noise.q_std[j].powi(2) + noise.q_resolution[j].powi(2) / 12.0;
            stationary(loop_of(j), h, var_q, noise.qd_std[j].powi(2))
        })
        .collect()
}

/// The diagonal of a gain matrix the model needs to be diagonal (CTC's K̄ = M0⁻¹ k1 M0 is
/// k1 I up to the round-off of a Cholesky solve, ~1e-15 of its entries).
fn diagonal(m: &DMatrix<f64>, what: &str) -> Vec<f64> {
    let off: f64 = (0..m.nrows())
        .flat_map(|i| (0..m.ncols()).filter(move |&j| j != i).map(move |j| (i, j)))
        .map(|(i, j)| m[(i, j)].abs())
        .fold(0.0, f64::max);
    assert!(off <= 1e-9 * m.amax(), "{what} is not diagonal: {m}");
    (0..m.nrows()).map(|i| m[(i, i)]).collect()
}

fn check(robot_name: &str, qd_max: Option<f64>, scenario: &str) {
    let robot = example(robot_name);
    let c = comparison(&robot, Structure::Momentum, qd_max);
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../examples/scenarios")
        .join(scenario);
    let text = fs::read_to_string(path).expect("the example scenario exists");
    let parsed = parse(&text, &robot).expect("parses");
    let noise = parsed.noise.clone().expect("the scenario has sensor noise");
    let h = c.period();
    let g = c.gains.momentum().expect("momentum gains");
    let lambda = diagonal(g.lambda(), "Λ");
    let (a, b) = (diagonal(g.a(), "A"), diagonal(g.b(), "B"));
    let matched = c.matched(&parsed).expect("matched");
    let (kd, kp) = (
        diagonal(&matched.ctc.kd, "Kd"),
        diagonal(&matched.ctc.kp, "Kp"),
    );
    let runs = outcomes(&c, &text);
    let settle = parsed.settle;
    let models = [
        (
            ControllerKind::Dob,
            per_joint(&noise, h, |j| Loop::Momentum {
                lambda: lambda[j],
                k1: g.k1(),
                a: a[j],
                b: b[j],
            }),
        ),
        (
            ControllerKind::DobStage1,
            per_joint(&noise, h, |j| Loop::Momentum {
                lambda: lambda[j],
                k1: g.k1(),
                a: a[j],
                b: 0.0,
            }),
        ),
        (
            ControllerKind::Ctc,
            per_joint(&noise, h, |j| Loop::Ctc {
                kd: kd[j],
                kp: kp[j],
            }),
        ),
    ];
    for (kind, joints) in &models {
        let outcome = runs.iter().find(|o| o.kind == *kind).expect("ran");
        let samples = &outcome.run.samples;
        // E‖Δτ‖² = Σ_j E[(Δu_j)²] ‖M_{:,j}(q)‖², averaged over the increments the metric counts.
        let weights: Vec<f64> = samples
            .windows(2)
            .filter(|pair| pair[1].t >= settle)
            .map(|pair| {
                let m = rbd::mass_matrix(&robot, &pair[1].q);
                (0..m.ncols())
                    .map(|j| joints[j].0 * m.column(j).norm_squared())
                    .sum::<f64>()
            })
            .collect();
        let predicted = (weights.iter().sum::<f64>() / weights.len() as f64).sqrt();
        let measured = outcome.summary.rms_torque_increment;
        let ratio = measured / predicted;
        assert!(
            (0.95..=1.05).contains(&ratio),
            "{scenario}, {kind:?}: torque noise {measured:e} vs the linear loop's {predicted:e} \
             (ratio {ratio})"
        );
    }
    let floor = models[0].1.iter().map(|j| j.1).sum::<f64>().sqrt();
    let measured = runs
        .iter()
        .find(|o| o.kind == ControllerKind::Dob)
        .expect("ran")
        .summary
        .rms_error;
    let ratio = measured / floor;
    assert!(
        (0.9..=1.1).contains(&ratio),
        "{scenario}: two-stage RMS error {measured:e} vs the noise floor {floor:e} (ratio {ratio})"
    );
}

#[test]
fn two_link_sine_with_noise() {
    check("planar_2link", None, "two_link_sine_noise.toml");
}

#[test]
fn scara_friction_with_noise() {
    check("scara", Some(2.0), "scara_friction_noise.toml");
}
