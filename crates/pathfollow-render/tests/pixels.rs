//! Facts in the pixels of headless renders (llvmpipe or lavapipe here, any adapter
//! elsewhere). Without an adapter the tests say so and skip, except where
//! PATHFOLLOW_REQUIRE_RENDERER is set (CI), where they fail.

mod common;

use common::{picture, renderer};
use std::sync::Arc;

use pathfollow_core::compare::Along;
use pathfollow_core::frames::{EveryMethod, FrameOptions, Method};
use pathfollow_core::mesh::Mesh;
use pathfollow_core::{Path, builtin};
use pathfollow_io::Model;
use pathfollow_render::drawing::{Line, PathOptions, colors};
use pathfollow_render::{Camera, Picture, Prepared, Scene, SceneBuilder, SceneOptions, TargetUse};

/// A builder of `path` as a caller makes one: every method prepared once with the default
/// options, and compare's samples of them where the curve is coloured.
fn builder(path: &Path, mesh: Arc<Mesh>, options: SceneOptions) -> SceneBuilder {
    let methods = EveryMethod::new(path, &FrameOptions::default());
    let along = Along::for_curve_color(&methods, options.path.curve_color);
    let flips = pathfollow_core::influence::flips(&methods);
    let prepared = Prepared {
        methods: &methods,
        along: along.as_ref(),
        flips: &flips,
    };
    SceneBuilder::new(prepared, mesh, options)
}

fn bare(methods: Vec<Method>) -> SceneOptions {
    SceneOptions {
        methods,
        path: PathOptions {
            control_polygon: false,
            tangents_per_segment: 0,
            grid: false,
            ..PathOptions::default()
        },
        frame_axes: false,
        ..SceneOptions::default()
    }
}

fn differs(p: &Picture, x: u32, y: u32, bg: [u8; 4]) -> bool {
    let c = p.pixel(x, y);
    (0..3).any(|k| (c[k] as i32 - bg[k] as i32).abs() > 12)
}

fn background() -> [u8; 4] {
    colors::BACKGROUND.map(|c| (c * 255.0).round() as u8)
}

/// Whether a pixel has the model's warm colour (lit or in shade), unlike the blue curve.
fn is_model(c: [u8; 4]) -> bool {
    let (r, g, b) = (c[0] as i32, c[1] as i32, c[2] as i32);
    r > g + 10 && r > b + 50
}

/// Centroid and count of the model's pixels.
fn model_pixels(p: &Picture) -> (f64, f64, usize) {
    let (mut sx, mut sy, mut n) = (0.0, 0.0, 0usize);
    for y in 0..p.height {
        for x in 0..p.width {
            if is_model(p.pixel(x, y)) {
                sx += x as f64 + 0.5;
                sy += y as f64 + 0.5;
                n += 1;
            }
        }
    }
    (sx / n.max(1) as f64, sy / n.max(1) as f64, n)
}

#[test]
fn the_model_sits_where_the_camera_projects_the_curve_point() {
    let Some(mut r) = renderer() else { return };
    let path = Path::new(builtin::spiral());
    let model = Model::builtin_plane().mesh.centred_and_scaled(6.0);
    let b = builder(
        &path,
        std::sync::Arc::new(model.clone()),
        bare(vec![Method::Rmf]),
    );
    let (w, h) = (400, 300);
    let camera = b.default_camera(w as f64 / h as f64);
    for u in [1.0, 4.5, 7.25] {
        let picture = picture(&mut r, &b.scene_at(u, camera, (w, h)), w, h);
        let (cx, cy, n) = model_pixels(&picture);
        assert!(n > 50, "the model shows at u {u}: {n} pixels");
        let (px, py) = camera.project(path.position(u), w, h).unwrap();
        // the plane's centroid lies close to its centre, the curve point
        let spread = (n as f64).sqrt();
        assert!(
            (cx - px).hypot(cy - py) < 0.5 * spread + 3.0,
            "u {u}: silhouette centroid ({cx:.1}, {cy:.1}), projected point ({px:.1}, {py:.1})"
        );
    }
}

