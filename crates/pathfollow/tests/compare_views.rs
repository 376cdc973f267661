//! `render --compare` as a user sees it: one view per method in a grid, each cell exactly
//! the single-method render at the cell's size (outside its label and the thin border),
//! labelled in the method's colour; `--overlay` keeps the ghost copies; every output format
//! works in both layouts.

mod common;

use std::path::{Path, PathBuf};

use common::{pathfollow, stderr, testdata, with_renderer};

/// Method colours as the renderer draws them (`drawing::method_color`), 0..255.
const METHOD_RGB: [(&str, [u8; 3]); 5] = [
    ("axis-angle", [230, 77, 64]),
    ("frenet", [242, 179, 26]),
    ("rmf", [64, 179, 89]),
    ("world-up", [77, 128, 242]),
    ("banked", [179, 89, 217]),
];

fn render_png(args: &[&str], out: &Path) -> Option<image::RgbaImage> {
    let mut all = vec!["render"];
    all.extend_from_slice(args);
    all.extend(["--out", out.to_str().unwrap()]);
    let o = with_renderer(&all)?;
    assert!(o.status.success(), "{all:?}: {}", stderr(&o));
    Some(image::open(out).unwrap().to_rgba8())
}

fn near(a: [u8; 3], b: [u8; 3], tolerance: i32) -> bool {
    (0..3).all(|k| (i32::from(a[k]) - i32::from(b[k])).abs() <= tolerance)
}

/// Pixels of cell `(cx, cy)` of size `w x h` in `grid` that differ from `single`, outside
/// the label strip (the top sixth) and the border (2 px at the cell's edges).
fn differences(
    grid: &image::RgbaImage,
    single: &image::RgbaImage,
    (x0, y0): (u32, u32),
    (w, h): (u32, u32),
) -> usize {
    let mut n = 0;
    for y in h / 6..h.saturating_sub(2) {
        for x in 0..w.saturating_sub(2) {
            if grid.get_pixel(x0 + x, y0 + y) != single.get_pixel(x, y) {
                n += 1;
            }
        }
    }
    n
}

#[test]
fn each_cell_is_the_single_method_render_with_its_label() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let Some(grid) = render_png(
        &["--compare", "--size", "960x600", "--at", "4.5"],
        &d.join("grid.png"),
    ) else {
        return;
    };
    assert_eq!(grid.dimensions(), (960, 600));
    // 5 methods: 3 columns, 2 rows, cells of 320 x 300
    let (w, h) = (320, 300);
    for (i, (method, rgb)) in METHOD_RGB.iter().enumerate() {
        let single = render_png(
            &["--method", method, "--size", "320x300", "--at", "4.5"],
            &d.join(format!("{method}.png")),
        )
        .unwrap();
        let origin = ((i as u32 % 3) * w, (i as u32 / 3) * h);
        assert_eq!(
            differences(&grid, &single, origin, (w, h)),
            0,
            "{method}: the cell is the single render"
        );
        // the label: the method's colour in the cell's top-left corner, in the top sixth
        let mut label = 0;
        for y in 0..h / 6 {
            for x in 0..w / 2 {
                let p = grid.get_pixel(origin.0 + x, origin.1 + y);
                if near([p[0], p[1], p[2]], *rgb, 6) {
                    label += 1;
                }
            }
        }
        assert!(label >= 20, "{method}: {label} label pixels in its colour");
    }
    // the spare cell holds the legend: every method's colour
    for (method, rgb) in METHOD_RGB {
        let found = (600..960).any(|x| {
            (300..600).any(|y| {
                let p = grid.get_pixel(x, y);
                near([p[0], p[1], p[2]], rgb, 3)
            })
        });
        assert!(found, "{method} in the legend");
    }
}

#[test]
fn a_and_b_differ_at_the_frenet_flip() {
    let Some(data) = testdata() else { return };
    let dir = tempfile::tempdir().unwrap();
    let path = data.join("paths/near-degenerate.txt");
    // the flip of method B (frenet) on this path is at its inflection, u about 1.6
    let Some(grid) = render_png(
        &[
            "--compare",
            "--methods",
            "axis-angle,frenet",
            "--path",
            path.to_str().unwrap(),
            "--size",
            "640x320",
            "--at",
            "1.7",
            "--no-grid",
        ],
        &dir.path().join("ab.png"),
    ) else {
        return;
    };
    // 2 methods: 2 columns, 1 row, cells of 320 x 320
    let a = image::imageops::crop_imm(&grid, 0, 60, 318, 258).to_image();
    let b = image::imageops::crop_imm(&grid, 320, 60, 318, 258).to_image();
    let differing = a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count();
    assert!(
        differing > 200,
        "the two methods place the model differently: {differing} pixels"
    );
}

