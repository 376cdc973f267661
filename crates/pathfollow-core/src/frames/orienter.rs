//! [`Orienter`]: one method prepared on one path, answering the orientation at any `u`;
//! [`Walk`], its queries in batches of increasing `u`; [`EveryMethod`], one orienter per
//! method on one path.

use std::sync::Arc;

use glam::DQuat;

use super::Method;
use super::propagation::{Prepared, Walker};
use super::vocabulary::{FrameOptions, Orientation, Setup, tilted_rotation};
use crate::path::Path;

/// One method prepared on one path: the orientation at any `u`.
///
/// The orientation at `u` is a function of the path, the method, its options and `u`
/// alone: the same to the last bit whether a caller walks from 0 in any steps, jumps
/// straight to `u`, or goes backwards. `axis-angle` is a closed-form function of the
/// tangent at `u`. What the other methods carry along the path (`rmf`'s
/// transported up, `frenet`'s up across straight stretches and inflections, `world-up`'s
/// sign over the top of a loop, every method's quaternion sign) is decided on a grid of the
/// path made from the start as far as queries reach (`banked`, whose bank profile smooths
/// along the whole path, and `rmf` on a closed loop, for its closing twist, make it whole
/// here); the frame at `u` is one step from the grid point before it. The grid costs time
/// and memory linear in the length of path it covers; a query is `O(1)` plus a short
/// search inside one cell.
///
/// An `Orienter` holds a [`Path`] and its prepared method behind shared handles: it is
/// cheap to clone (clones share the grid made so far), borrows nothing, and is never
/// changed by a query.
#[derive(Debug, Clone)]
pub struct Orienter {
    path: Path,
    method: Method,
    /// The options it was made with.
    options: FrameOptions,
    prepared: Arc<dyn Prepared>,
}

impl Orienter {
    /// For `rmf` on a closed path, the leftover twist of the raw transport around the loop
    /// (its holonomy: how far the frame carried once round comes back rolled about the
    /// tangent), radians, which the frames spread linearly in arc length so that the loop
    /// closes; `None` on an open path and for the other methods.
    #[must_use]
    pub fn closing_twist(&self) -> Option<f64> {
        if !self.path.curve().is_closed() {
            return None;
        }
        self.prepared.closing_twist()
    }

    /// Prepares `method` on `path`: for `banked`, and `rmf` on a closed path, this makes
    /// the grid of what the method carries along the whole path; for the others the grid is
    /// made as queries reach along the path.
    ///
    /// # Examples
    ///
    /// ```
    /// use pathfollow_core::{FrameOptions, Method, Orienter, Path, builtin};
    ///
    /// let path = Path::new(builtin::spiral());
    /// let walked = Orienter::new(&path, Method::WorldUp, &FrameOptions::default());
    /// let along: Vec<_> = (0..=90).map(|i| walked.at(i as f64 * 0.1)).collect();
    /// // straight to u = 4.5, or backwards: the same orientation
    /// let jump = Orienter::new(&path, Method::WorldUp, &FrameOptions::default());
    /// assert_eq!(jump.at(4.5).rotation, along[45].rotation);
    /// ```
    #[must_use]
    pub fn new(path: &Path, method: Method, options: &FrameOptions) -> Self {
        Self::with_first_stretch(path, method, options, super::stretches::FIRST_STRETCH_SHIFT)
    }

    /// [`new`](Self::new) with the first stretch of the method's table of
    /// `2^first_stretch_shift` segments.
    pub(super) fn with_first_stretch(
        path: &Path,
        method: Method,
        options: &FrameOptions,
        first_stretch_shift: u32,
    ) -> Self {
        let prepared = method.prepare(&Setup::new(path, options, first_stretch_shift));
        Self {
            path: path.clone(),
            method,
            options: *options,
            prepared,
        }
    }

