//! `pathfollow sample`: the curve and the orientation at chosen parameters, as CSV or JSON.

use std::io::Write as _;

use anyhow::Result;
use pathfollow_core::{Orienter, SegmentParam};

use crate::UsageError;
use crate::cli::{SampleArgs, SampleFormat};
use crate::input::{input_files, load_path};
use crate::output::{OutputFile, number, write_error};

pub(crate) use pathfollow_export::samples::COLUMNS;
use pathfollow_export::samples::{Sample as Row, csv_row, per_segment_params, samples_into};

/// Bytes of CSV rows written at a time.
const ROW_BLOCK: usize = 64 * 1024;

/// Rows computed at a time (their orientations and arc lengths found together).
const ROWS_AT_ONCE: usize = 4096;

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
        per_segment_params(
            path,
            args.per_segment
                .map_or(pathfollow_core::path::DEFAULT_SAMPLES_PER_SEGMENT, |n| {
                    n as usize
                }),
        )
    };
    let orienter = Orienter::new(path, args.method, &args.frames.options());
    let rows_into = |params: &[(SegmentParam, f64)], rows: &mut Vec<Row>| {
        samples_into(path, &orienter, &axes, params, rows)
    };
    let inputs = input_files(&args.path, None);
    let mut out = OutputFile::create(args.out.as_deref(), &inputs)?;
    match args.format {
        SampleFormat::Csv => {
            // rows go out as they are computed: memory does not grow with their number
            let mut write = || -> std::io::Result<()> {
                writeln!(out, "{}", COLUMNS.join(","))?;
                // rows gathered into blocks of about 64 KiB, each written in one call
                let mut block = String::with_capacity(ROW_BLOCK + 1024);
                let mut rows = Vec::with_capacity(ROWS_AT_ONCE);
                for params in params.chunks(ROWS_AT_ONCE) {
                    rows.clear();
                    rows_into(params, &mut rows);
                    for row in &rows {
                        csv_row(&mut block, row);
                        if block.len() >= ROW_BLOCK {
                            out.write_all(block.as_bytes())?;
                            block.clear();
                        }
                    }
                }
                out.write_all(block.as_bytes())?;
                Ok(())
            };
            write().map_err(|e| write_error(&out, &e))?;
        }
        SampleFormat::Json => {
            let mut rows = Vec::with_capacity(params.len());
            rows_into(&params, &mut rows);
            let text = json(
                &rows,
                &loaded.name,
                args,
                path.length(),
                params
                    .iter()
                    .filter(|(_, u)| orienter.at(*u).fallback)
                    .count(),
            )?;
            out.write_all(text.as_bytes())
                .map_err(|e| write_error(&out, &e))?;
        }
    }
    out.finish()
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
