//! Rank statistics of a Monte Carlo: Spearman's rank correlation (the Pearson correlation of
//! the ranks, ties given their mean rank) and an outcome's rate by input decile.

/// Ranks 1..n of `x`, ties at their mean rank.
pub fn ranks(x: &[f64]) -> Vec<f64> {
    let mut idx: Vec<usize> = (0..x.len()).collect();
    idx.sort_by(|&a, &b| x[a].total_cmp(&x[b]));
    let mut r = vec![0.0; x.len()];
    let mut i = 0;
    while i < idx.len() {
        let mut j = i;
        while j + 1 < idx.len() && x[idx[j + 1]] == x[idx[i]] {
            j += 1;
        }
        let mean = 0.5 * (i + j) as f64 + 1.0;
        for &k in &idx[i..=j] {
            r[k] = mean;
        }
        i = j + 1;
    }
    r
}

fn pearson(a: &[f64], b: &[f64]) -> Option<f64> {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    (saa > 0.0 && sbb > 0.0).then(|| sab / (saa * sbb).sqrt())
}

/// Spearman's rho over the pairs where both are finite (None: fewer than 3, or a constant).
pub fn spearman(x: &[f64], y: &[Option<f64>]) -> Option<f64> {
    let (a, b): (Vec<f64>, Vec<f64>) = x
        .iter()
        .zip(y)
        .filter_map(|(&a, b)| b.filter(|b| b.is_finite() && a.is_finite()).map(|b| (a, b)))
        .unzip();
    if a.len() < 3 {
        return None;
    }
    pearson(&ranks(&a), &ranks(&b))
}

/// Deciles of an input.
pub const BINS: usize = 10;

/// The rate of `hit` in each decile of `x` (cases sorted by x, split into ten equal counts;
/// None for an empty bin).
pub fn rate_by_decile(x: &[f64], hit: &[bool]) -> Vec<Option<f64>> {
    let mut idx: Vec<usize> = (0..x.len()).collect();
    idx.sort_by(|&a, &b| x[a].total_cmp(&x[b]).then(a.cmp(&b)));
    (0..BINS)
        .map(|k| {
            let (lo, hi) = (k * idx.len() / BINS, (k + 1) * idx.len() / BINS);
            let bin = &idx[lo..hi];
            (!bin.is_empty())
                .then(|| bin.iter().filter(|&&i| hit[i]).count() as f64 / bin.len() as f64)
        })
        .collect()
}