    /// The same method with the same options on `path`, an edit of this orienter's path
    /// that left its first `first_changed_segment` segments as they were
    /// ([`edit::first_changed_segment`](crate::edit::first_changed_segment)): what this
    /// orienter carried along those segments is taken over where it holds the same bits on
    /// the new path (an open path of as many segments; not `banked`, whose frames depend on
    /// the whole path), and only the rest is made again as queries reach it. Every answer is
    /// bit for bit that of [`Orienter::new`] on `path`: moving one point in the middle of a
    /// long path makes again only what comes after it.
    ///
    /// # Examples
    ///
    /// ```
    /// use pathfollow_core::edit::{Polygon, first_changed_segment};
    /// use pathfollow_core::{FrameOptions, Method, Orienter, Path, UniformCubicBSpline, builtin};
    ///
    /// let points = builtin::random_walk(2003, 7, 1.0);
    /// let path = Path::new(UniformCubicBSpline::new(points, false)?);
    /// let before = Orienter::new(&path, Method::Rmf, &FrameOptions::default());
    /// let _ = before.at(path.u_max()); // made along the whole path
    /// let polygon = Polygon::of_path(&path);
    /// let moved = polygon.moved(&[1500], &[glam::DVec3::ZERO]).unwrap();
    /// let mut edited = polygon.clone();
    /// let first = moved.apply(&mut edited);
    /// let new_path = edited.to_path().unwrap();
    /// let after = before.after_edit(&new_path, first_changed_segment(first, false));
    /// let fresh = Orienter::new(&new_path, Method::Rmf, &FrameOptions::default());
    /// for u in [0.0, 700.0, 1496.5, 1999.0] {
    ///     assert_eq!(after.at(u).rotation, fresh.at(u).rotation);
    /// }
    /// # Ok::<(), pathfollow_core::CurveError>(())
    /// ```
    #[must_use]
    pub fn after_edit(&self, path: &Path, first_changed_segment: usize) -> Orienter {
        self.after_edit_with_first_stretch(
            path,
            first_changed_segment,
            super::stretches::FIRST_STRETCH_SHIFT,
        )
    }

    /// [`after_edit`](Self::after_edit) for orienters made with a first stretch of
    /// `2^first_stretch_shift` segments.
    pub(super) fn after_edit_with_first_stretch(
        &self,
        path: &Path,
        first_changed_segment: usize,
        first_stretch_shift: u32,
    ) -> Orienter {
        let mut fresh =
            Self::with_first_stretch(path, self.method, &self.options, first_stretch_shift);
        if let Some(prepared) = Arc::get_mut(&mut fresh.prepared) {
            prepared.graft(&*self.prepared, first_changed_segment);
        }
        fresh
    }

    /// The method.
    #[must_use]
    pub fn method(&self) -> Method {
        self.method
    }

    /// The path.
    #[must_use]
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The options it was made with.
    #[must_use]
    pub fn options(&self) -> &FrameOptions {
        &self.options
    }

    /// The orientation at global parameter `u` (clamped to `[0, segments]`; not a number
    /// counts as 0): the rotation that takes the canonical pose to the world, its frame
    /// axes, and whether the method's own rule had to be replaced there, turned about the
    /// tangent by the path's [tilt](crate::tilt) where it has one (every method alike). A
    /// pure function of `u` for this orienter.
    ///
    /// # Examples
    ///
    /// Method B (Frenet) at `u = 1.5` on the assignment's spiral: the up vector is the
    /// binormal `p' × p''`, normalized.
    ///
    /// ```
    /// use pathfollow_core::{FrameOptions, Method, Orienter, Path, builtin};
    ///
    /// let path = Path::new(builtin::spiral());
    /// let frenet = Orienter::new(&path, Method::Frenet, &FrameOptions::default());
    /// let o = frenet.at(1.5);
    /// let p = path.curve().eval(1.5);
    /// let binormal = p.d1.cross(p.d2).normalize();
    /// assert!(o.frame.up.distance(binormal) < 1e-12);
    /// assert!((o.rotation * glam::DVec3::Y).distance(binormal) < 1e-12);
    /// assert!(!o.fallback);
    /// ```
    #[must_use]
    pub fn at(&self, u: f64) -> Orientation {
        let u = self.path.curve().clamp_u(u);
        let orientation = self.prepared.at(u);
        match self.path.tilt() {
            Some(tilt) => orientation.tilted(tilt.at(u)),
            None => orientation,
        }
    }

