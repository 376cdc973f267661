//! The wgpu renderer: two pipelines (lit meshes, pixel-width lines), 4x multisampling, a
//! depth buffer, drawing into an offscreen texture that is read back as RGBA8 pixels.
//!
//! Frames of one camera over a long path (an animation, the viewer while the camera stands
//! still) draw the path's many lines once, into a layer, and put it under each frame
//! (`layer`; see [`LAYER_MIN_LINES`]).
//!
//! It runs wherever wgpu finds an adapter: Vulkan, Metal, DX12 or OpenGL, including Mesa's
//! software rasterizers (llvmpipe through GL/EGL, lavapipe through Vulkan) on machines with
//! no GPU at all.

use glam::{DMat4, Mat4};
use thiserror::Error;
use wgpu::util::DeviceExt;

use std::sync::{Arc, Weak};

use pathfollow_core::mesh::Mesh;

use crate::drawing::{Color, Line, Scene};

mod layer;
mod lines;
use layer::{LayerKey, LayerWay, LineLayer};
use lines::{CachedLines, QuadIndices, draw_lines, line_buffer};

/// Multisample count of the colour and depth targets, unless chosen otherwise.
pub const DEFAULT_SAMPLES: u32 = 4;
const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// Why rendering failed.
#[derive(Debug, Error)]
pub enum RenderError {
    /// No graphics adapter at all.
    #[error(
        "no graphics adapter found (on Linux without a GPU install Mesa: mesa-vulkan-drivers or libegl-mesa0): {0}"
    )]
    NoAdapter(String),
    /// The adapter refused a device.
    #[error("the graphics adapter refused a device: {0}")]
    Device(String),
    /// Reading the picture back failed.
    #[error("reading the picture back from the GPU failed: {0}")]
    Readback(String),
    /// An image size that is zero or too large.
    #[error("image size {0}x{1} is not supported (1 to {2} pixels a side)")]
    Size(u32, u32, u32),
    /// A target made for a renderer of another sample count.
    #[error("the render target has {0} samples per pixel, the renderer {1}")]
    Samples(u32, u32),
}

/// Static lines from which a scene's lines are drawn once into a layer and the layer put
/// under each frame, instead of being drawn every frame. The copy moves two multisampled
/// textures of the picture's size (about 22 MB for the viewer's 940x720 view); on llvmpipe
/// the viewer's 134,000 lines of a 100,000-point random walk took about 70 ms a frame, so a
/// few thousand lines cost about what the copy does, and this count leaves a margin. (On
/// the page, SwiftShader takes about 0.1 s for that walk's 75,000 lines, the layer's own
/// draw, and 5 to 8 ms a frame to put the layer under.)
pub const LAYER_MIN_LINES: usize = 20_000;

#[repr(C)]
#[derive(Clone, Copy, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
struct Globals {
    view_proj: [[f32; 4]; 4],
    eye: [f32; 4],
    viewport: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct MeshVertex {
    position: [f32; 3],
    normal: [f32; 3],
    /// The mesh's own colour here, in the picture's (sRGB) encoding; white for a mesh of
    /// one colour.
    color: Color,
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct MeshInstanceRaw {
    model: [[f32; 4]; 4],
    color: Color,
    back_color: Color,
}

/// The GPU buffers of one shared mesh, kept while the mesh lives.
struct CachedMesh {
    mesh: Weak<Mesh>,
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    count: u32,
}

/// The buffers of one frame: per mesh instance its cached mesh (an index into the cache)
/// and its instance buffer; the lines' buffer and their count.
struct FrameBuffers {
    meshes: Vec<(usize, wgpu::Buffer)>,
    /// The static lines: an index into the line cache.
    lines: Option<usize>,
    /// This frame's own lines and their count.
    dynamic: Option<(wgpu::Buffer, u32)>,
    /// What a layer of the static lines would be drawn with.
    layer_key: LayerKey,
}

/// What a frame's pass draws over.
#[derive(Clone, Copy)]
enum Under {
    /// The background, cleared: the frame draws its static lines itself.
    Clear(Color),
    /// The target's layer of static lines.
    Layer,
}

fn upload_mesh(device: &wgpu::Device, mesh: &Arc<Mesh>) -> CachedMesh {
    let white = glam::Vec4::ONE;
    let vertices: Vec<MeshVertex> = mesh
        .positions
        .iter()
        .zip(&mesh.normals)
        .enumerate()
        .map(|(i, (p, n))| MeshVertex {
            position: p.to_array(),
            normal: n.to_array(),
            color: pathfollow_core::mesh::srgb_from_linear(*mesh.colors.get(i).unwrap_or(&white))
                .to_array(),
        })
        .collect();
    let init = |label, contents: &[u8], usage| {
        device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents,
            usage,
        })
    };
    CachedMesh {
        mesh: Arc::downgrade(mesh),
        vertices: init(
            "vertices",
            bytemuck::cast_slice(&vertices),
            wgpu::BufferUsages::VERTEX,
        ),
        indices: init(
            "indices",
            bytemuck::cast_slice(&mesh.indices),
            wgpu::BufferUsages::INDEX,
        ),
        count: mesh.indices.len() as u32,
    }
}

