//! What an edit of the control points does to each orientation method: the stretch of the
//! path where its frames changed, a tail that changed by one constant roll about the
//! tangent (rmf: transport keeps a roll difference constant), a tail turned over (world-up,
//! whose up changed sign), a whole path changed (banked, whose default speed comes from the
//! path's length), and the flips born and gone.
//!
//! A uniform cubic B-spline's control point `r_i` shapes only segments `i - 3 ..= i`, so the
//! curves before and after an edit of an open path agree on a head (the segments before the
//! first changed point's) and a tail (those after the last's, shifted by the points
//! inserted or deleted). The frames are compared there, at the same place of the same
//! curve; the segments between are the edited stretch, changed for every method.
//!
//! A path through points ([`crate::through`]) is different: moving one through point moves
//! every control point, by about `0.27^k` of the move `k` points away, so no head or tail
//! stays the same to the bit. [`Within`] says what counts as unchanged there (control points
//! that moved less than a length, frames that turned less than an angle), and the edited
//! stretch is where the control points moved more: the curve moved more than that length
//! nowhere else (each curve point is a weighted mean of four control points).
//!
//! ```
//! use glam::DVec3;
//! use pathfollow_core::{EveryMethod, FrameOptions, Method, Path, UniformCubicBSpline};
//! use pathfollow_core::influence::{Within, influence};
//!
//! let points: Vec<DVec3> = (0..8).map(|i| DVec3::new(i as f64, (i % 3) as f64, 0.3 * i as f64)).collect();
//! let before = Path::new(UniformCubicBSpline::new(points.clone(), false).unwrap());
//! let mut moved = points;
//! moved[0] += DVec3::new(0.0, 0.5, -0.4);
//! let after = Path::new(UniformCubicBSpline::new(moved, false).unwrap());
//! let options = FrameOptions::default();
//! let report = influence(&EveryMethod::new(&before, &options), &EveryMethod::new(&after, &options), 10, &Within::EXACT);
//! let rmf = report.method(Method::Rmf);
//! // point 0 shapes segment 1 only; past it rmf rolls by one angle
//! assert!(rmf.tail_roll_deg.is_some());
//! ```

use serde::Serialize;

use crate::flips::FlipOptions;
use crate::frames::{EveryMethod, Method, Orientation};
use crate::numerics::{rotation_angle_between, signed_angle_about, wrap_angle};

/// A flip's method and place `u` ([`crate::flips::Flip`] has the rest).
pub type FlipAt = (Method, f64);

/// Two flips of a method, before and after an edit, are one flip that moved where they
/// are within this of each other (in `u`, after mapping the path before onto the path
/// after).
pub const SAME_FLIP_U: f64 = 0.25;

/// Frames that differ by less than this (radians) are the same ([`Within::EXACT`]).
pub const SAME_RAD: f64 = 1e-9;

/// The part of a path's size by which its curve may move and count as unchanged after an
/// edit of its through points ([`Within::through`]).
pub const THROUGH_FRACTION: f64 = 1e-6;

/// What an edit report counts as unchanged.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Within {
    /// Control points that moved this far or less (path units), with tilts that changed
    /// by [`tilt_deg`](Self::tilt_deg) or less, are the same.
    pub distance: f64,
    /// Tilts that changed this much or less (degrees) are the same.
    pub tilt_deg: f64,
    /// Frames that differ by this rotation or less (radians) are the same.
    pub angle_rad: f64,
}

impl Within {
    /// Control points the same to the bit, frames to [`SAME_RAD`]: for edits of control
    /// points, which leave a head and a tail of the curve as they were.
    pub const EXACT: Within = Within {
        distance: 0.0,
        tilt_deg: 0.0,
        angle_rad: SAME_RAD,
    };

