//! A uniform grid of square (D = 2) or cubic (D = 3) cells over a box, and item
//! indices sorted into its cells by counting sort: the spatial index behind the
//! neighbour searches of dem-core (sphere centres in space) and terrain-import
//! (sphere centres, discs and triangles in plan).
//!
//! **Cells.** A [`GridShape`] has an origin o, a cell side h and nₖ cells along each
//! axis k. Cell c = (c₀, c₁, …) covers oₖ + cₖ·h ≤ xₖ < oₖ + (cₖ + 1)·h. A point's
//! cell along axis k is ⌊(xₖ − oₖ)·h⁻¹⌋ (h⁻¹ = 1/h rounded once, so every query
//! and the grid's own extent round alike), clamped into 0..nₖ by
//! [`GridShape::cell_of`] (points outside the box fall into its border cells) or
//! refused by [`GridShape::cell_within`]. Cells are numbered with axis 0 fastest:
//! k = c₀ + n₀·(c₁ + n₁·c₂).
//!
//! **Items.** [`CellGrid`] lists item indices per cell in compressed rows: cell k holds
//! `items[start[k]..start[k + 1]]`. Filling is a counting sort (count per cell,
//! prefix sum, then each index placed at its cell's next slot), O(N + cells), so the
//! items of a cell are in increasing index order. A point item goes into its one
//! (clamped) cell; a box item, such as a triangle's or a disc's plan bounding box, into
//! every cell from the cell of its low corner to the cell of its high corner.
//!
//! **Order.** Block queries visit cells with axis 0 fastest and the last axis
//! outermost, each cell's items in index order. Which items a query reports, and in
//! which order, depends on the grid and the items only, so a sum taken in that order
//! is the same on every run and every thread count.
//!
//! **Reach.** With cells at least as large as a search reach, every point item within
//! that reach of a point p lies in the 3^D cells around p's cell
//! ([`CellGrid::for_each_near`]).

/// The cells of a uniform grid: origin, side and count along each axis. No items.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridShape<const D: usize> {
    origin: [f64; D],
    cell_m: f64,
    /// 1/h, 1/m.
    inv_cell_per_m: f64,
    dims: [usize; D],
}

impl<const D: usize> GridShape<D> {
    /// `dims[k]` cells of side `cell_m` metres along axis k, cell 0 starting at
    /// `origin` (m). A count of zero is raised to one.
    pub fn new(origin: [f64; D], cell_m: f64, dims: [usize; D]) -> Self {
        GridShape {
            origin,
            cell_m,
            inv_cell_per_m: 1.0 / cell_m,
            dims: dims.map(|n| n.max(1)),
        }
    }

    /// The cells of side `cell_m` starting at `lo` that cover every point of the box
    /// `lo..=hi` (see [`GridShape::dims_covering`]).
    pub fn covering(lo: [f64; D], hi: [f64; D], cell_m: f64) -> Self {
        Self::new(lo, cell_m, Self::dims_covering(lo, hi, cell_m))
    }

    /// ⌊(hiₖ − loₖ)·h⁻¹⌋ + 1 cells along each axis k: enough for every point of the
    /// box `lo..=hi`, the high face included.
    pub fn dims_covering(lo: [f64; D], hi: [f64; D], cell_m: f64) -> [usize; D] {
        let inv = 1.0 / cell_m;
        std::array::from_fn(|k| (((hi[k] - lo[k]) * inv).floor() as usize).saturating_add(1))
    }

    /// Position of the low corner of cell 0, m.
    pub fn origin(&self) -> [f64; D] {
        self.origin
    }

    /// Cell side, m.
    pub fn cell_m(&self) -> f64 {
        self.cell_m
    }

    /// Cells along each axis.
    pub fn dims(&self) -> [usize; D] {
        self.dims
    }

    /// Number of cells (saturating at `usize::MAX`).
    pub fn cell_count(&self) -> usize {
        self.dims.iter().fold(1usize, |a, &n| a.saturating_mul(n))
    }

    /// Linear number of cell `c`, axis 0 fastest.
    #[inline]
    pub fn index(&self, c: [usize; D]) -> usize {
        let mut k = 0;
        for a in (0..D).rev() {
            k = k * self.dims[a] + c[a];
        }
        k
    }

    /// (xₖ − oₖ)·h⁻¹ along each axis: the cell coordinate before rounding down.
    #[inline]
    fn scaled(&self, p: [f64; D]) -> [f64; D] {
        std::array::from_fn(|k| (p[k] - self.origin[k]) * self.inv_cell_per_m)
    }

