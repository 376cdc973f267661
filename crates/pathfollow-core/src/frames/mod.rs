//! Orientation along the path: five ways to turn the model so that its nose follows the
//! tangent.
//!
//! The conventions every part of pathfollow shares (right-handed coordinates, the model's
//! nose `+Z` and up `+Y`, an orientation as the rotation that takes that pose to the world,
//! quaternions `(x, y, z, w)` as in glTF) are written once, in the vocabulary every method
//! speaks: [`Frame`], [`Orientation`], [`FrameOptions`].
//!
//! # Methods
//!
//! | [`Method`] | idea | source |
//! |---|---|---|
//! | `axis-angle` | shortest rotation of the nose onto the tangent | the assignment's 1.4 |
//! | `frenet` | up along the binormal `p' × p''` | the assignment's 1.6 (DCM) |
//! | `rmf` | rotation-minimizing frame by double reflection | [Wang, Jüttler, Zheng, Liu 2008](https://doi.org/10.1145/1330511.1330513) |
//! | `world-up` | up as close to a fixed world axis as the tangent allows | cameras, vehicles |
//! | `banked` | `world-up` rolled into turns like an aircraft | coordinated turn, `tan φ = v²κ/g` |
//!
//! Every method keeps the nose exactly along the unit tangent. Methods that must choose an
//! up vector where theirs is undefined say so through [`Orientation::fallback`].
//!
//! Use an [`Orienter`] for one method on one path: the orientation at any `u`, the same
//! whichever `u` were asked before (what a method carries along the path is decided once,
//! on a grid), a [`Walk`] for long runs of queries in increasing `u`, and [`EveryMethod`]
//! for all of them on one path.
//!
//! # How it is made
//!
//! | file | what it holds |
//! |---|---|
//! | `vocabulary.rs` | `Frame`, `Orientation`, `FrameOptions`, `BankOptions`, `Setup` (what preparing starts from): a leaf |
//! | `method.rs` | [`Method`] and the one table of what is known of each method |
//! | `orienter.rs` | [`Orienter`], [`Walk`], [`EveryMethod`] |
//! | `axis_angle.rs`, `frenet.rs`, `rmf.rs` (+ `rmf_lanes.rs`), `world_up.rs`, `banked.rs` | one method each: its rule and its `prepare` |
//! | `propagation.rs` | what a method carries along the path, stored (`Table`) or walked |
//! | `stretches.rs` | a table made a stretch of segments at a time as far as queries reach |
//! | `grid.rs` | the knot grid that `frenet`, `world-up` and `banked` step by their rule |
//!
//! `axis-angle` is a closed-form function of the tangent at `u` and carries nothing. What
//! the others carry along the path is a `Propagation`: `rmf`'s transported frames on its
//! own grid, and for the others the knots of the shared grid stepped by the method's rule
//! (a `grid::Rule`: `world_up.rs`'s `prepare` is a method in seven lines). A
//! propagation is stored in a table made a stretch of segments at a time as far as
//! queries reach, or walked a short stretch at a time; both give the same bits.
//!
//! # A new method
//!
//! A new method is its file plus one line:
//!
//! 1. `frames/NAME.rs` with its rule (a `grid::Rule`, or a `Propagation` of its own), a
//!    `pub(super) fn prepare(setup: &Setup<'_>) -> Arc<dyn Prepared>` and a
//!    `pub(super) fn danger(near: &Near<'_>) -> f64` (how near the quantity that breaks it
//!    is to its limit, 0 to 1: [`Method::danger`]), with `mod NAME;` below;
//! 2. one line in the table of `method.rs`: its variant, its name on the command line, its
//!    module and what breaks it in a few words.
//!
//! The command line, compare, the viewer and the export then have it; its colour in
//! pictures follows its place in [`Method::ALL`] (`pathfollow-render`'s
//! `drawing::method_color`).

pub mod axis_angle;
mod banked;
mod frenet;
mod grid;
mod method;
mod orienter;
mod propagation;
mod rmf;
mod rmf_lanes;
mod stretches;
mod vocabulary;
mod world_up;

pub use frenet::{DEGENERATE_BINORMAL, binormal as frenet_binormal};
pub use method::Method;
pub use orienter::{EveryMethod, Orienter, Walk};
pub use vocabulary::{
    BankOptions, DEFAULT_GRAVITY, DEFAULT_MAX_ROLL_DEG, DEFAULT_SMOOTHING_S, Frame, FrameOptions,
    Orientation, any_perpendicular, tilted_rotation,
};
use vocabulary::{Near, Setup};
