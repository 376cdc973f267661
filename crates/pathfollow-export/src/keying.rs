//! Keys placed for an error the user names (`export --tolerance-deg`): the fewest keys of
//! the `1/fps` grid with which glTF's interpolation stays within the tolerance of the exact
//! motion.
//!
//! A channel (the translation, or one method's rotation) is keyed on its own. From each key
//! the next is the furthest key time of the uniform grid such that the interpolation
//! between the two, evaluated as a glTF viewer does from the `f32` values in the file,
//! stays within the tolerance at every check point between them: [`CHECKS_PER_STEP`]
//! a step of the grid (so at `8 × fps` points a second), found by doubling and then
//! bisection. LINEAR is glTF's lerp for translations and slerp for rotations; CUBICSPLINE
//! its cubic Hermite spline with the exact derivatives as tangents (the rotation's
//! normalized), used with `--cubic` where it makes the channel smaller. Where even one step
//! of the grid does not fit (a sharp turn between two frames of the grid), the step is
//! halved until each part fits, its keys then between the grid's; where the parts grow too
//! short for `f32` key times (a frame that jumps, a flip), the step is reported.
//!
//! Memory: the exact values are made once each, in increasing time, and held only from the
//! last key on; a key spans at most [`MAX_SPAN_STEPS`] steps, so memory does not grow with
//! the length of the animation beyond the keys themselves.

use glam::{DQuat, DVec3, Quat, Vec3, Vec4};
use pathfollow_core::Path;
use pathfollow_core::frames::Orienter;
use pathfollow_core::numerics::{rotation_angle_between, same_hemisphere};
use pathfollow_core::track::{Timing, params_at_times};

/// The error an export's keys may leave, and whether cubic keys may be used.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// The largest angle between the interpolated and the exact orientation, degrees.
    pub angle_deg: f64,
    /// The largest distance between the interpolated and the exact position, path units;
    /// `None`: [`DEFAULT_LENGTH_FRACTION`] of the diagonal of the path's bounding box (or
    /// [`least_tolerance_length`] where that is more).
    pub length: Option<f64>,
    /// Use CUBICSPLINE keys where they make a channel smaller.
    pub cubic: bool,
}

/// The smallest angle tolerance, degrees: a glTF file's `f32` quaternions hold a rotation to
/// about `1e-5`°, so a tolerance below this one could not be met by any keys.
pub const LEAST_TOLERANCE_DEG: f64 = 1e-4;

/// The smallest position tolerance on `path`, path units: a hundred times the spacing of
/// `f32` numbers at the path's largest coordinate (what the file's positions can hold).
#[must_use]
pub fn least_tolerance_length(path: &Path) -> f64 {
    let (lo, hi) = path.curve().bounding_box();
    let largest = lo.abs().max(hi.abs()).max_element().max(1.0);
    100.0 * f64::from(f32::EPSILON) * largest
}

/// The default position tolerance as a fraction of the path's diagonal.
pub const DEFAULT_LENGTH_FRACTION: f64 = 1e-4;

/// Check points per step of the uniform key grid.
pub const CHECKS_PER_STEP: usize = 8;

/// The most steps of the uniform grid one key spans.
pub const MAX_SPAN_STEPS: usize = 4096;

/// How a channel is interpolated in the file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SamplerInterpolation {
    /// glTF LINEAR: lerp for translations, slerp for rotations.
    Linear,
    /// glTF CUBICSPLINE: cubic Hermite with in- and out-tangents per key.
    Cubic,
}

/// One channel's keys: what the file holds and how it compares with the uniform keys.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelKeys<const N: usize> {
    /// The interpolation of the file.
    pub interpolation: SamplerInterpolation,
    /// Key times, seconds.
    pub times: Vec<f32>,
    /// LINEAR: one value a key; CUBICSPLINE: in-tangent, value, out-tangent a key.
    pub values: Vec<[f32; N]>,
    /// The keys the uniform grid has.
    pub uniform: usize,
    /// The keys LINEAR needs and, where cubic keys were tried, the keys CUBICSPLINE needs.
    pub linear_keys: usize,
    /// See `linear_keys`.
    pub cubic_keys: Option<usize>,
    /// Where keys as close as `f32` key times allow still leave more than the tolerance.
    pub over_tolerance: OverTolerance,
}

/// The places where keys as close as `f32` key times allow still leave more than the
/// tolerance: a frame that jumps (a flip), or a turn too fast for the key times.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OverTolerance {
    /// How many.
    pub places: usize,
    /// The time of the first, seconds.
    pub first_s: Option<f64>,
}

