//! The broken-URDF corpus: every `tests/urdf_errors/NAME.urdf` must fail to load
//! with exactly the sentence in `NAME.expected` (written by hand, with the file label `NAME.urdf`;
//! `load_file` labels messages with the path as given, which replaces it here).

use std::fs;
use std::path::{Path, PathBuf};

use dob_design::robot::{load_file, LoadErrorKind, Selection};

fn corpus_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/urdf_errors")
}

#[test]
fn every_broken_urdf_gets_its_sentence() {
    let mut files: Vec<PathBuf> = fs::read_dir(corpus_dir())
        .expect("corpus directory")
        .map(|e| e.expect("directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "urdf"))
        .collect();
    files.sort();
    assert!(files.len() >= 30, "only {} corpus files", files.len());
    let mut failures = Vec::new();
    for path in &files {
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let expected_path = path.with_extension("expected");
        let expected = fs::read_to_string(&expected_path)
            .unwrap_or_else(|_| panic!("{} has no .expected file", name));
        let expected = expected.trim_end_matches('\n');
        assert!(
            !expected.contains('\n'),
            "{name}: expected message is not one line"
        );
        let label = expected.strip_prefix(&name).unwrap_or_else(|| {
            panic!("{name}: expected message does not start with the file name")
        });
        let expected = format!("{}{label}", path.display());
        match load_file(path, &Selection::default()) {
            Ok(_) => failures.push(format!("{name}: loaded, expected `{expected}`")),
            Err(e) if e.to_string() != expected => {
                failures.push(format!("{name}:\n   got `{e}`\n  want `{expected}`"))
            }
            Err(_) => {}
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn a_missing_file_is_named() {
    let path = corpus_dir().join("no_such_robot.urdf");
    let e = load_file(&path, &Selection::default()).unwrap_err();
    assert_eq!(e.file, path.display().to_string());
    assert!(matches!(e.kind, LoadErrorKind::Unreadable(_)), "{e}");
    assert!(
        e.to_string()
            .starts_with(&format!("{}: cannot read the file (", path.display())),
        "{e}"
    );
}

#[test]
fn a_directory_is_unreadable() {
    let e = load_file(&corpus_dir(), &Selection::default()).unwrap_err();
    assert!(matches!(e.kind, LoadErrorKind::Unreadable(_)), "{e}");
}
