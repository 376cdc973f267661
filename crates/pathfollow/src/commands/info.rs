//! `pathfollow info`: what a path or a model is made of.

use std::fmt::Write as _;

use anyhow::Result;
use glam::Vec3;
use pathfollow_core::analysis::{
    control_bounding_box, frenet_undefined_ranges, weakest_binormal, zero_tangent_params,
};
use pathfollow_io::Model;
use serde::Serialize;

use std::path::PathBuf;

use crate::cli::{InfoArgs, InfoFormat, PathArgs};
use crate::input::{input_files, load_path, read_model};
use pathfollow_export::output::write_output;

/// An `info`, checked: what is described, how, and where the text goes.
#[derive(Debug, Clone)]
struct InfoPlan {
    subject: Subject,
    format: InfoFormat,
    out: Option<PathBuf>,
}

/// What `info` describes.
#[derive(Debug, Clone)]
enum Subject {
    /// A path (`--path`, or the built-in spiral).
    Path(PathArgs),
    /// A model file (`--model`).
    Model(PathBuf),
}

impl From<&InfoArgs> for InfoPlan {
    fn from(args: &InfoArgs) -> Self {
        InfoPlan {
            subject: match &args.model {
                Some(file) => Subject::Model(file.clone()),
                None => Subject::Path(args.path.clone()),
            },
            format: args.format,
            out: args.out.file.clone(),
        }
    }
}

pub(crate) fn run(args: &InfoArgs) -> Result<()> {
    let plan = InfoPlan::from(args);
    let (text, inputs) = match &plan.subject {
        Subject::Model(file) => {
            let model = read_model(Some(file))?;
            let name = crate::input::display_name(file);
            (
                model_info(&model, &name, plan.format)?,
                vec![file.as_path()],
            )
        }
        Subject::Path(path) => (path_info(path, plan.format)?, input_files(path, None)),
    };
    write_output(plan.out.as_deref(), &inputs, text.as_bytes())?;
    Ok(())
}

/// What `info` says of a path, in the order its JSON lists it.
#[derive(Serialize)]
struct PathReport<'a> {
    kind: &'static str,
    path: &'a str,
    closed: bool,
    points: usize,
    segments: usize,
    length: f64,
    bbox_min: [f64; 3],
    bbox_max: [f64; 3],
    control_bbox_min: [f64; 3],
    control_bbox_max: [f64; 3],
    degenerate: Vec<Degenerate>,
    weakest_binormal: WeakestBinormal,
    /// The smallest and largest tilt of the points, degrees, where the file has tilts.
    #[serde(skip_serializing_if = "Option::is_none")]
    tilt_deg: Option<[f64; 2]>,
    /// Where the file's points are through points (`--through`): their count and the
    /// largest distance from one to its control point.
    #[serde(skip_serializing_if = "Option::is_none")]
    through: Option<ThroughReport>,
}

/// The through points of a `--through` path.
#[derive(Serialize)]
struct ThroughReport {
    points: usize,
    largest_excursion: f64,
}

/// A degenerate place of a path.
#[derive(Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
enum Degenerate {
    /// A control point equal to the one before (`index` 0-based, lines 1-based).
    RepeatedPoint {
        index: usize,
        line: usize,
        repeats_line: usize,
    },
    /// Where the tangent vanishes (a cusp).
    ZeroTangent { u: f64, segment: usize, t: f64 },
    /// Where `p' × p''` vanishes: straight pieces and inflections.
    FrenetUndefined { from_u: f64, to_u: f64 },
}

/// Where `|p' × p''|` is smallest.
#[derive(Serialize)]
struct WeakestBinormal {
    cross_length: f64,
    u: f64,
}

/// What `info` says of a model, in the order its JSON lists it.
#[derive(Serialize)]
struct ModelReport<'a> {
    kind: &'static str,
    model: &'a str,
    /// Vertices in the file.
    vertices: usize,
    triangles: usize,
    objects: usize,
    /// Vertices of the mesh (one per distinct corner).
    mesh_vertices: usize,
    bbox_min: [f64; 3],
    bbox_max: [f64; 3],
    /// Distinct colours of the model's own (0: one colour, the one it is drawn in).
    colors: usize,
    /// The program that wrote it, where the file says.
    generator: Option<&'a str>,
    /// Its animations (glTF's), each with its channels and their keys.
    animations: &'a [pathfollow_io::model::Clip],
}

