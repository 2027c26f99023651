//! The firmware example: the SCARA controller emitted by dob (`generated/scara`) running on a
//! Cortex-M4F (QEMU's `mps2-an386` board, semihosting output), and the link-time proof that
//! the emitted crates have no panic paths (README.md in this directory).
//!
//! Every binary of this package links this library, whose panic handler calls a function that
//! is defined nowhere: if any panic path survives optimisation in a release build, the linker
//! fails with that function's name. A binary that links is therefore free of panics, and so is
//! everything it calls. `src/bin/no_panic_*.rs` call the whole public API of one emitted crate
//! each ([`exercise_api!`]); the firmware (`src/main.rs`) proves the same for its own code.
#![no_std]

pub mod api;
pub mod closed_loop;
pub mod line;
pub mod stack;

/// Reached only through a panic path; the symbol it calls does not exist, so a binary with
/// such a path does not link (release builds; a debug build keeps its panic paths and fails).
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    extern "C" {
        #[link_name = "\n\nerror: a panic path survived in this release build (dob's emitted crates and the firmware must have none; see examples/firmware/README.md)\n"]
        fn a_panic_path_survived() -> !;
    }
    // SAFETY: never executed in a binary that links, since the symbol is undefined.
    unsafe { a_panic_path_survived() }
}
