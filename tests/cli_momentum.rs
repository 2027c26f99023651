//! The momentum structure (controller.md §6c) as a user runs it: designs that hold at the
//! robots' own URDF limits, `dob certify` of their records and of hand-written gains on both
//! sides of §7's limits, the rate flags, and the 7-DOF arm at its limits under Stribeck
//! friction, tracking ahead of the NDO and staying in R.

mod common;

use common::{assert_error, dob, root, scratch, stdout};
use serde_json::Value;
use std::path::Path;

fn json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).expect("written")).expect("JSON")
}

fn exit(out: &std::process::Output) -> Option<i32> {
    out.status.code()
}

/// Designs `urdf` with the momentum structure and no other flag, into `dir`.
fn design(urdf: &str, dir: &Path) -> (std::process::Output, std::path::PathBuf) {
    let record = dir.join("design.json");
    let out = dob(&[
        "design",
        urdf,
        "--structure",
        "momentum",
        "-o",
        record.to_str().expect("utf-8"),
    ]);
    (out, record)
}

#[test]
fn the_example_arms_hold_at_their_own_limits_and_certify() {
    let dir = scratch("momentum-examples");
    for urdf in [
        "examples/urdf/planar_2link.urdf",
        "examples/urdf/scara.urdf",
        "examples/urdf/panda_arm.urdf",
        "examples/urdf/puma560.urdf",
        "examples/urdf/gripper_mimic.urdf",
        "tests/data/real/ur5_robot.urdf",
        "tests/data/real/kinova.urdf",
        "tests/data/real/xarm7.urdf",
    ] {
        let (out, record) = design(urdf, &dir);
        stdout(&out);
        let r = json(&record);
        assert_eq!(r["structure"], "momentum", "{urdf}");
        assert_eq!(r["certificate"]["holds"], Value::Bool(true), "{urdf}");
        for key in ["Lambda", "k1", "A", "B", "gamma", "alpha", "epsilon"] {
            assert!(!r["gains"][key].is_null(), "{urdf}: gains.{key}");
        }
        let starts = &r["certificate"]["starts"];
        for key in [
            "position_error",
            "velocity_error",
            "disturbance",
            "disturbance_rate",
        ] {
            assert!(
                starts[key].as_f64().is_some_and(|x| x > 0.0),
                "{urdf}: {key}"
            );
        }
        let certify = dob(&["certify", urdf, "--gains", record.to_str().expect("utf-8")]);
        assert_eq!(exit(&certify), Some(0), "{urdf}: certify");
    }
}

