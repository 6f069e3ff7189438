//! Morphology of the broken rock, for the seed's claims (its sections 4.1 and 4.3): the pit
//! profile, its W or V shape, its size, the azimuthal modes of the crater rim (3-D) and the three
//! stages of the failure count.
//!
//! - Pit profile (the intact-surface rule): the pit is the rock that can be washed out, the
//!   material above the first intact point. Rock points are binned by their distance r from the
//!   jet axis in bins of a width the caller picks, at least the particle spacing dx (two
//!   spacings keep a crack one particle column wide from reading as a pit). In a bin with an
//!   intact point, depth(r) =
//!   max(0, d_intact - dx/2) with d_intact the depth of the shallowest intact point (lattice rows
//!   sit at (j + 1/2) dx, so an undamaged block reads 0 and a failed top layer of n rows reads
//!   n dx); cracks and spall below intact rock do not count. A depth under dx/2 reads 0 (less
//!   than half a row gone: an elastic dent, not a pit), and intact points more than dx/2 above
//!   the original surface are not the surface (chunks thrown out). In a bin whose points have all
//!   failed, depth(r) = the deepest failed point's depth + dx/2. A bin without points (its
//!   material has left as debris) takes the deeper of the nearest non-empty bins on either side
//!   (a lower bound on a washed-out column); empty bins from the axis outward take the first
//!   non-empty bin's value (the axis is a mirror line), and empty bins beyond the outermost
//!   non-empty bin (outside the block) read 0.
//! - W-index: the largest depth off the axis (r >= 2 bins) over the depth of the axis bins
//!   (r < 2 bins). A pit is W-shaped when the index is at least [`W_THRESHOLD`] (the flanks reach
//!   20 % deeper than the centre) and V-shaped when at most [`V_THRESHOLD`] (the axis is within 5 %
//!   of the deepest point); between the two the shape is undecided. The thresholds are fixed here,
//!   before any jet result.
//! - Pit size: both the 2-D cross-section area (the plane through the axis, both halves, per unit
//!   thickness: 2 sum depth dr) and the axisymmetric 3-D volume (sum depth 2 pi r dr) are given;
//!   the caller reads the one of its dimension.
//! - Rim modes (3-D): the rim radius R(theta) in each angular sector is the largest distance from
//!   the axis of the surface pit points in it (0 for an empty sector); its discrete Fourier
//!   transform over the full circle gives the relative amplitude A_k = 2 |c_k| / c_0 of mode k, so
//!   R = c_0 (1 + A_k cos(k (theta - phi_k))) for a single mode. A quarter domain (mirror planes
//!   x = 0 and y = 0) is extended to the full circle by the two mirrors, which makes R symmetric
//!   under theta -> -theta and theta -> pi - theta: only even modes k = 2m survive there, and a
//!   five-petal ('plum blossom') rim needs the full domain.
//! - Three stages: a continuous piecewise-linear least-squares fit with two break times
//!   (hinge basis 1, t, (t - t1)+, (t - t2)+; every pair of interior sample times tried), with
//!   the range of each break time over which the profiled residual stays within one standard
//!   error of the minimum (delta chi^2 = 1 with sigma^2 = SSE_min / (n - 4)).
//!
//! [`columns`] measures the pit and the fracture without bins (in physical units: column depths,
//! widths interpolated between columns, an axis zone of fixed length, the fracture connected to
//! the impact), by the rules of `verification/claims.md`.

pub mod columns;

use columns::{lateral, LatticeStack};
use nalgebra::{Matrix4, SVector, Vector4};
use std::f64::consts::{FRAC_PI_2, PI};

/// Most bins a pit profile may have (a spacing typed in m instead of mm stays an error, not an
/// allocation failure).
pub const MAX_BINS: usize = 1 << 20;

/// W-index at or above which a pit is W-shaped.
pub const W_THRESHOLD: f64 = 1.2;
/// W-index at or below which a pit is V-shaped.
pub const V_THRESHOLD: f64 = 1.05;

/// The pit's shape class.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PitShape {
    /// W-shaped: the flanks are deeper than the axis (W-index at least [`W_THRESHOLD`]).
    W,
    /// V-shaped: the axis is near the deepest point (W-index at most [`V_THRESHOLD`]).
    V,
    /// W-index between [`V_THRESHOLD`] and [`W_THRESHOLD`].
    Undecided,
    /// No pit (the profile is 0 everywhere).
    NoPit,
}

impl PitShape {
    /// The class of a pit `depth_max_m` [m] deep with W-index `w_index` [-].
    pub fn of(depth_max_m: f64, w_index: f64) -> Self {
        if depth_max_m == 0.0 {
            Self::NoPit
        } else if w_index >= W_THRESHOLD {
            Self::W
        } else if w_index <= V_THRESHOLD {
            Self::V
        } else {
            Self::Undecided
        }
    }
}

