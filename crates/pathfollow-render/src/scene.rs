//! The pathfollow scene, made of the [drawing types](crate::drawing): [`SceneBuilder`] makes
//! the curve, control polygon, tangent segments (assignment 3.3), the model at `u` with its
//! frame axes, a ground grid and the world axes. The path's lines are made for each camera and picture size
//! ([`crate::lod`]) and kept while they stay the same.

use std::sync::{Arc, Mutex};

use glam::{DMat4, DQuat, DVec3};
use pathfollow_core::Path;
use pathfollow_core::axes::ModelAxes;
use pathfollow_core::compare::{Along, Measure};
use pathfollow_core::frames::{EveryMethod, Method, Orienter};
use pathfollow_core::influence::FlipAt;
use pathfollow_core::mesh::Mesh;
use pathfollow_core::path::DEFAULT_SAMPLES_PER_SEGMENT;
use pathfollow_core::shot::{CameraRig, Moment, Train};

use crate::camera::{Camera, Margins};
use crate::detail::ModelDetail;
use crate::drawing::{
    Annotations, Color, ColorBar, Line, Mark, MeshInstance, PathOptions, Scene, color_map, colors,
    method_color, widths,
};
use crate::lod::{Part, ScreenMap, SegmentTree, Stroke, path_strokes};

/// How many views' path lines a builder keeps (the linked views of compare mode share one;
/// chase cameras have one each).
const VIEWS_KEPT: usize = 8;

/// What was made for the last few [`VIEWS_KEPT`] keys (cameras and picture sizes), most
/// recently used first: the one cache of a builder's lines and ribbons.
struct Kept<K, V>(Mutex<Vec<(K, V)>>);

impl<K: PartialEq, V: Clone> Kept<K, V> {
    fn new() -> Self {
        Kept(Mutex::new(Vec::new()))
    }

    /// The value kept for `key`, else the one `make` makes (then kept).
    fn get_or_make(&self, key: K, make: impl FnOnce() -> V) -> V {
        let mut kept = self
            .0
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        if let Some(i) = kept.iter().position(|(k, _)| *k == key) {
            let entry = kept.remove(i);
            let value = entry.1.clone();
            kept.insert(0, entry);
            return value;
        }
        let value = make();
        kept.insert(0, (key, value.clone()));
        kept.truncate(VIEWS_KEPT);
        value
    }
}

/// The margin kept around the path for the model, as a fraction of the model's size: the
/// model's centre is on the path, so it reaches at most half its size (and a little for a
/// diagonal) beyond it.
const MODEL_REACH: f64 = 0.75;

/// The most the model reaches from the curve point it rides on, in model sizes (its
/// largest extent), but for its diagonal: what the default camera allows for.
const MODEL_HALF: f64 = 0.5;

/// What the default camera keeps clear of the path: a band at the top for a view's label
/// (the compare grid's method names: about 1.5 text heights in `render`, 24 points in the
/// viewer's cells of about 275), a little at the bottom and the sides. The path fills the
/// rest in its longer direction (85% of the height or 90% of the width).
pub const FRAMING_MARGINS: Margins = Margins {
    top: 0.10,
    bottom: 0.05,
    side: 0.05,
};

/// The band kept clear at the bottom where the curve is coloured: the colour bar, its
/// description and its range, about 3.7 text heights (the overlay's text is a 24th of the
/// picture's height, 11 pixels at least).
pub const COLOR_BAR_MARGIN: f64 = 0.17;

/// Points along the curve (a few a segment, about 4096 at least in all) and, where
/// `polygon` is drawn, the control points: what the default camera frames.
fn framed_points(path: &Path, polygon: bool) -> Vec<DVec3> {
    let curve = path.curve();
    let per_segment = (4096 / curve.segment_count().max(1)).clamp(1, 16);
    let mut points: Vec<DVec3> = curve
        .uniform_params(per_segment)
        .into_iter()
        .map(|u| path.position(u))
        .collect();
    if polygon {
        points.extend_from_slice(curve.control_points());
    }
    points
}

/// Half the arm of a control point's cross, as a fraction of the scene's diagonal.
const CONTROL_CROSS: f64 = 0.006;

/// Length of the frame axes at the object, as a fraction of the model's size.
const FRAME_AXIS_LENGTH: f64 = 0.8;

