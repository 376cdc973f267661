//! Shows a view's picture in the window: a paint callback that draws the renderer's
//! texture straight into egui's render pass with a copy shader (one bilinear sample a
//! pixel, no blending), instead of an egui image.
//!
//! On a software rasterizer every pixel egui shades costs: its general shader, with
//! blending, took about 22 ms a frame for a 940x720 view on llvmpipe here, more than
//! drawing the 3D view itself. The copy writes the same pixels for a fraction of that.

use eframe::egui;
use eframe::egui_wgpu::{self, wgpu};

/// The copy pipeline for egui's target format.
pub(super) struct Blit {
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
}

/// The vertex shader draws one triangle over the viewport egui sets to the callback's
/// rectangle; the fragment shader samples the picture (sRGB-encoded values, as egui's
/// images hold) and, for an sRGB target, decodes them so that the target encodes them back.
const SHADER: &str = "
@group(0) @binding(0) var picture: texture_2d<f32>;
@group(0) @binding(1) var smooth_sampler: sampler;
struct Out { @builtin(position) position: vec4<f32>, @location(0) uv: vec2<f32> };
@vertex fn vs(@builtin(vertex_index) i: u32) -> Out {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return Out(vec4<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 0.0, 1.0), uv);
}
@fragment fn fs_copy(v: Out) -> @location(0) vec4<f32> {
    return textureSample(picture, smooth_sampler, v.uv);
}
@fragment fn fs_to_linear(v: Out) -> @location(0) vec4<f32> {
    let c = textureSample(picture, smooth_sampler, v.uv);
    let low = c.rgb / 12.92;
    let high = pow((c.rgb + vec3<f32>(0.055)) / 1.055, vec3<f32>(2.4));
    return vec4<f32>(select(high, low, c.rgb <= vec3<f32>(0.04045)), c.a);
}
";

impl Blit {
    /// The pipeline for egui's render pass: `target` is its colour format; egui draws
    /// without multisampling and without depth (eframe's defaults, which the viewer keeps).
    pub(super) fn new(device: &wgpu::Device, target: wgpu::TextureFormat) -> Blit {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("view blit"),
            source: wgpu::ShaderSource::Wgsl(SHADER.into()),
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("view blit"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("view blit"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("view blit"),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: None,
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some(if target.is_srgb() {
                    "fs_to_linear"
                } else {
                    "fs_copy"
                }),
                compilation_options: Default::default(),
                targets: &[Some(target.into())],
            }),
            multiview_mask: None,
            cache: None,
        });
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("view blit"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        Blit {
            pipeline,
            layout,
            sampler,
        }
    }

    /// What the callback of one picture binds: the picture and the sampler.
    pub(super) fn bind(
        &self,
        device: &wgpu::Device,
        picture: &wgpu::TextureView,
    ) -> wgpu::BindGroup {
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("view blit"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(picture),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::Sampler(&self.sampler),
                },
            ],
        })
    }

    /// The paint callback that shows the picture of `bound` in `rect`.
    pub(super) fn paint(&self, rect: egui::Rect, bound: &wgpu::BindGroup) -> egui::PaintCallback {
        egui_wgpu::Callback::new_paint_callback(
            rect,
            Paint {
                pipeline: self.pipeline.clone(),
                bound: bound.clone(),
            },
        )
    }
}

/// One picture's draw in egui's pass.
struct Paint {
    pipeline: wgpu::RenderPipeline,
    bound: wgpu::BindGroup,
}

impl egui_wgpu::CallbackTrait for Paint {
    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        render_pass: &mut wgpu::RenderPass<'static>,
        _resources: &egui_wgpu::CallbackResources,
    ) {
        render_pass.set_pipeline(&self.pipeline);
        render_pass.set_bind_group(0, &self.bound, &[]);
        render_pass.draw(0..3, 0..1);
    }
}
