//! `pathfollow sample`: the curve and the orientation at chosen parameters, as CSV or JSON.

use std::cell::RefCell;
use std::io::Write as _;
use std::path::PathBuf;

use anyhow::Result;
use pathfollow_core::axes::ModelAxes;
use pathfollow_core::forms::RotationForm;
use pathfollow_core::{FrameOptions, Method, Orienter, SegmentParam};
use serde::Serialize;
use serde::ser::{SerializeMap, SerializeSeq, Serializer};

use crate::cli::{PathArgs, SampleArgs, SampleFormat, TrainArgs};
use crate::input::{input_files, load_path};
use crate::usage::{OnPath, UsageError, check_on_path};
use pathfollow_export::output::{OutputFile, write_error};

use pathfollow_export::samples::{
    OBJECT_COLUMN, Params, ROWS_AT_ONCE, Sample as Row, columns, samples_into, train_params,
    write_csv,
};

/// Where `sample` puts its rows, as the arguments say.
#[derive(Debug, Clone, PartialEq)]
enum Spacing {
    /// At these `u`, in this order (`--at`), checked against the path once it is read.
    At(Vec<f64>),
    /// This many, equally spaced in arc length (`--count`).
    Count(usize),
    /// Every this much arc length (`--arc-step`).
    ArcStep(f64),
    /// This many per segment, at `t = k/N` (`--per-segment`, the default).
    PerSegment(usize),
}

/// A `sample`, checked: what every argument says, before any file is read.
#[derive(Debug, Clone, PartialEq)]
struct SamplePlan {
    path: PathArgs,
    axes: ModelAxes,
    spacing: Spacing,
    method: Method,
    rotation: RotationForm,
    orientation: FrameOptions,
    format: SampleFormat,
    out: Option<PathBuf>,
    /// `--objects` and `--spacing`: the rows of a train's every car.
    train: TrainArgs,
}

impl TryFrom<&SampleArgs> for SamplePlan {
    type Error = anyhow::Error;

    fn try_from(args: &SampleArgs) -> Result<Self> {
        let spacing = if !args.at.is_empty() {
            Spacing::At(args.at.clone())
        } else if let Some(n) = args.count {
            Spacing::Count(n as usize)
        } else if let Some(step) = args.arc_step {
            Spacing::ArcStep(step)
        } else {
            Spacing::PerSegment(
                args.per_segment
                    .map_or(pathfollow_core::path::DEFAULT_SAMPLES_PER_SEGMENT, |n| {
                        n as usize
                    }),
            )
        };
        Ok(SamplePlan {
            path: args.path.clone(),
            axes: args.axes.model_axes().map_err(UsageError::from)?,
            spacing,
            method: args.method,
            rotation: args.rotation,
            orientation: args.orientation.options(),
            format: args.format,
            out: args.out.file.clone(),
            train: args.train.clone(),
        })
    }
}