/// About how many ground grid lines a side (the spacing is rounded to 1, 2 or 5 times a
/// power of ten).
const GRID_LINES: f64 = 10.0;

/// The default view direction in the path's principal axes (long axis, middle, normal of
/// the best plane) for a flat path: mostly along the normal, so that its shape shows, turned
/// towards the other two so that it is seen at an angle (about 37° from the normal).
const VIEW_FLAT: [f64; 3] = [0.52, 0.30, 0.80];

/// The same for a path that fills space (a coil): 40° from its long axis, so that the turns
/// of a coil open into loops instead of reading as a wave (seen from the side) or piling
/// into one circle (seen end-on).
const VIEW_SOLID: [f64; 3] = [0.77, 0.30, 0.56];

/// A path is flat below this ratio of its smallest to its middle principal variance, and
/// solid above the second; in between the view turns smoothly from one to the other.
const FLATNESS: (f64, f64) = (0.15, 0.5);

/// Half the arm of the cross that marks a flip, as a fraction of the scene's diagonal.
const FLIP_MARK: f64 = 0.012;

/// What the pathfollow scene shows.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneOptions {
    /// The methods whose orientation places the model; several give ghost copies in the
    /// method colours (compare mode), one the model in its own colour.
    pub methods: Vec<Method>,
    /// The model's own axes.
    pub axes: ModelAxes,
    /// What the static lines show.
    pub path: PathOptions,
    /// Show the frame axes at the object.
    pub frame_axes: bool,
    /// Direction from the scene's centre to the camera; `None`: chosen from the path's
    /// shape ([`view_from_shape`]).
    pub view_from: Option<DVec3>,
    /// Draw the [ribbon](crate::ribbon) of the first method's frames along the curve.
    pub ribbon: bool,
    /// The ribbon's width, world units; `None`: twice
    /// [`default_half_width`](pathfollow_core::ribbon::default_half_width).
    pub ribbon_width: Option<f64>,
}

impl Default for SceneOptions {
    fn default() -> Self {
        Self {
            methods: vec![Method::Rmf],
            axes: ModelAxes::default(),
            path: PathOptions::default(),
            frame_axes: true,
            view_from: None,
            ribbon: false,
            ribbon_width: None,
        }
    }
}

/// What the caller prepared once for the scenes of one path, and hands to every builder of
/// it: the renderer prepares no method and runs no analysis of its own.
#[derive(Debug, Clone, Copy)]
pub struct Prepared<'a> {
    /// Every method, prepared once on the path (with the options the caller chose: the
    /// world up, the bank model).
    pub methods: &'a EveryMethod,
    /// The methods sampled as `compare` samples them ([`Along::at_compare_samples`]: at
    /// [`DEFAULT_SAMPLES_PER_SEGMENT`] a segment): the values a curve coloured by a measure
    /// shows. Without it a curve asked to be coloured keeps its own colour.
    pub along: Option<&'a Along>,
    /// Every method's flips ([`pathfollow_core::influence::flips`]: `compare`'s), which a
    /// coloured curve marks.
    pub flips: &'a [FlipAt],
}

/// Builds pathfollow scenes for one path and model: the static lines, the orienters and the
/// annotations once, then the scene at any `u` (a function of `u` alone, in any order).
pub struct SceneBuilder {
    path: Path,
    /// The model's mesh and its levels of detail (shared by the views).
    model: Arc<ModelDetail>,
    /// The mesh's largest extent.
    model_size: f64,
    options: SceneOptions,
    orienters: Vec<Orienter>,
    lines: Arc<PathLines>,
    bounds: (DVec3, DVec3),
    /// What the default camera frames: points along the curve and, where the polygon is
    /// drawn, the control points (shared by the views of one path).
    framed: Arc<Vec<DVec3>>,
    view_from_shape: DVec3,
    annotations: Annotations,
    ribbon: Option<Ribbon>,
    /// Where this builder is an edit of another's path in a short stretch (see
    /// [`SceneBuilder::edited`]): the lines of the path before the edit, and the segments
    /// the edit changed.
    edit: Option<EditedLines>,
}

/// The segments an edit changed, and the lines of the path before it, of which all but
/// those segments' stand.
struct EditedLines {
    before: Arc<PathLines>,
    segments: std::ops::Range<usize>,
}

