//! The figures the README publishes, recomputed: a changed derivation must change the README
//! with it.

mod common;

use common::{dob, root, stdout};
use serde_json::Value;

/// The rows of the Markdown table that follows the line starting with `caption`: the cells of
/// each row after the header and its rule.
fn table(readme: &str, caption: &str) -> Vec<Vec<String>> {
    let start = readme
        .lines()
        .position(|l| l.starts_with(caption))
        .unwrap_or_else(|| panic!("README has no line starting with {caption:?}"));
    readme
        .lines()
        .skip(start + 1)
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

/// The operation-count table: each robot's `total` for M, C, G, τ_ref and â as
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
        for (cell, key) in row[2..].iter().zip(["M", "C", "G", "tau_ref", "accel"]) {
            let published: u64 = cell.parse().expect("a count");
            assert_eq!(
                stats["ops"][key]["total"].as_u64(),
                Some(published),
                "{name} {key}: README says {published}"
            );
        }
    }
}
