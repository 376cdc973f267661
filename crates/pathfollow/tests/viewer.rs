//! The viewer opens a real window, draws frames and exits cleanly with --quit-after. It
//! needs a display: PATHFOLLOW_TEST_DISPLAY names one (CI starts Xvfb for it); without one
//! the test says so and skips, unless PATHFOLLOW_REQUIRE_DISPLAY is set.

use std::process::Command;

#[test]
fn viewer_opens_draws_and_quits() {
    let display = std::env::var("PATHFOLLOW_TEST_DISPLAY")
        .ok()
        .or_else(|| std::env::var("DISPLAY").ok());
    let Some(display) = display else {
        if std::env::var_os("PATHFOLLOW_REQUIRE_DISPLAY").is_some() {
            panic!("a display is required: set PATHFOLLOW_TEST_DISPLAY (e.g. Xvfb :99)");
        }
        eprintln!(
            "SKIPPED: no display (PATHFOLLOW_TEST_DISPLAY or DISPLAY); the viewer was not opened"
        );
        return;
    };
    let started = std::time::Instant::now();
    let o = Command::new(env!("CARGO_BIN_EXE_pathfollow"))
        .args(["view", "--quit-after", "3"])
        .env("DISPLAY", &display)
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(started.elapsed().as_secs_f64() < 60.0, "it quit");
    // "pathfollow view: drew N frames in S s (F frames/s) on ADAPTER"
    let line = err
        .lines()
        .find(|l| l.starts_with("pathfollow view: drew"))
        .unwrap_or_else(|| panic!("{err}"));
    let frames: u64 = line.split_whitespace().nth(3).unwrap().parse().unwrap();
    assert!(frames >= 5, "{line}");
}
