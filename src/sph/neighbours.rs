//! Cell-list neighbour search (Hockney & Eastwood 1988; Monaghan 1992 section 8).
//!
//! Space is cut into cubic cells at least half a search radius wide, so that the neighbours of
//! a point lie in the 5^D block of cells around its own (a tighter fit to the search sphere
//! than 3^D cells of one radius: 2.1x fewer candidates in 3-D). Particles are counting-sorted by cell,
//! which keeps each cell's members in index order: a query visits neighbours in one fixed
//! order, whatever the thread count, and sums over them are bitwise reproducible.

use nalgebra::SVector;

/// A cell list over a set of positions.
#[derive(Debug, Clone)]
pub struct CellGrid<const D: usize> {
    origin: SVector<f64, D>,
    cell_size: f64,
    /// Cells searched on each side of a point's own cell.
    reach: usize,
    dims: [usize; D],
    /// Members of cell k are sorted[cell_start[k]..cell_start[k + 1]].
    cell_start: Vec<u32>,
    sorted: Vec<u32>,
}

/// At most this many cells per particle: a sparse cloud gets larger cells, never a huge grid.
const MAX_CELLS_PER_PARTICLE: usize = 8;

impl<const D: usize> CellGrid<D> {
    /// Builds the grid for a search radius `radius` (> 0, finite) over `positions` (finite).
    pub fn build(positions: &[SVector<f64, D>], radius: f64) -> Self {
        let mut lo = SVector::<f64, D>::repeat(f64::INFINITY);
        let mut hi = SVector::<f64, D>::repeat(f64::NEG_INFINITY);
        for x in positions {
            lo = lo.inf(x);
            hi = hi.sup(x);
        }
        if positions.is_empty() {
            lo = SVector::zeros();
            hi = SVector::zeros();
        }
        let extent = hi - lo;
        let max_cells = (MAX_CELLS_PER_PARTICLE * positions.len()).max(1) as f64;
        let volume_cells = |size: f64| {
            extent
                .iter()
                .map(|&e| (e / size).floor() + 1.0)
                .product::<f64>()
        };
        let mut cell_size = 0.5 * radius;
        while volume_cells(cell_size) > max_cells {
            cell_size *= 1.25;
        }
        let mut dims = [1usize; D];
        for (d, e) in dims.iter_mut().zip(extent.iter()) {
            *d = (e / cell_size).floor() as usize + 1;
        }
        let mut grid = Self {
            origin: lo,
            cell_size,
            reach: (radius / cell_size).ceil() as usize,
            dims,
            cell_start: Vec::new(),
            sorted: Vec::new(),
        };
        let ncells: usize = dims.iter().product();
        let keys: Vec<usize> = positions
            .iter()
            .map(|x| grid.linear(&grid.cell_of(x)))
            .collect();
        let mut start = vec![0u32; ncells + 1];
        for &k in &keys {
            start[k + 1] += 1;
        }
        for k in 0..ncells {
            start[k + 1] += start[k];
        }
        let mut fill = start.clone();
        let mut sorted = vec![0u32; positions.len()];
        for (i, &k) in keys.iter().enumerate() {
            sorted[fill[k] as usize] = i as u32;
            fill[k] += 1;
        }
        grid.cell_start = start;
        grid.sorted = sorted;
        grid
    }

    fn cell_of(&self, x: &SVector<f64, D>) -> [usize; D] {
        let mut c = [0usize; D];
        for d in 0..D {
            let k = ((x[d] - self.origin[d]) / self.cell_size).floor();
            c[d] = (k.max(0.0) as usize).min(self.dims[d] - 1);
        }
        c
    }

    fn linear(&self, c: &[usize; D]) -> usize {
        let mut k = 0;
        for d in (0..D).rev() {
            k = k * self.dims[d] + c[d];
        }
        k
    }

