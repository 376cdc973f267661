//! Helpers shared by the command-line tests (as ripgrep's `tests/util.rs`): running the
//! binary, reading what it printed, the course's test data, renderer and display checks.
//! Each test file uses a part of them.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A `pathfollow` command with `args`, not yet run.
pub(crate) fn command(args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_pathfollow"));
    c.args(args);
    c
}

/// Runs `pathfollow` with `args` and waits for it.
pub(crate) fn pathfollow(args: &[&str]) -> Output {
    command(args).output().expect("pathfollow runs")
}

/// Runs `pathfollow` with `args` and `input` on its standard input.
pub(crate) fn pathfollow_with_stdin(args: &[&str], input: &[u8]) -> Output {
    use std::io::Write;
    let mut child = command(args)
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("pathfollow starts");
    let mut stdin = child.stdin.take().unwrap();
    let input = input.to_vec();
    let feeder = std::thread::spawn(move || {
        let _ = stdin.write_all(&input);
    });
    let out = child.wait_with_output().expect("pathfollow runs");
    feeder.join().unwrap();
    out
}

/// A CSV of numbers under a header row: the header's names and each row's numbers.
pub(crate) fn csv_numbers(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_owned)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// What the run printed on standard output.
pub(crate) fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).expect("UTF-8 on standard output")
}

/// What the run printed on standard error.
pub(crate) fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The repository's root folder.
pub(crate) fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The course's test data beside the project, or `None` (with a visible note) without it.
pub(crate) fn testdata() -> Option<PathBuf> {
    let dir = root().join("../shared/testdata");
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!("SKIPPED: ../shared/testdata is not there; the course-file checks did not run");
        None
    }
}

/// Writes `text` to `dir/name` and gives the file's path.
pub(crate) fn write(dir: &Path, name: &str, text: &[u8]) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// The names in `dir`, sorted.
pub(crate) fn names_in(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Asserts a bad-input failure: exit status 2, exactly one line on stderr equal to
/// `pathfollow: {message}`, nothing on stdout, no panic.
pub(crate) fn assert_bad_input(o: &Output, message: &str) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "stderr: {err}");
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(err.lines().count(), 1, "one line: {err}");
    assert_eq!(err.trim_end(), format!("pathfollow: {message}"));
    assert!(o.stdout.is_empty());
}

/// Runs a command that needs a graphics adapter; `None` (with a visible note) where the
/// machine has none, unless PATHFOLLOW_REQUIRE_RENDERER is set (CI), where it must work.
pub(crate) fn with_renderer(args: &[&str]) -> Option<Output> {
    let o = pathfollow(args);
    let err = stderr(&o);
    if err.contains("no graphics adapter")
        && std::env::var_os("PATHFOLLOW_REQUIRE_RENDERER").is_none()
    {
        eprintln!("SKIPPED: no graphics adapter, the render command was not tried: {err}");
        return None;
    }
    Some(o)
}

/// `node tools/validate-gltf.mjs`, when node and the validator (`npm ci --prefix tools`) are
/// there. CI sets PATHFOLLOW_REQUIRE_GLTF_VALIDATOR=1, so that it cannot be skipped there.
pub(crate) fn gltf_validator() -> Option<Command> {
    let script = root().join("tools/validate-gltf.mjs");
    let installed = root().join("tools/node_modules/gltf-validator").is_dir();
    let node = Command::new("node")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if installed && node {
        let mut c = Command::new("node");
        c.arg(script);
        return Some(c);
    }
    if std::env::var_os("PATHFOLLOW_REQUIRE_GLTF_VALIDATOR").is_some() {
        panic!("the glTF validator is required but missing: run `npm ci --prefix tools`");
    }
    eprintln!(
        "SKIPPED: the Khronos glTF validator is not installed (npm ci --prefix tools); exported files were not validated"
    );
    None
}
