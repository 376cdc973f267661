//! `pathfollow`: the viewer and the command line. Parses arguments once into clap types
//! (`cli.rs`), runs a command (`commands/`), and turns errors into one line on standard
//! error and an exit status: 0 success, 2 bad input or usage, 1 anything else.
//!
//! ```text
//! pathfollow                                    the viewer (no display: pathfollow.gif)
//! pathfollow compare --path spiral.txt          methods A and B and the others, side by side
//! pathfollow sample --count 100 --out s.csv     positions, derivatives, orientations
//! pathfollow render --compare --out c.gif       pictures without a window
//! pathfollow export --all-methods --out a.glb   glTF for Blender, three.js, engines
//! ```

mod cli;
mod commands;
mod input;
mod shots;
mod usage;

use std::process::ExitCode;

use clap::Parser;
use pathfollow_core::CurveError;
use pathfollow_export::output::OutputError;
use pathfollow_io::InputError;

use cli::{Cli, Command};
use usage::UsageError;

fn main() -> ExitCode {
    quiet_wayland_probe();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            match one_line(&e) {
                Some(line) => eprintln!("pathfollow: {line}"),
                None => {
                    let _ = e.print();
                }
            }
            return ExitCode::from(if e.use_stderr() { 2 } else { 0 });
        }
    };
    let result = match &cli.command {
        Some(Command::Sample(a)) => commands::sample::run(a),
        Some(Command::Compare(a)) => commands::compare::run(a),
        Some(Command::Info(a)) => commands::info::run(a),
        Some(Command::Export(a)) => commands::export::run(a),
        Some(Command::Render(a)) => commands::render::run(a),
        Some(Command::View(a)) => commands::view::run(a),
        Some(Command::Tilt(a)) => commands::tilt::run(a),
        Some(Command::Points(a)) => commands::points::run(a),
        None => commands::view::bare(),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("pathfollow: {e:#}");
            let bad_input = e.chain().any(|c| {
                c.is::<InputError>()
                    || c.is::<UsageError>()
                    || c.is::<CurveError>()
                    || matches!(c.downcast_ref(), Some(OutputError::Usage(_)))
            });
            ExitCode::from(if bad_input { 2 } else { 1 })
        }
    }
}

/// A bad value of a flag as one plain line, as every other bad input is said: clap's
/// message without its `error: ` (`invalid value 'seat:x' for '--camera <CAMERA>': ...`),
/// the possible values joined to it, not its "For more information" hint. Other errors (a missing argument, an unknown flag)
/// keep clap's own lines, whose usage and suggestions are the help a person needs there.
fn one_line(e: &clap::Error) -> Option<String> {
    use clap::error::ErrorKind;
    if !matches!(
        e.kind(),
        ErrorKind::InvalidValue | ErrorKind::ValueValidation
    ) {
        return None;
    }
    let text = e.render().to_string();
    // the message and what it adds before the blank line (the possible values, a tip)
    let said: Vec<&str> = text
        .lines()
        .take_while(|l| !l.trim().is_empty())
        .map(str::trim)
        .collect();
    let line = said.join(" ");
    Some(line.strip_prefix("error: ").unwrap_or(&line).to_owned())
}

/// On Linux servers without a display, Mesa's Vulkan drivers probe for Wayland and print
/// "XDG_RUNTIME_DIR is invalid or not set" twice, although pathfollow draws offscreen.
/// Where neither a Wayland display nor that variable is set, point it at the temporary
/// folder, where the probe then finds no Wayland socket and fails quietly.
fn quiet_wayland_probe() {
    if cfg!(target_os = "linux")
        && std::env::var_os("XDG_RUNTIME_DIR").is_none()
        && std::env::var_os("WAYLAND_DISPLAY").is_none()
    {
        // SAFETY: called first thing in main, before any other thread exists.
        unsafe { std::env::set_var("XDG_RUNTIME_DIR", std::env::temp_dir()) };
    }
}