    /// Calls `visit(j)` for every indexed point within the grid's cell neighbourhood of `x`,
    /// in a fixed order; the caller applies its own distance test (the grid only guarantees
    /// that every point closer than the build radius is visited).
    #[inline]
    pub fn for_each_candidate(&self, x: &SVector<f64, D>, mut visit: impl FnMut(usize)) {
        let c = self.cell_of(x);
        let mut lo = [0usize; D];
        let mut hi = [0usize; D];
        for d in 0..D {
            lo[d] = c[d].saturating_sub(self.reach);
            hi[d] = (c[d] + self.reach).min(self.dims[d] - 1);
        }
        let mut cur = lo;
        loop {
            let k = self.linear(&cur);
            let (a, b) = (self.cell_start[k] as usize, self.cell_start[k + 1] as usize);
            for &j in &self.sorted[a..b] {
                visit(j as usize);
            }
            // Odometer over the block (fewer cells at the grid's edge).
            let mut d = 0;
            loop {
                if d == D {
                    return;
                }
                if cur[d] < hi[d] {
                    cur[d] += 1;
                    break;
                }
                cur[d] = lo[d];
                d += 1;
            }
        }
    }

    /// Indices of the points strictly closer than `radius` (<= the build radius) to `x`.
    pub fn neighbours_within(
        &self,
        positions: &[SVector<f64, D>],
        x: &SVector<f64, D>,
        radius: f64,
    ) -> Vec<usize> {
        let mut found = Vec::new();
        self.for_each_candidate(x, |j| {
            if (positions[j] - x).norm_squared() < radius * radius {
                found.push(j);
            }
        });
        found
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn brute_force<const D: usize>(
        positions: &[SVector<f64, D>],
        x: &SVector<f64, D>,
        radius: f64,
    ) -> Vec<usize> {
        (0..positions.len())
            .filter(|&j| (positions[j] - x).norm_squared() < radius * radius)
            .collect()
    }

    #[test]
    fn finds_points_just_inside_and_not_at_or_beyond_the_radius() {
        let s = 0.37;
        let centre = SVector::<f64, 3>::new(0.1, 0.2, 0.3);
        let dirs = [
            SVector::<f64, 3>::new(1.0, 0.0, 0.0),
            SVector::<f64, 3>::new(0.0, -1.0, 0.0),
            SVector::<f64, 3>::new(1.0, 1.0, 1.0).normalize(),
        ];
        let mut positions = vec![centre];
        for d in &dirs {
            for f in [0.9999, 1.0, 1.0001] {
                positions.push(centre + d * (f * s));
            }
        }
        let grid = CellGrid::build(&positions, s);
        let mut found = grid.neighbours_within(&positions, &centre, s);
        found.sort();
        assert_eq!(found, brute_force(&positions, &centre, s));
        // The centre and the three points at 0.9999 s; exactly s is outside (W vanishes there).
        assert_eq!(found, vec![0, 1, 4, 7]);
    }

    proptest! {
        #![proptest_config(crate::testing::proptest_config(256))]

        #[test]
        fn agrees_with_brute_force_in_3d(
            points in prop::collection::vec((-1.0f64..1.0, -1.0f64..1.0, -0.3f64..0.3), 1..300),
            radius in 0.05f64..0.8,
        ) {
            let positions: Vec<_> = points.iter().map(|&(a, b, c)| SVector::<f64, 3>::new(a, b, c)).collect();
            let grid = CellGrid::build(&positions, radius);
            for x in positions.iter().take(20) {
                let mut found = grid.neighbours_within(&positions, x, radius);
                found.sort();
                prop_assert_eq!(found, brute_force(&positions, x, radius));
            }
        }

        #[test]
        fn agrees_with_brute_force_in_1d_with_clustered_points(
            points in prop::collection::vec(0.0f64..1e-3, 1..100),
            far in 10.0f64..1e3,
        ) {
            // A cluster plus one far point: the grid must coarsen, not allocate far^D cells.
            let mut positions: Vec<_> = points.iter().map(|&a| SVector::<f64, 1>::new(a)).collect();
            positions.push(SVector::<f64, 1>::new(far));
            let grid = CellGrid::build(&positions, 2e-4);
            prop_assert!(grid.cell_start.len() <= MAX_CELLS_PER_PARTICLE * positions.len() + 1);
            for x in &positions {
                let mut found = grid.neighbours_within(&positions, x, 2e-4);
                found.sort();
                prop_assert_eq!(found, brute_force(&positions, x, 2e-4));
            }
        }
    }
}
