//! The command line: its arguments as clap types. Each command's work is in `commands/`.

use std::path::PathBuf;

use clap::builder::{PossibleValue, TypedValueParser};
use clap::{Args, Parser, Subcommand, ValueEnum};
use pathfollow_core::axes::{ModelAxes, SignedAxis};
use pathfollow_core::compare::Measure;
use pathfollow_core::forms::{EulerSequence, RotationForm};
use pathfollow_core::frames::{BankOptions, FrameOptions, Method};
use pathfollow_core::keys::Interpolation;
use pathfollow_core::shot::CameraSpec;
use pathfollow_core::track::Timing;

/// The defaults of an animation's length and rate, per command, side by side: `render`
/// makes a short GIF, `export` a clip for a timeline, the bare command without a display
/// a GIF long enough for the built-in spiral to fly by at an easy pace.
pub(crate) mod defaults {
    /// `render`'s animation, seconds, unless `--duration` or `--frames` says otherwise.
    pub(crate) const RENDER_DURATION_S: f64 = 6.0;
    /// `render`'s pictures per second, unless `--fps` says otherwise.
    pub(crate) const RENDER_FPS: f64 = 15.0;
    /// `render`'s picture size unless `--size` says otherwise, `WIDTHxHEIGHT` pixels.
    pub(crate) const RENDER_SIZE: &str = "640x480";
    /// `export`'s clip, seconds: the glTF writer's own default.
    pub(crate) const EXPORT_DURATION_S: f64 = pathfollow_export::DEFAULT_DURATION_S;
    /// `export`'s keys per second: the glTF writer's own default.
    pub(crate) const EXPORT_FPS: f64 = pathfollow_export::DEFAULT_KEYS_PER_SECOND;
    /// The bare command's animation where there is no display, seconds.
    pub(crate) const HEADLESS_DURATION_S: f64 = 8.0;
    /// The file the bare command writes where there is no display.
    pub(crate) const HEADLESS_FILE: &str = "pathfollow.gif";
    /// The field of view of `--camera`, degrees.
    pub(crate) const CAMERA_FOV_DEG: f64 = pathfollow_core::shot::DEFAULT_FOV_DEG;
}

/// The arguments of `render` that the bare command runs where there is no display: the
/// default animation, [`defaults::HEADLESS_DURATION_S`] long, into
/// [`defaults::HEADLESS_FILE`], parsed as a person would type them so that every other
/// default is `render`'s own.
pub(crate) fn headless_render() -> RenderArgs {
    let duration = defaults::HEADLESS_DURATION_S.to_string();
    let words = [
        "pathfollow",
        "render",
        "--duration",
        &duration,
        "--out",
        defaults::HEADLESS_FILE,
    ];
    match Cli::parse_from(words).command {
        Some(Command::Render(args)) => args,
        _ => unreachable!("`pathfollow render` parses to the render command"),
    }
}

const AFTER_HELP: &str = "Examples:
  pathfollow                                   the viewer (no display: renders pathfollow.gif)
  pathfollow compare                           compare the orientation methods on the built-in spiral
  pathfollow sample --per-segment 4            positions, derivatives and rmf orientations as CSV
  pathfollow sample --path heart.txt --closed --count 100 --method frenet --format json
  pathfollow compare --path spiral.txt         which method flips, and where
  pathfollow info --path spiral.txt            length, bounding box, degenerate places
  pathfollow info --model f16.obj --format json
  pathfollow export --model f16.obj --all-methods --with-path --out anim.glb

Without --path every command uses the assignment's spiral. Exit status: 0 success,
2 bad input or usage, 1 anything else.";