#[test]
fn the_curve_colored_by_a_against_b_has_a_color_bar_and_flip_labels() {
    let Some(data) = testdata() else { return };
    let dir = tempfile::tempdir().unwrap();
    let path = data.join("paths/near-degenerate.txt");
    let base = [
        "--path",
        path.to_str().unwrap(),
        "--size",
        "480x360",
        "--at",
        "0.5",
    ];
    let Some(plain) = render_png(&base, &dir.path().join("plain.png")) else {
        return;
    };
    let mut args = base.to_vec();
    args.extend(["--curve-colour", "ab"]);
    let colored = render_png(&args, &dir.path().join("ab.png")).unwrap();
    // the curve's own blue is gone, the scale's red end (the largest angle) is there
    let count = |img: &image::RgbaImage, rgb: [u8; 3]| {
        img.pixels()
            .filter(|p| near([p[0], p[1], p[2]], rgb, 8))
            .count()
    };
    let curve_blue = [26, 82, 199];
    assert!(count(&plain, curve_blue) > 100);
    assert!(count(&colored, curve_blue) < count(&plain, curve_blue) / 4);
    let scale_red = [204, 26, 26];
    assert!(count(&colored, scale_red) > 20, "the colour bar's end");
    // the bottom-left corner holds the bar: many colours in a short row
    let row: std::collections::HashSet<[u8; 4]> = (10..150)
        .map(|x| colored.get_pixel(x, 360 - 32).0)
        .collect();
    assert!(row.len() > 30, "a gradient: {} colours", row.len());
}

#[test]
fn overlay_still_draws_ghost_copies_in_one_view() {
    let dir = tempfile::tempdir().unwrap();
    let Some(img) = render_png(
        &["--overlay", "--size", "480x360", "--at", "4.0", "--no-grid"],
        &dir.path().join("o.png"),
    ) else {
        return;
    };
    // hue, not brightness: shaded faces of a copy keep its colour's direction
    let direction = |c: [f32; 3]| {
        let n = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt().max(1e-6);
        c.map(|v| v / n)
    };
    let shown = METHOD_RGB
        .iter()
        .filter(|(_, rgb)| {
            let want = direction(rgb.map(f32::from));
            img.pixels()
                .filter(|p| {
                    let got = direction([p[0], p[1], p[2]].map(f32::from));
                    p[0].max(p[1]).max(p[2]) > 40
                        && want.iter().zip(&got).map(|(a, b)| a * b).sum::<f32>() > 0.998
                })
                .count()
                > 10
        })
        .count();
    assert!(
        shown >= 3,
        "ghost copies in at least three method colours: {shown}"
    );
    let o = pathfollow(&["render", "--overlay", "--method", "rmf", "--out", "x.png"]);
    assert_eq!(
        o.status.code(),
        Some(2),
        "--overlay takes --methods, not --method"
    );
}

#[test]
fn every_format_works_in_the_grid() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let out = |name: &str| -> PathBuf { d.join(name) };
    for name in ["g.gif", "g.mp4", "g%02d.png"] {
        let target = out(name);
        let Some(o) = with_renderer(&[
            "render",
            "--compare",
            "--methods",
            "rmf,frenet,banked,world-up",
            "--size",
            "320x240",
            "--frames",
            "3",
            "--out",
            target.to_str().unwrap(),
        ]) else {
            return;
        };
        assert!(o.status.success(), "{name}: {}", stderr(&o));
    }
    for k in 0..3 {
        let img = image::open(out(&format!("g{k:02}.png"))).unwrap();
        assert_eq!((img.width(), img.height()), (320, 240));
    }
    assert!(std::fs::metadata(out("g.gif")).unwrap().len() > 1000);
    assert!(std::fs::metadata(out("g.mp4")).unwrap().len() > 1000);
}