/// The most segments an edit may change for [`SceneBuilder::edited`] to draw only them
/// again.
pub const MAX_EDITED_SEGMENTS: usize = 4096;

/// The ribbon of one method's frames as cameras see it: made at the curve's vertices for
/// each camera and picture size, and kept while it stays among the last few asked for.
struct Ribbon {
    orienter: Orienter,
    /// World units either side of the curve.
    half_width: f64,
    /// Its up side and underside.
    colors: (Color, Color),
    /// Where the curve's level of detail comes from.
    lines: Arc<PathLines>,
    /// Most recently used first.
    kept: Kept<ViewKey, Arc<Mesh>>,
}

impl Ribbon {
    fn new(
        options: &SceneOptions,
        orienters: &[Orienter],
        lines: &Arc<PathLines>,
        model_size: f64,
    ) -> Option<Ribbon> {
        let orienter = orienters.first().filter(|_| options.ribbon)?.clone();
        let half_width = options.ribbon_width.map_or_else(
            || pathfollow_core::ribbon::default_half_width(orienter.path(), model_size),
            |w| 0.5 * w,
        );
        Some(Ribbon {
            colors: pathfollow_core::ribbon::shades(method_color(orienter.method())),
            orienter,
            half_width,
            lines: lines.clone(),
            kept: Kept::new(),
        })
    }

    /// The ribbon `camera` sees in a picture of `width x height`.
    fn for_view(&self, camera: &Camera, width: u32, height: u32) -> MeshInstance {
        let mesh = self
            .kept
            .get_or_make(ViewKey::new(camera, width, height), || {
                let screen = ScreenMap::new(camera, width, height);
                let runs = crate::lod::curve_params(&self.lines.path, &self.lines.tree, &screen);
                Arc::new(crate::ribbon::ribbon_mesh(
                    &self.orienter,
                    &runs,
                    self.half_width,
                    &screen,
                ))
            });
        MeshInstance {
            mesh,
            transform: DMat4::IDENTITY,
            color: self.colors.0,
            back_color: Some(self.colors.1),
        }
    }
}

/// The lines of the path as cameras see it, shared by the views whose lines are the same:
/// what they are made from, the lines that do not depend on the camera, and the lines of
/// the last few cameras and picture sizes.
struct PathLines {
    path: Path,
    tree: SegmentTree,
    options: PathOptions,
    /// Half the arm of a control point's cross, world units.
    cross_half: f64,
    color: Option<CurveColor>,
    /// The grid, the world axes and the flip marks.
    fixed: Vec<Line>,
    /// Most recently used first.
    kept: Kept<ViewKey, Arc<Vec<Line>>>,
    /// The lines but for an edited stretch of segments (see [`SceneBuilder::edited`]), of
    /// the last few cameras and picture sizes, most recently used first.
    kept_around: Kept<(ViewKey, std::ops::Range<usize>), Arc<Vec<Line>>>,
}

/// A camera and a picture size, bit for bit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct ViewKey([u64; 11]);

impl ViewKey {
    fn new(camera: &Camera, width: u32, height: u32) -> ViewKey {
        let mut key = [0u64; 11];
        let values = [camera.eye, camera.target, camera.up]
            .into_iter()
            .flat_map(|v| v.to_array())
            .chain([camera.fov_y]);
        for (slot, v) in key.iter_mut().zip(values) {
            *slot = v.to_bits();
        }
        key[10] = (u64::from(width) << 32) | u64::from(height);
        ViewKey(key)
    }
}

/// The values of a measure along the curve, at `per_segment` equal steps of every segment,
/// and the colour scale's range.
struct CurveColor {
    measure: Measure,
    per_segment: usize,
    values: Vec<f64>,
    range: (f64, f64),
}

impl CurveColor {
    /// The colour at `u`, the values interpolated linearly between their samples.
    fn at(&self, u: f64) -> Color {
        let x = (u * self.per_segment as f64).max(0.0);
        let i = (x as usize).min(self.values.len().saturating_sub(2));
        let f = (x - i as f64).clamp(0.0, 1.0);
        let v = match self.values.get(i + 1) {
            Some(next) => self.values[i] + (next - self.values[i]) * f,
            None => self.values.first().copied().unwrap_or(0.0),
        };
        let (lo, hi) = self.range;
        color_map(self.measure, (v - lo) / (hi - lo))
    }
}