/// One rock point for [`pit_profile`] and [`columns::column_depths`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RockPoint {
    /// Distance from the jet axis (>= 0) [m].
    pub r_m: f64,
    /// Depth below the original surface, positive down [m].
    pub depth_m: f64,
    /// Whether the point has failed (damage reached 1).
    pub failed: bool,
    /// The lattice stack it stands in (the column measures read each stack on its own).
    pub stack: LatticeStack,
}

impl RockPoint {
    /// The point at `x` [m] (the last axis up, the original surface at 0) on a rock lattice of
    /// spacing `spacing_m` [m] whose lateral axes are mirror planes when `mirrored`
    /// ([`LatticeStack::of`]).
    pub fn at<const D: usize>(
        x: &SVector<f64, D>,
        spacing_m: f64,
        mirrored: bool,
        failed: bool,
    ) -> Self {
        Self {
            r_m: lateral(x),
            depth_m: -x[D - 1],
            failed,
            stack: LatticeStack::of(x, spacing_m, mirrored),
        }
    }
}

/// depth(r) [m] by the intact-surface rule (module doc), as (bin centre r [m], depth [m]) on
/// `ceil(radius_m / bin_m)` bins of `bin_m` [m] from the axis; the half-row rules use the
/// particle spacing `spacing_m` [m] (dx of the module doc; bins may be wider than a spacing).
/// Points at r >= `radius_m` [m], at r < 0 or with a non-finite value are skipped. A length that
/// is not finite and positive, or more than [`MAX_BINS`] bins, gives an empty profile.
pub fn pit_profile(
    points: &[RockPoint],
    spacing_m: f64,
    bin_m: f64,
    radius_m: f64,
) -> Vec<(f64, f64)> {
    let positive = |x: f64| x.is_finite() && x > 0.0;
    if !(positive(spacing_m) && positive(bin_m) && positive(radius_m))
        || radius_m / bin_m > MAX_BINS as f64
    {
        return Vec::new();
    }
    let dx = spacing_m;
    let bins = (radius_m / bin_m).ceil().max(1.0) as usize;
    // Per bin: the shallowest intact depth and the deepest failed depth.
    let mut intact = vec![f64::INFINITY; bins];
    let mut failed = vec![f64::NEG_INFINITY; bins];
    for p in points {
        if !(p.r_m.is_finite() && p.depth_m.is_finite()) || p.r_m < 0.0 || p.r_m >= radius_m {
            continue;
        }
        let k = ((p.r_m / bin_m) as usize).min(bins - 1);
        if p.failed {
            failed[k] = failed[k].max(p.depth_m);
        } else if p.depth_m >= -0.5 * dx {
            intact[k] = intact[k].min(p.depth_m);
        }
    }
    let measured: Vec<Option<f64>> = intact
        .iter()
        .zip(&failed)
        .map(|(&i, &f)| {
            if i.is_finite() {
                let removed = i - 0.5 * dx;
                Some(if removed < 0.5 * dx { 0.0 } else { removed })
            } else if f.is_finite() {
                Some((f + 0.5 * dx).max(0.0))
            } else {
                None
            }
        })
        .collect();
    let last = measured.iter().rposition(Option::is_some);
    let depth = (0..bins).map(|k| match measured[k] {
        Some(d) => d,
        None if last.is_none_or(|l| k > l) => 0.0,
        None => {
            let inner = measured[..k].iter().rev().find_map(|&d| d);
            let outer = measured[k + 1..].iter().find_map(|&d| d);
            inner.unwrap_or(0.0).max(outer.unwrap_or(0.0))
        }
    });
    depth
        .enumerate()
        .map(|(k, d)| ((k as f64 + 0.5) * bin_m, d))
        .collect()
}

/// Depth, widths, size and shape of a pit profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PitMeasures {
    /// Largest depth [m].
    pub depth_max_m: f64,
    /// Largest depth of the two axis bins [m].
    pub depth_on_axis_m: f64,
    /// Full width (both sides of the axis) where the profile is deeper than zero [m].
    pub width_surface_m: f64,
    /// Full width where the profile is at least half the largest depth [m].
    pub width_half_depth_m: f64,
    /// 2-D: the pit's area in the plane through the axis, both halves, 2 sum depth bin [m^2] (per
    /// unit thickness).
    pub area_2d_m2: f64,
    /// 3-D: the axisymmetric pit volume, sum depth 2 pi r bin with r the bin centre [m^3] (exact
    /// for a depth constant over each annulus).
    pub volume_axisymmetric_m3: f64,
    /// W-index: largest off-axis depth over the axis depth [-] (infinite when the axis depth is 0).
    pub w_index: f64,
    /// The shape class the W-index gives.
    pub shape: PitShape,
}