    /// The cell of `p`, clamped into the grid (a point outside, or a NaN coordinate,
    /// gets the nearest border cell along that axis).
    #[inline]
    pub fn cell_of(&self, p: [f64; D]) -> [usize; D] {
        let u = self.scaled(p);
        // `as usize` truncates and saturates (negative and NaN give 0): for u ≥ 0 it is
        // ⌊u⌋, and below zero both it and ⌊u⌋ clamp to cell 0.
        std::array::from_fn(|k| (u[k] as usize).min(self.dims[k] - 1))
    }

    /// The cell of `p`, or `None` when `p` lies outside the grid or is not finite.
    #[inline]
    pub fn cell_within(&self, p: [f64; D]) -> Option<[usize; D]> {
        let u = self.scaled(p);
        let mut c = [0; D];
        for k in 0..D {
            // ⌊u⌋ ≥ 0 exactly when u ≥ 0, and then ⌊u⌋ = u as usize.
            if !(u[k] >= 0.0 && (u[k] as usize) < self.dims[k]) {
                return None;
            }
            c[k] = u[k] as usize;
        }
        Some(c)
    }

    /// The block of cells (low and high cell, inclusive) that the box `lo..=hi`
    /// touches, clamped into the grid; `None` when the box lies wholly outside the grid
    /// or a bound is not finite.
    pub fn cell_range(&self, lo: [f64; D], hi: [f64; D]) -> Option<([usize; D], [usize; D])> {
        let (a, b) = (self.scaled(lo), self.scaled(hi));
        if a.iter().chain(&b).any(|v| !v.is_finite()) {
            return None;
        }
        // ⌊b⌋ < 0 exactly when b < 0, and ⌊a⌋ > n − 1 exactly when a ≥ n.
        if (0..D).any(|k| b[k] < 0.0 || a[k] >= self.dims[k] as f64) {
            return None;
        }
        let clamp = |v: f64, n: usize| (v as usize).min(n - 1);
        Some((
            std::array::from_fn(|k| clamp(a[k], self.dims[k])),
            std::array::from_fn(|k| clamp(b[k], self.dims[k])),
        ))
    }

    /// Calls `f(first, last)` for each row of the block `lo..=hi` (cells inside the
    /// grid): the linear numbers of its first and last cell along axis 0, rows in
    /// order with the last axis outermost. Nothing when `lo` exceeds `hi` on an axis.
    #[inline]
    fn for_each_row(&self, lo: [usize; D], hi: [usize; D], mut f: impl FnMut(usize, usize)) {
        if (0..D).any(|k| lo[k] > hi[k]) {
            return;
        }
        let mut c = lo;
        loop {
            let first = self.index(c);
            f(first, first + (hi[0] - lo[0]));
            let mut k = 1;
            loop {
                if k >= D {
                    return;
                }
                if c[k] < hi[k] {
                    c[k] += 1;
                    break;
                }
                c[k] = lo[k];
                k += 1;
            }
        }
    }
}

/// Item indices sorted into the cells of a [`GridShape`] by counting sort.
#[derive(Clone, Debug)]
pub struct CellGrid<const D: usize> {
    shape: GridShape<D>,
    /// Cell k holds `items[start[k]..start[k + 1]]`.
    start: Vec<u32>,
    items: Vec<u32>,
}

impl<const D: usize> CellGrid<D> {
    /// The cells of `shape`, all empty.
    pub fn new(shape: GridShape<D>) -> Self {
        CellGrid {
            shape,
            start: vec![0; shape.cell_count().saturating_add(1)],
            items: Vec::new(),
        }
    }

    /// The cells of `shape` holding point item i in the cell of `points[i]`.
    pub fn with_points(shape: GridShape<D>, points: impl IntoIterator<Item = [f64; D]>) -> Self {
        let mut g = Self::new(shape);
        g.fill_points(points);
        g
    }

    /// The cells of `shape` holding box item i in every cell its box (low corner, high
    /// corner) touches.
    pub fn with_boxes(
        shape: GridShape<D>,
        boxes: impl IntoIterator<Item = ([f64; D], [f64; D])>,
    ) -> Self {
        let mut g = Self::new(shape);
        g.fill_boxes(boxes);
        g
    }

    /// The grid's cells.
    pub fn shape(&self) -> &GridShape<D> {
        &self.shape
    }

