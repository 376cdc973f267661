//! `pathfollow render` as a user runs it: the files it writes and its errors.

mod common;

use common::{pathfollow, with_renderer as render};

#[test]
fn one_png_of_the_asked_size() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("a.png");
    let Some(o) = render(&[
        "render",
        "--size",
        "320x200",
        "--at",
        "2.5",
        "--out",
        out.to_str().unwrap(),
    ]) else {
        return;
    };
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let img = image::open(&out).unwrap();
    assert_eq!((img.width(), img.height()), (320, 200));
}

#[test]
fn gif_and_sequence() {
    let dir = tempfile::tempdir().unwrap();
    let gif_path = dir.path().join("a.gif");
    let Some(o) = render(&[
        "render",
        "--size",
        "160x120",
        "--frames",
        "4",
        "--out",
        gif_path.to_str().unwrap(),
    ]) else {
        return;
    };
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options
        .read_info(std::fs::File::open(&gif_path).unwrap())
        .unwrap();
    let mut frames = Vec::new();
    while let Some(f) = decoder.read_next_frame().unwrap() {
        frames.push(f.buffer.to_vec());
    }
    assert_eq!(frames.len(), 4);
    assert_ne!(frames[0], frames[3], "the object moves");
    let pattern = dir.path().join("f%03d.png");
    let o = pathfollow(&[
        "render",
        "--size",
        "160x120",
        "--frames",
        "3",
        "--out",
        pattern.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    for k in 0..3 {
        assert!(dir.path().join(format!("f{k:03}.png")).is_file());
    }
    // the same inputs give the same file
    let again = dir.path().join("b.gif");
    pathfollow(&[
        "render",
        "--size",
        "160x120",
        "--frames",
        "4",
        "--out",
        again.to_str().unwrap(),
    ]);
    assert_eq!(
        std::fs::read(&gif_path).unwrap(),
        std::fs::read(&again).unwrap()
    );
}

#[test]
fn mp4_of_the_asked_frames() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("a.mp4");
    let Some(o) = render(&[
        "render",
        "--size",
        "160x120",
        "--frames",
        "6",
        "--fps",
        "12",
        "--out",
        out.to_str().unwrap(),
    ]) else {
        return;
    };
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let bytes = std::fs::read(&out).unwrap();
    assert_eq!(&bytes[4..8], b"ftyp");
    let size = bytes.len() as u64;
    let reader = mp4::Mp4Reader::read_header(std::io::Cursor::new(bytes), size).unwrap();
    let track = reader.tracks().get(&1).unwrap();
    assert_eq!(
        (track.width(), track.height(), track.sample_count()),
        (160, 120, 6)
    );
    assert!(
        (track.frame_rate() - 12.0).abs() < 0.01,
        "{}",
        track.frame_rate()
    );
}

#[test]
fn render_errors_are_clear() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for (args, message) in [
        (
            vec!["--size", "321x240", "--frames", "2", "--out", "a.mp4"],
            "an MP4 needs an even width and height",
        ),
        (
            vec!["--out", "a.bmp"],
            "the output must end in .png, %04d.png, .gif or .mp4",
        ),
        (
            vec!["--at", "12", "--out", "a.png"],
            "--at 12: outside the path: u runs from 0 to 9",
        ),
        (
            vec!["--frames", "3", "--out", "a.png"],
            "--frames makes an animation",
        ),
        (
            vec!["--size", "0x10", "--out", "a.png"],
            "expected 1 to 8192 pixels a side",
        ),
    ] {
        let mut full = vec!["render"];
        let joined: Vec<String> = args
            .iter()
            .map(|a| {
                if a.starts_with("a.") {
                    d.join(a).display().to_string()
                } else {
                    a.to_string()
                }
            })
            .collect();
        full.extend(joined.iter().map(String::as_str));
        let Some(o) = render(&full) else { return };
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(message), "{args:?}: {err}");
    }
    assert_eq!(std::fs::read_dir(d).unwrap().count(), 0, "no file written");
}

