//! Mutation fuzz of the four files dob reads besides the URDF, through the commands that read
//! them: the design record (`dob generate`, `dob simulate`, `dob certify --gains`), a gains file
//! (`dob certify --gains`), a scenario (`dob simulate --scenario`) and the states of
//! `dob model --eval`. Mutated text never makes dob panic (architecture.md's contract): each
//! run exits 0 or 1 (the file was accepted, the certificate held or failed), or 2 with one line
//! naming the file at fault. Lines, values and characters of a seed file are deleted,
//! duplicated or replaced, each case drawn from a fixed seed (SplitMix64, as the URDF loader's
//! fuzz test is reproducible); `DOB_FUZZ_CASES` sets the number of cases of each test.

mod common;

use common::{root, scratch};
use std::path::Path;
use std::process::{Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

const TWO_LINK: &str = "examples/urdf/planar_2link.urdf";
const RECORD: &str = "generated/planar_2link/DESIGN.json";

/// SplitMix64: a tiny deterministic generator, so every case is reproducible from its seed.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in 0..n (n > 0).
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// The number of cases of each test: `default`, or `DOB_FUZZ_CASES`.
fn cases(default: usize) -> usize {
    std::env::var("DOB_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

/// Replacement values, in JSON and TOML spelling: non-finite numbers (as TOML has them, and as
/// the record spells its extended numbers), out-of-range, negative and zero numbers, wrong
/// types, and ragged or mis-sized rows.
const VALUES: [&str; 16] = [
    "nan",
    "inf",
    "\"nan\"",
    "\"inf\"",
    "1e400",
    "1e300",
    "-1",
    "0",
    "null",
    "[]",
    "{}",
    "\"x\"",
    "[1, 2, 3]",
    "[[1.0, 0.0], [0.0]]",
    "[[1.0]]",
    "true",
];
const CHARS: [char; 10] = ['[', ']', '{', '}', '"', ',', ':', '=', '\n', 'é'];

/// The value part of a line: after `": ` (JSON) or ` = ` (TOML), or the whole line (an array
/// element); `None` for a line that opens or closes a container or is a comment.
fn value_start(line: &str) -> Option<usize> {
    if let Some(i) = line.find("\": ") {
        return Some(i + 3);
    }
    if let Some(i) = line.find(" = ") {
        return Some(i + 3);
    }
    let trimmed = line.trim();
    let opens_or_closes = trimmed.is_empty()
        || trimmed.starts_with('#')
        || trimmed.starts_with('[') && trimmed.ends_with(']') && !trimmed.contains(',')
        || matches!(trimmed.trim_end_matches(','), "{" | "}" | "[" | "]");
    (!opens_or_closes).then(|| line.len() - line.trim_start().len())
}

/// One to three mutations of `seed`.
fn mutate(seed: &str, rng: &mut Rng) -> String {
    let mut text = seed.to_string();
    for _ in 0..1 + rng.below(3) {
        let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
        let at = rng.below(lines.len().max(1));
        match rng.below(6) {
            0 => {
                lines.remove(at);
            }
            1 => {
                let line = lines[at].clone();
                lines.insert(at, line);
            }
            // Replace a value, keeping the line's trailing comma (the most useful mutation:
            // twice as likely).
            2 | 3 => {
                // The first line from `at` on that has a value.
                if let Some((i, start)) = (0..lines.len())
                    .map(|k| (at + k) % lines.len())
                    .find_map(|i| value_start(&lines[i]).map(|s| (i, s)))
                {
                    let comma = if lines[i].ends_with(',') { "," } else { "" };
                    let value = VALUES[rng.below(VALUES.len())];
                    lines[i] = format!("{}{value}{comma}", &lines[i][..start]);
                }
            }
            4 => {
                let chars: Vec<char> = text.chars().collect();
                let c = rng.below(chars.len());
                text = chars[..c].iter().chain(&chars[c + 1..]).collect();
                continue;
            }
            _ => {
                let mut chars: Vec<char> = text.chars().collect();
                let c = rng.below(chars.len() + 1);
                chars.insert(c, CHARS[rng.below(CHARS.len())]);
                text = chars.into_iter().collect();
                continue;
            }
        }
        text = lines.join("\n");
        text.push('\n');
    }
    text
}

/// How a run ended: its exit status and standard error.
struct Run {
    status: ExitStatus,
    stderr: String,
}

/// Longest a run may take: every run here takes well under a second, so one that takes this
/// long hangs (as nalgebra's balancing did on a one-step map near f64::MAX).
const HANG: Duration = Duration::from_secs(60);

/// Runs dob with `args` at the workspace root, its standard error into `log`; a run that
/// outlasts [`HANG`] is killed and fails the test.
fn dob(log: &Path, args: &[&str]) -> Run {
    let mut child = Command::new(env!("CARGO_BIN_EXE_dob"))
        .current_dir(root())
        .args(args)
        .stdout(Stdio::null())
        .stderr(std::fs::File::create(log).unwrap())
        .spawn()
        .expect("dob runs");
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if start.elapsed() > HANG {
            child.kill().unwrap();
            child.wait().unwrap();
            panic!("dob {args:?} hangs");
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    Run {
        status,
        stderr: std::fs::read_to_string(log).unwrap(),
    }
}

/// The checks of every run: no panic, exit 0, 1 or 2, and, unless 0, a last line of stderr
/// that starts with one of `files` (the file at fault) after only warnings and notes.
fn check(out: &Run, files: &[String], case: usize, text: &str) {
    let stderr = &out.stderr;
    let context = format!("case {case}:\n{text}\nstderr: {stderr}");
    assert!(!stderr.contains("panicked"), "{context}");
    let code = out.status.code();
    assert!(matches!(code, Some(0..=2)), "exit {code:?}, {context}");
    if code == Some(0) {
        return;
    }
    let lines: Vec<&str> = stderr.lines().collect();
    let (last, before) = lines.split_last().expect("a message on stderr");
    assert!(
        before
            .iter()
            .all(|l| l.starts_with("warning: ") || l.starts_with("note: ")),
        "one sentence, {context}"
    );
    assert!(
        files.iter().any(|f| last.starts_with(&format!("{f}: "))),
        "the message names none of {files:?}, {context}"
    );
}

/// The `robot.path` of a mutated record, when it still has one (an error about the URDF it
/// names is about that file).
fn urdf_of(text: &str) -> Option<String> {
    let value: serde_json::Value = serde_json::from_str(text).ok()?;
    value["robot"]["path"].as_str().map(str::to_string)
}

/// A scenario of the 2-link arm short enough to simulate in a tenth of a second.
fn short_scenario() -> String {
    std::fs::read_to_string(root().join("examples/scenarios/two_link_sine.toml"))
        .unwrap()
        .replace("duration = 10.0", "duration = 0.05")
        .replace("settle = 2.0", "settle = 0.01")
}

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A mutated design record through each command that reads one, in turn.
#[test]
fn mutated_design_records_never_panic() {
    let dir = scratch("fuzz-record");
    let seed = std::fs::read_to_string(root().join(RECORD)).unwrap();
    let scenario = dir.join("scenario.toml");
    std::fs::write(&scenario, short_scenario()).unwrap();
    let mut rng = Rng(0x5EED_0001);
    let mut refused = 0;
    for case in 0..cases(45) {
        let text = mutate(&seed, &mut rng);
        let file = dir.join(format!("case{case}.json"));
        std::fs::write(&file, &text).unwrap();
        let out_dir = dir.join(format!("out{case}"));
        let log = dir.join("stderr");
        let out = match case % 3 {
            0 => dob(
                &log,
                &["generate", path(&file), "-o", path(&out_dir), "--force"],
            ),
            1 => dob(
                &log,
                &[
                    "simulate",
                    path(&file),
                    "--scenario",
                    path(&scenario),
                    "-o",
                    path(&out_dir),
                ],
            ),
            _ => dob(&log, &["certify", TWO_LINK, "--gains", path(&file)]),
        };
        let mut files = vec![file.display().to_string()];
        files.extend(urdf_of(&text));
        check(&out, &files, case, &text);
        if out.status.code() == Some(2) {
            refused += 1;
            assert!(!out_dir.exists(), "case {case} wrote {}", out_dir.display());
        }
    }
    assert!(
        refused > 0,
        "no mutation was refused: the mutations are too weak"
    );
}

/// A mutated gains file (momentum and weighted) through `dob certify`.
#[test]
fn mutated_gains_files_never_panic() {
    let dir = scratch("fuzz-gains");
    let seeds = [
        "structure = \"momentum\"\nrate_hz = 1000.0\ngamma = 0.14\nalpha = 1.0\nepsilon = 0.7\n\
         Lambda = 20.0\nk1 = 250.0\nA = [250.0, 250.0]\nB = [[15625.0, 0.0], [0.0, 15625.0]]\n",
        "structure = \"weighted\"\nrate_hz = 1000.0\ngamma = 0.1\nalpha = 1.0\nepsilon = 0.01\n\
         Lambda = 5.0\nK1 = [20.0, 5.0]\nL = [[20.0, 0.0], [0.0, 5.0]]\nK2 = [100.0, 25.0]\n",
    ];
    let mut rng = Rng(0x5EED_0002);
    let mut refused = 0;
    for case in 0..cases(60) {
        let text = mutate(seeds[case % seeds.len()], &mut rng);
        let file = dir.join(format!("case{case}.toml"));
        std::fs::write(&file, &text).unwrap();
        let out = dob(
            &dir.join("stderr"),
            &["certify", TWO_LINK, "--gains", path(&file)],
        );
        check(&out, &[file.display().to_string()], case, &text);
        refused += usize::from(out.status.code() == Some(2));
    }
    assert!(
        refused > 0,
        "no mutation was refused: the mutations are too weak"
    );
}

/// A mutated scenario through `dob simulate`.
#[test]
fn mutated_scenarios_never_panic() {
    let dir = scratch("fuzz-scenario");
    let seed = short_scenario();
    let mut rng = Rng(0x5EED_0003);
    let mut refused = 0;
    for case in 0..cases(30) {
        let text = mutate(&seed, &mut rng);
        let file = dir.join(format!("case{case}.toml"));
        std::fs::write(&file, &text).unwrap();
        let out_dir = dir.join(format!("out{case}"));
        let out = dob(
            &dir.join("stderr"),
            &[
                "simulate",
                RECORD,
                "--scenario",
                path(&file),
                "-o",
                path(&out_dir),
            ],
        );
        check(&out, &[file.display().to_string()], case, &text);
        if out.status.code() == Some(2) {
            refused += 1;
            assert!(!out_dir.exists(), "case {case} wrote {}", out_dir.display());
        }
        // A simulation that ran wrote its plots and trajectories: a few MB a case, not kept.
        let _ = std::fs::remove_dir_all(&out_dir);
    }
    assert!(
        refused > 0,
        "no mutation was refused: the mutations are too weak"
    );
}

/// A mutated states file through `dob model --eval`.
#[test]
fn mutated_eval_files_never_panic() {
    let dir = scratch("fuzz-eval");
    let seed = serde_json::to_string_pretty(&serde_json::json!({
        "states": [
            {"q": [0.1, -0.2], "qd": [0.3, 0.4], "qdd": [1.0, -2.0]},
            {"q": [3.0, 1.5], "qd": [0.0, -1.0]}
        ]
    }))
    .unwrap();
    let mut rng = Rng(0x5EED_0004);
    let mut refused = 0;
    for case in 0..cases(60) {
        let text = mutate(&seed, &mut rng);
        let file = dir.join(format!("case{case}.json"));
        std::fs::write(&file, &text).unwrap();
        let out = dob(
            &dir.join("stderr"),
            &["model", TWO_LINK, "--eval", path(&file)],
        );
        check(&out, &[file.display().to_string()], case, &text);
        refused += usize::from(out.status.code() == Some(2));
    }
    assert!(
        refused > 0,
        "no mutation was refused: the mutations are too weak"
    );
}