#[test]
fn a_line_runs_along_its_projection_with_its_width() {
    let Some(mut r) = renderer() else { return };
    let path = Path::new(builtin::spiral());
    let u = 3.3;
    let e = path.eval(u);
    let (a, b) = (e.position, e.position + e.d1 * 0.8);
    let model = Model::builtin_plane().mesh;
    let builder = builder(
        &path,
        std::sync::Arc::new(model.clone()),
        bare(vec![Method::Rmf]),
    );
    let (w, h) = (320, 240);
    let camera = builder.default_camera(w as f64 / h as f64);
    let scene = Scene {
        meshes: vec![],
        static_lines: std::sync::Arc::new(vec![Line {
            a,
            b,
            color: colors::TANGENT,
            width: 3.0,
        }]),
        lines: vec![],
        line_width_scale: 1.0,
        background: colors::BACKGROUND,
        camera,
    };
    let picture = picture(&mut r, &scene, w, h);
    let (pa, pb) = (
        camera.project(a, w, h).unwrap(),
        camera.project(b, w, h).unwrap(),
    );
    let (dx, dy) = (pb.0 - pa.0, pb.1 - pa.1);
    let len = dx.hypot(dy);
    assert!(
        len > 20.0,
        "the segment is long enough on screen to test: {len}"
    );
    let bg = background();
    let mut on = 0;
    let mut covered = [false; 10];
    for y in 0..h {
        for x in 0..w {
            if !differs(&picture, x, y, bg) {
                continue;
            }
            on += 1;
            let (qx, qy) = (x as f64 + 0.5 - pa.0, y as f64 + 0.5 - pa.1);
            let along = (qx * dx + qy * dy) / len;
            let across = (qx * dy - qy * dx).abs() / len;
            assert!(
                across <= 3.0,
                "pixel ({x}, {y}) is {across:.1} px off the line"
            );
            assert!(
                (-3.0..=len + 3.0).contains(&along),
                "pixel ({x}, {y}) beyond the ends"
            );
            if (0.0..len).contains(&along) {
                covered[((along / len) * 10.0) as usize] = true;
            }
        }
    }
    assert!(
        on as f64 > len * 2.0,
        "a 3 px wide line: {on} pixels for {len:.0} px"
    );
    assert!(
        covered.iter().all(|&c| c),
        "the whole length is drawn: {covered:?}"
    );
}

#[test]
fn another_method_changes_the_picture_and_renders_repeat_exactly() {
    let Some(mut r) = renderer() else { return };
    let path = Path::new(builtin::spiral());
    let model = Model::builtin_plane().mesh.centred_and_scaled(6.0);
    let (w, h) = (320, 240);
    let mut pictures = Vec::new();
    for m in [Method::Rmf, Method::Frenet, Method::Rmf] {
        let b = builder(&path, std::sync::Arc::new(model.clone()), bare(vec![m]));
        let camera = b.default_camera(w as f64 / h as f64);
        pictures.push(picture(&mut r, &b.scene_at(2.3, camera, (w, h)), w, h));
    }
    assert_ne!(
        pictures[0], pictures[1],
        "rmf and frenet orient the model differently at u 2.3"
    );
    assert_eq!(
        pictures[0], pictures[2],
        "the same inputs give the same pixels"
    );
}

#[test]
fn size_and_colors_are_as_asked() {
    let Some(mut r) = renderer() else { return };
    let path = Path::new(builtin::spiral());
    let model = Model::builtin_plane().mesh.centred_and_scaled(5.0);
    let b = builder(
        &path,
        std::sync::Arc::new(model.clone()),
        SceneOptions::default(),
    );
    let (w, h) = (257, 131);
    let camera = b.default_camera(w as f64 / h as f64);
    let p = picture(&mut r, &b.scene_at(4.0, camera, (w, h)), w, h);
    assert_eq!((p.width, p.height, p.rgba.len()), (257, 131, 257 * 131 * 4));
    assert_eq!(p.pixel(0, 0), background(), "background in the corner");
    let target = colors::CURVE.map(|c| (c * 255.0).round() as i32);
    let curve_pixels = p
        .rgba
        .chunks(4)
        .filter(|c| (0..3).all(|k| (c[k] as i32 - target[k]).abs() < 10))
        .count();
    assert!(
        curve_pixels > 80,
        "the curve is drawn in its colour: {curve_pixels} pixels"
    );
    // compare mode: the ghost copies carry the method colours (in light and in shade: the
    // hue is compared, not the brightness)
    let b = builder(
        &path,
        std::sync::Arc::new(model.clone()),
        bare(Method::ALL.to_vec()),
    );
    let (w, h) = (480, 360);
    let camera = b.default_camera(w as f64 / h as f64);
    let p = picture(&mut r, &b.scene_at(4.0, camera, (w, h)), w, h);
    let direction = |c: [f32; 3]| {
        let n = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
        c.map(|v| v / n)
    };
    let shown = Method::ALL
        .map(pathfollow_render::drawing::method_color)
        .iter()
        .filter(|m| {
            let want = direction([m[0], m[1], m[2]]);
            p.rgba
                .chunks(4)
                .filter(|c| {
                    let got = direction([c[0] as f32, c[1] as f32, c[2] as f32]);
                    let bright = c[0].max(c[1]).max(c[2]) > 40;
                    bright && want.iter().zip(&got).map(|(a, b)| a * b).sum::<f32>() > 0.998
                })
                .count()
                > 10
        })
        .count();
    assert!(shown >= 3, "at least three method colours show: {shown}");
}

