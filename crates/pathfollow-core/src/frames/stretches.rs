//! The stretches of a stored table ([`Table`](super::propagation::Table)): runs of
//! segments made when first needed, as far along the path as queries have reached, and
//! always in order from the start: stretch `k` is made from the one before it, so every
//! entry is the same, bit for bit, whichever `u` was asked for first (and the same as a
//! table of the whole path made in one go). One picture at `u` of a long path costs the
//! table up to about `2u`, not the whole path's.
//!
//! Stretch 0 holds segments `[0, B)` and stretch `k >= 1` segments `[B 2^(k-1), B 2^k)`
//! (`B = 2^shift`) until a stretch holds `C = 2^(shift + CAP_DOUBLINGS)` segments; from
//! there on every stretch holds `C`. The stretch of a segment is found from its highest bit
//! (or, past the doublings, by one shift), so that a query's check for a made stretch stays
//! one load; one picture at `u` of a long path costs the table up to `u + C` at most.
//!
//! Stretches are shared (`Arc`): a table of an edited path takes the stretches wholly
//! before the edit from the table of the path before it ([`Stretches::graft`]), so that
//! moving one point of a long path makes again only what comes after it.

use std::ops::Range;
use std::sync::{Arc, OnceLock};

/// `log2` of the segments in a table's first stretch (256).
pub(super) const FIRST_STRETCH_SHIFT: u32 = 8;

/// Stretches double this many times, then stay that size (`256 * 2^4 = 4096` segments).
const CAP_DOUBLINGS: u32 = 4;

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
    stretches: Vec<OnceLock<Arc<T>>>,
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
        let doubling = CAP_DOUBLINGS as usize + 1; // stretches 1..=doubling double
        let (first, end) = if k == 0 {
            (0, 1 << self.shift)
        } else if k <= doubling {
            (
                1 << (self.shift + k as u32 - 1),
                1 << (self.shift + k as u32),
            )
        } else {
            let cap = 1usize << (self.shift + CAP_DOUBLINGS);
            let start = (1usize << (self.shift + doubling as u32)) + (k - doubling - 1) * cap;
            (start, start + cap)
        };
        first..end.min(self.segment_count)
    }

    /// Takes from `old` (the stretches of the table of a path whose first
    /// `first_changed_segment` segments are these ones', and whose propagation starts from
    /// the same state) every stretch made there that ends before the segment before the
    /// first changed one: those hold the same bits here. Returns how many it took.
    pub(super) fn graft(&mut self, old: &Stretches<T>, first_changed_segment: usize) -> usize {
        if old.shift != self.shift {
            return 0;
        }
        let mut taken = 0;
        for k in 0..self.stretches.len().min(old.stretches.len()) {
            let segments = self.segments(k);
            // a stretch's last step may read the segment after it
            if segments.end + 1 > first_changed_segment || segments != old.segments(k) {
                break;
            }
            let Some(stretch) = old.stretches[k].get() else {
                break;
            };
            self.stretches[k] = OnceLock::from(stretch.clone());
            taken += 1;
        }
        taken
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

    /// Stretch `k` if it is made.
    #[cfg(test)]
    pub(super) fn get(&self, k: usize) -> Option<&T> {
        self.stretches[k].get().map(|s| &**s)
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
                    .map(|p| &**self.stretches[p].get().expect("made in order"));
                Arc::new(make(self.segments(m), previous))
            });
        }
        self.stretches[k].get().expect("just made")
    }

    /// The stretches made so far, in order.
    pub(super) fn made(&self) -> impl Iterator<Item = &T> {
        self.stretches.iter().map_while(OnceLock::get).map(|s| &**s)
    }

    /// The stretches made so far, in order, to change (a table's own, never shared yet:
    /// only a table made whole is changed, and such a table is never grafted).
    pub(super) fn made_mut(&mut self) -> impl Iterator<Item = &mut T> {
        self.stretches
            .iter_mut()
            .map_while(OnceLock::get_mut)
            .map(|s| Arc::get_mut(s).expect("a stretch changed before it is shared"))
    }

    /// Whether every stretch is made (they are made in order: the last is made last).
    pub(super) fn is_complete(&self) -> bool {
        self.stretches.last().is_some_and(|s| s.get().is_some())
    }
}

/// The stretch of segment `segment` (0-based) when the first stretch holds `2^shift`
/// segments and each after it as many as all before it, up to `2^(shift + CAP_DOUBLINGS)`
/// segments a stretch: the number of bits of `segment >> shift`, and past the doublings
/// one more per cap.
#[inline]
fn stretch_of_segment(segment: usize, shift: u32) -> usize {
    let doubled = 1usize << (shift + CAP_DOUBLINGS + 1);
    if segment < doubled {
        (usize::BITS - (segment >> shift).leading_zeros()) as usize
    } else {
        CAP_DOUBLINGS as usize + 2 + ((segment - doubled) >> (shift + CAP_DOUBLINGS))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stretches_cover_the_path_in_order_and_are_made_in_order() {
        // with a first stretch of 16 segments, stretches stop growing at 256
        for segments in [1, 15, 16, 17, 700, 5000] {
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
            let sizes: Vec<usize> = (0..stretches.len())
                .map(|k| stretches.segments(k).len())
                .collect();
            assert!(sizes.iter().all(|&s| s <= 256), "{sizes:?}");
            // a table of an edited path takes the stretches before the edit, the same ones
            let mut edited: Stretches<Range<usize>> = Stretches::new(segments, 4);
            let taken = edited.graft(&stretches, segments / 2);
            for k in 0..stretches.len() {
                let grafted = edited.get(k).is_some();
                assert_eq!(grafted, k < taken);
                if grafted {
                    assert!(std::ptr::eq(
                        edited.get(k).unwrap(),
                        stretches.get(k).unwrap()
                    ));
                    assert!(edited.segments(k).end < segments / 2);
                }
            }
        }
    }
}