/// A long path whose control points stand closer than a pixel on screen: by default the
/// marks and polygon are thinned out (fewer grey pixels, the curve shows), `--every-line`
/// draws every one of them (more grey), and both pictures hold the curve in its blue.
#[test]
fn long_paths_are_thinned_unless_every_line_is_asked_for() {
    let dir = tempfile::tempdir().unwrap();
    // a dense helix: 3,000 control points, 20 turns
    let text: String = (0..3000)
        .map(|i| {
            let t = i as f64 / 3000.0 * 20.0 * std::f64::consts::TAU;
            format!(
                "{} {} {}\n",
                10.0 * t.cos(),
                i as f64 * 0.01,
                10.0 * t.sin()
            )
        })
        .collect();
    let path = common::write(dir.path(), "helix.txt", text.as_bytes());
    let count = |every_line: bool| -> Option<(usize, usize)> {
        let out = dir.path().join(format!("h{every_line}.png"));
        let mut args = vec![
            "render",
            "--path",
            path.to_str().unwrap(),
            "--at",
            "5",
            "--size",
            "480x360",
            "--out",
            out.to_str().unwrap(),
        ];
        if every_line {
            args.push("--every-line");
        }
        let o = render(&args)?;
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let img = image::open(&out).unwrap().to_rgba8();
        let near = |p: &image::Rgba<u8>, c: [u8; 3]| {
            (0..3).all(|k| (i32::from(p[k]) - i32::from(c[k])).abs() <= 12)
        };
        // the control colour (0.55, 0.55, 0.60) and the curve's (0.10, 0.32, 0.78)
        let grey = img.pixels().filter(|p| near(p, [140, 140, 153])).count();
        let blue = img.pixels().filter(|p| near(p, [26, 82, 199])).count();
        Some((grey, blue))
    };
    let Some((thinned_grey, thinned_blue)) = count(false) else {
        return;
    };
    let (every_grey, every_blue) = count(true).expect("a renderer");
    assert!(
        every_grey > thinned_grey * 3 / 2,
        "--every-line draws more of the control polygon: {every_grey} grey pixels against {thinned_grey}"
    );
    assert!(
        thinned_blue > 500 && every_blue > 0,
        "the curve shows: {thinned_blue}, {every_blue}"
    );
    assert!(
        thinned_blue > every_blue,
        "thinning uncovers the curve: {thinned_blue} against {every_blue}"
    );
}

/// Pixels of `png` that `is` picks.
fn pixels(png: &std::path::Path, is: impl Fn([i32; 3]) -> bool) -> usize {
    let img = image::open(png).unwrap().to_rgb8();
    img.pixels()
        .filter(|p| is([p[0], p[1], p[2]].map(i32::from)))
        .count()
}

