//! The layer of a scene's static lines: drawn once for a camera, a picture size and a line
//! width, and put under every frame of that camera, so that a frame draws only what moves
//! (the meshes and the frame's own lines) however long the path. Two ways to put it under,
//! by what the backend can do ([`LayerWay`]):
//!
//! - **Copy** (Vulkan, Metal, DX12): the layer is multisampled colour and depth of the
//!   frame's own kind, copied sample by sample into the frame's targets. The picture is the
//!   one drawing everything gives (but for exact ties of a line's and a mesh's depth).
//! - **Composite** (OpenGL, so WebGL2 on the page, which cannot copy or sample a
//!   multisampled texture): the lines are drawn once at twice the picture's width and
//!   height, one sample a pixel, into colour and depth textures; a triangle over the whole
//!   picture writes each pixel's four colours averaged (the antialiasing) and their nearest
//!   depth into every sample of the frame's targets. The meshes are tested against that
//!   depth; where a line only partly covers a pixel (its edge) in front of a mesh, the
//!   pixel shows the line's edge over the background rather than over the mesh. One pass of
//!   the lines, not two: on SwiftShader the lines' vertices are most of a layer's cost.

use std::sync::Weak;

use super::{
    COLOR_FORMAT, DEPTH_FORMAT, FrameBuffers, Globals, RenderTarget, Renderer, begin_pass,
    globals_bound, lines::draw_lines,
};
use crate::drawing::{Color, Line};

/// How a renderer's layers reach their frames (see the module's doc).
pub(super) enum LayerWay {
    /// Copied into the frame's multisampled colour and depth.
    Copy,
    /// Drawn under the frame by a triangle over the whole picture.
    Composite(Composite),
}

impl LayerWay {
    /// The way `device`'s backend can: a copy on Vulkan, Metal and DX12, else (OpenGL and
    /// WebGL2; the browser's WebGPU until a test runs there) the composite, whose pipelines
    /// are made here for `samples` samples a pixel.
    pub(super) fn for_device(
        device: &wgpu::Device,
        samples: u32,
        globals: &wgpu::BindGroupLayout,
        line_module: &wgpu::ShaderModule,
        line_buffers: &[Option<wgpu::VertexBufferLayout<'_>>],
    ) -> LayerWay {
        if matches!(
            device.adapter_info().backend,
            wgpu::Backend::Vulkan | wgpu::Backend::Metal | wgpu::Backend::Dx12
        ) {
            LayerWay::Copy
        } else {
            LayerWay::Composite(Composite::new(
                device,
                samples,
                globals,
                line_module,
                line_buffers,
            ))
        }
    }

    /// Whether a target's colour and depth must take copies (the copy's way).
    pub(super) fn copies(&self) -> bool {
        matches!(self, LayerWay::Copy)
    }
}

/// The composite's pipelines: the lines at one sample a pixel (with globals of their own,
/// for the doubled picture), and the triangle that puts the layer under a frame.
pub(super) struct Composite {
    lines: wgpu::RenderPipeline,
    globals: wgpu::Buffer,
    bound_globals: wgpu::BindGroup,
    under: wgpu::RenderPipeline,
    textures: wgpu::BindGroupLayout,
}

/// The composite's layer is drawn at this many times the picture's width and height.
const SUPERSAMPLING: u32 = 2;

impl Composite {
    fn new(
        device: &wgpu::Device,
        samples: u32,
        globals: &wgpu::BindGroupLayout,
        line_module: &wgpu::ShaderModule,
        line_buffers: &[Option<wgpu::VertexBufferLayout<'_>>],
    ) -> Composite {
        let depth_state = |compare| {
            Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(true),
                depth_compare: Some(compare),
                stencil: Default::default(),
                bias: Default::default(),
            })
        };
        let lines_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("layer lines"),
            bind_group_layouts: &[Some(globals)],
            immediate_size: 0,
        });
        let lines = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("layer lines"),
            layout: Some(&lines_layout),
            vertex: wgpu::VertexState {
                module: line_module,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: line_buffers,
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: depth_state(wgpu::CompareFunction::LessEqual),
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module: line_module,
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: COLOR_FORMAT,
                    blend: Some(wgpu::BlendState::ALPHA_BLENDING),
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        let (layer_globals, bound_globals) = globals_bound(device, globals, "layer globals");
        let texture_entry = |binding, sample_type| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Texture {
                sample_type,
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
            count: None,
        };
        let textures = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("layer"),
            entries: &[
                texture_entry(0, wgpu::TextureSampleType::Float { filterable: false }),
                texture_entry(1, wgpu::TextureSampleType::Float { filterable: false }),
            ],
        });
        let under_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("layer under"),
            bind_group_layouts: &[Some(&textures)],
            immediate_size: 0,
        });
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("layer.wgsl"),
            source: wgpu::ShaderSource::Wgsl(include_str!("../shaders/layer.wgsl").into()),
        });
        let under = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("layer under"),
            layout: Some(&under_layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: depth_state(wgpu::CompareFunction::Always),
            multisample: wgpu::MultisampleState {
                count: samples,
                ..Default::default()
            },
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: COLOR_FORMAT,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        Composite {
            lines,
            globals: layer_globals,
            bound_globals,
            under,
            textures,
        }
    }

    /// Puts `layer` under what `pass` draws next (the composite's way).
    pub(super) fn draw_under(&self, pass: &mut wgpu::RenderPass<'_>, layer: &LineLayer) {
        if let Some(bound) = &layer.bound {
            pass.set_pipeline(&self.under);
            pass.set_bind_group(0, bound, &[]);
            pass.draw(0..3, 0..1);
        }
    }
}

