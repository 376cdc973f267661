//! Work shared among scoped threads, with results in the order of the items: what each
//! thread makes depends only on its items, so the parts read in order are the same for any
//! number of threads (and the same as doing all the work on one). On the web, which has no
//! threads, and wherever the system will not start one, the caller does the work itself.

use std::ops::Range;

/// What `work` appends for the items `0..count`, as parts in order: the items are cut into
/// `threads` runs of consecutive ones, each worked on by a thread of its own (the first by
/// the caller, while the others work). Fewer than `min_items` items (or one thread) are
/// worked on here, in one part. A thread that panics passes its panic on to the caller.
///
/// # Examples
///
/// ```
/// use pathfollow_core::parallel::in_order;
///
/// let squares = |range: std::ops::Range<usize>, out: &mut Vec<usize>| {
///     out.extend(range.map(|i| i * i))
/// };
/// let parts = in_order(10, 3, 2, squares);
/// assert_eq!(parts.concat(), (0..10).map(|i| i * i).collect::<Vec<_>>());
/// ```
pub fn in_order<R: Send>(
    count: usize,
    threads: usize,
    min_items: usize,
    work: impl Fn(Range<usize>, &mut Vec<R>) + Sync,
) -> Vec<Vec<R>> {
    let mut first = Vec::new();
    if threads <= 1 || count < min_items.max(2) || cfg!(target_arch = "wasm32") {
        work(0..count, &mut first);
        return vec![first];
    }
    let share = count.div_ceil(threads);
    // as many threads as there are shares (8 shares of 3 leave 20 items with 7)
    let threads = count.div_ceil(share);
    let work = &work;
    std::thread::scope(|scope| {
        let others: Vec<_> = (1..threads)
            .map(|k| {
                let range = k * share..((k + 1) * share).min(count);
                // a thread the system will not start leaves its share to this one
                std::thread::Builder::new()
                    .name("pathfollow worker".into())
                    .spawn_scoped(scope, {
                        let range = range.clone();
                        move || {
                            let mut part = Vec::new();
                            work(range, &mut part);
                            part
                        }
                    })
                    .map_err(|_| range)
            })
            .collect();
        work(0..share.min(count), &mut first);
        let mut parts = vec![first];
        parts.extend(others.into_iter().map(|other| {
            match other {
                Ok(thread) => thread
                    .join()
                    .unwrap_or_else(|panic| std::panic::resume_unwind(panic)),
                Err(range) => {
                    let mut part = Vec::new();
                    work(range, &mut part);
                    part
                }
            }
        }));
        parts
    })
}

/// Fills `out` in place, `width` values an item: `work(first, part)` fills the values of the
/// items from `first` on (`part.len() / width` of them), the items cut into `threads` runs
/// of consecutive ones, each on a thread of its own (the first by the caller). Fewer than
/// `min_items` items (or one thread) are filled here in one call. Nothing is gathered or
/// copied afterwards: for results as large as their inputs (a million positions). A thread
/// the system will not start leaves its run to the caller; a thread that panics passes its
/// panic on.
///
/// # Examples
///
/// ```
/// use pathfollow_core::parallel::in_place;
///
/// let mut out = vec![0.0; 2 * 10];
/// in_place(&mut out, 2, 3, 2, |first, part| {
///     for (k, pair) in part.chunks_exact_mut(2).enumerate() {
///         let i = (first + k) as f64;
///         pair.copy_from_slice(&[i, i * i]);
///     }
/// });
/// assert_eq!(out[14..16], [7.0, 49.0]);
/// ```
///
/// # Panics
///
/// Where `out` is not a whole number of items of `width` values.
pub fn in_place<T: Send>(
    out: &mut [T],
    width: usize,
    threads: usize,
    min_items: usize,
    work: impl Fn(usize, &mut [T]) + Sync,
) {
    let width = width.max(1);
    assert_eq!(out.len() % width, 0, "a whole number of items of {width}");
    let count = out.len() / width;
    if threads <= 1 || count < min_items.max(2) || cfg!(target_arch = "wasm32") {
        work(0, out);
        return;
    }
    let share = count.div_ceil(threads);
    let work = &work;
    std::thread::scope(|scope| {
        let mut parts = out
            .chunks_mut(share * width)
            .enumerate()
            .map(|(k, part)| (k * share, part));
        let (_, first) = parts.next().expect("two items or more");
        // each thread is given its run once it has started: a run whose thread the system
        // will not start stays with the caller
        let mut mine = Vec::new();
        let mut others = Vec::new();
        for (start, part) in parts {
            let (give, take) = std::sync::mpsc::channel::<(usize, &mut [T])>();
            let thread = std::thread::Builder::new()
                .name("pathfollow worker".into())
                .spawn_scoped(scope, move || {
                    if let Ok((start, part)) = take.recv() {
                        work(start, part);
                    }
                });
            match thread {
                Ok(thread) => match give.send((start, part)) {
                    Ok(()) => others.push(thread),
                    Err(std::sync::mpsc::SendError(run)) => mine.push(run),
                },
                Err(_) => mine.push((start, part)),
            }
        }
        work(0, first);
        for (start, part) in mine {
            work(start, part);
        }
        for other in others {
            other
                .join()
                .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
        }
    });
}

