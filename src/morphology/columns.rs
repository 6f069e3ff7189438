//! The pit and the fracture in physical units, independent of any bin width: the measures of
//! `verification/claims.md` ("Metrics, in physical units"), written there before this code.
//!
//! - Depth profile d(r): the rock points in ring columns one spacing dx wide. A column holds
//!   the lattice stacks (the points of one lateral lattice cell, by their position now) whose
//!   cell centre lies at k dx <= r < (k + 1) dx: in r-z and the plane one stack, the lattice
//!   column at (k + 1/2) dx; in 3-D the stacks of an annulus. Going down a stack from the
//!   original surface, its depth is where the damage, interpolated linearly between the point
//!   centres, first falls below 1; d is the mean of the column's stacks' depths. (Until
//!   2026-12-25 a 3-D column pooled its stacks' points, so that one intact point anywhere on
//!   the annulus set its depth: an azimuthal minimum, which read a 3-D pit shallow and narrow.)
//!   A failed point has D = 1 and an intact one D < 1, so a stack's depth is the centre of its
//!   deepest failed point above its first intact one; a row gone above the first intact point
//!   (washed out) counts as failed at its centre, the intact point's depth less dx. A stack
//!   intact at its top reads 0 (an intact top point pushed down by more than dx, as in
//!   compaction, reads that push less dx). Points more than dx/2 above the original surface
//!   (thrown chunks) are not the stack. A stack with no intact point above the cap (the block's
//!   depth less its boundary zone) reads the cap, and its column is flagged (its d is a lower
//!   bound), as is a column with no stack.
//! - Pit depth: the largest d. Widths: twice the largest r at which d, interpolated linearly in r
//!   between the column centres, is at least dx/2 (at the surface) and at least half the pit
//!   depth (at half depth). The width moves continuously with the columns' depths, not in steps
//!   of a bin.
//! - W-index: the largest d over the columns reaching beyond R_jet / 2 over the mean of d on
//!   0 <= r < R_jet / 2, each column weighted by the length of its overlap with that zone (the
//!   axis zone a fixed length, the same feature at every spacing); the shape thresholds are those
//!   of the module above. A pit shallower than 2 dx is not resolvable.
//! - Fractured length: the largest depth of the lower edge (centre + dx/2) of a failed point
//!   connected to the impact region through failed points within 1.5 dx of each other; only
//!   points above the cap, and not thrown above the surface (as for the columns), count. The impact region is the failed rock the jet's pit exposes
//!   within R_jet of the axis: failed points there less than dx below the depth d of the column
//!   at their own r (in 3-D the annulus's mean, which no claim reads; below the surface itself
//!   where there is no pit). Within one spacing of the cap the length
//!   is not resolvable. (claims.md first said "at the surface"; once the pit has formed the
//!   failed rock at the surface has been washed out, and the first runs found no impact region
//!   at all: the rule was replaced before any v2 verdict, claims.md says so.)

use super::{PitShape, RockPoint, MAX_BINS};
use nalgebra::SVector;
use std::collections::{BTreeMap, HashMap};

/// The lattice stack of a rock point: the lateral cell of one spacing it lies in (the rock
/// lattice's centres sit at (i + 1/2) dx, and its jitter keeps each within its cell), and the
/// ring column that the cell's centre falls in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct LatticeStack {
    /// The ring column k of the cell's centre: k dx <= r < (k + 1) dx.
    pub column: usize,
    /// The cell's index along each lateral axis (the second is 0 in 2-D).
    pub cell: [i64; 2],
}

impl LatticeStack {
    /// The stack of a point at `x` [m] (the last axis up) on a lattice of spacing `spacing_m`
    /// [m]; with `mirrored` the lateral axes are mirror planes (a half or quarter block, r-z's
    /// axis), and a point that has crossed one is taken at its image, as its r is. A non-finite
    /// position or spacing gives some stack; the column rules skip such points by their r and
    /// depth.
    pub fn of<const D: usize>(x: &SVector<f64, D>, spacing_m: f64, mirrored: bool) -> Self {
        let mut cell = [0i64; 2];
        let mut centre_r2 = 0.0;
        for (a, c) in cell.iter_mut().enumerate().take(D - 1) {
            let lateral = if mirrored { x[a].abs() } else { x[a] };
            *c = (lateral / spacing_m).floor() as i64;
            centre_r2 += (*c as f64 + 0.5).powi(2);
        }
        Self {
            column: centre_r2.sqrt() as usize,
            cell,
        }
    }
}