impl OverTolerance {
    fn add(&mut self, t: f64) {
        self.places += 1;
        self.first_s.get_or_insert(t);
    }
}

/// Keys as they are chosen, stored as the file holds them: each quaternion on the
/// hemisphere of the key before, its tangent turned with it.
struct Stored<V: Channel, const N: usize, F> {
    cubic: bool,
    to_array: F,
    times: Vec<f32>,
    values: Vec<[f32; N]>,
    previous: Option<V>,
    over: OverTolerance,
}

impl<V: Channel, const N: usize, F: Fn(V::Stored) -> [f32; N]> Stored<V, N, F> {
    fn push(&mut self, (t, key): Key<V>) {
        let key = self.previous.map_or(key, |p| V::key_aligned(key, p));
        self.previous = Some(key.value);
        self.times.push(t as f32);
        if self.cubic {
            let tangent = (self.to_array)(key.rate.stored_rate());
            self.values
                .extend([tangent, (self.to_array)(key.value.stored()), tangent]);
        } else {
            self.values.push((self.to_array)(key.value.stored()));
        }
    }
}

impl<const N: usize> ChannelKeys<N> {
    /// The keys in the file.
    #[must_use]
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Whether the channel has no key (never).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }
}

/// An exact value at one time, with its time derivative, both in `f64`, and as the file
/// stores them in `f32`.
#[derive(Debug, Clone, Copy)]
struct Exact<V> {
    value: V,
    rate: V,
}

/// What a channel's values are: how two keys interpolate and how far a value is from
/// another.
trait Channel: Copy {
    /// The values as `f32`, as the file holds them.
    type Stored: Copy;
    /// A value as the file stores it (a rotation normalized in `f32`).
    fn stored(self) -> Self::Stored;
    /// A time derivative as the file stores it.
    fn stored_rate(self) -> Self::Stored;
    /// Lerp or slerp of stored keys `a` and `b` at `s` in `[0, 1]`.
    fn linear(a: Self::Stored, b: Self::Stored, s: f32) -> Self;
    /// glTF's cubic Hermite of stored keys (value, tangent) over `span` seconds at `s`.
    fn cubic(
        a: (Self::Stored, Self::Stored),
        b: (Self::Stored, Self::Stored),
        span: f32,
        s: f32,
    ) -> Self;
    /// The error of `self` against `exact`, in the tolerance's units.
    fn error(self, exact: Self) -> f64;
    /// `self` with the sign of `reference` where the sign is free (quaternions).
    fn aligned(self, _reference: Self) -> Self {
        self
    }
    /// A key (value and its rate) with the value's sign of `reference`, the rate turned
    /// with it.
    fn key_aligned(key: Exact<Self>, _reference: Self) -> Exact<Self> {
        key
    }
}

/// The weights of glTF's cubic Hermite spline at `s`: value a, tangent a, value b, tangent b.
fn hermite(s: f32) -> [f32; 4] {
    let (s2, s3) = (s * s, s * s * s);
    [
        2.0 * s3 - 3.0 * s2 + 1.0,
        s3 - 2.0 * s2 + s,
        -2.0 * s3 + 3.0 * s2,
        s3 - s2,
    ]
}

impl Channel for DVec3 {
    type Stored = Vec3;
    fn stored(self) -> Vec3 {
        self.as_vec3()
    }
    fn stored_rate(self) -> Vec3 {
        self.as_vec3()
    }
    fn linear(a: Vec3, b: Vec3, s: f32) -> Self {
        a.lerp(b, s).as_dvec3()
    }
    fn cubic(a: (Vec3, Vec3), b: (Vec3, Vec3), span: f32, s: f32) -> Self {
        let [h0, h1, h2, h3] = hermite(s);
        (a.0 * h0 + a.1 * (span * h1) + b.0 * h2 + b.1 * (span * h3)).as_dvec3()
    }
    fn error(self, exact: Self) -> f64 {
        self.distance(exact)
    }
}

