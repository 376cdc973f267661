//! 2D drawing into finished pictures: text (the `ab_glyph` rasterizer with the Hack font
//! that `epaint_default_fonts` bundles, never a system font), the annotations of a scene
//! (colour bar, flip labels), the grid of side-by-side views with their labels and legend.

use std::sync::OnceLock;

use ab_glyph::{Font, FontRef, PxScale, ScaleFont};
use pathfollow_core::frames::Method;

use crate::camera::Camera;
use crate::drawing::{Annotations, Color, ColorBar, color_map, colors, method_color};
use crate::gpu::Picture;

/// The bundled font: Hack Regular (MIT and Bitstream Vera licences), as egui ships it.
fn font() -> &'static FontRef<'static> {
    static FONT: OnceLock<FontRef<'static>> = OnceLock::new();
    FONT.get_or_init(|| {
        FontRef::try_from_slice(epaint_default_fonts::HACK_REGULAR)
            .expect("the bundled font parses")
    })
}

/// The colour of text on the scene's light background.
const TEXT: Color = [0.15, 0.16, 0.19, 1.0];

/// Width of `text` in pixels at `size` pixels a line.
#[must_use]
pub fn text_width(text: &str, size: f32) -> f32 {
    let font = font().as_scaled(PxScale::from(size));
    text.chars().map(|c| font.h_advance(font.glyph_id(c))).sum()
}

/// Draws `text` with its top-left corner at `(x, y)` (pixels), `size` pixels a line, blended
/// over the picture by the glyphs' coverage; what falls outside is clipped.
pub fn draw_text(picture: &mut Picture, x: f32, y: f32, size: f32, color: Color, text: &str) {
    let font = font().as_scaled(PxScale::from(size));
    let mut pen = x;
    let baseline = y + font.ascent();
    for c in text.chars() {
        let id = font.glyph_id(c);
        let glyph = id.with_scale_and_position(size, ab_glyph::point(pen, baseline));
        pen += font.h_advance(id);
        let Some(outline) = font.outline_glyph(glyph) else {
            continue;
        };
        let bounds = outline.px_bounds();
        outline.draw(|gx, gy, coverage| {
            let px = bounds.min.x as i64 + i64::from(gx);
            let py = bounds.min.y as i64 + i64::from(gy);
            blend(picture, px, py, color, coverage);
        });
    }
}

/// Draws `text` as [`draw_text`] does, over a thin dark outline so that light colours
/// (frenet's yellow) read on the light background; the glyphs keep `color` exactly.
pub fn draw_label(picture: &mut Picture, x: f32, y: f32, size: f32, color: Color, text: &str) {
    let luminance = 0.2126 * color[0] + 0.7152 * color[1] + 0.0722 * color[2];
    if luminance > LIGHT {
        let outline = [TEXT[0], TEXT[1], TEXT[2], 0.3];
        for (dx, dy) in [(-1.0, 0.0), (1.0, 0.0), (0.0, -1.0), (0.0, 1.0)] {
            draw_text(picture, x + dx, y + dy, size, outline, text);
        }
    }
    draw_text(picture, x, y, size, color, text);
}

/// Draws a label that must read over the scene's lines (a flip's): on a halo of the
/// background colour, in a darker shade of `color`.
fn draw_mark_label(picture: &mut Picture, x: f32, y: f32, size: f32, color: Color, text: &str) {
    let halo = colors::BACKGROUND;
    for (dx, dy) in [
        (-2.0, 0.0),
        (2.0, 0.0),
        (0.0, -2.0),
        (0.0, 2.0),
        (-1.5, -1.5),
        (1.5, 1.5),
        (-1.5, 1.5),
        (1.5, -1.5),
    ] {
        draw_text(picture, x + dx, y + dy, size, halo, text);
    }
    let dark = [color[0] * 0.72, color[1] * 0.72, color[2] * 0.72, 1.0];
    draw_text(picture, x, y, size, dark, text);
}

/// Colours lighter than this (relative luminance) get an outline on the light background.
const LIGHT: f32 = 0.55;

/// Blends `color` over the pixel at `(x, y)` with weight `alpha` (clipped to the picture).
fn blend(picture: &mut Picture, x: i64, y: i64, color: Color, alpha: f32) {
    if x < 0 || y < 0 || x >= i64::from(picture.width) || y >= i64::from(picture.height) {
        return;
    }
    let i = ((y as usize) * picture.width as usize + x as usize) * 4;
    let a = alpha.clamp(0.0, 1.0) * color[3];
    for (channel, &c) in picture.rgba[i..i + 3].iter_mut().zip(&color[..3]) {
        let old = f32::from(*channel);
        *channel = (old + (c * 255.0 - old) * a).round() as u8;
    }
}

