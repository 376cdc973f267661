//! Level of detail for long paths: the lines of the curve, its control polygon, the marks of
//! the control points and the tangent segments as one camera sees them in a picture of one
//! size, so that what is drawn grows with the picture and not with the path.
//!
//! - A [`SegmentTree`] holds the bounding box of every segment's control points (a segment
//!   lies in their convex hull) and of every run of `2^k` segments. Walking it from the root
//!   for a camera skips every box outside the view frustum and collapses every box whose
//!   picture is at most half of [`CURVE_TOLERANCE_PX`] across (corner to corner) into one
//!   straight piece: the walk visits at most the segments that are seen and larger than
//!   that.
//! - A segment that is seen is flattened to half the tolerance from an error bound in
//!   screen space: its Bézier
//!   control points `b0..b3` projected to pixels give `|q''| <= 6 max(|b0 - 2 b1 + b2|,
//!   |b1 - 2 b2 + b3|)`, and `n` equal pieces of a curve stand at most `max|q''| / (8 n²)`
//!   from it, so `n = ⌈√(0.75 d / tol)⌉` (the perspective divide is allowed for by the ratio
//!   of the largest to the smallest `w` of the control points, squared). A segment that
//!   reaches behind the camera cannot be measured on screen and gets
//!   [`UNMEASURED_PIECES_PER_SEGMENT`] pieces, which the GPU clips.
//! - Vertices that a straight piece between their neighbours stands for within the other
//!   half of the tolerance are merged away (a plain curve only; a coloured one keeps its
//!   pieces for their colours), so that a smooth curve of many tiny segments is drawn with
//!   pieces as long as its bending allows. The drawn curve stays within
//!   [`CURVE_TOLERANCE_PX`] of the exact one on screen.
//! - The control polygon keeps a vertex only where it stands at least
//!   [`POLYGON_SPACING_PX`] from the last one kept; control point marks and tangent segments
//!   keep at most one a cell of [`MARK_SPACING_PX`] and [`TANGENT_SPACING_PX`] pixels.
//!   [`PathLineOptions::thin`] off draws every one of them.
//!
//! Everything here is a function of the path, the options, the camera and the picture
//! size, in that order of segments: the same inputs give the same lines.

use glam::{DMat4, DVec2, DVec3, DVec4};
use pathfollow_core::Path;
use pathfollow_core::curve::UniformCubicBSpline;

use crate::camera::Camera;
use crate::scene::{Color, Line, colors, widths};

/// The largest distance on screen, in pixels, between the drawn curve and the exact one.
pub const CURVE_TOLERANCE_PX: f64 = 0.25;

/// The thinned control polygon keeps a vertex where it stands at least this far, in
/// pixels, from the last one kept.
pub const POLYGON_SPACING_PX: f64 = 2.0;

/// At most one control point mark a square cell of this side, pixels.
pub const MARK_SPACING_PX: f64 = 8.0;

/// At most one tangent segment (by its foot) a square cell of this side, pixels.
pub const TANGENT_SPACING_PX: f64 = 6.0;

/// The most straight pieces a segment is drawn with (a close-up of a tight bend).
pub const MAX_PIECES_PER_SEGMENT: usize = 256;

/// Straight pieces of a segment that reaches behind the camera, where no screen-space bound
/// can be taken.
pub const UNMEASURED_PIECES_PER_SEGMENT: usize = 48;

/// An axis-aligned box, world units.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Aabb {
    lo: DVec3,
    hi: DVec3,
}

impl Aabb {
    fn of(points: &[DVec3]) -> Aabb {
        let (mut lo, mut hi) = (points[0], points[0]);
        for p in &points[1..] {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
        Aabb { lo, hi }
    }

    fn union(self, other: Aabb) -> Aabb {
        Aabb {
            lo: self.lo.min(other.lo),
            hi: self.hi.max(other.hi),
        }
    }
}

/// Bounding boxes of the segments (of their four control points each, which hold the
/// segment and its part of the control polygon) and of runs of `2^k` consecutive
/// segments: a binary tree over the segment numbers, `2n` boxes for `n` segments.
#[derive(Debug, Clone)]
pub struct SegmentTree {
    /// `levels[0][s]` is segment `s`'s box (0-based); `levels[k][i]` holds `levels[k - 1][2i]`
    /// and `levels[k - 1][2i + 1]`. The last level has one box.
    levels: Vec<Vec<Aabb>>,
}

impl SegmentTree {
    /// The tree of `curve`'s segments, in `O(n)`.
    #[must_use]
    pub fn new(curve: &UniformCubicBSpline) -> SegmentTree {
        let leaves: Vec<Aabb> = (1..=curve.segment_count())
            .map(|s| Aabb::of(&curve.segment_control_points(s)))
            .collect();
        let mut levels = vec![leaves];
        while levels.last().is_some_and(|l| l.len() > 1) {
            let below = levels.last().expect("a level");
            let up = below
                .chunks(2)
                .map(|pair| pair.iter().copied().reduce(Aabb::union).expect("one"))
                .collect();
            levels.push(up);
        }
        SegmentTree { levels }
    }

