//! `pathfollow points`: the control points of the curve through a file's points, and the
//! points a file's control points make the curve pass through
//! ([`pathfollow_core::through`]).

use std::path::PathBuf;

use anyhow::Result;
use pathfollow_core::through::points_at_knots;
use pathfollow_export::output::write_output;
use pathfollow_export::points::control_points_text;
use pathfollow_io::points::ControlPoints;

use crate::cli::PointsArgs;
use crate::input::read_input;

/// A `points`, checked: which way, from which file, closed or not, and where to.
#[derive(Debug, Clone)]
struct PointsPlan {
    file: PathBuf,
    /// From through points to control points (else the reverse).
    to_control: bool,
    closed: bool,
    out: Option<PathBuf>,
}

impl From<&PointsArgs> for PointsPlan {
    fn from(args: &PointsArgs) -> Self {
        let (file, to_control) = match (&args.through, &args.to_through) {
            (Some(file), _) => (file.clone(), true),
            (None, Some(file)) => (file.clone(), false),
            // clap requires one of the two
            (None, None) => (PathBuf::from("-"), true),
        };
        PointsPlan {
            file,
            to_control,
            closed: args.closed,
            out: args.out.file.clone(),
        }
    }
}

pub(crate) fn run(args: &PointsArgs) -> Result<()> {
    let plan = PointsPlan::from(args);
    let input = read_input(&plan.file)?;
    let points = ControlPoints::parse_bytes(input.bytes, &input.name)?;
    let (comment, written) = if plan.to_control {
        (
            format!(
                "# control points of the curve through the points of {}",
                input.name
            ),
            points.through(plan.closed)?,
        )
    } else {
        // the file must make a curve first
        points.to_curve(plan.closed)?;
        let through = ControlPoints {
            points: points_at_knots(&points.points, plan.closed),
            tilts: points
                .tilts
                .as_deref()
                .map(|t| points_at_knots(t, plan.closed)),
            ..points.clone()
        };
        (
            format!(
                "# points the curve of {} passes through at u = 0, 1, 2, ...: read them with --through",
                input.name
            ),
            through,
        )
    };
    let text = format!(
        "{comment}\n{}",
        control_points_text(&written.points, written.tilts.as_deref())
    );
    write_output(plan.out.as_deref(), &[plan.file.as_path()], text.as_bytes())?;
    Ok(())
}