impl Channel for DQuat {
    type Stored = Quat;
    fn stored(self) -> Quat {
        self.as_quat().normalize()
    }
    fn stored_rate(self) -> Quat {
        self.as_quat()
    }
    fn linear(a: Quat, b: Quat, s: f32) -> Self {
        a.slerp(b, s).as_dquat()
    }
    fn cubic(a: (Quat, Quat), b: (Quat, Quat), span: f32, s: f32) -> Self {
        let [h0, h1, h2, h3] = hermite(s);
        let v = Vec4::from(a.0) * h0
            + Vec4::from(a.1) * (span * h1)
            + Vec4::from(b.0) * h2
            + Vec4::from(b.1) * (span * h3);
        Quat::from_vec4(v).normalize().as_dquat()
    }
    fn error(self, exact: Self) -> f64 {
        rotation_angle_between(self, exact).to_degrees()
    }
    fn aligned(self, reference: Self) -> Self {
        same_hemisphere(self, reference)
    }
    fn key_aligned(key: Exact<Self>, reference: Self) -> Exact<Self> {
        if key.value.dot(reference) < 0.0 {
            Exact {
                value: -key.value,
                rate: -key.rate,
            }
        } else {
            key
        }
    }
}

/// A channel's value with the arithmetic of a central difference.
trait Motionable: Channel + std::ops::Sub<Output = Self> + std::ops::Mul<f64, Output = Self> {}

impl<V: Channel + std::ops::Sub<Output = V> + std::ops::Mul<f64, Output = V>> Motionable for V {}

/// Appends a channel's values at the `u`s given.
type ValuesAt<'a, V> = dyn Fn(&[f64], &mut Vec<V>) + 'a;

/// The exact motion of one channel at any time: where on the path, then what there.
struct Motion<'a, V> {
    path: &'a Path,
    timing: Timing,
    duration: f64,
    value_at: Box<ValuesAt<'a, V>>,
}

impl<V: Motionable> Motion<'_, V> {
    /// The exact values at `times` (increasing), appended to `out`, with their time
    /// derivatives where `rates` (CUBICSPLINE's tangents; zero otherwise): the derivative by
    /// a central difference over a millionth of the duration, one-sided at the ends.
    fn exact_into(&self, times: &[f64], rates: bool, out: &mut Vec<Exact<V>>) {
        if !rates {
            let us = params_at_times(self.path, self.timing, times, self.duration);
            let mut values = Vec::with_capacity(us.len());
            (self.value_at)(&us, &mut values);
            out.extend(values.into_iter().map(|value| Exact {
                value,
                rate: value * 0.0,
            }));
            return;
        }
        let h = self.duration * 1e-6;
        let mut around = Vec::with_capacity(times.len() * 3);
        for &t in times {
            around.extend([(t - h).max(0.0), t, (t + h).min(self.duration)]);
        }
        let us = params_at_times(self.path, self.timing, &around, self.duration);
        let mut values = Vec::with_capacity(us.len());
        (self.value_at)(&us, &mut values);
        for (k, three) in values.chunks_exact(3).enumerate() {
            let value = three[1];
            let (before, after) = (three[0].aligned(value), three[2].aligned(value));
            let span = around[3 * k + 2] - around[3 * k];
            let rate = if span > 0.0 {
                (after - before) * (1.0 / span)
            } else {
                value * 0.0
            };
            out.push(Exact { value, rate });
        }
    }
}

/// The exact values of a channel from one key on, made in increasing time as far as asked.
struct Window<'a, V> {
    motion: &'a Motion<'a, V>,
    /// Whether the values carry their rates (CUBICSPLINE).
    rates: bool,
    /// The uniform key times.
    grid: &'a [f64],
    /// The check point of `values[0]`.
    first: usize,
    values: Vec<Exact<V>>,
}

impl<V: Motionable> Window<'_, V> {
    /// The time of check point `c`: step `c / CHECKS_PER_STEP` of the grid, and the part
    /// of the step after it.
    fn time(&self, c: usize) -> f64 {
        let (k, j) = (c / CHECKS_PER_STEP, c % CHECKS_PER_STEP);
        if j == 0 {
            return self.grid[k];
        }
        let (a, b) = (self.grid[k], self.grid[k + 1]);
        a + (b - a) * (j as f64 / CHECKS_PER_STEP as f64)
    }

    fn get(&mut self, c: usize) -> Exact<V> {
        let end = self.first + self.values.len();
        if c >= end {
            let last = (self.grid.len() - 1) * CHECKS_PER_STEP;
            let to = (c + 4 * CHECKS_PER_STEP).max(end + 512).min(last + 1);
            let times: Vec<f64> = (end..to).map(|c| self.time(c)).collect();
            self.motion.exact_into(&times, self.rates, &mut self.values);
        }
        self.values[c - self.first]
    }

    /// Forgets the values before check point `c`.
    fn start_at(&mut self, c: usize) {
        let drop = (c - self.first).min(self.values.len());
        self.values.drain(..drop);
        self.first = c;
    }
}

/// A key: its time, seconds, and the exact value there.
type Key<V> = (f64, Exact<V>);