/// The lines of strokes as they come, styled by the path lines they are for (no list of
/// strokes is made on the way).
struct Styled<'a> {
    lines: Vec<Line>,
    by: &'a PathLines,
}

impl Extend<Stroke> for Styled<'_> {
    #[inline]
    fn extend<I: IntoIterator<Item = Stroke>>(&mut self, strokes: I) {
        let by = self.by;
        self.lines
            .extend(strokes.into_iter().map(|stroke| by.styled(&stroke)));
    }
}

impl PathLines {
    /// The line that draws `stroke`: the colour and width of its part (the curve in its
    /// colour along `u` where it is coloured).
    #[inline]
    fn styled(&self, stroke: &Stroke) -> Line {
        let (color, width) = match stroke.part {
            Part::Curve(u) => (
                self.color.as_ref().map_or(colors::CURVE, |c| c.at(u)),
                widths::CURVE,
            ),
            Part::ControlPolygon => (colors::CONTROL, widths::CONTROL_POLYGON),
            Part::ControlPoint => (colors::CONTROL, widths::CONTROL_POINT),
            Part::Tangent => (colors::TANGENT, widths::TANGENT),
        };
        Line {
            a: stroke.a,
            b: stroke.b,
            color,
            width,
        }
    }

    /// The lines `camera` sees in a picture of `width x height` but for the segments
    /// `skip` ([`crate::lod::path_strokes_around`]), the fixed lines with them; made once
    /// while they are among the last few asked for.
    fn around(
        &self,
        camera: &Camera,
        (width, height): (u32, u32),
        skip: &std::ops::Range<usize>,
    ) -> Arc<Vec<Line>> {
        let key = (ViewKey::new(camera, width, height), skip.clone());
        self.kept_around.get_or_make(key, || {
            self.lines_with(camera, (width, height), |screen, lines| {
                crate::lod::path_strokes_around(
                    &self.path,
                    &self.tree,
                    screen,
                    (&self.options, self.cross_half),
                    skip.clone(),
                    lines,
                );
            })
        })
    }

    /// The lines `camera` sees in a picture of `width x height`, made once while they are
    /// among the last few asked for.
    fn for_view(&self, camera: &Camera, width: u32, height: u32) -> Arc<Vec<Line>> {
        self.kept
            .get_or_make(ViewKey::new(camera, width, height), || {
                self.lines_with(camera, (width, height), |screen, lines| {
                    path_strokes(
                        &self.path,
                        &self.tree,
                        screen,
                        (&self.options, self.cross_half),
                        self.color.is_some(),
                        lines,
                    );
                })
            })
    }