/// Moves a model along a uniform cubic B-spline and orients it: axis-angle (method A),
/// Frenet/DCM (method B), rotation-minimizing, world-up and banked frames.
#[derive(Debug, Parser)]
#[command(name = "pathfollow", version, after_help = AFTER_HELP)]
pub(crate) struct Cli {
    /// What to do; without one, the viewer (where there is no display: a GIF of the
    /// default animation in the current folder).
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The commands.
#[derive(Debug, Subcommand)]
pub(crate) enum Command {
    /// Sample the curve: position, derivatives and orientation, as CSV or JSON.
    #[command(after_help = SAMPLE_HELP)]
    Sample(SampleArgs),
    /// Compare the orientation methods along the path (assignment 3.5).
    #[command(after_help = COMPARE_HELP)]
    Compare(CompareArgs),
    /// Describe a path or a model: sizes, length, bounding box, degenerate places.
    #[command(after_help = INFO_HELP)]
    Info(InfoArgs),
    /// Export the animation as glTF 2.0 (.glb or .gltf) for Blender, three.js, game engines.
    #[command(after_help = EXPORT_HELP)]
    Export(ExportArgs),
    /// Render pictures headless: one PNG, a numbered PNG sequence, an animated GIF or an MP4.
    #[command(after_help = RENDER_HELP)]
    Render(RenderArgs),
    /// Open the interactive viewer (what the bare `pathfollow` does where there is a display).
    #[command(after_help = VIEW_HELP)]
    View(ViewArgs),
    /// Write the control points with a tilt column that makes rmf follow another method's roll.
    #[command(after_help = TILT_HELP)]
    Tilt(TiltArgs),
    /// Convert between points the curve passes through and its control points.
    #[command(after_help = POINTS_HELP)]
    Points(PointsArgs),
}

const SAMPLE_HELP: &str = "Columns: segment,t,u,s,x,y,z,dx,dy,dz,ddx,ddy,ddz,qx,qy,qz,qw
  segment 1-based, t in [0,1], u = segment - 1 + t, s the arc length from the start,
  (x,y,z) = p, (dx,dy,dz) = p' and (ddx,ddy,ddz) = p'' with respect to t, and q the
  rotation (x, y, z, w) that takes the model's own coordinates to the world: the canonical
  pose (nose +Z, up +Y) to the world, after --forward/--up mapped the model onto it.

--rotation writes that rotation in another form instead of qx,qy,qz,qw:
  axis-angle  angle_deg,ax,ay,az: glRotatef's arguments, angle in [0, 180], unit axis
              (+Z, the nose, at the identity)
  matrix      m00..m22 row-major; its columns are the model's +X (left), +Y (up) and
              +Z (nose) in the world (left = -v, up = u, nose = w of the DCM below)
  dcm         w_x,w_y,w_z,u_x,u_y,u_z,v_x,v_y,v_z: the assignment's DCM R = [w u v]
              (section 1.6) column by column: w the nose (the tangent), u the up (with
              --method frenet, along p' x p''), v = w x u
  euler       yaw_deg,pitch_deg,roll_deg,gimbal_lock: the object's own yaw about up (Y),
              then pitch about its left (X), then roll about its nose (Z), intrinsic
              (SciPy's YXZ); right-handed, so a positive pitch turns the nose down
  euler:SEQ   any of SciPy's 12 sequences, upper case intrinsic (YXZ, ZYX, ZXZ, ...) or
              lower case extrinsic (xyz, zxz, ...), columns such as z1_deg,y2_deg,x3_deg,
              with SciPy's ranges (first and third in [-180, 180), middle in [-90, 90]
              or [0, 180])
  gimbal_lock is 1 where the middle angle is within 1e-6 rad of its singularity; there
  the third angle is 0 and the first takes the whole turn, as SciPy does.

Examples:
  pathfollow sample                                  10 samples a segment on the spiral
  pathfollow sample --path spiral.txt --count 50     50 samples equally spaced in arc length
  pathfollow sample --arc-step 0.5 --method frenet --out frames.csv
  pathfollow sample --at 4.5,0,9 --method world-up   rows at these u, in this order
  pathfollow sample --method banked --speed 12 --format json
  pathfollow sample --rotation euler --method frenet  yaw, pitch and roll, gimbal lock marked
  pathfollow sample --rotation axis-angle             glRotatef(angle, ax, ay, az)
  pathfollow sample --objects 3 --spacing 5 --at 4.5  a train: each car's row at its own u

With --objects N, each place gives the rows of a train's cars, N copies one --spacing
apart along the arc (default: pathfollow's plane at its default size, plus a tenth): an
`object` column first (1 the first car, at the place), then each car's row at its own u,
the very row `sample --at` that u writes. Cars whose place is before an open path's start
have no row; on a closed path they wrap round.";

const COMPARE_HELP: &str =
    "For every method: the largest angular speed (degrees per unit of arc length) and where,
the total rotation (the integral of that speed) with the jumps apart, the twist about the
tangent against the rotation-minimizing frame, the nose's error against the tangent,
fallbacks, and the places where the method flips: its frame turns over at once, its twist
turning by more than --flip-threshold degrees within --flip-window of the path's length, or
jumping. The flips, speeds and totals are found by refinement, whatever --per-segment
says (that sets the twist's samples); each flip is placed to 1e-9 of a segment, with its
angle, its width and the rule that broke. Then method A (axis-angle) against method B
(frenet).

Examples:
  pathfollow compare
  pathfollow compare --path near-degenerate.txt --per-segment 50
  pathfollow compare --format json > report.json
  pathfollow compare --keys 4                 keys interpolated four ways, their errors
  pathfollow compare --keys 8 --euler ZYX --format csv

With --keys K, each method's orientation at K keys a segment (u = k/K) is interpolated
four ways, Euler angles of --euler linearly, nlerp, slerp and squad (Shoemake's C1
spherical cubic), and measured against the exact frame at 16 places between every two
keys: the worst angle and where, the mean, and where the motion passes within 1 degree of
the Euler sequence's gimbal lock, where Euler interpolation fails. A row is marked * where
its worst is the method's own doing: the method flips within a key of it (the same flips
as the metrics report) or falls back there, so its frame jumps between two keys.

With --against OLD_FILE, the path before an edit, it reports what the edit to --path did to
each method, its frames compared with the ones before at --per-segment samples a segment
where the curves are the same (before the first changed point's segments, and after the
last's): where they changed, a tail changed by one roll about the tangent (rmf carries the
roll), a tail turned over (world-up), the whole path (banked takes its default speed from
the path's length), flips born and gone. The viewer's panel says the same after each edit.";

const EXPORT_HELP: &str =
    "The node `object` carries the animation: its translation is the curve point and its
rotation the orientation, exactly as `pathfollow sample` reports them (linear keys every
1/fps seconds from 0 to the duration). Its child `model` holds the mesh, centred and scaled
to --model-size of the path's size unless --keep-model-size. glTF is +Y up like
pathfollow; Blender's importer turns it into its Z-up scene by itself.

To check a file: `pathfollow info --model FILE` lists its clips, their channels, key counts
and durations, and names pathfollow's own exports; the Khronos glTF validator
(`npx gltf-validator FILE`) checks it against the specification.

Examples:
  pathfollow export --out spiral.glb
  pathfollow export --model f16.obj --path heart.txt --closed --timing speed --out heart.glb
  pathfollow export --all-methods --with-path --duration 20 --fps 60 --out compare.gltf
  pathfollow export --fps 60 --tolerance-deg 0.05 --out small.glb    fewest keys for 0.05 degrees
  pathfollow export --fps 60 --tolerance-deg 0.05 --cubic --out smaller.glb
  pathfollow export --camera seat --objects 4 --all-methods --out ride.glb   the seat and a train

--camera adds a glTF perspective camera node `camera` (--fov, the aspect of render's
640x480), keyed every 1/fps in each method's clip as that method turns it; --objects N
adds nodes `car 2` .. `car N` with the model's mesh, each with its own channels (a car
before an open path's start is scaled to 0, a STEP channel).

--tolerance-deg A [--tolerance-length D] keeps, of the keys every 1/fps, the fewest with
which glTF's interpolation (slerp for rotations, lerp for translations) stays within A
degrees of the exact orientation and D of the exact position (default 1e-4 of the path's
diagonal), checked at 8 points a key step; the translation and each method's rotation are
keyed on their own. --cubic uses CUBICSPLINE keys, with the exact motion's derivatives as
tangents, for each channel where they make it smaller. The key counts go to stderr.";

const VIEW_HELP: &str =
    "Controls: left drag orbits, right or middle drag pans, the wheel zooms, a double click
focuses on the object, F frames everything, space plays and pauses. The side panel has
playback (once, loop, ping-pong; constant speed or even t), the method and compare mode,
the camera (orbit, chase, seat, a second path, fixed) and a train of objects, files (or drop them on the window; they reload when they change), the
readout and live plots of each method's twist against the RMF and rotation step.

Examples:
  pathfollow view
  pathfollow view --path heart.txt --closed --model f16.obj
  pathfollow view --quit-after 5
  pathfollow view --camera seat --objects 4";

const RENDER_HELP: &str = "What --out ends in chooses the output: NAME.png is one picture of the object at --at U (the
global parameter; default the middle of the path); a name with %04d (NAME%04d.png) is a
numbered sequence, NAME.gif an animated GIF and NAME.mp4 an H.264 video (even width and
height), all of --frames N pictures or --duration times --fps. The default camera frames the whole path and the object; --view X,Y,Z sets the
direction it looks from. --camera puts a camera on the path instead: chase, seat (the
ride's onboard view), path:FILE (a second path at the same timing) or fixed:X,Y,Z, each
compare view's turned by its own method; --objects N puts a train of N copies on the path.
The same inputs give the same pixels.

Examples:
  pathfollow render --out spiral.png
  pathfollow render --model f16.obj --method frenet --at 4.5 --size 1280x720 --out frenet.png
  pathfollow render --compare --duration 6 --fps 15 --out compare.gif     every method side by side
  pathfollow render --compare --methods axis-angle,frenet --curve-colour ab --out ab.png
  pathfollow render --overlay --out ghosts.png                          ghost copies in one view
  pathfollow render --frames 120 --out frames/f%04d.png
  pathfollow render --model f16.obj --duration 10 --fps 30 --size 1280x720 --out flight.mp4
  pathfollow render --camera seat --method frenet --duration 2 --out seat.gif   the ride from the seat
  pathfollow render --compare --camera seat --at 6.2 --out seats.png            every method's seat
  pathfollow render --objects 5 --camera fixed:0,20,30 --at 6 --out train.png
  pathfollow render --camera path:heart.txt:object --at 4 --out dolly.png";

const POINTS_HELP: &str = "The assignment's curve approximates its control points. With --through,
the file's points are points the curve passes through, one at each knot (u = 0, 1, 2,
...), and the control points that make it so are solved for (natural ends: no bending at
the first and last point; a closed loop wraps). The tilts of a fourth column are solved
the same way, so each point's tilt is reached at it. Every command reads such a file
directly with --path FILE --through.

Examples:
  pathfollow points --through hoops.txt --out hoops-control.txt
  pathfollow points --to-through spiral.txt                  the points the spiral passes through
  pathfollow sample --path hoops.txt --through --at 0,1,2";

const TILT_HELP: &str =
    "The fourth number of each written line is the point's tilt in degrees: the roll about the
tangent that every method's frame gets along the path, blended between the points as the
positions are. With it, rmf (which never rolls by itself) turns as --like does, fitted in
the least squares sense; the worst remaining difference, and where, is reported on
standard error. Where --like flips, or winds a whole turn round a closed loop, a tilt cannot
follow it there. The file's own tilts are ignored; its comments are not written. Edit the
numbers, then use the file with every command.

Examples:
  pathfollow tilt --like banked --path spiral.txt --out spiral-banked.txt
  pathfollow tilt --like world-up --path loop.txt --closed --out loop-tilted.txt
  pathfollow sample --path spiral-banked.txt --method rmf";

const INFO_HELP: &str = "Examples:
  pathfollow info                                 the built-in spiral
  pathfollow info --path heart.txt --closed
  pathfollow info --model f16.obj --format json";

/// Where the path comes from.
#[derive(Debug, Args, Clone, Default, PartialEq)]
pub(crate) struct PathArgs {
    /// Control-point file (one `x y z` a line, or `x y z tilt` with a tilt in degrees; `-`:
    /// standard input); default: the assignment's spiral.
    #[arg(long, value_name = "FILE")]
    pub path: Option<PathBuf>,
    /// Wrap the control polygon into a closed C2 loop (n points, n segments).
    #[arg(long)]
    pub closed: bool,
    /// Ignore the tilts of the control-point file (its fourth column).
    #[arg(long)]
    pub no_tilt: bool,
    /// The file's points are points the curve passes through (at u = 0, 1, 2, ...), not
    /// control points: the control points are solved for (natural ends on an open path).
    #[arg(long)]
    pub through: bool,
}

/// `--model`, for the commands that show or export a model.
#[derive(Debug, Args, Clone, Default, PartialEq)]
pub(crate) struct ModelArgs {
    /// The model: OBJ, STL (binary or ASCII; by its `.stl` name or its content) or glTF
    /// (`.gltf` with its buffers beside it, or `.glb`) (`-`: standard input); default:
    /// pathfollow's plane.
    #[arg(long = "model", id = "model", value_name = "FILE")]
    pub file: Option<PathBuf>,
    /// Draw (and export) the model in this one colour, a code `#RRGGBB` as pages write
    /// colours, instead of its own (an OBJ's materials, a glTF's) or pathfollow's orange.
    #[arg(long = "model-colour", visible_alias = "model-color", value_name = "#RRGGBB", value_parser = color_code)]
    pub color: Option<glam::Vec4>,
}

/// A colour code `#RRGGBB` (or `RRGGBB`), sRGB-encoded as pages write colours, made linear.
fn color_code(text: &str) -> Result<glam::Vec4, String> {
    let hex = text.strip_prefix('#').unwrap_or(text);
    let channel = |k: usize| {
        hex.get(2 * k..2 * k + 2)
            .and_then(|h| u8::from_str_radix(h, 16).ok())
    };
    match (hex.len(), channel(0), channel(1), channel(2)) {
        (6, Some(r), Some(g), Some(b)) => Ok(pathfollow_core::mesh::linear_from_srgb(
            glam::Vec4::new(r.into(), g.into(), b.into(), 255.0) / 255.0,
        )),
        _ => Err(format!(
            "expected a colour code #RRGGBB (six hexadecimal digits, as #e67330), found \"{text}\""
        )),
    }
}

/// `--out`, for the commands that write text (standard output unless a file is named).
#[derive(Debug, Args, Clone, Default, PartialEq)]
pub(crate) struct TextOutArgs {
    /// Write to this file instead of standard output (`-`: standard output).
    #[arg(long = "out", id = "out", value_name = "FILE")]
    pub file: Option<PathBuf>,
}

/// The model's own axes.
#[derive(Debug, Args, Clone)]
pub(crate) struct AxesArgs {
    /// The model's nose axis in its own coordinates.
    #[arg(
        long,
        value_name = "AXIS",
        default_value = "+Z",
        allow_hyphen_values = true,
        value_parser = axis_names()
    )]
    pub forward: SignedAxis,
    /// The model's up axis in its own coordinates.
    #[arg(
        long,
        value_name = "AXIS",
        default_value = "+Y",
        allow_hyphen_values = true,
        value_parser = axis_names()
    )]
    pub up: SignedAxis,
}