/// Whether the interpolation between keys `ka` and `kb` leaves at most `tolerance` at the
/// check points `checks` (times between the keys, with the exact values there).
fn fits_between<V: Motionable>(
    ka: Key<V>,
    kb: Key<V>,
    interpolation: SamplerInterpolation,
    tolerance: f64,
    mut checks: impl Iterator<Item = Key<V>>,
) -> bool {
    let ((ta, ka), (tb, kb)) = (ka, kb);
    let kb = V::key_aligned(kb, ka.value);
    let span = (tb - ta) as f32;
    checks.all(|(t, x)| {
        let s = ((t - ta) / (tb - ta)) as f32;
        let interpolated = match interpolation {
            SamplerInterpolation::Linear => V::linear(ka.value.stored(), kb.value.stored(), s),
            SamplerInterpolation::Cubic => V::cubic(
                (ka.value.stored(), ka.rate.stored_rate()),
                (kb.value.stored(), kb.rate.stored_rate()),
                span,
                s,
            ),
        };
        interpolated.error(x.value) <= tolerance
    })
}

/// Whether keys at grid steps `a` and `b` leave at most `tolerance` at every check point
/// between them.
fn fits<V: Motionable>(
    window: &mut Window<'_, V>,
    interpolation: SamplerInterpolation,
    (a, b): (usize, usize),
    tolerance: f64,
) -> bool {
    let ka = (window.grid[a], window.get(a * CHECKS_PER_STEP));
    let kb = (window.grid[b], window.get(b * CHECKS_PER_STEP));
    let mut c = a * CHECKS_PER_STEP;
    let checks = std::iter::from_fn(|| {
        c += 1;
        (c < b * CHECKS_PER_STEP).then(|| (window.time(c), window.get(c)))
    });
    fits_between(ka, kb, interpolation, tolerance, checks)
}

/// The keys after `ka` up to and including `kb` that keep one step of the grid that does
/// not fit within the tolerance: the step halved until each part fits (the parts' keys at
/// their ends), where a part grows too short for `f32` key times, kept and reported.
fn cover_step<V: Motionable, const N: usize, F: Fn(V::Stored) -> [f32; N]>(
    motion: &Motion<'_, V>,
    (ka, kb): (Key<V>, Key<V>),
    interpolation: SamplerInterpolation,
    tolerance: f64,
    keys: &mut Stored<V, N, F>,
) {
    let (ta, tb) = (ka.0, kb.0);
    let times: Vec<f64> = (1..CHECKS_PER_STEP)
        .map(|j| ta + (tb - ta) * (j as f64 / CHECKS_PER_STEP as f64))
        .collect();
    let mut exact = Vec::with_capacity(times.len());
    let rates = interpolation == SamplerInterpolation::Cubic;
    motion.exact_into(&times, rates, &mut exact);
    let checks = times.iter().copied().zip(exact.iter().copied());
    // key times are f32 in the file: the middle is one, and keys closer than that cannot be
    let middle = f64::from(((ta + tb) / 2.0) as f32);
    if fits_between(ka, kb, interpolation, tolerance, checks) {
        keys.push(kb);
    } else if middle <= ta || middle >= tb || tb - ta < 4.0 * f64::from(f32::EPSILON) * tb.abs() {
        keys.over.add(ta);
        keys.push(kb);
    } else {
        let mut at_middle = Vec::with_capacity(1);
        motion.exact_into(&[middle], rates, &mut at_middle);
        let middle = (middle, at_middle[0]);
        cover_step(motion, (ka, middle), interpolation, tolerance, keys);
        cover_step(motion, (middle, kb), interpolation, tolerance, keys);
    }
}