/// Measures a profile from [`pit_profile`] with bins of `bin_m` [m].
pub fn measure_pit(profile: &[(f64, f64)], bin_m: f64) -> PitMeasures {
    let depth_max = profile.iter().map(|p| p.1).fold(0.0, f64::max);
    let on_axis = profile.iter().take(2).map(|p| p.1).fold(0.0, f64::max);
    let off_axis = profile.iter().skip(2).map(|p| p.1).fold(0.0, f64::max);
    let outer = |level: f64| {
        profile
            .iter()
            .filter(|p| p.1 > 0.0 && p.1 >= level)
            .map(|p| p.0 + 0.5 * bin_m)
            .fold(0.0, f64::max)
    };
    let w_index = if on_axis > 0.0 {
        off_axis / on_axis
    } else {
        f64::INFINITY
    };
    PitMeasures {
        depth_max_m: depth_max,
        depth_on_axis_m: on_axis,
        width_surface_m: 2.0 * outer(0.0),
        width_half_depth_m: 2.0 * outer(0.5 * depth_max),
        area_2d_m2: 2.0 * profile.iter().map(|p| p.1 * bin_m).sum::<f64>(),
        volume_axisymmetric_m3: profile.iter().map(|p| p.1 * 2.0 * PI * p.0 * bin_m).sum(),
        w_index,
        shape: PitShape::of(depth_max, w_index),
    }
}

/// Azimuthal modes of a crater rim, from [`rim_modes`].
#[derive(Debug, Clone, PartialEq)]
pub struct RimModes {
    /// Rim radius R in each sector of the span given (the quarter or the full circle), sector i
    /// centred on theta = (i + 1/2) span / sectors from the x axis; 0 for an empty sector [m].
    pub sector_radius_m: Vec<f64>,
    /// Mean of R over the full circle (c_0) [m].
    pub mean_radius_m: f64,
    /// Relative amplitude A_k = 2 |c_k| / c_0 of full-circle mode k, at index k - 1, for
    /// k = 1..=max_mode [1].
    pub amplitudes: Vec<f64>,
    /// The mode with the largest amplitude (the lowest on a tie); `None` when max_mode is 0.
    pub dominant_mode: Option<usize>,
}

/// Why no rim modes exist.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum RimError {
    /// More sectors were asked for than [`MAX_BINS`].
    #[error("{0} sectors are more than the {max} a rim needs", max = MAX_BINS)]
    TooManySectors(usize),
    /// No surface pit point has finite coordinates.
    #[error("no surface pit point with finite coordinates")]
    NoPoints,
    /// Zero sectors were asked for.
    #[error("the rim needs at least one sector")]
    NoSectors,
    /// `max_mode` is too high for the full-circle sector count (aliasing).
    #[error("mode {max_mode} is not resolved by {sectors_full_circle} sectors over the full circle (at most {limit})")]
    ModeNotResolved {
        /// Highest mode asked for.
        max_mode: usize,
        /// Number of sectors over the full circle.
        sectors_full_circle: usize,
        /// Highest mode those sectors resolve.
        limit: usize,
    },
    /// The rim's mean radius over the full circle is 0.
    #[error("the rim's mean radius is 0")]
    ZeroRadius,
}