    /// For edits of through points on a path of `size` (its bounding box's largest
    /// extent): control points that moved [`THROUGH_FRACTION`] of the size or less, tilts
    /// that changed that fraction of 360° or less and frames that turned 100 times the
    /// fraction in radians or less are the same (a curve moved by a fraction of its size
    /// turns its tangent by about `fraction × size / segment length`, ten to a hundred
    /// times the fraction on the course's paths).
    #[must_use]
    pub fn through(size: f64) -> Within {
        let fraction = THROUGH_FRACTION;
        Within {
            distance: size * fraction,
            tilt_deg: 360.0 * fraction,
            angle_rad: (100.0 * fraction).max(SAME_RAD),
        }
    }
}

/// The segments an edit changed, from the control points before and after.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EditedStretch {
    /// The first changed segment (0-based): before it, the curves are the same.
    pub first_segment: usize,
    /// The end (exclusive) of the changed segments on the curve before.
    pub before_end: usize,
    /// The end (exclusive) of the changed segments on the curve after: after it, segment
    /// `k` is segment `k - after_end + before_end` of the curve before.
    pub after_end: usize,
    /// Whether the curves share a head, `u <= first_segment` (three unchanged points at
    /// the start at least).
    pub head: bool,
    /// Whether they share a tail, `u >= after_end` (three unchanged points at the end at
    /// least).
    pub tail: bool,
}

impl EditedStretch {
    /// The stretch an edit from `before` to `after` changed (their control points and
    /// tilts compared, the same where they differ by no more than `within`); `None` where
    /// they are the same curve. A closed curve, or one that was opened or closed, changed
    /// everywhere.
    #[must_use]
    pub fn between(
        before: &crate::Path,
        after: &crate::Path,
        within: &Within,
    ) -> Option<EditedStretch> {
        let (before_tilts, after_tilts) = (
            before.tilt().map(|t| t.degrees()),
            after.tilt().map(|t| t.degrees()),
        );
        let (before, after) = (before.curve(), after.curve());
        let (b, a) = (before.control_points(), after.control_points());
        // a path without tilts has a tilt of 0 at every point
        let tilt = |tilts: Option<&[f64]>, i: usize| tilts.map_or(0.0, |t| t[i]);
        let same = |i: usize, j: usize| {
            (b[i] == a[j] || b[i].distance(a[j]) <= within.distance)
                && (tilt(before_tilts, i) - tilt(after_tilts, j)).abs() <= within.tilt_deg
        };
        let whole = EditedStretch {
            first_segment: 0,
            before_end: before.segment_count(),
            after_end: after.segment_count(),
            head: false,
            tail: false,
        };
        if before.is_closed() || after.is_closed() {
            let unchanged = before.is_closed() == after.is_closed()
                && b.len() == a.len()
                && (0..b.len()).all(|i| same(i, i));
            return (!unchanged).then_some(whole);
        }
        let common = b.len().min(a.len());
        let prefix = (0..common).take_while(|&i| same(i, i)).count();
        if prefix == common && b.len() == a.len() {
            return None;
        }
        let suffix = (0..common - prefix)
            .take_while(|&k| same(b.len() - 1 - k, a.len() - 1 - k))
            .count();
        // r_i shapes segments i - 3 ..= i (0-based, n - 3 segments)
        let first = prefix.saturating_sub(3);
        let end = |n: usize| (n - suffix).min(n - 3).max(first);
        Some(EditedStretch {
            first_segment: first.min(before.segment_count()).min(after.segment_count()),
            before_end: end(b.len()),
            after_end: end(a.len()),
            // the start of segment j is shaped by r_j, r_j+1 and r_j+2 alone
            head: prefix >= 3,
            tail: suffix >= 3,
        })
    }

    /// The `u` on the curve before of `u` on the curve after, outside the edited stretch.
    #[must_use]
    pub fn before_u(&self, u_after: f64) -> Option<f64> {
        if self.head && u_after <= self.first_segment as f64 {
            Some(u_after)
        } else if self.tail && u_after >= self.after_end as f64 {
            Some(u_after - self.after_end as f64 + self.before_end as f64)
        } else {
            None
        }
    }