/// A random walk of `n` control points.
fn walk(n: usize) -> Path {
    let points = builtin::random_walk(n, 0x9e37_79b9_7f4a_7c15, 1.0);
    Path::new(pathfollow_core::UniformCubicBSpline::new(points, false).unwrap())
}

/// The layer test again on OpenGL (the page's WebGL2 goes the composite's way there), in a
/// process of its own, since the backend is chosen by the environment (`WGPU_BACKEND`).
#[test]
fn a_layer_on_opengl_gives_the_pictures_of_drawing_every_line() {
    if std::env::var_os("WGPU_BACKEND").is_some() {
        return; // this is the child, or the whole run is on one backend already
    }
    let Some(r) = renderer() else { return };
    drop(r);
    let out = std::process::Command::new(std::env::current_exe().unwrap())
        .args([
            "--exact",
            "a_layer_of_many_lines_gives_the_pictures_of_drawing_every_line",
            "--nocapture",
        ])
        .env("WGPU_BACKEND", "gl")
        .output()
        .unwrap();
    let text =
        String::from_utf8_lossy(&out.stderr).into_owned() + &String::from_utf8_lossy(&out.stdout);
    if text.contains("SKIPPED") && std::env::var_os("PATHFOLLOW_REQUIRE_RENDERER").is_none() {
        eprintln!("SKIPPED: no OpenGL adapter here");
        return;
    }
    assert!(out.status.success(), "on OpenGL:\n{text}");
    assert!(text.contains("1 passed"), "the test ran on OpenGL:\n{text}");
}

