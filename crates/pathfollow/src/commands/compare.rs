//! `pathfollow compare`: the metrics of assignment 3.5 for every method, as a table, JSON or
//! CSV.

use std::fmt::Write as _;

use anyhow::Result;
use pathfollow_core::EveryMethod;
use pathfollow_core::compare::{Comparison, compare};
use pathfollow_core::flips::{Flip, FlipOptions};
use pathfollow_core::influence::{Influence, Within, influence};
use pathfollow_core::keys::{KeyComparison, compare_keys};

use std::path::PathBuf;

use pathfollow_core::forms::EulerSequence;
use pathfollow_core::frames::FrameOptions;

use crate::cli::{CompareArgs, CompareFormat, ModelArgs, PathArgs};
use crate::input::{input_files, load_path};
use crate::usage::{UsageError, one_standard_input};
use pathfollow_export::output::write_output;
use pathfollow_export::samples::number;

/// A `compare`, checked: what every argument says, before any file is read.
#[derive(Debug, Clone)]
struct ComparePlan {
    path: PathArgs,
    frames: FrameOptions,
    report: Report,
    format: CompareFormat,
    out: Option<PathBuf>,
}

/// Which of `compare`'s reports.
#[derive(Debug, Clone)]
enum Report {
    /// The metrics of assignment 3.5: the twist at `per_segment` samples a segment, the
    /// flips, speeds and totals found whatever the sampling.
    Metrics {
        per_segment: usize,
        flips: FlipOptions,
    },
    /// Each method at `keys` keys a segment, interpolated four ways.
    Keys { keys: usize, euler: EulerSequence },
    /// What the edit from the path `before` to `--path` did to each method.
    Against {
        before: PathArgs,
        per_segment: usize,
    },
}

impl TryFrom<&CompareArgs> for ComparePlan {
    type Error = anyhow::Error;

    fn try_from(args: &CompareArgs) -> Result<Self> {
        let per_segment = args.per_segment as usize;
        let report = match (&args.against, args.keys) {
            (Some(old), _) => {
                let before = PathArgs {
                    path: Some(old.clone()),
                    ..args.path.clone()
                };
                let stdin = ModelArgs {
                    file: Some(old.clone()),
                    ..ModelArgs::default()
                };
                one_standard_input(&args.path, &stdin).map_err(|_| {
                    UsageError(
                        "only one of --path and --against can read standard input (-)".into(),
                    )
                })?;
                Report::Against {
                    before,
                    per_segment,
                }
            }
            (None, Some(keys)) => Report::Keys {
                keys: keys as usize,
                euler: args.euler,
            },
            (None, None) => Report::Metrics {
                per_segment,
                flips: FlipOptions {
                    threshold_deg: args.flip_threshold,
                    window: args.flip_window,
                },
            },
        };
        Ok(ComparePlan {
            path: args.path.clone(),
            frames: args.orientation.options(),
            report,
            format: args.format,
            out: args.out.file.clone(),
        })
    }
}

pub(crate) fn run(args: &CompareArgs) -> Result<()> {
    ComparePlan::try_from(args)?.run()
}

impl ComparePlan {
    /// Reads the path (and the one before), compares and writes the report.
    fn run(&self) -> Result<()> {
        let loaded = load_path(&self.path)?;
        let path = &loaded.path;
        let methods = EveryMethod::new(path, &self.frames);
        let mut inputs = input_files(&self.path, None);
        let out = self.out.as_deref();
        let text = match &self.report {
            Report::Against {
                before,
                per_segment,
            } => {
                let old = load_path(before)?;
                inputs.extend(input_files(before, None));
                let old_methods = EveryMethod::new(&old.path, &self.frames);
                // through points move the whole curve a little: what moved more than a
                // millionth of the path's size is what changed
                let within = if loaded.through_points.is_some() {
                    let (lo, hi) = path.curve().bounding_box();
                    Within::through((hi - lo).max_element())
                } else {
                    Within::EXACT
                };
                let report = influence(&old_methods, &methods, *per_segment, &within);
                match self.format {
                    CompareFormat::Table => influence_table(&report, &old.name, &loaded.name),
                    CompareFormat::Json => json_report(
                        &report,
                        [
                            ("before", old.name.clone().into()),
                            ("after", loaded.name.clone().into()),
                        ],
                    )?,
                    CompareFormat::Csv => influence_csv(&report),
                }
            }
            &Report::Keys { keys, euler } => {
                let c = compare_keys(&methods, keys, euler);
                match self.format {
                    CompareFormat::Table => {
                        keys_table(&c, &loaded.name, path.curve().segment_count())
                    }
                    CompareFormat::Json => json_report(&c, [("path", loaded.name.clone().into())])?,
                    CompareFormat::Csv => keys_csv(&c),
                }
            }
            Report::Metrics { per_segment, flips } => {
                let per_segment = *per_segment;
                let us = path.curve().uniform_params(per_segment);
                let c = compare(&methods, &us, flips);
                let closing = methods.get(pathfollow_core::Method::Rmf).closing_twist();
                metrics_text(
                    &c,
                    &loaded.name,
                    path.curve().segment_count(),
                    per_segment,
                    closing,
                    self.format,
                )?
            }
        };
        write_output(out, &inputs, text.as_bytes())?;
        Ok(())
    }
}

