//! `dob design`, `dob certify` and `dob generate` as a user runs them: exit status 0 with a
//! design record, report and crate; 1 naming the failing condition when a certificate does not
//! hold or no gains exist; 2 with one sentence for bad input, and nothing written.

mod common;

use common::{assert_error, dob, root, scratch};
use serde_json::Value;
use std::path::Path;
use std::process::Output;

const TWO_LINK: &str = "examples/urdf/planar_2link.urdf";

fn json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn assert_exit(out: &Output, code: i32) {
    assert_eq!(
        out.status.code(),
        Some(code),
        "stdout: {}\nstderr: {}",
        String::from_utf8_lossy(&out.stdout),
        stderr(out)
    );
}

/// Every file under `dir`, relative, sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p.strip_prefix(dir).unwrap().display().to_string());
            }
        }
    }
    out.sort();
    out
}

fn design(dir: &Path, name: &str, extra: &[&str]) -> (Output, std::path::PathBuf) {
    let path = dir.join(name);
    let mut args = vec!["design", TWO_LINK, "-o", path.to_str().unwrap()];
    args.extend_from_slice(extra);
    (dob(&args), path)
}

/// The design record has the contract's keys, the report says what holds, the same inputs
/// give the same bytes, and `dob certify` of the record agrees with the design.
#[test]
fn a_design_is_certified_reported_deterministic_and_recertifiable() {
    let dir = scratch("design");
    let report = dir.join("REPORT.md");
    let (out, path) = design(&dir, "a.json", &["--report", report.to_str().unwrap()]);
    assert_exit(&out, 0);
    assert!(out.stdout.is_empty(), "the record goes to its file only");
    let line = stderr(&out);
    assert!(
        line.starts_with("planar_2link: the momentum certificate holds at 1000 Hz"),
        "{line}"
    );
    let record = json(&path);
    for key in [
        "robot",
        "structure",
        "rate_hz",
        "gain_form",
        "gravity",
        "region",
        "gains",
        "bounds",
        "certificate",
        "requirements",
        "effort",
    ] {
        assert!(record.get(key).is_some(), "the record has no '{key}'");
    }
    assert_eq!(record["certificate"]["holds"], true);
    assert_eq!(
        record["robot"]["joints"],
        serde_json::json!(["joint1", "joint2"])
    );
    let report = std::fs::read_to_string(&report).unwrap();
    assert!(report.contains("**The certificate holds.**"), "{report}");

    let (again, path_b) = design(&dir, "b.json", &[]);
    assert_exit(&again, 0);
    assert_eq!(
        std::fs::read(&path).unwrap(),
        std::fs::read(&path_b).unwrap(),
        "the same inputs gave different design records"
    );

    let out = dob(&[
        "certify",
        TWO_LINK,
        "--gains",
        path.to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert_exit(&out, 0);
    let certified: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(certified["holds"], true);
    assert_eq!(
        certified["conditions"], record["certificate"]["conditions"],
        "certify recomputed other conditions than the design's"
    );
}

/// The gains of a TOML file: "Lambda" a number, "K1" a diagonal, "L" rows.
fn gains_toml(l: &str) -> String {
    format!(
        "structure = \"weighted\"\nrate_hz = 1000.0\ngamma = 0.1\nalpha = 1.0\nepsilon = 0.01\n\
         Lambda = 5.0\nK1 = [20.0, 5.0]\nL = {l}\nK2 = [100.0, 25.0]\n"
    )
}

/// Hand-written gains with a good observer certify (exit 0); with an observer gain far below
/// ½ sup‖Ṁ‖ the certificate fails (exit 1), naming the observer LMI and printing the table,
/// whose r0 and decay rate are then said to prove nothing.
#[test]
fn hand_written_gains_certify_or_fail_naming_the_condition() {
    let dir = scratch("certify");
    let good = dir.join("good.toml");
    std::fs::write(&good, gains_toml("[[20.0, 0.0], [0.0, 5.0]]")).unwrap();
    let out = dob(&["certify", TWO_LINK, "--gains", good.to_str().unwrap()]);
    assert_exit(&out, 0);
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(table.contains("PASS") && !table.contains("FAIL"), "{table}");

    let weak = dir.join("weak.toml");
    std::fs::write(&weak, gains_toml("[[0.01, 0.0], [0.0, 0.01]]")).unwrap();
    let out = dob(&["certify", TWO_LINK, "--gains", weak.to_str().unwrap()]);
    assert_exit(&out, 1);
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(table.contains("FAIL"), "{table}");
    assert!(
        table.contains("The certificate DOES NOT HOLD, so its r0 = ")
            && table.contains("prove nothing.")
            && !table.contains("HOLDS."),
        "{table}"
    );
    let why = stderr(&out);
    assert!(
        why.starts_with(&format!(
            "{}: the certificate does not hold: ",
            weak.display()
        )) && why.contains("(6w) αL + ½Ṁ(q, q̇) ≻ 0 on R"),
        "{why}"
    );
    // Its sampled value fails too (the gain is far too small): no budget would prove it.
    assert!(why.contains("fails too, so no budget proves it"), "{why}");
    assert_eq!(why.lines().count(), 1, "{why}");
}

/// Bad gains files: one sentence naming the file and the key, exit 2, nothing on stdout.
#[test]
fn bad_gains_files_are_one_sentence_with_exit_2() {
    let dir = scratch("gains-errors");
    let file = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    let certify = |p: &Path| dob(&["certify", TWO_LINK, "--gains", p.to_str().unwrap()]);

    let p = file("short.toml", &gains_toml("[1.0, 2.0, 3.0]"));
    assert_error(
        &certify(&p),
        &format!(
            "{}: key 'L': 3 diagonal entries for a 2-joint robot",
            p.display()
        ),
    );
    let p = file("rows.toml", &gains_toml("[[1.0, 0.0], [0.0]]"));
    assert_error(
        &certify(&p),
        &format!(
            "{}: key 'L': rows of lengths [2, 1] instead of 2 rows of 2 for a 2-joint robot",
            p.display()
        ),
    );
    let p = file(
        "structure.toml",
        &gains_toml("1.0").replace("\"weighted\"", "\"fast\""),
    );
    assert_error(
        &certify(&p),
        &format!(
            "{}: key 'structure': 'fast' is none of 'momentum', 'weighted', 'paper'",
            p.display()
        ),
    );
    let p = file("indefinite.toml", &gains_toml("[[1.0, 2.0], [2.0, 1.0]]"));
    let out = certify(&p);
    assert_exit(&out, 2);
    let why = stderr(&out);
    assert!(
        why.starts_with(&format!("{}: the gains are invalid: ", p.display())) && why.contains('L'),
        "{why}"
    );
    let p = file(
        "missing.toml",
        &gains_toml("1.0").replace("K2 = [100.0, 25.0]\n", ""),
    );
    let out = certify(&p);
    assert_exit(&out, 2);
    let why = stderr(&out);
    assert!(
        why.starts_with(&p.display().to_string()) && why.contains("K2"),
        "{why}"
    );
    assert_eq!(why.lines().count(), 1, "{why}");
    let p = file("record.json", "{\"robot\": 1}");
    let out = certify(&p);
    assert_exit(&out, 2);
    assert!(stderr(&out).starts_with(&format!("{}: not a design record", p.display())));
}

/// Bad design flags: one sentence, exit 2, and no record written.
#[test]
fn bad_design_flags_are_one_sentence_with_exit_2_and_write_nothing() {
    let dir = scratch("design-errors");
    let cases: [(&[&str], String); 6] = [
        (
            &["--qd-max", "1,2,3"],
            format!(
                "{TWO_LINK}: --qd-max lists 3 speeds but the robot has 2 joints (joint1, joint2)"
            ),
        ),
        (
            &["--qd-max", "-1"],
            format!("{TWO_LINK}: --qd-max -1 is not a positive finite speed"),
        ),
        (
            &["--rate", "0"],
            "--rate 0: expected a positive rate in Hz".to_string(),
        ),
        (
            &["--budget", "-1"],
            "--budget -1: expected a positive whole number of boxes".to_string(),
        ),
        (
            &["--ref-q-margin", "0.5"],
            format!(
                "{TWO_LINK}: --ref-q-margin 0.5 is not a fraction of each joint's range in [0, 0.5)"
            ),
        ),
        (
            &["--gravity", "0,0"],
            "--gravity '0,0': expected three finite numbers X,Y,Z".to_string(),
        ),
    ];
    for (flags, message) in cases {
        let (out, path) = design(&dir, "never.json", flags);
        assert_error(&out, &message);
        assert!(!path.exists(), "{flags:?} left a record behind");
    }
}

/// A continuous joint without a `<limit>` has no speed limit and needs --qd-max: the error
/// names the joint and the flag.
#[test]
fn a_joint_without_a_speed_limit_is_named() {
    let dir = scratch("no-speed");
    let urdf = dir.join("slow.urdf");
    let text = std::fs::read_to_string(root().join(TWO_LINK))
        .unwrap()
        .replacen("type=\"revolute\"", "type=\"continuous\"", 1)
        .replacen(
            "<limit lower=\"-3.141592653589793\" upper=\"3.141592653589793\" velocity=\"3\" effort=\"50\"/>",
            "",
            1,
        );
    std::fs::write(&urdf, text).unwrap();
    let record = dir.join("never.json");
    let out = dob(&[
        "design",
        urdf.to_str().unwrap(),
        "-o",
        record.to_str().unwrap(),
    ]);
    assert_exit(&out, 2);
    let why = stderr(&out);
    assert!(
        why.starts_with(&urdf.display().to_string())
            && why.contains("'joint1'")
            && why.contains("--qd-max"),
        "{why}"
    );
    assert!(!record.exists());
}

/// The paper structure on the SCARA at 1 kHz needs an observer thousands of times too fast
/// (controller.md §6b): no gains, exit 1, and the sentence says what would help.
#[test]
fn an_infeasible_design_exits_1_with_what_would_help() {
    let dir = scratch("infeasible");
    let record = dir.join("never.json");
    let out = dob(&[
        "design",
        "examples/urdf/scara.urdf",
        "--structure",
        "paper",
        "--qd-max",
        "2",
        "-o",
        record.to_str().unwrap(),
    ]);
    assert_exit(&out, 1);
    let why = stderr(&out);
    assert!(
        why.starts_with("examples/urdf/scara.urdf: no gains of the paper structure: ")
            && why.contains("--rate")
            && why.contains("--structure weighted"),
        "{why}"
    );
    assert!(!record.exists());
}

/// `dob generate` from a URDF writes the whole crate, refuses a directory that is not empty
/// (leaving it as it was), and replaces it with --force; from the crate's own record it gives
/// the same bytes.
#[test]
fn generate_writes_a_crate_and_refuses_to_overwrite() {
    let dir = scratch("generate");
    let out_dir = dir.join("crate");
    let out = dob(&["generate", TWO_LINK, "-o", out_dir.to_str().unwrap()]);
    assert_exit(&out, 0);
    let files = listing(&out_dir);
    for f in [
        "Cargo.toml",
        "DESIGN.json",
        "README.md",
        "REPORT.md",
        "src/lib.rs",
    ] {
        assert!(files.contains(&f.to_string()), "no {f} in {files:?}");
    }
    let lib = std::fs::read(out_dir.join("src/lib.rs")).unwrap();

    let out = dob(&["generate", TWO_LINK, "-o", out_dir.to_str().unwrap()]);
    assert_error(
        &out,
        &format!(
            "{}: the directory is not empty (pass --force to replace it)",
            out_dir.display()
        ),
    );
    assert_eq!(listing(&out_dir), files);

    let record = out_dir.join("DESIGN.json");
    let again = dir.join("again");
    let out = dob(&[
        "generate",
        record.to_str().unwrap(),
        "-o",
        again.to_str().unwrap(),
    ]);
    assert_exit(&out, 0);
    assert_eq!(std::fs::read(again.join("src/lib.rs")).unwrap(), lib);

    std::fs::write(out_dir.join("stale.txt"), "old").unwrap();
    let out = dob(&[
        "generate",
        TWO_LINK,
        "-o",
        out_dir.to_str().unwrap(),
        "--force",
    ]);
    assert_exit(&out, 0);
    assert_eq!(listing(&out_dir), files, "--force keeps stale files");

    let out = dob(&[
        "generate",
        TWO_LINK,
        "-o",
        dir.join("x").to_str().unwrap(),
        "--name",
        "9lives",
    ]);
    assert_error(
        &out,
        "--name '9lives': a crate name is ASCII letters, digits, '-' and '_', starting with a letter",
    );
}

/// `--stats`: every step of the design in order with its seconds, and their total (the
/// momentum gains after the certified bounds, since they are sized with the certified Mm).
#[test]
fn design_stats_time_every_step() {
    let dir = scratch("design-stats");
    let (out, _) = design(&dir, "stats", &["--stats"]);
    assert_exit(&out, 0);
    let text = String::from_utf8(out.stdout).unwrap();
    let rows: Vec<(String, f64)> = text
        .lines()
        .skip(1)
        .map(|l| {
            let (step, seconds) = l.rsplit_once(' ').expect("a step and its seconds");
            (step.trim().to_string(), seconds.parse().expect("seconds"))
        })
        .collect();
    let steps: Vec<&str> = rows.iter().map(|(s, _)| s.as_str()).collect();
    assert_eq!(
        steps,
        [
            "closed forms",
            "sampled estimates",
            "certified bounds",
            "gain synthesis",
            "certificate",
            "total"
        ]
    );
    assert!(rows.iter().all(|(_, s)| s.is_finite() && *s >= 0.0));
}

/// `dob generate --structure momentum` writes the momentum crate (controller.md §6c, §7): the
/// gains of (2m), (4m), the dynamics functions p and Cᵀq̇, no L or K2; its record regenerates the
/// same bytes, and a record whose gains are not of its structure is refused.
#[test]
fn generate_writes_a_momentum_crate() {
    let dir = scratch("generate-momentum");
    let out_dir = dir.join("crate");
    let out = dob(&[
        "generate",
        TWO_LINK,
        "--structure",
        "momentum",
        "-o",
        out_dir.to_str().unwrap(),
    ]);
    assert_exit(&out, 0);
    let lib = std::fs::read_to_string(out_dir.join("src/lib.rs")).unwrap();
    for item in [
        "pub fn momentum<T: Real>",
        "pub fn coriolis_transpose<T: Real>",
        "pub lambda: [T; DOF],",
        "pub k1: T,",
        "pub a: [T; DOF],",
        "pub b: [T; DOF],",
        "pub fn applied_torque(",
        "(2m)",
        "(4m)",
    ] {
        assert!(lib.contains(item), "no {item} in the momentum crate");
    }
    for absent in [
        "pub l:",
        "pub k2:",
        "pub enum Structure",
        "fn model_acceleration",
    ] {
        assert!(!lib.contains(absent), "{absent} in the momentum crate");
    }
    let readme = std::fs::read_to_string(out_dir.join("README.md")).unwrap();
    assert!(
        readme.contains("(2m)") && readme.contains("(4m)"),
        "{readme}"
    );
    assert!(!readme.contains("two-stage disturbance observer (momentum"));

    let record = out_dir.join("DESIGN.json");
    let again = dir.join("again");
    let out = dob(&[
        "generate",
        record.to_str().unwrap(),
        "-o",
        again.to_str().unwrap(),
    ]);
    assert_exit(&out, 0);
    assert_eq!(
        std::fs::read_to_string(again.join("src/lib.rs")).unwrap(),
        lib
    );

    let mut mismatched = json(&record);
    mismatched["structure"] = Value::from("weighted");
    let bad = dir.join("mismatched.json");
    std::fs::write(&bad, serde_json::to_string_pretty(&mismatched).unwrap()).unwrap();
    let out = dob(&[
        "generate",
        bad.to_str().unwrap(),
        "-o",
        dir.join("bad").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(!dir.join("bad").exists());
}
