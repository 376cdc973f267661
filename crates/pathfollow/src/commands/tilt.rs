//! `pathfollow tilt`: the control points with a fourth column, the tilt with which rmf
//! follows another method's roll ([`fit_like`]).

use anyhow::Result;
use pathfollow_core::tilt::fit::fit_like;
use pathfollow_export::points::control_points_text;

use crate::cli::TiltArgs;
use crate::input::{input_files, load_path};
use pathfollow_export::output::write_output;

pub(crate) fn run(args: &TiltArgs) -> Result<()> {
    let loaded = load_path(&args.path)?;
    let path = &loaded.path;
    let fit = fit_like(path, args.like, &args.orientation.options());
    let text = control_points_text(path.curve().control_points(), Some(&fit.degrees));
    let inputs = input_files(&args.path, None);
    write_output(args.out.file.as_deref(), &inputs, text.as_bytes())?;
    eprintln!(
        "pathfollow: tilt like {like} on {}: rmf with the written tilt is within {:.3}° of \
         {like} (worst at u {:.3}; median {:.3}°)",
        loaded.name,
        fit.worst_deg,
        fit.worst_u,
        fit.median_deg,
        like = args.like,
    );
    let whole_turns = (fit.loop_turn_deg / 360.0).round();
    if (fit.loop_turn_deg - 360.0 * whole_turns).abs() > 1.0 || whole_turns != 0.0 {
        eprintln!(
            "pathfollow: note: over the closed loop {} turns {:.1}° round rmf; a tilt wraps \
             with the points, so the fit cannot follow that turn where the loop closes",
            args.like, fit.loop_turn_deg
        );
    }
    Ok(())
}
