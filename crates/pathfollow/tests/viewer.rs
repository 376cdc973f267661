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

/// Runs `pathfollow view ARGS` on `display`; what it printed. A viewer that could not reach
/// the display at all is started once more (see [`spawn_viewer`]).
fn view(display: &str, args: &[&str]) -> std::process::Output {
    let _turn = pointer_turn();
    let mut all = vec!["view"];
    all.extend_from_slice(args);
    let started = std::time::Instant::now();
    let mut o = viewer_command(display, &all, None).output().unwrap();
    if !o.status.success() && stderr(&o).contains(NO_CONNECTION) {
        eprintln!("note: the viewer could not reach {display}; starting it once more");
        std::thread::sleep(std::time::Duration::from_secs(1));
        o = viewer_command(display, &all, None).output().unwrap();
    }
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(started.elapsed().as_secs_f64() < 90.0, "it quit");
    o
}

/// What the viewer says when the X server refuses the connection: the display's trouble
/// (Xvfb resetting as its last client leaves), not the viewer's.
const NO_CONNECTION: &str = "cannot be opened";

/// `pathfollow ARGS` on `display`, writing the editor's state to `state_file` if given.
fn viewer_command(
    display: &str,
    args: &[&str],
    state_file: Option<&std::path::Path>,
) -> std::process::Command {
    let mut c = command(args);
    c.env("DISPLAY", display).env_remove("WAYLAND_DISPLAY");
    if let Some(file) = state_file {
        c.env("PATHFOLLOW_VIEWER_STATE", file);
    }
    c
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
    // the views fill the window left of the panel and above the readout's strip: 3 columns
    // and 2 rows, each label in its cell's top-left corner, in the method's colour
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
    // the strip starts where the scene's light background ends down the first column
    let views_height = (0..h)
        .rev()
        .find(|&y| {
            let p = img.get_pixel(2, y);
            p[0] > 230 && p[1] > 230
        })
        .unwrap()
        + 1;
    assert!(views_height < h, "the readout's strip is under the views");
    let (cell_w, cell_h) = (views_width / 3, views_height / 2);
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
    pixels_where(shot, |[r, g, b]| g > r + 35 && g > b + 15)
}

/// How many pixels of the views (the left two thirds) of the picture `shot` are `such`
/// (of their red, green and blue, 0 to 255).
fn pixels_where(shot: &std::path::Path, such: impl Fn([i32; 3]) -> bool) -> usize {
    let img = image::open(shot).unwrap().to_rgba8();
    let (w, h) = img.dimensions();
    let mut n = 0;
    for y in 0..h {
        for x in 0..w * 2 / 3 {
            let [r, g, b, _] = img.get_pixel(x, y).0.map(i32::from);
            n += usize::from(such([r, g, b]));
        }
    }
    n
}