/// One ring column's depth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ColumnDepth {
    /// The column's centre, (k + 1/2) dx [m].
    pub r_m: f64,
    /// Depth d of the pit at the column [m].
    pub depth_m: f64,
    /// Whether a stack of the column failed down to the cap (d is a lower bound).
    pub capped: bool,
}

/// d(r) on the ring columns of one spacing `spacing_m` [m] from the axis whose centres lie within
/// `radius_m` [m], with the cap `cap_m` [m] (module doc). A length that is not finite and positive, or more than
/// [`MAX_BINS`] columns, gives no columns.
pub fn column_depths(
    points: &[RockPoint],
    spacing_m: f64,
    radius_m: f64,
    cap_m: f64,
) -> Vec<ColumnDepth> {
    let positive = |x: f64| x.is_finite() && x > 0.0;
    if !(positive(spacing_m) && positive(radius_m) && positive(cap_m))
        || radius_m / spacing_m > MAX_BINS as f64
    {
        return Vec::new();
    }
    let dx = spacing_m;
    // The columns whose lattice centre (k + 1/2) dx lies within the radius: a partial column at
    // the edge would hold no lattice points and read as failed through.
    let count = (radius_m / dx - 0.5).ceil().max(0.0) as usize;
    // Each stack's points above the cap, in a map ordered by column, so that the means are
    // summed in one order. A stack seen only below the cap (its rock above washed out) is
    // empty and reads the cap.
    let mut stacks: BTreeMap<LatticeStack, Vec<(f64, bool)>> = BTreeMap::new();
    for p in points {
        let valid = p.r_m.is_finite() && p.depth_m.is_finite() && p.r_m >= 0.0;
        if valid && p.depth_m >= -0.5 * dx && p.stack.column < count {
            let stack = stacks.entry(p.stack).or_default();
            if p.depth_m < cap_m {
                stack.push((p.depth_m, p.failed));
            }
        }
    }
    let mut sums = vec![(0.0, 0usize, false); count];
    for (stack, rows) in stacks.iter_mut() {
        let (depth_m, capped) = stack_depth(rows, dx, cap_m);
        let sum = &mut sums[stack.column];
        *sum = (sum.0 + depth_m, sum.1 + 1, sum.2 || capped);
    }
    sums.iter()
        .enumerate()
        .map(|(k, &(depth_sum_m, stack_count, capped))| ColumnDepth {
            r_m: (k as f64 + 0.5) * dx,
            depth_m: if stack_count == 0 {
                cap_m
            } else {
                depth_sum_m / stack_count as f64
            },
            capped: capped || stack_count == 0,
        })
        .collect()
}

/// One stack's depth from its points (depth [m], failed) above the cap `cap_m` [m], and whether
/// it failed down to the cap (module doc).
fn stack_depth(rows: &mut [(f64, bool)], dx: f64, cap_m: f64) -> (f64, bool) {
    rows.sort_by(|a, b| a.0.total_cmp(&b.0));
    match rows.iter().position(|&(_, failed)| !failed) {
        Some(i) => {
            let gone_above = rows[i].0 - dx;
            let failed_above = i.checked_sub(1).map_or(0.0, |j| rows[j].0);
            (gone_above.max(failed_above).max(0.0), false)
        }
        None => (cap_m, true),
    }
}

/// The pit's measures from its columns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ColumnPit {
    /// Largest column depth [m].
    pub depth_max_m: f64,
    /// Full width at the surface (d >= dx/2), interpolated between columns [m].
    pub width_surface_m: f64,
    /// Whether the surface width reaches the outermost column (the measured range's edge: the
    /// width is a lower bound).
    pub width_surface_capped: bool,
    /// Full width at half the pit depth, interpolated between columns [m].
    pub width_half_depth_m: f64,
    /// Largest depth at r >= R_jet / 2 over the mean depth at r < R_jet / 2 [-] (infinite when
    /// the axis zone is intact, NaN without a pit).
    pub w_index: f64,
    /// The shape class the W-index gives ([`PitShape::NoPit`] without a pit).
    pub shape: PitShape,
    /// Whether the pit is at least two spacings deep (its shape can be told).
    pub resolvable: bool,
    /// Whether the deepest column failed down to the cap (the depth is a lower bound).
    pub capped: bool,
}

