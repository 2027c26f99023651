//! `dob model` as a user runs it: the summary, the closed-form listings, `--stats`, `--eval`
//! on selected chains, and bad input (one sentence on stderr, exit status 2, nothing written).

mod common;

use common::{assert_error, dob, dob_in, root, scratch, stdout};
use serde_json::Value;
use std::path::Path;

#[test]
fn every_broken_urdf_gets_its_sentence_exit_2_and_no_output_file() {
    let corpus = root().join("tests/urdf_errors");
    let mut names: Vec<String> = std::fs::read_dir(&corpus)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".urdf"))
        .collect();
    names.sort();
    assert!(names.len() >= 25);
    let out_dir = scratch("errors");
    for name in &names {
        let expected =
            std::fs::read_to_string(corpus.join(name.replace(".urdf", ".expected"))).unwrap();
        let target = out_dir.join("summary.json");
        let out = dob_in(
            &corpus,
            &[
                "model",
                name,
                "--format",
                "json",
                "-o",
                target.to_str().unwrap(),
            ],
        );
        assert_error(&out, expected.trim_end());
        assert!(!target.exists(), "{name}: an output file was written");
    }
}

#[test]
fn bad_options_and_states_files_are_one_sentence_with_exit_2() {
    let scara = "examples/urdf/scara.urdf";
    assert_error(
        &dob(&["model", scara, "--gravity", "0,-9.81"]),
        "--gravity '0,-9.81': expected three finite numbers X,Y,Z",
    );
    assert_error(
        &dob(&["model", scara, "--lock", "joint2"]),
        "--lock 'joint2': expected JOINT=VALUE with a finite VALUE in rad or m",
    );
    let dir = scratch("states");
    let states = dir.join("short.json");
    std::fs::write(
        &states,
        r#"{"states": [{"q": [0, 0, 0, 0], "qd": [0, 0, 0]}]}"#,
    )
    .unwrap();
    assert_error(
        &dob(&["model", scara, "--eval", states.to_str().unwrap()]),
        &format!(
            "{}: state 0: 'qd' has 3 entries but the robot has 4 joints",
            states.display()
        ),
    );
    let missing = dir.join("missing.json");
    let out = dob(&["model", scara, "--eval", missing.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.starts_with(&format!(
        "{}: cannot read the states file",
        missing.display()
    )));
    assert_eq!(stderr.lines().count(), 1);
}

#[test]
fn summary_lists_joints_in_order_with_limits_and_mass() {
    let text = stdout(&dob(&["model", "examples/urdf/scara.urdf"]));
    assert!(text
        .starts_with("robot 'scara': 4 joints, base link 'base_link', moving mass 33.000000 kg"));
    let joints: Vec<&str> = text
        .lines()
        .skip(2)
        .map(|l| l.split_whitespace().nth(1).unwrap())
        .collect();
    assert_eq!(joints, ["joint1", "joint2", "joint3", "joint4"]);
    let json: Value = serde_json::from_str(&stdout(&dob(&[
        "model",
        "examples/urdf/gripper_mimic.urdf",
        "--format",
        "json",
    ])))
    .unwrap();
    assert!(!json["mimic"].as_array().unwrap().is_empty());
    assert_eq!(json["joints"].as_array().unwrap().len(), 4);
}

#[test]
fn stats_json_has_the_documented_shape() {
    let json: Value = serde_json::from_str(&stdout(&dob(&[
        "model",
        "examples/urdf/panda_arm.urdf",
        "--stats",
        "--format",
        "json",
    ])))
    .unwrap();
    let object = json.as_object().unwrap();
    assert_eq!(object.len(), 2);
    // A duration, reported as measured: its value is the machine's, not the test's to pin.
    let seconds = json["derive_seconds"].as_f64().unwrap();
    assert!(seconds.is_finite() && seconds >= 0.0, "{seconds}");
    let ops = json["ops"].as_object().unwrap();
    let keys: Vec<&String> = ops.keys().collect();
    assert_eq!(keys.len(), 7);
    for quantity in [
        "M",
        "C",
        "G",
        "tau_ref",
        "accel",
        "momentum",
        "coriolis_transpose",
    ] {
        let c = &ops[quantity];
        let field = |k: &str| c[k].as_u64().unwrap();
        assert_eq!(c.as_object().unwrap().len(), 5, "{quantity}: {c}");
        for kind in ["add", "mul", "div", "trig", "total"] {
            assert!(c[kind].is_u64(), "{quantity}: {kind} is no count: {c}");
        }
        assert!(field("total") > 0, "{quantity}: {c}");
        // Sine and cosine once per joint at most (architecture.md): the 7 joints' 14.
        assert!(field("trig") <= 14, "{quantity}: {c}");
    }
}

#[test]
fn closed_forms_print_as_text_and_latex() {
    let text = stdout(&dob(&[
        "model",
        "examples/urdf/scara.urdf",
        "--format",
        "text",
    ]));
    assert!(text.contains("M[3][3] = 6\n"), "{text}");
    assert!(
        text.contains("M[1][1] = 8.26055 + 4.800000000000001*c2\n"),
        "{text}"
    );
    assert!(text.contains("tau_ref[4] = "));
    let latex = stdout(&dob(&[
        "model",
        "examples/urdf/scara.urdf",
        "--format",
        "latex",
    ]));
    assert!(latex.contains("M_{1,1}"), "{latex}");
}

/// Runs `--eval` with both paths on the same states and returns the two outputs.
fn eval_both(args: &[&str], states: &Path) -> (Value, Value) {
    let run = |path: &str| -> Value {
        let mut all: Vec<&str> = vec!["model"];
        all.extend_from_slice(args);
        all.extend_from_slice(&["--eval", states.to_str().unwrap(), "--path", path]);
        serde_json::from_str(&stdout(&dob(&all))).unwrap()
    };
    (run("symbolic"), run("numeric"))
}

fn numbers(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(items) => items.iter().flat_map(numbers).collect(),
        Value::Number(x) => vec![x.as_f64().unwrap()],
        other => panic!("not numbers: {other}"),
    }
}