/// The ribbon checkbox in the panel, clicked with the real pointer (xdotool), draws the
/// band; without the click there is none.
#[test]
fn the_ribbon_checkbox_draws_the_band() {
    let Some(display) = display() else { return };
    let _turn = pointer_turn();
    if !have_xdotool("click in the viewer") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let mut counts = Vec::new();
    for click in [false, true] {
        let shot = dir.path().join(format!("ribbon-{click}.png"));
        let args = [
            "view",
            "--at",
            "3",
            "--quit-after",
            "15",
            "--screenshot",
            shot.to_str().unwrap(),
        ];
        let (mut child, window) = spawn_viewer(&display, &args, None);
        if click {
            // the window is mapped before the first frame is drawn (the GPU starts in
            // between, slowly beside the other viewer tests): time for the panel to be laid
            // out, well before the picture at 15 s
            std::thread::sleep(std::time::Duration::from_secs(6));
            // "ribbon: ..." is the panel's fifth control, below the curve colour: the
            // pointer goes there first, and the button is pressed and let go a frame or
            // two later, as a hand does
            for args in [
                &["mousemove", "--window", &window, "932", "206"][..],
                &["mousedown", "1"],
                &["mouseup", "1"],
            ] {
                xdotool(&display, args);
            }
        }
        let status = child.0.wait().unwrap();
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

/// Pixels of `shot` that are clearly red (`red`) or clearly green.
fn model_pixels(shot: &std::path::Path, red: bool) -> usize {
    pixels_where(shot, |[r, g, b]| {
        let (this, others) = if red { (r, g.max(b)) } else { (g, r.max(b)) };
        this > 80 && this > 2 * others
    })
}

/// A model's material library changed on disk while the viewer shows it: the model is
/// loaded again, in its new colour.
#[test]
fn a_changed_material_library_reloads_the_model() {
    let Some(display) = display() else { return };
    let _turn = pointer_turn();
    let dir = tempfile::tempdir().unwrap();
    let model = dir.path().join("box.obj");
    let library = dir.path().join("box.mtl");
    std::fs::write(
        &model,
        "mtllib box.mtl\nusemtl paint\nv -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\n\
         v -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\nf 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\n\
         f 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n",
    )
    .unwrap();
    let paint = |rgb: &str| std::fs::write(&library, format!("newmtl paint\nKd {rgb}\n")).unwrap();
    let mut shots = Vec::new();
    for repaint in [false, true] {
        paint("0.9 0.05 0.05");
        let shot = dir.path().join(format!("box-{repaint}.png"));
        let args = [
            "view",
            "--model",
            model.to_str().unwrap(),
            "--at",
            "3",
            "--quit-after",
            "12",
            "--screenshot",
            shot.to_str().unwrap(),
        ];
        let (mut child, _window) = spawn_viewer(&display, &args, None);
        if repaint {
            // the window drew its first frames meanwhile; the library changes, not the model
            std::thread::sleep(std::time::Duration::from_secs(5));
            paint("0.05 0.9 0.05");
        }
        assert!(child.0.wait().unwrap().success());
        shots.push((model_pixels(&shot, true), model_pixels(&shot, false)));
    }
    let [(red_before, green_before), (red_after, green_after)] = shots[..] else {
        unreachable!()
    };
    eprintln!(
        "red, green pixels: {red_before}, {green_before} as loaded; {red_after}, {green_after} after the library changed"
    );
    assert!(
        red_before > 300 && green_before < red_before / 10,
        "the red box"
    );
    assert!(
        green_after > 300 && red_after < green_after / 10,
        "the box in its new colour"
    );
}

/// The viewer tests take turns (`view` takes it too): their windows open at the same place
/// on the display, and one pointer and one keyboard serve them all.
static POINTER: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// This test's turn with the display's pointer and windows ([`POINTER`]); a test that
/// panicked in its turn does not take the others' away.
fn pointer_turn() -> std::sync::MutexGuard<'static, ()> {
    POINTER
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// Runs `xdotool ARGS` on `display`, then lets a few frames pass, as a hand does.
fn xdotool(display: &str, args: &[&str]) {
    let status = std::process::Command::new("xdotool")
        .args(args)
        .env("DISPLAY", display)
        .status()
        .unwrap();
    assert!(status.success(), "xdotool {args:?}");
    std::thread::sleep(std::time::Duration::from_millis(150));
}

/// The left button pressed and let go at `at` in `window`, the pointer moved there first
/// (as a hand does).
fn press(display: &str, window: &str, at: (&str, &str)) {
    xdotool(display, &["mousemove", "--window", window, at.0, at.1]);
    xdotool(display, &["mousedown", "1"]);
    xdotool(display, &["mouseup", "1"]);
}

/// Whether xdotool is there (else the test skips visibly, unless a display is required).
fn have_xdotool(what: &str) -> bool {
    if std::process::Command::new("xdotool")
        .arg("version")
        .output()
        .is_ok()
    {
        return true;
    }
    if std::env::var_os("PATHFOLLOW_REQUIRE_DISPLAY").is_some() {
        panic!("xdotool is needed to {what}");
    }
    eprintln!("SKIPPED: no xdotool; could not {what}");
    false
}

/// `pathfollow view --no-antialiasing ARGS` on `display`, writing its state to
/// `state_file`, killed when dropped; with its window, once it shows.
fn watched_viewer(
    display: &str,
    args: &[&str],
    state_file: &std::path::Path,
) -> (KillOnDrop, String) {
    let mut all = vec!["view", "--no-antialiasing"];
    all.extend_from_slice(args);
    spawn_viewer(display, &all, Some(state_file))
}

/// `pathfollow ARGS` (a `view`) started on `display`, killed when dropped, with its window
/// once it is mapped (within a minute). A viewer that exits before its window shows is
/// started once more, after a note: Xvfb refuses connections for a moment while it resets
/// (the last client gone), which is the display's doing; a second early exit fails the test.
fn spawn_viewer(
    display: &str,
    args: &[&str],
    state_file: Option<&std::path::Path>,
) -> (KillOnDrop, String) {
    for attempt in 0..2 {
        let mut child = KillOnDrop(viewer_command(display, args, state_file).spawn().unwrap());
        for _ in 0..600 {
            let o = std::process::Command::new("xdotool")
                .args([
                    "search",
                    "--onlyvisible",
                    "--pid",
                    &child.0.id().to_string(),
                ])
                .env("DISPLAY", display)
                .output()
                .unwrap();
            if let Some(id) = String::from_utf8_lossy(&o.stdout).lines().next() {
                return (child, id.to_owned());
            }
            if let Some(status) = child.0.try_wait().unwrap() {
                assert!(
                    attempt == 0,
                    "the viewer exited ({status}) before its window showed"
                );
                eprintln!("note: the viewer exited ({status}) before its window showed; once more");
                std::thread::sleep(std::time::Duration::from_secs(1));
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(100));
        }
    }
    panic!("the viewer's window did not show within a minute");
}

/// The editor's state the window writes (`PATHFOLLOW_VIEWER_STATE`), once `ready` holds
/// of it (within 20 s).
#[track_caller]
fn state_when(
    file: &std::path::Path,
    what: &str,
    ready: impl Fn(&serde_json::Value) -> bool,
) -> serde_json::Value {
    let started = std::time::Instant::now();
    loop {
        if let Ok(text) = std::fs::read_to_string(file)
            && let Ok(v) = serde_json::from_str::<serde_json::Value>(&text)
            && ready(&v)
        {
            return v;
        }
        assert!(
            started.elapsed().as_secs() < 20,
            "{what}: the state stayed {}",
            std::fs::read_to_string(file).unwrap_or_default()
        );
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
}

/// The window's place of control point `i` in `state`.
fn place(state: &serde_json::Value, i: usize) -> (i64, i64) {
    let p = &state["points"][i];
    (
        p[0].as_f64().expect("point shown").round() as i64,
        p[1].as_f64().unwrap().round() as i64,
    )
}

/// The file's text once it differs from `from` (within 10 s).
#[track_caller]
fn file_when_not(file: &std::path::Path, from: &str) -> String {
    let started = std::time::Instant::now();
    loop {
        let text = std::fs::read_to_string(file).unwrap_or_default();
        if text != from {
            return text;
        }
        assert!(
            started.elapsed().as_secs() < 10,
            "{} was not saved",
            file.display()
        );
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
}

/// A drag with the real pointer in `window` from `from` by `by` (window points), in ten
/// moves, `during(k)` before the `k`-th.
fn drag(display: &str, window: &str, from: (i64, i64), by: (i64, i64), during: &dyn Fn(i64)) {
    let x = |args: &[&str]| xdotool(display, args);
    let to = |(px, py): (i64, i64)| {
        x(&[
            "mousemove",
            "--window",
            window,
            &px.to_string(),
            &py.to_string(),
        ]);
    };
    to(from);
    x(&["mousedown", "1"]);
    for k in 1..=10 {
        during(k);
        to((from.0 + by.0 * k / 10, from.1 + by.1 * k / 10));
    }
    x(&["mouseup", "1"]);
}

/// Positions of `pathfollow sample` of `file` (read with `how`: `--closed`, `--through`)
/// at `us`.
fn positions(file: &std::path::Path, how: &[&str], us: &[f64]) -> Vec<[f64; 3]> {
    let at = us.iter().map(f64::to_string).collect::<Vec<_>>().join(",");
    let mut args = vec!["sample", "--path", file.to_str().unwrap(), "--at", &at];
    args.extend_from_slice(how);
    let o = command(&args).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (x, y, z) = (col("x"), col("y"), col("z"));
    lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|s| s.parse().unwrap()).collect();
            [v[x], v[y], v[z]]
        })
        .collect()
}

/// Edit mode with the real pointer and keys (xdotool), each checked in the file saved:
/// a drag, saved through a symlink; undo back to the original bytes and redo to the
/// dragged ones; a move locked to X; delete and insert; subdivide all (the saved curve at
/// `2u` is the original at `u`, open and then closed); a save that fails keeps the edits
/// and says so; a file changed on disk is not reloaded over unsaved edits.
#[test]
fn editing_in_the_window_is_saved_and_undone() {
    let Some(display) = display() else { return };
    if !have_xdotool("edit in the viewer") {
        return;
    }
    let _turn = pointer_turn();
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("points.txt");
    let original = "0 0 0\n1 0 0\n2 1 0.5\n3 1 1\n4 0 1\n5 0 0.25\n";
    std::fs::write(&file, original).unwrap();
    let link = dir.path().join("link.txt");
    std::os::unix::fs::symlink("points.txt", &link).unwrap();
    let state_file = dir.path().join("state.json");
    let (_viewer, window) = watched_viewer(
        &display,
        &[
            "--edit",
            "--path",
            link.to_str().unwrap(),
            "--at",
            "0.5",
            "--quit-after",
            "75",
        ],
        &state_file,
    );
    let x = |args: &[&str]| xdotool(&display, args);
    state_when(&state_file, "the handles", |s| {
        s["edit"] == true && s["points"].as_array().is_some_and(|p| p.len() == 6)
    });
    // the first frames settle the layout
    std::thread::sleep(std::time::Duration::from_secs(2));
    x(&["windowfocus", &window]);
    let s = state_when(&state_file, "the handles", |_| true);
    let drag = |from: (i64, i64), by: (i64, i64), during: &dyn Fn(i64)| {
        drag(&display, &window, from, by, during);
    };
    let lines = |text: &str| text.lines().map(str::to_owned).collect::<Vec<_>>();

    // a drag of point 3 is one step, saved through the link
    drag(place(&s, 3), (40, 50), &|_| {});
    state_when(&state_file, "the drag", |s| {
        s["edits"] == 1 && s["dirty"] == true
    });
    x(&["key", "ctrl+s"]);
    let dragged = file_when_not(&file, original);
    state_when(&state_file, "the save", |s| s["dirty"] == false);
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    let (old, new) = (lines(original), lines(&dragged));
    assert_eq!(new.len(), 6);
    for i in [0, 1, 2, 4, 5] {
        assert_eq!(old[i], new[i], "only point 3 moved");
    }
    assert_ne!(old[3], new[3]);

    // undo gives back the original bytes, redo the dragged ones
    x(&["key", "ctrl+z"]);
    state_when(&state_file, "the undo", |s| {
        s["edits"] == 0 && s["dirty"] == true
    });
    x(&["key", "ctrl+s"]);
    assert_eq!(file_when_not(&file, &dragged), original);
    x(&["key", "ctrl+shift+z"]);
    state_when(&state_file, "the redo", |s| s["edits"] == 1);
    x(&["key", "ctrl+s"]);
    assert_eq!(file_when_not(&file, original), dragged);

    // X pressed while dragging point 1 locks the move to the world's X axis
    let s = state_when(&state_file, "saved", |s| s["dirty"] == false);
    drag(place(&s, 1), (-60, 30), &|k| {
        if k == 3 {
            xdotool(&display, &["key", "x"]);
        }
    });
    state_when(&state_file, "the locked move", |s| s["edits"] == 2);
    x(&["key", "ctrl+s"]);
    let locked = file_when_not(&file, &dragged);
    let (before, after) = (lines(&dragged), lines(&locked));
    let words = |l: &str| l.split(' ').map(str::to_owned).collect::<Vec<_>>();
    let (b, a) = (words(&before[1]), words(&after[1]));
    assert_ne!(b[0], a[0], "x moved: {b:?} -> {a:?}");
    assert_eq!(b[1..], a[1..], "y and z kept to the bit");

    // X deletes the selected point; holding I over the curve and letting go inserts one
    let s = state_when(&state_file, "saved", |s| s["dirty"] == false);
    x(&[
        "mousemove",
        "--window",
        &window,
        &place(&s, 5).0.to_string(),
        &place(&s, 5).1.to_string(),
    ]);
    x(&["click", "1"]);
    state_when(&state_file, "the selection", |s| {
        s["selected"] == serde_json::json!([5])
    });
    x(&["key", "x"]);
    let s = state_when(&state_file, "the delete", |s| {
        s["points"].as_array().is_some_and(|p| p.len() == 5)
    });
    // the curve's start, (P0 + 4 P1 + P2) / 6, near where its handles' mean shows
    let (p0, p1, p2) = (place(&s, 0), place(&s, 1), place(&s, 2));
    let at = ((p0.0 + 4 * p1.0 + p2.0) / 6, (p0.1 + 4 * p1.1 + p2.1) / 6);
    x(&[
        "mousemove",
        "--window",
        &window,
        &at.0.to_string(),
        &at.1.to_string(),
    ]);
    x(&["keydown", "i"]);
    std::thread::sleep(std::time::Duration::from_millis(600));
    x(&["keyup", "i"]);
    state_when(&state_file, "the insert", |s| {
        s["points"].as_array().is_some_and(|p| p.len() == 6)
    });
    x(&["key", "ctrl+s"]);
    let before_subdivide = file_when_not(&file, &locked);
    assert_eq!(lines(&before_subdivide).len(), 6);

    // "subdivide all" (the panel's button, at the top in edit mode) keeps the curve
    let subdivide = |closed: bool, from: &str| {
        let saved = dir.path().join(format!("before-{closed}.txt"));
        std::fs::write(&saved, from).unwrap();
        x(&["mousemove", "--window", &window, "968", "218"]);
        x(&["click", "1"]);
        x(&["key", "ctrl+s"]);
        let text = file_when_not(&file, from);
        let n = lines(from).len();
        assert_eq!(lines(&text).len(), if closed { 2 * n } else { 2 * n - 3 });
        let segments = if closed { n } else { n - 3 } as f64;
        let us: Vec<f64> = (0..=40).map(|k| segments * f64::from(k) / 40.0).collect();
        let twice: Vec<f64> = us.iter().map(|u| 2.0 * u).collect();
        let how: &[&str] = if closed { &["--closed"] } else { &[] };
        let (a, b) = (positions(&saved, how, &us), positions(&file, how, &twice));
        for (p, q) in a.iter().zip(&b) {
            let d = (0..3).map(|k| (p[k] - q[k]).abs()).fold(0.0, f64::max);
            assert!(d < 1e-12, "closed {closed}: {p:?} against {q:?}");
        }
        text
    };
    let subdivided = subdivide(false, &before_subdivide);
    // "close" beside it, saved, then subdivided again: the closed curve is kept too
    x(&["mousemove", "--window", &window, "1154", "218"]);
    x(&["click", "1"]);
    state_when(&state_file, "closed", |s| s["dirty"] == true);
    x(&["key", "ctrl+s"]);
    let closed = {
        state_when(&state_file, "saved closed", |s| s["dirty"] == false);
        std::fs::read_to_string(&file).unwrap()
    };
    assert_eq!(closed, subdivided, "closing changes no point");
    subdivide(true, &closed);

    // a save that fails (a folder where the file was) says so and keeps the edits
    let s = state_when(&state_file, "saved", |s| s["dirty"] == false);
    drag(place(&s, 2), (30, -30), &|_| {});
    let edits = state_when(&state_file, "a drag", |s| s["dirty"] == true)["edits"].clone();
    std::fs::remove_file(&file).unwrap();
    std::fs::create_dir(&file).unwrap();
    x(&["key", "ctrl+s"]);
    std::thread::sleep(std::time::Duration::from_millis(800));
    let s = state_when(&state_file, "the failed save", |s| s["dirty"] == true);
    assert_eq!(s["edits"], edits, "no edit lost");
    std::fs::remove_dir(&file).unwrap();
    x(&["key", "ctrl+s"]);
    state_when(&state_file, "the save after", |s| s["dirty"] == false);
    let kept = std::fs::read_to_string(&file).unwrap();

    // a change on disk while there are unsaved edits is not loaded over them
    drag(place(&s, 1), (0, 40), &|_| {});
    let s = state_when(&state_file, "another drag", |s| s["dirty"] == true);
    std::fs::write(&file, original).unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let after = state_when(&state_file, "still mine", |_| true);
    assert_eq!(after["edits"], s["edits"]);
    assert_eq!(after["points"], s["points"], "the edits stay");
    assert_eq!(after["dirty"], true);
    assert_ne!(kept, original);
}

/// Points on the curve (`--through`) with the real pointer: the handles are the file's
/// through points, drawn on the curve; a drag of one is saved as that point moved and no
/// other line changed (under a comment line that says to read it with `--through`), the
/// curve of the saved file passes through every saved point, and undo gives the original
/// numbers back.
#[test]
fn dragging_a_point_on_the_curve_saves_that_point_and_no_other() {
    let Some(display) = display() else { return };
    if !have_xdotool("drag a point on the curve") {
        return;
    }
    let _turn = pointer_turn();
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("through.txt");
    let original = "0 0 0\n2 1 0.5\n4 0 1\n6 -1 0.5\n8 0 0\n";
    std::fs::write(&file, original).unwrap();
    let state_file = dir.path().join("state.json");
    let (_viewer, window) = watched_viewer(
        &display,
        &[
            "--edit",
            "--through",
            "--path",
            file.to_str().unwrap(),
            "--at",
            "0.5",
            "--quit-after",
            "60",
        ],
        &state_file,
    );
    let x = |args: &[&str]| xdotool(&display, args);
    // five handles for five through points (the curve has seven control points)
    state_when(&state_file, "the handles", |s| {
        s["edit"] == true && s["points"].as_array().is_some_and(|p| p.len() == 5)
    });
    std::thread::sleep(std::time::Duration::from_secs(2));
    x(&["windowfocus", &window]);
    let s = state_when(&state_file, "the handles", |_| true);
    drag(&display, &window, place(&s, 2), (40, -50), &|_| {});
    state_when(&state_file, "the drag", |s| {
        s["edits"] == 1 && s["dirty"] == true
    });
    x(&["key", "ctrl+s"]);
    let saved = file_when_not(&file, original);
    let mut saved_lines = saved.lines();
    assert_eq!(
        saved_lines.next(),
        Some("# points the curve passes through at u = 0, 1, 2, ...: read them with --through")
    );
    let (old, new): (Vec<&str>, Vec<&str>) = (original.lines().collect(), saved_lines.collect());
    assert_eq!(new.len(), 5);
    for i in [0, 1, 3, 4] {
        assert_eq!(old[i], new[i], "only point 2 moved");
    }
    assert_ne!(old[2], new[2]);
    // the curve of the saved file, read as through points, passes through each of them
    let on_curve = positions(&file, &["--through"], &[0.0, 1.0, 2.0, 3.0, 4.0]);
    for (q, point) in on_curve.iter().zip(&new) {
        let p: Vec<f64> = point.split(' ').map(|x| x.parse().unwrap()).collect();
        for k in 0..3 {
            assert!((q[k] - p[k]).abs() < 1e-12 * 8.0, "{q:?} against {point}");
        }
    }
    // undo: the original numbers, under the comment
    x(&["key", "ctrl+z"]);
    state_when(&state_file, "the undo", |s| s["edits"] == 0);
    x(&["key", "ctrl+s"]);
    let undone = file_when_not(&file, &saved);
    assert_eq!(undone.lines().skip(1).collect::<Vec<_>>(), old);
}

/// A child process killed when the test ends, passed or failed.
struct KillOnDrop(std::process::Child);

impl Drop for KillOnDrop {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// Interpolated keys with the real pointer: the panel's checkbox draws the object at keys
/// (slerp, two a segment, close to the exact frame), its "euler" button at Euler angles
/// interpolated through gimbal lock (far from it), "squad" close again; the readout's error
/// at the object is read from the state the window writes.
#[test]
fn interpolated_keys_are_chosen_in_the_panel() {
    let Some(display) = display() else { return };
    if !have_xdotool("choose interpolated keys in the viewer") {
        return;
    }
    let _turn = pointer_turn();
    let dir = tempfile::tempdir().unwrap();
    // a loop whose tangent passes straight up (gimbal lock of yaw, pitch, roll) at u = 2
    let file = dir.path().join("loop.txt");
    std::fs::write(&file, "0 0 0\n0 0 4\n0 0 8\n0 4 10\n0 8 8\n0 8 4\n0 8 0\n").unwrap();
    let state_file = dir.path().join("state.json");
    let (child, window) = watched_viewer(
        &display,
        &[
            "--path",
            file.to_str().unwrap(),
            "--at",
            "2.2",
            "--quit-after",
            "60",
        ],
        &state_file,
    );
    let x = |args: &[&str]| xdotool(&display, args);
    state_when(&state_file, "the first frames", |s| s["keys"].is_null());
    std::thread::sleep(std::time::Duration::from_secs(2));
    x(&["windowfocus", &window]);
    let click = |at: (&str, &str)| press(&display, &window, at);
    // "interpolate keys: ..." below the tangent sliders, then the ways' buttons below it
    click(("1000", "367"));
    let s = state_when(&state_file, "the keys", |s| !s["keys"].is_null());
    assert_eq!(s["keys"]["way"], "slerp", "{s}");
    assert_eq!(s["keys"]["per_segment"], 2);
    assert_eq!(s["keys"]["sequence"], "YXZ");
    let slerp = s["keys"]["error_deg"].as_f64().unwrap();
    assert!(slerp < 2.0, "{s}");
    click(("948", "413"));
    let s = state_when(&state_file, "euler", |s| s["keys"]["way"] == "euler");
    let euler = s["keys"]["error_deg"].as_f64().unwrap();
    assert!(euler > 45.0, "Euler angles through gimbal lock: {s}");
    click(("1111", "413"));
    let s = state_when(&state_file, "squad", |s| s["keys"]["way"] == "squad");
    assert!(s["keys"]["error_deg"].as_f64().unwrap() < 2.0, "{s}");
    eprintln!("at u 2.2, two keys a segment: slerp {slerp}°, euler {euler}° from the exact frame");
    drop(child);
}

/// At the window's own size (1280x720) the readout shows whole, its Euler rows included,
/// in the strip under the views.
#[test]
fn the_readout_shows_whole_at_1280_by_720() {
    let Some(display) = display() else { return };
    let _turn = pointer_turn();
    let dir = tempfile::tempdir().unwrap();
    let state_file = dir.path().join("state.json");
    let shot = dir.path().join("window.png");
    let (mut viewer, _window) = watched_viewer(
        &display,
        &[
            "--at",
            "3",
            "--quit-after",
            "8",
            "--screenshot",
            shot.to_str().unwrap(),
        ],
        &state_file,
    );
    state_when(&state_file, "every row of the readout shows", |s| {
        s["readout"] == true
    });
    assert!(viewer.0.wait().unwrap().success());
    let img = image::open(&shot).unwrap().to_rgb8();
    let (w, h) = img.dimensions();
    assert_eq!((w, h), (1280, 720));
    // the strip: the panel's dark ground under the views, with the rows' light text
    let (mut dark, mut text, mut all) = (0, 0, 0);
    for y in h - 120..h - 10 {
        for x in 0..w * 2 / 3 {
            let [r, g, b] = img.get_pixel(x, y).0.map(f64::from);
            let luma = 0.2126 * r + 0.7152 * g + 0.0722 * b;
            all += 1;
            dark += usize::from(luma < 60.0);
            text += usize::from(luma > 100.0);
        }
    }
    assert!(
        dark * 10 > all * 7 && text * 100 > all,
        "the strip under the views: {dark} dark and {text} light of {all} pixels"
    );
}

/// A viewer paused at u 3 on `display`, writing its state to `state_file` and its
/// window's picture to `shot` when it closes after `seconds`, with the camera list's entry
/// at height `entry` (points from the window's top) chosen with the real pointer once the
/// first frames are drawn; once the state names the camera `named`.
fn camera_chosen(
    display: &str,
    (state_file, shot): (&std::path::Path, &std::path::Path),
    seconds: &str,
    (entry, named): (&str, &str),
) -> (KillOnDrop, String) {
    let (child, window) = watched_viewer(
        display,
        &[
            "--at",
            "3",
            "--quit-after",
            seconds,
            "--screenshot",
            shot.to_str().unwrap(),
        ],
        state_file,
    );
    state_when(state_file, "the first frames", |s| s["camera"] == "orbit");
    std::thread::sleep(std::time::Duration::from_secs(2));
    xdotool(display, &["windowfocus", &window]);
    // the camera list beside "camera", below the ribbon's checkbox, then its entry
    press(display, &window, ("972", "229"));
    press(display, &window, ("960", entry));
    state_when(state_file, named, |s| s["camera"] == named);
    (child, window)
}

/// The model's orange pixels of `shot` in `[x0, x1) x [y0, y1)`.
fn orange_pixels(shot: &std::path::Path, (x0, x1): (u32, u32), (y0, y1): (u32, u32)) -> usize {
    let img = image::open(shot).unwrap().to_rgb8();
    let mut n = 0;
    for y in y0..y1 {
        for x in x0..x1 {
            let [r, g, b] = img.get_pixel(x, y).0.map(i32::from);
            n += usize::from(r > 120 && r > g + 50 && g > b);
        }
    }
    n
}

/// The camera and the train are chosen in the panel with the real pointer and keyboard
/// (xdotool): "seat" from the camera list puts the view on the object (its nose fills the
/// bottom of the view, the path runs ahead), and typing 4 into "objects" puts a train of
/// four on the path; the window's state says both.
#[test]
fn the_seat_camera_and_a_train_are_chosen_in_the_panel() {
    let Some(display) = display() else { return };
    if !have_xdotool("choose a camera in the viewer") {
        return;
    }
    let _turn = pointer_turn();
    let dir = tempfile::tempdir().unwrap();
    let state_file = dir.path().join("state.json");
    let shot = dir.path().join("seat.png");
    // "seat" is the list's third entry
    let (mut child, window) = camera_chosen(&display, (&state_file, &shot), "30", ("295", "seat"));
    let x = |args: &[&str]| xdotool(&display, args);
    // "objects 1" beside the list: a click edits the number
    press(&display, &window, ("1117", "229"));
    x(&["key", "ctrl+a"]);
    x(&["type", "4"]);
    x(&["key", "Return"]);
    let s = state_when(&state_file, "a train of four", |s| s["objects"] == 4);
    assert_eq!(s["camera"], "seat");
    assert!(child.0.wait().unwrap().success());
    // the model's orange fills the bottom middle of the view: its nose, seen from the seat
    let (w, h) = image::image_dimensions(&shot).unwrap();
    let view_width = w * 2 / 3;
    let (xs, ys) = (
        (view_width * 2 / 5, view_width * 3 / 5),
        (h * 2 / 3, h * 4 / 5),
    );
    let nose = orange_pixels(&shot, xs, ys);
    let area = ((xs.1 - xs.0) * (ys.1 - ys.0)) as usize;
    assert!(
        nose * 8 > area,
        "{nose} of {area} orange pixels at the bottom middle of the view"
    );
}

/// "orbit, seat inset", the camera list's last entry, keeps the orbit and adds a small
/// picture from the seat in the view's bottom right corner: the nose shows at its bottom
/// middle.
#[test]
fn the_seat_inset_shows_the_ride_in_a_corner() {
    let Some(display) = display() else { return };
    if !have_xdotool("choose the seat inset in the viewer") {
        return;
    }
    let _turn = pointer_turn();
    let dir = tempfile::tempdir().unwrap();
    let state_file = dir.path().join("state.json");
    let shot = dir.path().join("inset.png");
    let (mut child, _window) = camera_chosen(
        &display,
        (&state_file, &shot),
        "20",
        ("362", "orbit, seat inset"),
    );
    assert!(child.0.wait().unwrap().success());
    // the views take the window but for the panel (about 360 points) and the readout
    // strip; the inset is a quarter of the view in its bottom right corner, 6 points in
    let nose = orange_pixels(&shot, (740, 850), (530, 571));
    assert!(
        nose > 300,
        "{nose} orange pixels at the bottom middle of the inset"
    );
}
