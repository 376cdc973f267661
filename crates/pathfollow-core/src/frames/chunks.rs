//! Tables along a path made a chunk of segments at a time, as far along the path as queries
//! have reached, and always in order from the start: chunk `k` is made from the one before
//! it, so every entry is the same, bit for bit, whichever `u` was asked for first (and the
//! same as a table of the whole path made in one go). The rmf table and the grid of what
//! the other methods carry are kept this way, so that one picture at `u` of a long path
//! costs the table up to about `2u`, not the whole path's.
//!
//! Chunk 0 holds segments `[0, B)` and chunk `k >= 1` segments `[B 2^(k-1), B 2^k)` (`B =
//! 2^shift`): the chunk of a segment is found from its highest bit, and a path of `n`
//! segments has about `log2(n / B)` chunks, so that a query's check for a made chunk stays
//! one load and the tables are made in a few long stretches.

use std::ops::Range;
use std::sync::OnceLock;

/// `log2` of the segments in the first chunk (256).
pub(super) const CHUNK_SHIFT: u32 = 8;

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

/// The chunks of one table, made when first needed (thread-safe: a chunk is made once).
#[derive(Debug, Clone)]
pub(super) struct Chunks<T> {
    segment_count: usize,
    /// `log2` of the segments of the first chunk ([`CHUNK_SHIFT`]; tests vary it).
    shift: u32,
    chunks: Vec<OnceLock<T>>,
}

impl<T> Chunks<T> {
    /// No chunk made yet, for a path of `segment_count` segments (at least one).
    pub(super) fn new(segment_count: usize, shift: u32) -> Self {
        Self {
            segment_count,
            shift,
            chunks: (0..=chunk_of_segment(segment_count - 1, shift))
                .map(|_| OnceLock::new())
                .collect(),
        }
    }

    /// The number of chunks of the whole path.
    pub(super) fn len(&self) -> usize {
        self.chunks.len()
    }

    /// The chunk holding the segment of `u` (clamped to the path).
    #[inline]
    pub(super) fn index_of(&self, u: f64) -> usize {
        self.index_of_segment(u.max(0.0) as usize)
    }

    /// The chunk holding segment `segment` (0-based; clamped to the path).
    #[inline]
    pub(super) fn index_of_segment(&self, segment: usize) -> usize {
        chunk_of_segment(segment.min(self.segment_count - 1), self.shift)
    }

    /// The segments (0-based) of chunk `k`.
    pub(super) fn segments(&self, k: usize) -> Range<usize> {
        let first = if k == 0 {
            0
        } else {
            1 << (self.shift + k as u32 - 1)
        };
        first..(1usize << (self.shift + k as u32)).min(self.segment_count)
    }

    /// Chunk `k`, made first if need be by `make(segments, previous chunk)`, with every
    /// chunk before it that is not made yet, in order.
    #[inline(always)]
    pub(super) fn get_or_make(&self, k: usize, make: impl Fn(Range<usize>, Option<&T>) -> T) -> &T {
        if let Some(chunk) = self.chunks[k].get() {
            return chunk;
        }
        self.make_to(k, &make)
    }

    // out of line, so that `get_or_make`'s fast path stays small
    #[inline(never)]
    fn make_to(&self, k: usize, make: &dyn Fn(Range<usize>, Option<&T>) -> T) -> &T {
        let mut first = k;
        while first > 0 && self.chunks[first - 1].get().is_none() {
            first -= 1;
        }
        for m in first..=k {
            self.chunks[m].get_or_init(|| {
                let previous = m
                    .checked_sub(1)
                    .map(|p| self.chunks[p].get().expect("made in order"));
                make(self.segments(m), previous)
            });
        }
        self.chunks[k].get().expect("just made")
    }

    /// The chunks made so far, in order.
    #[cfg(test)]
    pub(super) fn made(&self) -> impl Iterator<Item = &T> {
        self.chunks.iter().map_while(OnceLock::get)
    }

    /// The chunks made so far, in order, to change.
    pub(super) fn made_mut(&mut self) -> impl Iterator<Item = &mut T> {
        self.chunks.iter_mut().map_while(OnceLock::get_mut)
    }
}

/// The chunk of segment `segment` (0-based) when the first chunk holds `2^shift` segments and
/// each after it as many as all before it: the number of bits of `segment >> shift`.
#[inline]
fn chunk_of_segment(segment: usize, shift: u32) -> usize {
    (usize::BITS - (segment >> shift).leading_zeros()) as usize
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chunks_cover_the_path_in_order_and_are_made_in_order() {
        for segments in [1, 15, 16, 17, 700] {
            let chunks: Chunks<Range<usize>> = Chunks::new(segments, 4);
            let covered: Vec<usize> = (0..chunks.len()).flat_map(|k| chunks.segments(k)).collect();
            assert_eq!(covered, (0..segments).collect::<Vec<_>>());
            for s in 0..segments {
                assert!(
                    chunks
                        .segments(chunks.index_of(s as f64 + 0.5))
                        .contains(&s)
                );
            }
            // asking for the last chunk makes each before it from its predecessor
            let last = chunks.get_or_make(chunks.len() - 1, |range, previous| {
                assert_eq!(
                    previous.map(|p| p.end),
                    Some(range.start).filter(|&s| s > 0)
                );
                range
            });
            assert_eq!(last.end, segments);
            assert_eq!(chunks.made().count(), chunks.len());
        }
    }
}