    /// The `u` on the curve before that `u_after` corresponds to: [`before_u`](Self::before_u)
    /// outside the edited stretch, and within it the same fraction of the stretch before (the
    /// same `u` where the edit only moved points).
    #[must_use]
    pub fn corresponding_u(&self, u_after: f64) -> f64 {
        self.before_u(u_after).unwrap_or_else(|| {
            let first = self.first_segment as f64;
            let (after, before) = (
                self.after_end as f64 - first,
                self.before_end as f64 - first,
            );
            if after > 0.0 {
                first + (u_after - first) * before / after
            } else {
                first
            }
        })
    }
}

/// What an edit did to one method.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MethodInfluence {
    /// The method.
    pub method: Method,
    /// Where its frames changed, `u` from and to on the path after (the edited stretch at
    /// least; a tail that only rolled by one angle is left out and given in
    /// `tail_roll_deg`); `None` where nothing changed.
    pub changed: Option<(f64, f64)>,
    /// Where the whole tail after the edited stretch changed by one roll about the tangent:
    /// that roll, degrees (positive right-handed about the nose).
    pub tail_roll_deg: Option<f64>,
    /// Where the tail turned over (a roll of 180° about the tangent), the `u` it starts at.
    pub tail_inverted_from: Option<f64>,
    /// Whether frames changed before the edited stretch too: the whole path changed.
    pub whole_path: bool,
    /// Flips the edit made, `u` on the path after.
    pub flips_born: Vec<f64>,
    /// Flips the edit removed, `u` on the path before.
    pub flips_gone: Vec<f64>,
}

impl MethodInfluence {
    /// The panel's sentence for it: `rmf: u 0.00-1.00 changed; tail rolled 23.4°`.
    #[must_use]
    pub fn sentence(&self) -> String {
        let name = self.method.name();
        let mut parts = Vec::new();
        if self.whole_path {
            parts.push(if self.method == Method::Banked {
                "whole path re-banked: speed from the path's length".to_owned()
            } else {
                "whole path changed".to_owned()
            });
        } else if let Some((from, to)) = self.changed {
            parts.push(format!("u {from:.2}-{to:.2} changed"));
        }
        if let Some(u) = self.tail_inverted_from {
            parts.push(format!("tail inverted from u {u:.2}"));
        } else if let Some(roll) = self.tail_roll_deg {
            parts.push(format!("tail rolled {roll:.1}°"));
        }
        for u in &self.flips_born {
            parts.push(format!("flip born at u {u:.2}"));
        }
        for u in &self.flips_gone {
            parts.push(format!("flip gone (was u {u:.2})"));
        }
        if parts.is_empty() {
            parts.push("unchanged".to_owned());
        }
        format!("{name}: {}", parts.join("; "))
    }
}

/// Every method's [`MethodInfluence`] ([`influence`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Influence {
    /// The edited stretch; `None` where the paths are the same curve.
    pub stretch: Option<EditedStretch>,
    /// Samples a segment compared.
    pub per_segment: usize,
    /// One per method, in the order of [`Method::ALL`].
    pub methods: Vec<MethodInfluence>,
}

impl Influence {
    /// The entry of `method`.
    ///
    /// # Panics
    ///
    /// Never: every method has one.
    #[must_use]
    pub fn method(&self, method: Method) -> &MethodInfluence {
        self.methods
            .iter()
            .find(|m| m.method == method)
            .expect("every method has an entry")
    }
}

/// Every method's flips on `methods`' path, as `compare` reports them ([`crate::flips`]
/// with the default threshold and window): method and `u`.
#[must_use]
pub fn flips(methods: &EveryMethod) -> Vec<FlipAt> {
    crate::flips::flips(methods, &FlipOptions::default())
        .into_iter()
        .map(|f| (f.method, f.at.u))
        .collect()
}