/// An RGBA8 picture, rows top to bottom.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Picture {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height * 4` bytes.
    pub rgba: Vec<u8>,
}

impl Picture {
    /// The pixel at `(x, y)`.
    #[must_use]
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        let i = ((y * self.width + x) * 4) as usize;
        [
            self.rgba[i],
            self.rgba[i + 1],
            self.rgba[i + 2],
            self.rgba[i + 3],
        ]
    }
}

/// A renderer: a device, its pipelines, and the GPU buffers of the meshes and lines it has
/// drawn (while their `Arc`s live). It draws into [`RenderTarget`]s its caller owns.
pub struct Renderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    adapter: String,
    samples: u32,
    globals: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    mesh_pipeline: wgpu::RenderPipeline,
    line_pipeline: wgpu::RenderPipeline,
    mesh_cache: Vec<CachedMesh>,
    /// The GPU buffers of scenes' static lines, while their `Arc` lives: views that share
    /// their lines share one buffer.
    line_cache: Vec<CachedLines>,
    /// The line buffers' shared indices, once a line is drawn.
    quad_indices: Option<QuadIndices>,
    /// How layers reach their frames on this backend: only for the copy are the targets
    /// made copyable (on OpenGL a copyable multisampled texture would need
    /// `texStorage2DMultisample`, which WebGL2 lacks).
    layer_way: LayerWay,
    /// Whether many static lines go through a [`LineLayer`].
    layers: bool,
}

/// What a renderer draws into: multisampled colour and depth textures of one size, the
/// resolved picture ([`view`](Self::view) for a caller that shows it, [`read`](Self::read)
/// for one that saves it), and the layer of static lines kept between frames (see
/// [`LAYER_MIN_LINES`]). Made by [`Renderer::target`]; drawn by [`Renderer::draw`].
pub struct RenderTarget {
    device: wgpu::Device,
    width: u32,
    height: u32,
    samples: u32,
    /// The multisampled colour target, `None` without multisampling.
    msaa: Option<(wgpu::Texture, wgpu::TextureView)>,
    resolve: wgpu::Texture,
    resolve_view: wgpu::TextureView,
    depth: wgpu::Texture,
    depth_view: wgpu::TextureView,
    /// The static lines of the last layered frame, drawn alone.
    layer: Option<LineLayer>,
    /// What the last frame's layer would have been drawn from, had it had one.
    last_key: Option<LayerKey>,
    /// Whether nothing was drawn here yet.
    unused: bool,
    /// Whether the last frame was drawn over the layer.
    layered: bool,
    /// Where a picture to read is copied (rows padded to wgpu's alignment), and that
    /// row length in bytes; `None` for a target that is only shown.
    readback: Option<(wgpu::Buffer, u32)>,
}

/// What the pictures of a [`RenderTarget`] are for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TargetUse {
    /// Read back to the CPU after each draw ([`RenderTarget::read`]): files, tests.
    Read,
    /// Shown on the GPU by the caller ([`RenderTarget::view`]): the viewer.
    Show,
}

