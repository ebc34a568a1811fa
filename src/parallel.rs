//! Deterministic parallel loops over grid rows.
//!
//! Every parallel kernel in `settle` iterates over *rows* (fixed `j, k`, all `i`), so that each
//! output value is computed by exactly one task in a fixed order. Reductions are done per row and
//! the row partials are then combined serially, in row order: the result is bit-for-bit the same
//! whatever the number of threads.

use rayon::prelude::*;

/// Below this many cells a kernel runs serially: the scheduling overhead of rayon is larger than
/// the work on the coarse multigrid levels.
pub const PARALLEL_THRESHOLD: usize = 16_384;

/// The rows `j_range × k_range` (inclusive ranges), numbered `r = (j - j0) + nj (k - k0)`.
#[derive(Clone, Copy)]
struct Rows {
    j0: usize,
    k0: usize,
    nj: usize,
    count: usize,
}

impl Rows {
    fn new((j0, j1): (usize, usize), (k0, k1): (usize, usize)) -> Self {
        let empty = j1 < j0 || k1 < k0;
        let nj = if empty { 1 } else { j1 - j0 + 1 };
        let count = if empty { 0 } else { nj * (k1 - k0 + 1) };
        Rows { j0, k0, nj, count }
    }

    #[inline(always)]
    fn at(self, r: usize) -> (usize, usize) {
        (self.j0 + r % self.nj, self.k0 + r / self.nj)
    }
}

/// Calls `body(j, k)` for every row in `j_range × k_range`, in parallel when `cells` is large.
pub fn for_each_row<F>(j_range: (usize, usize), k_range: (usize, usize), cells: usize, body: F)
where
    F: Fn(usize, usize) + Sync + Send,
{
    // A vector of `()` does not allocate.
    map_rows(j_range, k_range, cells, body);
}

/// Like [`for_each_row`], with a scratch buffer of `scratch_len` values per task (its contents
/// on entry are unspecified; the body must overwrite what it reads).
pub fn for_each_row_with_scratch<F>(
    j_range: (usize, usize),
    k_range: (usize, usize),
    cells: usize,
    scratch_len: usize,
    body: F,
) where
    F: Fn(usize, usize, &mut [f64]) + Sync + Send,
{
    let rows = Rows::new(j_range, k_range);
    let run = |scratch: &mut Vec<f64>, r: usize| {
        let (j, k) = rows.at(r);
        body(j, k, scratch)
    };
    let rows = rows.count;
    if cells >= PARALLEL_THRESHOLD {
        (0..rows)
            .into_par_iter()
            .for_each_init(|| vec![0.0; scratch_len], run);
    } else {
        let mut scratch = vec![0.0; scratch_len];
        (0..rows).for_each(|r| run(&mut scratch, r));
    }
}

/// Maps every row to a partial value with `body(j, k)` and returns the partials in row order.
pub fn map_rows<T, F>(
    j_range: (usize, usize),
    k_range: (usize, usize),
    cells: usize,
    body: F,
) -> Vec<T>
where
    T: Send,
    F: Fn(usize, usize) -> T + Sync + Send,
{
    let rows = Rows::new(j_range, k_range);
    let run = |r: usize| {
        let (j, k) = rows.at(r);
        body(j, k)
    };
    let rows = rows.count;
    if cells >= PARALLEL_THRESHOLD {
        (0..rows).into_par_iter().map(run).collect()
    } else {
        (0..rows).map(run).collect()
    }
}

/// Sum of row partials, combined serially in row order (deterministic).
pub fn sum_rows<F>(j_range: (usize, usize), k_range: (usize, usize), cells: usize, body: F) -> f64
where
    F: Fn(usize, usize) -> f64 + Sync + Send,
{
    map_rows(j_range, k_range, cells, body).iter().sum()
}

/// Maximum of row partials (max is exact, so any order gives the same result).
pub fn max_rows<F>(j_range: (usize, usize), k_range: (usize, usize), cells: usize, body: F) -> f64
where
    F: Fn(usize, usize) -> f64 + Sync + Send,
{
    map_rows(j_range, k_range, cells, body)
        .into_iter()
        .fold(0.0, f64::max)
}

/// A raw pointer into a field's storage that row tasks may share.
///
/// Safety contract: tasks write only to disjoint locations (each row writes its own cells, or a
/// red-black sweep writes only cells of one colour while reading only cells of the other), so no
/// location is written by two tasks or read while another task writes it.
#[derive(Clone, Copy)]
pub struct SharedMut(*mut f64);

// SAFETY: see the contract above; the pointer is only dereferenced under it.
unsafe impl Send for SharedMut {}
// SAFETY: as above.
unsafe impl Sync for SharedMut {}

impl SharedMut {
    pub fn new(data: &mut [f64]) -> Self {
        SharedMut(data.as_mut_ptr())
    }

    /// Reads the value at `index`.
    ///
    /// # Safety
    /// `index` is in bounds of the slice this was made from, and no other task writes it now.
    #[inline(always)]
    pub unsafe fn get(self, index: usize) -> f64 {
        *self.0.add(index)
    }

    /// The `len` values from `start` as a mutable slice.
    ///
    /// # Safety
    /// The range is in bounds, and no other task reads or writes it while the slice lives.
    #[inline(always)]
    #[allow(clippy::mut_from_ref)]
    pub unsafe fn row<'a>(self, start: usize, len: usize) -> &'a mut [f64] {
        std::slice::from_raw_parts_mut(self.0.add(start), len)
    }

    /// Writes the value at `index`.
    ///
    /// # Safety
    /// `index` is in bounds, and no other task reads or writes it now.
    #[inline(always)]
    pub unsafe fn set(self, index: usize, value: f64) {
        *self.0.add(index) = value;
    }
}

/// Inclusive padded index ranges along x, y, z.
pub type IndexBox = [(usize, usize); 3];

/// Number of points in `range`.
fn box_points(range: IndexBox) -> usize {
    range
        .iter()
        .map(|&(lo, hi)| (hi + 1).saturating_sub(lo))
        .product()
}

/// Calls `body(n)` for the linear index `n` of every point of `range` in a padded array of
/// `dims`, rows in parallel when the box is large (each row is one task, in order).
pub fn for_each_point<F>(dims: [usize; 3], range: IndexBox, body: F)
where
    F: Fn(usize) + Sync + Send,
{
    let points = box_points(range);
    let (lo, hi) = range[0];
    for_each_row(range[1], range[2], points, |j, k| {
        let row = dims[0] * (j + dims[1] * k);
        for i in lo..=hi {
            body(row + i);
        }
    });
}

/// Calls `body(n, [i, j, k])` for every point of `range` (linear index and padded indices).
pub fn for_each_indexed_point<F>(dims: [usize; 3], range: IndexBox, body: F)
where
    F: Fn(usize, [usize; 3]) + Sync + Send,
{
    let points = box_points(range);
    let (lo, hi) = range[0];
    for_each_row(range[1], range[2], points, |j, k| {
        let row = dims[0] * (j + dims[1] * k);
        for i in lo..=hi {
            body(row + i, [i, j, k]);
        }
    });
}

/// Sum over the points of `range` of `body(n)`, combined per row and then in row order.
pub fn sum_points<F>(dims: [usize; 3], range: IndexBox, body: F) -> f64
where
    F: Fn(usize) -> f64 + Sync + Send,
{
    let points = box_points(range);
    let (lo, hi) = range[0];
    sum_rows(range[1], range[2], points, |j, k| {
        let row = dims[0] * (j + dims[1] * k);
        (lo..=hi).map(|i| body(row + i)).sum()
    })
}
