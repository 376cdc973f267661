//! The editor's geometry in view space, without egui: where a view is in the window
//! ([`ViewGeometry`]), rays through window points, the tilt ring ([`Ring`]), hit tests of
//! handles, and the thinning of crowded handles. Window points are `glam::Vec2` in egui's
//! points (logical pixels), `x` right and `y` down from the window's top left.

use glam::{DVec3, Vec2};
use pathfollow_core::Path;
use pathfollow_core::edit::Polygon;
use pathfollow_render::Camera;
use pathfollow_render::lod::ScreenMap;

use super::Edited;

/// Pointer distance, points, within which a handle is hit.
pub(super) const PICK_RADIUS: f32 = 9.0;
/// Handles are drawn at most one per square of this size, points (a long path's points
/// crowd), the selected and the hovered always.
const HANDLE_CELL: f32 = 4.0;
/// Handles drawn at most in one view: where more would show, the squares grow (a
/// 100,000-point path shows its shape by its curve, not by 100,000 circles).
const MAX_HANDLES: usize = 500;

/// An axis-aligned rectangle of the window, points: `min` its top left, `max` its bottom
/// right.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ScreenRect {
    /// The top left corner.
    pub(crate) min: Vec2,
    /// The bottom right corner.
    pub(crate) max: Vec2,
}

impl ScreenRect {
    /// The rectangle with corners `a` and `b`, in any order.
    pub(super) fn from_corners(a: Vec2, b: Vec2) -> ScreenRect {
        ScreenRect {
            min: a.min(b),
            max: a.max(b),
        }
    }

    /// Its size, points.
    pub(super) fn size(&self) -> Vec2 {
        self.max - self.min
    }

    /// Whether `p` is inside (edges included).
    pub(super) fn contains(&self, p: Vec2) -> bool {
        p.cmpge(self.min).all() && p.cmple(self.max).all()
    }
}

/// One 3D view as the editor needs it: where it is in the window and its camera.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ViewGeometry {
    /// The view's rectangle in the window, points.
    pub(crate) rect: ScreenRect,
    /// The camera the view is drawn with.
    pub(crate) camera: Camera,
    /// The size of the picture drawn into the rectangle, pixels.
    pub(crate) size: (u32, u32),
    /// Where world points land in that picture (made once: every handle is projected
    /// through it every frame).
    screen: ScreenMap,
}

impl ViewGeometry {
    /// The geometry of a view drawn at `size` pixels into `rect` by `camera`.
    pub(crate) fn new(rect: ScreenRect, camera: Camera, size: (u32, u32)) -> ViewGeometry {
        ViewGeometry {
            rect,
            camera,
            size,
            screen: ScreenMap::new(&camera, size.0, size.1),
        }
    }

    /// Where `p` shows in the window, or `None` behind the camera: its pixel in the
    /// picture ([`ScreenMap::project`]), scaled to the rectangle.
    pub(crate) fn project(&self, p: DVec3) -> Option<Vec2> {
        let pixel = self.screen.project(p)?;
        let (w, h) = (f64::from(self.size.0), f64::from(self.size.1));
        let scale = self.rect.size();
        Some(Vec2::new(
            self.rect.min.x + (pixel.x / w) as f32 * scale.x,
            self.rect.min.y + (pixel.y / h) as f32 * scale.y,
        ))
    }

    /// The ray from the eye through window point `at`: origin and direction.
    pub(super) fn ray(&self, at: Vec2) -> (DVec3, DVec3) {
        let (w, h) = self.size;
        let scale = self.rect.size();
        let x = f64::from((at.x - self.rect.min.x) / scale.x) * f64::from(w);
        let y = f64::from((at.y - self.rect.min.y) / scale.y) * f64::from(h);
        self.camera.ray(x, y, w, h)
    }

    /// The view direction, unit.
    pub(super) fn forward(&self) -> DVec3 {
        (self.camera.target - self.camera.eye).normalize_or(DVec3::NEG_Z)
    }

    /// The `u` of the curve point of `path` nearest `at` on the screen, where it is within
    /// 40 points: samples along the whole path (at most about 200,000), then a ternary
    /// search about the best.
    pub(super) fn nearest_u(&self, at: Vec2, path: &Path) -> Option<f64> {
        let segments = path.curve().segment_count();
        let per = (200_000 / segments).clamp(2, 64);
        let mut best: Option<(f32, f64)> = None;
        for k in 0..=segments * per {
            let u = k as f64 / per as f64;
            if let Some(p) = self.project(path.position(u)) {
                let d = p.distance_squared(at);
                if best.is_none_or(|(b, _)| d < b) {
                    best = Some((d, u));
                }
            }
        }
        let (mut lo, mut hi) = best.map(|(_, u)| (u - 1.0 / per as f64, u + 1.0 / per as f64))?;
        lo = lo.max(0.0);
        hi = hi.min(path.u_max());
        let dist = |u: f64| {
            self.project(path.position(u))
                .map_or(f32::INFINITY, |p| p.distance_squared(at))
        };
        for _ in 0..40 {
            let (a, b) = (lo + (hi - lo) / 3.0, hi - (hi - lo) / 3.0);
            if dist(a) < dist(b) {
                hi = b;
            } else {
                lo = a;
            }
        }
        let u = 0.5 * (lo + hi);
        (dist(u).sqrt() < 40.0).then_some(u)
    }
}

/// A world axis a move is locked to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Axis {
    /// World `+X`.
    X,
    /// World `+Y`.
    Y,
    /// World `+Z`.
    Z,
}

