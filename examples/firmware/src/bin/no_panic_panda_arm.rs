//! The no-panic proof of `dob-panda-arm`: links only if its whole public API is panic-free.
#![no_std]
#![no_main]

use dob_firmware_example as _;

dob_firmware_example::no_panic_binary!(dob_panda_arm);
