//! The lines' GPU side: each line is four vertices (its corners, each with the whole line;
//! `shaders/line.wgsl` places them), drawn through one index buffer that all line buffers
//! share.

use std::sync::Weak;

use wgpu::util::DeviceExt;

use crate::drawing::{Color, Line};

/// Vertices of the quad that draws one line, see `shaders/line.wgsl`.
///
/// Lines are plain vertices, not instances: SwiftShader (the page's WebGL2 without a GPU)
/// pays about 12 µs an instance, so that the page's layer of a 100,000-point walk (86,000
/// lines) took 1.5 s instanced and a tenth of that as vertices. llvmpipe gains too: the
/// desktop viewer's spiral (212 lines a frame) went from 37 to 41-45 frames/s.
const LINE_CORNERS: u32 = 4;

/// The indices of a line's two triangles (corners 0 1 2 and 0 2 3), in the renderer's
/// shared [`QuadIndices`].
const LINE_INDICES: u32 = 6;

/// One vertex of a line: the whole line, as the shader reads it.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct LineRaw {
    a: [f32; 3],
    b: [f32; 3],
    color: Color,
    width: f32,
}

/// The vertex layout of a [`line_buffer`].
pub(super) fn vertex_layout() -> wgpu::VertexBufferLayout<'static> {
    const ATTRIBUTES: [wgpu::VertexAttribute; 4] =
        wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x4, 3 => Float32];
    wgpu::VertexBufferLayout {
        array_stride: std::mem::size_of::<LineRaw>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &ATTRIBUTES,
    }
}

/// A vertex buffer of `lines` ([`LINE_CORNERS`] vertices a line, each with the whole line:
/// the shader places its corner) and their count; `None` for none.
pub(super) fn line_buffer(device: &wgpu::Device, lines: &[Line]) -> Option<(wgpu::Buffer, u32)> {
    if lines.is_empty() {
        return None;
    }
    let raw: Vec<LineRaw> = lines
        .iter()
        .flat_map(|l| {
            let line = LineRaw {
                a: l.a.as_vec3().to_array(),
                b: l.b.as_vec3().to_array(),
                color: l.color,
                width: l.width,
            };
            [line; LINE_CORNERS as usize]
        })
        .collect();
    let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("lines"),
        contents: bytemuck::cast_slice(&raw),
        usage: wgpu::BufferUsages::VERTEX,
    });
    Some((buffer, lines.len() as u32))
}

/// The uploaded static lines of a scene.
pub(super) struct CachedLines {
    pub(super) lines: Weak<Vec<Line>>,
    pub(super) buffer: wgpu::Buffer,
    pub(super) count: u32,
}

/// The index buffer that all line buffers share: line `k`'s triangles are `4k, 4k+1, 4k+2`
/// and `4k, 4k+2, 4k+3`. It covers the longest line buffer drawn so far, and grows by
/// doubling.
pub(super) struct QuadIndices {
    buffer: wgpu::Buffer,
    lines: u32,
}

impl QuadIndices {
    /// Indices for `lines` lines.
    fn new(device: &wgpu::Device, lines: u32) -> QuadIndices {
        let indices: Vec<u32> = (0..lines)
            .flat_map(|k| {
                let c = k * LINE_CORNERS;
                [c, c + 1, c + 2, c, c + 2, c + 3]
            })
            .collect();
        let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("line quads"),
            contents: bytemuck::cast_slice(&indices),
            usage: wgpu::BufferUsages::INDEX,
        });
        QuadIndices { buffer, lines }
    }

    /// Makes sure `slot` covers `lines` lines.
    pub(super) fn cover(slot: &mut Option<QuadIndices>, device: &wgpu::Device, lines: u32) {
        if slot.as_ref().is_none_or(|q| q.lines < lines) {
            let lines = lines.max(slot.as_ref().map_or(0, |q| q.lines * 2));
            *slot = Some(QuadIndices::new(device, lines));
        }
    }
}

/// Draws `count` lines of `buffer` (a [`line_buffer`]) in `pass`, with the pipeline set.
pub(super) fn draw_lines(
    pass: &mut wgpu::RenderPass<'_>,
    indices: Option<&QuadIndices>,
    buffer: &wgpu::Buffer,
    count: u32,
) {
    let Some(indices) = indices else { return };
    pass.set_vertex_buffer(0, buffer.slice(..));
    pass.set_index_buffer(indices.buffer.slice(..), wgpu::IndexFormat::Uint32);
    pass.draw_indexed(0..count.min(indices.lines) * LINE_INDICES, 0, 0..1);
}