    /// The number of segments.
    #[must_use]
    pub fn segments(&self) -> usize {
        self.levels[0].len()
    }
}

/// Where world points land in a picture: a camera and a picture size.
#[derive(Debug, Clone, Copy)]
pub struct ScreenMap {
    view_proj: DMat4,
    size: DVec2,
}

impl ScreenMap {
    /// `camera` seeing a picture of `width x height` pixels.
    #[must_use]
    pub fn new(camera: &Camera, width: u32, height: u32) -> ScreenMap {
        let (w, h) = (f64::from(width.max(1)), f64::from(height.max(1)));
        ScreenMap {
            view_proj: camera.view_projection(w / h),
            size: DVec2::new(w, h),
        }
    }

    fn clip(&self, p: DVec3) -> DVec4 {
        self.view_proj * p.extend(1.0)
    }

    /// Pixel coordinates (x right, y down) of a clip-space point in front of the camera.
    fn pixel(&self, c: DVec4) -> DVec2 {
        let ndc = DVec2::new(c.x, c.y) / c.w;
        DVec2::new(
            (ndc.x * 0.5 + 0.5) * self.size.x,
            (0.5 - ndc.y * 0.5) * self.size.y,
        )
    }

    /// Pixel coordinates of `p`, or `None` in front of the near plane's far side (behind
    /// the camera or too close to measure).
    #[must_use]
    pub fn project(&self, p: DVec3) -> Option<DVec2> {
        let c = self.clip(p);
        (c.z >= 0.0 && c.w > 0.0).then(|| self.pixel(c))
    }

    /// How a box shows in the picture.
    fn see(&self, b: &Aabb) -> Seen {
        // clip space is affine in the point: the corners from one product and three steps
        let base = self.clip(b.lo);
        let d = b.hi - b.lo;
        let steps = [
            self.view_proj.x_axis * d.x,
            self.view_proj.y_axis * d.y,
            self.view_proj.z_axis * d.z,
        ];
        let mut outside = [true; 6];
        let mut measurable = true;
        let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
        for corner in 0..8 {
            let mut c = base;
            for (axis, step) in steps.iter().enumerate() {
                if corner & (1 << axis) != 0 {
                    c += *step;
                }
            }
            outside[0] &= c.x < -c.w;
            outside[1] &= c.x > c.w;
            outside[2] &= c.y < -c.w;
            outside[3] &= c.y > c.w;
            outside[4] &= c.z < 0.0;
            outside[5] &= c.z > c.w;
            if c.z < 0.0 || c.w <= 0.0 {
                measurable = false;
            } else {
                let p = self.pixel(c);
                lo = lo.min(p);
                hi = hi.max(p);
            }
        }
        if outside.iter().any(|&o| o) {
            Seen::Hidden
        } else if measurable && (hi - lo).length() <= CURVE_TOLERANCE_PX / 2.0 {
            Seen::Tiny
        } else {
            Seen::Large { measurable }
        }
    }

    /// The cell of a grid of `cell`-pixel squares that `p` falls in, `None` off the picture.
    fn cell(&self, p: DVec2, cell: f64) -> Option<usize> {
        if p.x < 0.0 || p.y < 0.0 || p.x >= self.size.x || p.y >= self.size.y {
            return None;
        }
        let columns = (self.size.x / cell).ceil() as usize;
        Some((p.y / cell) as usize * columns + (p.x / cell) as usize)
    }

