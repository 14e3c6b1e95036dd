//! Vectors filled in runs on the pool's threads (`rayon`, whose pool keeps its threads),
//! each run writing its own stretch of one vector in place: the dense curves of the
//! pre-elaboration, the cascade's output, the output samples and the joint path. The items
//! are those of one serial pass, bit for bit.
//!
//! Written here once: [`Filling`] hands out the spare capacity of a vector as [`Slots`],
//! one per run, that count what they are given; the vector's length is set only when the
//! runs together wrote every slot, so a run that stops short (an error, a panic, a bug)
//! leaves an empty vector, never an uninitialised item.

use std::mem::MaybeUninit;
use std::ops::Range;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Items from this many on are made in two halves, here and in the output samples'
/// walk ([`super::sampling`]): the other core can be slow to wake, and the half it wrote is
/// then read back across cores by the stages after, so short vectors are faster on one
/// thread (`docs/performance.md`).
pub const PARALLEL_MIN_ITEMS: usize = 1 << 16;

/// Where a vector of `n` items is cut in two: its middle from [`PARALLEL_MIN_ITEMS`] on,
/// else `n` (one run).
pub fn middle(n: usize, min: usize) -> usize {
    if n >= min { n / 2 } else { n }
}

/// A vector of `n` items being filled in runs ([`Filling::runs`]), then
/// [`Filling::finish`]ed.
pub struct Filling<T> {
    out: Vec<T>,
    n: usize,
    written: AtomicUsize,
}

/// The slots of one run of a [`Filling`], written in order by [`Slots::push`].
pub struct Slots<'a, T> {
    slots: &'a mut [MaybeUninit<T>],
    first: usize,
    written: usize,
    total: &'a AtomicUsize,
}

impl<T> Filling<T> {
    /// Room for `n` items.
    pub fn new(n: usize) -> Self {
        Self {
            out: Vec::with_capacity(n),
            n,
            written: AtomicUsize::new(0),
        }
    }

    /// The slots cut at `cuts` (increasing, within `0..=n`): `0..cuts[0]`, `cuts[0]..cuts[1]`,
    /// ..., `cuts[last]..n`; empty runs are left out.
    pub fn runs(&mut self, cuts: &[usize]) -> Vec<Slots<'_, T>> {
        let total = &self.written;
        let mut rest = &mut self.out.spare_capacity_mut()[..self.n];
        let mut first = 0;
        let mut out = Vec::with_capacity(cuts.len() + 1);
        for end in cuts.iter().copied().chain([self.n]) {
            let end = end.clamp(first, self.n);
            let (run, tail) = rest.split_at_mut(end - first);
            if !run.is_empty() {
                out.push(Slots {
                    slots: run,
                    first,
                    written: 0,
                    total,
                });
            }
            (rest, first) = (tail, end);
        }
        out
    }

    /// The vector, once every slot is written; panics otherwise (with `what`).
    pub fn finish(mut self, what: &str) -> Vec<T> {
        let written = self.written.load(Ordering::Acquire);
        assert_eq!(written, self.n, "{what}: fewer items written than slots");
        // SAFETY: every run's slots count the items pushed into them, in order from their
        // first slot, and add the count when dropped (which the borrow of `runs` ended
        // before this call); the runs do not overlap and cover `0..n`, so `n` written
        // means every slot holds an item.
        unsafe { self.out.set_len(self.n) };
        self.out
    }
}

impl<T> Slots<'_, T> {
    /// The next slot's item; panics when the run is full.
    #[inline]
    pub fn push(&mut self, item: T) {
        self.slots[self.written].write(item);
        self.written += 1;
    }

    /// The index of the run's first slot in the whole vector.
    pub fn first(&self) -> usize {
        self.first
    }

    /// The run's slots, written or not.
    pub fn len(&self) -> usize {
        self.slots.len()
    }

    /// Whether the run has no slot (never so for the runs [`Filling::runs`] gives).
    pub fn is_empty(&self) -> bool {
        self.slots.is_empty()
    }

    /// The slots still to write.
    pub fn left(&self) -> usize {
        self.slots.len() - self.written
    }
}

