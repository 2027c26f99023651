//! Every public item of an emitted crate's API (the contract every `dob generate` crate
//! keeps: the dynamics functions, `Gains::cast`, and `Controller` with `new`, `reset`, `step`,
//! `applied_torque`, `disturbance_estimate`, `fault_count`), called in f64 and f32 on opaque
//! inputs, so that the no-panic proof covers all of it for any input.

/// Calls the whole public API of the emitted crate `$krate` once in each precision, every input
/// behind `core::hint::black_box` (the optimiser may assume nothing about its value) and every
/// result fed to it (nothing is discarded as unused).
#[macro_export]
macro_rules! exercise_api {
    ($krate:ident) => {{
        use core::hint::black_box;
        use $krate::{
            coriolis_matrix, forward_dynamics, gravity, mass_matrix, reference_torque, Controller,
            Gains, Real, Reference, DOF, GAINS, JOINT_NAMES,
        };
        fn all<T: Real>(gains: Gains<T>) {
            let input = || black_box([T::from_f64(black_box(0.0)); DOF]);
            let (q, qd, qd_r, qdd_r, tau) = (input(), input(), input(), input(), input());
            black_box(mass_matrix(&q));
            black_box(coriolis_matrix(&q, &qd));
            black_box(gravity(&q));
            black_box(reference_torque(&q, &qd, &qd_r, &qdd_r));
            black_box(forward_dynamics(&q, &qd, &tau));
            let mut controller = Controller::new(gains, black_box(T::from_f64(1e-3)));
            controller.reset(&q, &qd);
            let reference = Reference {
                q: input(),
                qd: input(),
                qdd: input(),
            };
            black_box(controller.step(&q, &qd, &reference));
            black_box(controller.applied_torque(&tau));
            black_box(controller.disturbance_estimate());
            black_box(controller.fault_count());
        }
        black_box(JOINT_NAMES);
        all::<f64>(black_box(GAINS));
        all::<f32>(black_box(GAINS).cast::<f32>());
    }};
}

/// A complete `no_main` binary whose entry calls [`exercise_api!`] for `$krate` and exits QEMU
/// with success: one line per emitted crate in `src/bin/`.
#[macro_export]
macro_rules! no_panic_binary {
    ($krate:ident) => {
        #[cortex_m_rt::entry]
        fn main() -> ! {
            $crate::exercise_api!($krate);
            cortex_m_semihosting::debug::exit(cortex_m_semihosting::debug::EXIT_SUCCESS);
            loop {
                cortex_m::asm::wfi();
            }
        }
    };
}