    /// The path's tilt applied to the rotations appended to `out` since `from`, which were
    /// made at `us` (in order): what [`at`](Self::at) does to each.
    fn tilt_rotations(&self, us: &[f64], out: &mut [DQuat], from: usize) {
        if let Some(tilt) = self.path.tilt() {
            let curve = self.path.curve();
            for (q, &u) in out[from..].iter_mut().zip(us) {
                *q = tilted_rotation(*q, tilt.at(curve.clamp_u(u)));
            }
        }
    }

    /// The path's tilt applied to the orientations appended to `out` since `from` (as
    /// [`tilt_rotations`](Self::tilt_rotations)).
    fn tilt_orientations(&self, us: &[f64], out: &mut [Orientation], from: usize) {
        if let Some(tilt) = self.path.tilt() {
            let curve = self.path.curve();
            for (o, &u) in out[from..].iter_mut().zip(us) {
                *o = o.tilted(tilt.at(curve.clamp_u(u)));
            }
        }
    }

    /// Whether the orientation at `u` is a fallback: [`at`](Self::at)`(u).fallback`, found
    /// without the frame where the method tells it sooner (`rmf`: where the curve has no
    /// tangent), so that counting a table's fallbacks does not build `rmf`'s grid.
    #[must_use]
    pub fn falls_back(&self, u: f64) -> bool {
        self.prepared.falls_back(self.path.curve().clamp_u(u))
    }

    /// The rotations (canonical pose to world) at every `u` of `us`, appended to `out` in
    /// order: bit for bit [`at`](Self::at)`(u).rotation`, the fast way to orient many
    /// samples (keyframes, a sampled table). It skips the frame axes, and for `rmf` walks
    /// the grid's cells while `us` increase instead of searching them, four queries at a
    /// time (any order is right; increasing is fastest).
    ///
    /// # Examples
    ///
    /// ```
    /// use pathfollow_core::{FrameOptions, Method, Orienter, Path, builtin};
    ///
    /// let path = Path::new(builtin::spiral());
    /// let rmf = Orienter::new(&path, Method::Rmf, &FrameOptions::default());
    /// let us = path.curve().uniform_params(100);
    /// let mut rotations = Vec::new();
    /// rmf.rotations_into(&us, &mut rotations);
    /// assert_eq!(rotations.len(), us.len());
    /// assert_eq!(rotations[123], rmf.at(us[123]).rotation);
    /// ```
    pub fn rotations_into(&self, us: &[f64], out: &mut Vec<glam::DQuat>) {
        let from = out.len();
        self.prepared.rotations_into(us, out);
        self.tilt_rotations(us, out, from);
    }

    /// A walk along the path for queries in increasing `u` that come in batches (a long
    /// table written as it is computed): [`at`](Self::at) and
    /// [`rotations_into`](Self::rotations_into), bit for bit, but what the method carries
    /// is made as the queries go, a stretch of 64 segments at a time kept in the cache,
    /// rather than into the orienter's stored grid (`rmf`: 40 bytes per grid point, the
    /// others: 64 bytes per knot), so its memory does not grow with the path. A walk
    /// started at `u = 0` costs the grid up to the queries once; a query behind the walk's
    /// stretch is answered by the orienter, and so is every query where the orienter's
    /// grid is made whole (`banked`, `rmf` on a closed path).
    ///
    /// The walk holds a clone of the orienter (cheap: shared handles), so it can outlive
    /// the borrow it was made from.
    ///
    /// # Examples
    ///
    /// ```
    /// use pathfollow_core::{FrameOptions, Method, Orienter, Path, builtin};
    ///
    /// let path = Path::new(builtin::spiral());
    /// let rmf = Orienter::new(&path, Method::Rmf, &FrameOptions::default());
    /// let us = path.curve().uniform_params(100);
    /// let mut walk = rmf.walk();
    /// let mut rotations = Vec::new();
    /// for batch in us.chunks(256) {
    ///     walk.rotations_into(batch, &mut rotations);
    /// }
    /// assert_eq!(rotations[123], rmf.at(us[123]).rotation);
    /// ```
    #[must_use]
    pub fn walk(&self) -> Walk {
        Walk {
            orienter: self.clone(),
            walker: Arc::clone(&self.prepared).walk(),
        }
    }
}

