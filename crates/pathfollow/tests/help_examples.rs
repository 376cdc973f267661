//! Every example in every `--help` runs as written: each line of an `Examples:` section,
//! in order, in one temporary folder holding the files the examples name (the course's
//! files, where `../shared/testdata` is there), through `sh` for the ones that redirect.
//! The viewer's examples open a window only where a display is given
//! (PATHFOLLOW_TEST_DISPLAY), each closed after a few seconds.

mod common;

use common::{command, root, stderr, stdout, testdata};

/// The examples of `pathfollow ARGS --help`, each as written after `pathfollow` (its
/// comment, after two or more spaces, left out).
fn examples(args: &[&str]) -> Vec<String> {
    let mut all = args.to_vec();
    all.push("--help");
    let help = stdout(&command(&all).output().unwrap());
    let Some((_, section)) = help.split_once("Examples:") else {
        panic!("`pathfollow {}` has examples", all.join(" "));
    };
    section
        .lines()
        .take_while(|l| l.is_empty() || l.starts_with("  "))
        .filter_map(|l| l.trim_start().strip_prefix("pathfollow"))
        .map(|rest| rest.split("  ").next().unwrap_or("").trim().to_owned())
        .collect()
}

#[test]
fn every_help_example_runs_as_written() {
    let Some(data) = testdata() else { return };
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for (from, name) in [
        (data.join("paths/spiral.txt"), "spiral.txt"),
        (data.join("paths/heart.txt"), "heart.txt"),
        (
            data.join("paths/near-degenerate.txt"),
            "near-degenerate.txt",
        ),
        (data.join("models/f16.obj"), "f16.obj"),
        (root().join("web/test/fixtures/loop.txt"), "loop.txt"),
    ] {
        std::fs::copy(&from, d.join(name)).unwrap();
    }
    // the points a plane should fly through, as `points --help` names them
    std::fs::write(d.join("hoops.txt"), "0 0 0\n4 1 0\n6 5 2\n2 8 3\n-2 6 1\n").unwrap();
    let display = std::env::var("PATHFOLLOW_TEST_DISPLAY").ok();
    let binary = env!("CARGO_BIN_EXE_pathfollow");
    let commands = [
        &[][..],
        &["sample"],
        &["compare"],
        &["export"],
        &["view"],
        &["render"],
        &["tilt"],
        &["points"],
        &["info"],
    ];
    let mut ran = 0;
    for args in commands {
        for example in examples(args) {
            let viewer = example.is_empty() || example == "view" || example.starts_with("view ");
            let mut line = example.clone();
            if viewer {
                // the bare command and `view` open a window, which stays until it is closed
                let Some(display) = &display else {
                    eprintln!("SKIPPED: `pathfollow {example}` needs a display");
                    continue;
                };
                if example.is_empty() {
                    continue; // the bare command's fallbacks are cli.rs's
                }
                if !line.contains("--quit-after") {
                    line.push_str(" --quit-after 4");
                }
                let o = std::process::Command::new("sh")
                    .arg("-c")
                    .arg(format!("{binary} {line}"))
                    .current_dir(d)
                    .env("DISPLAY", display)
                    .env_remove("WAYLAND_DISPLAY")
                    .output()
                    .unwrap();
                assert!(o.status.success(), "pathfollow {example}: {}", stderr(&o));
                ran += 1;
                continue;
            }
            let o = std::process::Command::new("sh")
                .arg("-c")
                .arg(format!("{binary} {line}"))
                .current_dir(d)
                .env_remove("DISPLAY")
                .env_remove("WAYLAND_DISPLAY")
                .output()
                .unwrap();
            let err = stderr(&o);
            if err.contains("no graphics adapter")
                && std::env::var_os("PATHFOLLOW_REQUIRE_RENDERER").is_none()
            {
                eprintln!("SKIPPED: `pathfollow {example}` needs a graphics adapter");
                continue;
            }
            assert!(o.status.success(), "pathfollow {example}: {err}");
            ran += 1;
        }
    }
    assert!(ran >= 30, "{ran} examples ran");
    // what the examples said they write is there
    for written in [
        "anim.glb",
        "frames.csv",
        "report.json",
        "spiral.glb",
        "frenet.png",
    ] {
        assert!(d.join(written).is_file(), "{written}");
    }
    assert!(
        d.join("frames/f0119.png").is_file(),
        "the sequence's folder was made"
    );
}
