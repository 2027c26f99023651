//! The design record as the contract between design and firmware: a malformed record is one
//! sentence with exit status 2 from every command that reads it, and `dob generate` re-runs the
//! certificate of a record before its crate claims one, so a hand-edited record cannot give a
//! crate that claims a proof it does not have.

mod common;

use common::{assert_error, dob, root, scratch};
use serde_json::Value;
use std::path::Path;
use std::process::Output;

const TWO_LINK: &str = "examples/urdf/planar_2link.urdf";
const RECORD: &str = "generated/planar_2link/DESIGN.json";
const SCENARIO: &str = "examples/scenarios/two_link_sine.toml";

fn record() -> Value {
    serde_json::from_str(&std::fs::read_to_string(root().join(RECORD)).unwrap()).unwrap()
}

fn write(dir: &Path, name: &str, record: &Value) -> std::path::PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, serde_json::to_string_pretty(record).unwrap()).unwrap();
    path
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Every command that reads a record gives the same sentence for a bad one, and writes
/// nothing.
fn refused_by_every_command(dir: &Path, file: &Path, message: &str) {
    let f = file.to_str().unwrap();
    let out_dir = dir.join(format!(
        "{}-out",
        file.file_stem().unwrap().to_string_lossy()
    ));
    let o = out_dir.to_str().unwrap();
    for args in [
        vec!["certify", TWO_LINK, "--gains", f],
        vec!["generate", f, "-o", o],
        vec!["simulate", f, "--scenario", SCENARIO, "-o", o],
    ] {
        assert_error(&dob(&args), message);
        assert!(!out_dir.exists(), "{args:?} wrote {}", out_dir.display());
    }
}

/// Ragged and mis-sized gain rows, a mistyped gain, an unknown structure, a NaN bound and a
/// missing key: exit 2 naming the file and the key, from `certify --gains`, `generate` and
/// `simulate`.
#[test]
fn a_malformed_record_is_one_sentence_with_exit_2_from_every_command() {
    let dir = scratch("records-malformed");
    let mut ragged = record();
    ragged["gains"]["A"][1] = serde_json::json!([250.0]);
    let file = write(&dir, "ragged.json", &ragged);
    refused_by_every_command(
        &dir,
        &file,
        &format!(
            "{}: key 'gains.A': rows of lengths [2, 1] instead of 2 rows of 2 for a 2-joint robot",
            file.display()
        ),
    );

    let mut big = record();
    big["gains"]["Lambda"] =
        serde_json::json!([[20.0, 0.0, 0.0], [0.0, 20.0, 0.0], [0.0, 0.0, 20.0]]);
    let file = write(&dir, "big.json", &big);
    refused_by_every_command(
        &dir,
        &file,
        &format!(
            "{}: key 'gains.Lambda': rows of lengths [3, 3, 3] instead of 2 rows of 2 for a \
             2-joint robot",
            file.display()
        ),
    );

    let mut mistyped = record();
    mistyped["gains"]["k1"] = Value::from("fast");
    let file = write(&dir, "mistyped.json", &mistyped);
    refused_by_every_command(
        &dir,
        &file,
        &format!(
            "{}: not a design record (key 'gains.k1': invalid type: string \"fast\", expected \
             f64)",
            file.display()
        ),
    );

    let mut unknown = record();
    unknown["structure"] = Value::from("fast");
    let file = write(&dir, "unknown.json", &unknown);
    refused_by_every_command(
        &dir,
        &file,
        &format!(
            "{}: not a design record (key 'structure': unknown variant `fast`, expected one of \
             `paper`, `weighted`, `momentum`)",
            file.display()
        ),
    );

    let mut nan = record();
    nan["bounds"]["M_eig_max"]["certified"] = Value::from("nan");
    let file = write(&dir, "nan.json", &nan);
    refused_by_every_command(
        &dir,
        &file,
        &format!(
            "{}: not a design record (key 'bounds.M_eig_max.certified': NaN, where a bound is a \
             number or ±inf)",
            file.display()
        ),
    );

    let mut missing = record();
    missing["certificate"]
        .as_object_mut()
        .unwrap()
        .remove("holds");
    let file = write(&dir, "missing.json", &missing);
    refused_by_every_command(
        &dir,
        &file,
        &format!(
            "{}: not a design record (key 'certificate': missing field `holds`)",
            file.display()
        ),
    );
}