#[test]
fn a_layer_of_many_lines_gives_the_pictures_of_drawing_every_line() {
    let Some(mut layered) = renderer() else {
        return;
    };
    let Some(mut direct) = renderer() else { return };
    direct.set_line_layers(false);
    let path = walk(3000);
    // big enough that much of the path passes in front of it and through it
    let model = Model::builtin_plane().mesh.sized_for_path(&path, 0.3);
    let options = SceneOptions {
        path: PathOptions {
            thin: false,
            ..PathOptions::default()
        },
        ..SceneOptions::default()
    };
    let b = builder(&path, std::sync::Arc::new(model), options);
    let (w, h) = (480, 360);
    let camera = b.default_camera(w as f64 / h as f64);
    let scene = b.scene_at(10.0, camera, (w, h));
    assert!(
        scene.static_lines.len() >= pathfollow_render::gpu::LAYER_MIN_LINES,
        "enough lines for a layer: {}",
        scene.static_lines.len()
    );
    // the copy's way (Vulkan, Metal, DX12) gives the same samples; the composite's (OpenGL,
    // WebGL2) one depth a pixel, so a mesh behind a line's antialiased edge shows there
    let copies = ["(Vulkan)", "(Metal)", "(Dx12)"]
        .iter()
        .any(|b| layered.adapter().ends_with(b));
    let mut other = camera;
    other.eye += (other.target - other.eye) * 0.3;
    // the target's first picture makes a layer, the model then moves over it; the camera
    // moves (drawn directly, then a new layer), and back
    let frames = [
        (10.0, camera, true),
        (1500.0, camera, true),
        (2990.0, camera, true),
        (700.0, other, false),
        (710.0, other, true),
        (700.0, camera, false),
        (5.0, camera, true),
    ];
    let mut layered_frames = 0;
    let (mut a_target, mut d_target) = (
        layered.target(w, h, TargetUse::Read).unwrap(),
        direct.target(w, h, TargetUse::Read).unwrap(),
    );
    for (u, camera, expect_layer) in frames {
        let scene = b.scene_at(u, camera, (w, h));
        layered.draw(&scene, &mut a_target).unwrap();
        let a = a_target.read().unwrap();
        assert_eq!(a_target.layered(), expect_layer, "u {u}");
        layered_frames += usize::from(a_target.layered());
        direct.draw(&scene, &mut d_target).unwrap();
        let d = d_target.read().unwrap();
        assert!(!d_target.layered());
        assert!(model_pixels(&a).2 > 20, "the model shows at u {u}");
        // equal but where a line and the model meet at exactly the same depth; and, for the
        // composite, where the model shows behind a line's edge, and but for the edges'
        // antialiasing (four samples of a 2x2 grid against the multisampled pattern: a
        // quarter of a line's contrast at most, about)
        let tolerance = if copies { 0 } else { 64 };
        let differ = |p: [u8; 4], q: [u8; 4]| (0..3).any(|k| p[k].abs_diff(q[k]) > tolerance);
        let differing: Vec<(u32, u32)> = (0..h)
            .flat_map(|y| (0..w).map(move |x| (x, y)))
            .filter(|&(x, y)| differ(a.pixel(x, y), d.pixel(x, y)))
            .collect();
        // the composite's: at the model or by it, where its edge or the object's own lines
        // (its tangent) meet a line's edge
        let reach = if copies { 1 } else { 16 };
        let near_model = |(x, y): (u32, u32)| {
            let xs = x.saturating_sub(reach)..(x + reach + 1).min(w);
            xs.into_iter().any(|i| {
                (y.saturating_sub(reach)..(y + reach + 1).min(h)).any(|j| is_model(a.pixel(i, j)))
            })
        };
        let off_model = differing.iter().filter(|&&p| !near_model(p)).count();
        assert!(
            off_model <= 8,
            "u {u}: {off_model} pixels away from the model differ from drawing every line"
        );
        let model = model_pixels(&a).2;
        // the composite's differ only where the model and a line's edge meet: fewer than
        // the model's own pixels
        let allowed = if copies { 8 } else { model };
        assert!(
            differing.len() <= allowed,
            "u {u}: {} pixels differ from drawing every line ({model} of the model's)",
            differing.len()
        );
    }
    assert_eq!(layered_frames, 5);
}

#[test]
fn one_sample_a_pixel_keeps_the_picture() {
    // antialiasing off (the viewer's switch): the picture is drawn into the target itself,
    // which must be kept after the pass, not discarded as a multisampled one is
    let Some(r) = renderer() else { return };
    let (device, queue) = r.device_and_queue();
    let mut single =
        pathfollow_render::Renderer::with_device(device, queue, r.adapter().to_owned(), 1);
    let path = Path::new(builtin::spiral());
    let model = Model::builtin_plane().mesh.centred_and_scaled(6.0);
    let b = builder(&path, std::sync::Arc::new(model), SceneOptions::default());
    let (w, h) = (320, 240);
    let camera = b.default_camera(w as f64 / h as f64);
    let p = picture(&mut single, &b.scene_at(3.0, camera, (w, h)), w, h);
    assert!(model_pixels(&p).2 > 50, "the model shows");
    assert_eq!(p.pixel(0, 0), background(), "background in the corner");
}

#[test]
fn a_target_to_show_is_drawn_but_not_read() {
    // the viewer's targets have no read-back buffer: drawing works, reading says why not
    let Some(mut r) = renderer() else { return };
    let path = Path::new(builtin::spiral());
    let model = Model::builtin_plane().mesh.centred_and_scaled(6.0);
    let b = builder(&path, std::sync::Arc::new(model), SceneOptions::default());
    let (w, h) = (64, 48);
    let camera = b.default_camera(w as f64 / h as f64);
    let mut shown = r.target(w, h, TargetUse::Show).unwrap();
    r.draw(&b.scene_at(1.0, camera, (w, h)), &mut shown)
        .unwrap();
    assert_eq!(shown.size(), (w, h));
    let e = shown.read().unwrap_err();
    assert!(e.to_string().contains("made to be shown"), "{e}");
}