    fn cells(&self, cell: f64) -> usize {
        ((self.size.x / cell).ceil() * (self.size.y / cell).ceil()) as usize
    }
}

/// How a box of the tree shows.
enum Seen {
    /// Wholly outside the view frustum.
    Hidden,
    /// At most the curve tolerance across.
    Tiny,
    /// Larger, or reaching behind the camera (`measurable` false).
    Large { measurable: bool },
}

/// What the walk of the tree finds, in order of segments.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Piece {
    /// One segment (0-based) in view.
    Segment { segment: usize, measurable: bool },
    /// Segments `first..end`, together at most the tolerance across.
    Tiny { first: usize, end: usize },
}

impl Piece {
    /// The control points (unwrapped indices) of the segments of this piece.
    fn control_points(self) -> (usize, usize) {
        match self {
            Piece::Segment { segment, .. } => (segment, segment + 3),
            Piece::Tiny { first, end } => (first, end + 2),
        }
    }
}

/// The seen pieces of the path, in order.
fn walk(tree: &SegmentTree, screen: &ScreenMap) -> Vec<Piece> {
    let mut pieces = Vec::new();
    let top = tree.levels.len() - 1;
    // (level, index) still to look at, the next one last
    let mut stack = vec![(top, 0usize)];
    while let Some((level, index)) = stack.pop() {
        let first = index << level;
        match screen.see(&tree.levels[level][index]) {
            Seen::Hidden => {}
            Seen::Tiny => pieces.push(Piece::Tiny {
                first,
                end: ((index + 1) << level).min(tree.segments()),
            }),
            Seen::Large { measurable } if level == 0 => pieces.push(Piece::Segment {
                segment: first,
                measurable,
            }),
            Seen::Large { .. } => {
                let below = &tree.levels[level - 1];
                for child in [2 * index + 1, 2 * index] {
                    if child < below.len() {
                        stack.push((level - 1, child));
                    }
                }
            }
        }
    }
    pieces
}

/// The straight pieces that keep segment `segment` within half of [`CURVE_TOLERANCE_PX`] on
/// screen.
fn pieces_for(curve: &UniformCubicBSpline, segment: usize, screen: &ScreenMap) -> usize {
    let clip = curve.segment_bezier(segment + 1).map(|b| screen.clip(b));
    let q = clip.map(|c| screen.pixel(c));
    let second = (q[0] - 2.0 * q[1] + q[2])
        .length()
        .max((q[1] - 2.0 * q[2] + q[3]).length());
    let (w_min, w_max) = clip.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), c| {
        (lo.min(c.w), hi.max(c.w))
    });
    let perspective = (w_max / w_min).powi(2);
    // half the tolerance: merging may use the other half
    let n = (0.75 * second * perspective / (CURVE_TOLERANCE_PX / 2.0))
        .sqrt()
        .ceil();
    if n.is_finite() {
        (n as usize).clamp(1, MAX_PIECES_PER_SEGMENT)
    } else {
        UNMEASURED_PIECES_PER_SEGMENT
    }
}

/// What [`path_lines`] draws of the path besides the curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathLineOptions {
    /// The control polygon and the marks (crosses) of the control points.
    pub control_polygon: bool,
    /// Half the arm of a control point's cross, world units.
    pub cross_half: f64,
    /// Tangent segments per segment (0: none), as [`Path::tangent_segments`].
    pub tangents_per_segment: usize,
    /// Length factor of the tangent segments.
    pub tangent_scale: f64,
    /// Thin out polygon vertices, marks and tangent segments that would stand closer than a
    /// few pixels; `false` draws every one.
    pub thin: bool,
}

/// Appends to `out` the lines of `path` as `screen` sees it: the curve (its pieces coloured
/// by `colour(u)` at their middle, or in the curve colour), then the control polygon and
/// marks, then the tangent segments. See the module documentation.
pub fn path_lines(
    path: &Path,
    tree: &SegmentTree,
    screen: &ScreenMap,
    options: &PathLineOptions,
    colour: Option<&dyn Fn(f64) -> Color>,
    out: &mut Vec<Line>,
) {
    let curve = path.curve();
    let pieces = walk(tree, screen);
    let colour_at = |u: f64| colour.map_or(colors::CURVE, |f| f(u));
    for run in curve_polylines(curve, &pieces, screen, colour.is_none()) {
        for w in run.windows(2) {
            let ((u0, a), (u1, b)) = (w[0], w[1]);
            out.push(Line {
                a,
                b,
                color: colour_at(0.5 * (u0 + u1)),
                width: widths::CURVE,
            });
        }
    }
    if options.control_polygon {
        control_polygon(curve, &pieces, screen, options, out);
    }
    if options.tangents_per_segment > 0 {
        tangents(path, &pieces, screen, options, out);
    }
}