impl<T> Drop for Slots<'_, T> {
    fn drop(&mut self) {
        self.total.fetch_add(self.written, Ordering::Release);
    }
}

/// `work(run)` for each run, the first on this thread and the others on the pool; the
/// results in the runs' order. One run stays on this thread alone: a rayon scope, even
/// with nothing spawned, runs its body on the pool and wakes it.
pub fn on_threads<S: Send, R: Send>(runs: Vec<S>, work: impl Fn(S) -> R + Sync) -> Vec<R> {
    let mut runs = runs.into_iter();
    let Some(first) = runs.next() else {
        return Vec::new();
    };
    let rest: Vec<S> = runs.collect();
    match rest.len() {
        0 => return vec![work(first)],
        1 => {
            let second = rest.into_iter().next().expect("one run");
            let (a, b) = rayon::join(|| work(first), || work(second));
            return vec![a, b];
        }
        _ => {}
    }
    let mut results: Vec<Option<R>> = (0..=rest.len()).map(|_| None).collect();
    let (head, tail) = results.split_at_mut(1);
    let work = &work;
    rayon::scope(|scope| {
        for (run, slot) in rest.into_iter().zip(tail.iter_mut()) {
            scope.spawn(move |_| *slot = Some(work(run)));
        }
        head[0] = Some(work(first));
    });
    results
        .into_iter()
        .map(|r| r.expect("every run ran"))
        .collect()
}

/// The `n` items `items(0..n)` yields, made as `items(0..n / 2)` and `items(n / 2..n)` on
/// two threads from [`PARALLEL_MIN_ITEMS`] on. `items(range)` must yield the items of
/// `range`, `range.len()` of them: it panics with fewer, and more are not read.
pub fn collect<T, I>(n: usize, items: impl Fn(Range<usize>) -> I + Sync) -> Vec<T>
where
    T: Send,
    I: Iterator<Item = T>,
{
    let mut out = Filling::new(n);
    let runs = out.runs(&[middle(n, PARALLEL_MIN_ITEMS)]);
    on_threads(runs, |mut slots| {
        let range = slots.first()..slots.first() + slots.len();
        for item in items(range).take(slots.len()) {
            slots.push(item);
        }
    });
    out.finish("halves::collect")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_halves_give_the_items_of_one_pass_in_order() {
        for n in [
            0,
            1,
            7,
            PARALLEL_MIN_ITEMS - 1,
            PARALLEL_MIN_ITEMS,
            3 * PARALLEL_MIN_ITEMS + 1,
        ] {
            let item = |k: usize| (k as f64 * 0.37).sin();
            let got = collect(n, |r| r.map(item));
            let want: Vec<f64> = (0..n).map(item).collect();
            assert_eq!(got, want, "{n}");
        }
    }

    #[test]
    fn runs_cover_the_vector_and_empty_ones_are_left_out() {
        let mut f = Filling::<usize>::new(10);
        let runs = f.runs(&[0, 3, 3, 7]);
        let spans: Vec<(usize, usize)> = runs.iter().map(|r| (r.first(), r.len())).collect();
        assert_eq!(spans, [(0, 3), (3, 4), (7, 3)]);
        let firsts = on_threads(runs, |mut r| {
            for k in 0..r.len() {
                r.push(r.first() + k);
            }
            r.first()
        });
        assert_eq!(firsts, [0, 3, 7]);
        assert_eq!(f.finish("test"), (0..10).collect::<Vec<_>>());
    }

    #[test]
    #[should_panic(expected = "fewer items written")]
    fn a_run_that_stops_short_leaves_no_vector() {
        let mut f = Filling::<String>::new(4);
        let runs = f.runs(&[2]);
        on_threads(runs, |mut r| {
            if r.first() == 0 {
                r.push("a".into());
            }
        });
        let _ = f.finish("test");
    }

    #[test]
    #[should_panic(expected = "fewer items")]
    fn a_half_short_of_items_panics() {
        let _ = collect(PARALLEL_MIN_ITEMS, |r: Range<usize>| r.skip(1));
    }
}