impl AxesArgs {
    /// The axes, checked to be perpendicular.
    pub(crate) fn model_axes(&self) -> Result<ModelAxes, pathfollow_core::axes::AxesError> {
        ModelAxes::new(self.forward, self.up)
    }
}

/// Options of the orientation methods.
#[derive(Debug, Args, Clone)]
pub(crate) struct FrameArgs {
    /// World up axis of world-up and banked, and the first up of rmf.
    #[arg(
        long,
        value_name = "AXIS",
        default_value = "+Y",
        allow_hyphen_values = true,
        value_parser = axis_names()
    )]
    pub world_up: SignedAxis,
    /// Speed of banked, path units per second [default: the path's length in 10 s].
    #[arg(long, value_name = "V", value_parser = positive_number)]
    pub speed: Option<f64>,
    /// Gravity of banked, path units per second squared.
    #[arg(long, value_name = "G", default_value_t = pathfollow_core::frames::DEFAULT_GRAVITY, value_parser = positive_number)]
    pub gravity: f64,
    /// Largest bank angle of banked, degrees.
    #[arg(long, value_name = "DEG", default_value_t = pathfollow_core::frames::DEFAULT_MAX_ROLL_DEG, value_parser = angle_0_90)]
    pub max_roll: f64,
    /// Smoothing window of banked, seconds of travel (0: none).
    #[arg(long, value_name = "SECONDS", default_value_t = pathfollow_core::frames::DEFAULT_SMOOTHING_S, value_parser = non_negative_number)]
    pub bank_smoothing: f64,
}