impl Renderer {
    /// Finds an adapter (any backend, software ones included) and builds the pipelines.
    pub fn new() -> Result<Renderer, RenderError> {
        let adapter = find_adapter()?;
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("pathfollow"),
            required_limits:
                wgpu::Limits::downlevel_webgl2_defaults().using_resolution(adapter.limits()),
            ..Default::default()
        }))
        .map_err(|e| RenderError::Device(e.to_string()))?;
        let info = adapter.get_info();
        Ok(Renderer::with_device(
            device,
            queue,
            format!("{} ({:?})", info.name, info.backend),
            DEFAULT_SAMPLES,
        ))
    }

    /// A renderer on a device that already exists (the viewer's, shared with egui), with
    /// `samples` (1 or 4; [`DEFAULT_SAMPLES`]) samples per pixel: 1 turns antialiasing off,
    /// for speed on software rasterizers. `adapter` names the adapter for
    /// [`Renderer::adapter`].
    #[must_use]
    pub fn with_device(
        device: wgpu::Device,
        queue: wgpu::Queue,
        adapter: String,
        samples: u32,
    ) -> Renderer {
        let samples = if samples > 1 { 4 } else { 1 };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("globals"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let (globals, bind_group) = globals_bound(&device, &layout, "globals");
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("pathfollow"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let shader = |label, body: &str| {
            device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(label),
                source: wgpu::ShaderSource::Wgsl(
                    format!("{}\n{body}", include_str!("../shaders/globals.wgsl")).into(),
                ),
            })
        };
        let mesh_module = shader("mesh.wgsl", include_str!("../shaders/mesh.wgsl"));
        let line_module = shader("line.wgsl", include_str!("../shaders/line.wgsl"));
        let mesh_buffers = [
            Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<MeshVertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 8 => Float32x4],
            }),
            Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<MeshInstanceRaw>() as u64,
                step_mode: wgpu::VertexStepMode::Instance,
                attributes: &wgpu::vertex_attr_array![2 => Float32x4, 3 => Float32x4, 4 => Float32x4, 5 => Float32x4, 6 => Float32x4, 7 => Float32x4],
            }),
        ];
        let line_buffers = [Some(lines::vertex_layout())];
        let pipeline =
            |module: &wgpu::ShaderModule, buffers: &[Option<wgpu::VertexBufferLayout>], label| {
                device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                    label: Some(label),
                    layout: Some(&pipeline_layout),
                    vertex: wgpu::VertexState {
                        module,
                        entry_point: Some("vs_main"),
                        compilation_options: Default::default(),
                        buffers,
                    },
                    primitive: wgpu::PrimitiveState {
                        topology: wgpu::PrimitiveTopology::TriangleList,
                        cull_mode: None,
                        ..Default::default()
                    },
                    depth_stencil: Some(wgpu::DepthStencilState {
                        format: DEPTH_FORMAT,
                        depth_write_enabled: Some(true),
                        depth_compare: Some(wgpu::CompareFunction::LessEqual),
                        stencil: Default::default(),
                        bias: Default::default(),
                    }),
                    multisample: wgpu::MultisampleState {
                        count: samples,
                        ..Default::default()
                    },
                    fragment: Some(wgpu::FragmentState {
                        module,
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
                })
            };
        let mesh_pipeline = pipeline(&mesh_module, &mesh_buffers, "meshes");
        let line_pipeline = pipeline(&line_module, &line_buffers, "lines");
        let layer_way =
            LayerWay::for_device(&device, samples, &layout, &line_module, &line_buffers);
        Renderer {
            adapter,
            samples,
            device,
            queue,
            globals,
            bind_group,
            mesh_pipeline,
            line_pipeline,
            mesh_cache: Vec::new(),
            line_cache: Vec::new(),
            quad_indices: None,
            layer_way,
            layers: true,
        }
    }

    /// Whether scenes of many static lines are drawn through a layer of those lines, kept
    /// while the camera stands still (on by default, see [`LAYER_MIN_LINES`]); off, every
    /// frame draws every line. The pictures are the same, but for the samples where a line
    /// and a mesh have exactly the same depth, and on OpenGL the edges of lines in front of
    /// a mesh (the `layer` module's doc).
    pub fn set_line_layers(&mut self, on: bool) {
        self.layers = on;
    }

    /// The device and queue this renderer draws with (shared handles), for drawing with wgpu
    /// beside it.
    #[must_use]
    pub fn device_and_queue(&self) -> (wgpu::Device, wgpu::Queue) {
        (self.device.clone(), self.queue.clone())
    }

    /// The adapter in words, e.g. "llvmpipe (LLVM 15.0.6, 256 bits) (Gl)".
    #[must_use]
    pub fn adapter(&self) -> &str {
        &self.adapter
    }

    /// A target of `width x height` pixels for this renderer to draw into, its pictures
    /// for `usage`.
    ///
    /// # Errors
    ///
    /// [`RenderError::Size`] where a side is zero or beyond the device's limit.
    pub fn target(
        &self,
        width: u32,
        height: u32,
        usage: TargetUse,
    ) -> Result<RenderTarget, RenderError> {
        let max = self.device.limits().max_texture_dimension_2d;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(RenderError::Size(width, height, max));
        }
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let texture = |label, format, samples, usage| {
            self.device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let samples = self.samples;
        let attachment = if self.layer_way.copies() {
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_DST
        } else {
            wgpu::TextureUsages::RENDER_ATTACHMENT
        };
        let msaa = (samples > 1).then(|| {
            let msaa = texture("msaa", COLOR_FORMAT, samples, attachment);
            let view = msaa.create_view(&Default::default());
            (msaa, view)
        });
        let resolve = texture(
            "resolve",
            COLOR_FORMAT,
            1,
            attachment | wgpu::TextureUsages::COPY_SRC | wgpu::TextureUsages::TEXTURE_BINDING,
        );
        let depth = texture("depth", DEPTH_FORMAT, samples, attachment);
        let readback = (usage == TargetUse::Read).then(|| {
            let padded_row = (width * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
                * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
            let buffer = self.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("readback"),
                size: u64::from(padded_row) * u64::from(height),
                usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
                mapped_at_creation: false,
            });
            (buffer, padded_row)
        });
        Ok(RenderTarget {
            device: self.device.clone(),
            width,
            height,
            samples,
            msaa,
            depth_view: depth.create_view(&Default::default()),
            depth,
            resolve_view: resolve.create_view(&Default::default()),
            resolve,
            readback,
            layer: None,
            last_key: None,
            unused: true,
            layered: false,
        })
    }

    /// Draws `scene` into `target`: uploads what the scene needs (each shared mesh and set
    /// of static lines once), records its render pass (and, for a target to read, the copy
    /// of its picture into the read-back buffer), and submits it.
    ///
    /// # Errors
    ///
    /// [`RenderError::Samples`] where `target` was made for a renderer of another sample
    /// count.
    pub fn draw(&mut self, scene: &Scene, target: &mut RenderTarget) -> Result<(), RenderError> {
        if target.samples != self.samples {
            return Err(RenderError::Samples(target.samples, self.samples));
        }
        let buffers = self.upload(scene, target.width, target.height);
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("frame"),
            });
        let layerable = self.layers
            && buffers
                .lines
                .is_some_and(|i| self.line_cache[i].count as usize >= LAYER_MIN_LINES)
            && scene.meshes.iter().all(|m| m.color[3] >= 1.0);
        let same = |key: Option<&LayerKey>| key.is_some_and(|k| k.same(&buffers.layer_key));
        // the target's layer holds these very lines, seen from this camera
        let fresh = same(target.layer.as_ref().map(|l| &l.key));
        // a layer pays from the second frame of the same lines and camera on
        // (and from the first frame of a target: a view's first picture is of a camera
        // that stays, unless it moves at once)
        let layered = layerable && (fresh || target.unused || same(target.last_key.as_ref()));
        target.unused = false;
        target.last_key = layerable.then(|| buffers.layer_key.clone());
        target.layered = layered;
        if layered {
            self.record_layer(&mut encoder, target, &buffers, fresh);
            self.record_pass(&mut encoder, target, Under::Layer, &buffers);
        } else {
            if !layerable {
                target.layer = None;
            }
            self.record_pass(
                &mut encoder,
                target,
                Under::Clear(scene.background),
                &buffers,
            );
        }
        target.record_copy_out(&mut encoder);
        self.queue.submit([encoder.finish()]);
        Ok(())
    }

    /// Writes the globals and makes the frame's buffers: each shared mesh's vertices and
    /// indices once (cached while its `Arc` lives), one instance buffer a mesh instance, one
    /// buffer of all lines.
    fn upload(&mut self, scene: &Scene, width: u32, height: u32) -> FrameBuffers {
        let aspect = f64::from(width) / f64::from(height);
        let view_proj: Mat4 = scene.camera.view_projection(aspect).as_mat4();
        let globals = Globals {
            view_proj: view_proj.to_cols_array_2d(),
            eye: scene.camera.eye.as_vec3().extend(1.0).to_array(),
            viewport: [width as f32, height as f32, scene.line_width_scale, 0.0],
        };
        self.queue
            .write_buffer(&self.globals, 0, bytemuck::bytes_of(&globals));
        let layer_key = LayerKey {
            lines: Arc::downgrade(&scene.static_lines),
            globals,
            background: scene.background,
        };
        self.mesh_cache.retain(|c| c.mesh.strong_count() > 0);
        for m in &scene.meshes {
            if self.cached_mesh(&m.mesh).is_none() {
                self.mesh_cache.push(upload_mesh(&self.device, &m.mesh));
            }
        }
        let device = &self.device;
        let meshes = scene
            .meshes
            .iter()
            .filter(|m| !m.mesh.indices.is_empty())
            .map(|m| {
                let instance = MeshInstanceRaw {
                    model: to_f32(m.transform).to_cols_array_2d(),
                    color: m.color,
                    back_color: m.back_color.unwrap_or(m.color),
                };
                let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("instance"),
                    contents: bytemuck::bytes_of(&instance),
                    usage: wgpu::BufferUsages::VERTEX,
                });
                (self.cached_mesh(&m.mesh).expect("uploaded above"), buffer)
            })
            .collect();
        self.line_cache.retain(|c| c.lines.strong_count() > 0);
        if self.cached_lines(&scene.static_lines).is_none()
            && let Some((buffer, count)) = line_buffer(device, &scene.static_lines)
        {
            self.line_cache.push(CachedLines {
                lines: Arc::downgrade(&scene.static_lines),
                buffer,
                count,
            });
        }
        let dynamic = line_buffer(device, &scene.lines);
        let longest = scene.static_lines.len().max(scene.lines.len());
        if longest > 0 {
            QuadIndices::cover(&mut self.quad_indices, device, longest as u32);
        }
        FrameBuffers {
            meshes,
            lines: self.cached_lines(&scene.static_lines),
            dynamic,
            layer_key,
        }
    }

    /// The index in the line cache of `lines`' buffer, if it is there.
    fn cached_lines(&self, lines: &Arc<Vec<Line>>) -> Option<usize> {
        self.line_cache
            .iter()
            .position(|c| std::ptr::eq(c.lines.as_ptr(), Arc::as_ptr(lines)))
    }

    /// The index in the mesh cache of `mesh`'s buffers, if they are there.
    fn cached_mesh(&self, mesh: &Arc<Mesh>) -> Option<usize> {
        self.mesh_cache
            .iter()
            .position(|c| std::ptr::eq(c.mesh.as_ptr(), Arc::as_ptr(mesh)))
    }

    /// The scene's render pass: clear to `background` (or, with `None`, draw over what the
    /// layer copied there), the lit meshes, then the lines (each a screen-space quad of
    /// [`LINE_CORNERS`] vertices): the static ones unless the layer has them.
    fn record_pass(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        targets: &RenderTarget,
        under: Under,
        buffers: &FrameBuffers,
    ) {
        // the layer's copy is in the targets already; the composite clears them and draws it
        let clear = match (under, &self.layer_way) {
            (Under::Clear(c), _) => Some(c),
            (Under::Layer, LayerWay::Copy) => None,
            (Under::Layer, LayerWay::Composite(_)) => Some([0.0; 4]),
        }
        .map(|c| {
            let [r, g, b, a] = c.map(f64::from);
            wgpu::Color { r, g, b, a }
        });
        let mut pass = begin_pass(
            encoder,
            targets
                .msaa
                .as_ref()
                .map_or(&targets.resolve_view, |(_, v)| v),
            targets.msaa.as_ref().map(|_| &targets.resolve_view),
            &targets.depth_view,
            clear,
            // the picture is in the resolve target, or (one sample) in the target itself
            if targets.msaa.is_some() {
                wgpu::StoreOp::Discard
            } else {
                wgpu::StoreOp::Store
            },
        );
        if let (Under::Layer, LayerWay::Composite(composite), Some(layer)) =
            (under, &self.layer_way, &targets.layer)
        {
            composite.draw_under(&mut pass, layer);
        }
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.set_pipeline(&self.mesh_pipeline);
        for (cached, instance) in &buffers.meshes {
            let c = &self.mesh_cache[*cached];
            pass.set_vertex_buffer(0, c.vertices.slice(..));
            pass.set_vertex_buffer(1, instance.slice(..));
            pass.set_index_buffer(c.indices.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..c.count, 0, 0..1);
        }
        pass.set_pipeline(&self.line_pipeline);
        let cached = buffers
            .lines
            .filter(|_| matches!(under, Under::Clear(_)))
            .map(|i| (&self.line_cache[i].buffer, self.line_cache[i].count));
        for (buffer, count) in cached
            .into_iter()
            .chain(buffers.dynamic.as_ref().map(|(b, n)| (b, *n)))
        {
            draw_lines(&mut pass, self.quad_indices.as_ref(), buffer, count);
        }
    }
}