/// The static lines of a scene drawn alone over the cleared background, for as long as
/// their camera, picture size and line width stay; used from the first frame of a target
/// and from the second frame with the same key on (a camera that moves every frame is
/// drawn directly).
pub(super) struct LineLayer {
    pub(super) key: LayerKey,
    color: wgpu::Texture,
    depth: wgpu::Texture,
    /// The composite's binding of `color` and `depth`.
    bound: Option<wgpu::BindGroup>,
}

/// What a layer was drawn from: the lines (held weakly, so that their address stays theirs),
/// the globals (camera, picture size, line width) and the background.
#[derive(Clone)]
pub(super) struct LayerKey {
    pub(super) lines: Weak<Vec<Line>>,
    pub(super) globals: Globals,
    pub(super) background: Color,
}

impl LayerKey {
    pub(super) fn same(&self, other: &LayerKey) -> bool {
        self.lines.ptr_eq(&other.lines)
            && self.lines.strong_count() > 0
            && self.globals == other.globals
            && self.background == other.background
    }
}

impl Renderer {
    /// Draws the static lines into the target's layer unless it holds them already
    /// (`fresh`: same lines, camera, size and background); for the copy's way, copies the
    /// layer's colour and depth samples into the target's textures (the composite's draws
    /// it in the frame's pass).
    pub(super) fn record_layer(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        targets: &mut RenderTarget,
        buffers: &FrameBuffers,
        fresh: bool,
    ) {
        let lines = buffers.lines.map(|i| &self.line_cache[i]);
        let draw_lines = |pass: &mut wgpu::RenderPass<'_>, pipeline, globals| {
            pass.set_bind_group(0, globals, &[]);
            pass.set_pipeline(pipeline);
            if let Some(lines) = lines {
                draw_lines(pass, self.quad_indices.as_ref(), &lines.buffer, lines.count);
            }
        };
        let [r, g, b, a] = buffers.layer_key.background.map(f64::from);
        let background = Some(wgpu::Color { r, g, b, a });
        if !fresh {
            let layer = match targets.layer.take() {
                Some(layer) => LineLayer {
                    key: buffers.layer_key.clone(),
                    ..layer
                },
                None => self.new_layer(targets, buffers.layer_key.clone()),
            };
            let color_view = layer.color.create_view(&Default::default());
            let depth_view = layer.depth.create_view(&Default::default());
            match &self.layer_way {
                LayerWay::Copy => {
                    let mut pass = begin_pass(
                        encoder,
                        &color_view,
                        None,
                        &depth_view,
                        background,
                        wgpu::StoreOp::Store,
                    );
                    draw_lines(&mut pass, &self.line_pipeline, &self.bind_group);
                }
                LayerWay::Composite(composite) => {
                    // the frame's globals for a picture of twice the width and height
                    let mut globals = buffers.layer_key.globals;
                    let [w, h, width_scale, rest] = globals.viewport;
                    let k = SUPERSAMPLING as f32;
                    globals.viewport = [w * k, h * k, width_scale * k, rest];
                    self.queue
                        .write_buffer(&composite.globals, 0, bytemuck::bytes_of(&globals));
                    let mut pass = begin_pass(
                        encoder,
                        &color_view,
                        None,
                        &depth_view,
                        background,
                        wgpu::StoreOp::Store,
                    );
                    draw_lines(&mut pass, &composite.lines, &composite.bound_globals);
                }
            }
            targets.layer = Some(layer);
        }
        let Some(layer) = &targets.layer else {
            return;
        };
        if self.layer_way.copies() {
            let color_target = targets.msaa.as_ref().map_or(&targets.resolve, |(t, _)| t);
            for (from, to) in [(&layer.color, color_target), (&layer.depth, &targets.depth)] {
                encoder.copy_texture_to_texture(
                    from.as_image_copy(),
                    to.as_image_copy(),
                    from.size(),
                );
            }
        }
    }

    /// A layer's textures for `targets`, of the kind this renderer's way needs.
    fn new_layer(&self, targets: &RenderTarget, key: LayerKey) -> LineLayer {
        let device = &self.device;
        let texture = |label, format, samples, usage| {
            let mut size = targets.depth.size();
            if samples == 1 && !self.layer_way.copies() {
                size.width *= SUPERSAMPLING;
                size.height *= SUPERSAMPLING;
            }
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT | usage,
                view_formats: &[],
            })
        };
        match &self.layer_way {
            LayerWay::Copy => LineLayer {
                key,
                color: texture(
                    "line layer",
                    COLOR_FORMAT,
                    targets.samples,
                    wgpu::TextureUsages::COPY_SRC,
                ),
                depth: texture(
                    "line layer depth",
                    DEPTH_FORMAT,
                    targets.samples,
                    wgpu::TextureUsages::COPY_SRC,
                ),
                bound: None,
            },
            LayerWay::Composite(composite) => {
                let color = texture(
                    "line layer",
                    COLOR_FORMAT,
                    1,
                    wgpu::TextureUsages::TEXTURE_BINDING,
                );
                let depth = texture(
                    "line layer depth",
                    DEPTH_FORMAT,
                    1,
                    wgpu::TextureUsages::TEXTURE_BINDING,
                );
                let bound = device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("line layer"),
                    layout: &composite.textures,
                    entries: &[
                        wgpu::BindGroupEntry {
                            binding: 0,
                            resource: wgpu::BindingResource::TextureView(
                                &color.create_view(&Default::default()),
                            ),
                        },
                        wgpu::BindGroupEntry {
                            binding: 1,
                            resource: wgpu::BindingResource::TextureView(
                                &depth.create_view(&Default::default()),
                            ),
                        },
                    ],
                });
                LineLayer {
                    key,
                    color,
                    depth,
                    bound: Some(bound),
                }
            }
        }
    }
}