/// One orienter per method, in the order of [`Method::ALL`], on one path: what the
/// comparisons of methods take ([`compare`](crate::compare::compare),
/// [`Along`](crate::compare::Along)).
#[derive(Debug, Clone)]
pub struct EveryMethod {
    orienters: [Orienter; Method::ALL.len()],
}

impl EveryMethod {
    /// Every method prepared on `path` with `options`, each on a core of its own where
    /// there are cores ([`map_each`](crate::parallel::map_each)).
    #[must_use]
    pub fn new(path: &Path, options: &FrameOptions) -> Self {
        let mut prepared =
            crate::parallel::map_each(&Method::ALL, |&m| Orienter::new(path, m, options))
                .into_iter();
        Self::from_fn(|_| prepared.next().expect("one orienter per method"))
    }

    /// The orienters `orienter(method)` gives for each method of [`Method::ALL`], in
    /// order (orienters a caller has already made); they must be on one path.
    #[must_use]
    pub fn from_fn(mut orienter: impl FnMut(Method) -> Orienter) -> Self {
        let orienters = Method::ALL.map(|m| {
            let o = orienter(m);
            debug_assert_eq!(o.method(), m, "EveryMethod::from_fn gave another method");
            o
        });
        EveryMethod { orienters }
    }

    /// Every method on `path`, an edit of theirs that left its first
    /// `first_changed_segment` segments as they were: each from its orienter here
    /// ([`Orienter::after_edit`]).
    #[must_use]
    pub fn after_edit(&self, path: &Path, first_changed_segment: usize) -> Self {
        let mut orienters = self.orienters.iter();
        Self::from_fn(|_| {
            orienters
                .next()
                .expect("one orienter per method")
                .after_edit(path, first_changed_segment)
        })
    }

    /// The orienter of `method`.
    #[must_use]
    pub fn get(&self, method: Method) -> &Orienter {
        &self.orienters[method.index()]
    }

    /// The orienters, in the order of [`Method::ALL`].
    #[must_use]
    pub fn orienters(&self) -> &[Orienter] {
        &self.orienters
    }

    /// The path they are on.
    #[must_use]
    pub fn path(&self) -> &Path {
        self.orienters[0].path()
    }
}

/// The orientations of queries in increasing order, batch after batch: see
/// [`Orienter::walk`].
#[derive(Debug)]
pub struct Walk {
    orienter: Orienter,
    walker: Box<dyn Walker>,
}

impl Walk {
    /// The orienter walked.
    #[must_use]
    pub fn orienter(&self) -> &Orienter {
        &self.orienter
    }

    /// The rotations at every `u` of `us`, appended to `out`: bit for bit
    /// [`Orienter::rotations_into`]'s (any order is right; increasing along the whole walk
    /// is fastest).
    ///
    /// # Examples
    ///
    /// ```
    /// use pathfollow_core::{FrameOptions, Method, Orienter, Path, builtin};
    ///
    /// let path = Path::new(builtin::spiral());
    /// let mut walk = Orienter::new(&path, Method::Frenet, &FrameOptions::default()).walk();
    /// let mut rotations = Vec::new();
    /// walk.rotations_into(&[0.5, 4.25, 8.0], &mut rotations);
    /// assert_eq!(rotations[1], walk.orienter().at(4.25).rotation);
    /// ```
    pub fn rotations_into(&mut self, us: &[f64], out: &mut Vec<glam::DQuat>) {
        let from = out.len();
        self.walker.rotations_into(us, out);
        self.orienter.tilt_rotations(us, out, from);
    }

