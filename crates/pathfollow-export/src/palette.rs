//! The colours of pathfollow's pictures and exports: each method's, and the scales of the
//! measures that colour the curve. Core gives numbers and no colours; the renderer draws
//! with these (`pathfollow_render::drawing` re-exports them) and the glTF export paints its
//! materials with them ([`Palette`]), so a picture and an export agree.

use pathfollow_core::compare::Measure;
use pathfollow_core::frames::Method;

/// The colours an export paints with (RGBA, components in `0..=1`, sRGB): a method's (its
/// ribbon, light above and dark beneath) and a measure's scale at `t` in `[0, 1]` (the
/// coloured curve). Core gives the numbers, and this module the colours of pathfollow's
/// pictures ([`Palette::PATHFOLLOW`], which the renderer draws with too, as the command line,
/// the viewer and the Python module export); [`Palette::GREY`], the default, paints
/// everything a light grey.
#[derive(Debug, Clone, Copy)]
pub struct Palette {
    /// The colour of a method.
    pub method: fn(Method) -> [f32; 4],
    /// The colour of `t` on the scale of a measure.
    pub measure: fn(Measure, f64) -> [f32; 4],
}

impl Palette {
    /// pathfollow's colours: [`method_color`] and [`color_map`].
    pub const PATHFOLLOW: Palette = Palette {
        method: method_color,
        measure: color_map,
    };

    /// Every method and every value light grey.
    pub const GREY: Palette = Palette {
        method: |_| [0.8, 0.8, 0.8, 1.0],
        measure: |_, _| [0.8, 0.8, 0.8, 1.0],
    };
}

impl Default for Palette {
    fn default() -> Self {
        Palette::GREY
    }
}

/// The methods' colours in the order of [`Method::ALL`] (axis-angle red, frenet yellow, rmf
/// green, world-up blue, banked violet), and more for methods to come.
const METHOD_COLORS: [[f32; 4]; 8] = [
    [0.90, 0.30, 0.25, 1.0],
    [0.95, 0.70, 0.10, 1.0],
    [0.25, 0.70, 0.35, 1.0],
    [0.30, 0.50, 0.95, 1.0],
    [0.70, 0.35, 0.85, 1.0],
    [0.10, 0.65, 0.75, 1.0],
    [0.85, 0.45, 0.65, 1.0],
    [0.55, 0.45, 0.30, 1.0],
];

/// The colour of `method` (RGBA, components in `0..=1`, sRGB) in pictures, plots and
/// exports: compare mode's views and ghosts, labels, ribbons. A method's place in
/// [`Method::ALL`] picks it, so that a new method has one.
#[must_use]
pub fn method_color(method: Method) -> [f32; 4] {
    let place = Method::ALL.iter().position(|&m| m == method).unwrap_or(0);
    METHOD_COLORS[place % METHOD_COLORS.len()]
}

/// The colour (RGBA, components in `0..=1`, sRGB) of `t` in `[0, 1]` on the scale of
/// `measure`: a diverging blue, grey, red scale for the signed twist (grey is no twist),
/// and a sequential one from grey-blue through yellow to red for the others (0 is the calm
/// end). Values outside are clamped; not a number is 0. The glTF export paints its curve
/// with it too.
#[must_use]
pub fn color_map(measure: Measure, t: f64) -> [f32; 4] {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    } as f32;
    let stops: &[[f32; 3]] = match measure {
        Measure::Twist => &[
            [0.13, 0.40, 0.85],
            [0.55, 0.70, 0.92],
            [0.80, 0.80, 0.82],
            [0.95, 0.62, 0.45],
            [0.80, 0.12, 0.12],
        ],
        _ => &[
            [0.45, 0.55, 0.75],
            [0.30, 0.70, 0.60],
            [0.90, 0.80, 0.20],
            [0.95, 0.50, 0.10],
            [0.80, 0.10, 0.10],
        ],
    };
    let x = t * (stops.len() - 1) as f32;
    let i = (x.floor() as usize).min(stops.len() - 2);
    let f = x - i as f32;
    let (a, b) = (stops[i], stops[i + 1]);
    [
        a[0] + (b[0] - a[0]) * f,
        a[1] + (b[1] - a[1]) * f,
        a[2] + (b[2] - a[2]) * f,
        1.0,
    ]
}