/// Azimuthal modes of the crater rim from the surface-plane positions (x, y) [m] of the pit
/// points in the top layer (the jet axis at the origin), on `sectors` equal sectors of the
/// quarter [0, pi/2] (`quarter`; points elsewhere are folded into it by the mirrors, |x| and |y|)
/// or of the full circle [0, 2 pi). A quarter's R is extended to the full circle (4 `sectors`) by
/// the mirrors x = 0 and y = 0, so its odd modes are 0. Modes up to `max_mode` must satisfy
/// 2 max_mode < the number of full-circle sectors (no aliasing). Points with a non-finite
/// coordinate are skipped.
pub fn rim_modes(
    surface_pit_xy: &[(f64, f64)],
    sectors: usize,
    quarter: bool,
    max_mode: usize,
) -> Result<RimModes, RimError> {
    if sectors == 0 {
        return Err(RimError::NoSectors);
    }
    if sectors > MAX_BINS {
        return Err(RimError::TooManySectors(sectors));
    }
    let full_sectors = if quarter {
        sectors.saturating_mul(4)
    } else {
        sectors
    };
    if max_mode.saturating_mul(2) >= full_sectors {
        return Err(RimError::ModeNotResolved {
            max_mode,
            sectors_full_circle: full_sectors,
            limit: (full_sectors - 1) / 2,
        });
    }
    let span = if quarter { FRAC_PI_2 } else { 2.0 * PI };
    let mut radius = vec![0.0f64; sectors];
    let mut any = false;
    for &(x, y) in surface_pit_xy {
        if !(x.is_finite() && y.is_finite()) {
            continue;
        }
        any = true;
        let (x, y) = if quarter { (x.abs(), y.abs()) } else { (x, y) };
        let theta = y.atan2(x).rem_euclid(2.0 * PI);
        let k = ((theta / span * sectors as f64) as usize).min(sectors - 1);
        radius[k] = radius[k].max(x.hypot(y));
    }
    if !any {
        return Err(RimError::NoPoints);
    }
    // Full circle: the quarter, its mirror across x = 0 (theta -> pi - theta), then the half
    // turned by pi (the two mirrors together).
    let full: Vec<f64> = if quarter {
        let mirrored: Vec<f64> = radius.iter().rev().copied().collect();
        [&radius[..], &mirrored[..], &radius[..], &mirrored[..]].concat()
    } else {
        radius.clone()
    };
    let n = full.len() as f64;
    let mean = full.iter().sum::<f64>() / n;
    if mean <= 0.0 {
        return Err(RimError::ZeroRadius);
    }
    let amplitudes: Vec<f64> = (1..=max_mode)
        .map(|k| {
            let (re, im) = full
                .iter()
                .enumerate()
                .fold((0.0, 0.0), |(re, im), (i, &r)| {
                    let phase = k as f64 * (i as f64 + 0.5) * 2.0 * PI / n;
                    (re + r * phase.cos(), im - r * phase.sin())
                });
            2.0 * re.hypot(im) / n / mean
        })
        .collect();
    let dominant_mode = amplitudes
        .iter()
        .enumerate()
        .fold(None, |best: Option<(usize, f64)>, (i, &a)| match best {
            Some((_, b)) if b >= a => best,
            _ => Some((i + 1, a)),
        })
        .map(|(k, _)| k);
    Ok(RimModes {
        sector_radius_m: radius,
        mean_radius_m: mean,
        amplitudes,
        dominant_mode,
    })
}

/// A three-stage fit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StageFit {
    /// Break times t1 < t2 between the three stages, in the unit of t.
    pub break_times: [f64; 2],
    /// Slopes of the three stages [count per unit time].
    pub slopes: [f64; 3],
    /// Residual sum of squares of the best fit, in the unit of y squared.
    pub residual_sum_of_squares: f64,
    /// Ranges [lo, hi] of each break time within one standard error.
    pub break_ranges: [[f64; 2]; 2],
}

/// Why no three-stage fit exists.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum FitError {
    /// Fewer than 8 samples, or times that do not increase strictly (no fit can be made).
    #[error("a three-stage fit needs at least 8 samples with increasing times, got {0}")]
    TooFewSamples(usize),
    /// A time or a value is not finite.
    #[error("a sample is not finite")]
    NonFinite,
}

fn hinge_fit(t: &[f64], y: &[f64], t1: f64, t2: f64) -> Option<(Vector4<f64>, f64)> {
    let basis = |s: f64| Vector4::new(1.0, s, (s - t1).max(0.0), (s - t2).max(0.0));
    let mut normal = Matrix4::zeros();
    let mut rhs = Vector4::zeros();
    for (&s, &v) in t.iter().zip(y) {
        let b = basis(s);
        normal += b * b.transpose();
        rhs += b * v;
    }
    let c = normal.lu().solve(&rhs)?;
    let sse = t
        .iter()
        .zip(y)
        .map(|(&s, &v)| (basis(s).dot(&c) - v).powi(2))
        .sum();
    Some((c, sse))
}