/// Fills the rectangle `[x0, x1) × [y0, y1)` (clipped) with `color`.
fn fill(picture: &mut Picture, (x0, y0): (i64, i64), (x1, y1): (i64, i64), color: Color) {
    for y in y0..y1 {
        for x in x0..x1 {
            blend(picture, x, y, color, 1.0);
        }
    }
}

/// The text size for a picture of this height: readable in small views, not huge in large
/// ones.
fn text_size(height: u32) -> f32 {
    (height as f32 / 24.0).clamp(11.0, 22.0)
}

/// Draws a scene's annotations over its picture, seen by `camera`: the flip labels beside
/// their places and the colour bar of the curve in the bottom-left corner.
pub fn draw_annotations(picture: &mut Picture, annotations: &Annotations, camera: &Camera) {
    let size = text_size(picture.height);
    for mark in &annotations.marks {
        if let Some((x, y)) = camera.project(mark.at, picture.width, picture.height) {
            draw_mark_label(
                picture,
                x as f32 + 0.8 * size,
                y as f32 + 0.4 * size,
                size,
                mark.color,
                &mark.text,
            );
        }
    }
    if let Some(bar) = &annotations.color_bar {
        let (w, h) = (picture.width as f32, picture.height as f32);
        let bar_w = (0.35 * w).clamp(60.0, 320.0);
        let (x, y) = (0.5 * size, h - 2.6 * size);
        draw_color_bar(picture, bar, (x, y), bar_w, size);
    }
}

/// A colour bar of `width` pixels at `(x, y)` with its description above and its range's
/// ends written below it.
fn draw_color_bar(
    picture: &mut Picture,
    bar: &ColorBar,
    (x, y): (f32, f32),
    width: f32,
    size: f32,
) {
    let height = (0.6 * size).max(4.0);
    for i in 0..width.max(1.0) as i64 {
        let t = i as f64 / (width as f64 - 1.0).max(1.0);
        let c = color_map(bar.measure, t);
        fill(
            picture,
            (x as i64 + i, y as i64),
            (x as i64 + i + 1, (y + height) as i64),
            c,
        );
    }
    // the description fits the bar's width (a compare grid's legend cell is narrow)
    let small = 0.85 * size;
    let wide = text_width(bar.measure.description(), small);
    let small = if wide > width {
        small * width / wide
    } else {
        small
    };
    draw_text(
        picture,
        x,
        y - 1.2 * small,
        small,
        TEXT,
        bar.measure.description(),
    );
    let (lo, hi) = bar.range;
    let lo = format!("{lo:.1}");
    let hi = format!("{hi:.1}");
    draw_text(picture, x, y + height + 0.1 * small, small, TEXT, &lo);
    draw_text(
        picture,
        x + width - text_width(&hi, small),
        y + height + 0.1 * small,
        small,
        TEXT,
        &hi,
    );
}

/// Side-by-side views: `cols = min(n, 3)`, `rows = ceil(n / cols)`, cells of
/// `(width / cols) × (height / rows)` pixels in row-major order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Grid {
    /// Columns.
    pub cols: u32,
    /// Rows.
    pub rows: u32,
    /// One cell's width, pixels.
    pub cell_width: u32,
    /// One cell's height, pixels.
    pub cell_height: u32,
}

/// How the methods are shown: the one way the render command and the viewer lay out
/// their views.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Layout {
    /// One method's view.
    Single(Method),
    /// One view per method, side by side in a [`Grid`], each labelled.
    Grid(Vec<Method>),
    /// One view with a ghost copy of the model per method.
    Overlay(Vec<Method>),
}

impl Layout {
    /// The methods of each view, in order.
    #[must_use]
    pub fn views(&self) -> Vec<Vec<Method>> {
        match self {
            Layout::Single(m) => vec![vec![*m]],
            Layout::Overlay(ms) => vec![ms.clone()],
            Layout::Grid(ms) => ms.iter().map(|&m| vec![m]).collect(),
        }
    }

    /// The grid the views are put in within a picture of `width × height`; `None` where
    /// one view fills the picture.
    #[must_use]
    pub fn grid(&self, width: u32, height: u32) -> Option<Grid> {
        match self {
            Layout::Grid(ms) => Some(Grid::for_views(ms.len(), width, height)),
            Layout::Single(_) | Layout::Overlay(_) => None,
        }
    }
}