/// The keys of a channel into `keys`, with the places where keys as close as `f32` times
/// allow still leave more than the tolerance.
fn choose<V: Motionable, const N: usize, F: Fn(V::Stored) -> [f32; N]>(
    motion: &Motion<'_, V>,
    grid: &[f64],
    interpolation: SamplerInterpolation,
    tolerance: f64,
    keys: &mut Stored<V, N, F>,
) {
    let last = grid.len() - 1;
    let mut window = Window {
        motion,
        rates: interpolation == SamplerInterpolation::Cubic,
        grid,
        first: 0,
        values: Vec::new(),
    };
    keys.push((grid[0], window.get(0)));
    let mut a = 0;
    while a < last {
        let reach = (a + MAX_SPAN_STEPS).min(last);
        if !fits(&mut window, interpolation, (a, a + 1), tolerance) {
            let ka = (grid[a], window.get(a * CHECKS_PER_STEP));
            let kb = (grid[a + 1], window.get((a + 1) * CHECKS_PER_STEP));
            cover_step(motion, (ka, kb), interpolation, tolerance, keys);
            window.start_at((a + 1) * CHECKS_PER_STEP);
            a += 1;
            continue;
        }
        // double while it fits, then bisect between the last fit and the first miss
        let (mut good, mut step) = (a + 1, 2);
        let mut bad = None;
        while good < reach {
            let probe = (a + step).min(reach);
            if fits(&mut window, interpolation, (a, probe), tolerance) {
                good = probe;
                step *= 2;
            } else {
                bad = Some(probe);
                break;
            }
        }
        if let Some(mut bad) = bad {
            while bad - good > 1 {
                let mid = good + (bad - good) / 2;
                if fits(&mut window, interpolation, (a, mid), tolerance) {
                    good = mid;
                } else {
                    bad = mid;
                }
            }
        }
        keys.push((grid[good], window.get(good * CHECKS_PER_STEP)));
        window.start_at(good * CHECKS_PER_STEP);
        a = good;
    }
}

/// The keys of one channel for `tolerance` (in the channel's units), LINEAR, or with
/// `cubic` whichever of LINEAR and CUBICSPLINE stores fewer numbers.
fn channel_keys<V, const N: usize>(
    motion: &Motion<'_, V>,
    grid: &[f64],
    tolerance: f64,
    cubic: bool,
    to_array: impl Fn(V::Stored) -> [f32; N],
) -> ChannelKeys<N>
where
    V: Motionable,
{
    // the key times as the file holds them (f32), so that each key's value is the exact
    // value at the time the file says
    let grid: Vec<f64> = grid.iter().map(|&t| f64::from(t as f32)).collect();
    let grid = grid.as_slice();
    let keyed = |cubic: bool| {
        let mut keys = Stored {
            cubic,
            to_array: &to_array,
            times: Vec::new(),
            values: Vec::new(),
            previous: None,
            over: OverTolerance::default(),
        };
        let interpolation = if cubic {
            SamplerInterpolation::Cubic
        } else {
            SamplerInterpolation::Linear
        };
        choose(motion, grid, interpolation, tolerance, &mut keys);
        keys.times.shrink_to_fit();
        keys.values.shrink_to_fit();
        (keys.times, keys.values, keys.over, interpolation)
    };
    let linear = keyed(false);
    let linear_keys = linear.0.len();
    let cubic = cubic.then(|| keyed(true));
    let cubic_keys = cubic.as_ref().map(|c| c.0.len());
    // a cubic key holds three values
    let chosen = match cubic {
        Some(c) if c.1.len() * N + c.0.len() < linear.1.len() * N + linear_keys => c,
        _ => linear,
    };
    let (times, values, over_tolerance, interpolation) = chosen;
    ChannelKeys {
        interpolation,
        times,
        values,
        uniform: grid.len(),
        linear_keys,
        cubic_keys,
        over_tolerance,
    }
}

/// The translation's keys: the curve point at each time.
pub(crate) fn translation_keys(
    path: &Path,
    timing: Timing,
    duration: f64,
    grid: &[f64],
    tolerance: f64,
    cubic: bool,
) -> ChannelKeys<3> {
    let motion = Motion {
        path,
        timing,
        duration,
        value_at: Box::new(|us: &[f64], out: &mut Vec<DVec3>| {
            out.extend(us.iter().map(|&u| path.position(u)));
        }),
    };
    channel_keys(&motion, grid, tolerance, cubic, |v: Vec3| v.to_array())
}

/// One method's rotation keys: the orientation after the model's axis map.
pub(crate) fn rotation_keys(
    orienter: &Orienter,
    to_canonical: DQuat,
    (timing, duration): (Timing, f64),
    grid: &[f64],
    tolerance_deg: f64,
    cubic: bool,
) -> ChannelKeys<4> {
    // the keys go along the path: what the method carries is made as they go
    let walk = std::cell::RefCell::new(orienter.walk());
    let walk = &walk;
    let motion = Motion {
        path: orienter.path(),
        timing,
        duration,
        value_at: Box::new(move |us: &[f64], out: &mut Vec<DQuat>| {
            let mut rotations = Vec::with_capacity(us.len());
            walk.borrow_mut().rotations_into(us, &mut rotations);
            out.extend(rotations.into_iter().map(|q| q * to_canonical));
        }),
    };
    channel_keys(&motion, grid, tolerance_deg, cubic, |q: Quat| q.to_array())
}