/// The red and the blue pixels of a picture (a ribbon drawn red on its up side, blue
/// beneath).
fn red_and_blue(p: &Picture) -> (usize, usize) {
    let (mut red, mut blue) = (0, 0);
    for y in 0..p.height {
        for x in 0..p.width {
            let [r, g, b, _] = p.pixel(x, y).map(i32::from);
            if r > g + 60 && r > b + 60 {
                red += 1;
            } else if b > r + 60 && b > g + 60 {
                blue += 1;
            }
        }
    }
    (red, blue)
}

#[test]
fn the_ribbon_turns_over_where_frenet_flips_and_not_for_rmf() {
    let Some(mut r) = renderer() else { return };
    // a planar S in the x z plane: one inflection, where the Frenet frame flips
    let points = [
        [0.0, 0.0, 0.0],
        [2.0, 0.0, 2.0],
        [4.0, 0.0, 2.0],
        [6.0, 0.0, 0.0],
        [8.0, 0.0, -2.0],
        [10.0, 0.0, -2.0],
    ]
    .map(glam::DVec3::from_array)
    .to_vec();
    let path = Path::new(pathfollow_core::UniformCubicBSpline::new(points, false).unwrap());
    let (w, h) = (400, 300);
    let (lo, hi) = path.curve().bounding_box();
    let camera = pathfollow_render::Camera::framing(
        lo - glam::DVec3::ONE,
        hi + glam::DVec3::ONE,
        glam::DVec3::new(0.2, 1.0, 0.4),
        f64::from(w) / f64::from(h),
    );
    let us: Vec<f64> = (0..=300)
        .map(|i| path.u_max() * f64::from(i) / 300.0)
        .collect();
    let mut counts = Vec::new();
    for method in [Method::Frenet, Method::Rmf] {
        let o = pathfollow_core::Orienter::new(&path, method, &Default::default());
        let mesh =
            pathfollow_core::ribbon::ribbon_mesh(&o, std::slice::from_ref(&us), 0.4, &|_, _| true);
        let scene = Scene {
            meshes: vec![pathfollow_render::drawing::MeshInstance {
                mesh: std::sync::Arc::new(mesh),
                transform: glam::DMat4::IDENTITY,
                color: [0.9, 0.1, 0.1, 1.0],
                back_color: Some([0.1, 0.1, 0.9, 1.0]),
            }],
            static_lines: std::sync::Arc::new(Vec::new()),
            lines: Vec::new(),
            line_width_scale: 1.0,
            background: colors::BACKGROUND,
            camera,
        };
        let p = picture(&mut r, &scene, w, h);
        let (red, blue) = red_and_blue(&p);
        counts.push((method, red, blue));
    }
    let [(_, fr, fb), (_, rr, rb)] = [counts[0], counts[1]];
    // frenet's band shows both sides, each a good part of it; rmf's one side only
    assert!(
        fr * 5 > fr + fb && fb * 5 > fr + fb,
        "frenet {fr} red, {fb} blue"
    );
    assert!(rr.min(rb) * 50 < rr + rb, "rmf {rr} red, {rb} blue");
    assert!(rr + rb > 2000, "the band is seen: {rr} + {rb}");
}

#[test]
fn a_scene_with_the_ribbon_draws_it_in_the_methods_shades() {
    let path = Path::new(builtin::spiral());
    let model = Model::builtin_plane().mesh.centred_and_scaled(3.0);
    let options = SceneOptions {
        methods: vec![Method::Banked],
        ribbon: true,
        ..bare(vec![Method::Banked])
    };
    let b = builder(&path, std::sync::Arc::new(model), options);
    let camera = b.default_camera(4.0 / 3.0);
    let scene = b.scene_at(2.0, camera, (400, 300));
    let ribbon = scene
        .meshes
        .iter()
        .find(|m| m.back_color.is_some())
        .expect("the ribbon's mesh");
    let (up, under) =
        pathfollow_core::ribbon::shades(pathfollow_render::drawing::method_color(Method::Banked));
    assert_eq!((ribbon.color, ribbon.back_color), (up, Some(under)));
    assert!(ribbon.mesh.triangle_count() > 100);
    // the same camera and size: the same mesh, kept
    let again = b.scene_at(7.0, camera, (400, 300));
    let kept = again
        .meshes
        .iter()
        .find(|m| m.back_color.is_some())
        .unwrap();
    assert!(std::sync::Arc::ptr_eq(&ribbon.mesh, &kept.mesh));
    // without the ribbon, no such mesh
    let plain = builder(
        &path,
        std::sync::Arc::new(Model::builtin_plane().mesh),
        bare(vec![Method::Banked]),
    );
    assert!(
        plain
            .scene_at(2.0, camera, (400, 300))
            .meshes
            .iter()
            .all(|m| m.back_color.is_none())
    );
}

