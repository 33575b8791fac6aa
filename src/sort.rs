//! One sort for the crate's own sorting by a float key.
//!
//! Every `sort_by` closure is its own copy of the standard library's sort (several KB of
//! WebAssembly each; five of them were ~25 KB of the package). In WebAssembly, [`by_key`] sorts
//! any `Vec` through one shared, non-generic sort of `(key, index)` pairs ([`shared`]), with the
//! index breaking ties, so the order is exactly that of a stable sort by the key (in
//! [`f64::total_cmp`] order). Natively, where size does not matter, it is that stable sort
//! (`sort_by`, without the extra key array: ~2% of a tessellation's instructions).

/// Which way [`by_key`] sorts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Dir {
    Ascending,
    Descending,
}

/// Sorts `v` by `key` (in [`f64::total_cmp`] order, or its reverse), stably: items with equal
/// keys keep their order.
pub(crate) fn by_key<T>(v: &mut Vec<T>, dir: Dir, key: impl Fn(&T) -> f64) {
    if cfg!(target_arch = "wasm32") {
        shared(v, dir, key);
    } else {
        v.sort_by(|a, b| order(key(a), key(b), dir));
    }
}

/// [`by_key`] ascending for index lists, through one instantiation for all callers (the .wasm
/// budget).
pub(crate) fn indices_by(v: &mut Vec<u32>, key: &dyn Fn(u32) -> f64) {
    by_key(v, Dir::Ascending, |&i| key(i));
}

/// [`by_key`] through the one shared sort.
fn shared<T>(v: &mut Vec<T>, dir: Dir, key: impl Fn(&T) -> f64) {
    if v.len() < 2 {
        return;
    }
    let mut keyed: Vec<(f64, usize)> = v.iter().enumerate().map(|(i, x)| (key(x), i)).collect();
    sort_keyed(&mut keyed, dir);
    let mut items: Vec<Option<T>> = std::mem::take(v).into_iter().map(Some).collect();
    *v = keyed.iter().filter_map(|&(_, i)| items.get_mut(i).and_then(Option::take)).collect();
}

/// The one sort: by key, then by index (so no two entries compare equal and an unstable sort
/// gives the stable order).
#[inline(never)]
fn sort_keyed(keyed: &mut [(f64, usize)], dir: Dir) {
    keyed.sort_unstable_by(|a, b| order(a.0, b.0, dir).then(a.1.cmp(&b.1)));
}

/// How [`by_key`] orders two keys.
#[inline(always)]
fn order(a: f64, b: f64, dir: Dir) -> std::cmp::Ordering {
    let o = a.total_cmp(&b);
    if dir == Dir::Descending {
        o.reverse()
    } else {
        o
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_order_as_a_stable_sort() {
        // Many ties (keys from a small set incl. -0, 0, NaN and infinities), the tag records
        // the original position: the result must equal `sort_by`'s (stable) exactly.
        let keys = [0.0, -0.0, 1.5, -2.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1.5, 1e-300];
        let mut seed = 12345u64;
        for n in [0, 1, 2, 3, 7, 20, 33, 200, 1000] {
            let v: Vec<(f64, usize)> = (0..n)
                .map(|i| {
                    seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                    (keys[(seed >> 33) as usize % keys.len()], i)
                })
                .collect();
            for dir in [Dir::Ascending, Dir::Descending] {
                let bits =
                    |w: &[(f64, usize)]| w.iter().map(|x| (x.0.to_bits(), x.1)).collect::<Vec<_>>();
                // The standard library's stable sort (descending: ties still first-come).
                let mut std = v.clone();
                match dir {
                    Dir::Ascending => std.sort_by(|a, b| a.0.total_cmp(&b.0)),
                    Dir::Descending => std.sort_by(|a, b| b.0.total_cmp(&a.0)),
                }
                let (mut ours, mut wasm) = (v.clone(), v.clone());
                by_key(&mut ours, dir, |x| x.0);
                shared(&mut wasm, dir, |x| x.0);
                assert_eq!(bits(&ours), bits(&std), "n = {n}, {dir:?}");
                assert_eq!(bits(&wasm), bits(&std), "shared sort, n = {n}, {dir:?}");
            }
        }
    }
}
