//! `pathfollow tilt`: the control points with a fourth column, the tilt with which rmf
//! follows another method's roll ([`fit_like`]).

use anyhow::Result;
use pathfollow_core::tilt::fit::fit_like;
use pathfollow_export::points::control_points_text;

use std::path::PathBuf;

use pathfollow_core::frames::{FrameOptions, Method};

use crate::cli::{PathArgs, TiltArgs};
use crate::input::{input_files, load_path};
use pathfollow_export::output::write_output;

/// A `tilt`, checked: the path, the method to follow with the options of both, and where
/// the points go.
#[derive(Debug, Clone)]
struct TiltPlan {
    path: PathArgs,
    like: Method,
    frames: FrameOptions,
    out: Option<PathBuf>,
}

impl From<&TiltArgs> for TiltPlan {
    fn from(args: &TiltArgs) -> Self {
        TiltPlan {
            path: args.path.clone(),
            like: args.like,
            frames: args.orientation.options(),
            out: args.out.file.clone(),
        }
    }
}

pub(crate) fn run(args: &TiltArgs) -> Result<()> {
    let plan = TiltPlan::from(args);
    let loaded = load_path(&plan.path)?;
    let path = &loaded.path;
    let fit = fit_like(path, plan.like, &plan.frames);
    let text = control_points_text(path.curve().control_points(), Some(&fit.degrees));
    let inputs = input_files(&plan.path, None);
    write_output(plan.out.as_deref(), &inputs, text.as_bytes())?;
    eprintln!(
        "pathfollow: tilt like {like} on {}: rmf with the written tilt is within {:.3}° of \
         {like} (worst at u {:.3}; median {:.3}°)",
        loaded.name,
        fit.worst_deg,
        fit.worst_u,
        fit.median_deg,
        like = plan.like,
    );
    let whole_turns = (fit.loop_turn_deg / 360.0).round();
    if (fit.loop_turn_deg - 360.0 * whole_turns).abs() > 1.0 || whole_turns != 0.0 {
        eprintln!(
            "pathfollow: note: over the closed loop {} turns {:.1}° round rmf; a tilt wraps \
             with the points, so the fit cannot follow that turn where the loop closes",
            plan.like, fit.loop_turn_deg
        );
    }
    Ok(())
}
