//! `pathfollow sample`: the curve and the orientation at chosen parameters, as CSV or JSON.

use std::cell::RefCell;
use std::io::Write as _;

use anyhow::Result;
use pathfollow_core::{Method, Orienter, SegmentParam};
use serde::Serialize;
use serde::ser::{SerializeMap, SerializeSeq, Serializer};

use crate::UsageError;
use crate::cli::{SampleArgs, SampleFormat};
use crate::input::{input_files, load_path};
use crate::output::{OutputFile, number, write_error};

pub(crate) use pathfollow_export::samples::COLUMNS;
use pathfollow_export::samples::{Sample as Row, csv_rows, per_segment_params, walk_samples_into};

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
    // the batches go along the path: rmf's frames are made as they go
    let walk = RefCell::new(orienter.walk());
    let rows_into = |params: &[(SegmentParam, f64)], rows: &mut Vec<Row>| {
        walk_samples_into(path, &mut walk.borrow_mut(), &axes, params, rows)
    };
    let inputs = input_files(&args.path, None);
    let mut out = OutputFile::create(args.out.as_deref(), &inputs)?;
    match args.format {
        SampleFormat::Csv => {
            // rows go out as they are computed: memory does not grow with their number
            let mut write = || -> std::io::Result<()> {
                writeln!(out, "{}", COLUMNS.join(","))?;
                // the rows of each batch written in one call
                let mut block = Vec::with_capacity(ROWS_AT_ONCE * 300);
                let mut rows = Vec::with_capacity(ROWS_AT_ONCE);
                for params in params.chunks(ROWS_AT_ONCE) {
                    rows.clear();
                    rows_into(params, &mut rows);
                    block.clear();
                    csv_rows(&mut block, &rows);
                    out.write_all(&block)?;
                }
                Ok(())
            };
            write().map_err(|e| write_error(&out, &e))?;
        }
        SampleFormat::Json => {
            // the header's fallback count comes before the samples: a first pass counts it
            let fallbacks = params
                .iter()
                .filter(|(_, u)| orienter.falls_back(*u))
                .count();
            let doc = JsonDocument {
                path: &loaded.name,
                closed: args.path.closed,
                method: args.method,
                forward: args.axes.forward.name(),
                up: args.axes.up.name(),
                length: path.length(),
                fallbacks,
                samples: JsonSamples {
                    rows_into: &rows_into,
                    params: &params,
                },
            };
            // rows are made and written as the document goes: memory does not grow with them
            serde_json::to_writer_pretty(&mut out, &doc)
                .map_err(std::io::Error::from)
                .and_then(|()| out.write_all(b"\n"))
                .map_err(|e| write_error(&out, &e))?;
        }
    }
    out.finish()
}

/// The JSON document of `sample --format json`, its keys in this order.
#[derive(Serialize)]
struct JsonDocument<'a> {
    path: &'a str,
    closed: bool,
    method: Method,
    forward: &'static str,
    up: &'static str,
    length: f64,
    fallbacks: usize,
    samples: JsonSamples<'a>,
}

/// Appends the rows of some parameters to a vector.
type MakeRows<'a> = dyn Fn(&[(SegmentParam, f64)], &mut Vec<Row>) + 'a;

/// The samples' array, its rows made [`ROWS_AT_ONCE`] at a time while it is written.
struct JsonSamples<'a> {
    rows_into: &'a MakeRows<'a>,
    params: &'a [(SegmentParam, f64)],
}

impl Serialize for JsonSamples<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut array = serializer.serialize_seq(Some(self.params.len()))?;
        let mut rows = Vec::with_capacity(ROWS_AT_ONCE.min(self.params.len()));
        for params in self.params.chunks(ROWS_AT_ONCE) {
            rows.clear();
            (self.rows_into)(params, &mut rows);
            for row in &rows {
                array.serialize_element(&JsonRow(row))?;
            }
        }
        array.end()
    }
}

/// One sample as a JSON object: `segment`, `t`, `u`, then the other columns in order.
struct JsonRow<'a>(&'a Row);

impl Serialize for JsonRow<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let row = self.0;
        let mut object = serializer.serialize_map(Some(COLUMNS.len()))?;
        object.serialize_entry("segment", &row.at.segment)?;
        object.serialize_entry("t", &row.at.t)?;
        object.serialize_entry("u", &row.u)?;
        for (key, value) in COLUMNS[3..].iter().zip(&row.values) {
            object.serialize_entry(key, value)?;
        }
        object.end()
    }
}