impl FrameArgs {
    /// The engine's options.
    pub(crate) fn options(&self) -> FrameOptions {
        FrameOptions {
            world_up: self.world_up.vector(),
            bank: BankOptions {
                speed: self.speed,
                gravity: self.gravity,
                max_roll: self.max_roll.to_radians(),
                smoothing: self.bank_smoothing,
            },
        }
    }
}

/// Arguments of `sample`.
#[derive(Debug, Args)]
pub(crate) struct SampleArgs {
    #[command(flatten)]
    pub path: PathArgs,
    /// Samples per segment at t = k/N, k = 0..N-1, plus t = 1 of the last segment.
    #[arg(long, value_name = "N", group = "rows", value_parser = clap::value_parser!(u32).range(1..=10_000_000))]
    pub per_segment: Option<u32>,
    /// N samples equally spaced in arc length from start to end.
    #[arg(long, value_name = "N", group = "rows", value_parser = clap::value_parser!(u32).range(1..=100_000_000))]
    pub count: Option<u32>,
    /// One sample every L units of arc length from the start.
    #[arg(long, value_name = "L", group = "rows", value_parser = positive_number)]
    pub arc_step: Option<f64>,
    /// Samples at these global parameters u, in the order given (repeats allowed), each in
    /// [0, segments].
    #[arg(long, value_name = "U[,U...]", group = "rows", value_delimiter = ',', value_parser = number_arg, allow_hyphen_values = true)]
    pub at: Vec<f64>,
    /// Orientation method.
    #[arg(long, value_name = "M", default_value = "rmf", value_parser = method_names())]
    pub method: Method,
    /// The form of the rotation's columns (see below).
    #[arg(long, value_name = "FORM", default_value = "quat", value_parser = rotation_form_names())]
    pub rotation: RotationForm,
    #[command(flatten)]
    pub axes: AxesArgs,
    #[command(flatten)]
    pub train: TrainArgs,
    #[command(flatten)]
    pub orientation: FrameArgs,
    /// Output format.
    #[arg(long, value_enum, default_value_t = SampleFormat::Csv)]
    pub format: SampleFormat,
    #[command(flatten)]
    pub out: TextOutArgs,
}

/// Formats of `sample`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum SampleFormat {
    /// Comma-separated, with a header row.
    Csv,
    /// One JSON object with a `samples` array.
    Json,
}