/// The most vertices one straight piece of the merged curve may stand for (a bound on
/// the merge's work, which checks each of them against the chord).
const MAX_MERGED: usize = 64;

/// The drawn curve: polylines of `(u, point)` vertices, one per stretch of seen pieces in a
/// row (a hidden part breaks it). Seen segments are flattened and tiny runs collapsed to
/// half the tolerance; with `merge`, vertices a straight piece can stand for within the
/// other half are dropped ([`merge_collinear`]), so that a smooth curve of many tiny
/// segments is drawn with pieces as long as its bending allows, not one per segment.
fn curve_polylines(
    curve: &UniformCubicBSpline,
    pieces: &[Piece],
    screen: &ScreenMap,
    merge: bool,
) -> Vec<Vec<(f64, DVec3)>> {
    let mut runs: Vec<Vec<(f64, DVec3)>> = Vec::new();
    // the segment the current run ends before
    let mut run_end: Option<usize> = None;
    for &piece in pieces {
        let (first, n, end) = match piece {
            Piece::Segment {
                segment,
                measurable,
            } => {
                let n = if measurable {
                    pieces_for(curve, segment, screen)
                } else {
                    UNMEASURED_PIECES_PER_SEGMENT
                };
                (segment, n, segment + 1)
            }
            // a tiny run is one piece from its start to its end
            Piece::Tiny { first, end } => (first, 1, end),
        };
        if run_end != Some(first) {
            runs.push(vec![(first as f64, curve.segment_position(first, 0.0))]);
        }
        let run = runs.last_mut().expect("a run");
        let span = (end - first) as f64;
        for k in 1..=n {
            let point = if k == n {
                curve.segment_position(end - 1, 1.0)
            } else {
                curve.segment_position(first, k as f64 / n as f64)
            };
            run.push((first as f64 + span * k as f64 / n as f64, point));
        }
        run_end = Some(end);
    }
    if merge {
        for run in &mut runs {
            *run = merge_collinear(run, screen);
        }
    }
    runs
}

/// `run` without the vertices that a straight piece between its neighbours kept stands
/// for within half the tolerance on screen (greedy: each piece reaches as far as it can,
/// over at most [`MAX_MERGED`] vertices). A vertex that cannot be projected is kept.
fn merge_collinear(run: &[(f64, DVec3)], screen: &ScreenMap) -> Vec<(f64, DVec3)> {
    let pixels: Vec<Option<DVec2>> = run.iter().map(|&(_, p)| screen.project(p)).collect();
    let tolerance = CURVE_TOLERANCE_PX / 2.0;
    let mut kept = vec![run[0]];
    let mut anchor = 0;
    let mut i = 1;
    while i < run.len() {
        // can the piece from the anchor reach vertex i?
        let reaches = i - anchor <= MAX_MERGED
            && match (pixels[anchor], pixels[i]) {
                (Some(a), Some(b)) => (anchor + 1..i)
                    .all(|j| pixels[j].is_some_and(|q| distance_to_segment(q, a, b) <= tolerance)),
                _ => i == anchor + 1,
            };
        if reaches {
            i += 1;
        } else {
            // the piece ends at the vertex before, and the next starts there
            anchor = i - 1;
            kept.push(run[anchor]);
        }
    }
    if anchor + 1 < run.len() {
        kept.push(run[run.len() - 1]);
    }
    kept
}

/// The distance from `p` to the segment `a`-`b`, pixels.
fn distance_to_segment(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let d = b - a;
    let t = if d.length_squared() > 0.0 {
        ((p - a).dot(d) / d.length_squared()).clamp(0.0, 1.0)
    } else {
        0.0
    };
    p.distance(a + d * t)
}