/// Twice the largest r at which the columns' depth, linear in r between their centres, is at
/// least `level_m` [m]; 0 if none is.
fn width_at_m(columns: &[ColumnDepth], level_m: f64) -> f64 {
    let Some(k) = outermost_at(columns, level_m) else {
        return 0.0;
    };
    let here = columns[k];
    let r = match columns.get(k + 1) {
        // The next column is shallower than the level: the crossing lies between the two.
        Some(next) => {
            here.r_m
                + (here.depth_m - level_m) / (here.depth_m - next.depth_m) * (next.r_m - here.r_m)
        }
        None => here.r_m,
    };
    2.0 * r
}

/// The outermost column at least `level_m` [m] deep.
fn outermost_at(columns: &[ColumnDepth], level_m: f64) -> Option<usize> {
    columns.iter().rposition(|c| c.depth_m >= level_m)
}

/// The pit's depth, widths and shape from its columns (module doc); `spacing_m` [m] is the
/// columns' width and `jet_radius_m` [m] sets the axis zone r < R_jet / 2.
pub fn measure_columns(columns: &[ColumnDepth], spacing_m: f64, jet_radius_m: f64) -> ColumnPit {
    let deepest = columns
        .iter()
        .copied()
        .fold(None::<ColumnDepth>, |best, c| match best {
            Some(b) if b.depth_m >= c.depth_m => Some(b),
            _ => Some(c),
        });
    let depth_max = deepest.map_or(0.0, |c| c.depth_m);
    let zone = 0.5 * jet_radius_m;
    // A column's overlap with the axis zone [0, R_jet / 2) [m].
    let overlap = |c: &ColumnDepth| {
        let (inner, outer) = (c.r_m - 0.5 * spacing_m, c.r_m + 0.5 * spacing_m);
        (outer.min(zone) - inner).max(0.0)
    };
    let (weighted, length) = columns.iter().fold((0.0, 0.0), |(w, l), c| {
        (w + c.depth_m * overlap(c), l + overlap(c))
    });
    let off_axis = columns
        .iter()
        .filter(|c| c.r_m + 0.5 * spacing_m > zone)
        .map(|c| c.depth_m)
        .fold(0.0, f64::max);
    let axis_mean = weighted / length;
    let w_index = if depth_max == 0.0 {
        f64::NAN
    } else if axis_mean > 0.0 {
        off_axis / axis_mean
    } else {
        f64::INFINITY
    };
    ColumnPit {
        depth_max_m: depth_max,
        width_surface_m: width_at_m(columns, 0.5 * spacing_m),
        width_surface_capped: outermost_at(columns, 0.5 * spacing_m)
            .is_some_and(|k| k + 1 == columns.len()),
        width_half_depth_m: if depth_max > 0.0 {
            width_at_m(columns, 0.5 * depth_max)
        } else {
            0.0
        },
        w_index,
        shape: PitShape::of(depth_max, w_index),
        resolvable: depth_max >= 2.0 * spacing_m,
        capped: deepest.is_some_and(|c| c.capped),
    }
}

/// The fracture connected to the impact region.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FractureReach {
    /// Largest depth of a connected failed point's lower edge [m] (0 without one).
    pub length_m: f64,
    /// False when the length is within one spacing of the cap.
    pub resolvable: bool,
}

/// Distance of `x` from the jet axis, the last axis (up) [m].
pub fn lateral<const D: usize>(x: &SVector<f64, D>) -> f64 {
    x.rows(0, D - 1).norm()
}

/// Integer cell of `x` on a grid of `cell_m` [m].
fn cell_of<const D: usize>(x: &SVector<f64, D>, cell_m: f64) -> [i64; D] {
    std::array::from_fn(|a| (x[a] / cell_m).floor() as i64)
}