    /// The orientations at every `u` of `us`, appended to `out`: bit for bit
    /// [`Orienter::at`]'s.
    pub fn orientations_into(&mut self, us: &[f64], out: &mut Vec<Orientation>) {
        let from = out.len();
        self.walker.orientations_into(us, out);
        self.orienter.tilt_orientations(us, out, from);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    /// An orienter after an edit answers bit for bit as one made afresh on the edited
    /// path, for every method, for edits near the start, in the middle and near the end,
    /// with what it took over from the orienter before the edit (small stretches, so that
    /// there are many).
    #[test]
    fn an_orienter_after_an_edit_is_one_made_afresh() {
        use crate::edit::{Polygon, first_changed_segment};
        let points = crate::builtin::random_walk(603, 11, 1.0);
        let path = Path::new(crate::UniformCubicBSpline::new(points, false).unwrap());
        let options = FrameOptions::default();
        let polygon = Polygon::of_path(&path);
        let us: Vec<f64> = (0..=6000)
            .map(|k| path.u_max() * f64::from(k) / 6000.0)
            .collect();
        for method in Method::ALL {
            let before = Orienter::with_first_stretch(&path, method, &options, 3);
            let _ = before.at(path.u_max());
            for moved in [2, 40, 300, 590, 602] {
                let mut edited = polygon.clone();
                let at = polygon.points()[moved] + DVec3::new(0.3, -0.2, 0.5);
                let first = polygon.moved(&[moved], &[at]).unwrap().apply(&mut edited);
                let new_path = edited.to_path().unwrap();
                let segment = first_changed_segment(first, false);
                let after = before.after_edit_with_first_stretch(&new_path, segment, 3);
                let fresh = Orienter::with_first_stretch(&new_path, method, &options, 3);
                for &u in &us {
                    let (a, b) = (after.at(u), fresh.at(u));
                    assert_eq!(
                        (a.rotation, a.fallback),
                        (b.rotation, b.fallback),
                        "{method} after moving point {moved}, at u {u}"
                    );
                }
                let (mut a, mut b) = (Vec::new(), Vec::new());
                after.walk().rotations_into(&us, &mut a);
                fresh.walk().rotations_into(&us, &mut b);
                assert_eq!(a, b, "{method}: walks after moving point {moved}");
            }
        }
        // what was taken over: the stretches before a late edit, for the carried methods
        let before = Orienter::with_first_stretch(&path, Method::Rmf, &options, 3);
        let _ = before.at(path.u_max());
        let mut fresh = Orienter::with_first_stretch(&path, Method::Rmf, &options, 3);
        let taken = Arc::get_mut(&mut fresh.prepared)
            .unwrap()
            .graft(&*before.prepared, 580);
        assert!(taken > 5, "{taken} stretches taken");
        assert_eq!(fresh.prepared.stretches_made(), taken);
    }

    #[test]
    fn an_orienter_can_be_shared_between_threads() {
        fn shared<T: Send + Sync>() {}
        shared::<Orienter>();
    }

    /// Whether `method`'s grid on a path is made whole when it is prepared.
    fn made_whole(method: Method, closed: bool) -> bool {
        method == Method::Banked || (method == Method::Rmf && closed)
    }

    /// Whether `method` carries nothing along the path (no grid: closed form at every `u`).
    fn carries_nothing(method: Method) -> bool {
        method == Method::AxisAngle
    }

    #[test]
    fn grids_are_made_as_far_as_queries_reach_and_give_the_same_bits() {
        for closed in [false, true] {
            let points = crate::builtin::random_walk(400, 0x9e37_79b9_7f4a_7c15, 1.0);
            let path = Path::new(crate::UniformCubicBSpline::new(points, closed).unwrap());
            let options = FrameOptions::default();
            for method in Method::ALL {
                // one stretch for the whole path, and stretches of 16, 16, 32, 64, 128, 256
                let whole = Orienter::with_first_stretch(&path, method, &options, 10);
                let stretched = Orienter::with_first_stretch(&path, method, &options, 4);
                let made = |o: &Orienter| o.prepared.stretches_made();
                // what a method makes: none without a grid, else 1, 4 and 6 of 6 stretches
                let of = |n: usize| {
                    if carries_nothing(method) {
                        0
                    } else if made_whole(method, closed) {
                        6
                    } else {
                        n
                    }
                };
                assert_eq!(made(&stretched), of(0), "{method}");
                // far from the start first, then backwards, then in order
                let _ = stretched.at(5.5);
                assert_eq!(made(&stretched), of(1), "{method}");
                let _ = stretched.at(100.25);
                assert_eq!(made(&stretched), of(4), "{method}");
                let us: Vec<f64> = (0..=4000)
                    .map(|i| path.u_max() * f64::from(i) / 4000.0)
                    .collect();
                for &u in us.iter().rev().chain(&us) {
                    let (a, b) = (whole.at(u), stretched.at(u));
                    assert_eq!(
                        a.rotation.to_array(),
                        b.rotation.to_array(),
                        "{method} u {u}"
                    );
                    assert_eq!(
                        a.frame.up.to_array(),
                        b.frame.up.to_array(),
                        "{method} u {u}"
                    );
                    assert_eq!(a.fallback, b.fallback);
                }
                assert_eq!(made(&stretched), of(6), "{method}");
            }
        }
    }

    #[test]
    fn walks_give_the_orienters_bits_in_batches_and_store_nothing() {
        for closed in [false, true] {
            let points = crate::builtin::random_walk(300, 0x2545_f491_4f6c_dd1d, 1.0);
            let path = Path::new(crate::UniformCubicBSpline::new(points, closed).unwrap());
            let us = crate::frames::stretches::walk_test_queries(path.u_max());
            for method in Method::ALL {
                let o = Orienter::new(&path, method, &FrameOptions::default());
                let expected: Vec<Orientation> = us.iter().map(|&u| o.at(u)).collect();
                let fresh = Orienter::new(&path, method, &FrameOptions::default());
                for batch in [1, 3, 4, 5, 97, us.len()] {
                    let mut walk = fresh.walk();
                    let (mut got, mut rotations) = (Vec::new(), Vec::new());
                    for part in us.chunks(batch) {
                        walk.orientations_into(part, &mut got);
                    }
                    let mut walk = fresh.walk();
                    for part in us.chunks(batch) {
                        walk.rotations_into(part, &mut rotations);
                    }
                    assert_eq!(got.len(), us.len());
                    for ((a, b), (u, r)) in got.iter().zip(&expected).zip(us.iter().zip(&rotations))
                    {
                        let bits = |o: &Orientation| {
                            (
                                o.rotation.to_array(),
                                o.frame.forward.to_array(),
                                o.frame.up.to_array(),
                            )
                        };
                        assert_eq!(
                            bits(a),
                            bits(b),
                            "{method} closed {closed} batch {batch} u {u}"
                        );
                        assert_eq!(a.fallback, b.fallback);
                        assert_eq!(r.to_array(), b.rotation.to_array());
                    }
                }
                if !made_whole(method, closed) {
                    // the walks kept their stretches: the orienter's grid was never made
                    assert_eq!(fresh.prepared.stretches_made(), 0, "{method}");
                }
                // going back: the orienter answers what is behind the walk
                let back = [250.5, 250.75, 10.0, 10.0, 299.0, 3.0, 3.5, 280.0];
                let mut walk = fresh.walk();
                let (mut got, mut rotations) = (Vec::new(), Vec::new());
                walk.orientations_into(&back[..2], &mut got);
                walk.orientations_into(&back[2..], &mut got);
                let mut walk = fresh.walk();
                walk.rotations_into(&back[..2], &mut rotations);
                walk.rotations_into(&back[2..], &mut rotations);
                assert_eq!(got.len(), back.len());
                for ((g, r), &u) in got.iter().zip(&rotations).zip(&back) {
                    let want = o.at(u).rotation.to_array();
                    assert_eq!(g.rotation.to_array(), want, "{method} u {u}");
                    assert_eq!(r.to_array(), want, "{method} u {u}");
                }
            }
        }
    }

    #[test]
    fn a_tilt_turns_every_method_about_its_nose_and_zeros_change_no_bit() {
        for closed in [false, true] {
            let points = crate::builtin::random_walk(40, 0x5851_f42d, 1.0);
            let n = points.len();
            let curve = crate::UniformCubicBSpline::new(points, closed).unwrap();
            let level = Path::new(curve.clone());
            let theta = 37.5f64;
            let constant = Path::with_tilt(curve.clone(), vec![theta; n]).unwrap();
            let zeros = Path::with_tilt(curve.clone(), vec![0.0; n]).unwrap();
            let varying: Vec<f64> = (0..n).map(|i| (i * i) as f64 * 7.0 - 300.0).collect();
            let varying = Path::with_tilt(curve, varying).unwrap();
            // at the knots and between them
            let us: Vec<f64> = (0..=level.u_max() as usize * 8)
                .map(|i| i as f64 / 8.0 + if i % 3 == 0 { 0.0 } else { 0.013 })
                .filter(|&u| u <= level.u_max())
                .collect();
            for method in Method::ALL {
                let options = FrameOptions::default();
                let [a, b, z, v] = [&level, &constant, &zeros, &varying]
                    .map(|p| Orienter::new(p, method, &options));
                let (mut walked, mut rotations) = (Vec::new(), Vec::new());
                v.walk().orientations_into(&us, &mut walked);
                v.rotations_into(&us, &mut rotations);
                for (i, &u) in us.iter().enumerate() {
                    let (o, t) = (a.at(u), b.at(u));
                    assert_eq!(o.frame.forward, t.frame.forward, "{method} u {u}");
                    // the frame turned about its nose by θ, right-handed
                    let want = o.frame.up * theta.to_radians().cos()
                        + o.frame.right() * theta.to_radians().sin();
                    assert!(t.frame.up.distance(want) < 1e-12, "{method} u {u}");
                    assert!(
                        (t.rotation * DVec3::Y).distance(want) < 1e-12,
                        "{method} u {u}"
                    );
                    assert_eq!(t.fallback, o.fallback);
                    // a tilt of zeros is no tilt, to the bit
                    assert_eq!(z.at(u), o, "{method} u {u}");
                    // walks and batches tilt as `at` does
                    let single = v.at(u);
                    assert_eq!(walked[i], single, "{method} u {u}");
                    assert_eq!(rotations[i], single.rotation, "{method} u {u}");
                    let angle = varying.tilt_at(u);
                    let expect = o.frame.up * angle.cos() + o.frame.right() * angle.sin();
                    assert!(single.frame.up.distance(expect) < 1e-12, "{method} u {u}");
                }
            }
        }
    }

    #[test]
    fn falls_back_where_the_orientation_does() {
        // a winding path with cusps at its knots (points in threes), a straight line
        // (no Frenet frame) and a curve that never moves (no tangent)
        let cusps: Vec<DVec3> = crate::builtin::random_walk(12, 7, 1.0)
            .into_iter()
            .flat_map(|p| [p, p, p])
            .collect();
        let line: Vec<DVec3> = (0..6).map(|i| DVec3::X * f64::from(i)).collect();
        let still = vec![DVec3::ONE; 5];
        for (name, points, fall_back) in [
            ("cusps", cusps, vec![]),
            ("line", line, vec![Method::Frenet]),
            ("still", still, Method::ALL.to_vec()),
        ] {
            let path = Path::new(crate::UniformCubicBSpline::new(points, false).unwrap());
            for method in Method::ALL {
                let o = Orienter::new(&path, method, &FrameOptions::default());
                let mut fallbacks = 0;
                for i in -4..=(path.u_max() as i32 * 8 + 4) {
                    let u = f64::from(i) / 8.0;
                    assert_eq!(o.falls_back(u), o.at(u).fallback, "{name} {method} u {u}");
                    fallbacks += usize::from(o.falls_back(u));
                }
                assert_eq!(o.falls_back(f64::NAN), o.at(f64::NAN).fallback);
                if fall_back.contains(&method) {
                    assert!(fallbacks > 0, "{name} {method}");
                }
            }
        }
    }
}
