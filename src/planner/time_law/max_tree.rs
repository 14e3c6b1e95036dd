//! The largest value over a range of a fixed sequence in O(log n): an iterative segment
//! tree (leaves at n..2n, node i the larger of 2i and 2i + 1). A ramp's check asks the
//! largest curvature over some 24 stretches a try, a few tries a ramp, on parts with
//! thousands of corners and ramps a metre long: a scan of each stretch cost seconds.
//! Written out rather than taken from a crate: it is a dozen lines.

pub(super) struct MaxTree {
    n: usize,
    node: Vec<f64>,
}

impl MaxTree {
    pub fn new(values: &[f64]) -> Self {
        let n = values.len();
        let mut node = vec![f64::NEG_INFINITY; 2 * n];
        node[n..].copy_from_slice(values);
        for i in (1..n).rev() {
            node[i] = node[2 * i].max(node[2 * i + 1]);
        }
        Self { n, node }
    }

    /// The largest of values `lo..hi` (NEG_INFINITY if empty).
    pub fn max(&self, lo: usize, hi: usize) -> f64 {
        let (mut l, mut r) = (lo.min(self.n) + self.n, hi.min(self.n) + self.n);
        let mut out = f64::NEG_INFINITY;
        while l < r {
            if l & 1 == 1 {
                out = out.max(self.node[l]);
                l += 1;
            }
            if r & 1 == 1 {
                r -= 1;
                out = out.max(self.node[r]);
            }
            l >>= 1;
            r >>= 1;
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_range_s_maximum_is_the_scan_s() {
        for n in [0usize, 1, 2, 3, 7, 16, 33] {
            let values: Vec<f64> = (0..n).map(|i| ((i * 37 % 11) as f64).sin()).collect();
            let tree = MaxTree::new(&values);
            for lo in 0..=n {
                for hi in lo..=n + 2 {
                    let scan = values[lo..hi.min(n)]
                        .iter()
                        .copied()
                        .fold(f64::NEG_INFINITY, f64::max);
                    assert_eq!(tree.max(lo, hi), scan, "n {n} {lo}..{hi}");
                }
            }
        }
    }
}
