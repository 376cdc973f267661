//! A big model through the renderer against wgpu alone: a UV sphere of 1,001,112 triangles
//! drawn at 640x480 with 4x multisampling and a depth buffer, then read back, once through
//! [`Renderer`] (the whole scene path: instance upload, cached mesh buffers, the lit mesh
//! pipeline, the line pass with nothing in it) and once through a bare wgpu pipeline of
//! the same shape written here (one uniform, one vertex and index buffer, a shader that only
//! shades by the normal), on the same device. The ratio tells what is the renderer's and
//! what is the rasterizer's (llvmpipe or lavapipe on a machine without a GPU).
#![allow(missing_docs)] // criterion_group! makes an undocumented function

use std::sync::Arc;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use glam::{DMat4, DVec3};
use pathfollow_core::mesh::Mesh;
use pathfollow_render::drawing::{MeshInstance, Scene, colors};
use pathfollow_render::{Camera, Renderer, TargetUse};
use wgpu::util::DeviceExt;

const WIDTH: u32 = 640;
const HEIGHT: u32 = 480;
const SAMPLES: u32 = 4;

/// The bare pipeline: everything wgpu needs to draw the mesh and read the picture back.
struct Bare {
    device: wgpu::Device,
    queue: wgpu::Queue,
    pipeline: wgpu::RenderPipeline,
    bind_group: wgpu::BindGroup,
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    count: u32,
    msaa: wgpu::TextureView,
    depth: wgpu::TextureView,
    resolve: wgpu::Texture,
    readback: wgpu::Buffer,
}

const SHADER: &str = "
@group(0) @binding(0) var<uniform> view_proj: mat4x4<f32>;
struct Out { @builtin(position) position: vec4<f32>, @location(0) normal: vec3<f32> };
@vertex fn vs(@location(0) p: vec3<f32>, @location(1) n: vec3<f32>) -> Out {
    return Out(view_proj * vec4<f32>(p, 1.0), n);
}
@fragment fn fs(v: Out) -> @location(0) vec4<f32> {
    let light = max(dot(normalize(v.normal), normalize(vec3<f32>(0.3, 0.8, 0.5))), 0.0);
    return vec4<f32>(vec3<f32>(0.2 + 0.8 * light), 1.0);
}
";

/// Bytes a row of the read-back buffer (wgpu aligns rows to 256).
const PADDED_ROW: u32 = (WIDTH * 4).div_ceil(256) * 256;