/// `method`'s flips born (`u` after) and gone (`u` before) from the flips `before` to the
/// flips `after` ([`flips`]) of an edit that changed `stretch`: a flip is the same where its
/// place corresponds ([`EditedStretch::corresponding_u`]) to within [`SAME_FLIP_U`] of one
/// before (a flip that moved a little is one that moved, in the edited stretch too).
#[must_use]
pub fn flips_diff(
    method: Method,
    (before, after): (&[FlipAt], &[FlipAt]),
    stretch: Option<EditedStretch>,
) -> (Vec<f64>, Vec<f64>) {
    let spacing = SAME_FLIP_U;
    let mapped = |u: f64| stretch.map_or(u, |s| s.corresponding_u(u));
    let of = |list: &[FlipAt]| -> Vec<f64> {
        list.iter()
            .filter(|&&(m, _)| m == method)
            .map(|&(_, u)| u)
            .collect()
    };
    let (before, after) = (of(before), of(after));
    let born = after
        .iter()
        .copied()
        .filter(|&u| !before.iter().any(|&ub| (mapped(u) - ub).abs() <= spacing))
        .collect();
    let gone = before
        .iter()
        .copied()
        .filter(|&ub| !after.iter().any(|&u| (mapped(u) - ub).abs() <= spacing))
        .collect();
    (born, gone)
}

