//! The same URDF and flags give a byte-identical design record on every machine: the record of
//! the 2-link arm (the default, momentum structure) and of the SCARA (the weighted structure,
//! whose synthesis solves semidefinite programmes) against a pinned SHA-256, and the same bytes whatever the
//! number of threads the searches run on. The pins hold for the default build, whose
//! semidefinite programmes run on dob's pure-Rust LAPACK; the `openblas` feature hands them to
//! the system OpenBLAS, whose kernels depend on the CPU, so this test is not built with it.
#![cfg(not(feature = "openblas"))]

mod common;

use common::{root, scratch, stdout};
use sha2::{Digest, Sha256};
use std::process::Command;

/// Runs `dob design URDF FLAGS -o DIR/design.json` with `threads` rayon threads (all cores when
/// `None`) and returns the record's bytes.
fn record(urdf: &str, flags: &[&str], threads: Option<usize>, dir: &str) -> Vec<u8> {
    let out_dir = scratch(dir);
    let path = out_dir.join("design.json");
    let mut command = Command::new(env!("CARGO_BIN_EXE_dob"));
    command
        .current_dir(root())
        .args(["design", urdf])
        .args(flags)
        .arg("-o")
        .arg(&path);
    if let Some(n) = threads {
        command.env("RAYON_NUM_THREADS", n.to_string());
    }
    stdout(&command.output().expect("dob runs"));
    std::fs::read(&path).expect("the record was written")
}

fn sha256(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

#[test]
fn the_two_link_record_has_its_pinned_hash_on_one_thread_and_on_all() {
    let flags: [&str; 0] = [];
    let one = record(
        "examples/urdf/planar_2link.urdf",
        &flags,
        Some(1),
        "bytes-2link-1",
    );
    let all = record(
        "examples/urdf/planar_2link.urdf",
        &flags,
        None,
        "bytes-2link-n",
    );
    assert_eq!(one, all, "the thread count changed the record");
    // The momentum record carries the certified effort bounds and the sampling-remainder
    // section, both from searches limited by counts of boxes: the pin covers them too.
    assert_eq!(
        sha256(&one),
        "ea9a974ddb2c626143c4661a97d6eedbc57fb3bc8b05a9bcedc1ed8e474e991b"
    );
}

#[test]
fn the_scara_record_has_its_pinned_hash_on_one_thread_and_on_all() {
    let flags = ["--qd-max", "2", "--structure", "weighted"];
    let one = record("examples/urdf/scara.urdf", &flags, Some(1), "bytes-scara-1");
    let all = record("examples/urdf/scara.urdf", &flags, None, "bytes-scara-n");
    assert_eq!(one, all, "the thread count changed the record");
    assert_eq!(
        sha256(&one),
        "f194f40c8de18ce5061f7cb397b2de0363183e2ba0b8668a75a5945ffc80bb3d"
    );
}