/// The whole Allegro hand and the whole Baxter tree hold at their own limits and certify,
/// bounded subtree by subtree: the hand's certified Mm, and with it its scalar gains and the
/// position error and disturbance it covers, are those of its index finger designed alone
/// (the finger with the smallest λmin(M)); its MM, the thumb's, is larger than the finger's.
#[test]
fn the_whole_trees_hold_with_the_bounds_of_their_subtrees() {
    let dir = scratch("momentum-trees");
    let (out, record) = design("tests/data/real/allegro_left_hand.urdf", &dir);
    stdout(&out);
    let hand = json(&record);
    let finger_record = dir.join("finger.json");
    stdout(&dob(&[
        "design",
        "tests/data/real/allegro_left_hand.urdf",
        "--structure",
        "momentum",
        "--tip",
        "link_3.0_tip",
        "-o",
        finger_record.to_str().expect("utf-8"),
    ]));
    let finger = json(&finger_record);
    assert_eq!(hand["certificate"]["holds"], Value::Bool(true));
    let bound = |r: &Value, key: &str| r["bounds"][key]["certified"].as_f64().expect("a bound");
    assert_eq!(bound(&hand, "M_eig_min"), bound(&finger, "M_eig_min"));
    assert!(bound(&hand, "M_eig_max") > bound(&finger, "M_eig_max"));
    for key in ["k1", "gamma", "alpha", "epsilon"] {
        assert_eq!(hand["gains"][key], finger["gains"][key], "{key}");
    }
    for key in ["position_error", "disturbance", "disturbance_rate"] {
        let start = |r: &Value| r["certificate"]["starts"][key].clone();
        assert_eq!(start(&hand), start(&finger), "{key}");
    }
    let certify = |urdf: &str, record: &Path| {
        dob(&["certify", urdf, "--gains", record.to_str().expect("utf-8")])
    };
    let out = certify("tests/data/real/allegro_left_hand.urdf", &record);
    assert_eq!(
        exit(&out),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (out, record) = design("tests/data/real/baxter.urdf", &dir);
    stdout(&out);
    assert_eq!(json(&record)["certificate"]["holds"], Value::Bool(true));
    let out = certify("tests/data/real/baxter.urdf", &record);
    assert_eq!(
        exit(&out),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

const GAINS: &str = r#"structure = "momentum"
rate_hz = 1000.0
gamma = 0.14
alpha = 1.0
epsilon = 0.7
Lambda = 20.0
k1 = 250.0
A = RATE
B = RATE_SQUARED_OVER_4
"#;

/// Hand-written gains: h·a = 3 holds (the double pole at 1 − h a/2 = −0.5), h·a = 4 (a double
/// pole on the unit circle) fails the observer's exact map, exit 1 naming the condition.
#[test]
fn gains_outside_the_limits_of_section_7_fail_naming_the_condition() {
    let dir = scratch("momentum-limits");
    for (rate, holds) in [(3000.0, true), (4000.0, false)] {
        let file = dir.join(format!("gains-{rate}.toml"));
        std::fs::write(
            &file,
            GAINS
                .replace("RATE_SQUARED_OVER_4", &format!("{}", rate * rate / 4.0))
                .replace("RATE", &format!("{rate}")),
        )
        .expect("write");
        let out = dob(&[
            "certify",
            "examples/urdf/scara.urdf",
            "--gains",
            file.to_str().expect("utf-8"),
        ]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        if holds {
            assert_eq!(exit(&out), Some(0), "{stderr}");
        } else {
            assert_eq!(exit(&out), Some(1), "{stderr}");
            assert!(
                stderr.contains("ρ([[1 − h aᵢ, h], [−h bᵢ, 1]])"),
                "{stderr}"
            );
        }
    }
}

#[test]
fn a_momentum_gains_file_with_another_structures_keys_is_refused() {
    let dir = scratch("momentum-keys");
    let file = dir.join("gains.toml");
    std::fs::write(
        &file,
        GAINS
            .replace("RATE_SQUARED_OVER_4", "15625.0")
            .replace("RATE", "250.0")
            + "K1 = 3.0\n",
    )
    .expect("write");
    let out = dob(&[
        "certify",
        "examples/urdf/scara.urdf",
        "--gains",
        file.to_str().expect("utf-8"),
    ]);
    assert_error(
        &out,
        &format!(
            "{}: key 'K1' is not a gain of the momentum structure",
            file.display()
        ),
    );
}

#[test]
fn the_rate_flags_set_the_gains_and_bad_values_are_errors() {
    let dir = scratch("momentum-flags");
    let record = dir.join("design.json");
    let out = dob(&[
        "design",
        "examples/urdf/planar_2link.urdf",
        "--structure",
        "momentum",
        "--observer-rate",
        "100,200",
        "--velocity-rate",
        "80",
        "--position-rate",
        "10",
        "-o",
        record.to_str().expect("utf-8"),
    ]);
    stdout(&out);
    let g = &json(&record)["gains"];
    assert_eq!(g["A"], serde_json::json!([[100.0, 0.0], [0.0, 200.0]]));
    assert_eq!(g["B"], serde_json::json!([[2500.0, 0.0], [0.0, 10000.0]]));
    assert_eq!(g["k1"], serde_json::json!(80.0));
    assert_eq!(g["Lambda"], serde_json::json!([[10.0, 0.0], [0.0, 10.0]]));
    let bad = dob(&[
        "design",
        "examples/urdf/planar_2link.urdf",
        "--structure",
        "momentum",
        "--velocity-rate",
        "-3",
        "-o",
        record.to_str().expect("utf-8"),
    ]);
    assert_error(&bad, "--velocity-rate -3: expected a positive rate in s⁻¹");
}

/// The 7-DOF arm at its URDF limits under Stribeck friction on every joint
/// (`examples/scenarios/panda_arm_friction.toml`): the design's controller stays in R and its
/// RMS error is below the NDO's (matched to its observer rate).
#[test]
fn the_seven_joint_arm_under_friction_tracks_ahead_of_the_ndo() {
    let dir = scratch("momentum-friction");
    let out_dir = dir.join("out");
    let out = dob(&[
        "simulate",
        "examples/urdf/panda_arm.urdf",
        "--structure",
        "momentum",
        "--scenario",
        root()
            .join("examples/scenarios/panda_arm_friction.toml")
            .to_str()
            .expect("utf-8"),
        "-o",
        out_dir.to_str().expect("utf-8"),
    ]);
    stdout(&out);
    let summary = json(&out_dir.join("summary.json"));
    assert_eq!(summary["certificate_holds"], Value::Bool(true));
    let by_name = |name: &str| {
        summary["controllers"]
            .as_array()
            .expect("controllers")
            .iter()
            .find(|c| c["name"] == name)
            .unwrap_or_else(|| panic!("{name} ran"))
            .clone()
    };
    let (dob_run, ndo) = (by_name("dob"), by_name("ndo"));
    assert_eq!(dob_run["left_region"], Value::Bool(false));
    let rms = |c: &Value| c["rms_error"].as_f64().expect("a number");
    assert!(
        rms(&dob_run) < rms(&ndo),
        "dob {} against the NDO's {}",
        rms(&dob_run),
        rms(&ndo)
    );
}