/// The control polygon and the control points' crosses of the seen pieces.
fn control_polygon(
    curve: &UniformCubicBSpline,
    pieces: &[Piece],
    screen: &ScreenMap,
    options: &PathLineOptions,
    out: &mut Vec<Line>,
) {
    let points = curve.control_points();
    let n = points.len();
    // indices past the last wrap round a closed polygon: `n` is its closing vertex
    let last = if curve.is_closed() { n } else { n - 1 };
    let point = |j: usize| points[j % n];
    // runs of consecutive vertices, each drawn as one polyline
    let mut runs: Vec<Vec<usize>> = Vec::new();
    let mut run: Vec<usize> = Vec::new();
    let mut next = 0;
    for &piece in pieces {
        let (p0, p1) = piece.control_points();
        let p1 = p1.min(last);
        if !run.is_empty() && p0 > next {
            runs.push(std::mem::take(&mut run));
        }
        let start = p0.max(next);
        if start > p1 {
            continue;
        }
        if options.thin && matches!(piece, Piece::Tiny { .. }) {
            // all of it within the tolerance: its ends stand for it
            run.push(start);
            if p1 > start {
                run.push(p1);
            }
        } else {
            run.extend(start..=p1);
        }
        next = p1 + 1;
    }
    if !run.is_empty() {
        runs.push(run);
    }
    let mut marks = vec![
        false;
        if options.thin {
            screen.cells(MARK_SPACING_PX)
        } else {
            0
        }
    ];
    for run in &runs {
        let mut kept: Option<(usize, Option<DVec2>)> = None;
        for (i, &j) in run.iter().enumerate() {
            let p = point(j);
            let pixel = screen.project(p);
            let keep = match kept {
                None => true,
                Some((_, Some(last_pixel))) if options.thin && i + 1 < run.len() => {
                    pixel.is_none_or(|q| q.distance(last_pixel) >= POLYGON_SPACING_PX)
                }
                Some(_) => true,
            };
            if !keep {
                continue;
            }
            if let Some((previous, _)) = kept {
                out.push(Line {
                    a: point(previous),
                    b: p,
                    color: colors::CONTROL,
                    width: widths::CONTROL_POLYGON,
                });
            }
            kept = Some((j, pixel));
        }
        for &j in run {
            if j == n {
                continue; // the closing vertex is vertex 0
            }
            let p = point(j);
            if options.thin
                && let Some(q) = screen.project(p)
            {
                match screen.cell(q, MARK_SPACING_PX) {
                    Some(cell) if !marks[cell] => marks[cell] = true,
                    _ => continue,
                }
            }
            out.extend(Line::cross(
                p,
                options.cross_half,
                colors::CONTROL,
                widths::CONTROL_POINT,
            ));
        }
    }
}