#[test]
fn selected_and_locked_chains_agree_between_the_two_paths() {
    let dir = scratch("selection");
    let states = dir.join("states.json");
    std::fs::write(
        &states,
        r#"{"states": [{"q": [0.1, -0.4, 0.3, -1.9, 0.2, 1.1], "qd": [0.5, -0.3, 0.8, 0.1, -0.7, 0.4], "qdd": [1, 2, -1, 0.5, 0.3, -2]}]}"#,
    )
    .unwrap();
    let (symbolic, numeric) = eval_both(
        &[
            "tests/data/real/panda.urdf",
            "--tip",
            "panda_hand",
            "--lock",
            "panda_joint7=0.3",
            "--gravity",
            "0.5,0,-9.7",
        ],
        &states,
    );
    assert_eq!(symbolic["joints"].as_array().unwrap().len(), 6);
    assert_eq!(symbolic["joints"], numeric["joints"]);
    assert_eq!(symbolic["gravity"], serde_json::json!([0.5, 0.0, -9.7]));
    for quantity in ["M", "C", "G", "tau"] {
        let a = numbers(&symbolic["states"][0][quantity]);
        let b = numbers(&numeric["states"][0][quantity]);
        let scale = b.iter().fold(1e-9f64, |m, x| m.max(x.abs()));
        for (x, y) in a.iter().zip(&b) {
            assert!(
                (x - y).abs() <= 1e-9 * y.abs().max(1e-6 * scale),
                "{quantity}: {x} vs {y}"
            );
        }
    }
}

#[test]
fn eval_to_a_file_writes_what_stdout_would_show() {
    let dir = scratch("output");
    let states = dir.join("states.json");
    std::fs::write(&states, r#"{"states": [{"q": [0.3, -0.2], "qd": [1, 2]}]}"#).unwrap();
    let target = dir.join("out.json");
    let urdf = "examples/urdf/planar_2link.urdf";
    let printed = stdout(&dob(&["model", urdf, "--eval", states.to_str().unwrap()]));
    let out = dob(&[
        "model",
        urdf,
        "--eval",
        states.to_str().unwrap(),
        "-o",
        target.to_str().unwrap(),
    ]);
    assert!(stdout(&out).is_empty());
    assert_eq!(std::fs::read_to_string(&target).unwrap(), printed);
    let json: Value = serde_json::from_str(&printed).unwrap();
    assert!(json["states"][0].get("tau").is_none(), "no qdd, no tau");
}
