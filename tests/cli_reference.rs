//! `dob model --eval` against Pinocchio (the closed forms and the numeric reference both): for every fixture of
//! `tests/data/reference/` (Pinocchio 4.1 on the example robots, on real robots' own URDF files
//! and on random robots of `tests/data/random/`, see `tests/reference/README.md`), both the
//! closed forms (the default) and the numeric reference agree with it to 1e-9 relative, M, C, G
//! and τ entry by entry.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

const TOL: f64 = 1e-9;
/// Entries far below the largest entry of their matrix are measured against this fraction of
/// it, as in `tests/reference/compare.py` (whose documentation says why).
const FLOOR: f64 = 1e-6;
const ATOL: f64 = 1e-9;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn urdf_of(fixture: &Path) -> PathBuf {
    let name = fixture.file_stem().unwrap().to_string_lossy().into_owned();
    if let Some(example) = name.strip_prefix("example_") {
        root().join("examples/urdf").join(format!("{example}.urdf"))
    } else if name.starts_with("random_") {
        root()
            .join("tests/data/random")
            .join(format!("{name}.urdf"))
    } else {
        root().join("tests/data/real").join(format!("{name}.urdf"))
    }
}

fn numbers(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(items) => items.iter().flat_map(numbers).collect(),
        Value::Number(x) => vec![x.as_f64().unwrap()],
        other => panic!("not a number array: {other}"),
    }
}

/// Worst |a − b| / max(|b|, FLOOR·max|b|, ATOL) over one quantity.
fn worst_relative(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let floor = (FLOOR * scale).max(ATOL);
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / y.abs().max(floor))
        .fold(0.0, f64::max)
}

fn eval(urdf: &Path, states: &Path, path: &str) -> Value {
    let out = Command::new(env!("CARGO_BIN_EXE_dob"))
        .args(["model"])
        .arg(urdf)
        .arg("--eval")
        .arg(states)
        .args(["--path", path])
        .output()
        .expect("dob runs");
    assert!(
        out.status.success(),
        "{}: {}",
        urdf.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON output")
}

#[test]
fn eval_agrees_with_pinocchio_on_every_fixture() {
    let dir = root().join("tests/data/reference");
    let mut fixtures: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    fixtures.sort();
    assert!(
        fixtures.len() >= 10,
        "fixtures missing in {}",
        dir.display()
    );
    let scratch = tempdir();
    let mut report = Vec::new();
    let mut failures = Vec::new();
    for fixture in &fixtures {
        let reference: Value =
            serde_json::from_str(&std::fs::read_to_string(fixture).unwrap()).unwrap();
        let states: Vec<Value> = reference["states"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| serde_json::json!({"q": s["q"], "qd": s["qd"], "qdd": s["qdd"]}))
            .collect();
        let states_file = scratch.join("states.json");
        std::fs::write(
            &states_file,
            serde_json::json!({ "states": states }).to_string(),
        )
        .unwrap();
        let urdf = urdf_of(fixture);
        for path in ["symbolic", "numeric"] {
            let ours = eval(&urdf, &states_file, path);
            assert_eq!(
                ours["joints"],
                reference["joints"],
                "{}: joint order",
                urdf.display()
            );
            let mut worst = 0.0f64;
            for (a, b) in ours["states"]
                .as_array()
                .unwrap()
                .iter()
                .zip(reference["states"].as_array().unwrap())
            {
                for quantity in ["M", "C", "G", "tau"] {
                    let err = worst_relative(&numbers(&a[quantity]), &numbers(&b[quantity]));
                    if err.is_nan() || err > TOL {
                        failures.push(format!(
                            "{} ({path}): {quantity} off by {err:e}",
                            fixture.display()
                        ));
                    }
                    worst = worst.max(err);
                }
            }
            report.push(format!(
                "{:<40} {path:<8} worst {worst:.2e}",
                fixture.file_name().unwrap().to_string_lossy()
            ));
        }
    }
    println!("{}", report.join("\n"));
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

fn tempdir() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("dob-cli-reference-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