    /// The lines `strokes` hands out for `camera`'s picture, styled, then the fixed lines.
    fn lines_with(
        &self,
        camera: &Camera,
        (width, height): (u32, u32),
        strokes: impl FnOnce(&ScreenMap, &mut Styled<'_>),
    ) -> Arc<Vec<Line>> {
        let screen = ScreenMap::new(camera, width, height);
        let mut styled = Styled {
            lines: Vec::new(),
            by: self,
        };
        strokes(&screen, &mut styled);
        let mut lines = styled.lines;
        lines.extend_from_slice(&self.fixed);
        Arc::new(lines)
    }
}

/// The methods whose flips a view marks: both of A and B for the angle between them, else
/// the view's own.
fn flipping_methods(measure: Measure, methods: &[Method]) -> Vec<Method> {
    match measure {
        Measure::Ab => vec![Method::AxisAngle, Method::Frenet],
        _ => methods.to_vec(),
    }
}

/// The default direction from the scene's centre to the camera, from the path's principal
/// axes: `VIEW_FLAT` for a flat path, `VIEW_SOLID` for one that fills space, signs
/// chosen so that the camera looks from above.
#[must_use]
pub fn view_from_shape(path: &Path) -> DVec3 {
    let [
        (_, long),
        (middle_variance, middle),
        (least_variance, normal),
    ] = pathfollow_core::analysis::principal_axes(path);
    let flatness = if middle_variance > 0.0 {
        least_variance / middle_variance
    } else {
        0.0
    };
    let w = ((flatness - FLATNESS.0) / (FLATNESS.1 - FLATNESS.0)).clamp(0.0, 1.0);
    let w = w * w * (3.0 - 2.0 * w); // smoothstep
    let [a, b, c] = [0, 1, 2].map(|i| VIEW_FLAT[i] + (VIEW_SOLID[i] - VIEW_FLAT[i]) * w);
    // each axis's sign is free: take the combination highest above the path
    let mut best = DVec3::new(0.35, 0.6, 1.0);
    let mut best_y = f64::NEG_INFINITY;
    for signs in 0..8 {
        let sign = |bit: i32| if signs & bit == 0 { 1.0 } else { -1.0 };
        let d =
            (long * (a * sign(1)) + middle * (b * sign(2)) + normal * (c * sign(4))).normalize();
        if d.is_finite() && d.y > best_y + 1e-12 {
            best_y = d.y;
            best = d;
        }
    }
    best
}

impl SceneBuilder {
    /// Prepares the static parts (curve, polygon, tangents, grid) once, for the path and
    /// methods the caller `prepared`. `mesh` is already centred and scaled; sharing it
    /// (`Arc`) lets a renderer that draws many builders' scenes reuse its buffers.
    #[must_use]
    pub fn new(prepared: Prepared<'_>, mesh: Arc<Mesh>, options: SceneOptions) -> Self {
        let path = prepared.methods.path();
        let curve = path.curve();
        let (mut lo, mut hi) = curve.bounding_box();
        if options.path.control_polygon {
            for p in curve.control_points() {
                lo = lo.min(*p);
                hi = hi.max(*p);
            }
        }
        // room for the model anywhere along the path
        let model_size = f64::from(mesh.size());
        let reach = model_size * MODEL_REACH;
        let framed = Arc::new(framed_points(path, options.path.control_polygon));

        lo -= DVec3::splat(reach);
        hi += DVec3::splat(reach);
        let mut fixed = Vec::new();
        if options.path.grid {
            fixed.extend(ground_grid(lo, hi));
        }
        let mut marks = Vec::new();
        let mut color_bar = None;
        let mut color = None;
        if let (Some(measure), Some(along)) = (options.path.curve_color, prepared.along) {
            // compare's samples for the colours; the flips marked are compare's
            let method = Method::first_of(&options.methods);
            let range = along.range(measure);
            color = Some(CurveColor {
                measure,
                per_segment: DEFAULT_SAMPLES_PER_SEGMENT,
                values: along.values(measure, method).to_vec(),
                range,
            });
            color_bar = Some(ColorBar { measure, range });
            let (flipping, r) = (
                flipping_methods(measure, &options.methods),
                (hi - lo).length() * FLIP_MARK,
            );
            for &(method, u) in prepared.flips {
                if !flipping.contains(&method) {
                    continue;
                }
                let color = method_color(method);
                let at = path.position(u);
                fixed.extend(Line::cross(at, r, color, widths::FLIP_MARK));
                marks.push(Mark {
                    at,
                    text: format!("{} flips, u {u:.2}", method.name()),
                    color,
                });
            }
        }
        let lines = Arc::new(PathLines {
            path: path.clone(),
            tree: SegmentTree::new(curve),
            options: options.path,
            cross_half: (hi - lo).length() * CONTROL_CROSS,
            color,
            fixed,
            kept: Kept::new(),
            kept_around: Kept::new(),
        });
        let view_from_shape = view_from_shape(path);
        let orienters = orienters_of(prepared.methods, &options.methods);
        let ribbon = Ribbon::new(&options, &orienters, &lines, model_size);
        Self {
            ribbon,
            path: path.clone(),
            model: Arc::new(ModelDetail::new(mesh)),
            model_size,
            options,
            orienters,
            lines,
            bounds: (lo, hi),
            framed,
            view_from_shape,
            annotations: Annotations { color_bar, marks },
            edit: None,
        }
    }

