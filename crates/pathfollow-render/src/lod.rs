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
//!   keep at most one per cell of [`MARK_SPACING_PX`] and [`TANGENT_SPACING_PX`] pixels.
//!   [`PathOptions::thin`] off draws every one of them.
//!
//! Everything here is a function of the path, the options, the camera and the picture
//! size, in that order of segments: the same inputs give the same lines.
//!
//! A long path's lines are made on several cores (a camera that moves makes them anew every
//! frame): the walk below boxes of 2^10 segments, the flattening and projecting of the curve
//! and the feet of the tangents are cut into runs of consecutive pieces, one a thread
//! (`std::thread::scope`, at most 8; none on the web), and joined in order;
//! the merging and the thinning, which depend on what came before, go on in order after.
//! The lines are the same for any number of threads.

use glam::{DMat4, DVec2, DVec3, DVec4};
use pathfollow_core::Path;
use pathfollow_core::curve::UniformCubicBSpline;
use pathfollow_core::parallel::in_order;

use crate::camera::Camera;
use crate::drawing::PathOptions;

/// The largest distance on screen, in pixels, between the drawn curve and the exact one.
pub const CURVE_TOLERANCE_PX: f64 = 0.25;

/// The thinned control polygon keeps a vertex where it stands at least this far, in
/// pixels, from the last one kept.
pub const POLYGON_SPACING_PX: f64 = 2.0;

/// At most one control point mark a square cell of this side, pixels.
pub const MARK_SPACING_PX: f64 = 8.0;

/// The most a control point's cross reaches from its point on screen, a fraction of the
/// picture's height (12 pixels in 480): a cross near a camera that rides the path (a seat,
/// a chase) would otherwise fill the picture. A picture of the whole path, whose diagonal
/// fits in it, draws its crosses (0.006 of the diagonal) well below this.
pub const MARK_REACH: f64 = 0.025;

/// At most one tangent segment (by its foot) a square cell of this side, pixels.
pub const TANGENT_SPACING_PX: f64 = 6.0;

/// The most straight pieces per segment is drawn with (a close-up of a tight bend).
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
    /// Pixels a world unit across at a depth of one unit (the picture's half height over
    /// `tan(fov / 2)`).
    focal_px: f64,
}

impl ScreenMap {
    /// `camera` seeing a picture of `width x height` pixels.
    #[must_use]
    pub fn new(camera: &Camera, width: u32, height: u32) -> ScreenMap {
        let (w, h) = (f64::from(width.max(1)), f64::from(height.max(1)));
        ScreenMap {
            view_proj: camera.view_projection(w / h),
            size: DVec2::new(w, h),
            focal_px: 0.5 * h / (0.5 * camera.fov_y).tan(),
        }
    }