/// A model's own colours are drawn (Blender's `.glb` and OBJ with its `.mtl`: a red back
/// half, a blue front half); `--model-colour` draws it in one colour instead; a colour
/// that is not a code is refused.
#[test]
fn a_model_is_drawn_in_its_colours_or_the_one_given() {
    let dir = tempfile::tempdir().unwrap();
    let writers = common::root().join("crates/pathfollow-io/tests/data/writers");
    let shot = |model: &str, colour: Option<&str>| {
        let out = dir.path().join(format!("{model}-{}.png", colour.is_some()));
        let model = writers.join(model);
        let mut args = vec![
            "render",
            "--size",
            "480x360",
            "--at",
            "4.5",
            "--model",
            model.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ];
        if let Some(c) = colour {
            args.extend(["--model-colour", c]);
        }
        let o = render(&args)?;
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        Some(out)
    };
    // the material's red, lit: green and blue well under a third of red (the frame axes'
    // red is in every picture alike); #2a9d8f's teal: green and blue far over red, green
    // over blue (the tangents' cyan has blue over green)
    let red = |[r, g, b]: [i32; 3]| r > 90 && 3 * g < r && 3 * b < r;
    let teal = |[r, g, b]: [i32; 3]| g > r + 50 && b > r + 40 && g > b + 4;
    for model in ["blender.glb", "blender.obj"] {
        let Some(own) = shot(model, None) else { return };
        let painted = shot(model, Some("#2a9d8f")).unwrap();
        let (red_own, red_painted) = (pixels(&own, red), pixels(&painted, red));
        let (teal_own, teal_painted) = (pixels(&own, teal), pixels(&painted, teal));
        eprintln!("{model}: red {red_own} / {red_painted}, teal {teal_own} / {teal_painted}");
        assert!(red_own > red_painted + 100, "{model}: its red is drawn");
        assert!(
            teal_painted > 200 && teal_own < 20,
            "{model}: --model-colour"
        );
    }
    let o = pathfollow(&["render", "--model-colour", "red", "--out", "x.png"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains(
            "expected a colour code #RRGGBB (six hexadecimal digits, as #e67330), found \"red\""
        ),
        "{err}"
    );
}

/// The model stays readable along the whole path: in a light grey, no face of the plane
/// (and of the course's F-16, where it is there) is darker than a mid grey at any of several
/// places on the spiral, however it turns from the light.
#[test]
fn no_face_of_the_model_is_darker_than_a_readable_grey() {
    let dir = tempfile::tempdir().unwrap();
    let f16 = common::testdata().map(|d| d.join("models/f16.obj"));
    let mut models = vec![None];
    models.extend(f16.as_deref().and_then(std::path::Path::to_str).map(Some));
    for (model, u) in models
        .into_iter()
        .flat_map(|m| ["1", "3", "5", "7"].map(|u| (m, u)))
    {
        let out = dir.path().join(format!("model-{u}.png"));
        let mut args = vec!["render"];
        if let Some(model) = model {
            args.extend(["--model", model]);
        }
        let Some(o) = render(
            &[
                &args[..],
                &[
                    "--at",
                    u,
                    "--size",
                    "320x240",
                    "--model-size",
                    "0.8",
                    "--model-colour",
                    "#c0c0c0",
                    "--no-control-polygon",
                    "--no-grid",
                    "--tangents",
                    "0",
                    "--out",
                    out.to_str().unwrap(),
                ],
            ]
            .concat(),
        ) else {
            return;
        };
        assert!(o.status.success(), "{}", common::stderr(&o));
        let img = image::open(&out).unwrap().to_rgb8();
        // the model's pixels: grey, darker than the background
        let lumas: Vec<f64> = img
            .pixels()
            .map(|p| p.0.map(f64::from))
            .filter(|[r, g, b]| (r - g).abs() < 12.0 && (g - b).abs() < 12.0)
            .map(|[r, g, b]| 0.2126 * r + 0.7152 * g + 0.0722 * b)
            .filter(|&l| l < 235.0)
            .collect();
        assert!(
            lumas.len() > 200,
            "u {u}: the model shows ({} pixels)",
            lumas.len()
        );
        let dark = lumas.iter().filter(|&&l| l < 100.0).count();
        assert!(
            dark * 100 <= lumas.len(),
            "{model:?} u {u}: {dark} of {} model pixels darker than a readable grey",
            lumas.len()
        );
    }
}

/// Pixels of the path's own colours (the curve unless it is coloured by a measure, its
/// tangent segments, the control polygon) in the rectangle `[x0, x1) × [y0, y1)`.
fn path_pixels(img: &image::RgbaImage, (x0, y0, x1, y1): (u32, u32, u32, u32)) -> Vec<(u32, u32)> {
    const COLOURS: [[i32; 3]; 3] = [[26, 82, 199], [13, 158, 158], [140, 140, 153]];
    let mut out = Vec::new();
    for y in y0..y1 {
        for x in x0..x1 {
            let p = img.get_pixel(x, y).0;
            let near = |c: &[i32; 3]| (0..3).all(|k| (i32::from(p[k]) - c[k]).abs() <= 30);
            if COLOURS.iter().any(near) {
                out.push((x, y));
            }
        }
    }
    out
}

/// The overlay's text height for a picture (or cell) `h` pixels high.
fn text_size(h: u32) -> u32 {
    (h / 24).clamp(11, 22)
}

#[test]
fn the_default_framing_fills_each_view_and_keeps_its_label_and_bar_clear() {
    let dir = tempfile::tempdir().unwrap();
    let mut paths: Vec<(String, Vec<String>)> = vec![("the built-in spiral".into(), vec![])];
    if let Some(data) = common::testdata() {
        for (file, closed) in [
            ("spiral.txt", false),
            ("heart.txt", true),
            ("near-degenerate.txt", false),
        ] {
            let mut args = vec![
                "--path".into(),
                data.join("paths").join(file).display().to_string(),
            ];
            if closed {
                args.push("--closed".into());
            }
            paths.push((file.into(), args));
        }
    }
    for (name, path_args) in &paths {
        for (layout, size, colour) in [
            ("single", (640u32, 480u32), false),
            ("compare", (1200, 700), false),
            ("compare", (1200, 700), true),
            ("single", (640, 480), true),
            ("overlay", (640, 480), false),
        ] {
            let out = dir.path().join("f.png");
            let (w, h) = size;
            let size_arg = format!("{w}x{h}");
            let mut args: Vec<&str> = vec!["render", "--at", "1.5", "--size", &size_arg, "--out"];
            let out_arg = out.display().to_string();
            args.push(&out_arg);
            args.extend(path_args.iter().map(String::as_str));
            if layout != "single" {
                args.push(if layout == "compare" {
                    "--compare"
                } else {
                    "--overlay"
                });
            }
            if colour {
                args.extend(["--curve-colour", "danger"]);
            }
            let Some(o) = render(&args) else { return };
            assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
            let img = image::open(&out).unwrap().to_rgba8();
            let cells: Vec<(u32, u32, u32, u32)> = if layout != "compare" {
                vec![(0, 0, w, h)]
            } else {
                // five views in a 3x2 grid, the sixth cell the legend
                let (cw, ch) = (w / 3, h / 2);
                (0..5)
                    .map(|i| ((i % 3) * cw, (i / 3) * ch, cw, ch))
                    .collect()
            };
            for (k, &(x0, y0, cw, ch)) in cells.iter().enumerate() {
                let what = format!(
                    "{name}, {layout} view {k}{}",
                    if colour { ", coloured" } else { "" }
                );
                let size = text_size(ch);
                let bar_band = y0 + ch - size * 37 / 10;
                let bar_right = x0 + size / 2 + (cw * 35 / 100).clamp(60, 320) + 2;
                // the colour bar's own colours are the path's where it is coloured, and the
                // edges of its text grey like the polygon's
                let grey = |(x, y): (u32, u32)| {
                    let p = img.get_pixel(x, y).0;
                    p[0].abs_diff(p[1]) < 20 && p[1].abs_diff(p[2]) < 25
                };
                let pixels: Vec<(u32, u32)> =
                    path_pixels(&img, (x0 + 1, y0 + 1, x0 + cw - 1, y0 + ch - 1))
                        .into_iter()
                        .filter(|&p| !(colour && p.1 >= bar_band && (p.0 <= bar_right || grey(p))))
                        .collect();
                assert!(
                    pixels.len() > 100,
                    "{what}: the path shows ({} pixels)",
                    pixels.len()
                );
                let (lo_x, hi_x) = pixels
                    .iter()
                    .fold((u32::MAX, 0), |(a, b), p| (a.min(p.0), b.max(p.0)));
                let (lo_y, hi_y) = pixels
                    .iter()
                    .fold((u32::MAX, 0), |(a, b), p| (a.min(p.1), b.max(p.1)));
                let fill = (f64::from(hi_x - lo_x + 1) / f64::from(cw))
                    .max(f64::from(hi_y - lo_y + 1) / f64::from(ch));
                // a colour bar keeps the bottom sixth clear: the fill is asked without one
                assert!(
                    colour || fill >= 0.70,
                    "{what}: the path spans {:.0}% of the view",
                    fill * 100.0
                );
                if layout == "compare" {
                    // the method's name in the top-left corner, about 1.3 text heights
                    let band = y0 + size * 3 / 2;
                    assert!(
                        lo_y >= band,
                        "{what}: the path reaches the label's band (row {lo_y} of {band})"
                    );
                }
                if colour {
                    // the colour bar, its description and range in the bottom 3.7 text heights
                    assert!(
                        hi_y < bar_band,
                        "{what}: the path reaches the colour bar's band (row {hi_y}, from {bar_band})"
                    );
                }
            }
        }
    }
}