impl RenderTarget {
    /// Its size in pixels, width and height.
    #[must_use]
    pub fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    /// The resolved picture (RGBA8), for a caller that shows it (the viewer's egui pass).
    #[must_use]
    pub fn view(&self) -> &wgpu::TextureView {
        &self.resolve_view
    }

    /// Whether the last frame drawn here came through a layer of its static lines.
    #[must_use]
    pub fn layered(&self) -> bool {
        self.layered
    }

    /// Copies the resolved picture into the read-back buffer, for a target to read.
    fn record_copy_out(&self, encoder: &mut wgpu::CommandEncoder) {
        let Some((buffer, padded_row)) = &self.readback else {
            return;
        };
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &self.resolve,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(*padded_row),
                    rows_per_image: Some(self.height),
                },
            },
            wgpu::Extent3d {
                width: self.width,
                height: self.height,
                depth_or_array_layers: 1,
            },
        );
    }

    /// The picture last drawn here, read back from the GPU (rows copied out of wgpu's
    /// padded layout).
    ///
    /// # Errors
    ///
    /// [`RenderError::Readback`] where the GPU does not give it back, or the target was
    /// made to be shown ([`TargetUse::Show`]).
    pub fn read(&self) -> Result<Picture, RenderError> {
        let (width, height) = (self.width, self.height);
        let Some((readback, padded_row)) = &self.readback else {
            return Err(RenderError::Readback(
                "the target was made to be shown, not read".into(),
            ));
        };
        let slice = readback.slice(..);
        let (sender, receiver) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = sender.send(r);
        });
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        receiver
            .recv()
            .map_err(|e| RenderError::Readback(e.to_string()))?
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        let mut rgba = Vec::with_capacity((width * height * 4) as usize);
        {
            let data = slice
                .get_mapped_range()
                .map_err(|e| RenderError::Readback(e.to_string()))?;
            for row in data.chunks(*padded_row as usize).take(height as usize) {
                rgba.extend_from_slice(&row[..(width * 4) as usize]);
            }
        }
        readback.unmap();
        Ok(Picture {
            width,
            height,
            rgba,
        })
    }
}