    /// This builder's scene for `path`, an edit of its path (or of the path it was itself
    /// an edit of) that changed at most [`MAX_EDITED_SEGMENTS`] segments and no segment
    /// count: the path's lines outside the changed stretch are the ones already made (and
    /// drawn: the renderer keeps their layer while the camera stays), only the stretch's
    /// are made for each picture, over them. The frame is the new path's: the object, its
    /// orienters (taken from `methods`, every method prepared on the new path) and the
    /// stretch. What depends on
    /// the whole path stays as it was before the edit until a builder is made anew: the
    /// grid and the default camera's bounds, the flip marks. `None` where that cannot be
    /// (a coloured curve or a ribbon, which change along the whole path; a longer stretch;
    /// a path of another segment count): make the builder anew.
    #[must_use]
    pub fn edited(&self, methods: &EveryMethod) -> Option<SceneBuilder> {
        let path = methods.path();
        if self.options.path.curve_color.is_some() || self.ribbon.is_some() {
            return None;
        }
        let before = self
            .edit
            .as_ref()
            .map_or(&self.lines, |e| &e.before)
            .clone();
        let stretch = pathfollow_core::influence::EditedStretch::between(
            &before.path,
            path,
            &pathfollow_core::influence::Within::EXACT,
        );
        let segments = match stretch {
            Some(s)
                if s.before_end == s.after_end
                    && s.after_end - s.first_segment <= MAX_EDITED_SEGMENTS
                    && before.path.curve().segment_count() == path.curve().segment_count() =>
            {
                s.first_segment..s.after_end
            }
            None => 0..0,
            Some(_) => return None,
        };
        let orienters = orienters_of(methods, &self.options.methods);
        Some(SceneBuilder {
            path: path.clone(),
            model: self.model.clone(),
            model_size: self.model_size,
            options: self.options.clone(),
            orienters,
            lines: before.clone(),
            bounds: self.bounds,
            framed: self.framed.clone(),
            view_from_shape: self.view_from_shape,
            annotations: self.annotations.clone(),
            ribbon: None,
            edit: Some(EditedLines { before, segments }),
        })
    }

    /// One builder per entry of `views`, views of the same path and mesh (compare mode),
    /// all from what the caller `prepared` once: where the static parts do not depend on a
    /// view's methods (the same path options, and a curve in its own colour or coloured by A
    /// against B), they are made once and shared, lines and GPU buffer and all.
    #[must_use]
    pub fn for_views(
        prepared: Prepared<'_>,
        mesh: &Arc<Mesh>,
        views: Vec<SceneOptions>,
    ) -> Vec<Self> {
        let mut out: Vec<Self> = Vec::with_capacity(views.len());
        for options in views {
            // the static lines depend on the path's options and the methods' (the curve's
            // colours by twist or step follow the view's method; by A against B they do not)
            let shared = out.first().filter(|first| {
                matches!(options.path.curve_color, None | Some(Measure::Ab))
                    && first.options.path == options.path
            });
            let builder = match shared {
                Some(first) => {
                    let orienters = orienters_of(prepared.methods, &options.methods);
                    Self {
                        ribbon: Ribbon::new(&options, &orienters, &first.lines, first.model_size),
                        orienters,
                        options,
                        path: first.path.clone(),
                        model: first.model.clone(),
                        model_size: first.model_size,
                        lines: first.lines.clone(),
                        bounds: first.bounds,
                        framed: first.framed.clone(),
                        view_from_shape: first.view_from_shape,
                        annotations: first.annotations.clone(),
                        edit: None,
                    }
                }
                None => Self::new(prepared, mesh.clone(), options),
            };
            out.push(builder);
        }
        out
    }

    /// What is drawn over the picture in 2D: the colour bar of the curve and the labels of
    /// the flips (see [`crate::overlay`]).
    #[must_use]
    pub fn annotations(&self) -> &Annotations {
        &self.annotations
    }

    /// The methods this builder shows.
    #[must_use]
    pub fn methods(&self) -> &[Method] {
        &self.options.methods
    }

    /// The path.
    #[must_use]
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The model's largest extent, world units.
    #[must_use]
    pub fn model_size(&self) -> f64 {
        self.model_size
    }

    /// The orientation of the model at `u` by the first method shown (canonical pose to
    /// world, before the model's axis map).
    #[must_use]
    pub fn orientation_at(&self, u: f64) -> pathfollow_core::Orientation {
        self.orienters[0].at(u)
    }

    /// The bounding box the default camera frames.
    #[must_use]
    pub fn bounds(&self) -> (DVec3, DVec3) {
        self.bounds
    }

