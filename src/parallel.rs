//! Splitting CPU work over the machine's cores (rayon's global pool: `RAYON_NUM_THREADS`
//! threads, else one a core), results in order.
use rayon::prelude::*;
use std::ops::Range;

/// `f` over `0..n` cut into one contiguous range a pool thread (at least `min_len` items each),
/// run on the pool; the results in range order. One range, on this thread, when `n` is small.
pub(crate) fn map_ranges<T: Send>(n: usize, min_len: usize, f: impl Fn(Range<usize>) -> T + Sync) -> Vec<T> {
    let parts = rayon::current_num_threads().min(n / min_len.max(1)).max(1);
    if parts == 1 {
        return vec![f(0..n)];
    }
    (0..parts)
        .into_par_iter()
        .map(|i| f(i * n / parts..(i + 1) * n / parts))
        .collect()
}

/// `f(k)` for `k` in `0..n` on the pool, one task each, taken by whichever thread is free
/// (for items of uneven cost); the results in `k` order, whatever the number of threads.
pub(crate) fn map_each<T: Send>(n: usize, f: impl Fn(usize) -> T + Sync + Send) -> Vec<T> {
    (0..n).into_par_iter().with_max_len(1).map(f).collect()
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

    #[test]
    fn each_item_once_in_order_on_any_number_of_threads() {
        for threads in [1, 3] {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            for n in [0, 1, 7, 100] {
                // Uneven work: item k spins k² times.
                let got = pool.install(|| super::map_each(n, |k| (0..k * k).fold(k, |a, b| a ^ b)));
                let want: Vec<usize> = (0..n).map(|k| (0..k * k).fold(k, |a, b| a ^ b)).collect();
                assert_eq!(got, want, "{threads} threads, n = {n}");
            }
        }
    }
}
