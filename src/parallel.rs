//! Splitting CPU work over the machine's cores, results in order.
use std::ops::Range;

/// `f` over `0..n` cut into one contiguous range a core (at least `min_len` items each), run
/// on scoped threads; the results in range order. One range (no thread) when `n` is small.
pub(crate) fn map_ranges<T: Send>(n: usize, min_len: usize, f: impl Fn(Range<usize>) -> T + Sync) -> Vec<T> {
    let cores = std::thread::available_parallelism().map_or(1, |c| c.get());
    let parts = cores.min(n / min_len.max(1)).max(1);
    if parts == 1 {
        return vec![f(0..n)];
    }
    let bounds: Vec<Range<usize>> = (0..parts).map(|i| i * n / parts..(i + 1) * n / parts).collect();
    std::thread::scope(|s| {
        let handles: Vec<_> = bounds.iter().map(|r| s.spawn(|| f(r.clone()))).collect();
        handles
            .into_iter()
            .map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .collect()
    })
}

#[cfg(test)]
mod tests {
    #[test]
    fn ranges_cover_everything_in_order() {
        for n in [0, 1, 7, 1000, 1001] {
            let parts = super::map_ranges(n, 10, |r| r.collect::<Vec<_>>());
            let all: Vec<usize> = parts.into_iter().flatten().collect();
            assert_eq!(all, (0..n).collect::<Vec<_>>());
        }
    }
}