/// An adapter of the native backends (Vulkan, Metal, DX12) first and OpenGL only where
/// none works: starting GL as well costs time and, on Linux without a display, makes EGL
/// print Wayland complaints. `WGPU_BACKEND` (e.g. `gl`, `vulkan`) overrides the choice.
fn find_adapter() -> Result<wgpu::Adapter, RenderError> {
    let from_env = std::env::var_os("WGPU_BACKEND").is_some();
    let attempts: &[wgpu::Backends] = if from_env {
        &[wgpu::Backends::all()]
    } else {
        &[wgpu::Backends::PRIMARY, wgpu::Backends::GL]
    };
    let mut last_error = String::from("no backend tried");
    for &backends in attempts {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        if !from_env {
            desc.backends = backends;
        }
        let instance = wgpu::Instance::new(desc);
        match pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: None,
            ..Default::default()
        })) {
            Ok(adapter) => return Ok(adapter),
            Err(e) => last_error = e.to_string(),
        }
    }
    Err(RenderError::NoAdapter(last_error))
}

/// A render pass into `color` (resolved into `resolve` where given) and `depth`: both
/// cleared (to `clear` and the far plane) or, with `None`, loaded; the colour samples and
/// depth kept after it with `store`.
fn begin_pass<'a>(
    encoder: &'a mut wgpu::CommandEncoder,
    color: &wgpu::TextureView,
    resolve: Option<&wgpu::TextureView>,
    depth: &wgpu::TextureView,
    clear: Option<wgpu::Color>,
    store: wgpu::StoreOp,
) -> wgpu::RenderPass<'a> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("scene"),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view: color,
            depth_slice: None,
            resolve_target: resolve,
            ops: wgpu::Operations {
                load: clear.map_or(wgpu::LoadOp::Load, wgpu::LoadOp::Clear),
                store,
            },
        })],
        depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
            view: depth,
            depth_ops: Some(wgpu::Operations {
                load: if clear.is_some() {
                    wgpu::LoadOp::Clear(1.0)
                } else {
                    wgpu::LoadOp::Load
                },
                store,
            }),
            stencil_ops: None,
        }),
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

/// A buffer of [`Globals`] and its binding to `layout` (group 0 of every shader).
fn globals_bound(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    label: &str,
) -> (wgpu::Buffer, wgpu::BindGroup) {
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: std::mem::size_of::<Globals>() as u64,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let bound = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(label),
        layout,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: buffer.as_entire_binding(),
        }],
    });
    (buffer, bound)
}

fn to_f32(m: DMat4) -> Mat4 {
    m.as_mat4()
}