    /// The default camera for an image of this aspect ratio: the path (the curve, the
    /// control polygon where it is drawn, room for the model along it) as large as the
    /// view allows, clear of the view's label at the top and of the colour bar at the
    /// bottom where the curve is coloured ([`FRAMING_MARGINS`], [`COLOR_BAR_MARGIN`]).
    #[must_use]
    pub fn default_camera(&self, aspect: f64) -> Camera {
        let mut margins = FRAMING_MARGINS;
        if self.annotations.color_bar.is_some() {
            margins.bottom = COLOR_BAR_MARGIN;
        }
        Camera::framing_points(
            &self.framed,
            self.model_size * MODEL_HALF,
            self.options.view_from.unwrap_or(self.view_from_shape),
            aspect,
            margins,
        )
    }

    /// The camera of `rig` with the object at `u`, `fraction` of the way through its run
    /// (`core::shot`'s rigs: a chase, the seat, a second path, a fixed point), turned by the
    /// first method shown, with a vertical field of view of `fov_y` radians and its far
    /// plane past the whole scene ([`Camera::of_pose`]).
    #[must_use]
    pub fn rig_camera(&self, rig: &CameraRig, fov_y: f64, u: f64, fraction: f64) -> Camera {
        let moment = Moment {
            u,
            fraction,
            rotation: self.orientation_at(u).rotation,
        };
        let pose = rig.pose(
            &self.path,
            self.options.methods[0],
            &moment,
            self.model_size,
        );
        let (lo, hi) = self.bounds;
        let reach = (hi - lo).length() + pose.eye.distance(0.5 * (lo + hi));
        Camera::of_pose(&pose, fov_y, reach)
    }

    /// The scene with the object at `u`, seen by `camera` in a picture of `size` (width,
    /// height) pixels (the size the path's lines are made for: the renderer's target, not the
    /// window).
    #[must_use]
    pub fn scene_at(&self, u: f64, camera: Camera, size: (u32, u32)) -> Scene {
        self.scene_with(u, camera, size, &Overlays::default())
    }

    /// [`scene_at`](Self::scene_at) with `overlays` drawn over it: the model at
    /// interpolated keys with its exact pose as a ghost, ghosts of another time, extra
    /// lines (the viewer's picture of what an edit did).
    #[must_use]
    pub fn scene_with(
        &self,
        u: f64,
        camera: Camera,
        (width, height): (u32, u32),
        overlays: &Overlays<'_>,
    ) -> Scene {
        let keyed = overlays.keyed;
        let position = self.path.position(u);
        // the cars behind the first, where they are on the path
        let cars: Vec<f64> = overlays.train.map_or_else(Vec::new, |train| {
            train
                .cars(&self.path, u)
                .into_iter()
                .skip(1)
                .flatten()
                .collect()
        });
        let to_canonical = self.options.axes.to_canonical();
        let mut meshes = Vec::new();
        let mut lines = Vec::new();
        let compare = self.orienters.len() > 1;
        let size = self.model_size;
        let mut ghosts = Vec::new();
        for o in &self.orienters {
            let method = o.method();
            let exact: DQuat = o.at(u).rotation * to_canonical;
            let q = keyed.map_or(exact, |keyed| keyed(method) * to_canonical);
            // a model with colours of its own is drawn in them, in compare mode too (the
            // views' labels name the methods)
            let color = if !self.model.full().colors.is_empty() {
                colors::WHITE
            } else if compare {
                method_color(method)
            } else {
                colors::MODEL
            };
            let transform = DMat4::from_rotation_translation(q, position);
            meshes.push(MeshInstance {
                mesh: self.model.for_view(&camera, height, &transform),
                transform,
                color,
                back_color: None,
            });
            for &car in &cars {
                let transform = DMat4::from_rotation_translation(
                    o.at(car).rotation * to_canonical,
                    self.path.position(car),
                );
                meshes.push(MeshInstance {
                    mesh: self.model.for_view(&camera, height, &transform),
                    transform,
                    color,
                    back_color: None,
                });
            }
            if keyed.is_some() {
                let transform = DMat4::from_rotation_translation(exact, position);
                ghosts.push(MeshInstance {
                    mesh: self.model.for_view(&camera, height, &transform),
                    transform,
                    color: colors::EXACT_GHOST,
                    back_color: None,
                });
            }
            if self.options.frame_axes && !compare {
                let frame = q * to_canonical.inverse();
                for (k, axis) in [DVec3::X, DVec3::Y, DVec3::Z].into_iter().enumerate() {
                    lines.push(Line {
                        a: position,
                        b: position + frame * axis * (size * FRAME_AXIS_LENGTH),
                        color: colors::AXES[k],
                        width: widths::FRAME_AXES,
                    });
                }
            }
        }
        if let Some(ribbon) = &self.ribbon {
            meshes.push(ribbon.for_view(&camera, width, height));
        }
        meshes.extend(overlays.ghosts.iter().map(|&transform| {
            let transform = transform * DMat4::from_quat(to_canonical);
            MeshInstance {
                mesh: self.model.for_view(&camera, height, &transform),
                transform,
                color: colors::BEFORE_GHOST,
                back_color: None,
            }
        }));
        lines.extend_from_slice(overlays.lines);
        // translucent, so after everything solid
        meshes.extend(ghosts);
        let static_lines = match &self.edit {
            // the lines before the edit but for its stretch, and the stretch's of this path
            Some(e) => {
                let screen = ScreenMap::new(&camera, width, height);
                let mut stretch = Styled {
                    lines: Vec::new(),
                    by: &e.before,
                };
                crate::lod::stretch_strokes(
                    &self.path,
                    &screen,
                    (&e.before.options, e.before.cross_half),
                    e.segments.clone(),
                    &mut stretch,
                );
                lines.extend(stretch.lines);
                e.before.around(&camera, (width, height), &e.segments)
            }
            None => self.lines.for_view(&camera, width, height),
        };
        Scene {
            meshes,
            static_lines,
            lines,
            line_width_scale: 1.0,
            background: colors::BACKGROUND,
            camera,
        }
    }
}

/// What a view draws over its scene at one moment ([`SceneBuilder::scene_with`]).
#[derive(Default, Clone, Copy)]
pub struct Overlays<'a> {
    /// Each method's model turned by `keyed(method)` instead (canonical pose to world,
    /// before the model's axis map: an orientation interpolated between keys), its exact
    /// pose drawn over it as a translucent ghost ([`colors::EXACT_GHOST`]).
    pub keyed: Option<&'a dyn Fn(Method) -> DQuat>,
    /// Models drawn faint ([`colors::BEFORE_GHOST`]) at these transforms (the canonical
    /// pose to world, before the model's axis map): the object as it was before an edit.
    pub ghosts: &'a [DMat4],
    /// Lines drawn with the frame's own (the curve before an edit, a changed stretch).
    pub lines: &'a [Line],
    /// Copies of the model following the object along the path, each at its own `u` and
    /// turned by the view's methods there ([`Train`]); `None`: the one object.
    pub train: Option<Train>,
}