/// Arguments of `compare`.
#[derive(Debug, Args)]
pub(crate) struct CompareArgs {
    #[command(flatten)]
    pub path: PathArgs,
    /// Samples per segment of the twist, the nose error and A against B (not of the flips,
    /// speeds and totals, which are found whatever the sampling).
    #[arg(long, value_name = "N", default_value_t = pathfollow_core::path::DEFAULT_SAMPLES_PER_SEGMENT as u32, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub per_segment: u32,
    /// The twist against rmf, in degrees, that makes a flip where the frame turns by it
    /// within a window (--flip-window).
    #[arg(long, value_name = "DEG", default_value_t = pathfollow_core::flips::DEFAULT_FLIP_THRESHOLD_DEG, value_parser = angle_0_180)]
    pub flip_threshold: f64,
    /// The window of a flip, a fraction of the path's length (at most a tenth of a mean
    /// segment): a turn of --flip-threshold within it is a flip.
    #[arg(long, value_name = "FRACTION", default_value_t = pathfollow_core::flips::DEFAULT_FLIP_WINDOW, value_parser = fraction)]
    pub flip_window: f64,
    /// Instead of the metrics: take each method's orientation at K keys a segment,
    /// interpolate between them four ways (Euler angles, nlerp, slerp, squad) and report
    /// each way's error against the exact frames.
    #[arg(long, value_name = "K", value_parser = clap::value_parser!(u32).range(1..=10_000))]
    pub keys: Option<u32>,
    /// Instead of the metrics: what the edit from OLD_FILE (the path before) to --path did
    /// to each method: where its frames changed, a tail rolled by one angle or turned
    /// over, the whole path changed, flips born and gone (--closed and --no-tilt apply to
    /// both).
    #[arg(long, value_name = "OLD_FILE", conflicts_with = "keys")]
    pub against: Option<PathBuf>,
    /// The Euler sequence that --keys interpolates, as SciPy writes it (YXZ: yaw, pitch,
    /// roll).
    #[arg(long, value_name = "SEQ", default_value = "YXZ", value_parser = parse_euler_sequence, requires = "keys")]
    pub euler: EulerSequence,
    #[command(flatten)]
    pub orientation: FrameArgs,
    /// Output format.
    #[arg(long, value_enum, default_value_t = CompareFormat::Table)]
    pub format: CompareFormat,
    #[command(flatten)]
    pub out: TextOutArgs,
}

/// Arguments of `points`.
#[derive(Debug, Args)]
#[group(id = "points_in", required = true, multiple = false)]
pub(crate) struct PointsArgs {
    /// A file of points the curve passes through (as `--path` files are written; `-`:
    /// standard input): write the control points of that curve.
    #[arg(long, value_name = "FILE", group = "points_in")]
    pub through: Option<PathBuf>,
    /// A file of control points: write the points its curve passes through at u = 0, 1,
    /// 2, ... (the reverse of --through).
    #[arg(long = "to-through", value_name = "FILE", group = "points_in")]
    pub to_through: Option<PathBuf>,
    /// The path is a closed loop.
    #[arg(long)]
    pub closed: bool,
    #[command(flatten)]
    pub out: TextOutArgs,
}

/// Arguments of `tilt`.
#[derive(Debug, Args)]
pub(crate) struct TiltArgs {
    #[command(flatten)]
    pub path: PathArgs,
    /// The method whose roll rmf with the written tilt follows.
    #[arg(long, value_name = "M", value_parser = method_names())]
    pub like: Method,
    #[command(flatten)]
    pub orientation: FrameArgs,
    #[command(flatten)]
    pub out: TextOutArgs,
}

/// Formats of `compare`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum CompareFormat {
    /// A readable table.
    Table,
    /// JSON.
    Json,
    /// One CSV row per method.
    Csv,
}

/// Arguments of `export`.
#[derive(Debug, Args)]
pub(crate) struct ExportArgs {
    #[command(flatten)]
    pub path: PathArgs,
    #[command(flatten)]
    pub model: ModelArgs,
    /// Orientation method of the animation (with --all-methods: the one the model rests in).
    #[arg(long, value_name = "M", default_value = "rmf", value_parser = method_names())]
    pub method: Method,
    /// Add one animation clip per orientation method, named after it.
    #[arg(long)]
    pub all_methods: bool,
    #[command(flatten)]
    pub axes: AxesArgs,
    /// Length of the animation, seconds.
    #[arg(long, value_name = "S", default_value_t = defaults::EXPORT_DURATION_S, value_parser = duration)]
    pub duration: f64,
    /// Keys per second.
    #[arg(long, value_name = "F", default_value_t = defaults::EXPORT_FPS, value_parser = fps)]
    pub fps: f64,
    /// param: every segment takes the same time (even steps of u); speed: constant speed.
    #[arg(long, value_name = "T", default_value = "speed", value_parser = timing_names())]
    pub timing: Timing,
    /// Place keys for this error instead of every 1/fps: the fewest keys of the 1/fps grid
    /// with which glTF's interpolation stays within A degrees of the exact orientation.
    #[arg(long, value_name = "A", value_parser = tolerance_deg, allow_hyphen_values = true)]
    pub tolerance_deg: Option<f64>,
    /// With --tolerance-deg: the largest distance from the exact position, path units
    /// [default: 1e-4 of the path's diagonal].
    #[arg(long, value_name = "D", value_parser = positive_number, requires = "tolerance_deg", allow_hyphen_values = true)]
    pub tolerance_length: Option<f64>,
    /// With --tolerance-deg: CUBICSPLINE keys (tangents from the exact motion) for each
    /// channel where they make it smaller.
    #[arg(long, requires = "tolerance_deg")]
    pub cubic: bool,
    /// Add the curve and its tangent segments as lines.
    #[arg(long)]
    pub with_path: bool,
    /// With --with-path: colour the curve (vertex colours) by a measure, as `render
    /// --curve-colour` does.
    #[arg(long = "curve-colour", visible_alias = "curve-color", value_name = "C", default_value = "none", value_parser = curve_color_names(), requires = "with_path")]
    pub curve_color: CurveColor,
    /// With --with-path: add the ribbon of the (first) method's frames as a mesh, its up side
    /// light and its underside dark.
    #[arg(long, requires = "with_path")]
    pub ribbon: bool,
    /// The ribbon's width, path units [default: half the model's size].
    #[arg(long, value_name = "W", value_parser = positive_number, requires = "ribbon")]
    pub ribbon_width: Option<f64>,
    /// Model size as a fraction of the diagonal of the path's bounding box.
    #[arg(long, value_name = "F", default_value_t = pathfollow_core::mesh::DEFAULT_MODEL_SIZE, value_parser = positive_number, conflicts_with = "keep_model_size")]
    pub model_size: f64,
    /// Keep the model's own coordinates (no centring, no scaling).
    #[arg(long)]
    pub keep_model_size: bool,
    #[command(flatten)]
    pub camera: CameraArgs,
    #[command(flatten)]
    pub train: TrainArgs,
    #[command(flatten)]
    pub orientation: FrameArgs,
    /// The file to write: .glb (one binary file) or .gltf (JSON, buffer embedded).
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
}