/// Pixels in the exact pose's translucent ghost over the light background (grey-blue).
fn ghost_pixels(p: &Picture) -> usize {
    let mut n = 0;
    for y in 0..p.height {
        for x in 0..p.width {
            let [r, g, b, _] = p.pixel(x, y).map(i32::from);
            if (150..=215).contains(&r) && (6..=30).contains(&(b - r)) && g >= r && g <= b {
                n += 1;
            }
        }
    }
    n
}

#[test]
fn a_keyed_scene_draws_the_exact_pose_as_a_ghost() {
    let Some(mut r) = renderer() else { return };
    let path = Path::new(builtin::spiral());
    let model = Model::builtin_plane().mesh.centred_and_scaled(6.0);
    let b = builder(&path, std::sync::Arc::new(model), bare(vec![Method::Rmf]));
    let (w, h) = (400, 300);
    let u = 4.5;
    // framed on the model, from above
    let p = path.position(u);
    let camera = pathfollow_render::Camera::framing(
        p - glam::DVec3::splat(4.0),
        p + glam::DVec3::splat(4.0),
        glam::DVec3::new(0.3, 1.0, 0.2),
        w as f64 / h as f64,
    );
    let exact = b.orientation_at(u).rotation;
    // the interpolated pose a quarter turn off about the nose
    let turned = exact * glam::DQuat::from_rotation_z(std::f64::consts::FRAC_PI_2);
    let plain = picture(&mut r, &b.scene_at(u, camera, (w, h)), w, h);
    let keyed = picture(
        &mut r,
        &b.scene_with(
            u,
            camera,
            (w, h),
            &pathfollow_render::Overlays {
                keyed: Some(&|_| turned),
                ..Default::default()
            },
        ),
        w,
        h,
    );
    if let Some(dir) = std::env::var_os("PATHFOLLOW_PICTURES") {
        let file = std::path::Path::new(&dir).join("keyed-ghost.png");
        std::fs::write(file, pathfollow_render::encode::png(&keyed).unwrap()).unwrap();
    }
    let (before, after) = (ghost_pixels(&plain), ghost_pixels(&keyed));
    assert!(
        after > before + 100,
        "ghost pixels: {before} without keys, {after} with them"
    );
    // the solid model is the turned one: its silhouette differs from the exact pose's
    let (_, _, n_plain) = model_pixels(&plain);
    let (_, _, n_keyed) = model_pixels(&keyed);
    assert!(n_keyed > 50 && n_plain > 50);
    assert_ne!(plain, keyed);
}