/// The metrics' report in `format`, of the path `name` of `segments` segments sampled
/// `per_segment` a segment, with rmf's closing twist on a closed loop (radians).
fn metrics_text(
    c: &Comparison,
    name: &str,
    segments: usize,
    per_segment: usize,
    closing: Option<f64>,
    format: CompareFormat,
) -> Result<String> {
    Ok(match format {
        CompareFormat::Table => {
            let mut text = table(c, name, segments, per_segment as u32);
            if let Some(twist) = closing {
                let _ = writeln!(
                    text,
                    "rmf on this closed loop: the transport comes back rolled {:.2}° (its holonomy), spread along the loop so that it closes.",
                    twist.to_degrees()
                );
            }
            text
        }
        CompareFormat::Json => json_report(
            c,
            [
                ("path", name.to_owned().into()),
                ("per_segment", (per_segment as u32).into()),
            ]
            .into_iter()
            .chain(closing.map(|twist| ("rmf_closing_twist_deg", twist.to_degrees().into()))),
        )?,
        CompareFormat::Csv => csv(c),
    })
}

/// `report` as pretty JSON with the `extra` fields added, and a line end.
fn json_report<'a>(
    report: &impl serde::Serialize,
    extra: impl IntoIterator<Item = (&'a str, serde_json::Value)>,
) -> Result<String> {
    let mut doc = serde_json::to_value(report)?;
    for (key, value) in extra {
        doc[key] = value;
    }
    let mut s = serde_json::to_string_pretty(&doc)?;
    s.push('\n');
    Ok(s)
}

/// Where a flip is, and what it is.
fn flip_line(f: &Flip) -> String {
    let width = if f.width_u <= 2.0 * pathfollow_core::flips::U_TOLERANCE {
        "a jump".to_owned()
    } else {
        format!("over {:.3} (u {:.4})", f.width, f.width_u)
    };
    format!(
        "{:>7.2}° at u {:.9} (segment {}, t {:.6}), {width}{}",
        f.degrees,
        f.at.u,
        f.at.segment,
        f.at.t,
        f.rule.map_or(String::new(), |r| format!(": {r}"))
    )
}