/// `--camera` and `--fov`, for the commands that show or export a camera.
#[derive(Debug, Args, Clone, Default, PartialEq)]
pub(crate) struct CameraArgs {
    /// The camera: `chase[:BEHIND[:ABOVE]]` behind and above the object in its frame (model
    /// sizes; default 3 and 1); `seat[:ABOVE]` at the object looking along its nose, rolled
    /// with it (default 0.1 above); `path:FILE[:LOOK]` on a second control-point file at the
    /// same timing, turned by the method on it, or looking at the object (LOOK = `object`) or
    /// at the point S ahead of it (`ahead:S`, path units); `fixed:X,Y,Z` standing there,
    /// keeping the object at the centre. Each compare view's camera uses its method.
    #[arg(long, value_name = "CAMERA", value_parser = parse_camera)]
    pub camera: Option<CameraSpec>,
    /// The camera's vertical field of view, degrees.
    #[arg(long, value_name = "DEG", default_value_t = defaults::CAMERA_FOV_DEG, value_parser = field_of_view, requires = "camera")]
    pub fov: f64,
}

/// `--objects` and `--spacing`: a train of copies of the model on the path.
#[derive(Debug, Args, Clone, Default, PartialEq)]
pub(crate) struct TrainArgs {
    /// N copies of the model follow the path one --spacing apart along the arc, each at its
    /// own u and turned by the method there (on a closed path they wrap round; on an open one
    /// a car comes on once its place is on the path).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=10_000))]
    pub objects: Option<u32>,
    /// The arc length between the cars of --objects, path units [default: the model's
    /// length plus a tenth].
    #[arg(long, value_name = "D", value_parser = positive_number, allow_hyphen_values = true, requires = "objects")]
    pub spacing: Option<f64>,
}

/// Arguments of `view`.
#[derive(Debug, Args)]
pub(crate) struct ViewArgs {
    #[command(flatten)]
    pub path: PathArgs,
    #[command(flatten)]
    pub model: ModelArgs,
    /// Close the window after this many seconds.
    #[arg(long, value_name = "SECONDS", value_parser = positive_number)]
    pub quit_after: Option<f64>,
    /// Start with antialiasing off (faster on software rasterizers such as llvmpipe).
    #[arg(long)]
    pub no_antialiasing: bool,
    /// The orientation method to start with.
    #[arg(long, value_name = "M", default_value = "rmf", value_parser = method_names())]
    pub method: Method,
    /// Start in compare mode (every method at once).
    #[arg(long)]
    pub compare: bool,
    /// Start with the chase camera.
    #[arg(long)]
    pub chase: bool,
    /// Start paused with the object at this global parameter.
    #[arg(long, value_name = "U", value_parser = number_arg)]
    pub at: Option<f64>,
    /// Start with the curve coloured by a measure (see `render --help`).
    #[arg(long = "curve-colour", visible_alias = "curve-color", value_name = "C", default_value = "none", value_parser = curve_color_names())]
    pub curve_color: CurveColor,
    /// Start with the ribbon: a band along the curve across each view's frames.
    #[arg(long)]
    pub ribbon: bool,
    /// Start in edit mode: drag the control points, insert, delete, tilt, undo, save
    /// (Tab turns it on and off; see the README's controls).
    #[arg(long)]
    pub edit: bool,
    /// Start with the object at interpolated keys, K a segment, the exact frame as a ghost
    /// (see `compare --keys`).
    #[arg(long, value_name = "K", value_parser = clap::value_parser!(u32).range(1..=16))]
    pub keys: Option<u32>,
    /// With --keys: how to interpolate, euler, nlerp, slerp or squad.
    #[arg(long, value_name = "WAY", default_value = "slerp", value_parser = way_names(), requires = "keys")]
    pub way: Interpolation,
    #[command(flatten)]
    pub camera: CameraArgs,
    #[command(flatten)]
    pub train: TrainArgs,
    /// With --quit-after: save a PNG of the window to this file before closing.
    #[arg(long, value_name = "FILE", requires = "quit_after")]
    pub screenshot: Option<PathBuf>,
}