    /// Replaces the items by the points `points` (item i in the clamped cell of the
    /// i-th point).
    pub fn fill_points(&mut self, points: impl IntoIterator<Item = [f64; D]>) {
        let shape = self.shape;
        let ids: Vec<usize> = points
            .into_iter()
            .map(|p| shape.index(shape.cell_of(p)))
            .collect();
        let cells = shape.cell_count();
        self.start.clear();
        self.start.resize(cells + 1, 0);
        for &c in &ids {
            self.start[c + 1] += 1;
        }
        for c in 0..cells {
            self.start[c + 1] += self.start[c];
        }
        let mut fill = self.start.clone();
        self.items.clear();
        self.items.resize(ids.len(), 0);
        for (i, &c) in ids.iter().enumerate() {
            self.items[fill[c] as usize] = i as u32;
            fill[c] += 1;
        }
    }

    /// Replaces the items by the boxes `boxes` (low corner, high corner): item i in
    /// every cell from the clamped cell of its low corner to that of its high corner.
    /// A box whose low corner lies above its high corner on an axis is in no cell.
    pub fn fill_boxes(&mut self, boxes: impl IntoIterator<Item = ([f64; D], [f64; D])>) {
        let shape = self.shape;
        let ranges: Vec<([usize; D], [usize; D])> = boxes
            .into_iter()
            .map(|(lo, hi)| (shape.cell_of(lo), shape.cell_of(hi)))
            .collect();
        let cells = shape.cell_count();
        self.start.clear();
        self.start.resize(cells + 1, 0);
        for &(lo, hi) in &ranges {
            shape.for_each_row(lo, hi, |first, last| {
                for k in first..=last {
                    self.start[k + 1] += 1;
                }
            });
        }
        for c in 0..cells {
            self.start[c + 1] += self.start[c];
        }
        let mut fill = self.start.clone();
        self.items.clear();
        self.items.resize(self.start[cells] as usize, 0);
        for (i, &(lo, hi)) in ranges.iter().enumerate() {
            shape.for_each_row(lo, hi, |first, last| {
                for k in first..=last {
                    self.items[fill[k] as usize] = i as u32;
                    fill[k] += 1;
                }
            });
        }
    }

    /// The items of cell `c` (inside the grid), in index order.
    #[inline]
    pub fn items_in(&self, c: [usize; D]) -> &[u32] {
        let k = self.shape.index(c);
        &self.items[self.start[k] as usize..self.start[k + 1] as usize]
    }

    /// The items of the cell holding `p`; empty when `p` lies outside the grid or is
    /// not finite.
    #[inline]
    pub fn items_at(&self, p: [f64; D]) -> &[u32] {
        match self.shape.cell_within(p) {
            Some(c) => self.items_in(c),
            None => &[],
        }
    }

    /// Calls `f(item)` for every item of the cells of the block `lo..=hi` (cells inside
    /// the grid), cells with axis 0 fastest, each cell's items in index order. A box
    /// item listed in several of these cells is reported once per cell.
    #[inline]
    pub fn for_each_in(&self, lo: [usize; D], hi: [usize; D], mut f: impl FnMut(usize)) {
        self.shape.for_each_row(lo, hi, |first, last| {
            // Along axis 0 the cells of a row are consecutive, and so are their items.
            let (a, b) = (self.start[first] as usize, self.start[last + 1] as usize);
            for &j in &self.items[a..b] {
                f(j as usize);
            }
        });
    }