/// The readable report.
pub(crate) fn table(c: &Comparison, name: &str, segments: usize, per_segment: u32) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Orientation methods on {name}: {segments} segments, length {:.4}; twist at {} samples ({per_segment} a segment)",
        c.length, c.samples
    );
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "{:<11} {:>11} {:>10} {:>10} {:>9} {:>10} {:>10} {:>9} {:>9} {:>6}",
        "method",
        "max speed",
        "at u",
        "total rot",
        "jumps",
        "max twist",
        "mean twist",
        "nose err",
        "fallbacks",
        "flips"
    );
    for m in &c.methods {
        let _ = writeln!(
            s,
            "{:<11} {:>10.2}° {:>10.4} {:>9.1}° {:>8.1}° {:>9.2}° {:>9.2}° {:>8.1e}° {:>9} {:>6}",
            m.method.name(),
            m.max_speed_deg_per_length,
            m.max_speed_at.u,
            m.total_rotation_deg,
            m.flip_rotation_deg,
            m.max_twist_deg,
            m.mean_twist_deg,
            m.max_nose_error_deg,
            m.fallbacks,
            m.flips.len()
        );
    }
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "max speed: the frame's largest rotation per unit of arc length, outside the flips; total rot: \
         the integral of that speed (its error estimated at {:.1e}°); jumps: the flips' and any other jump of the frame, apart.",
        c.methods
            .iter()
            .map(|m| m.total_tolerance_deg)
            .fold(0.0, f64::max)
    );
    let _ = writeln!(
        s,
        "twist: roll about the tangent against the rotation-minimizing frame (rmf), which does not roll by itself."
    );
    let ab = &c.axis_angle_vs_frenet;
    let _ = writeln!(
        s,
        "A ({}) against B ({}): largest difference {:.2}° at u {:.3} (segment {}, t {:.2}), mean {:.2}°.",
        ab.a, ab.b, ab.max_deg, ab.max_at.u, ab.max_at.segment, ab.max_at.t, ab.mean_deg
    );
    let _ = writeln!(
        s,
        "A flip is a discontinuity of the frame: its twist turns by more than {}° within {:.4} of arc length \
         (1/{:.0} of the path), or jumps; found whatever the sampling, placed to 1e-9 of a segment.",
        c.flip_threshold_deg,
        c.flip_window,
        c.length / c.flip_window
    );
    let flipping: Vec<_> = c.methods.iter().filter(|m| !m.flips.is_empty()).collect();
    if flipping.is_empty() {
        let _ = writeln!(s, "No method flips.");
    } else {
        let _ = writeln!(s, "Flips:");
        for m in flipping {
            for f in &m.flips {
                let _ = writeln!(s, "  {:<11} {}", m.method.name(), flip_line(f));
            }
        }
    }
    s
}

fn csv(c: &Comparison) -> String {
    let mut s = String::from(
        "method,max_speed_deg_per_length,max_speed_u,max_speed_deg_per_u,total_rotation_deg,total_tolerance_deg,flip_rotation_deg,max_twist_deg,max_twist_u,mean_twist_deg,max_nose_error_deg,fallbacks,flips,flip_u\n",
    );
    for m in &c.methods {
        let flip_u: Vec<String> = m.flips.iter().map(|f| number(f.at.u)).collect();
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            m.method.name(),
            number(m.max_speed_deg_per_length),
            number(m.max_speed_at.u),
            number(m.max_speed_deg_per_u),
            number(m.total_rotation_deg),
            number(m.total_tolerance_deg),
            number(m.flip_rotation_deg),
            number(m.max_twist_deg),
            number(m.max_twist_at.u),
            number(m.mean_twist_deg),
            number(m.max_nose_error_deg),
            m.fallbacks,
            m.flips.len(),
            flip_u.join(" ")
        );
    }
    s
}