/// The fractured length (module doc) of the failed points `failed` (positions, the last axis
/// up, the surface at 0) below the pit of `columns` ([`column_depths`] with the same spacing
/// and cap), with spacing `spacing_m`, jet radius `jet_radius_m` and cap `cap_m` [m].
/// Non-finite positions are skipped.
pub fn connected_fracture<const D: usize>(
    failed: &[SVector<f64, D>],
    columns: &[ColumnDepth],
    spacing_m: f64,
    jet_radius_m: f64,
    cap_m: f64,
) -> FractureReach {
    let dx = spacing_m;
    // The pit's depth at distance r from the axis (0 beyond the columns).
    let pit_floor = |r: f64| columns.get((r / dx) as usize).map_or(0.0, |c| c.depth_m);
    let depth = |x: &SVector<f64, D>| -x[D - 1];
    let points: Vec<&SVector<f64, D>> = failed
        .iter()
        .filter(|x| x.iter().all(|v| v.is_finite()) && (-0.5 * dx..cap_m).contains(&depth(x)))
        .collect();
    let link = 1.5 * dx;
    let mut grid: HashMap<[i64; D], Vec<usize>> = HashMap::new();
    for (i, x) in points.iter().enumerate() {
        grid.entry(cell_of(x, link)).or_default().push(i);
    }
    let mut reached = vec![false; points.len()];
    let mut front: Vec<usize> = (0..points.len())
        .filter(|&i| {
            let r = lateral(points[i]);
            r < jet_radius_m && depth(points[i]) < pit_floor(r) + dx
        })
        .collect();
    front.iter().for_each(|&i| reached[i] = true);
    let mut length: f64 = 0.0;
    while let Some(i) = front.pop() {
        length = length.max(depth(points[i]) + 0.5 * dx);
        let home = cell_of(points[i], link);
        for offset in 0..3usize.pow(D as u32) {
            let cell: [i64; D] =
                std::array::from_fn(|a| home[a] + (offset / 3usize.pow(a as u32) % 3) as i64 - 1);
            for &j in grid.get(&cell).into_iter().flatten() {
                if !reached[j] && (points[i] - points[j]).norm() <= link {
                    reached[j] = true;
                    front.push(j);
                }
            }
        }
    }
    FractureReach {
        length_m: length,
        resolvable: cap_m - length >= dx * (1.0 - 1e-9),
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::point;
    use super::*;

    const DX: f64 = 1e-3;

    /// A lattice column at r = (k + 1/2) dx, rows at (j + 1/2) dx, `failed_rows` of them failed
    /// from the top, the first `gone_rows` removed.
    fn column(k: usize, rows: usize, failed_rows: usize, gone_rows: usize) -> Vec<RockPoint> {
        (gone_rows..rows)
            .map(|j| {
                point(
                    (k as f64 + 0.5) * DX,
                    (j as f64 + 0.5) * DX,
                    DX,
                    j < failed_rows,
                )
            })
            .collect()
    }

    #[test]
    fn a_column_reads_the_centre_of_its_deepest_failed_or_gone_row_above_the_first_intact() {
        let points: Vec<RockPoint> = [
            column(0, 20, 0, 0),  // intact: 0
            column(1, 20, 3, 0),  // three failed rows: the third's centre, 2.5 dx
            column(2, 20, 3, 2),  // two gone, one failed: the same
            column(3, 20, 0, 4),  // four gone, intact below: the fourth's centre, 3.5 dx
            column(4, 20, 20, 0), // failed through: the cap, flagged
        ]
        .concat();
        let columns = column_depths(&points, DX, 5.0 * DX, 18.0 * DX);
        // A radius short of column 4's centre leaves that column out, rather than reading it
        // as failed through for want of points.
        assert_eq!(column_depths(&points, DX, 4.4 * DX, 18.0 * DX).len(), 4);
        assert_eq!(column_depths(&points, DX, 4.6 * DX, 18.0 * DX).len(), 5);
        let depths: Vec<f64> = columns.iter().map(|c| c.depth_m / DX).collect();
        for (got, want) in depths.iter().zip([0.0, 2.5, 2.5, 3.5, 18.0]) {
            assert!((got - want).abs() < 1e-9, "{depths:?}");
        }
        assert_eq!(
            columns.iter().map(|c| c.capped).collect::<Vec<_>>(),
            [false, false, false, false, true]
        );
        // A chunk thrown above the surface is not the column's top.
        let mut thrown = column(0, 20, 0, 0);
        thrown[0].depth_m = -2.0 * DX;
        thrown[0].failed = false;
        thrown[1].failed = true;
        let c = column_depths(&thrown, DX, DX, 18.0 * DX);
        assert!((c[0].depth_m / DX - 1.5).abs() < 1e-9, "{c:?}");
    }

    #[test]
    fn a_3d_column_is_the_mean_of_its_annulus_s_stacks() {
        use nalgebra::Vector3;
        // A quarter lattice of 3 x 3 stacks, 20 rows, each stack failed from the top by the
        // rows given; every point nudged by up to a fifth of a spacing, as the jitter does.
        let failed_rows = |i: i64, j: i64| match (i, j) {
            (1, 0) => 2,  // column 1 (r = 1.58 dx)
            (0, 1) => 4,  // column 1
            (1, 1) => 0,  // column 2 (2.12 dx): intact
            (2, 0) => 3,  // column 2 (2.55 dx)
            (0, 2) => 3,  // column 2
            (2, 1) => 20, // column 2 (2.92 dx): failed through
            _ => 0,       // (1, 2) in column 2, (2, 2) in column 3 (3.54 dx)
        };
        let mut points = Vec::new();
        for i in 0..3i64 {
            for j in 0..3i64 {
                for row in 0..20i64 {
                    let nudge = 0.2 * DX * (((i + 2 * j + row) % 3) as f64 - 1.0);
                    let x = Vector3::new(
                        (i as f64 + 0.5) * DX + nudge,
                        (j as f64 + 0.5) * DX - nudge,
                        -(row as f64 + 0.5) * DX,
                    );
                    points.push(RockPoint::at(&x, DX, true, row < failed_rows(i, j)));
                }
            }
        }
        let cap = 18.0 * DX;
        let columns = column_depths(&points, DX, 3.0 * DX, cap);
        let depths: Vec<f64> = columns.iter().map(|c| c.depth_m / DX).collect();
        // Column 2: (0 + 2.5 + 2.5 + 18 + 0) / 5; pooled, its intact stacks' tops would read 0.
        for (got, want) in depths.iter().zip([0.0, 0.5 * (1.5 + 3.5), 23.0 / 5.0]) {
            assert!((got - want).abs() < 1e-9, "{depths:?}");
        }
        assert_eq!(
            columns.iter().map(|c| c.capped).collect::<Vec<_>>(),
            [false, false, true]
        );
        // A stack's column is its cell centre's, not its point's: stack (2, 1) (centre 2.92 dx)
        // keeps a point pushed out to r = 3.0 dx in column 2.
        let pushed = Vector3::new(2.85 * DX, 1.05 * DX, -0.5 * DX);
        assert_eq!(LatticeStack::of(&pushed, DX, true).column, 2);
        // Across a mirror plane a point is its image's; the whole block's cells run below 0.
        let across = Vector3::new(-0.1 * DX, 1.5 * DX, -0.5 * DX);
        assert_eq!(
            LatticeStack::of(&across, DX, true),
            LatticeStack {
                column: 1,
                cell: [0, 1]
            }
        );
        assert_eq!(
            LatticeStack::of(&across, DX, false),
            LatticeStack {
                column: 1,
                cell: [-1, 1]
            }
        );
        // The whole block's four stacks around the axis are column 0, and average.
        let whole: Vec<RockPoint> = [
            (-1.0, -1.0, 2),
            (-1.0, 0.0, 0),
            (0.0, -1.0, 4),
            (0.0, 0.0, 2),
        ]
        .iter()
        .flat_map(|&(i, j, failed): &(f64, f64, i64)| {
            (0..20i64).map(move |row| {
                let x = Vector3::new((i + 0.5) * DX, (j + 0.5) * DX, -(row as f64 + 0.5) * DX);
                RockPoint::at(&x, DX, false, row < failed)
            })
        })
        .collect();
        let centre = column_depths(&whole, DX, DX, cap);
        assert!(
            (centre[0].depth_m / DX - (1.5 + 0.0 + 3.5 + 1.5) / 4.0).abs() < 1e-9,
            "{centre:?}"
        );
    }

    #[test]
    fn widths_interpolate_between_columns_and_move_continuously() {
        let columns = |outer_depth_m: f64| -> Vec<ColumnDepth> {
            [4.0 * DX, 4.0 * DX, 3.0 * DX, outer_depth_m, 0.0]
                .iter()
                .enumerate()
                .map(|(k, &d)| ColumnDepth {
                    r_m: (k as f64 + 0.5) * DX,
                    depth_m: d,
                    capped: false,
                })
                .collect()
        };
        // Column 3 at 1 dx, column 4 at 0: d = dx/2 at r = 3.5 dx + 0.5 dx = 4 dx.
        let pit = measure_columns(&columns(DX), DX, 8.0 * DX);
        assert!((pit.width_surface_m / DX - 8.0).abs() < 1e-9, "{pit:?}");
        assert!(!pit.width_surface_capped);
        // Deep to the outermost column: the width is the range's, flagged.
        let mut wide = columns(DX);
        wide[4].depth_m = DX;
        let edge = measure_columns(&wide, DX, 8.0 * DX);
        assert!((edge.width_surface_m / DX - 9.0).abs() < 1e-9 && edge.width_surface_capped);
        // Half depth 2 dx between column 2 (3 dx) and 3 (1 dx): r = 2.5 dx + 0.5 dx.
        assert!((pit.width_half_depth_m / DX - 6.0).abs() < 1e-9, "{pit:?}");
        // A shallower outer column moves the width by a fraction of a spacing, not a bin.
        let shallower = measure_columns(&columns(0.75 * DX), DX, 8.0 * DX);
        let moved = (pit.width_surface_m - shallower.width_surface_m) / DX;
        assert!(moved > 0.0 && moved < 1.0, "{moved}");
    }

    #[test]
    fn the_w_index_compares_the_flanks_with_the_mean_of_a_fixed_axis_zone() {
        // Jet radius 8 dx: the axis zone is r < 4 dx, columns 0-3 (mean 2); the flanks' deepest
        // is column 4 (3.5 dx).
        let depths = [1.0, 3.0, 2.0, 2.0, 3.5, 2.0, 0.0];
        let columns: Vec<ColumnDepth> = depths
            .iter()
            .enumerate()
            .map(|(k, &d)| ColumnDepth {
                r_m: (k as f64 + 0.5) * DX,
                depth_m: d * DX,
                capped: false,
            })
            .collect();
        let pit = measure_columns(&columns, DX, 8.0 * DX);
        assert!((pit.w_index - 1.75).abs() < 1e-12, "{pit:?}");
        assert_eq!(pit.shape, PitShape::W);
        assert!(pit.resolvable && !pit.capped);
        // A jet radius of 2 dx: the axis zone is column 0 alone (1 dx), the flanks' deepest 3.5.
        let narrow = measure_columns(&columns, DX, 2.0 * DX);
        assert!((narrow.w_index - 3.5).abs() < 1e-12, "{narrow:?}");
        // A jet radius of 3 dx: the zone [0, 1.5 dx) holds column 0 and half of column 1, so
        // its mean is (1 + 3 / 2) / 1.5.
        let between = measure_columns(&columns, DX, 3.0 * DX);
        assert!(
            (between.w_index - 3.5 / (2.5 / 1.5)).abs() < 1e-12,
            "{between:?}"
        );
        // A pit one spacing deep has no shape to tell.
        let shallow: Vec<ColumnDepth> = columns
            .iter()
            .map(|c| ColumnDepth {
                depth_m: c.depth_m / 3.0,
                ..*c
            })
            .collect();
        assert!(!measure_columns(&shallow, DX, 8.0 * DX).resolvable);
        assert_eq!(measure_columns(&[], DX, 8.0 * DX).shape, PitShape::NoPit);
    }

    #[test]
    fn the_fractured_length_follows_only_cracks_connected_to_the_impact() {
        let at = |r: f64, depth: f64| SVector::<f64, 2>::from([r * DX, -depth * DX]);
        // A crack from the surface on the axis down to 5.5 dx (lower edge 6 dx), and a deeper
        // spall zone at 10.5-12.5 dx that no failed path reaches.
        let mut failed: Vec<SVector<f64, 2>> = (0..6).map(|j| at(0.5, j as f64 + 0.5)).collect();
        failed.extend((10..13).map(|j| at(0.5, j as f64 + 0.5)));
        // 1.6 dx below the crack's tip: beyond the 1.5 dx link.
        failed.push(at(0.5, 7.1));
        let reach = connected_fracture(&failed, &[], DX, 4.0 * DX, 18.0 * DX);
        assert!((reach.length_m / DX - 6.0).abs() < 1e-9, "{reach:?}");
        assert!(reach.resolvable);
        // A diagonal step of sqrt(2) dx connects, and through it the point at 7.1 dx (1.17 dx on).
        failed.push(at(1.5, 6.5));
        let reach = connected_fracture(&failed, &[], DX, 4.0 * DX, 18.0 * DX);
        assert!((reach.length_m / DX - 7.6).abs() < 1e-9, "{reach:?}");
        // A failed chunk thrown above the surface is not the impact region.
        let thrown = [at(0.5, -2.0), at(0.5, -1.0)];
        assert_eq!(
            connected_fracture(&thrown, &[], DX, 4.0 * DX, 18.0 * DX).length_m,
            0.0
        );
        // Failed through to the cap: not resolvable.
        let through: Vec<SVector<f64, 2>> = (0..18).map(|j| at(0.5, j as f64 + 0.5)).collect();
        let reach = connected_fracture(&through, &[], DX, 4.0 * DX, 18.0 * DX);
        assert!((reach.length_m / DX - 18.0).abs() < 1e-9 && !reach.resolvable);
        // No failed point at the surface near the axis: nothing is connected.
        let buried = [at(0.5, 5.5), at(0.5, 6.5)];
        assert_eq!(
            connected_fracture(&buried, &[], DX, 4.0 * DX, 18.0 * DX).length_m,
            0.0
        );
        // The same points at the floor of a pit washed out to 5 dx at the axis: they are the
        // impact region.
        let pit: Vec<ColumnDepth> = (0..8)
            .map(|k| ColumnDepth {
                r_m: (k as f64 + 0.5) * DX,
                depth_m: if k == 0 { 5.0 * DX } else { 0.0 },
                capped: false,
            })
            .collect();
        let reach = connected_fracture(&buried, &pit, DX, 4.0 * DX, 18.0 * DX);
        assert!((reach.length_m / DX - 7.0).abs() < 1e-9, "{reach:?}");
        // Beyond the jet radius a pit's floor is not the impact region.
        let far = [at(5.5, 5.5), at(5.5, 6.5)];
        let mut far_pit = pit.clone();
        far_pit[5].depth_m = 5.0 * DX;
        assert_eq!(
            connected_fracture(&far, &far_pit, DX, 4.0 * DX, 18.0 * DX).length_m,
            0.0
        );
    }

    #[test]
    fn the_3d_fracture_connects_across_the_lattice_diagonals() {
        let at =
            |x: f64, y: f64, depth: f64| SVector::<f64, 3>::from([x * DX, y * DX, -depth * DX]);
        let failed = [at(0.5, 0.5, 0.5), at(1.5, 1.5, 1.5), at(2.5, 2.5, 2.5)];
        // Cube diagonals are sqrt(3) dx = 1.73 dx apart: beyond the 1.5 dx link.
        let reach = connected_fracture(&failed, &[], DX, 4.0 * DX, 18.0 * DX);
        assert!((reach.length_m / DX - 1.0).abs() < 1e-9, "{reach:?}");
        let face = [at(0.5, 0.5, 0.5), at(1.5, 0.5, 1.5), at(1.5, 1.5, 2.5)];
        let reach = connected_fracture(&face, &[], DX, 4.0 * DX, 18.0 * DX);
        assert!((reach.length_m / DX - 3.0).abs() < 1e-9, "{reach:?}");
    }
}