    /// `half`, or less where a length of `half` at `p`, across the view, would reach more
    /// than `most_px` pixels on screen (a point behind the camera keeps `half`).
    fn at_most_px(&self, p: DVec3, half: f64, most_px: f64) -> f64 {
        let depth = self.clip(p).w;
        if depth > 0.0 {
            half.min(most_px * depth / self.focal_px)
        } else {
            half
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
        let mut corners = [base; 8];
        let mut outside = [true; 6];
        let mut measurable = true;
        for (corner, c) in corners.iter_mut().enumerate() {
            for (axis, step) in steps.iter().enumerate() {
                if corner & (1 << axis) != 0 {
                    *c += *step;
                }
            }
            outside[0] &= c.x < -c.w;
            outside[1] &= c.x > c.w;
            outside[2] &= c.y < -c.w;
            outside[3] &= c.y > c.w;
            outside[4] &= c.z < 0.0;
            outside[5] &= c.z > c.w;
            measurable &= c.z >= 0.0 && c.w > 0.0;
        }
        if outside.iter().any(|&o| o) {
            return Seen::Hidden;
        }
        if !measurable {
            return Seen::Large { measurable };
        }
        let tiny = CURVE_TOLERANCE_PX / 2.0;
        // two opposite corners farther apart than the tolerance: the box is larger (most
        // boxes the walk looks at), without the other six pixels
        if self.pixel(corners[0]).distance(self.pixel(corners[7])) > tiny {
            return Seen::Large { measurable };
        }
        let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
        for c in corners {
            let p = self.pixel(c);
            lo = lo.min(p);
            hi = hi.max(p);
        }
        if (hi - lo).length() <= tiny {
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
        let columns = ceil_usize(self.size.x / cell);
        Some((p.y / cell) as usize * columns + (p.x / cell) as usize)
    }

    fn cells(&self, cell: f64) -> usize {
        ceil_usize(self.size.x / cell) * ceil_usize(self.size.y / cell)
    }
}

/// `⌈x⌉` of a number from 0 to 2^52 without `f64::ceil` (a library call on baseline x86-64,
/// which has no rounding instruction, and this is in the loops over every vertex).
#[inline]
fn ceil_usize(x: f64) -> usize {
    let whole = x as usize;
    whole + usize::from((whole as f64) < x)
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
#[cfg(test)]
fn walk(tree: &SegmentTree, screen: &ScreenMap) -> Vec<Piece> {
    walk_with(tree, screen, worker_threads())
}

/// A box of the tree: `(level, index)`.
type Node = (usize, usize);

/// What the walk from the root finds above [`PARALLEL_LEVEL`]: pieces, or boxes at that
/// level still to walk (each in a thread's share).
enum Found {
    Piece(Piece),
    Below(Node),
}

impl Found {
    /// The piece, of a walk that went down to the segments.
    fn piece(&self) -> Piece {
        match self {
            Found::Piece(piece) => *piece,
            Found::Below(_) => unreachable!("the walk goes down to the segments"),
        }
    }
}

/// The level of the tree at which the walk is shared among threads: boxes of 2^10
/// segments, so that a path of 100,000 segments gives each of a few threads many.
const PARALLEL_LEVEL: usize = 10;

/// [`walk`] with `threads` threads: the same pieces in the same order for any number.
fn walk_with(tree: &SegmentTree, screen: &ScreenMap, threads: usize) -> Vec<Piece> {
    let top = tree.levels.len() - 1;
    let stop = if threads > 1 && top > PARALLEL_LEVEL {
        PARALLEL_LEVEL
    } else {
        0
    };
    let mut found = Vec::new();
    walk_from(tree, screen, (top, 0), stop, &mut found);
    if stop == 0 {
        return found.iter().map(Found::piece).collect();
    }
    // each box below is a thousand segments: worth a thread from two of them on
    let parts = in_order(found.len(), threads, 2, |range, pieces: &mut Vec<Piece>| {
        let mut below = Vec::new();
        for f in &found[range] {
            match *f {
                Found::Piece(piece) => pieces.push(piece),
                Found::Below(node) => {
                    below.clear();
                    walk_from(tree, screen, node, 0, &mut below);
                    pieces.extend(below.iter().map(Found::piece));
                }
            }
        }
    });
    parts.concat()
}

/// Walks the tree from `start` (depth first, segments in order): seen boxes are opened
/// down to level `stop`, where they are handed back to be walked later (at level 0,
/// segments are pieces).
fn walk_from(
    tree: &SegmentTree,
    screen: &ScreenMap,
    start: Node,
    stop: usize,
    found: &mut Vec<Found>,
) {
    // boxes still to look at, the next one last
    let mut stack = vec![start];
    while let Some((level, index)) = stack.pop() {
        let first = index << level;
        match screen.see(&tree.levels[level][index]) {
            Seen::Hidden => {}
            Seen::Tiny => found.push(Found::Piece(Piece::Tiny {
                first,
                end: ((index + 1) << level).min(tree.segments()),
            })),
            Seen::Large { measurable } if level == 0 => found.push(Found::Piece(Piece::Segment {
                segment: first,
                measurable,
            })),
            Seen::Large { .. } if level == stop => found.push(Found::Below((level, index))),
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
}

/// The most threads the path's lines are made with.
const MAX_THREADS: usize = 8;

/// Pieces (or boxes) at or above which their work is shared among threads: below it,
/// starting the threads would cost more than they save.
const PARALLEL_MIN_ITEMS: usize = 4096;

/// The threads the path's lines are made with: the cores this process may use (at most
/// [`MAX_THREADS`]); one on the web, which has no threads.
fn worker_threads() -> usize {
    if cfg!(target_arch = "wasm32") {
        return 1;
    }
    static THREADS: std::sync::OnceLock<usize> = std::sync::OnceLock::new();
    *THREADS.get_or_init(|| {
        std::thread::available_parallelism().map_or(1, |n| n.get().min(MAX_THREADS))
    })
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
    let n = (0.75 * second * perspective / (CURVE_TOLERANCE_PX / 2.0)).sqrt();
    if n.is_finite() {
        ceil_usize(n.min(MAX_PIECES_PER_SEGMENT as f64)).clamp(1, MAX_PIECES_PER_SEGMENT)
    } else {
        UNMEASURED_PIECES_PER_SEGMENT
    }
}

/// What a stroke of the path's drawing shows; the scene gives each part its colour and
/// width.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Part {
    /// A piece of the curve, with the `u` at its middle (what a coloured curve's colour is
    /// of).
    Curve(f64),
    /// An edge of the control polygon.
    ControlPolygon,
    /// An arm of the cross that marks a control point.
    ControlPoint,
    /// A tangent segment.
    Tangent,
}

/// One straight stroke of the path's drawing, world coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stroke {
    /// Start.
    pub a: DVec3,
    /// End.
    pub b: DVec3,
    /// What it shows.
    pub part: Part,
}

impl Stroke {
    /// The three arms of the cross at `at` along the world axes, each `2 half` long.
    fn cross(at: DVec3, half: f64, part: Part) -> [Stroke; 3] {
        [DVec3::X, DVec3::Y, DVec3::Z].map(|axis| Stroke {
            a: at - axis * half,
            b: at + axis * half,
            part,
        })
    }
}

/// Hands `out` the strokes of `path`, in order, as `screen` sees it: the curve (merged into
/// straight runs where it will be drawn in one colour, else cut where its colour along `u`
/// would change: `colored`), then the control polygon and marks (crosses of `cross_half`
/// world units a half arm), then the tangent segments, as `options` asks (its grid and
/// curve colour are the scene's). See the module documentation.
pub fn path_strokes(
    path: &Path,
    tree: &SegmentTree,
    screen: &ScreenMap,
    (options, cross_half): (&PathOptions, f64),
    colored: bool,
    out: &mut impl Extend<Stroke>,
) {
    path_strokes_with(
        path,
        tree,
        screen,
        (options, cross_half),
        colored,
        worker_threads(),
        out,
    );
}

/// [`path_strokes`] but for the segments `skip` (0-based) and their control points that
/// no other segment shares: the part of a path's drawing that an edit of those segments
/// leaves as it was (the viewer keeps it drawn while a point is dragged, and draws the
/// edited stretch over it with [`stretch_strokes`]). A tiny run that reaches into `skip` is
/// cut at its edges; the curve's polylines and the control polygon break there.
pub fn path_strokes_around(
    path: &Path,
    tree: &SegmentTree,
    screen: &ScreenMap,
    (options, cross_half): (&PathOptions, f64),
    skip: std::ops::Range<usize>,
    out: &mut impl Extend<Stroke>,
) {
    let threads = worker_threads();
    let mut pieces = Vec::new();
    for piece in walk_with(tree, screen, threads) {
        match piece {
            Piece::Segment { segment, .. } if skip.contains(&segment) => {}
            Piece::Tiny { first, end } if first < skip.end && skip.start < end => {
                if first < skip.start {
                    pieces.push(Piece::Tiny {
                        first,
                        end: skip.start,
                    });
                }
                if skip.end < end {
                    pieces.push(Piece::Tiny {
                        first: skip.end,
                        end,
                    });
                }
            }
            _ => pieces.push(piece),
        }
    }
    strokes_of_pieces(
        path,
        &pieces,
        screen,
        (options, cross_half),
        false,
        threads,
        out,
    );
}

/// The strokes of the segments `segments` (0-based) of `path` alone, each seen one flattened
/// as [`path_strokes`] flattens it (no tiny runs, no merging across their ends): an edited
/// stretch, drawn over what [`path_strokes_around`] drew of the rest.
pub fn stretch_strokes(
    path: &Path,
    screen: &ScreenMap,
    (options, cross_half): (&PathOptions, f64),
    segments: std::ops::Range<usize>,
    out: &mut impl Extend<Stroke>,
) {
    let curve = path.curve();
    let pieces: Vec<Piece> = segments
        .filter_map(|segment| {
            match screen.see(&Aabb::of(&curve.segment_control_points(segment + 1))) {
                Seen::Hidden => None,
                Seen::Tiny => Some(Piece::Segment {
                    segment,
                    measurable: true,
                }),
                Seen::Large { measurable } => Some(Piece::Segment {
                    segment,
                    measurable,
                }),
            }
        })
        .collect();
    strokes_of_pieces(path, &pieces, screen, (options, cross_half), false, 1, out);
}

/// [`path_strokes`] made with `threads` threads: the same strokes for any number.
fn path_strokes_with(
    path: &Path,
    tree: &SegmentTree,
    screen: &ScreenMap,
    (options, cross_half): (&PathOptions, f64),
    colored: bool,
    threads: usize,
    out: &mut impl Extend<Stroke>,
) {
    let pieces = walk_with(tree, screen, threads);
    strokes_of_pieces(
        path,
        &pieces,
        screen,
        (options, cross_half),
        colored,
        threads,
        out,
    );
}

/// The strokes of the seen `pieces`: the curve, then the control polygon and marks, then
/// the tangents.
fn strokes_of_pieces(
    path: &Path,
    pieces: &[Piece],
    screen: &ScreenMap,
    (options, cross_half): (&PathOptions, f64),
    colored: bool,
    threads: usize,
    out: &mut impl Extend<Stroke>,
) {
    let curve = path.curve();
    for run in curve_polylines_with(curve, pieces, screen, !colored, threads) {
        for w in run.windows(2) {
            let ((u0, a), (u1, b)) = (w[0], w[1]);
            out.extend([Stroke {
                a,
                b,
                part: Part::Curve(0.5 * (u0 + u1)),
            }]);
        }
    }
    if options.control_polygon {
        control_polygon(curve, pieces, screen, (options, cross_half), out);
    }
    if options.tangents_per_segment > 0 {
        tangents(path, pieces, screen, options, threads, out);
    }
}

/// The `u` of the drawn curve's vertices as `screen` sees it, unmerged (as a coloured
/// curve's), one list per polyline: where the path's ribbon is sampled, so that it has the
/// curve's level of detail.
#[must_use]
pub fn curve_params(path: &Path, tree: &SegmentTree, screen: &ScreenMap) -> Vec<Vec<f64>> {
    let threads = worker_threads();
    let pieces = walk_with(tree, screen, threads);
    curve_polylines_with(path.curve(), &pieces, screen, false, threads)
        .into_iter()
        .map(|run| run.into_iter().map(|(u, _)| u).collect())
        .collect()
}

/// The most vertices one straight piece of the merged curve may stand for (a bound on
/// the merge's work, which checks each of them against the chord).
const MAX_MERGED: usize = 64;

/// The drawn curve: polylines of `(u, point)` vertices, one per stretch of seen pieces in a
/// row (a hidden part breaks it). Seen segments are flattened and tiny runs collapsed to
/// half the tolerance; with `merge`, vertices a straight piece can stand for within the
/// other half are dropped ([`Merge`]), so that a smooth curve of many tiny
/// segments is drawn with pieces as long as its bending allows, not one per segment.
#[cfg(test)]
fn curve_polylines(
    curve: &UniformCubicBSpline,
    pieces: &[Piece],
    screen: &ScreenMap,
    merge: bool,
) -> Vec<Vec<(f64, DVec3)>> {
    curve_polylines_with(curve, pieces, screen, merge, worker_threads())
}

/// A vertex of the flattened curve: `u`, the point, and its pixel where merging needs it
/// (`None` also where it cannot be projected).
#[derive(Debug, Clone, Copy)]
struct Vertex {
    u: f64,
    point: DVec3,
    pixel: Option<DVec2>,
    /// The first vertex of a polyline.
    starts_run: bool,
}

/// [`curve_polylines`] with `threads` threads (the flattening and projecting are shared,
/// the merging is not): the same polylines for any number.
fn curve_polylines_with(
    curve: &UniformCubicBSpline,
    pieces: &[Piece],
    screen: &ScreenMap,
    merge: bool,
    threads: usize,
) -> Vec<Vec<(f64, DVec3)>> {
    let span = |piece: Piece| match piece {
        Piece::Segment { segment, .. } => (segment, segment + 1),
        Piece::Tiny { first, end } => (first, end),
    };
    let parts = in_order(
        pieces.len(),
        threads,
        PARALLEL_MIN_ITEMS,
        |range, out: &mut Vec<Vertex>| {
            let vertex = |u: f64, point: DVec3, starts_run: bool| Vertex {
                u,
                point,
                pixel: if merge { screen.project(point) } else { None },
                starts_run,
            };
            for i in range {
                let piece = pieces[i];
                let (first, end) = span(piece);
                let n = match piece {
                    Piece::Segment {
                        segment,
                        measurable: true,
                    } => pieces_for(curve, segment, screen),
                    Piece::Segment { .. } => UNMEASURED_PIECES_PER_SEGMENT,
                    // a tiny run is one piece from its start to its end
                    Piece::Tiny { .. } => 1,
                };
                // a polyline starts where the piece before does not end
                if i == 0 || span(pieces[i - 1]).1 != first {
                    out.push(vertex(
                        first as f64,
                        curve.segment_position(first, 0.0),
                        true,
                    ));
                }
                let length = (end - first) as f64;
                for k in 1..=n {
                    let point = if k == n {
                        curve.segment_position(end - 1, 1.0)
                    } else {
                        curve.segment_position(first, k as f64 / n as f64)
                    };
                    out.push(vertex(
                        first as f64 + length * k as f64 / n as f64,
                        point,
                        false,
                    ));
                }
            }
        },
    );
    let mut runs: Vec<Vec<(f64, DVec3)>> = Vec::new();
    let mut merging = Merge::default();
    for &v in parts.iter().flatten() {
        if v.starts_run {
            if let Some(run) = runs.last_mut() {
                merging.finish(run);
            }
            runs.push(Vec::new());
        }
        let run = runs
            .last_mut()
            .expect("a polyline starts with its first vertex");
        if merge {
            merging.add(v, run);
        } else {
            run.push((v.u, v.point));
        }
    }
    if let Some(run) = runs.last_mut() {
        merging.finish(run);
    }
    runs
}

/// The merging of one polyline's vertices, vertex by vertex: those that a straight piece
/// between its neighbours kept stands for within half the tolerance on screen are dropped
/// (greedy: each piece reaches as far as it can, over at most [`MAX_MERGED`] vertices). A
/// vertex that cannot be projected is kept.
#[derive(Debug, Default)]
struct Merge {
    /// The last vertex kept (the piece's start) and those after it, not yet decided.
    reach: Vec<Vertex>,
}

impl Merge {
    /// Takes the polyline's next vertex; pushes onto `kept` the vertices decided on.
    fn add(&mut self, v: Vertex, kept: &mut Vec<(f64, DVec3)>) {
        if self.reach.is_empty() {
            kept.push((v.u, v.point));
            self.reach.push(v);
            return;
        }
        if !self.reaches(v) {
            // the piece ends at the vertex before, and the next starts there
            let end = *self.reach.last().expect("a start");
            kept.push((end.u, end.point));
            self.reach.clear();
            self.reach.push(end);
        }
        self.reach.push(v);
    }

    /// Whether the piece from the start can reach `v`, standing for every vertex between.
    fn reaches(&self, v: Vertex) -> bool {
        let tolerance = CURVE_TOLERANCE_PX / 2.0;
        let start = self.reach[0];
        self.reach.len() <= MAX_MERGED
            && match (start.pixel, v.pixel) {
                (Some(a), Some(b)) => self.reach[1..].iter().all(|between| {
                    between
                        .pixel
                        .is_some_and(|q| within_of_segment(q, a, b, tolerance))
                }),
                _ => self.reach.len() == 1,
            }
    }

    /// Ends the polyline: its last vertex is kept.
    fn finish(&mut self, kept: &mut Vec<(f64, DVec3)>) {
        if self.reach.len() > 1 {
            let last = self.reach[self.reach.len() - 1];
            kept.push((last.u, last.point));
        }
        self.reach.clear();
    }
}

/// Whether `p` lies within `tolerance` of the segment `a`-`b` (pixels): the distance to the
/// segment compared squared, without its division and square root (the
/// merge asks this of every vertex a piece stands for). Beside the segment the distance to
/// its line is `|(p - a) × d| / |d|` for `d = b - a`, compared as `((p - a) × d)² <= tol² |d|²`.
#[inline]
fn within_of_segment(p: DVec2, a: DVec2, b: DVec2, tolerance: f64) -> bool {
    let d = b - a;
    let ap = p - a;
    let along = ap.dot(d);
    let length2 = d.length_squared();
    let tol2 = tolerance * tolerance;
    if along <= 0.0 || length2 == 0.0 {
        ap.length_squared() <= tol2
    } else if along >= length2 {
        (p - b).length_squared() <= tol2
    } else {
        let cross = ap.perp_dot(d);
        cross * cross <= tol2 * length2
    }
}

/// The distance from `p` to the segment `a`-`b`, pixels (what [`within_of_segment`]
/// compares, for its test).
#[cfg(test)]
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
    (options, cross_half): (&PathOptions, f64),
    out: &mut impl Extend<Stroke>,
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
    // each vertex projected once, for the polygon and its mark
    let mut pixels = Vec::new();
    for run in &runs {
        pixels.clear();
        pixels.extend(run.iter().map(|&j| screen.project(point(j))));
        let mut kept: Option<(usize, Option<DVec2>)> = None;
        for (i, (&j, &pixel)) in run.iter().zip(&pixels).enumerate() {
            let p = point(j);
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
                out.extend([Stroke {
                    a: point(previous),
                    b: p,
                    part: Part::ControlPolygon,
                }]);
            }
            kept = Some((j, pixel));
        }
        for (&j, &pixel) in run.iter().zip(&pixels) {
            if j == n {
                continue; // the closing vertex is vertex 0
            }
            let p = point(j);
            if options.thin
                && let Some(q) = pixel
            {
                match screen.cell(q, MARK_SPACING_PX) {
                    Some(cell) if !marks[cell] => marks[cell] = true,
                    _ => continue,
                }
            }
            let half = screen.at_most_px(p, cross_half, MARK_REACH * screen.size.y);
            out.extend(Stroke::cross(p, half, Part::ControlPoint));
        }
    }
}

/// The tangent segments of the seen segments (of every segment of a tiny run too where
/// nothing is thinned), feet at `per_segment` equal steps of `t` and the curve's end.
fn tangents(
    path: &Path,
    pieces: &[Piece],
    screen: &ScreenMap,
    options: &PathOptions,
    threads: usize,
    out: &mut impl Extend<Stroke>,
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
    // the feet, shared among threads; then the cells in order
    let parts = in_order(
        pieces.len(),
        threads,
        PARALLEL_MIN_ITEMS,
        |range, feet: &mut Vec<(f64, DVec3, Option<usize>)>| {
            // a foot whose cell an earlier foot of this share has taken is not drawn
            // whatever came before the share: only the first foot of a cell goes on
            let mut taken = vec![false; cells.len()];
            let mut foot = |u: f64| {
                let at = curve.position(u);
                let cell = if options.thin {
                    match screen.project(at) {
                        // behind the camera: drawn, the GPU clips it
                        None => None,
                        Some(q) => match screen.cell(q, TANGENT_SPACING_PX) {
                            Some(cell) if !taken[cell] => {
                                taken[cell] = true;
                                Some(cell)
                            }
                            _ => return,
                        },
                    }
                } else {
                    None
                };
                feet.push((u, at, cell));
            };
            for &piece in &pieces[range] {
                let range = match piece {
                    Piece::Segment { segment, .. } => segment..segment + 1,
                    Piece::Tiny { .. } if options.thin => continue,
                    Piece::Tiny { first, end } => first..end,
                };
                for segment in range {
                    for k in 0..per {
                        foot(segment as f64 + k as f64 / per as f64);
                    }
                    if segment + 1 == segments {
                        foot(curve.u_max());
                    }
                }
            }
        },
    );
    // the cells in order, and the derivative only at the feet that are drawn
    for &(u, foot, cell) in parts.iter().flatten() {
        if let Some(cell) = cell {
            if cells[cell] {
                continue;
            }
            cells[cell] = true;
        }
        out.extend([Stroke {
            a: foot,
            b: foot + curve.derivative(u) * options.tangent_scale,
            part: Part::Tangent,
        }]);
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

    /// Half the arm of a control point's cross in the tests, world units.
    const CROSS_HALF: f64 = 0.05;

    fn options() -> PathOptions {
        PathOptions {
            control_polygon: true,
            tangents_per_segment: 4,
            tangent_scale: 0.4,
            thin: true,
            grid: true,
            curve_color: None,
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

    /// Whether `stroke` is a piece of the curve.
    fn is_curve(stroke: &Stroke) -> bool {
        matches!(stroke.part, Part::Curve(_))
    }

    /// How many of `strokes` show `part`.
    fn count(strokes: &[Stroke], part: Part) -> usize {
        strokes.iter().filter(|s| s.part == part).count()
    }

    /// The path's lines in a `width x height` picture of the default framing, and its screen.
    fn draw(
        path: &Path,
        width: u32,
        height: u32,
        options: &PathOptions,
    ) -> (Vec<Stroke>, ScreenMap) {
        let tree = SegmentTree::new(path.curve());
        let screen = ScreenMap::new(&framing(path, width, height), width, height);
        let mut lines = Vec::new();
        path_strokes(
            path,
            &tree,
            &screen,
            (options, CROSS_HALF),
            false,
            &mut lines,
        );
        (lines, screen)
    }

    /// The default options with nothing thinned out.
    fn every_line() -> PathOptions {
        PathOptions {
            thin: false,
            ..options()
        }
    }

    #[test]
    fn a_long_path_draws_what_the_picture_holds() {
        let path = walk_path(100_000, 3);
        let (lines, screen) = draw(&path, 640, 480, &options());
        // the old fixed tessellation drew 48 pieces per segment, 4.8 million curve lines
        let curve_lines = lines.iter().filter(|l| is_curve(l)).count();
        assert!(curve_lines < 600_000, "{curve_lines} curve lines");
        let marks = count(&lines, Part::ControlPoint) / 3;
        assert!(marks <= screen.cells(MARK_SPACING_PX), "{marks} marks");
        let tangents = count(&lines, Part::Tangent);
        assert!(
            tangents <= screen.cells(TANGENT_SPACING_PX),
            "{tangents} tangents"
        );
        // every drawn curve piece joins the next: one unbroken curve
        let curve: Vec<&Stroke> = lines.iter().filter(|l| is_curve(l)).collect();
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
        assert_eq!(count(&all, Part::ControlPoint), 3 * 2_000);
        assert_eq!(count(&all, Part::ControlPolygon), 1_999);
        let expected_tangents = path.tangent_segments(4, 0.4).len();
        assert_eq!(count(&all, Part::Tangent), expected_tangents);
        let (thinned, _) = draw(&path, 320, 240, &options());
        assert!(count(&thinned, Part::ControlPoint) < count(&all, Part::ControlPoint));
        assert!(count(&thinned, Part::Tangent) < expected_tangents);
        assert!(count(&thinned, Part::ControlPolygon) < 1_999);
    }

    #[test]
    fn a_closed_polygon_closes_once() {
        let path = Path::new(builtin::spiral_curve(true));
        let (lines, _) = draw(&path, 640, 480, &every_line());
        let points = path.curve().control_points();
        let edges: Vec<&Stroke> = lines
            .iter()
            .filter(|l| l.part == Part::ControlPolygon)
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

    #[test]
    fn lines_are_the_same_made_by_any_number_of_threads() {
        // long enough to be shared among threads (pieces and tree levels), open and closed,
        // from afar and from a quarter of the distance (the edges of the cloud out of the
        // picture)
        let open = walk_path(20_000, 11);
        let closed = Path::new(
            UniformCubicBSpline::new(builtin::random_walk(20_000, 12, 0.5), true).unwrap(),
        );
        let mut compared = 0;
        for path in [open, closed] {
            let tree = SegmentTree::new(path.curve());
            let far = framing(&path, 1280, 720);
            let near = Camera {
                eye: far.target + (far.eye - far.target) * 0.25,
                ..far
            };
            for camera in [far, near] {
                let screen = ScreenMap::new(&camera, 1280, 720);
                let seen = walk_with(&tree, &screen, 1).len();
                for thin in [true, false] {
                    for colored in [false, true] {
                        let options = PathOptions { thin, ..options() };
                        let lines = |threads| {
                            let mut out = Vec::new();
                            path_strokes_with(
                                &path,
                                &tree,
                                &screen,
                                (&options, CROSS_HALF),
                                colored,
                                threads,
                                &mut out,
                            );
                            out
                        };
                        let one = lines(1);
                        for threads in [2, 3, 8] {
                            assert!(lines(threads) == one, "{threads} threads, thin {thin}");
                        }
                        compared += usize::from(seen >= PARALLEL_MIN_ITEMS);
                    }
                }
            }
        }
        assert_eq!(compared, 16, "every view holds enough pieces to be shared");
    }

    #[test]
    fn within_of_segment_is_the_distance_compared() {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
        };
        let (mut inside, mut outside) = (0, 0);
        for i in 0..100_000 {
            let a = DVec2::new(next(), next());
            // also segments of no length, and points at their ends
            let b = if i % 10 == 0 {
                a
            } else {
                DVec2::new(next(), next())
            };
            let p = if i % 7 == 0 {
                b
            } else {
                DVec2::new(next(), next())
            };
            let tolerance = 0.125 * (1 + i % 8) as f64;
            let distance = distance_to_segment(p, a, b);
            if (distance - tolerance).abs() < 1e-9 {
                continue;
            }
            let within = within_of_segment(p, a, b, tolerance);
            assert_eq!(within, distance <= tolerance, "{p} to {a}-{b}: {distance}");
            if within {
                inside += 1;
            } else {
                outside += 1;
            }
        }
        assert!(inside > 10_000 && outside > 10_000, "{inside} {outside}");
    }
}
