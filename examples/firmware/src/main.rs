//! The firmware: the SCARA closed loop of [`closed_loop`] in f64 and then in f32, its torques
//! and disturbance estimates printed by semihosting every [`closed_loop::EVERY`] steps, then
//! the fault counts and the stack's high-water mark; QEMU exits with success when both runs
//! were fault-free and the stack stayed inside its region.
//!
//! The report, one line each (numbers as hexadecimal IEEE-754 bits, see [`line`]):
//!
//! ```text
//! dob-firmware dob-scara steps 3000 every 250
//! sample f64 <step> tau <bits>×DOF estimate <bits>×DOF
//! faults f64 <count>
//! … the same for f32 …
//! stack used <bytes> of <bytes>
//! ```
#![no_std]
#![no_main]

use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hio};
use dob_firmware_example::closed_loop::{self, Sample};
use dob_firmware_example::line::{Bits, Line};
use dob_firmware_example::stack;
use dob_scara::Real;

#[entry]
fn main() -> ! {
    let status = match hio::hstdout() {
        Ok(mut out) => report(&mut out),
        Err(()) => debug::EXIT_FAILURE,
    };
    debug::exit(status);
    // Semihosting's exit returns only without a host to exit to: sleep.
    loop {
        cortex_m::asm::wfi();
    }
}

/// Runs both precisions and prints the report; success when nothing went wrong.
fn report(out: &mut hio::HostStream) -> debug::ExitStatus {
    let mut print = |line: &mut Line| out.write_all(line.finish());
    let header = print(
        Line::new()
            .word("dob-firmware dob-scara steps")
            .number(closed_loop::STEPS)
            .word("every")
            .number(closed_loop::EVERY),
    );
    let faults = precision::<f64>(&mut print) + precision::<f32>(&mut print);
    let stack = stack::high_water();
    let footer = print(
        Line::new()
            .word("stack used")
            .number(stack.used)
            .word("of")
            .number(stack.size),
    );
    if header.is_ok() && footer.is_ok() && faults == 0 && stack.used < stack.size {
        debug::EXIT_SUCCESS
    } else {
        debug::EXIT_FAILURE
    }
}

/// The closed loop in precision T, its samples and fault count printed; returns the faults
/// (one more if a line could not be written).
fn precision<T: Real + Bits>(print: &mut impl FnMut(&mut Line) -> Result<(), ()>) -> u32 {
    let mut failed = false;
    let faults = closed_loop::run::<T>(|sample: Sample<T>| {
        let written = print(
            Line::new()
                .word("sample")
                .word(T::NAME)
                .number(sample.step)
                .word("tau")
                .bits(&sample.tau)
                .word("estimate")
                .bits(&sample.estimate),
        );
        failed |= written.is_err();
    });
    let written = print(Line::new().word("faults").word(T::NAME).number(faults));
    faults + u32::from(failed || written.is_err())
}