/// The orienters of `shown` (in order) among `methods`: clones of shared handles.
fn orienters_of(methods: &EveryMethod, shown: &[Method]) -> Vec<Orienter> {
    shown.iter().map(|&m| methods.get(m).clone()).collect()
}

/// A ground grid under the box `[lo, hi]` (at its lowest `y`), spaced by a round number, and
/// the world axes at the origin.
fn ground_grid(lo: DVec3, hi: DVec3) -> Vec<Line> {
    let extent = (hi - lo).max_element().max(1e-9);
    let raw = extent / GRID_LINES;
    let magnitude = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|k| k * magnitude)
        .find(|&s| s >= raw)
        .unwrap_or(raw);
    let y = lo.y;
    let (x0, x1) = ((lo.x / step).floor() * step, (hi.x / step).ceil() * step);
    let (z0, z1) = ((lo.z / step).floor() * step, (hi.z / step).ceil() * step);
    let mut lines = Vec::new();
    let line = |a: DVec3, b: DVec3| Line {
        a,
        b,
        color: colors::GRID,
        width: widths::GRID,
    };
    let mut x = x0;
    while x <= x1 + step * 1e-9 {
        lines.push(line(DVec3::new(x, y, z0), DVec3::new(x, y, z1)));
        x += step;
    }
    let mut z = z0;
    while z <= z1 + step * 1e-9 {
        lines.push(line(DVec3::new(x0, y, z), DVec3::new(x1, y, z)));
        z += step;
    }
    let length = step;
    for (k, axis) in [DVec3::X, DVec3::Y, DVec3::Z].into_iter().enumerate() {
        lines.push(Line {
            a: DVec3::ZERO,
            b: axis * length,
            color: colors::AXES[k],
            width: widths::WORLD_AXES,
        });
    }
    lines
}