/// Arguments of `render`.
#[derive(Debug, Args)]
pub(crate) struct RenderArgs {
    #[command(flatten)]
    pub path: PathArgs,
    #[command(flatten)]
    pub model: ModelArgs,
    /// Orientation method.
    #[arg(long, value_name = "M", default_value = "rmf", value_parser = method_names(), conflicts_with = "compare")]
    pub method: Method,
    /// One view per method side by side (of --methods), each labelled in its colour
    /// (axis-angle red, frenet yellow, rmf green, world-up blue, banked violet).
    #[arg(long, conflicts_with = "overlay")]
    pub compare: bool,
    /// One view with a ghost copy of the model per method (of --methods), in the method
    /// colours.
    #[arg(long, conflicts_with = "method")]
    pub overlay: bool,
    /// The methods of --compare and --overlay, in order [default: all five].
    #[arg(long, value_name = "M,M...", value_delimiter = ',', value_parser = method_names())]
    pub methods: Option<Vec<Method>>,
    /// Colour the curve by where the methods part (twist and step: each view's own method;
    /// danger: how near it is to breaking), with a colour bar, and the flips marked with
    /// their u.
    #[arg(long = "curve-colour", visible_alias = "curve-color", value_name = "C", default_value = "none", value_parser = curve_color_names())]
    pub curve_color: CurveColor,
    #[command(flatten)]
    pub axes: AxesArgs,
    /// The global parameter of a single picture [default: the middle of the path].
    #[arg(long, value_name = "U", value_parser = number_arg)]
    pub at: Option<f64>,
    /// Pictures of an animation (GIF or sequence) [default: duration x fps].
    #[arg(long = "frames", value_name = "N", value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub pictures: Option<u32>,
    /// Length of an animation, seconds.
    #[arg(long, value_name = "S", default_value_t = defaults::RENDER_DURATION_S, value_parser = duration)]
    pub duration: f64,
    /// Pictures a second of an animation.
    #[arg(long, value_name = "F", default_value_t = defaults::RENDER_FPS, value_parser = fps)]
    pub fps: f64,
    /// param: every segment takes the same time; speed: constant speed along the arc.
    #[arg(long, value_name = "T", default_value = "speed", value_parser = timing_names())]
    pub timing: Timing,
    /// Picture size, WIDTHxHEIGHT pixels.
    #[arg(long, value_name = "WxH", default_value = defaults::RENDER_SIZE, value_parser = parse_size)]
    pub size: (u32, u32),
    /// Direction from the scene's centre to the camera, X,Y,Z; the camera frames the whole
    /// path and the object from there.
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_vector, allow_hyphen_values = true)]
    pub view: Option<[f64; 3]>,
    /// Draw the ribbon: a band along the curve whose width lies along each view's
    /// method's side axis (the frame's +X), light on its up side and dark beneath, so that
    /// the frame's turning shows along the whole path.
    #[arg(long)]
    pub ribbon: bool,
    /// The ribbon's width, path units [default: half the model's size].
    #[arg(long, value_name = "W", value_parser = positive_number, requires = "ribbon")]
    pub ribbon_width: Option<f64>,
    /// Tangent segments per curve segment (0: none).
    #[arg(long, value_name = "N", default_value_t = pathfollow_core::path::DEFAULT_TANGENTS_PER_SEGMENT)]
    pub tangents: usize,
    /// Length of the tangent segments as a multiple of p' (the assignment's factor).
    #[arg(long, value_name = "K", default_value_t = pathfollow_core::path::DEFAULT_TANGENT_SCALE, value_parser = positive_number)]
    pub tangent_scale: f64,
    /// Leave out the control polygon.
    #[arg(long)]
    pub no_control_polygon: bool,
    /// Draw every control point, control polygon vertex and tangent segment, also where
    /// they stand closer than a few pixels (by default those are thinned out).
    #[arg(long)]
    pub every_line: bool,
    /// Leave out the ground grid and world axes.
    #[arg(long)]
    pub no_grid: bool,
    /// Model size as a fraction of the diagonal of the path's bounding box.
    #[arg(long, value_name = "F", default_value_t = pathfollow_core::mesh::DEFAULT_MODEL_SIZE, value_parser = positive_number)]
    pub model_size: f64,
    #[command(flatten)]
    pub camera: CameraArgs,
    #[command(flatten)]
    pub train: TrainArgs,
    #[command(flatten)]
    pub orientation: FrameArgs,
    /// The file to write: .png, NAME%04d.png, .gif or .mp4.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
}

/// Arguments of `info`.
#[derive(Debug, Args)]
pub(crate) struct InfoArgs {
    #[command(flatten)]
    pub path: PathArgs,
    /// Describe this model (OBJ, STL or glTF; `-`: standard input) instead of a path.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["path", "closed"])]
    pub model: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = InfoFormat::Text)]
    pub format: InfoFormat,
    #[command(flatten)]
    pub out: TextOutArgs,
}

/// Formats of `info`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum InfoFormat {
    /// Readable text.
    Text,
    /// JSON.
    Json,
}

/// A value parser of a closed set of names, made from the code's own lists: `parse` reads
/// a value, and clap lists `values` (each with what it is, where that helps) in the help.
#[derive(Clone)]
struct Named<T> {
    values: Vec<PossibleValue>,
    parse: fn(&str) -> Result<T, String>,
}

impl<T: Clone + Send + Sync + 'static> TypedValueParser for Named<T> {
    type Value = T;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &std::ffi::OsStr,
    ) -> Result<T, clap::Error> {
        self.parse.parse_ref(cmd, arg, value)
    }

    fn possible_values(&self) -> Option<Box<dyn Iterator<Item = PossibleValue> + '_>> {
        Some(Box::new(self.values.iter().cloned()))
    }
}

/// `--method`'s values: every method, with the assignment's letters for A and B.
fn method_names() -> Named<Method> {
    Named {
        values: Method::ALL
            .into_iter()
            .map(|m| {
                let value = PossibleValue::new(m.name());
                match m {
                    Method::AxisAngle => value.help("or A: the assignment's method A (1.4)"),
                    Method::Frenet => value.help("or B: the assignment's method B (1.6)"),
                    _ => value,
                }
            })
            .collect(),
        parse: parse_method,
    }
}

/// `--curve-colour`'s values: none, or a measure.
fn curve_color_names() -> Named<CurveColor> {
    Named {
        values: std::iter::once(PossibleValue::new("none"))
            .chain(Measure::ALL.map(|m| PossibleValue::new(m.name()).help(m.description())))
            .collect(),
        parse: parse_curve_color,
    }
}