/// How many distinct colours a mesh has of its own.
fn distinct_colors(mesh: &pathfollow_core::mesh::Mesh) -> usize {
    let mut seen: Vec<[u32; 4]> = mesh
        .colors
        .iter()
        .map(|c| c.to_array().map(f32::to_bits))
        .collect();
    seen.sort_unstable();
    seen.dedup();
    seen.len()
}

/// The JSON of a report, pretty, with a final newline.
fn json(report: &impl Serialize) -> Result<String> {
    Ok(serde_json::to_string_pretty(report)? + "\n")
}

/// A single-precision vector as the JSON's double-precision numbers.
fn f64x3(v: Vec3) -> [f64; 3] {
    v.as_dvec3().to_array()
}

fn path_info(args: &PathArgs, format: InfoFormat) -> Result<String> {
    let loaded = load_path(args)?;
    let path = &loaded.path;
    let curve = path.curve();
    let (lo, hi) = curve.bounding_box();
    let (clo, chi) = control_bounding_box(curve.control_points());
    let repeated = loaded
        .points
        .as_ref()
        .map(|p| p.repeated(curve.is_closed()))
        .unwrap_or_default();
    let zeros = zero_tangent_params(path);
    let straight = frenet_undefined_ranges(path);
    let (weakest, weakest_u) = weakest_binormal(path);
    let tilt = path.tilt().map(|t| {
        let d = t.degrees();
        let lo = d.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = d.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        [lo, hi]
    });
    if format == InfoFormat::Json {
        let mut degenerate = Vec::new();
        degenerate.extend(repeated.iter().map(|r| Degenerate::RepeatedPoint {
            index: r.index,
            line: r.line,
            repeats_line: r.previous_line,
        }));
        degenerate.extend(zeros.iter().map(|&u| {
            let at = curve.locate(u);
            Degenerate::ZeroTangent {
                u,
                segment: at.segment,
                t: at.t,
            }
        }));
        degenerate.extend(
            straight
                .iter()
                .map(|&(from_u, to_u)| Degenerate::FrenetUndefined { from_u, to_u }),
        );
        return json(&PathReport {
            kind: "path",
            path: &loaded.name,
            closed: curve.is_closed(),
            points: curve.control_points().len(),
            segments: curve.segment_count(),
            length: path.length(),
            bbox_min: lo.to_array(),
            bbox_max: hi.to_array(),
            control_bbox_min: clo.to_array(),
            control_bbox_max: chi.to_array(),
            degenerate,
            weakest_binormal: WeakestBinormal {
                cross_length: weakest,
                u: weakest_u,
            },
            tilt_deg: tilt,
            through: loaded.through_excursion.map(|e| ThroughReport {
                points: through_count(curve),
                largest_excursion: e,
            }),
        });
    }
    let mut s = String::new();
    let kind = if curve.is_closed() {
        "closed loop"
    } else {
        "open curve"
    };
    let _ = writeln!(s, "path:            {}", loaded.name);
    if let Some(excursion) = loaded.through_excursion {
        let _ = writeln!(
            s,
            "through points:  {} (the curve passes through them, at u = 0, 1, ...; the control points are solved for, up to {excursion:.6} from them)",
            through_count(curve)
        );
    }
    let _ = writeln!(
        s,
        "control points:  {} ({kind})",
        curve.control_points().len()
    );
    let _ = writeln!(s, "segments:        {}", curve.segment_count());
    let _ = writeln!(s, "length:          {}", path.length());
    let _ = writeln!(s, "bounding box:    {lo} to {hi} (the curve)");
    let _ = writeln!(s, "control polygon: {clo} to {chi}");
    if let Some([lo, hi]) = tilt {
        let _ = writeln!(
            s,
            "tilt:            {lo}° to {hi}° at the points (every method's frame rolled by their blend)"
        );
    }
    let at = curve.locate(weakest_u);
    let _ = writeln!(
        s,
        "smallest |p' x p''|: {weakest:.6} at u {weakest_u:.4} (segment {}, t {:.3})",
        at.segment, at.t
    );
    if repeated.is_empty() && zeros.is_empty() && straight.is_empty() {
        let _ = writeln!(s, "degenerate places: none");
    } else {
        let _ = writeln!(s, "degenerate places:");
        for r in &repeated {
            let _ = writeln!(
                s,
                "  line {}: point repeats line {}",
                r.line, r.previous_line
            );
        }
        for &u in &zeros {
            let at = curve.locate(u);
            let _ = writeln!(
                s,
                "  u {u:.6} (segment {}, t {:.4}): the tangent vanishes (cusp)",
                at.segment, at.t
            );
        }
        for &(a, b) in &straight {
            let _ = writeln!(
                s,
                "  u {a:.4} to {b:.4}: p' x p'' vanishes, the Frenet frame is undefined (frenet falls back)"
            );
        }
    }
    Ok(s)
}

