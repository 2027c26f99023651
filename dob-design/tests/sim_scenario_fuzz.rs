//! Property test: mutated scenario text never makes the scenario parser panic (errors are
//! values, architecture.md). It returns either a scenario satisfying the checks the README
//! promises (positive duration, settle in [0, duration), one entry per joint) or one sentence
//! naming a line and a key. 300 cases by default; `PROPTEST_CASES` overrides.

mod common;

use std::path::PathBuf;

use common::examples::example;
use dob_design::sim::disturbance::Disturbance;
use dob_design::sim::parse;
use dob_design::sim::reference::Trajectory;
use proptest::prelude::*;

/// The example scenarios of the 2-link arm and the SCARA (with and without sensor noise), and
/// the robots they are for.
fn seeds() -> Vec<(String, &'static str)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../examples/scenarios");
    [
        ("two_link_sine", "planar_2link"),
        ("two_link_ramp", "planar_2link"),
        ("scara_friction", "scara"),
        ("two_link_sine_noise", "planar_2link"),
        ("scara_friction_noise", "scara"),
    ]
    .iter()
    .map(|(file, robot)| {
        let text = std::fs::read_to_string(dir.join(format!("{file}.toml"))).expect("exists");
        (text, *robot)
    })
    .collect()
}

const NUMBERS: [&str; 10] = [
    "nan",
    "inf",
    "-inf",
    "1e400",
    "-1",
    "0",
    "[]",
    "\"x\"",
    "[1, 2, 3, 4, 5]",
    "{}",
];
const CHARS: [char; 10] = ['[', ']', '"', '=', '\n', ',', 'τ', '\u{feff}', '#', '.'];

/// One mutation: `(what, where, which replacement)`.
type Mutation = (u8, usize, usize);

fn mutate(seed: &str, mutations: &[Mutation]) -> String {
    let mut text = seed.to_owned();
    for &(what, at, pick) in mutations {
        let chars: Vec<char> = text.chars().collect();
        let lines: Vec<&str> = text.lines().collect();
        let a = at % (chars.len() + 1);
        let line = at % lines.len().max(1);
        text = match what % 5 {
            0 => chars[..a]
                .iter()
                .chain(chars.get(a + 1..).unwrap_or(&[]))
                .collect(),
            1 => {
                let mut c = chars.clone();
                c.insert(a, CHARS[pick % CHARS.len()]);
                c.into_iter().collect()
            }
            2 => {
                let mut l = lines.clone();
                if line < l.len() {
                    l.remove(line);
                }
                l.join("\n")
            }
            3 => {
                let mut l = lines.clone();
                if line < l.len() {
                    l.insert(line, lines[line]);
                }
                l.join("\n")
            }
            // Replace the value of the line's `key = value`.
            _ => lines
                .iter()
                .enumerate()
                .map(|(i, l)| match l.split_once('=') {
                    Some((key, _)) if i == line => {
                        format!("{key}= {}", NUMBERS[pick % NUMBERS.len()])
                    }
                    _ => l.to_string(),
                })
                .collect::<Vec<_>>()
                .join("\n"),
        };
    }
    text
}

proptest! {
    #![proptest_config(common::proptest_config(common::fuzz_cases()))]

    #[test]
    fn mutated_scenarios_never_panic(
        seed in 0usize..3,
        mutations in proptest::collection::vec((any::<u8>(), any::<usize>(), any::<usize>()), 1..5),
    ) {
        let (text, robot_name) = &seeds()[seed];
        let robot = example(robot_name);
        let n = robot.dof();
        let mutated = mutate(text, &mutations);
        match parse(&mutated, &robot) {
            Ok(s) => {
                prop_assert!(s.duration > 0.0 && s.duration.is_finite());
                prop_assert!((0.0..s.duration).contains(&s.settle));
                prop_assert!(!s.controllers.is_empty());
                let lengths: Vec<usize> = match &s.reference {
                    Trajectory::Cycloid { start, target, .. } => vec![start.len(), target.len()],
                    Trajectory::Sine { amplitude, omega, offset } => {
                        vec![amplitude.len(), omega.len(), offset.len()]
                    }
                    Trajectory::Hold { target } => vec![target.len()],
                };
                prop_assert!(lengths.iter().all(|&l| l == n));
                for d in &s.disturbances {
                    if let Disturbance::Friction(f) = d {
                        prop_assert!(f.vs.iter().all(|&v| v > 0.0));
                    }
                }
            }
            Err(e) => {
                let sentence = e.to_string();
                prop_assert!(!sentence.contains('\n'), "one line: {}", sentence);
                prop_assert!(e.line >= 1 && e.line <= mutated.lines().count().max(1) + 1);
                let prefix = format!("line {}, key `", e.line);
                prop_assert!(sentence.starts_with(&prefix), "{}", sentence);
            }
        }
    }
}