/// `--forward`'s, `--up`'s and `--world-up`'s values: the six signed axes (a bare `X` is
/// `+X`, either case).
fn axis_names() -> Named<SignedAxis> {
    Named {
        values: SignedAxis::ALL.map(|a| PossibleValue::new(a.name())).into(),
        parse: |s| s.parse(),
    }
}

/// `--way`'s values: the ways of interpolating keys.
fn way_names() -> Named<Interpolation> {
    Named {
        values: Interpolation::ALL
            .map(|w| PossibleValue::new(w.name()))
            .into(),
        parse: parse_interpolation,
    }
}

/// `--timing`'s values.
fn timing_names() -> Named<Timing> {
    Named {
        values: Timing::ALL.map(|t| PossibleValue::new(t.name())).into(),
        parse: parse_timing,
    }
}

/// `--rotation`'s values: the forms, `euler:SEQ` for any sequence.
fn rotation_form_names() -> Named<RotationForm> {
    Named {
        values: RotationForm::NAMES
            .iter()
            .map(|&name| PossibleValue::new(name))
            .collect(),
        parse: parse_rotation_form,
    }
}

/// What `--curve-colour` asks for: a measure, or none.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct CurveColor(pub(crate) Option<Measure>);

fn parse_curve_color(s: &str) -> Result<CurveColor, String> {
    if s == "none" {
        return Ok(CurveColor(None));
    }
    s.parse().map(|m| CurveColor(Some(m))).map_err(|_| {
        let names: Vec<_> = Measure::ALL.iter().map(|m| m.name()).collect();
        format!("expected none or one of {}, found {s:?}", names.join(", "))
    })
}

fn parse_method(s: &str) -> Result<Method, String> {
    s.parse()
}

fn parse_interpolation(s: &str) -> Result<Interpolation, String> {
    Interpolation::ALL
        .into_iter()
        .find(|w| w.name() == s)
        .ok_or_else(|| format!("expected euler, nlerp, slerp or squad, found {s:?}"))
}

fn parse_euler_sequence(s: &str) -> Result<EulerSequence, String> {
    s.parse()
        .map_err(|e: pathfollow_core::forms::BadSequence| e.to_string())
}

fn parse_rotation_form(s: &str) -> Result<RotationForm, String> {
    s.parse()
        .map_err(|e: pathfollow_core::forms::BadForm| e.to_string())
}

fn number_arg(s: &str) -> Result<f64, String> {
    number(s)
}

fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let err = || format!("expected WIDTHxHEIGHT such as 640x480, found {s:?}");
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(err)?;
    let (w, h): (u32, u32) = (
        w.trim().parse().map_err(|_| err())?,
        h.trim().parse().map_err(|_| err())?,
    );
    if (1..=8192).contains(&w) && (1..=8192).contains(&h) {
        Ok((w, h))
    } else {
        Err(format!("expected 1 to 8192 pixels a side, found {s:?}"))
    }
}

fn parse_vector(s: &str) -> Result<[f64; 3], String> {
    let parts: Vec<&str> = s.split(',').collect();
    if parts.len() != 3 {
        return Err(format!("expected three numbers X,Y,Z, found {s:?}"));
    }
    let mut v = [0.0; 3];
    for (slot, p) in v.iter_mut().zip(parts) {
        *slot = number(p)?;
    }
    if v == [0.0; 3] {
        return Err("expected a direction, found the zero vector".into());
    }
    Ok(v)
}

fn parse_timing(s: &str) -> Result<Timing, String> {
    s.parse()
}

fn duration(s: &str) -> Result<f64, String> {
    let v = positive_number(s)?;
    if v <= 3600.0 {
        Ok(v)
    } else {
        Err(format!("expected at most 3600 seconds, found {s:?}"))
    }
}

fn fps(s: &str) -> Result<f64, String> {
    let v = positive_number(s)?;
    if v <= 240.0 {
        Ok(v)
    } else {
        Err(format!("expected at most 240 keys a second, found {s:?}"))
    }
}

fn number(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("expected a number, found {s:?}"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("expected a finite number, found {s:?}"))
    }
}

/// `--camera`'s value ([`CameraSpec`]'s names).
fn parse_camera(s: &str) -> Result<CameraSpec, String> {
    s.parse()
}

/// A field of view in degrees, above 0 and below 180.
fn field_of_view(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    if v > 0.0 && v < 180.0 {
        Ok(v)
    } else {
        Err(format!(
            "expected degrees above 0 and below 180, found {s:?}"
        ))
    }
}

fn positive_number(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(format!("expected a number greater than 0, found {s:?}"))
    }
}

fn fraction(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    if v > 0.0 && v <= 1.0 {
        Ok(v)
    } else {
        Err(format!(
            "expected a fraction greater than 0 and at most 1, found {s:?}"
        ))
    }
}

fn tolerance_deg(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    let least = pathfollow_export::keying::LEAST_TOLERANCE_DEG;
    if (least..=180.0).contains(&v) {
        Ok(v)
    } else {
        Err(format!(
            "expected an angle from {least} to 180 degrees (the file's f32 rotations hold about 1e-5 degrees), found {s:?}"
        ))
    }
}

fn non_negative_number(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    if v >= 0.0 {
        Ok(v)
    } else {
        Err(format!("expected a number of at least 0, found {s:?}"))
    }
}

fn angle_0_90(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    if (0.0..=90.0).contains(&v) {
        Ok(v)
    } else {
        Err(format!(
            "expected an angle from 0 to 90 degrees, found {s:?}"
        ))
    }
}

fn angle_0_180(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    if v > 0.0 && v <= 180.0 {
        Ok(v)
    } else {
        Err(format!(
            "expected an angle above 0 and at most 180 degrees, found {s:?}"
        ))
    }
}