impl Axis {
    /// The unit vector along it.
    pub(super) fn vector(self) -> DVec3 {
        match self {
            Axis::X => DVec3::X,
            Axis::Y => DVec3::Y,
            Axis::Z => DVec3::Z,
        }
    }

    /// Its name, as the view's label writes it.
    pub(super) fn name(self) -> &'static str {
        match self {
            Axis::X => "X",
            Axis::Y => "Y",
            Axis::Z => "Z",
        }
    }
}

/// The tilt ring of a point: a circle about the tangent at the curve point it pulls most
/// (a through point: the curve point it is).
#[derive(Debug, Clone, Copy)]
pub(super) struct Ring {
    /// The curve point it is about.
    pub(super) center: DVec3,
    /// The frame's left there (the ring's plane with `y`).
    x: DVec3,
    /// The frame's up there.
    y: DVec3,
    /// The tangent (the ring's axis).
    forward: DVec3,
    /// World units.
    radius: f64,
}

impl Ring {
    /// The ring of point `index` on `shown`'s path.
    pub(super) fn of(index: usize, polygon: &Polygon, shown: &Edited<'_>) -> Ring {
        let path = shown.path;
        let n = polygon.len();
        // r_i weighs most (2/3) at the start of the segment it is the second point of;
        // through point k is the curve's point at u = k, where its tilt is reached
        let u = if polygon.is_through() {
            (index as f64).min(path.u_max())
        } else if polygon.is_closed() {
            ((index + n - 1) % n) as f64
        } else {
            (index as f64 - 1.0).clamp(0.0, path.u_max())
        };
        let frame = shown.methods.get(shown.method).at(u).frame;
        Ring {
            center: path.position(u),
            x: frame.left(),
            y: frame.up,
            forward: frame.forward,
            radius: shown.model_size * 0.9,
        }
    }

    /// The angle about the tangent of the ray `(origin, dir)`, radians from the frame's
    /// left towards its up, where the ray meets the ring's plane.
    pub(super) fn angle(&self, (origin, dir): (DVec3, DVec3)) -> Option<f64> {
        let hit = plane_hit(origin, dir, self.center, self.forward)?;
        let d = hit - self.center;
        Some(d.dot(self.y).atan2(d.dot(self.x)))
    }

    /// The ring's point at `angle` (radians from the left towards the up).
    pub(super) fn point(&self, angle: f64) -> DVec3 {
        self.center + (self.x * angle.cos() + self.y * angle.sin()) * self.radius
    }

    /// Where its knob is: the point straight up.
    pub(super) fn knob(&self) -> DVec3 {
        self.point(std::f64::consts::FRAC_PI_2)
    }
}

/// Where the ray `origin + t dir` (`t > 0`) meets the plane through `at` with normal
/// `normal`.
pub(super) fn plane_hit(origin: DVec3, dir: DVec3, at: DVec3, normal: DVec3) -> Option<DVec3> {
    let denom = dir.dot(normal);
    if denom.abs() < 1e-12 {
        return None;
    }
    let t = (at - origin).dot(normal) / denom;
    (t > 0.0).then(|| origin + dir * t)
}

/// The point of the line `at + s axis` nearest the ray `origin + t dir` (the closest
/// points of two lines).
pub(super) fn nearest_on_axis(origin: DVec3, dir: DVec3, at: DVec3, axis: DVec3) -> DVec3 {
    let w = at - origin;
    let (a, b, c) = (axis.dot(axis), axis.dot(dir), dir.dot(dir));
    let (d, e) = (axis.dot(w), dir.dot(w));
    let denom = a * c - b * b;
    if denom.abs() < 1e-12 {
        return at;
    }
    let s = (b * e - c * d) / denom;
    at + axis * s
}

/// The nearest of `places` (handle places of one view, `None` for one not shown) within
/// [`PICK_RADIUS`] of `at`.
pub(super) fn handle_at(places: &[Option<Vec2>], at: Vec2) -> Option<usize> {
    let mut best: Option<(f32, usize)> = None;
    for (i, p) in places.iter().enumerate() {
        if let Some(p) = p {
            let d = p.distance(at);
            if d <= PICK_RADIUS && best.is_none_or(|(b, _)| d < b) {
                best = Some((d, i));
            }
        }
    }
    best.map(|(_, i)| i)
}

/// The handles to draw of `places` (index and place) in `rect`: one per square of
/// [`HANDLE_CELL`] points, the squares doubled until at most [`MAX_HANDLES`] are left
/// (cost: a pass over the points per doubling, a few at most).
pub(super) fn thinned(
    places: impl Iterator<Item = (usize, Vec2)> + Clone,
    rect: ScreenRect,
) -> Vec<(usize, Vec2)> {
    let mut cell = HANDLE_CELL;
    let size = rect.size();
    loop {
        let cols = (size.x / cell) as usize + 1;
        let rows = (size.y / cell) as usize + 1;
        let mut taken = vec![false; cols * rows];
        let mut out = Vec::new();
        for (i, p) in places.clone() {
            let c = ((p.x - rect.min.x).max(0.0) / cell) as usize;
            let r = ((p.y - rect.min.y).max(0.0) / cell) as usize;
            let k = r.min(rows - 1) * cols + c.min(cols - 1);
            if !taken[k] {
                taken[k] = true;
                out.push((i, p));
                if out.len() > MAX_HANDLES {
                    break;
                }
            }
        }
        if out.len() <= MAX_HANDLES || cell > 256.0 {
            return out;
        }
        cell *= 2.0;
    }
}

/// A round grid step near `x`: 1, 2 or 5 times a power of ten.
pub(super) fn nice_step(x: f64) -> f64 {
    let p = 10f64.powf(x.log10().floor());
    let m = x / p;
    p * if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    }
}
