//! Four lanes of [`wide::f64x4`] doing glam's scalar arithmetic side by side: the same
//! operations in the same order (glam's `dot`, `cross` and the curve's Horner form written
//! out), so that IEEE arithmetic gives each lane the bits the scalar code gets. The RMF's
//! batch query and grid (`frames/rmf_lanes.rs`) and the arc length's quadrature
//! (`path.rs`) use them; four lanes let square roots and divisions overlap instead of
//! waiting on each other, and halve the instructions on SSE2.

use glam::DVec3;
use wide::f64x4;

/// Three lanes of coordinates.
#[derive(Debug, Clone, Copy)]
pub(crate) struct V3 {
    pub(crate) x: f64x4,
    pub(crate) y: f64x4,
    pub(crate) z: f64x4,
}

impl V3 {
    /// Lane `i` from `v(i)` (written out: array `map` is not inlined here).
    #[inline(always)]
    pub(crate) fn gather(v: impl Fn(usize) -> DVec3) -> V3 {
        let (a, b, c, d) = (v(0), v(1), v(2), v(3));
        V3 {
            x: f64x4::new([a.x, b.x, c.x, d.x]),
            y: f64x4::new([a.y, b.y, c.y, d.y]),
            z: f64x4::new([a.z, b.z, c.z, d.z]),
        }
    }

    #[inline(always)]
    pub(crate) fn splat(v: DVec3) -> V3 {
        V3 {
            x: f64x4::splat(v.x),
            y: f64x4::splat(v.y),
            z: f64x4::splat(v.z),
        }
    }

    #[inline(always)]
    pub(crate) fn add(self, o: V3) -> V3 {
        V3 {
            x: self.x + o.x,
            y: self.y + o.y,
            z: self.z + o.z,
        }
    }

    #[inline(always)]
    pub(crate) fn sub(self, o: V3) -> V3 {
        V3 {
            x: self.x - o.x,
            y: self.y - o.y,
            z: self.z - o.z,
        }
    }

    #[inline(always)]
    pub(crate) fn scale(self, s: f64x4) -> V3 {
        V3 {
            x: self.x * s,
            y: self.y * s,
            z: self.z * s,
        }
    }

    /// glam's `DVec3::dot`: `(x x') + (y y') + (z z')`.
    #[inline(always)]
    pub(crate) fn dot(self, o: V3) -> f64x4 {
        (self.x * o.x) + (self.y * o.y) + (self.z * o.z)
    }

    /// glam's `DVec3::cross`.
    #[inline(always)]
    pub(crate) fn cross(self, r: V3) -> V3 {
        V3 {
            x: self.y * r.z - r.y * self.z,
            y: self.z * r.x - r.z * self.x,
            z: self.x * r.y - r.x * self.y,
        }
    }

    /// glam's `DVec3::length`: the square root of [`dot`](Self::dot) with itself.
    #[inline(always)]
    pub(crate) fn length(self) -> f64x4 {
        self.dot(self).sqrt()
    }

    /// `p'(t)` of a segment from its power-form coefficients `[c1, c2, c3]` (`c0` drops
    /// out), as the curve's Horner form computes it: `(c3 (3t) + c2 2) t + c1`.
    #[inline(always)]
    pub(crate) fn derivative([c1, c2, c3]: [V3; 3], t: f64x4) -> V3 {
        c3.scale(f64x4::splat(3.0) * t)
            .add(c2.scale(f64x4::splat(2.0)))
            .scale(t)
            .add(c1)
    }

    #[inline(always)]
    pub(crate) fn lanes(self) -> [DVec3; 4] {
        let (x, y, z) = (self.x.to_array(), self.y.to_array(), self.z.to_array());
        [
            DVec3::new(x[0], y[0], z[0]),
            DVec3::new(x[1], y[1], z[1]),
            DVec3::new(x[2], y[2], z[2]),
            DVec3::new(x[3], y[3], z[3]),
        ]
    }
}