/// Width of the border between cells, pixels.
const BORDER: u32 = 1;

/// The border's colour.
const BORDER_COLOR: Color = [0.70, 0.71, 0.74, 1.0];

impl Grid {
    /// The grid of `views` views (at least 1) in a picture of `width × height`.
    #[must_use]
    pub fn for_views(views: usize, width: u32, height: u32) -> Grid {
        let n = views.max(1) as u32;
        let cols = n.min(3);
        let rows = n.div_ceil(cols);
        Grid {
            cols,
            rows,
            cell_width: (width / cols).max(1),
            cell_height: (height / rows).max(1),
        }
    }

    /// The top-left pixel of cell `i` (row-major).
    #[must_use]
    pub fn origin(&self, i: usize) -> (u32, u32) {
        let i = i as u32;
        (
            (i % self.cols) * self.cell_width,
            (i / self.cols) * self.cell_height,
        )
    }

    /// Cells in all.
    #[must_use]
    pub fn cells(&self) -> usize {
        (self.cols * self.rows) as usize
    }

    /// Puts the views (each `cell_width × cell_height`) side by side in a picture of
    /// `width × height`, labels each with its method's name in the method's colour in its
    /// top-left corner, draws a thin border between cells, and fills a spare cell with a
    /// legend of the methods (and `bar`, where the curve is coloured).
    #[must_use]
    pub fn compose(
        &self,
        views: &[(Method, Picture)],
        width: u32,
        height: u32,
        bar: Option<&ColorBar>,
    ) -> Picture {
        let mut out = Picture {
            width,
            height,
            rgba: background(width, height),
        };
        for (i, (_, view)) in views.iter().enumerate() {
            let (x0, y0) = self.origin(i);
            for row in 0..view.height.min(height - y0) {
                let src = (row * view.width) as usize * 4;
                let dst = ((y0 + row) * width + x0) as usize * 4;
                let n = view.width.min(width - x0) as usize * 4;
                out.rgba[dst..dst + n].copy_from_slice(&view.rgba[src..src + n]);
            }
        }
        // the label stays inside the cell's top sixth
        let size = (self.cell_height as f32 / 14.0)
            .clamp(12.0, 28.0)
            .min(self.cell_height as f32 / 6.0 * 0.75);
        for (i, (method, _)) in views.iter().enumerate() {
            let (x0, y0) = self.origin(i);
            draw_text(
                &mut out,
                x0 as f32 + 0.5 * size,
                y0 as f32 + 0.15 * size,
                size,
                method_color(*method),
                method.name(),
            );
        }
        if views.len() < self.cells() {
            let (x0, y0) = self.origin(views.len());
            let mut y = y0 as f32 + 0.5 * size;
            draw_text(&mut out, x0 as f32 + 0.5 * size, y, size, TEXT, "methods");
            y += 1.5 * size;
            for (method, _) in views {
                let c = method_color(*method);
                fill(
                    &mut out,
                    (i64::from(x0) + (0.5 * size) as i64, (y + 0.2 * size) as i64),
                    (i64::from(x0) + (1.3 * size) as i64, (y + 0.9 * size) as i64),
                    c,
                );
                draw_label(&mut out, x0 as f32 + 1.7 * size, y, size, c, method.name());
                y += 1.3 * size;
            }
            if let Some(bar) = bar {
                let w = (self.cell_width as f32 - size).max(20.0);
                draw_color_bar(
                    &mut out,
                    bar,
                    (x0 as f32 + 0.5 * size, y + 1.6 * size),
                    w.min(320.0),
                    size,
                );
            }
        }
        for c in 1..self.cols {
            let x = i64::from(c * self.cell_width);
            fill(
                &mut out,
                (x - i64::from(BORDER), 0),
                (x, i64::from(height)),
                BORDER_COLOR,
            );
        }
        for r in 1..self.rows {
            let y = i64::from(r * self.cell_height);
            fill(
                &mut out,
                (0, y - i64::from(BORDER)),
                (i64::from(width), y),
                BORDER_COLOR,
            );
        }
        out
    }
}

/// A picture's worth of the scene's background colour.
fn background(width: u32, height: u32) -> Vec<u8> {
    let c = colors::BACKGROUND.map(|v| (v * 255.0).round() as u8);
    c.iter()
        .copied()
        .cycle()
        .take((width * height * 4) as usize)
        .collect()
}
