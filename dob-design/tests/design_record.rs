//! The design record (architecture.md: its keys are a contract): it reads back as written,
//! non-finite numbers included, and it carries the contract's keys.

mod common;

use common::examples::example;
use common::real;
use dob_design::controller::Structure;
use dob_design::design::{design, DesignRecord, DesignSettings};
use serde_json::Value;

/// The default design of `robot`, as its record's text, with the searches run on `threads`
/// threads.
fn record_on_threads(robot: &dob_design::robot::Robot, threads: usize) -> String {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let settings = DesignSettings::default();
    let d = pool.install(|| design(robot, &settings, &|_| {}).expect("a design"));
    serde_json::to_string_pretty(&DesignRecord::new(robot, "0".repeat(64), &settings, &d)).unwrap()
}

/// Determinism (architecture.md): every parallel step (the forms of the whole robot and of
/// its subtrees, the floors and ceilings, the boxes of each search round, a box's velocity
/// vertices, the certificate's independent searches, the sampled-data states) gives the same
/// record on one thread as on three. A robot of one part, and a tree of independent subtrees
/// whose blocks are not mounted alike (so the effort check derives the whole's forms).
#[test]
fn a_record_is_the_same_on_any_number_of_threads() {
    for robot in [example("scara"), real("allegro_left_hand")] {
        assert_eq!(
            record_on_threads(&robot, 1),
            record_on_threads(&robot, 3),
            "{}",
            robot.name
        );
    }
}

fn two_link_record(structure: Structure) -> DesignRecord {
    let robot = example("planar_2link");
    let settings = DesignSettings {
        structure,
        ..DesignSettings::default()
    };
    let d = design(&robot, &settings, &|_| {}).expect("a design");
    DesignRecord::new(&robot, "0".repeat(64), &settings, &d)
}

#[test]
fn a_record_reads_back_as_written_non_finite_numbers_included() {
    let mut record = two_link_record(Structure::Momentum);
    record.bounds.Minv_dot_norm_max.certified = f64::INFINITY;
    record.certificate.conditions[0].margin = f64::NEG_INFINITY;
    record.certificate.r0 = f64::NAN;
    let text = serde_json::to_string_pretty(&record).unwrap();
    let back: DesignRecord = serde_json::from_str(&text).unwrap();
    assert_eq!(serde_json::to_string_pretty(&back).unwrap(), text);
    assert_eq!(back.bounds.Minv_dot_norm_max.certified, f64::INFINITY);
    assert_eq!(back.certificate.conditions[0].margin, f64::NEG_INFINITY);
    assert!(back.certificate.r0.is_nan());
    let v: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["bounds"]["Minv_dot_norm_max"]["certified"], "inf");
    assert_eq!(v["certificate"]["r0"], "nan");
}

/// The keys the contract fixes, with matrices as full n×n rows and null for continuous joints:
/// the default (momentum) structure's gains, and the weighted structure's.
#[test]
fn a_record_has_the_contract_keys() {
    let weighted = serde_json::to_value(two_link_record(Structure::Weighted)).unwrap();
    assert!(weighted["structure"] == "weighted");
    gain_keys(
        &weighted,
        &["Lambda", "K1", "L", "K2"],
        &["gamma", "alpha", "epsilon"],
    );
    let v = serde_json::to_value(two_link_record(Structure::Momentum)).unwrap();
    assert!(v["structure"] == "momentum" && v["rate_hz"] == 1000.0);
    gain_keys(
        &v,
        &["Lambda", "A", "B"],
        &["k1", "gamma", "alpha", "epsilon"],
    );
    for key in ["name", "sha256", "joints"] {
        assert!(v["robot"].get(key).is_some(), "robot.{key}");
    }
    for key in ["q_min", "q_max", "qd_max", "ref_qd_max", "ref_qdd_max"] {
        assert!(v["region"].get(key).is_some(), "region.{key}");
    }
    for key in [
        "M_eig_min",
        "M_eig_max",
        "C_norm_max",
        "Mdot_norm_max",
        "Minv_dot_norm_max",
    ] {
        let b = &weighted["bounds"][key];
        assert!(b["certified"].is_number(), "bounds.{key}");
        assert!(b["sampled"].is_number(), "bounds.{key}");
    }
    // The momentum certificate needs only the inertia's floor and ceiling (controller.md §6c).
    for key in ["M_eig_min", "M_eig_max"] {
        assert!(v["bounds"][key]["certified"].is_number(), "bounds.{key}");
    }
    for key in ["holds", "decay_rate", "r0", "conditions"] {
        assert!(v["certificate"].get(key).is_some(), "certificate.{key}");
    }
    for c in v["certificate"]["conditions"].as_array().unwrap() {
        for key in ["name", "value", "threshold", "margin", "holds"] {
            assert!(c.get(key).is_some(), "condition.{key}");
        }
    }
    assert!(v.get("solver").is_some() && v.get("versions").is_some());
}

/// The record's gains have exactly the `matrices` (2×2 row lists) and the `numbers`.
fn gain_keys(v: &Value, matrices: &[&str], numbers: &[&str]) {
    for key in matrices {
        let rows = v["gains"][key].as_array().expect("rows");
        assert_eq!(rows.len(), 2, "gains.{key}");
        assert!(rows
            .iter()
            .all(|r| r.as_array().is_some_and(|r| r.len() == 2)));
    }
    for key in numbers {
        assert!(v["gains"][key].is_number(), "gains.{key}");
    }
    let keys = v["gains"].as_object().expect("gains").len();
    assert_eq!(keys, matrices.len() + numbers.len(), "{}", v["gains"]);
}