pub(crate) fn run(args: &SampleArgs) -> Result<()> {
    let plan = SamplePlan::try_from(args)?;
    let axes = plan.axes;
    let loaded = load_path(&plan.path)?;
    let path = &loaded.path;
    // (segment, t) pairs: exact t = k/N for --per-segment (made a batch at a time), located
    // from u otherwise
    let params = match &plan.spacing {
        Spacing::At(us) => {
            check_on_path(&[OnPath::At(us.clone())], path)?;
            Params::located(path, us.clone())
        }
        &Spacing::Count(n) => Params::located(path, path.equal_arc_params(n)),
        &Spacing::ArcStep(step) => Params::located(path, path.arc_step_params(step)),
        &Spacing::PerSegment(n) => Params::PerSegment(n),
    };
    // a train's rows: every car at each place of the first
    let (params, objects) = match train_of(&plan.train, path) {
        Some(train) => {
            let (params, objects) = train_params(path, &train, &params);
            (params, Some(objects))
        }
        None => (params, None),
    };
    let objects = objects.as_deref();
    let orienter = Orienter::new(path, plan.method, &plan.orientation);
    // the batches go along the path: rmf's frames are made as they go
    let walk = RefCell::new(orienter.walk());
    // the JSON's rows come in order: a count of those made gives each its car
    let done = std::cell::Cell::new(0);
    let rows_into = |params: &[(SegmentParam, f64)], rows: &mut Vec<Row>| {
        let start = rows.len();
        samples_into(path, &mut walk.borrow_mut(), &axes, params, rows);
        if let Some(objects) = objects {
            for (row, &object) in rows[start..].iter_mut().zip(&objects[done.get()..]) {
                row.object = Some(object);
            }
        }
        done.set(done.get() + params.len());
    };
    let inputs = input_files(&plan.path, None);
    let mut out = OutputFile::create(plan.out.as_deref(), &inputs)?;
    match plan.format {
        SampleFormat::Csv => {
            // rows go out as they are computed: memory does not grow with their number
            write_csv(
                &mut out,
                path,
                &mut walk.borrow_mut(),
                &axes,
                &params,
                &plan.rotation,
                objects,
            )
            .map_err(|e| write_error(&out, &e))?;
        }
        SampleFormat::Json => {
            // the header's fallback count comes before the samples: a first pass counts it
            let mut fallbacks = 0;
            let Ok(()) = params.for_each_batch(path, |params| {
                fallbacks += params
                    .iter()
                    .filter(|(_, u)| orienter.falls_back(*u))
                    .count();
                Ok::<(), std::convert::Infallible>(())
            });
            let mut keys = columns(path, &plan.rotation);
            if objects.is_some() {
                keys.insert(0, OBJECT_COLUMN.to_owned());
            }
            let doc = JsonDocument {
                path: &loaded.name,
                closed: plan.path.closed,
                method: plan.method,
                forward: args.axes.forward.name(),
                up: args.axes.up.name(),
                length: path.length(),
                fallbacks,
                samples: JsonSamples {
                    rows_into: &rows_into,
                    path,
                    params: &params,
                    form: &plan.rotation,
                    keys: &keys,
                },
            };
            // rows are made and written as the document goes: memory does not grow with them
            serde_json::to_writer_pretty(&mut out, &doc)
                .map_err(std::io::Error::from)
                .and_then(|()| out.write_all(b"\n"))
                .map_err(|e| write_error(&out, &e))?;
        }
    }
    Ok(out.finish()?)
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
    path: &'a pathfollow_core::Path,
    params: &'a Params,
    form: &'a RotationForm,
    /// The rows' keys ([`columns`]).
    keys: &'a [String],
}

impl Serialize for JsonSamples<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let count = self.params.len(self.path);
        let mut array = serializer.serialize_seq(Some(count))?;
        let mut rows = Vec::with_capacity(ROWS_AT_ONCE.min(count));
        self.params.for_each_batch(self.path, |params| {
            rows.clear();
            (self.rows_into)(params, &mut rows);
            rows.iter()
                .try_for_each(|row| array.serialize_element(&JsonRow(row, self.form, self.keys)))
        })?;
        array.end()
    }
}

/// One sample as a JSON object with its keys: `segment`, `t`, `u`, then the other columns
/// in order (`gimbal_lock` as 0 or 1).
struct JsonRow<'a>(&'a Row, &'a RotationForm, &'a [String]);

impl Serialize for JsonRow<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let JsonRow(row, form, keys) = *self;
        let mut object = serializer.serialize_map(Some(keys.len()))?;
        let mut keys = keys.iter();
        if let Some(car) = row.object {
            object.serialize_entry(keys.next().expect("the object column"), &car)?;
        }
        object.serialize_entry(keys.next().expect("the segment column"), &row.at.segment)?;
        for (key, value) in keys.zip(row.numbers(form)) {
            if key == "gimbal_lock" {
                object.serialize_entry(key, &(value as u8))?;
            } else {
                object.serialize_entry(key, &value)?;
            }
        }
        object.end()
    }
}

/// The train of `--objects` on `path`: `--spacing` apart, or as far as the default model
/// (pathfollow's plane at its default size; `sample` reads no model) is long plus a tenth.
fn train_of(
    args: &TrainArgs,
    path: &pathfollow_core::Path,
) -> Option<pathfollow_core::shot::Train> {
    args.objects?;
    let plane = pathfollow_io::scene::sized_mesh(
        pathfollow_io::plane::builtin_plane(),
        path,
        Some(pathfollow_core::mesh::DEFAULT_MODEL_SIZE),
    );
    crate::shots::train(args, &plane, ModelAxes::default())
}
