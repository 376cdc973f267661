//! `pathfollow sample`: the curve and the orientation at chosen parameters, as CSV or JSON.

use std::io::Write as _;

use anyhow::Result;
use pathfollow_core::{Orienter, SegmentParam};

use crate::UsageError;
use crate::cli::{SampleArgs, SampleFormat};
use crate::input::{input_files, load_path};
use crate::output::{OutputFile, number, write_error};

/// The CSV header, also the JSON field names.
pub(crate) const COLUMNS: [&str; 17] = [
    "segment", "t", "u", "s", "x", "y", "z", "dx", "dy", "dz", "ddx", "ddy", "ddz", "qx", "qy",
    "qz", "qw",
];

/// One output row.
struct Row {
    at: SegmentParam,
    u: f64,
    values: [f64; 14],
}

pub(crate) fn run(args: &SampleArgs) -> Result<()> {
    let axes = args.axes.model_axes()?;
    let loaded = load_path(&args.path)?;
    let path = &loaded.path;
    let curve = path.curve();
    // (segment, t) pairs: exact t = k/N for --per-segment, located from u otherwise
    let params: Vec<(SegmentParam, f64)> = if !args.at.is_empty() {
        if let Some(u) = args.at.iter().find(|u| !(0.0..=path.u_max()).contains(*u)) {
            return Err(UsageError(format!(
                "--at {}: outside the path: u runs from 0 to {}",
                number(*u),
                path.u_max()
            ))
            .into());
        }
        args.at.iter().map(|&u| (curve.locate(u), u)).collect()
    } else if let Some(n) = args.count {
        path.equal_arc_params(n as usize)
            .into_iter()
            .map(|u| (curve.locate(u), u))
            .collect()
    } else if let Some(step) = args.arc_step {
        path.arc_step_params(step)
            .into_iter()
            .map(|u| (curve.locate(u), u))
            .collect()
    } else {
        let n = args
            .per_segment
            .map_or(pathfollow_core::path::DEFAULT_SAMPLES_PER_SEGMENT, |n| {
                n as usize
            });
        let mut v = Vec::with_capacity(curve.segment_count() * n + 1);
        for segment in 1..=curve.segment_count() {
            for k in 0..n {
                let at = SegmentParam {
                    segment,
                    t: k as f64 / n as f64,
                };
                v.push((at, curve.global_u(at)));
            }
        }
        let last = SegmentParam {
            segment: curve.segment_count(),
            t: 1.0,
        };
        v.push((last, curve.u_max()));
        v
    };
    let to_canonical = axes.to_canonical();
    let mut orienter = Orienter::new(path, args.method, &args.frames.options());
    let mut row_at = |at: SegmentParam, u: f64| {
        let p = curve.eval_segment(at.segment, at.t);
        let q = orienter.orient(u).rotation * to_canonical;
        let s = path.length_at(u);
        Row {
            at,
            u,
            values: [
                s,
                p.position.x,
                p.position.y,
                p.position.z,
                p.d1.x,
                p.d1.y,
                p.d1.z,
                p.d2.x,
                p.d2.y,
                p.d2.z,
                q.x,
                q.y,
                q.z,
                q.w,
            ],
        }
    };
    let inputs = input_files(&args.path, None);
    let mut out = OutputFile::create(args.out.as_deref(), &inputs)?;
    match args.format {
        SampleFormat::Csv => {
            // rows go out as they are computed: memory does not grow with their number
            let mut write = || -> std::io::Result<()> {
                writeln!(out, "{}", COLUMNS.join(","))?;
                let mut line = String::with_capacity(400);
                for &(at, u) in &params {
                    line.clear();
                    csv_row(&mut line, &row_at(at, u));
                    out.write_all(line.as_bytes())?;
                }
                Ok(())
            };
            write().map_err(|e| write_error(&out, &e))?;
        }
        SampleFormat::Json => {
            let rows: Vec<Row> = params.iter().map(|&(at, u)| row_at(at, u)).collect();
            let text = json(
                &rows,
                &loaded.name,
                args,
                path.length(),
                orienter.fallbacks(),
            )?;
            out.write_all(text.as_bytes())
                .map_err(|e| write_error(&out, &e))?;
        }
    }
    out.finish()
}

/// One CSV row, with its line end, appended to `line`.
fn csv_row(line: &mut String, r: &Row) {
    use std::fmt::Write as _;
    let _ = write!(line, "{},{},{}", r.at.segment, number(r.at.t), number(r.u));
    for v in &r.values {
        line.push(',');
        line.push_str(&number(*v));
    }
    line.push('\n');
}

fn json(
    rows: &[Row],
    name: &str,
    args: &SampleArgs,
    length: f64,
    fallbacks: usize,
) -> Result<String> {
    let samples: Vec<serde_json::Value> = rows
        .iter()
        .map(|r| {
            let mut m = serde_json::Map::new();
            m.insert("segment".into(), r.at.segment.into());
            m.insert("t".into(), r.at.t.into());
            m.insert("u".into(), r.u.into());
            for (k, v) in COLUMNS[3..].iter().zip(&r.values) {
                m.insert((*k).into(), (*v).into());
            }
            serde_json::Value::Object(m)
        })
        .collect();
    let doc = serde_json::json!({
        "path": name,
        "closed": args.path.closed,
        "method": args.method,
        "forward": args.axes.forward.name(),
        "up": args.axes.up.name(),
        "length": length,
        "fallbacks": fallbacks,
        "samples": samples,
    });
    let mut text = serde_json::to_string_pretty(&doc)?;
    text.push('\n');
    Ok(text)
}
