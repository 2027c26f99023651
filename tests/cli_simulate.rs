//! `dob simulate` as a user runs it: the files it writes (trajectories, summaries, plots) from a
//! design record and from a URDF with design flags, their contract, and bad scenario files (one
//! sentence naming the key and the line, exit status 2, no output directory).

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn dob(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dob"))
        .current_dir(root())
        .args(args)
        .output()
        .expect("dob runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("dob-sim-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch directory");
    dir
}

fn succeeded(out: &Output) {
    assert!(
        out.status.success(),
        "dob failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The design record of the 2-link arm (its certificate holds), written into `dir`.
fn two_link_record(dir: &Path) -> PathBuf {
    let record = dir.join("design.json");
    let out = dob(&[
        "design",
        "examples/urdf/planar_2link.urdf",
        "-o",
        record.to_str().expect("utf-8 path"),
    ]);
    succeeded(&out);
    record
}

const SCENARIO: &str = r#"duration = 2.0
settle = 0.5
controllers = ["dob", "ctc", "exosystem"]
[reference]
kind = "sine"
amplitude = [0.5, 0.4]
omega = [1.0, 1.5]
offset = [0.2, 0.3]
[[disturbance]]
kind = "sine"
joint = 2
amplitude = 0.5
omega = 2.0
phase = 1.0
"#;

fn simulate(input: &Path, scenario: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "simulate",
        input.to_str().expect("utf-8"),
        "--scenario",
        scenario.to_str().expect("utf-8"),
        "-o",
        out.to_str().expect("utf-8"),
    ];
    args.extend_from_slice(extra);
    dob(&args)
}

/// The CSV's rows as numbers (empty cells as `None`), after its header.
fn csv_rows(text: &str) -> (Vec<String>, Vec<Vec<Option<f64>>>) {
    let mut lines = text.lines();
    let header = lines
        .next()
        .expect("a header")
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|c| c.parse().ok()).collect())
        .collect();
    (header, rows)
}

#[test]
fn a_record_gives_the_documented_files() {
    let dir = scratch("record");
    let record = two_link_record(&dir);
    let scenario = dir.join("scenario.toml");
    std::fs::write(&scenario, SCENARIO).expect("write");
    let out_dir = dir.join("out");
    succeeded(&simulate(&record, &scenario, &out_dir, &[]));

    let summary: Value = serde_json::from_str(
        &std::fs::read_to_string(out_dir.join("summary.json")).expect("summary.json"),
    )
    .expect("JSON");
    let controllers = summary["controllers"].as_array().expect("controllers");
    let names: Vec<&str> = controllers
        .iter()
        .map(|c| c["name"].as_str().expect("name"))
        .collect();
    assert_eq!(names, ["dob", "ctc", "exosystem"]);
    for c in controllers {
        for key in [
            "name",
            "rms_error",
            "max_error",
            "final_error",
            "rms_estimation_error",
            "rms_torque_increment",
            "peak_torque",
            "saturated_fraction",
            "left_region",
        ] {
            assert!(c.get(key).is_some(), "{} lacks {key}", c["name"]);
        }
        assert_eq!(c["peak_torque"].as_array().expect("list").len(), 2);
        assert_eq!(c["left_region"], Value::Bool(false));
    }
    assert!(
        controllers[1]["rms_estimation_error"].is_null(),
        "CTC has no estimate"
    );

    let expected_header: Vec<String> = std::iter::once("t".to_string())
        .chain(
            ["q", "q_ref", "qd", "tau", "tau_d", "tau_d_hat"]
                .iter()
                .flat_map(|name| (1..=2).map(move |i| format!("{name}_{i}"))),
        )
        .collect();
    for (index, name) in names.iter().enumerate() {
        let text = std::fs::read_to_string(out_dir.join(format!("trajectory_{name}.csv")))
            .expect("trajectory");
        let (header, rows) = csv_rows(&text);
        assert_eq!(header, expected_header);
        // 2 s at the design's 1 kHz: samples at t = 0, 1 ms, …, 1.999 s.
        assert_eq!(rows.len(), 2000, "{name}");
        assert!(rows.iter().all(|r| r.len() == header.len()));
        // The summary's RMS error, recomputed from the CSV (t ≥ settle = 0.5 s).
        let settled: Vec<f64> = rows
            .iter()
            .filter(|r| r[0].expect("t") >= 0.5)
            .map(|r| {
                (1..=2)
                    .map(|j| (r[j].expect("q") - r[2 + j].expect("q_ref")).powi(2))
                    .sum::<f64>()
            })
            .collect();
        let rms = (settled.iter().sum::<f64>() / settled.len() as f64).sqrt();
        let reported = controllers[index]["rms_error"].as_f64().expect("number");
        assert!(
            (rms - reported).abs() <= 1e-12 * reported.max(1e-300) + 1e-15,
            "{name}: CSV gives {rms:e}, summary {reported:e}"
        );
        // The torque noise, recomputed from the CSV's tau columns: RMS of ‖τ_k − τ_k−1‖ over
        // the samples with t ≥ settle.
        let increments: Vec<f64> = rows
            .windows(2)
            .filter(|pair| pair[1][0].expect("t") >= 0.5)
            .map(|pair| {
                (7..=8)
                    .map(|j| (pair[1][j].expect("tau") - pair[0][j].expect("tau")).powi(2))
                    .sum::<f64>()
            })
            .collect();
        let rms = (increments.iter().sum::<f64>() / increments.len() as f64).sqrt();
        let reported = controllers[index]["rms_torque_increment"]
            .as_f64()
            .expect("number");
        assert!(
            (rms - reported).abs() <= 1e-12 * reported.max(1e-300) + 1e-15,
            "{name}: CSV gives a torque increment of {rms:e}, summary {reported:e}"
        );
        let estimate_empty = rows.iter().all(|r| r[11].is_none() && r[12].is_none());
        assert_eq!(estimate_empty, *name == "ctc", "{name}: tau_d_hat columns");
    }

    for plot in [
        "tracking_error",
        "disturbance",
        "estimation_error",
        "torque",
    ] {
        let png = std::fs::read(out_dir.join(format!("{plot}.png"))).expect("png");
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{plot}.png is a PNG");
        let svg = std::fs::read_to_string(out_dir.join(format!("{plot}.svg"))).expect("svg");
        assert!(svg.contains("<svg"), "{plot}.svg is an SVG");
    }
    let markdown = std::fs::read_to_string(out_dir.join("summary.md")).expect("summary.md");
    for name in names {
        assert!(
            markdown.contains(&format!("| {name} |")),
            "{name} in summary.md"
        );
    }
}