/// A builder for an edit of a short stretch ([`SceneBuilder::edited`], what the viewer uses
/// while a point is dragged) draws the picture a builder made anew for the edited path
/// draws: the stretch's lines are made again, the rest is the one layer kept while the
/// drag goes on (the same static lines, frame after frame).
#[test]
fn an_edited_stretch_draws_what_a_new_builder_draws() {
    let Some(mut r) = renderer() else { return };
    let path = walk(400);
    let model = std::sync::Arc::new(Model::builtin_plane().mesh.sized_for_path(&path, 0.05));
    // the grid follows the path's box, which an edit may change: without it here; nothing
    // thinned, so that no mark or tangent is left out in another order at the stretch's ends
    let options = SceneOptions {
        path: PathOptions {
            grid: false,
            thin: false,
            ..PathOptions::default()
        },
        ..SceneOptions::default()
    };
    let base = builder(&path, model.clone(), options.clone());
    let (w, h) = (480, 360);
    let camera = base.default_camera(w as f64 / h as f64);
    let mut target = r.target(w, h, TargetUse::Read).unwrap();
    let mut drawn = |scene: &Scene| {
        r.draw(scene, &mut target).unwrap();
        target.read().unwrap()
    };
    let mut statics = Vec::new();
    let mut edited_builder = base;
    for step in 1..=3 {
        // point 200 dragged a little further each frame (four segments change)
        let mut points = path.curve().control_points().to_vec();
        points[200] += glam::DVec3::new(3.0, -2.0, 1.5) * f64::from(step);
        let moved = Path::new(pathfollow_core::UniformCubicBSpline::new(points, false).unwrap());
        let methods = EveryMethod::new(&moved, &FrameOptions::default());
        edited_builder = edited_builder.edited(&methods).expect("a short stretch");
        let scene = edited_builder.scene_at(100.0, camera, (w, h));
        statics.push(scene.static_lines.clone());
        let edited = drawn(&scene);
        let anew = builder(&moved, model.clone(), options.clone());
        let fresh = drawn(&anew.scene_at(100.0, camera, (w, h)));
        let differing = edited
            .rgba
            .chunks(4)
            .zip(fresh.rgba.chunks(4))
            .filter(|(p, q)| p.iter().zip(q.iter()).any(|(a, b)| a.abs_diff(*b) > 40))
            .count();
        // a handful where a line meets one at the same depth (21 here with the default
        // framing; with the lines before the edit, about 450 differ)
        assert!(
            differing <= 30,
            "step {step}: {differing} of {} pixels differ from a new builder's",
            w * h
        );
    }
    assert!(
        std::sync::Arc::ptr_eq(&statics[1], &statics[2]),
        "one layer of static lines for the drag"
    );
    // what changes along the whole path is made anew
    let coloured = builder(
        &path,
        model,
        SceneOptions {
            path: PathOptions {
                curve_color: Some(pathfollow_core::compare::Measure::Twist),
                ..PathOptions::default()
            },
            ..SceneOptions::default()
        },
    );
    let methods = EveryMethod::new(&path, &FrameOptions::default());
    assert!(coloured.edited(&methods).is_none());
}

#[test]
fn a_big_model_is_drawn_simplified_within_a_pixel_of_the_whole() {
    let Some(mut r) = renderer() else { return };
    let path = Path::new(builtin::spiral());
    // 319,200 triangles, big in the picture and small
    let full = Arc::new(Mesh::uv_sphere(400).centred_and_scaled(3.0));
    let b = builder(&path, full.clone(), bare(vec![Method::Rmf]));
    let (w, h) = (400, 300);
    let far = b.default_camera(w as f64 / h as f64);
    let target = path.position(4.5);
    let near = Camera {
        eye: target + (far.eye - far.target).normalize() * 12.0,
        target,
        ..far
    };
    let mut drawn = Vec::new();
    for camera in [far, near] {
        let scene = b.scene_at(4.5, camera, (w, h));
        let simplified = scene.meshes[0].mesh.triangle_count();
        drawn.push(simplified);
        let mut whole = scene.clone();
        whole.meshes[0].mesh = full.clone();
        let (a, d) = (picture(&mut r, &scene, w, h), picture(&mut r, &whole, w, h));
        let model = model_pixels(&d).2;
        assert!(model > 50, "the sphere shows ({model} pixels)");
        // the outline may move a pixel: pixels that differ much lie at the model's edge
        let differing = (0..h)
            .flat_map(|y| (0..w).map(move |x| (x, y)))
            .filter(|&(x, y)| (0..3).any(|k| a.pixel(x, y)[k].abs_diff(d.pixel(x, y)[k]) > 48))
            .count();
        assert!(
            differing * 20 <= model,
            "{differing} pixels differ much of the model's {model} ({simplified} triangles)"
        );
    }
    // far away it takes a small part of the triangles; close up more, and still a small
    // part: a smooth surface's vertices may slide along it by more than half a pixel
    assert!(drawn[0] * 20 < full.triangle_count(), "{drawn:?}");
    assert!(
        drawn[1] > drawn[0] && drawn[1] * 5 < full.triangle_count(),
        "{drawn:?}"
    );
}