/// The readable report of `compare --keys`.
fn keys_table(c: &KeyComparison, name: &str, segments: usize) -> String {
    let mut s = String::new();
    let keys = c.keys_per_segment * segments + 1;
    let _ = writeln!(
        s,
        "Keys on {name}: {segments} segments, {} keys a segment ({keys} keys), each way measured at {} places between keys against the exact frames",
        c.keys_per_segment, c.samples_between_keys
    );
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "{:<11} {:<6} {:>11} {:>9} {:>11}",
        "method", "way", "worst", "at u", "mean"
    );
    for m in &c.methods {
        for (i, w) in m.ways.iter().enumerate() {
            let method = if i == 0 { m.method.name() } else { "" };
            let _ = writeln!(
                s,
                "{:<11} {:<6} {:>10.4}° {:>9.3} {:>10.4}°{}",
                method,
                w.way.name(),
                w.max_deg,
                w.max_at.u,
                w.mean_deg,
                if w.at_own_flip { "  *" } else { "" }
            );
        }
    }
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "euler: the angles of {} interpolated linearly; nlerp: the quaternions linearly, normalized; slerp: the shortest arc; squad: Shoemake's C1 spherical cubic.",
        c.euler
    );
    let flipping: Vec<_> = c
        .methods
        .iter()
        .filter(|m| !m.flips_u.is_empty() || m.fallbacks > 0)
        .collect();
    if c.methods
        .iter()
        .flat_map(|m| &m.ways)
        .any(|w| w.at_own_flip)
    {
        let _ = writeln!(
            s,
            "*: the worst place is the method's own doing: it flips within a key of it, or falls back there (the exact frame jumps between two keys, which no way of interpolating follows)."
        );
    }
    for m in flipping {
        let us: Vec<String> = m.flips_u.iter().map(|u| format!("{u:.3}")).collect();
        let mut said = Vec::new();
        if !us.is_empty() {
            said.push(format!("flips at u {}", us.join(", ")));
        }
        if m.fallbacks > 0 {
            said.push(format!(
                "falls back at {} of the measured places ({})",
                m.fallbacks,
                m.method.breaks_at()
            ));
        }
        let _ = writeln!(s, "  {:<11} itself {}", m.method.name(), said.join("; "));
    }
    let locked: Vec<_> = c
        .methods
        .iter()
        .filter(|m| !m.gimbal_lock_u.is_empty())
        .collect();
    if locked.is_empty() {
        let _ = writeln!(
            s,
            "No method passes within {}° of {}'s gimbal lock.",
            pathfollow_core::keys::NEAR_LOCK_DEG,
            c.euler
        );
    } else {
        let _ = writeln!(
            s,
            "Gimbal lock of {} (middle angle within {}° of its singularity), where Euler interpolation fails:",
            c.euler,
            pathfollow_core::keys::NEAR_LOCK_DEG
        );
        for m in locked {
            let us: Vec<String> = m.gimbal_lock_u.iter().map(|u| format!("{u:.3}")).collect();
            let _ = writeln!(s, "  {:<11} at u {}", m.method.name(), us.join(", "));
        }
    }
    s
}

/// `compare --keys` as CSV: one row per method and way.
fn keys_csv(c: &KeyComparison) -> String {
    let mut s = String::from(
        "method,way,max_deg,max_u,mean_deg,at_own_flip,gimbal_lock_u,flips_u,fallbacks\n",
    );
    for m in &c.methods {
        let lock: Vec<String> = m.gimbal_lock_u.iter().map(|&u| number(u)).collect();
        let flips: Vec<String> = m.flips_u.iter().map(|&u| number(u)).collect();
        for w in &m.ways {
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{},{},{}",
                m.method.name(),
                w.way.name(),
                number(w.max_deg),
                number(w.max_at.u),
                number(w.mean_deg),
                w.at_own_flip,
                lock.join(" "),
                flips.join(" "),
                m.fallbacks
            );
        }
    }
    s
}

/// The readable report of `compare --against`.
fn influence_table(r: &Influence, before: &str, after: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "What the edit from {before} to {after} did to each method:"
    );
    match r.stretch {
        None => {
            let _ = writeln!(s, "the two paths are the same curve.");
        }
        Some(e) => {
            let _ = writeln!(
                s,
                "edited segments: u {}-{} (before: {}-{}){}",
                e.first_segment,
                e.after_end,
                e.first_segment,
                e.before_end,
                if e.head || e.tail {
                    ""
                } else {
                    "; no stretch of the curve is the same"
                }
            );
        }
    }
    let _ = writeln!(s);
    for m in &r.methods {
        let _ = writeln!(s, "  {}", m.sentence());
    }
    s
}

/// `compare --against` as CSV: one row per method.
fn influence_csv(r: &Influence) -> String {
    let mut s = String::from(
        "method,changed_from_u,changed_to_u,tail_roll_deg,tail_inverted_from_u,whole_path,flips_born_u,flips_gone_u\n",
    );
    let list = |us: &[f64]| us.iter().map(|&u| number(u)).collect::<Vec<_>>().join(" ");
    for m in &r.methods {
        let (from, to) = m.changed.map_or((String::new(), String::new()), |(a, b)| {
            (number(a), number(b))
        });
        let _ = writeln!(
            s,
            "{},{from},{to},{},{},{},{},{}",
            m.method.name(),
            m.tail_roll_deg.map(number).unwrap_or_default(),
            m.tail_inverted_from.map(number).unwrap_or_default(),
            u8::from(m.whole_path),
            list(&m.flips_born),
            list(&m.flips_gone)
        );
    }
    s
}
