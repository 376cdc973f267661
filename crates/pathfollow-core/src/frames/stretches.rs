//! The stretches of a stored table ([`Table`](super::propagation::Table)): runs of
//! segments made when first needed, as far along the path as queries have reached, and
//! always in order from the start: stretch `k` is made from the one before it, so every
//! entry is the same, bit for bit, whichever `u` was asked for first (and the same as a
//! table of the whole path made in one go). One picture at `u` of a long path costs the
//! table up to about `2u`, not the whole path's.
//!
//! Stretch 0 holds segments `[0, B)` and stretch `k >= 1` segments `[B 2^(k-1), B 2^k)`
//! (`B = 2^shift`): the stretch of a segment is found from its highest bit, and a path of
//! `n` segments has about `log2(n / B)` of them, so that a query's check for a made stretch
//! stays one load and the table is made in a few long runs.

use std::ops::Range;
use std::sync::OnceLock;

/// `log2` of the segments in a table's first stretch (256).
pub(super) const FIRST_STRETCH_SHIFT: u32 = 8;

/// Segments in a stretch of a walk ([`super::Walk`]): what a method carries along that
/// stretch (about 80 KB of rmf grid on a winding path) stays in the cache while the queries
/// in it are answered.
pub(super) const WALK_SEGMENTS: usize = 64;

/// Queries that test a walk on a path to `u_max`: dense ones, the stretches' bounds and the
/// places about them, repeats, and values that clamp (not a number counts as 0), in
/// increasing order of what they clamp to.
#[cfg(test)]
pub(super) fn walk_test_queries(u_max: f64) -> Vec<f64> {
    let mut us: Vec<f64> = vec![-1.0, 0.0, 0.0];
    us.extend((0..=3001).map(|i| u_max * f64::from(i) / 3001.0));
    for k in 1..=(u_max as usize / WALK_SEGMENTS) {
        let bound = (k * WALK_SEGMENTS) as f64;
        us.extend([bound - 1e-9, bound, bound, bound + 1e-9]);
    }
    us.sort_by(f64::total_cmp);
    us.insert(0, f64::NAN);
    us.extend([u_max, u_max + 5.0]);
    us
}

/// The stretches of one table, made when first needed (thread-safe: a stretch is made
/// once).
#[derive(Debug, Clone)]
pub(super) struct Stretches<T> {
    segment_count: usize,
    /// `log2` of the segments of the first stretch ([`FIRST_STRETCH_SHIFT`]; tests vary it).
    shift: u32,
    stretches: Vec<OnceLock<T>>,
}

impl<T> Stretches<T> {
    /// No stretch made yet, for a path of `segment_count` segments (at least one).
    pub(super) fn new(segment_count: usize, shift: u32) -> Self {
        Self {
            segment_count,
            shift,
            stretches: (0..=stretch_of_segment(segment_count - 1, shift))
                .map(|_| OnceLock::new())
                .collect(),
        }
    }

    /// The number of stretches of the whole path.
    pub(super) fn len(&self) -> usize {
        self.stretches.len()
    }

    /// The stretch holding segment `segment` (0-based; clamped to the path).
    #[inline]
    pub(super) fn index_of_segment(&self, segment: usize) -> usize {
        stretch_of_segment(segment.min(self.segment_count - 1), self.shift)
    }

    /// The segments (0-based) of stretch `k`.
    pub(super) fn segments(&self, k: usize) -> Range<usize> {
        let first = if k == 0 {
            0
        } else {
            1 << (self.shift + k as u32 - 1)
        };
        first..(1usize << (self.shift + k as u32)).min(self.segment_count)
    }

    /// Stretch `k`, made first if need be by `make(segments, previous stretch)`, with every
    /// stretch before it that is not made yet, in order.
    #[inline(always)]
    pub(super) fn get_or_make(&self, k: usize, make: impl Fn(Range<usize>, Option<&T>) -> T) -> &T {
        if let Some(stretch) = self.stretches[k].get() {
            return stretch;
        }
        self.make_to(k, &make)
    }

    // out of line, so that `get_or_make`'s fast path stays small
    #[inline(never)]
    fn make_to(&self, k: usize, make: &dyn Fn(Range<usize>, Option<&T>) -> T) -> &T {
        let mut first = k;
        while first > 0 && self.stretches[first - 1].get().is_none() {
            first -= 1;
        }
        for m in first..=k {
            self.stretches[m].get_or_init(|| {
                let previous = m
                    .checked_sub(1)
                    .map(|p| self.stretches[p].get().expect("made in order"));
                make(self.segments(m), previous)
            });
        }
        self.stretches[k].get().expect("just made")
    }

    /// The stretches made so far, in order.
    #[cfg(test)]
    pub(super) fn made(&self) -> impl Iterator<Item = &T> {
        self.stretches.iter().map_while(OnceLock::get)
    }

    /// The stretches made so far, in order, to change.
    pub(super) fn made_mut(&mut self) -> impl Iterator<Item = &mut T> {
        self.stretches.iter_mut().map_while(OnceLock::get_mut)
    }

    /// Whether every stretch is made (they are made in order: the last is made last).
    pub(super) fn is_complete(&self) -> bool {
        self.stretches.last().is_some_and(|s| s.get().is_some())
    }
}

/// The stretch of segment `segment` (0-based) when the first stretch holds `2^shift`
/// segments and each after it as many as all before it: the number of bits of
/// `segment >> shift`.
#[inline]
fn stretch_of_segment(segment: usize, shift: u32) -> usize {
    (usize::BITS - (segment >> shift).leading_zeros()) as usize
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stretches_cover_the_path_in_order_and_are_made_in_order() {
        for segments in [1, 15, 16, 17, 700] {
            let stretches: Stretches<Range<usize>> = Stretches::new(segments, 4);
            let covered: Vec<usize> = (0..stretches.len())
                .flat_map(|k| stretches.segments(k))
                .collect();
            assert_eq!(covered, (0..segments).collect::<Vec<_>>());
            for s in 0..segments {
                assert!(
                    stretches
                        .segments(stretches.index_of_segment(s))
                        .contains(&s)
                );
            }
            // asking for the last stretch makes each before it from its predecessor
            let last = stretches.get_or_make(stretches.len() - 1, |range, previous| {
                assert_eq!(
                    previous.map(|p| p.end),
                    Some(range.start).filter(|&s| s > 0)
                );
                range
            });
            assert_eq!(last.end, segments);
            assert_eq!(stretches.made().count(), stretches.len());
            assert!(stretches.is_complete());
        }
    }
}