/// What the edit from `before` to `after` did to each method, their frames compared at
/// `per_segment` samples a segment of the path after (the same where they are `within`),
/// and the flips born and gone ([`flips`], whatever the sampling).
#[must_use]
pub fn influence(
    before: &EveryMethod,
    after: &EveryMethod,
    per_segment: usize,
    within: &Within,
) -> Influence {
    let per_segment = per_segment.max(1);
    let (pb, pa) = (before.path(), after.path());
    let stretch = EditedStretch::between(pb, pa, within);
    let same_rad = within.angle_rad;
    let us = pa.curve().uniform_params(per_segment);
    let (flips_before, flips_after) = (flips(before), flips(after));
    let methods = Method::ALL
        .iter()
        .map(|&method| {
            let (ob, oa) = (before.get(method), after.get(method));
            let (born, gone) = flips_diff(method, (&flips_before, &flips_after), stretch);
            let Some(stretch) = stretch else {
                return MethodInfluence {
                    method,
                    changed: None,
                    tail_roll_deg: None,
                    tail_inverted_from: None,
                    whole_path: false,
                    flips_born: born,
                    flips_gone: gone,
                };
            };
            // the frames at the same places of the same curve, head and tail
            let mut head_changed = Vec::new();
            let mut tail: Vec<(f64, Orientation, Orientation)> = Vec::new();
            for &u in &us {
                let Some(ub) = stretch.before_u(u) else {
                    continue;
                };
                let (x, y) = (ob.at(ub), oa.at(u));
                if stretch.head && u <= stretch.first_segment as f64 {
                    if rotation_angle_between(x.rotation, y.rotation) > same_rad {
                        head_changed.push(u);
                    }
                } else {
                    tail.push((u, x, y));
                }
            }
            let rolls: Vec<(f64, f64, bool)> = tail
                .iter()
                .map(|(u, x, y)| {
                    let differs = rotation_angle_between(x.rotation, y.rotation) > same_rad;
                    let roll = signed_angle_about(x.frame.up, y.frame.up, y.frame.forward);
                    (*u, roll, differs)
                })
                .collect();
            let differing: Vec<&(f64, f64, bool)> = rolls.iter().filter(|r| r.2).collect();
            let noses_same = tail
                .iter()
                .all(|(_, x, y)| (x.frame.forward - y.frame.forward).length() < same_rad.max(1e-9));
            let one_roll = noses_same
                && !differing.is_empty()
                && differing.len() == rolls.len()
                && differing
                    .iter()
                    .all(|r| wrap_angle(r.1 - differing[0].1).abs() <= same_rad.max(1e-9));
            let inverted_from = noses_same
                .then(|| {
                    let first = rolls.iter().position(|r| r.2)?;
                    rolls[first..]
                        .iter()
                        .all(|r| (r.1.abs() - std::f64::consts::PI).abs() < 1e-6)
                        .then_some(rolls[first].0)
                })
                .flatten();
            let mut from = stretch.first_segment as f64;
            let mut to = stretch.after_end as f64;
            if let Some(&first) = head_changed.first() {
                from = from.min(first);
            }
            if !one_roll
                && inverted_from.is_none()
                && let Some(last) = differing.last()
            {
                to = to.max(last.0);
            }
            MethodInfluence {
                method,
                changed: Some((from, to)),
                tail_roll_deg: (one_roll && inverted_from.is_none())
                    .then(|| differing[0].1.to_degrees()),
                tail_inverted_from: inverted_from,
                whole_path: !head_changed.is_empty(),
                flips_born: born,
                flips_gone: gone,
            }
        })
        .collect();
    Influence {
        stretch,
        per_segment,
        methods,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    fn up_of(o: &Orientation) -> DVec3 {
        o.frame.up
    }
    use crate::frames::{BankOptions, FrameOptions};
    use crate::{Path, UniformCubicBSpline};

    /// An open path whose tangent never passes the vertical: a flat S in x-z with a gentle
    /// climb.
    fn points() -> Vec<DVec3> {
        (0..10)
            .map(|i| {
                let x = i as f64;
                DVec3::new(x, 0.2 * x, (0.9 * x).sin() * 2.0)
            })
            .collect()
    }

    fn everything(points: Vec<DVec3>, options: &FrameOptions) -> EveryMethod {
        let path = Path::new(UniformCubicBSpline::new(points, false).unwrap());
        EveryMethod::new(&path, options)
    }

    #[test]
    fn moving_point_0_rolls_only_rmfs_tail() {
        let options = FrameOptions {
            bank: BankOptions {
                speed: Some(3.0),
                ..BankOptions::default()
            },
            ..FrameOptions::default()
        };
        let before = everything(points(), &options);
        let mut moved = points();
        moved[0] += DVec3::new(-0.3, 0.4, 0.6);
        let after = everything(moved, &options);
        let report = influence(&before, &after, 16, &Within::EXACT);
        let stretch = report.stretch.unwrap();
        assert_eq!(
            (stretch.first_segment, stretch.before_end, stretch.after_end),
            (0, 1, 1)
        );
        for method in [Method::AxisAngle, Method::Frenet, Method::WorldUp] {
            let m = report.method(method);
            assert_eq!(m.changed, Some((0.0, 1.0)), "{m:?}");
            assert!(m.tail_roll_deg.is_none() && !m.whole_path, "{m:?}");
        }
        // banked changes past the edit by its smoothing window only
        let banked = report.method(Method::Banked);
        let (_, to) = banked.changed.unwrap();
        assert!(to < 4.0 && !banked.whole_path, "{banked:?}");
        // rmf: one roll past segment 1, measured independently here
        let rmf = report.method(Method::Rmf);
        let roll = rmf.tail_roll_deg.expect("rmf's tail rolls");
        let (ob, oa) = (before.get(Method::Rmf), after.get(Method::Rmf));
        for k in 0..=40 {
            let u = 1.0 + 6.0 * k as f64 / 40.0;
            let (x, y) = (ob.at(u), oa.at(u));
            let r = signed_angle_about(up_of(&x), up_of(&y), y.frame.forward);
            assert!(
                (r.to_degrees() - roll).abs() < 1e-9_f64.to_degrees(),
                "u {u}: {r} against {roll}"
            );
        }
        assert!(roll.abs() > 0.1, "{roll}");
        assert!(rmf.sentence().contains("tail rolled"), "{}", rmf.sentence());
    }

    #[test]
    fn an_edit_through_the_vertical_inverts_world_ups_tail() {
        // a loop up and over: +x, then up, then -x; before, its rising side leans out in z
        // (the tangent passes the vertical at a distance), after the edit it is flat (the
        // tangent passes straight up, where world-up's up turns over)
        let flat = [
            [0.0, 0.0, 0.0],
            [3.0, 0.0, 0.0],
            [6.0, 0.0, 0.0],
            [8.0, 3.0, 0.0],
            [8.0, 6.0, 0.0],
            [6.0, 9.0, 0.0],
            [3.0, 9.0, 0.0],
            [0.0, 9.0, 0.0],
            [-3.0, 9.0, 0.0],
        ];
        let mut leaning: Vec<DVec3> = flat.iter().map(|&p| DVec3::from_array(p)).collect();
        leaning[3].z = 5.0;
        leaning[4].z = 1.0;
        let options = FrameOptions::default();
        let before = everything(leaning, &options);
        let after = everything(
            flat.iter().map(|&p| DVec3::from_array(p)).collect(),
            &options,
        );
        let report = influence(&before, &after, 32, &Within::EXACT);
        let world_up = report.method(Method::WorldUp);
        assert!(world_up.tail_inverted_from.is_some(), "{world_up:?}");
        assert!(
            world_up.sentence().contains("tail inverted"),
            "{}",
            world_up.sentence()
        );
        // the same curve is no change at all
        let same = influence(&before, &before, 8, &Within::EXACT);
        assert!(same.stretch.is_none());
        assert!(same.methods.iter().all(|m| m.changed.is_none()));
    }

    #[test]
    fn inserted_points_shift_the_tail() {
        let b = UniformCubicBSpline::new(points(), false).unwrap();
        let mut p = points();
        p.insert(5, DVec3::new(4.5, 1.0, 0.0));
        let a = UniformCubicBSpline::new(p, false).unwrap();
        let s = EditedStretch::between(&Path::new(b), &Path::new(a), &Within::EXACT).unwrap();
        assert_eq!((s.first_segment, s.before_end, s.after_end), (2, 5, 6));
        assert_eq!(s.before_u(7.5), Some(6.5));
        assert_eq!(s.before_u(1.0), Some(1.0));
        assert_eq!(s.before_u(4.0), None);
    }

    #[test]
    fn a_moved_through_point_changes_a_stretch_within_the_tolerance() {
        use crate::through::{Ends, control_points_through};
        let through: Vec<DVec3> = (0..40)
            .map(|i| {
                let t = f64::from(i);
                DVec3::new(t, (0.7 * t).sin() * 3.0, 0.1 * t)
            })
            .collect();
        let path = |points: &[DVec3]| {
            let control = control_points_through(points, false, Ends::Natural).unwrap();
            Path::new(UniformCubicBSpline::new(control, false).unwrap())
        };
        let before = path(&through);
        let mut moved = through.clone();
        moved[20] += DVec3::new(0.0, 1.0, 0.5);
        let after = path(&moved);
        let (lo, hi) = before.curve().bounding_box();
        let size = (hi - lo).max_element();
        let within = Within::through(size);
        let s = EditedStretch::between(&before, &after, &within).unwrap();
        // the move falls off by 2 - sqrt(3) a point: below 1e-6 of the size within about
        // a dozen points either side
        assert!(s.head && s.tail, "{s:?}");
        assert!(s.first_segment >= 5 && s.after_end <= 35, "{s:?}");
        assert!(s.first_segment <= 19 && s.after_end >= 21, "{s:?}");
        // outside it the curve moved less than the tolerance
        for k in 0..=400 {
            let u = f64::from(k) * 39.0 / 400.0;
            if u <= s.first_segment as f64 || u >= s.after_end as f64 {
                let d = before.position(u).distance(after.position(u));
                assert!(d <= within.distance, "u {u}: {d:e}");
            }
        }
        // to the bit, every control point moved
        let exact = EditedStretch::between(&before, &after, &Within::EXACT).unwrap();
        assert!(exact.first_segment < s.first_segment, "{exact:?}");
        let options = FrameOptions::default();
        let report = influence(
            &EveryMethod::new(&before, &options),
            &EveryMethod::new(&after, &options),
            8,
            &within,
        );
        // the methods that follow the tangent (and rmf, which transports along it) keep
        // their frames before the stretch; frenet's normal may turn more than the tolerance
        // near an inflection however little the curve moved there
        for method in [Method::AxisAngle, Method::Rmf, Method::WorldUp] {
            let m = report.method(method);
            assert!(!m.whole_path, "{}", m.sentence());
            let (from, _) = m.changed.unwrap();
            assert!(from >= s.first_segment as f64 - 1e-9, "{}", m.sentence());
        }
    }
}
