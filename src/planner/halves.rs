//! Vectors of independent items made in two halves on two threads (`rayon::join`, whose
//! pool keeps its threads): the dense curves of the pre-elaboration, whose every point
//! depends only on its own span. The items are those of one serial pass, bit for bit.

use std::mem::MaybeUninit;
use std::ops::Range;

/// Items from this many on are made in two halves, here and in the output samples'
/// walk ([`super::sampling`]). Starting and joining a thread took about 30 us, but on the
/// 2-core VM the other core can take 0.1 ms to wake, and the half it wrote is then read
/// back across cores by the stages after: on the hood (14k samples) two halves of the
/// output were 0.1 ms faster in a fast spell and up to 0.8 ms slower in a slow one; on 415k
/// samples they were 4-7 % faster.
pub const PARALLEL_MIN_ITEMS: usize = 1 << 16;

/// The `n` items `items(0..n)` yields, made as `items(0..n / 2)` and `items(n / 2..n)` on
/// two threads from [`PARALLEL_MIN_ITEMS`] on. `items(range)` must yield the items of
/// `range`, `range.len()` of them: it panics with fewer, and more are not read.
pub fn collect<T, I>(n: usize, items: impl Fn(Range<usize>) -> I + Sync) -> Vec<T>
where
    T: Send,
    I: Iterator<Item = T>,
{
    let split = if n >= PARALLEL_MIN_ITEMS { n / 2 } else { n };
    let write = |range: Range<usize>, slots: &mut [MaybeUninit<T>]| {
        let mut written = 0;
        for (slot, item) in slots.iter_mut().zip(items(range.clone())) {
            slot.write(item);
            written += 1;
        }
        assert_eq!(written, range.len(), "fewer items than asked for");
    };
    let mut out = Vec::with_capacity(n);
    let (head, tail) = out.spare_capacity_mut()[..n].split_at_mut(split);
    if tail.is_empty() {
        write(0..split, head);
    } else {
        rayon::join(|| write(0..split, head), || write(split..n, tail));
    }
    // SAFETY: `write` wrote every slot of both halves (it asserts so, and a panic in
    // either leaves the length at 0).
    unsafe { out.set_len(n) };
    out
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
    #[should_panic(expected = "fewer items")]
    fn a_half_short_of_items_panics() {
        let _ = collect(PARALLEL_MIN_ITEMS, |r: Range<usize>| r.skip(1));
    }
}