    /// Calls `f(item)` for every item of the 3^D cells around the (clamped) cell of
    /// `p`, in the order of [`CellGrid::for_each_in`].
    #[inline]
    pub fn for_each_near(&self, p: [f64; D], f: impl FnMut(usize)) {
        let c = self.shape.cell_of(p);
        let dims = self.shape.dims;
        let lo = std::array::from_fn(|k| c[k].saturating_sub(1));
        let hi = std::array::from_fn(|k| (c[k] + 1).min(dims[k] - 1));
        self.for_each_in(lo, hi, f);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::SplitMix64;

    fn random_points(n: usize, lo: f64, hi: f64, seed: u64) -> Vec<[f64; 3]> {
        let mut r = SplitMix64::new(seed);
        (0..n)
            .map(|_| [r.uniform(lo, hi), r.uniform(lo, hi), r.uniform(lo, hi)])
            .collect()
    }

    #[test]
    fn every_point_is_listed_once_in_its_own_cell_in_index_order() {
        let pts = random_points(500, -3.0, 4.0, 1);
        let shape = GridShape::covering([-3.0; 3], [4.0; 3], 0.9);
        let g = CellGrid::with_points(shape, pts.iter().copied());
        let mut seen = vec![0; pts.len()];
        let [nx, ny, nz] = shape.dims();
        for z in 0..nz {
            for y in 0..ny {
                for x in 0..nx {
                    let items = g.items_in([x, y, z]);
                    assert!(items.windows(2).all(|w| w[0] < w[1]));
                    for &i in items {
                        seen[i as usize] += 1;
                        let p = pts[i as usize];
                        for (k, c) in [x, y, z].into_iter().enumerate() {
                            let lo = -3.0 + 0.9 * c as f64;
                            assert!(p[k] >= lo && p[k] < lo + 0.9, "{p:?} not in cell {c}");
                        }
                    }
                }
            }
        }
        assert!(seen.iter().all(|&s| s == 1));
    }

    #[test]
    fn near_finds_every_point_within_one_cell_side() {
        let pts = random_points(800, 0.0, 5.0, 2);
        let h = 0.7;
        let shape = GridShape::covering([0.0; 3], [5.0; 3], h);
        let g = CellGrid::with_points(shape, pts.iter().copied());
        for (i, p) in pts.iter().enumerate() {
            let mut found = Vec::new();
            g.for_each_near(*p, |j| found.push(j));
            for (j, q) in pts.iter().enumerate() {
                let d2: f64 = (0..3).map(|k| (p[k] - q[k]).powi(2)).sum();
                if d2 < h * h {
                    assert!(
                        found.contains(&j),
                        "{j} is within {h} of {i} but not reported"
                    );
                }
            }
            let mut sorted = found.clone();
            sorted.sort_unstable();
            sorted.dedup();
            assert_eq!(sorted.len(), found.len(), "a point reported twice");
        }
    }

    #[test]
    fn a_box_is_in_exactly_the_cells_it_overlaps() {
        let shape = GridShape::<2>::new([0.0, 0.0], 1.0, [6, 4]);
        let boxes = [
            ([0.5, 0.5], [2.5, 1.5]),
            ([3.2, 3.2], [3.4, 3.9]),
            ([-5.0, 1.0], [0.5, 1.0]),
            ([2.0, 2.0], [1.0, 3.0]),
        ];
        let g = CellGrid::with_boxes(shape, boxes);
        let cells_of = |item: u32| {
            let mut v = Vec::new();
            for y in 0..4 {
                for x in 0..6 {
                    if g.items_in([x, y]).contains(&item) {
                        v.push((x, y));
                    }
                }
            }
            v
        };
        assert_eq!(
            cells_of(0),
            vec![(0, 0), (1, 0), (2, 0), (0, 1), (1, 1), (2, 1)]
        );
        assert_eq!(cells_of(1), vec![(3, 3)]);
        // Clamped into the border column.
        assert_eq!(cells_of(2), vec![(0, 1)]);
        // Low corner above the high corner in x: in no cell.
        assert_eq!(cells_of(3), Vec::<(usize, usize)>::new());
        let mut block = Vec::new();
        g.for_each_in([0, 0], [5, 3], |i| block.push(i));
        assert_eq!(block.len(), 6 + 1 + 1);
    }

    #[test]
    fn a_point_outside_is_clamped_by_cell_of_and_refused_by_cell_within() {
        let shape = GridShape::<2>::new([1.0, 2.0], 0.5, [4, 3]);
        assert_eq!(shape.cell_of([0.0, 10.0]), [0, 2]);
        assert_eq!(shape.cell_within([0.0, 2.1]), None);
        assert_eq!(shape.cell_within([2.9, 2.1]), Some([3, 0]));
        assert_eq!(shape.cell_within([3.0, 2.1]), None);
        assert_eq!(shape.cell_within([f64::NAN, 2.1]), None);
        assert_eq!(shape.cell_within([f64::INFINITY, 2.1]), None);
        assert_eq!(shape.index([3, 2]), 11);
    }

    #[test]
    fn cell_range_clamps_and_refuses_boxes_outside() {
        let shape = GridShape::<2>::new([0.0, 0.0], 1.0, [5, 5]);
        assert_eq!(
            shape.cell_range([-2.0, 1.5], [1.5, 9.0]),
            Some(([0, 1], [1, 4]))
        );
        assert_eq!(shape.cell_range([5.5, 0.0], [6.0, 1.0]), None);
        assert_eq!(shape.cell_range([-3.0, 0.0], [-0.5, 1.0]), None);
        assert_eq!(shape.cell_range([0.0, f64::NAN], [1.0, 1.0]), None);
    }

    #[test]
    fn covering_dims_hold_the_high_corner() {
        let (lo, hi) = ([0.0, -1.0, 2.0], [3.0, 1.0, 2.0]);
        let shape = GridShape::covering(lo, hi, 1.0);
        assert_eq!(shape.dims(), [4, 3, 1]);
        assert_eq!(shape.cell_within(hi), Some([3, 2, 0]));
        assert_eq!(shape.cell_count(), 12);
    }
}