/// A record whose selection does not fit its URDF (a base link or a locked joint the file does
/// not have): the sentence names the record and its key, not a command-line flag the user
/// never gave, from `generate` and `simulate` (which load the robot the record names).
#[test]
fn a_record_whose_selection_does_not_fit_its_file_names_the_record() {
    let dir = scratch("records-selection");
    for (name, key, value, fault) in [
        (
            "base.json",
            "base",
            Value::from("nope"),
            "--base nope: no link is named 'nope'",
        ),
        (
            "lock.json",
            "locks",
            serde_json::json!(["elbow=0.5"]),
            "--lock elbow=0.5: no joint is named 'elbow'",
        ),
    ] {
        let mut edited = record();
        edited["robot"]["selection"][key] = value;
        let file = write(&dir, name, &edited);
        let message = format!(
            "{}: key 'robot.selection' does not fit {TWO_LINK}: {fault}",
            file.display()
        );
        let f = file.to_str().unwrap();
        let o = dir.join("out");
        let o = o.to_str().unwrap();
        for args in [
            vec!["generate", f, "-o", o],
            vec!["simulate", f, "--scenario", SCENARIO, "-o", o],
        ] {
            assert_error(&dob(&args), &message);
            assert!(!dir.join("out").exists(), "{args:?} wrote its output");
        }
    }
}

/// A record whose k1 was raised past §7's limit h·k1 < 2 but still claims the certificate, and
/// the honest record of those gains with its `holds` flipped to true: `generate` re-runs the
/// certificate, exits 1 naming the failed condition and writes nothing.
#[test]
fn generate_refuses_a_record_whose_gains_do_not_pass() {
    let dir = scratch("records-edited");
    let mut edited = record();
    edited["gains"]["k1"] = Value::from(2500.0);
    let file = write(&dir, "edited.json", &edited);
    let out_dir = dir.join("edited-crate");
    let out = dob(&[
        "generate",
        file.to_str().unwrap(),
        "-o",
        out_dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let why = stderr(&out);
    assert!(
        why.starts_with(&format!(
            "{}: the record claims a certificate that its gains do not pass, so nothing was \
             written: ",
            file.display()
        )) && why.contains("1 − h k1"),
        "{why}"
    );
    assert_eq!(why.lines().count(), 1, "{why}");
    assert!(!out_dir.exists());

    // The certificate of those gains as `dob certify` finds it, its verdict flipped.
    let out = dob(&[
        "certify",
        TWO_LINK,
        "--gains",
        file.to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let mut certificate: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(certificate["holds"], Value::from(false));
    certificate["holds"] = Value::from(true);
    let mut flipped = edited.clone();
    flipped["certificate"] = certificate;
    let file = write(&dir, "flipped.json", &flipped);
    let out_dir = dir.join("flipped-crate");
    let out = dob(&[
        "generate",
        file.to_str().unwrap(),
        "-o",
        out_dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).starts_with(&format!(
        "{}: the record claims a certificate that its gains do not pass",
        file.display()
    )));
    assert!(!out_dir.exists());
}

/// A record whose gains pass but whose certificate numbers were edited: the crate carries the
/// certificate `generate` recomputed, which is the one the design wrote, byte for byte.
#[test]
fn generate_writes_the_certificate_it_checked() {
    let dir = scratch("records-numbers");
    let mut edited = record();
    edited["certificate"]["decay_rate"] = Value::from(1e6);
    edited["certificate"]["conditions"][0]["margin"] = Value::from(1e6);
    let file = write(&dir, "numbers.json", &edited);
    let out_dir = dir.join("crate");
    let out = dob(&[
        "generate",
        file.to_str().unwrap(),
        "-o",
        out_dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let written: Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("DESIGN.json")).unwrap())
            .unwrap();
    assert_eq!(written["certificate"], record()["certificate"]);
    let readme = std::fs::read_to_string(out_dir.join("README.md")).unwrap();
    assert!(
        !readme.contains("1.000e6") && !readme.contains("1e6"),
        "{readme}"
    );
}

/// Gains near f64::MAX are finite, so they pass validation, and their one-step map is finite
/// too: the certificate evaluates it and fails naming the condition, in well under a second
/// (nalgebra's balancing looped forever on that map before it was brought to unit scale).
#[test]
fn gains_near_the_largest_number_fail_the_certificate() {
    let dir = scratch("records-huge");
    let file = dir.join("huge.toml");
    std::fs::write(
        &file,
        "structure = \"momentum\"\nrate_hz = 1000.0\ngamma = 0.14\nalpha = 1.0\nepsilon = 0.7\n\
         Lambda = 20.0\nk1 = 1e300\nA = 250.0\nB = 15625.0\n",
    )
    .unwrap();
    let out = dob(&["certify", TWO_LINK, "--gains", file.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let why = stderr(&out);
    assert!(
        why.starts_with(&format!(
            "{}: the certificate does not hold: ",
            file.display()
        )) && why.contains("ρ(one-step map) < 1 (1.0100e297"),
        "{why}"
    );
}