#[test]
fn a_urdf_is_designed_first_with_the_design_flags() {
    let dir = scratch("urdf");
    let scenario = dir.join("scenario.toml");
    std::fs::write(
        &scenario,
        SCENARIO.replace("duration = 2.0", "duration = 1.0"),
    )
    .expect("write");
    let out_dir = dir.join("out");
    let urdf = root().join("examples/urdf/planar_2link.urdf");
    succeeded(&simulate(&urdf, &scenario, &out_dir, &["--rate", "500"]));
    let summary: Value = serde_json::from_str(
        &std::fs::read_to_string(out_dir.join("summary.json")).expect("summary.json"),
    )
    .expect("JSON");
    assert_eq!(summary["rate_hz"], Value::from(500.0));
    let text = std::fs::read_to_string(out_dir.join("trajectory_dob.csv")).expect("csv");
    // 1 s at 500 Hz.
    assert_eq!(csv_rows(&text).1.len(), 500);
}

/// Each broken scenario and the sentence it must produce (after "FILE: ").
const BAD: &[(&str, &str)] = &[
    (
        "duration = 1.0\nsetle = 0.5\n[reference]\nkind = \"hold\"\ntarget = [0.1, 0.2]\n",
        "line 2, key `setle`: unknown field `setle`, expected one of `duration`, `settle`, \
         `controllers`, `substeps`, `reference`, `initial`, `disturbance`, `plant`, `noise`, \
         `exosystem`",
    ),
    (
        "duration = 1.0\n[reference]\nkind = \"hold\"\ntarget = [0.1, 0.2, 0.3]\n",
        "line 4, key `reference.target`: has 3 entries, but the robot has 2 joints (joint1, joint2)",
    ),
    (
        "duration = -1.0\n[reference]\nkind = \"hold\"\ntarget = [0.1, 0.2]\n",
        "line 1, key `duration`: must be positive, got -1",
    ),
    (
        "[reference]\nkind = \"hold\"\ntarget = [0.1, 0.2]\n",
        "line 1, key `duration`: is missing",
    ),
    (
        "duration = 1.0\ncontrollers = [\"dob\", \"pid\"]\n[reference]\nkind = \"hold\"\ntarget = [0, 0]\n",
        "line 2, key `controllers`: unknown variant `pid`, expected one of `dob`, `dob-stage1`, \
         `ctc`, `ndo`, `exosystem`",
    ),
    (
        "duration = 1.0\n[reference]\nkind = \"hold\"\ntarget = [0, 0]\n[[disturbance]]\n\
         kind = \"ramp\"\nslope = 1\n[[disturbance]]\nkind = \"sine\"\namplitude = 1\nomega = \"fast\"\n",
        "line 11, key `disturbance[2].omega`: must be a number or a list with one number per joint",
    ),
    (
        "duration = 1.0\n[reference]\nkind = \"hold\"\ntarget = [0, 0]\n[[disturbance]]\n\
         kind = \"ramp\"\nslope = 1\nomega = 2\n",
        "line 8, key `disturbance[1].omega`: does not apply to a ramp disturbance (its keys: \
         joint, slope, offset)",
    ),
    (
        "duration = 1.0\n[reference]\nkind = \"hold\"\ntarget = [0, 0]\n[[disturbance]]\n\
         kind = \"sine\"\njoint = 3\namplitude = 1\nomega = 2\n",
        "line 7, key `disturbance[1].joint`: must be a joint number from 1 to 2, got 3",
    ),
    (
        "duration = 1.0\nsettle = 2.0\n[reference]\nkind = \"hold\"\ntarget = [0, 0]\n",
        "line 2, key `settle`: must be in [0, duration), got 2",
    ),
    (
        "duration = 1.0\n[reference]\nkind = \"hold\"\ntarget = [0, 0]\n[plant]\nmass_scale = 0\n",
        "line 6, key `plant.mass_scale`: must be positive, got 0",
    ),
];