fn model_info(m: &Model, name: &str, format: InfoFormat) -> Result<String> {
    let (lo, hi) = m.mesh.bounding_box();
    if format == InfoFormat::Json {
        return json(&ModelReport {
            kind: "model",
            model: name,
            vertices: m.file_vertices,
            triangles: m.mesh.triangle_count(),
            objects: m.objects,
            mesh_vertices: m.mesh.positions.len(),
            bbox_min: f64x3(lo),
            bbox_max: f64x3(hi),
            colors: distinct_colors(&m.mesh),
            generator: m.generator.as_deref(),
            animations: &m.clips,
        });
    }
    let mut s = String::new();
    let _ = writeln!(s, "model:        {name}");
    let _ = writeln!(
        s,
        "vertices:     {} ({} in the mesh)",
        m.file_vertices,
        m.mesh.positions.len()
    );
    let _ = writeln!(s, "triangles:    {}", m.mesh.triangle_count());
    let _ = writeln!(s, "objects:      {}", m.objects);
    let _ = writeln!(s, "bounding box: {lo} to {hi}");
    let _ = writeln!(s, "size:         {} (largest extent)", m.mesh.size());
    let _ = match distinct_colors(&m.mesh) {
        0 => writeln!(s, "colours:      none of its own (drawn in one colour)"),
        n => writeln!(s, "colours:      {n} of its own"),
    };
    if let Some(generator) = &m.generator {
        let _ = writeln!(s, "written by:   {generator}");
    }
    if m.clips.is_empty() {
        return Ok(s);
    }
    let ours = m
        .generator
        .as_deref()
        .is_some_and(|g| g.starts_with("pathfollow"));
    let names: Vec<&str> = m.clips.iter().filter_map(|c| c.name.as_deref()).collect();
    let _ = writeln!(
        s,
        "animations:   {} clip{}{}",
        m.clips.len(),
        if m.clips.len() == 1 { "" } else { "s" },
        if ours {
            format!(
                ", pathfollow's export: the object along the path, one clip per method ({})",
                names.join(", ")
            )
        } else {
            String::new()
        }
    );
    for (k, clip) in m.clips.iter().enumerate() {
        let name = clip.name.clone().unwrap_or_else(|| format!("clip {k}"));
        let channels: Vec<String> = clip
            .channels
            .iter()
            .map(|c| {
                format!(
                    "{} of {} ({} keys, {})",
                    c.property, c.node, c.keys, c.interpolation
                )
            })
            .collect();
        let _ = writeln!(
            s,
            "  {name}: {:.3} s, {}",
            clip.duration_s,
            channels.join("; ")
        );
    }
    Ok(s)
}

/// The through points of a curve whose control points were solved for them: one at each
/// knot.
fn through_count(curve: &pathfollow_core::UniformCubicBSpline) -> usize {
    let n = curve.control_points().len();
    if curve.is_closed() { n } else { n - 2 }
}