/// The least-squares three-stage fit of y(t) (times increasing).
pub fn three_stage_fit(t: &[f64], y: &[f64]) -> Result<StageFit, FitError> {
    let n = t.len().min(y.len());
    if t.iter().chain(y).any(|v| !v.is_finite()) {
        return Err(FitError::NonFinite);
    }
    if n < 8 || t.windows(2).any(|w| w[1] <= w[0]) {
        return Err(FitError::TooFewSamples(n));
    }
    // Breaks at sample times, each stage at least two intervals long.
    let candidates: Vec<usize> = (2..n - 2).collect();
    let mut table = Vec::new();
    let mut best: Option<(f64, usize, usize, Vector4<f64>)> = None;
    for &a in &candidates {
        for &b in candidates.iter().filter(|&&b| b >= a + 2) {
            if let Some((c, sse)) = hinge_fit(&t[..n], &y[..n], t[a], t[b]) {
                table.push((a, b, sse));
                if best.as_ref().is_none_or(|x| sse < x.0) {
                    best = Some((sse, a, b, c));
                }
            }
        }
    }
    let (sse_min, a, b, c) = best.ok_or(FitError::TooFewSamples(n))?;
    let bound = sse_min * (1.0 + 1.0 / (n as f64 - 4.0)) + 1e-12 * sse_min.max(1e-300);
    let range = |pick: fn(&(usize, usize, f64)) -> usize| {
        let within: Vec<f64> = table
            .iter()
            .filter(|e| e.2 <= bound)
            .map(|e| t[pick(e)])
            .collect();
        [
            within.iter().copied().fold(f64::INFINITY, f64::min),
            within.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        ]
    };
    Ok(StageFit {
        break_times: [t[a], t[b]],
        slopes: [c[1], c[1] + c[2], c[1] + c[2] + c[3]],
        residual_sum_of_squares: sse_min,
        break_ranges: [range(|e| e.0), range(|e| e.1)],
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    /// A point at distance `r_m` from the axis and depth `depth_m` [m] on a 2-D lattice of
    /// spacing `dx` [m] (r is kept as given, even if negative).
    pub(super) fn point(r_m: f64, depth_m: f64, dx: f64, failed: bool) -> RockPoint {
        RockPoint {
            r_m,
            depth_m,
            failed,
            stack: LatticeStack::of(&Vector2::new(r_m, -depth_m), dx, true),
        }
    }

    /// A 2-D lattice block, columns i at r = (i + 1/2) dx and rows j at depth (j + 1/2) dx, with
    /// the points `keep` keeps, failed where `failed` says.
    fn lattice(
        columns: usize,
        rows: usize,
        dx: f64,
        keep: impl Fn(usize, usize) -> bool,
        failed: impl Fn(usize, usize) -> bool,
    ) -> Vec<RockPoint> {
        let mut points = Vec::new();
        for i in 0..columns {
            for j in 0..rows {
                if keep(i, j) {
                    points.push(point(
                        (i as f64 + 0.5) * dx,
                        (j as f64 + 0.5) * dx,
                        dx,
                        failed(i, j),
                    ));
                }
            }
        }
        points
    }

    fn depths(profile: &[(f64, f64)]) -> Vec<f64> {
        profile.iter().map(|p| p.1).collect()
    }

    fn assert_depths(got: &[f64], want: &[f64], dx: f64) {
        assert_eq!(got.len(), want.len());
        for (k, (g, w)) in got.iter().zip(want).enumerate() {
            assert!((g - w * dx).abs() < 1e-12 * dx, "bin {k}: {g} vs {w} dx");
        }
    }

    #[test]
    fn an_undamaged_block_has_no_pit() {
        let dx = 0.5e-3;
        let block = lattice(30, 60, dx, |_, _| true, |_, _| false);
        let profile = pit_profile(&block, dx, dx, 15e-3);
        assert_eq!(profile.len(), 30);
        assert_depths(&depths(&profile), &[0.0; 30], dx);
        assert!((profile[3].0 - 3.5 * dx).abs() < 1e-15);
        let m = measure_pit(&profile, dx);
        assert_eq!(m.shape, PitShape::NoPit);
        assert_eq!((m.area_2d_m2, m.volume_axisymmetric_m3), (0.0, 0.0));
        assert_eq!(m.width_surface_m, 0.0);
        // Pressed down elastically by a fifth of a row, or with an intact chunk flying above
        // the surface, it still has no pit.
        let mut dented = block.clone();
        dented.iter_mut().for_each(|p| p.depth_m += 0.2 * dx);
        assert_depths(
            &depths(&pit_profile(&dented, dx, dx, 15e-3)),
            &[0.0; 30],
            dx,
        );
        let mut chunk = lattice(30, 60, dx, |_, _| true, |_, j| j < 2);
        chunk.push(point(0.25 * dx, -3.0 * dx, dx, false));
        assert!((depths(&pit_profile(&chunk, dx, dx, 15e-3))[0] - 2.0 * dx).abs() < 1e-12 * dx);
    }

    #[test]
    fn bins_of_two_spacings_keep_the_half_row_rules_of_one_spacing() {
        let dx = 0.5e-3;
        // Three failed rows over columns 0-5, and column 8 failed from top to bottom (a crack).
        let block = lattice(20, 20, dx, |_, _| true, |i, j| (i < 6 && j < 3) || i == 8);
        let wide = depths(&pit_profile(&block, dx, 2.0 * dx, 10e-3));
        // Bins 0-2 (columns 0-5) read 3 dx, as with bins of one spacing; bin 4 holds the crack
        // and the intact column 9, whose top is the surface: no pit.
        assert_depths(
            &wide,
            &[3.0, 3.0, 3.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            dx,
        );
        // With bins of one spacing the crack's column reads the whole block.
        let narrow = depths(&pit_profile(&block, dx, dx, 10e-3));
        assert!((narrow[8] - 20.0 * dx).abs() < 1e-12 * dx);
    }

    #[test]
    fn a_failed_top_layer_of_three_rows_is_three_spacings_deep() {
        let dx = 0.5e-3;
        let block = lattice(10, 20, dx, |_, _| true, |_, j| j < 3);
        assert_depths(&depths(&pit_profile(&block, dx, dx, 5e-3)), &[3.0; 10], dx);
    }

    #[test]
    fn cracks_and_spall_under_intact_rock_do_not_count() {
        let dx = 0.5e-3;
        // A vertical crack in column 4 from row 1 to the bottom (row 59) under an intact top row,
        // a cone crack from the surface's row 1 down and out, and back-face spall (rows 55..60).
        let block = lattice(
            30,
            60,
            dx,
            |_, _| true,
            |i, j| (j >= 1 && (i == 4 || i == 10 + j / 3)) || j >= 55,
        );
        let profile = pit_profile(&block, dx, dx, 15e-3);
        assert_depths(&depths(&profile), &[0.0; 30], dx);
        // The old rule would have read the spall's 29.75 mm; here there is no pit.
        assert_eq!(measure_pit(&profile, dx).shape, PitShape::NoPit);
    }

    #[test]
    fn a_fully_failed_column_reads_its_deepest_failed_point() {
        let dx = 1e-3;
        // Column 2 failed through all 8 rows: 7.5 dx + dx/2 = 8 dx (the block's depth); column 5
        // failed above row 4, intact below: 4 dx.
        let block = lattice(8, 8, dx, |_, _| true, |i, j| i == 2 || (i == 5 && j < 4));
        assert_depths(
            &depths(&pit_profile(&block, dx, dx, 8e-3)),
            &[0.0, 0.0, 8.0, 0.0, 0.0, 4.0, 0.0, 0.0],
            dx,
        );
    }

    #[test]
    fn empty_bins_take_the_deeper_neighbour_inside_the_block_and_zero_outside() {
        let dx = 1e-3;
        // Columns 0, 4 and 5 have left as debris; failed tops: column 1 one row, column 3 two
        // rows, column 6 five rows, column 9 three rows. Bins 10 and 11 are beyond the block.
        let block = lattice(
            10,
            20,
            dx,
            |i, _| i != 0 && i != 4 && i != 5,
            |i, j| match i {
                1 => j < 1,
                3 => j < 2,
                6 => j < 5,
                9 => j < 3,
                _ => false,
            },
        );
        assert_depths(
            &depths(&pit_profile(&block, dx, dx, 12e-3)),
            &[1.0, 1.0, 0.0, 2.0, 5.0, 5.0, 5.0, 0.0, 0.0, 3.0, 0.0, 0.0],
            dx,
        );
        // No points at all: no pit.
        assert_depths(&depths(&pit_profile(&[], dx, dx, 3e-3)), &[0.0; 3], dx);
    }

    #[test]
    fn non_finite_and_out_of_range_points_are_skipped() {
        let dx = 1e-3;
        let mut block = lattice(4, 6, dx, |_, _| true, |_, _| false);
        let bad = [
            (f64::NAN, 0.5e-3),
            (0.5e-3, f64::NAN),
            (f64::INFINITY, 0.5e-3),
            (-0.5e-3, 10e-3),
            (4e-3, 10e-3),
        ];
        // Failed and intact versions of each bad point: none may change the profile (an intact
        // NaN depth in bin 0 would otherwise be taken as its surface).
        for (r, d) in bad {
            for failed in [true, false] {
                block.push(point(r, d, dx, failed));
            }
        }
        assert_depths(&depths(&pit_profile(&block, dx, dx, 4e-3)), &[0.0; 4], dx);
        assert!(pit_profile(&block, dx, 0.0, 4e-3).is_empty());
        assert!(pit_profile(&block, f64::NAN, dx, 4e-3).is_empty());
        assert!(pit_profile(&block, dx, dx, -1.0).is_empty());
        assert!(pit_profile(&block, dx, 1e-12, 4e-3).is_empty());
    }

    #[test]
    fn a_w_pit_and_a_v_pit_are_told_apart() {
        let dx = 0.5e-3;
        // V: column i failed through its top 20 - i rows, 10 mm on the axis, shallower outward.
        let v = lattice(30, 60, dx, |_, _| true, |i, j| j + i < 20);
        let m = measure_pit(&pit_profile(&v, dx, dx, 15e-3), dx);
        assert_eq!(m.shape, PitShape::V);
        assert!((m.depth_max_m - 10e-3).abs() < 1e-15);
        // W: 5 mm on the axis (columns 0, 1: 10 rows), 8 mm at r in [3, 3.5) mm (column 6: 16
        // rows), 2 mm at [5, 5.5) mm (column 10: 4 rows).
        let rows = |i: usize| match i {
            0 | 1 => 10,
            6 => 16,
            10 => 4,
            _ => 0,
        };
        let w = lattice(30, 60, dx, |_, _| true, |i, j| j < rows(i));
        let m = measure_pit(&pit_profile(&w, dx, dx, 15e-3), dx);
        assert_eq!(m.shape, PitShape::W);
        assert!((m.w_index - 1.6).abs() < 1e-12);
        assert!((m.depth_on_axis_m - 5e-3).abs() < 1e-15);
        // Widths: the outermost bin reached is [5, 5.5) mm; half depth (4 mm) reaches [3, 3.5).
        assert!((m.width_surface_m - 11e-3).abs() < 1e-12);
        assert!((m.width_half_depth_m - 7e-3).abs() < 1e-12);
        // Area: 2 dx (5 + 5 + 8 + 2) mm = 2e-5 m^2. Volume: annuli pi ((k+1)^2 - k^2) dx^2 times
        // depth: pi dx^2 (1 * 5 + 3 * 5 + 13 * 8 + 21 * 2) mm = pi * 0.25e-6 * 166e-3 m^3.
        assert!((m.area_2d_m2 - 2e-5).abs() < 1e-18);
        assert!((m.volume_axisymmetric_m3 - PI * 41.5e-9).abs() < 1e-20);
        // Undecided: flanks 10 % deeper than the axis (columns 0, 1: 10 rows; column 5: 11).
        let u = lattice(
            30,
            60,
            dx,
            |_, _| true,
            |i, j| {
                j < match i {
                    0 | 1 => 10,
                    5 => 11,
                    _ => 0,
                }
            },
        );
        let m = measure_pit(&pit_profile(&u, dx, dx, 15e-3), dx);
        assert_eq!(m.shape, PitShape::Undecided);
    }

    /// Points on the rim r(theta) at `n` evenly spaced angles over [0, span).
    fn rim(n: usize, span: f64, r: impl Fn(f64) -> f64) -> Vec<(f64, f64)> {
        (0..n)
            .map(|m| {
                let theta = span * (m as f64 + 0.5) / n as f64;
                (r(theta) * theta.cos(), r(theta) * theta.sin())
            })
            .collect()
    }

    #[test]
    fn rim_points_at_the_sector_centres_give_the_modes_exactly() {
        // One point per sector at its centre: R is r(theta) sampled at the sector centres, and a
        // band-limited r (modes 0, 2, 4 with 64 sectors over the full circle) comes back exactly.
        let sectors = 16;
        let r = |t: f64| 5.0 + 0.5 * (4.0 * t).cos() + 0.25 * (2.0 * t).cos();
        let points = rim(sectors, FRAC_PI_2, r);
        let modes = rim_modes(&points, sectors, true, 8).unwrap();
        assert_eq!(modes.sector_radius_m.len(), sectors);
        assert!((modes.mean_radius_m - 5.0).abs() < 1e-12);
        for (k, a) in (1..).zip(&modes.amplitudes) {
            let want = match k {
                2 => 0.05,
                4 => 0.1,
                _ => 0.0,
            };
            assert!((a - want).abs() < 1e-12, "mode {k}: {a}");
        }
        assert_eq!(modes.dominant_mode, Some(4));
    }

    #[test]
    fn a_four_petal_rim_over_the_quarter_is_mode_four() {
        // Dense points on r = 5 + 0.5 cos(4 theta) over the quarter, 32 sectors of half-width
        // h = pi / 128. Where r is monotone over a sector, its maximum is the edge value
        // 5 + a cos(k c) cos(k h) + a |sin(k c)| sin(k h) (a = 0.5, k = 4, c the centre): mode k
        // shrinks by cos(k h) and |sin| adds only modes 0, 2k, 4k, ..., raising the mean by
        // (2 / pi) a sin(k h). So A_4 = a cos(kh) / (5 + (2 / pi) a sin(kh)) = 0.4976 / 5.0312
        // = 0.0989 (the few sectors holding an extremum move it by O(a (kh)^2 k / sectors)):
        // within 0.003 of 0.1.
        let points = rim(20_000, FRAC_PI_2, |t| 5.0 + 0.5 * (4.0 * t).cos());
        let modes = rim_modes(&points, 32, true, 12).unwrap();
        assert_eq!(modes.dominant_mode, Some(4));
        assert!(
            (modes.amplitudes[3] - 0.1).abs() < 3e-3,
            "{}",
            modes.amplitudes[3]
        );
        assert!((modes.mean_radius_m - 5.0).abs() < 0.05);
        // The mirrors leave no odd mode.
        for k in (1..=12).step_by(2) {
            assert!(modes.amplitudes[k - 1] < 1e-12, "mode {k}");
        }
    }

    #[test]
    fn a_circle_has_no_modes() {
        let points = rim(20_000, 2.0 * PI, |_| 4.0);
        for quarter in [false, true] {
            // Over the quarter every point folds back into [0, pi/2].
            let modes = rim_modes(&points, 24, quarter, 10).unwrap();
            assert!((modes.mean_radius_m - 4.0).abs() < 1e-12);
            assert!(modes.amplitudes.iter().all(|&a| a < 1e-12), "{modes:?}");
        }
    }

    #[test]
    fn a_five_petal_rim_needs_the_full_circle() {
        // Same bound as the four-petal case with k = 5 and 128 sectors (h = pi / 128):
        // A_5 = 0.5 cos(5h) / (5 + (2 / pi) 0.5 sin(5h)) = 0.4962 / 5.0390 = 0.0985.
        let points = rim(40_000, 2.0 * PI, |t| 5.0 + 0.5 * (5.0 * t).cos());
        let modes = rim_modes(&points, 128, false, 12).unwrap();
        assert_eq!(modes.dominant_mode, Some(5));
        assert!(
            (modes.amplitudes[4] - 0.1).abs() < 4e-3,
            "{}",
            modes.amplitudes[4]
        );
        // The same rim read as a quarter domain folds it by the mirrors: no odd mode survives.
        let quarter = rim_modes(&points, 16, true, 12).unwrap();
        assert!(quarter.amplitudes[4] < 1e-12);
        assert_ne!(quarter.dominant_mode, Some(5));
    }

    #[test]
    fn rim_errors_are_typed() {
        let points = rim(100, FRAC_PI_2, |_| 1.0);
        assert_eq!(rim_modes(&[], 8, true, 4), Err(RimError::NoPoints));
        assert_eq!(
            rim_modes(&points, usize::MAX, false, 4),
            Err(RimError::TooManySectors(usize::MAX))
        );
        assert_eq!(
            rim_modes(&[(f64::NAN, 1.0)], 8, true, 4),
            Err(RimError::NoPoints)
        );
        assert_eq!(rim_modes(&points, 0, true, 4), Err(RimError::NoSectors));
        assert_eq!(
            rim_modes(&[(0.0, 0.0)], 8, true, 4),
            Err(RimError::ZeroRadius)
        );
        // 8 quarter sectors make 32 over the circle: modes up to 15.
        assert!(rim_modes(&points, 8, true, 15).is_ok());
        assert!(matches!(
            rim_modes(&points, 8, true, 16),
            Err(RimError::ModeNotResolved { limit: 15, .. })
        ));
        assert_eq!(rim_modes(&points, 8, false, 0).unwrap().dominant_mode, None);
    }

    #[test]
    fn three_stages_without_noise_come_back_exactly() {
        // Slopes 1, 5, 0.5 with breaks at 200 and 400 (the seed's microseconds).
        let t: Vec<f64> = (0..=60).map(|k| 10.0 * k as f64).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|&s| s + 4.0 * (s - 200.0).max(0.0) - 4.5 * (s - 400.0).max(0.0))
            .collect();
        let fit = three_stage_fit(&t, &y).unwrap();
        assert_eq!(fit.break_times, [200.0, 400.0]);
        for (got, want) in fit.slopes.iter().zip([1.0, 5.0, 0.5]) {
            assert!((got - want).abs() < 1e-9, "{got} vs {want}");
        }
        assert!(fit.residual_sum_of_squares < 1e-12);
        assert_eq!(fit.break_ranges, [[200.0, 200.0], [400.0, 400.0]]);
    }

    #[test]
    fn noise_widens_the_break_ranges_around_the_true_breaks() {
        let t: Vec<f64> = (0..=60).map(|k| 10.0 * k as f64).collect();
        let y: Vec<f64> = t
            .iter()
            .enumerate()
            .map(|(k, &s)| {
                let noise = 20.0 * (((k * 37) % 11) as f64 / 11.0 - 0.5);
                s + 4.0 * (s - 200.0).max(0.0) - 4.5 * (s - 400.0).max(0.0) + noise
            })
            .collect();
        let fit = three_stage_fit(&t, &y).unwrap();
        for (range, truth) in fit.break_ranges.iter().zip([200.0, 400.0]) {
            assert!(
                range[0] <= truth + 20.0 && range[1] >= truth - 20.0,
                "{range:?}"
            );
        }
        assert!(three_stage_fit(&t[..5], &y[..5]).is_err());
        assert!(three_stage_fit(&[0.0, 1.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0], &[0.0; 8]).is_err());
    }
}
