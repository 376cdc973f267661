//! `pathfollow compare`: the metrics of assignment 3.5 for every method, as a table, JSON or
//! CSV.

use std::fmt::Write as _;

use anyhow::Result;
use pathfollow_core::EveryMethod;
use pathfollow_core::compare::{Comparison, Jump, compare};
use pathfollow_core::influence::{Influence, influence};
use pathfollow_core::keys::{KeyComparison, compare_keys};

use crate::cli::{CompareArgs, CompareFormat};
use crate::input::{input_files, load_path};
use pathfollow_export::output::write_output;
use pathfollow_export::samples::number;

pub(crate) fn run(args: &CompareArgs) -> Result<()> {
    let loaded = load_path(&args.path)?;
    let path = &loaded.path;
    let methods = EveryMethod::new(path, &args.orientation.options());
    let mut inputs = input_files(&args.path, None);
    if let Some(old) = &args.against {
        let before_args = crate::cli::PathArgs {
            path: Some(old.clone()),
            ..args.path.clone()
        };
        let before = load_path(&before_args)?;
        inputs.extend(input_files(&before_args, None));
        let old_methods = EveryMethod::new(&before.path, &args.orientation.options());
        let report = influence(&old_methods, &methods, args.per_segment as usize);
        let text = match args.format {
            CompareFormat::Table => influence_table(&report, &before.name, &loaded.name),
            CompareFormat::Json => json_report(
                &report,
                [
                    ("before", before.name.clone().into()),
                    ("after", loaded.name.clone().into()),
                ],
            )?,
            CompareFormat::Csv => influence_csv(&report),
        };
        write_output(args.out.file.as_deref(), &inputs, text.as_bytes())?;
        return Ok(());
    }
    if let Some(keys) = args.keys {
        let c = compare_keys(&methods, keys as usize, args.euler);
        let text = match args.format {
            CompareFormat::Table => keys_table(&c, &loaded.name, path.curve().segment_count()),
            CompareFormat::Json => json_report(&c, [("path", loaded.name.clone().into())])?,
            CompareFormat::Csv => keys_csv(&c),
        };
        write_output(args.out.file.as_deref(), &inputs, text.as_bytes())?;
        return Ok(());
    }
    let us = path.curve().uniform_params(args.per_segment as usize);
    let c = compare(&methods, &us, args.flip_threshold);
    let closing = methods.get(pathfollow_core::Method::Rmf).closing_twist();
    let text = match args.format {
        CompareFormat::Table => {
            let mut text = table(
                &c,
                &loaded.name,
                path.curve().segment_count(),
                args.per_segment,
            );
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
            &c,
            [
                ("path", loaded.name.clone().into()),
                ("per_segment", args.per_segment.into()),
            ]
            .into_iter()
            .chain(closing.map(|twist| ("rmf_closing_twist_deg", twist.to_degrees().into()))),
        )?,
        CompareFormat::Csv => csv(&c),
    };
    write_output(args.out.file.as_deref(), &inputs, text.as_bytes())?;
    Ok(())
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

fn at(j: &Jump) -> String {
    format!(
        "u {:.3}..{:.3} (segment {}, t {:.2})",
        j.from.u, j.to.u, j.to.segment, j.to.t
    )
}

/// The readable report.
pub(crate) fn table(c: &Comparison, name: &str, segments: usize, per_segment: u32) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Orientation methods on {name}: {segments} segments, {} samples ({per_segment} a segment), length {:.4}",
        c.samples, c.length
    );
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "{:<11} {:>9} {:>8} {:>10} {:>10} {:>10} {:>9} {:>9} {:>6}",
        "method",
        "max step",
        "at u",
        "total rot",
        "max twist",
        "mean twist",
        "nose err",
        "fallbacks",
        "flips"
    );
    for m in &c.methods {
        let (step, step_u) = m.max_step.map_or((0.0, 0.0), |j| (j.degrees, j.to.u));
        let _ = writeln!(
            s,
            "{:<11} {:>8.2}° {:>8.3} {:>9.1}° {:>9.2}° {:>9.2}° {:>8.1e}° {:>9} {:>6}",
            m.method.name(),
            step,
            step_u,
            m.total_rotation_deg,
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
        "twist: roll about the tangent against the rotation-minimizing frame (rmf), which does not roll by itself."
    );
    let ab = &c.axis_angle_vs_frenet;
    let _ = writeln!(
        s,
        "A ({}) against B ({}): largest difference {:.2}° at u {:.3} (segment {}, t {:.2}), mean {:.2}°.",
        ab.a, ab.b, ab.max_deg, ab.max_at.u, ab.max_at.segment, ab.max_at.t, ab.mean_deg
    );
    let flipping: Vec<_> = c.methods.iter().filter(|m| !m.flips.is_empty()).collect();
    if flipping.is_empty() {
        let _ = writeln!(
            s,
            "No method flips (no twist jump above {}°).",
            c.flip_threshold_deg
        );
    } else {
        let _ = writeln!(
            s,
            "Flips (twist jumps above {}° between two samples):",
            c.flip_threshold_deg
        );
        for m in flipping {
            for j in &m.flips {
                let _ = writeln!(
                    s,
                    "  {:<11} {:>7.2}° at {}",
                    m.method.name(),
                    j.degrees,
                    at(j)
                );
            }
        }
    }
    s
}

fn csv(c: &Comparison) -> String {
    let mut s = String::from(
        "method,max_step_deg,max_step_u,total_rotation_deg,max_twist_deg,max_twist_u,mean_twist_deg,max_nose_error_deg,fallbacks,flips,flip_u\n",
    );
    for m in &c.methods {
        let (step, step_u) = m.max_step.map_or((0.0, 0.0), |j| (j.degrees, j.to.u));
        let flip_u: Vec<String> = m.flips.iter().map(|j| number(j.to.u)).collect();
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{}",
            m.method.name(),
            number(step),
            number(step_u),
            number(m.total_rotation_deg),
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
                "{:<11} {:<6} {:>10.4}° {:>9.3} {:>10.4}°",
                method,
                w.way.name(),
                w.max_deg,
                w.max_at.u,
                w.mean_deg
            );
        }
    }
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "euler: the angles of {} interpolated linearly; nlerp: the quaternions linearly, normalized; slerp: the shortest arc; squad: Shoemake's C1 spherical cubic.",
        c.euler
    );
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
    let mut s = String::from("method,way,max_deg,max_u,mean_deg,gimbal_lock_u\n");
    for m in &c.methods {
        let lock: Vec<String> = m.gimbal_lock_u.iter().map(|&u| number(u)).collect();
        for w in &m.ways {
            let _ = writeln!(
                s,
                "{},{},{},{},{},{}",
                m.method.name(),
                w.way.name(),
                number(w.max_deg),
                number(w.max_at.u),
                number(w.mean_deg),
                lock.join(" ")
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