/// The tangent segments of the seen segments (of every segment of a tiny run too where
/// nothing is thinned), feet at `per_segment` equal steps of `t` and the curve's end.
fn tangents(
    path: &Path,
    pieces: &[Piece],
    screen: &ScreenMap,
    options: &PathLineOptions,
    out: &mut Vec<Line>,
) {
    let curve = path.curve();
    let per = options.tangents_per_segment;
    let segments = curve.segment_count();
    let mut cells = vec![
        false;
        if options.thin {
            screen.cells(TANGENT_SPACING_PX)
        } else {
            0
        }
    ];
    let mut tangent = |u: f64| {
        let e = curve.eval(u);
        if options.thin
            && let Some(q) = screen.project(e.position)
        {
            match screen.cell(q, TANGENT_SPACING_PX) {
                Some(cell) if !cells[cell] => cells[cell] = true,
                _ => return,
            }
        }
        out.push(Line {
            a: e.position,
            b: e.position + e.d1 * options.tangent_scale,
            color: colors::TANGENT,
            width: widths::TANGENT,
        });
    };
    for &piece in pieces {
        let range = match piece {
            Piece::Segment { segment, .. } => segment..segment + 1,
            Piece::Tiny { .. } if options.thin => continue,
            Piece::Tiny { first, end } => first..end,
        };
        for segment in range {
            for k in 0..per {
                tangent(segment as f64 + k as f64 / per as f64);
            }
            if segment + 1 == segments {
                tangent(curve.u_max());
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use pathfollow_core::builtin;

    fn walk_path(points: usize, seed: u64) -> Path {
        let points = builtin::random_walk(points, seed, 0.5);
        Path::new(UniformCubicBSpline::new(points, false).unwrap())
    }

    fn options() -> PathLineOptions {
        PathLineOptions {
            control_polygon: true,
            cross_half: 0.05,
            tangents_per_segment: 4,
            tangent_scale: 0.4,
            thin: true,
        }
    }

    /// Every densely sampled point of the curve lies within the tolerance of the drawn
    /// piece over its `u` (half of it before merging: flattening and collapsing have that
    /// half, merging the other); returns how many points were checked.
    fn assert_within_tolerance(path: &Path, camera: &Camera, width: u32, height: u32) -> usize {
        let screen = ScreenMap::new(camera, width, height);
        let tree = SegmentTree::new(path.curve());
        let curve = path.curve();
        let pieces = walk(&tree, &screen);
        // segments reaching behind the camera have no screen bound (a fixed count of pieces)
        let unmeasured: Vec<usize> = pieces
            .iter()
            .filter_map(|p| match p {
                Piece::Segment {
                    segment,
                    measurable: false,
                } => Some(*segment),
                _ => None,
            })
            .collect();
        let mut checked = 0;
        for (merge, tolerance) in [
            (false, CURVE_TOLERANCE_PX / 2.0),
            (true, CURVE_TOLERANCE_PX),
        ] {
            for run in curve_polylines(curve, &pieces, &screen, merge) {
                for w in run.windows(2) {
                    let ((u0, p0), (u1, p1)) = (w[0], w[1]);
                    let (Some(a), Some(b)) = (screen.project(p0), screen.project(p1)) else {
                        continue;
                    };
                    if unmeasured
                        .iter()
                        .any(|&s| (s as f64) < u1 && u0 < (s + 1) as f64)
                    {
                        continue;
                    }
                    let samples = 64 * ((u1 - u0).ceil() as usize).max(1);
                    for k in 0..=samples {
                        let u = u0 + (u1 - u0) * k as f64 / samples as f64;
                        let Some(q) = screen.project(curve.position(u)) else {
                            continue;
                        };
                        let d = distance_to_segment(q, a, b);
                        assert!(
                            d <= tolerance,
                            "u {u} (piece {u0}..{u1}, merged {merge}): {d} px off the drawn curve"
                        );
                        checked += 1;
                    }
                }
            }
        }
        checked
    }

    /// On a smooth path of many tiny segments, merging draws far fewer pieces.
    #[test]
    fn tiny_segments_of_a_smooth_curve_merge_into_long_pieces() {
        let points: Vec<DVec3> = (0..20_000)
            .map(|i| {
                let t = f64::from(i) / 20_000.0 * std::f64::consts::TAU;
                DVec3::new(t.cos(), t.sin(), 0.3 * (3.0 * t).sin())
            })
            .collect();
        let path = Path::new(UniformCubicBSpline::new(points, true).unwrap());
        let camera = framing(&path, 640, 480);
        let screen = ScreenMap::new(&camera, 640, 480);
        let pieces = walk(&SegmentTree::new(path.curve()), &screen);
        let count = |merge: bool| -> usize {
            curve_polylines(path.curve(), &pieces, &screen, merge)
                .iter()
                .map(|r| r.len() - 1)
                .sum()
        };
        let (unmerged, merged) = (count(false), count(true));
        assert!(
            merged * 5 < unmerged,
            "{merged} pieces merged against {unmerged}"
        );
        assert_within_tolerance(&path, &camera, 640, 480);
    }

    #[test]
    fn flattened_curve_stays_within_a_quarter_pixel() {
        let spiral = Path::new(builtin::spiral());
        let walk = walk_path(300, 7);
        for path in [&spiral, &walk] {
            let mut checked = [0; 4];
            let (lo, hi) = path.curve().bounding_box();
            let centre = 0.5 * (lo + hi);
            let radius = 0.5 * (hi - lo).length();
            for from in [DVec3::new(0.5, 0.6, 1.0), DVec3::new(-1.0, 0.2, 0.1)] {
                // far (all of it seen), close (strong perspective, parts behind), and so far
                // that runs of segments collapse below the tolerance
                for (k, distance) in [3.0, 0.6, 0.15, 3000.0].into_iter().enumerate() {
                    let camera = Camera {
                        eye: centre + from.normalize() * radius * distance,
                        target: centre,
                        up: DVec3::Y,
                        fov_y: 40f64.to_radians(),
                    };
                    checked[k] += assert_within_tolerance(path, &camera, 640, 480);
                }
            }
            assert!(
                checked.iter().all(|&c| c > 100),
                "{checked:?} points checked"
            );
        }
    }

    fn framing(path: &Path, width: u32, height: u32) -> Camera {
        let (lo, hi) = path.curve().bounding_box();
        Camera::framing(
            lo,
            hi,
            DVec3::new(0.5, 0.6, 1.0),
            f64::from(width) / f64::from(height),
        )
    }

    /// The path's lines in a `width x height` picture of the default framing, and its screen.
    fn draw(
        path: &Path,
        width: u32,
        height: u32,
        options: &PathLineOptions,
    ) -> (Vec<Line>, ScreenMap) {
        let tree = SegmentTree::new(path.curve());
        let screen = ScreenMap::new(&framing(path, width, height), width, height);
        let mut lines = Vec::new();
        path_lines(path, &tree, &screen, options, None, &mut lines);
        (lines, screen)
    }

    /// The default options with nothing thinned out.
    fn every_line() -> PathLineOptions {
        PathLineOptions {
            thin: false,
            ..options()
        }
    }

    #[test]
    fn a_long_path_draws_what_the_picture_holds() {
        let path = walk_path(100_000, 3);
        let (lines, screen) = draw(&path, 640, 480, &options());
        // the old fixed tessellation drew 48 pieces a segment, 4.8 million curve lines
        let curve_lines = lines.iter().filter(|l| l.color == colors::CURVE).count();
        assert!(curve_lines < 600_000, "{curve_lines} curve lines");
        let marks = lines
            .iter()
            .filter(|l| l.width == widths::CONTROL_POINT)
            .count()
            / 3;
        assert!(marks <= screen.cells(MARK_SPACING_PX), "{marks} marks");
        let tangents = lines.iter().filter(|l| l.color == colors::TANGENT).count();
        assert!(
            tangents <= screen.cells(TANGENT_SPACING_PX),
            "{tangents} tangents"
        );
        // every drawn curve piece joins the next: one unbroken curve
        let curve: Vec<&Line> = lines.iter().filter(|l| l.color == colors::CURVE).collect();
        for w in curve.windows(2) {
            assert_eq!(w[0].b, w[1].a, "the curve is unbroken");
        }
        assert!(curve[0].a.distance(path.position(0.0)) < 1e-9);
        assert!(
            curve
                .last()
                .unwrap()
                .b
                .distance(path.position(path.u_max()))
                < 1e-9
        );
    }

    #[test]
    fn nothing_thinned_draws_every_control_point_and_tangent() {
        let path = walk_path(2_000, 5);
        let (all, _) = draw(&path, 320, 240, &every_line());
        let count = |lines: &[Line], width: f32| lines.iter().filter(|l| l.width == width).count();
        assert_eq!(count(&all, widths::CONTROL_POINT), 3 * 2_000);
        assert_eq!(count(&all, widths::CONTROL_POLYGON), 1_999);
        let expected_tangents = path.tangent_segments(4, 0.4).len();
        assert_eq!(count(&all, widths::TANGENT), expected_tangents);
        let (thinned, _) = draw(&path, 320, 240, &options());
        assert!(count(&thinned, widths::CONTROL_POINT) < count(&all, widths::CONTROL_POINT));
        assert!(count(&thinned, widths::TANGENT) < expected_tangents);
        assert!(count(&thinned, widths::CONTROL_POLYGON) < 1_999);
    }

    #[test]
    fn a_closed_polygon_closes_once() {
        let path = Path::new(builtin::spiral_curve(true));
        let (lines, _) = draw(&path, 640, 480, &every_line());
        let points = path.curve().control_points();
        let edges: Vec<&Line> = lines
            .iter()
            .filter(|l| l.width == widths::CONTROL_POLYGON)
            .collect();
        assert_eq!(edges.len(), points.len());
        assert_eq!(edges.last().unwrap().b, points[0]);
    }

    #[test]
    fn off_screen_parts_are_skipped() {
        let path = walk_path(20_000, 11);
        let tree = SegmentTree::new(path.curve());
        // close to the start, looking along the path's first steps
        let eye = path.position(0.0) + DVec3::new(0.0, 0.5, 2.0);
        let camera = Camera {
            eye,
            target: path.position(5.0),
            up: DVec3::Y,
            fov_y: 40f64.to_radians(),
        };
        let screen = ScreenMap::new(&camera, 640, 480);
        let pieces = walk(&tree, &screen);
        let seen: usize = pieces
            .iter()
            .map(|p| match p {
                Piece::Segment { .. } => 1,
                Piece::Tiny { first, end } => end - first,
            })
            .sum();
        assert!(seen < 20_000, "{seen} segments seen of 20000");
        assert!(!pieces.is_empty());
    }
}