impl Bare {
    fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        mesh: &Mesh,
        view_proj: [[f32; 4]; 4],
    ) -> Bare {
        let vertex_data: Vec<[f32; 6]> = mesh
            .positions
            .iter()
            .zip(&mesh.normals)
            .map(|(p, n)| [p.x, p.y, p.z, n.x, n.y, n.z])
            .collect();
        let init = |label, contents: &[u8], usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage,
            })
        };
        let vertices = init(
            "vertices",
            bytemuck::cast_slice(&vertex_data),
            wgpu::BufferUsages::VERTEX,
        );
        let indices = init(
            "indices",
            bytemuck::cast_slice(&mesh.indices),
            wgpu::BufferUsages::INDEX,
        );
        let uniform = init(
            "view_proj",
            bytemuck::cast_slice(&view_proj),
            wgpu::BufferUsages::UNIFORM,
        );
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("bare"),
            source: wgpu::ShaderSource::Wgsl(SHADER.into()),
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("bare"),
            layout: None,
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs"),
                compilation_options: Default::default(),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: 24,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3],
                })],
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: Some(wgpu::DepthStencilState {
                format: wgpu::TextureFormat::Depth32Float,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::LessEqual),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: wgpu::MultisampleState {
                count: SAMPLES,
                ..Default::default()
            },
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::TextureFormat::Rgba8Unorm.into())],
            }),
            multiview_mask: None,
            cache: None,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("bare"),
            layout: &pipeline.get_bind_group_layout(0),
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: uniform.as_entire_binding(),
            }],
        });
        let texture = |format, samples, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some("bare"),
                size: wgpu::Extent3d {
                    width: WIDTH,
                    height: HEIGHT,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let attachment = wgpu::TextureUsages::RENDER_ATTACHMENT;
        let msaa = texture(wgpu::TextureFormat::Rgba8Unorm, SAMPLES, attachment)
            .create_view(&Default::default());
        let depth = texture(wgpu::TextureFormat::Depth32Float, SAMPLES, attachment)
            .create_view(&Default::default());
        let resolve = texture(
            wgpu::TextureFormat::Rgba8Unorm,
            1,
            attachment | wgpu::TextureUsages::COPY_SRC,
        );
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: u64::from(PADDED_ROW * HEIGHT),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        Bare {
            device: device.clone(),
            queue: queue.clone(),
            pipeline,
            bind_group,
            vertices,
            indices,
            count: mesh.indices.len() as u32,
            msaa,
            depth,
            resolve,
            readback,
        }
    }

    /// One picture, read back: the sum of its bytes (so nothing is optimized away).
    fn draw(&self) -> u64 {
        let resolve_view = self.resolve.create_view(&Default::default());
        let mut encoder = self.device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("bare"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &self.msaa,
                    depth_slice: None,
                    resolve_target: Some(&resolve_view),
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::WHITE),
                        store: wgpu::StoreOp::Discard,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &self.depth,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, &self.bind_group, &[]);
            pass.set_vertex_buffer(0, self.vertices.slice(..));
            pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..self.count, 0, 0..1);
        }
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &self.resolve,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &self.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(PADDED_ROW),
                    rows_per_image: Some(HEIGHT),
                },
            },
            wgpu::Extent3d {
                width: WIDTH,
                height: HEIGHT,
                depth_or_array_layers: 1,
            },
        );
        self.queue.submit([encoder.finish()]);
        let slice = self.readback.slice(..);
        slice.map_async(wgpu::MapMode::Read, |r| r.expect("mapped"));
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .expect("polled");
        let sum = slice
            .get_mapped_range()
            .expect("mapped range")
            .iter()
            .step_by(4096)
            .map(|&b| u64::from(b))
            .sum();
        self.readback.unmap();
        sum
    }
}

fn big_model(c: &mut Criterion) {
    let Ok(mut renderer) = Renderer::new() else {
        eprintln!("SKIPPED: no graphics adapter");
        return;
    };
    let mesh = Arc::new(Mesh::uv_sphere(708));
    let camera = Camera::framing(
        DVec3::splat(-1.0),
        DVec3::splat(1.0),
        DVec3::new(0.3, 0.5, 1.0),
        f64::from(WIDTH) / f64::from(HEIGHT),
    );
    let view_proj = camera
        .view_projection(f64::from(WIDTH) / f64::from(HEIGHT))
        .as_mat4()
        .to_cols_array_2d();
    let scene = Scene {
        meshes: vec![MeshInstance {
            mesh: mesh.clone(),
            transform: DMat4::IDENTITY,
            color: colors::MODEL,
            back_color: None,
        }],
        static_lines: Arc::new(Vec::new()),
        lines: Vec::new(),
        line_width_scale: 1.0,
        background: colors::BACKGROUND,
        camera,
    };
    let (device, queue) = renderer.device_and_queue();
    let bare = Bare::new(&device, &queue, &mesh, view_proj);
    eprintln!(
        "{} triangles at {WIDTH}x{HEIGHT}, {SAMPLES}x MSAA, on {}",
        mesh.indices.len() / 3,
        renderer.adapter()
    );
    let mut g = c.benchmark_group("1M-triangle sphere, one picture read back");
    let mut target = renderer
        .target(WIDTH, HEIGHT, TargetUse::Read)
        .expect("a target");
    g.bench_function("pathfollow Renderer", |b| {
        b.iter(|| {
            renderer.draw(&scene, &mut target).expect("rendered");
            target.read().expect("read back").rgba.len()
        })
    });
    g.bench_function("wgpu alone", |b| b.iter(|| bare.draw()));
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(6));
    targets = big_model
}
criterion_main!(benches);