#[test]
fn bad_scenarios_are_one_sentence_naming_key_and_line_with_exit_2() {
    let dir = scratch("bad");
    let record = two_link_record(&dir);
    for (index, (text, message)) in BAD.iter().enumerate() {
        let scenario = dir.join(format!("bad{index}.toml"));
        std::fs::write(&scenario, text).expect("write");
        let out_dir = dir.join(format!("out{index}"));
        let out = simulate(&record, &scenario, &out_dir, &[]);
        assert_eq!(
            out.status.code(),
            Some(2),
            "case {index}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert_eq!(
            String::from_utf8_lossy(&out.stderr),
            format!("{}: {message}\n", scenario.display()),
            "case {index}"
        );
        assert!(out.stdout.is_empty(), "case {index}: stdout");
        assert!(!out_dir.exists(), "case {index}: no output directory");
    }
}

/// `[plant] urdf`: a second URDF, relative to the scenario file, is the plant. With link 2
/// 0.2 kg heavier than the model's, holding q = 0 (the arm level) the plant feels the extra
/// gravity torque 0.2 g · 1.5 m on the shoulder and 0.2 g · 0.5 m on the elbow (link 2's centre
/// of mass is 0.5 m past the elbow, examples/urdf/README.md). Another robot's URDF is refused naming
/// the key and the line.
#[test]
fn a_second_urdf_is_the_plant() {
    let dir = scratch("plant");
    let record = two_link_record(&dir);
    let urdf =
        std::fs::read_to_string(root().join("examples/urdf/planar_2link.urdf")).expect("urdf");
    let mass = "<mass value=\"1\"/>";
    let position = urdf.rfind(mass).expect("link 2's mass");
    let heavier = format!(
        "{}<mass value=\"1.2\"/>{}",
        &urdf[..position],
        &urdf[position + mass.len()..]
    );
    std::fs::write(dir.join("heavier.urdf"), heavier).expect("write");
    let text = "duration = 3.0\ncontrollers = [\"dob\"]\n[reference]\nkind = \"hold\"\n\
                target = [0.0, 0.0]\n[plant]\nurdf = \"heavier.urdf\"\n";
    let scenario = dir.join("scenario.toml");
    std::fs::write(&scenario, text).expect("write");
    let out_dir = dir.join("out");
    succeeded(&simulate(&record, &scenario, &out_dir, &[]));
    let csv = std::fs::read_to_string(out_dir.join("trajectory_dob.csv")).expect("csv");
    let (_, rows) = csv_rows(&csv);
    let last = rows.last().expect("rows");
    let (tau_d1, tau_d2) = (last[9].expect("tau_d_1"), last[10].expect("tau_d_2"));
    // At rest after 3 s (the design's slowest rate ≈ 15 s⁻¹: e^{−45}) only gravity differs.
    assert!((tau_d1 - 0.2 * 9.81 * 1.5).abs() <= 1e-6, "τd1 = {tau_d1}");
    assert!((tau_d2 - 0.2 * 9.81 * 0.5).abs() <= 1e-6, "τd2 = {tau_d2}");

    std::fs::copy(
        root().join("examples/urdf/scara.urdf"),
        dir.join("scara.urdf"),
    )
    .expect("copy");
    std::fs::write(&scenario, text.replace("heavier.urdf", "scara.urdf")).expect("write");
    let out = simulate(&record, &scenario, &dir.join("out2"), &[]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        String::from_utf8_lossy(&out.stderr),
        format!(
            "{}: line 7, key `plant.urdf`: {} has the joints (joint1, joint2, joint3, joint4), \
             the model has (joint1, joint2)\n",
            scenario.display(),
            dir.join("scara.urdf").display()
        )
    );
}