/// `f` of every item, in order: a few large, independent jobs (one per orientation method)
/// taken one at a time by as many threads as there are cores, each job by the next thread
/// free, so that no more jobs are under way at once (nor hold their memory) than there are
/// cores to run them. On the web, and where the system will not start a thread, the caller
/// does the work itself.
///
/// # Examples
///
/// ```
/// use pathfollow_core::parallel::map_each;
///
/// assert_eq!(map_each(&[1, 2, 3], |x| x * 10), [10, 20, 30]);
/// ```
pub fn map_each<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let cores = std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get);
    let threads = cores.min(items.len());
    if threads <= 1 || cfg!(target_arch = "wasm32") {
        return items.iter().map(f).collect();
    }
    let next = std::sync::atomic::AtomicUsize::new(0);
    // each thread takes the next job until none is left, keeping what it made by index
    let take = || {
        let mut made = Vec::new();
        loop {
            let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let Some(item) = items.get(i) else {
                return made;
            };
            made.push((i, f(item)));
        }
    };
    let mut made: Vec<(usize, R)> = std::thread::scope(|scope| {
        let others: Vec<_> = (1..threads)
            .filter_map(|_| {
                std::thread::Builder::new()
                    .name("pathfollow worker".into())
                    .spawn_scoped(scope, take)
                    .ok()
            })
            .collect();
        let mut made = take();
        for other in others {
            made.extend(
                other
                    .join()
                    .unwrap_or_else(|panic| std::panic::resume_unwind(panic)),
            );
        }
        made
    });
    made.sort_unstable_by_key(|(i, _)| *i);
    made.into_iter().map(|(_, r)| r).collect()
}

/// `a()` and `b()`, `a` on a thread of its own while the caller does `b`, where there are
/// cores (one job that keeps a core busy beside another that leaves it idle at times); on
/// the web, with one core, and where the system will not start a thread, the caller does
/// both, `a` first.
///
/// # Examples
///
/// ```
/// use pathfollow_core::parallel::join;
///
/// assert_eq!(join(|| 1 + 1, || "two"), (2, "two"));
/// ```
pub fn join<A: Send, B>(a: impl FnOnce() -> A + Send, b: impl FnOnce() -> B) -> (A, B) {
    let cores = std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get);
    if cores <= 1 || cfg!(target_arch = "wasm32") {
        let a = a();
        return (a, b());
    }
    // `a` is taken by whoever runs it: the thread, or this one where none would start
    let a = std::sync::Mutex::new(Some(a));
    let run_a = || {
        a.lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .take()
            .map(|a| a())
    };
    std::thread::scope(|scope| {
        let other = std::thread::Builder::new()
            .name("pathfollow worker".into())
            .spawn_scoped(scope, run_a);
        let b = b();
        let from_other = other.ok().and_then(|thread| {
            thread
                .join()
                .unwrap_or_else(|panic| std::panic::resume_unwind(panic))
        });
        match from_other.or_else(run_a) {
            Some(a) => (a, b),
            None => unreachable!("`a` runs once, here or on the thread"),
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn in_place_fills_the_same_values_on_any_number_of_threads() {
        let fill = |threads: usize, count: usize| {
            let mut out = vec![u64::MAX; 3 * count];
            in_place(&mut out, 3, threads, 10, |first, part| {
                for (k, item) in part.chunks_exact_mut(3).enumerate() {
                    let i = (first + k) as u64;
                    item.copy_from_slice(&[i, i * i, i % 7]);
                }
            });
            out
        };
        for count in [0, 1, 9, 10, 11, 1000, 1001] {
            let alone = fill(1, count);
            assert!(alone.iter().all(|&v| v != u64::MAX));
            for threads in [2, 3, 8, 2000] {
                assert_eq!(
                    fill(threads, count),
                    alone,
                    "{count} items, {threads} threads"
                );
            }
        }
    }
}
