//! Did-you-mean suggestions for unknown keys.

use super::ATTRIBUTE_NAMES;

/// The nearest attribute name to `key`, if it is close enough to be a likely typo.
///
/// Comparison ignores case and accepts a missing `trimcurves.` prefix (`nloops`).
#[must_use]
pub fn suggest(key: &str) -> Option<&'static str> {
    let lower = key.to_ascii_lowercase();
    let mut best: Option<(usize, &'static str)> = None;
    for name in ATTRIBUTE_NAMES {
        let mut d = levenshtein(&lower, &name.to_ascii_lowercase());
        if let Some(short) = name.strip_prefix("trimcurves.") {
            // `nloops`, `trim.nloops`, `trimcurves_nloops`: compare the part after the prefix.
            let (prefix, key_short) = match lower.rsplit_once(['.', '_', ':', '/']) {
                Some((p, k)) if p.starts_with("trim") => (p, k),
                _ => ("", lower.as_str()),
            };
            d = d.min(levenshtein(key_short, short) + usize::from(prefix != "trimcurves"));
        }
        if best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, name));
        }
    }
    let (d, name) = best?;
    // About one edit per three characters, and never a name that shares nothing with the key
    // (`x` is not a typo of `P`).
    let allowed = (name.len().max(key.len()) / 3).max(1);
    let shared = name.len().min(key.len()) > d || name.eq_ignore_ascii_case(key);
    (d <= allowed && shared).then_some(name)
}

fn levenshtein(a: &str, b: &str) -> usize {
    // Keys can be arbitrarily long: compare at most 64 characters.
    let a: Vec<char> = a.chars().take(64).collect();
    let b: Vec<char> = b.chars().take(64).collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for (i, ca) in a.iter().enumerate() {
        cur[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let cost = usize::from(ca != cb);
            cur[j + 1] = (prev[j] + cost).min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}
