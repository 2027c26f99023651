//! The figures the README publishes, recomputed: a changed derivation must change the README
//! with it.

mod common;

use common::{dob, root, stdout};
use serde_json::Value;

/// The rows of the Markdown table at or after the line starting with `caption`: the cells of
/// each row after the header and its rule.
fn table(readme: &str, caption: &str) -> Vec<Vec<String>> {
    let start = readme
        .lines()
        .position(|l| l.starts_with(caption))
        .unwrap_or_else(|| panic!("README has no line starting with {caption:?}"));
    readme
        .lines()
        .skip(start)
        .skip_while(|l| !l.starts_with('|'))
        .take_while(|l| l.starts_with('|'))
        .skip(2)
        .map(|l| {
            l.trim_matches('|')
                .split('|')
                .map(|c| c.trim().to_string())
                .collect()
        })
        .collect()
}

/// The operation-count table: each robot's `total` for M, C, G, τ_ref, â, p and Cᵀq̇ as
/// `dob model --stats --format json` reports them.
#[test]
fn the_operation_count_table_matches_dob_model_stats() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let rows = table(&readme, "Operation counts");
    assert_eq!(rows.len(), 6, "one row per example robot");
    for row in rows {
        let name = row[0].split_whitespace().next().unwrap().to_string();
        let urdf = format!("examples/urdf/{name}.urdf");
        let out = dob(&["model", &urdf, "--stats", "--format", "json"]);
        let stats: Value = serde_json::from_str(&stdout(&out)).unwrap();
        let keys = [
            "M",
            "C",
            "G",
            "tau_ref",
            "accel",
            "momentum",
            "coriolis_transpose",
        ];
        assert_eq!(row.len(), 2 + keys.len(), "{name}: one column per quantity");
        for (cell, key) in row[2..].iter().zip(keys) {
            let published: u64 = cell.parse().expect("a count");
            assert_eq!(
                stats["ops"][key]["total"].as_u64(),
                Some(published),
                "{name} {key}: README says {published}"
            );
        }
    }
}

/// Whether `value` prints as `published` at the latter's number of decimals.
fn rounds_to(value: f64, published: &str) -> bool {
    let decimals = published.split('.').nth(1).map_or(0, str::len) as i32;
    let p: f64 = published.parse().expect("a number");
    (value - p).abs() <= 0.5 * 10f64.powi(-decimals) * (1.0 + 1e-9)
}

/// The table of what each structure needs on the SCARA at 2 rad/s: the weighted design
/// record's `requirements` (every bound searched), sampled and certified, row by row.
#[test]
fn the_requirements_table_matches_the_scara_design() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let rows = table(&readme, "| requirement |");
    let dir = std::env::temp_dir().join(format!("dob-readme-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let record = dir.join("scara.json");
    let out = dob(&[
        "design",
        "examples/urdf/scara.urdf",
        "--qd-max",
        "2",
        "--structure",
        "weighted",
        "-o",
        record.to_str().unwrap(),
    ]);
    stdout(&out);
    let record: Value = serde_json::from_str(&std::fs::read_to_string(&record).unwrap()).unwrap();
    let keys = [
        "momentum_m_min",
        "paper_k1",
        "paper_velocity_rate",
        "paper_alpha_l",
        "paper_observer_rate",
        "weighted_alpha_l",
        "weighted_observer_rate",
    ];
    assert_eq!(rows.len(), keys.len());
    for (row, key) in rows.iter().zip(keys) {
        for (cell, kind) in row[1..].iter().zip(["sampled", "certified"]) {
            let value = record["requirements"][key][kind].as_f64().unwrap();
            assert!(
                rounds_to(value, cell),
                "{key} {kind}: the design gives {value}, README says {cell}"
            );
        }
    }
}

/// The quick start: its command, run as written (in a scratch directory, so the crate lands
/// there), ends with the line the README quotes and writes the crate.
#[test]
fn the_quick_start_prints_what_the_readme_quotes() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let section: Vec<&str> = readme
        .lines()
        .skip_while(|l| *l != "## Quick start")
        .take_while(|l| !l.starts_with("## `"))
        .collect();
    let command = section
        .iter()
        .find_map(|l| l.strip_prefix("    cargo run -- "))
        .expect("the quick start's command");
    let dir = common::scratch("quick-start");
    let args: Vec<String> = command
        .split_whitespace()
        .map(|a| {
            if a.ends_with(".urdf") {
                root().join(a).to_string_lossy().into_owned()
            } else {
                a.to_string()
            }
        })
        .collect();
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let run = common::dob_in(&dir, &args);
    stdout(&run);
    // The closing line is a status message: the last line on stderr.
    let stderr = String::from_utf8(run.stderr).unwrap();
    let line = stderr.lines().last().unwrap_or_default().trim();
    assert!(
        !line.is_empty() && section.iter().any(|l| l.trim() == line),
        "the quick start prints {line:?}, which the README does not quote"
    );
    let out = args[args.iter().position(|a| *a == "-o").unwrap() + 1];
    for file in [
        "Cargo.toml",
        "src/lib.rs",
        "DESIGN.json",
        "REPORT.md",
        "README.md",
    ] {
        assert!(
            dir.join(out).join(file).is_file(),
            "the crate has no {file}"
        );
    }
}

