//! The viewer opens a real window, draws frames and exits cleanly with --quit-after; in
//! compare mode it shows one labelled view per method (checked in a screenshot of the
//! window). It needs a display: PATHFOLLOW_TEST_DISPLAY names one (CI starts Xvfb for it);
//! without one the test says so and skips, unless PATHFOLLOW_REQUIRE_DISPLAY is set.

mod common;

use common::{command, stderr};

/// The display to open the viewer on, or `None` (with a visible note) without one.
fn display() -> Option<String> {
    let display = std::env::var("PATHFOLLOW_TEST_DISPLAY")
        .ok()
        .or_else(|| std::env::var("DISPLAY").ok());
    if display.is_none() {
        if std::env::var_os("PATHFOLLOW_REQUIRE_DISPLAY").is_some() {
            panic!("a display is required: set PATHFOLLOW_TEST_DISPLAY (e.g. Xvfb :99)");
        }
        eprintln!(
            "SKIPPED: no display (PATHFOLLOW_TEST_DISPLAY or DISPLAY); the viewer was not opened"
        );
    }
    display
}

/// Runs `pathfollow view ARGS` on `display`; what it printed.
fn view(display: &str, args: &[&str]) -> std::process::Output {
    let mut all = vec!["view"];
    all.extend_from_slice(args);
    let started = std::time::Instant::now();
    let o = command(&all)
        .env("DISPLAY", display)
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(started.elapsed().as_secs_f64() < 90.0, "it quit");
    o
}

#[test]
fn viewer_opens_draws_and_quits() {
    let Some(display) = display() else { return };
    let o = view(&display, &["--quit-after", "3"]);
    let err = stderr(&o);
    // "pathfollow view: drew N frames in S s (F frames/s) on ADAPTER"
    let line = err
        .lines()
        .find(|l| l.starts_with("pathfollow view: drew"))
        .unwrap_or_else(|| panic!("{err}"));
    let frames: u64 = line.split_whitespace().nth(3).unwrap().parse().unwrap();
    assert!(frames >= 5, "{line}");
}

#[test]
fn compare_mode_shows_five_labelled_views() {
    let Some(display) = display() else { return };
    let dir = tempfile::tempdir().unwrap();
    let shot = dir.path().join("compare.png");
    view(
        &display,
        &[
            "--compare",
            "--at",
            "4.5",
            "--quit-after",
            "3",
            "--screenshot",
            shot.to_str().unwrap(),
        ],
    );
    let img = image::open(&shot).unwrap().to_rgba8();
    let (w, h) = img.dimensions();
    // the views fill the window left of the panel: 3 columns and 2 rows, each label in its
    // cell's top-left corner, in the method's colour
    let colors: [(&str, [u8; 3], (u32, u32)); 5] = [
        ("axis-angle", [229, 76, 63], (0, 0)),
        ("frenet", [242, 178, 25], (1, 0)),
        ("rmf", [63, 178, 89], (2, 0)),
        ("world-up", [76, 127, 242], (0, 1)),
        ("banked", [178, 89, 216], (1, 1)),
    ];
    // the panel starts where the scene's light background ends on the first row
    let views_width = (0..w)
        .rev()
        .find(|&x| {
            let p = img.get_pixel(x, h / 4);
            p[0] > 230 && p[1] > 230
        })
        .unwrap()
        + 1;
    let (cell_w, cell_h) = (views_width / 3, h / 2);
    for (method, rgb, (cx, cy)) in colors {
        let found = (0..cell_w / 2).any(|x| {
            (0..cell_h / 8).any(|y| {
                let p = img.get_pixel(cx * cell_w + x, cy * cell_h + y);
                (0..3).all(|k| (i32::from(p[k]) - i32::from(rgb[k])).abs() <= 12)
            })
        });
        assert!(found, "the {method} view is labelled in its colour");
    }
}

/// Pixels of the viewer's 3D area (left of its panel) in the green of the rmf ribbon's
/// shades, light or dark.
fn ribbon_green_pixels(shot: &std::path::Path) -> usize {
    let img = image::open(shot).unwrap().to_rgba8();
    let (w, h) = img.dimensions();
    let mut n = 0;
    for y in 0..h {
        for x in 0..w * 2 / 3 {
            let [r, g, b, _] = img.get_pixel(x, y).0.map(i32::from);
            if g > r + 35 && g > b + 15 {
                n += 1;
            }
        }
    }
    n
}

/// The ribbon checkbox in the panel, clicked with the real pointer (xdotool), draws the
/// band; without the click there is none.
#[test]
fn the_ribbon_checkbox_draws_the_band() {
    let Some(display) = display() else { return };
    if std::process::Command::new("xdotool")
        .arg("version")
        .output()
        .is_err()
    {
        if std::env::var_os("PATHFOLLOW_REQUIRE_DISPLAY").is_some() {
            panic!("xdotool is needed to click in the viewer");
        }
        eprintln!("SKIPPED: no xdotool; the ribbon checkbox was not clicked");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let mut counts = Vec::new();
    for click in [false, true] {
        let shot = dir.path().join(format!("ribbon-{click}.png"));
        let mut child = command(&[
            "view",
            "--at",
            "3",
            "--quit-after",
            "15",
            "--screenshot",
            shot.to_str().unwrap(),
        ])
        .env("DISPLAY", &display)
        .env_remove("WAYLAND_DISPLAY")
        .spawn()
        .unwrap();
        if click {
            // the window, once it is there and drawn
            let mut window = None;
            for _ in 0..100 {
                // this viewer's window (other tests open theirs at the same time)
                let pid = child.id().to_string();
                let o = std::process::Command::new("xdotool")
                    .args(["search", "--onlyvisible", "--pid", &pid])
                    .env("DISPLAY", &display)
                    .output()
                    .unwrap();
                if let Some(id) = String::from_utf8_lossy(&o.stdout).lines().next() {
                    window = Some(id.to_owned());
                    break;
                }
                std::thread::sleep(std::time::Duration::from_millis(100));
            }
            let window = window.expect("the viewer's window");
            // the window is mapped before the first frame is drawn (the GPU starts in
            // between, slowly beside the other viewer tests): time for the panel to be laid
            // out, well before the picture at 15 s
            std::thread::sleep(std::time::Duration::from_secs(6));
            // "ribbon: ..." is the panel's fifth control, below the curve colour: the
            // pointer goes there first, and the button is pressed and let go a frame or
            // two later, as a hand does
            let xdotool = |args: &[&str]| {
                let status = std::process::Command::new("xdotool")
                    .args(args)
                    .env("DISPLAY", &display)
                    .status()
                    .unwrap();
                assert!(status.success(), "xdotool {args:?}");
                std::thread::sleep(std::time::Duration::from_millis(300));
            };
            xdotool(&["mousemove", "--window", &window, "932", "206"]);
            xdotool(&["mousedown", "1"]);
            xdotool(&["mouseup", "1"]);
        }
        let status = child.wait().unwrap();
        assert!(status.success());
        counts.push(ribbon_green_pixels(&shot));
    }
    let (before, after) = (counts[0], counts[1]);
    eprintln!("ribbon-green pixels: {before} without the click, {after} after it");
    assert!(
        after > 4000 && after > 5 * before.max(1),
        "green pixels: {before} without the ribbon, {after} with it"
    );
}