/// The rows of the README table at `caption` whose time (column `time`, "T s") is under a
/// second.
fn fast_rows(caption: &str, time: usize) -> Vec<Vec<String>> {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    table(&readme, caption)
        .into_iter()
        .filter(|r| {
            r[time]
                .strip_suffix(" s")
                .and_then(|t| t.parse::<f64>().ok())
                .is_some_and(|t| t < 1.0)
        })
        .collect()
}

/// "Where it holds", the weighted structure: every row measured in under a second is designed
/// again with `--structure weighted` and gives the published result, decay rate and r0 (the
/// others take minutes; their commands are in the table).
#[test]
fn the_fast_rows_of_the_weighted_table_match_their_designs() {
    let fast = fast_rows("| robot, weighted | file |", 6);
    assert!(fast.len() >= 3, "the 2-link arm and the SCARA twice");
    let dir = common::scratch("weighted-table");
    for (k, row) in fast.into_iter().enumerate() {
        let record = dir.join(format!("{k}.json"));
        let mut args = vec![
            "design",
            row[1].trim_matches('`'),
            "--structure",
            "weighted",
        ];
        args.extend(row[2].trim_matches('`').split_whitespace());
        args.extend(["-o", record.to_str().unwrap()]);
        stdout(&dob(&args));
        let record: Value =
            serde_json::from_str(&std::fs::read_to_string(&record).unwrap()).unwrap();
        let c = &record["certificate"];
        assert_eq!(row[3], "holds", "{row:?}");
        assert_eq!(c["holds"].as_bool(), Some(true), "{row:?}");
        let decay = format!("{:.3e}", c["decay_rate"].as_f64().unwrap());
        let r0 = format!("{:.3e}", c["r0"].as_f64().unwrap());
        assert_eq!(
            (decay.as_str(), r0.as_str()),
            (row[4].as_str(), row[5].as_str()),
            "{row:?}"
        );
    }
}

/// "Where it holds": every row measured in under a second is designed again with the default
/// (momentum) structure and gives the published result, decay rate and covered starts.
#[test]
fn the_fast_rows_of_where_it_holds_match_their_designs() {
    let fast = fast_rows("| robot | file |", 7);
    assert!(fast.len() >= 5, "most arms design in under a second");
    let dir = common::scratch("where-it-holds");
    let short = |x: f64| {
        let t = format!("{x:.2e}");
        let (mantissa, exponent) = t.split_once('e').unwrap();
        format!("{mantissa}e{}", exponent.parse::<i32>().unwrap())
    };
    for (k, row) in fast.into_iter().enumerate() {
        let record = dir.join(format!("{k}.json"));
        let mut args = vec!["design", row[1].trim_matches('`')];
        args.extend(row[2].trim_matches('`').split_whitespace());
        args.extend(["-o", record.to_str().unwrap()]);
        stdout(&dob(&args));
        let record: Value =
            serde_json::from_str(&std::fs::read_to_string(&record).unwrap()).unwrap();
        let c = &record["certificate"];
        assert_eq!(row[3], "holds", "{row:?}");
        assert_eq!(c["holds"].as_bool(), Some(true), "{row:?}");
        let decay = format!("{:.3e}", c["decay_rate"].as_f64().unwrap());
        let starts = &c["starts"];
        assert_eq!(
            (
                decay,
                short(starts["position_error"].as_f64().unwrap()),
                short(starts["disturbance"].as_f64().unwrap())
            ),
            (row[4].clone(), row[5].clone(), row[6].clone()),
            "{row:?}"
        );
    }
}
