//! Domain decomposition: a simulation split over ranks in slabs along one axis, each rank
//! stepping its own particles with a halo of its neighbours' (the replicated-halo scheme of
//! distributed SPH codes: Springel 2005, MNRAS 364:1105, section 5, there with a
//! space-filling curve; slabs here, the simplest cut of a block struck along one axis).
//!
//! - **Ownership.** Rank s owns the particles whose coordinate along the slab axis lies in
//!   `[cuts[s - 1], cuts[s])`. The cuts start at the particle count's quantiles and are moved
//!   to them again when the largest rank holds more than [`IMBALANCE_LIMIT`] times the mean
//!   (a jet adds particles where it enters).
//! - **Halo.** At every build of the pair fields each rank sends the entries of its particles
//!   that lie within the pair reach of another rank's particles (the interval its particles
//!   span along the axis, widened by 2 h_max, twice that for the corrected density diffusion,
//!   whose gradients need their neighbours' neighbours). They enter the pair loop as
//!   non-real entries, like mirror ghosts, and are mirrored by the planes like real particles:
//!   a mirror ghost is never nearer to a particle on the plane's side than its source, so the
//!   halo holds every source a rank's ghosts need. Since the halo is chosen from where the
//!   particles are, not from the cuts, a particle that strays across a cut is still seen by all
//!   its neighbours until it migrates.
//! - **Migration.** At the start of each step, particles outside their rank's slab move to
//!   their owner with their whole state: fields, last rates, material history and id.
//! - **Reductions.** The time step is the minimum over ranks; energy and mass accounts stay
//!   per rank and add up ([`Simulation::global_sum`]).
//!
//! Results agree with the undivided run to round-off, not bitwise: a rank's cell grid has
//! another origin, so a particle's pair sums take their terms in another order.

pub mod comm;
#[cfg(feature = "mpi")]
pub mod mpi;

use super::checkpoint::CheckpointError;
use super::forces::{PairParticle, Rates};
use super::particles::Particles;
use super::solver::Simulation;
use super::SphError;
use crate::kernel::SUPPORT_OVER_H;
use comm::{CommError, Communicator, ReduceOp};
use nalgebra::{Matrix3, SMatrix, SVector};
use std::time::Instant;

/// The largest rank's particle count over the mean above which the cuts are moved.
pub const IMBALANCE_LIMIT: f64 = 1.1;
/// Steps between two checks of the balance.
const BALANCE_INTERVAL: u64 = 20;
/// Histogram bins per rank from which balanced cuts are read.
const BINS_PER_RANK: usize = 64;

/// A simulation's share of a decomposed run.
pub struct Domain {
    comm: Box<dyn Communicator>,
    /// The slab axis.
    axis: usize,
    /// The lower edge of ranks 1.. along the axis [m].
    cuts: Vec<f64>,
    /// Each particle's id, unique over the ranks: its index in the undivided initial set, or
    /// for a particle added later its index in its batch after all earlier ones.
    ids: Vec<u64>,
    /// The id the next added particle gets.
    next_id: u64,
    /// Particles this rank has received from others so far.
    arrivals: u64,
    /// What the exchanges cost this rank so far.
    costs: ExchangeCosts,
}

/// What a rank's exchanges have cost so far: wall time (waiting for slower ranks included) and
/// volume.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ExchangeCosts {
    /// Time in the halo exchanges: choosing and packing the entries, the all-to-all, unpacking
    /// [s].
    pub halo_s: f64,
    /// Time in the migrations and balance checks [s].
    pub migration_s: f64,
    /// Halo entries received, summed over the exchanges.
    pub halo_entries: u64,
    /// Halo exchanges (one per build of the pair fields).
    pub halo_exchanges: u64,
}

impl From<CommError> for SphError {
    fn from(source: CommError) -> Self {
        SphError::Communication { source }
    }
}

impl Domain {
    fn owner(&self, x: f64) -> usize {
        self.cuts.partition_point(|&cut| cut <= x)
    }
}

/// A decomposed run's domain as a checkpoint holds it, read and checked.
pub(super) struct SavedDomain {
    axis: usize,
    cuts: Vec<f64>,
    ids: Vec<u64>,
    next_id: u64,
    arrivals: u64,
}

/// Cuts that give each of `ranks` ranks the same number of `coordinates` (up to ties).
fn quantile_cuts(coordinates: &[f64], ranks: usize) -> Vec<f64> {
    let mut sorted = coordinates.to_vec();
    sorted.sort_by(f64::total_cmp);
    (1..ranks)
        .map(|s| {
            sorted
                .get(s * sorted.len() / ranks)
                .copied()
                .unwrap_or(f64::INFINITY)
        })
        .collect()
}

/// Words of one halo entry: position, h, the pair fields, the artificial stress (if on).
fn halo_words<const D: usize>(artificial: bool) -> usize {
    D + 1 + D + D * D + 9 + if artificial { D * D } else { 0 }
}

fn push_halo_entry<const D: usize>(
    out: &mut Vec<f64>,
    position: &SVector<f64, D>,
    h: f64,
    q: &PairParticle<D>,
    stress: Option<&SMatrix<f64, D, D>>,
) {
    out.extend(position.iter());
    out.push(h);
    out.extend(q.velocity_m_s.iter());
    out.extend(q.stress_term.iter());
    out.extend([
        q.mass_kg,
        q.density_kg_m3,
        q.volume_m3,
        q.sound_speed_m_s,
        q.pressure_over_rho,
        q.viscosity_alpha,
        f64::from(q.material),
        f64::from(u8::from(q.solid)),
        f64::from(u8::from(q.cracked)),
    ]);
    if let Some(s) = stress {
        out.extend(s.iter());
    }
}

/// A halo entry as the pair fields take it: position, h, the entry (not real), the artificial
/// stress.
pub(super) type HaloEntry<const D: usize> = (
    SVector<f64, D>,
    f64,
    PairParticle<D>,
    Option<SMatrix<f64, D, D>>,
);

fn read_halo_entry<const D: usize>(w: &[f64], artificial: bool) -> HaloEntry<D> {
    let mut at = 0;
    let mut take = |k: usize| {
        let s = &w[at..at + k];
        at += k;
        s
    };
    let position = SVector::from_column_slice(take(D));
    let h = take(1)[0];
    let velocity_m_s = SVector::from_column_slice(take(D));
    let stress_term = SMatrix::from_column_slice(take(D * D));
    let s = take(9);
    let entry = PairParticle {
        velocity_m_s,
        stress_term,
        mass_kg: s[0],
        density_kg_m3: s[1],
        volume_m3: s[2],
        sound_speed_m_s: s[3],
        pressure_over_rho: s[4],
        viscosity_alpha: s[5],
        material: s[6] as u16,
        real: false,
        solid: s[7] != 0.0,
        cracked: s[8] != 0.0,
    };
    let stress = artificial.then(|| SMatrix::from_column_slice(take(D * D)));
    (position, h, entry, stress)
}

impl<const D: usize> Simulation<D> {
    /// Splits the run over the ranks of `comm`: called on every rank with the same particles
    /// (each rank builds the whole scene), it keeps this rank's slab of them, with their
    /// history, and evaluates the rates with the halo. The slab axis is the one along which the
    /// particles spread furthest. Ring coalescing (`SphSettings::ring_coalescing`) is refused:
    /// its partners are sought among a rank's own particles; so is ring splitting.
    pub fn distribute(&mut self, comm: Box<dyn Communicator>) -> Result<(), SphError> {
        if self.settings.ring_coalescing > 0.0 {
            // A ring's partner may sit on another rank: the merges would depend on the cuts.
            return Err(SphError::InvalidSetting {
                name: "ring_coalescing",
                value: self.settings.ring_coalescing,
                reason: "must be 0 in a decomposed run (rings are not merged across ranks)",
            });
        }
        if self.settings.ring_splitting > 0.0 {
            // The new rings would need ids and owners agreed across the ranks.
            return Err(SphError::InvalidSetting {
                name: "ring_splitting",
                value: self.settings.ring_splitting,
                reason: "must be 0 in a decomposed run (rings are not split across ranks)",
            });
        }
        let p = &self.particles;
        let extent = |a: usize| {
            let (lo, hi) = p
                .position_m
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| {
                    (l.min(x[a]), h.max(x[a]))
                });
            hi - lo
        };
        let axis = (0..D)
            .max_by(|&a, &b| extent(a).total_cmp(&extent(b)))
            .unwrap_or(0);
        let coordinates: Vec<f64> = p.position_m.iter().map(|x| x[axis]).collect();
        let domain = Domain {
            cuts: quantile_cuts(&coordinates, comm.size()),
            axis,
            ids: (0..p.len() as u64).collect(),
            next_id: p.len() as u64,
            arrivals: 0,
            costs: ExchangeCosts::default(),
            comm,
        };
        let me = domain.comm.rank();
        let keep: Vec<bool> = coordinates.iter().map(|&x| domain.owner(x) == me).collect();
        self.domain = Some(domain);
        self.retain_particles(&keep);
        // This rank's share only from here on: the whole scene's buffers go.
        self.particles.shrink_to_fit();
        for v in [&mut self.eq_strain_rate, &mut self.viscosity_alpha] {
            v.shrink_to_fit();
        }
        self.rates.shrink_to_fit();
        self.deviator_rate.shrink_to_fit();
        self.fields = Default::default();
        self.pair_scratch = Default::default();
        self.half_step = Default::default();
        // The state is the undivided one's (a summed density is not summed again): only the
        // rates need the halo.
        self.evaluate_rates()?;
        self.dashpot_power_w = self.dashpot_power_now_w();
        Ok(())
    }

    /// This rank and the number of ranks ((0, 1) for an undivided run).
    pub fn rank_and_size(&self) -> (usize, usize) {
        self.domain
            .as_ref()
            .map_or((0, 1), |d| (d.comm.rank(), d.comm.size()))
    }

    /// The ids of this rank's particles, in their order (None for an undivided run, whose ids
    /// are the indices).
    pub fn particle_ids(&self) -> Option<&[u64]> {
        self.domain.as_ref().map(|d| d.ids.as_slice())
    }

    /// Particles this rank has received from others since the run was distributed.
    pub fn arrivals(&self) -> u64 {
        self.domain.as_ref().map_or(0, |d| d.arrivals)
    }

    /// What this rank's exchanges have cost since the run was distributed (None for an
    /// undivided run).
    pub fn exchange_costs(&self) -> Option<ExchangeCosts> {
        self.domain.as_ref().map(|d| d.costs)
    }

    /// The communicator of a decomposed run.
    pub fn communicator(&self) -> Option<&dyn Communicator> {
        self.domain.as_ref().map(|d| d.comm.as_ref())
    }

    /// Sums `values` over the ranks in place (nothing to do in an undivided run): the energy
    /// and mass accounts, observations.
    pub fn global_sum(&self, values: &mut [f64]) -> Result<(), SphError> {
        self.reduce(values, ReduceOp::Sum)
    }

    pub(super) fn reduce(&self, values: &mut [f64], op: ReduceOp) -> Result<(), SphError> {
        match &self.domain {
            Some(d) if d.comm.size() > 1 => Ok(d.comm.all_reduce(values, op)?),
            _ => Ok(()),
        }
    }

    /// The domain block of a checkpoint (empty for an undivided run).
    pub(super) fn domain_words(&self) -> Vec<u64> {
        let Some(d) = &self.domain else {
            return Vec::new();
        };
        let mut w = vec![
            d.comm.size() as u64,
            d.comm.rank() as u64,
            d.axis as u64,
            d.next_id,
            d.arrivals,
        ];
        w.extend(d.cuts.iter().map(|c| c.to_bits()));
        w.extend(&d.ids);
        w
    }

    /// Reads a checkpoint's domain block for `n` particles, checked against this run's rank and
    /// rank count (None for an undivided run's empty block).
    pub(super) fn read_domain_words(
        &self,
        w: &[u64],
        n: usize,
    ) -> Result<Option<SavedDomain>, CheckpointError> {
        let (rank, ranks) = self.rank_and_size();
        let (found_rank, found_ranks) = match w {
            [] => (0, 1),
            [size, rank, ..] => (*rank, *size),
            _ => return Err(CheckpointError::Domain),
        };
        if (found_rank, found_ranks) != (rank as u64, ranks as u64) {
            return Err(CheckpointError::Rank {
                rank,
                ranks,
                found_rank,
                found_ranks,
            });
        }
        if w.is_empty() {
            return Ok(None);
        }
        let cuts_end = 5 + ranks - 1;
        if w.len() != cuts_end + n || w[2] >= D as u64 {
            return Err(CheckpointError::Domain);
        }
        let cuts: Vec<f64> = w[5..cuts_end].iter().map(|&c| f64::from_bits(c)).collect();
        if cuts.iter().any(|c| c.is_nan()) || cuts.windows(2).any(|c| c[0] > c[1]) {
            return Err(CheckpointError::Domain);
        }
        let ids = w[cuts_end..].to_vec();
        let mut sorted = ids.clone();
        sorted.sort_unstable();
        if sorted.windows(2).any(|p| p[0] == p[1]) || sorted.last().is_some_and(|&id| id >= w[3]) {
            return Err(CheckpointError::Domain);
        }
        Ok(Some(SavedDomain {
            axis: w[2] as usize,
            next_id: w[3],
            arrivals: w[4],
            cuts,
            ids,
        }))
    }

    /// Sets the domain from a checkpoint's block (read by [`Simulation::read_domain_words`]).
    pub(super) fn restore_domain(&mut self, saved: Option<SavedDomain>) {
        if let (Some(d), Some(saved)) = (&mut self.domain, saved) {
            d.axis = saved.axis;
            d.cuts = saved.cuts;
            d.ids = saved.ids;
            d.next_id = saved.next_id;
            d.arrivals = saved.arrivals;
        }
    }

    /// The particles of `new` this rank owns (all of them in an undivided run), with their ids.
    pub(super) fn own_share(&mut self, new: &Particles<D>) -> Option<Particles<D>> {
        let d = self.domain.as_mut()?;
        let me = d.comm.rank();
        let keep: Vec<bool> = new
            .position_m
            .iter()
            .map(|x| d.owner(x[d.axis]) == me)
            .collect();
        let first = d.next_id;
        d.ids.extend(
            keep.iter()
                .enumerate()
                .filter(|(_, k)| **k)
                .map(|(i, _)| first + i as u64),
        );
        d.next_id += new.len() as u64;
        let mut share = new.clone();
        share.retain(&keep);
        Some(share)
    }

    /// Keeps the ids of the particles i with keep[i].
    pub(super) fn retain_ids(&mut self, keep: &[bool]) {
        if let Some(d) = &mut self.domain {
            let mut k = keep.iter();
            d.ids.retain(|_| *k.next().unwrap_or(&true));
        }
    }

    /// The entries of the other ranks' particles within reach of this rank's, with the largest h
    /// over all ranks [m] (none and 0 in an undivided run): the mirror ghosts are made within
    /// the reach the undivided run uses.
    pub(super) fn halo(&mut self) -> Result<(Vec<HaloEntry<D>>, f64), SphError> {
        if !self.domain.as_ref().is_some_and(|d| d.comm.size() > 1) {
            return Ok((Vec::new(), 0.0));
        }
        let started = Instant::now();
        let halo = self.exchange_halo()?;
        if let Some(d) = &mut self.domain {
            d.costs.halo_s += started.elapsed().as_secs_f64();
            d.costs.halo_entries += halo.0.len() as u64;
            d.costs.halo_exchanges += 1;
        }
        Ok(halo)
    }

    /// [`Simulation::halo`]'s exchange.
    fn exchange_halo(&self) -> Result<(Vec<HaloEntry<D>>, f64), SphError> {
        let d = self.domain.as_ref().expect("a decomposed run");
        let (p, axis, me) = (&self.particles, d.axis, d.comm.rank());
        let (mut lo, mut hi, mut h_max) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
        for (x, h) in p.position_m.iter().zip(&p.smoothing_length_m) {
            lo = lo.min(x[axis]);
            hi = hi.max(x[axis]);
            h_max = h_max.max(*h);
        }
        let spans = d.comm.all_gather(&[lo, hi, h_max])?;
        let h_max = spans.iter().fold(0.0f64, |a, s| a.max(s[2]));
        let s = &self.settings;
        let neighbours_of_neighbours = s.density_diffusion > 0.0 && s.density_diffusion_correction;
        let reach = SUPPORT_OVER_H * h_max * if neighbours_of_neighbours { 2.0 } else { 1.0 };
        let artificial = s.artificial_stress_epsilon > 0.0;
        let mut outgoing = vec![Vec::new(); d.comm.size()];
        let mut entry = Vec::new();
        for i in 0..p.len() {
            let x = p.position_m[i][axis];
            entry.clear();
            for (rank, span) in spans.iter().enumerate() {
                if rank == me || x < span[0] - reach || x > span[1] + reach {
                    continue;
                }
                if entry.is_empty() {
                    let stress = artificial.then(|| self.artificial_stress(i));
                    push_halo_entry(
                        &mut entry,
                        &p.position_m[i],
                        p.smoothing_length_m[i],
                        &self.pair_particle(i),
                        stress.as_ref(),
                    );
                }
                outgoing[rank].extend_from_slice(&entry);
            }
        }
        let incoming = d.comm.all_to_all(outgoing)?;
        let words = halo_words::<D>(artificial);
        let entries = incoming
            .iter()
            .flat_map(|w| w.chunks_exact(words))
            .map(|w| read_halo_entry(w, artificial))
            .collect();
        Ok((entries, h_max))
    }

    /// Moves the particles outside this rank's slab to their owners, after moving the cuts if
    /// the ranks' loads have drifted apart (at the start of a step; nothing in an undivided run).
    pub(super) fn migrate(&mut self) -> Result<(), SphError> {
        if !self.domain.as_ref().is_some_and(|d| d.comm.size() > 1) {
            return Ok(());
        }
        let started = Instant::now();
        let result = self.exchange_migrants();
        if let Some(d) = &mut self.domain {
            d.costs.migration_s += started.elapsed().as_secs_f64();
        }
        result
    }

    /// [`Simulation::migrate`]'s exchange.
    fn exchange_migrants(&mut self) -> Result<(), SphError> {
        let d = self.domain.as_ref().expect("a decomposed run");
        let (size, me, axis) = (d.comm.size(), d.comm.rank(), d.axis);
        if self.steps % BALANCE_INTERVAL == 0 {
            let cuts = self.balanced_cuts()?;
            if let (Some(cuts), Some(d)) = (cuts, self.domain.as_mut()) {
                d.cuts = cuts;
            }
        }
        let d = self.domain.as_ref().expect("checked above");
        let p = &self.particles;
        let owners: Vec<usize> = p.position_m.iter().map(|x| d.owner(x[axis])).collect();
        let mut outgoing = vec![Vec::new(); size];
        for (i, &owner) in owners.iter().enumerate().filter(|(_, &o)| o != me) {
            let out = &mut outgoing[owner];
            let material = p.material[i];
            out.extend([d.ids[i] as f64, f64::from(material)]);
            out.extend(p.position_m[i].iter());
            out.extend(p.velocity_m_s[i].iter());
            out.extend([
                p.mass_kg[i],
                p.density_kg_m3[i],
                p.energy_j_kg[i],
                p.smoothing_length_m[i],
                p.pressure_pa[i],
                p.sound_speed_m_s[i],
            ]);
            out.extend(p.deviator_pa[i].iter());
            let r = &self.rates[i];
            out.extend(r.acceleration_m_s2.iter());
            out.extend([r.density_rate_kg_m3_s, r.energy_rate_w_kg]);
            out.extend(r.velocity_gradient_per_s.iter());
            out.extend(r.xsph_m_s.iter());
            out.extend([r.max_viscous_mu_m_s, r.radial_moment]);
            out.extend(self.deviator_rate[i].iter());
            out.extend([self.eq_strain_rate[i], self.viscosity_alpha[i]]);
            self.materials[material as usize].push_history_of(self.members.slot(i), out);
        }
        let incoming = d.comm.all_to_all(outgoing)?;
        let keep: Vec<bool> = owners.iter().map(|&o| o == me).collect();
        if keep.iter().any(|k| !k) {
            self.retain_particles(&keep);
        }
        if incoming.iter().all(|w| w.is_empty()) {
            return Ok(());
        }
        self.receive_migrants(&incoming);
        Ok(())
    }

    /// Appends the migrants of `incoming` (as [`Simulation::migrate`] packs them).
    fn receive_migrants(&mut self, incoming: &[Vec<f64>]) {
        let first = self.particles.len();
        // Each arrival's history words, set once the arrivals have their slots.
        let mut histories: Vec<&[f64]> = Vec::new();
        let mut arrived = Particles::<D>::default();
        for words in incoming {
            let mut at = 0;
            while at < words.len() {
                let mut take = |k: usize| {
                    let s = &words[at..at + k];
                    at += k;
                    s
                };
                let head = take(2);
                let (id, material) = (head[0] as u64, head[1] as u16);
                let position = SVector::from_column_slice(take(D));
                let velocity = SVector::from_column_slice(take(D));
                let s = take(6);
                arrived.push(position, velocity, s[0], s[1], s[2], material);
                let last = arrived.len() - 1;
                arrived.smoothing_length_m[last] = s[3];
                arrived.pressure_pa[last] = s[4];
                arrived.sound_speed_m_s[last] = s[5];
                arrived.deviator_pa[last] = Matrix3::from_column_slice(take(9));
                let acceleration_m_s2 = SVector::from_column_slice(take(D));
                let s = take(2);
                let (density_rate_kg_m3_s, energy_rate_w_kg) = (s[0], s[1]);
                let velocity_gradient_per_s = SMatrix::from_column_slice(take(D * D));
                let xsph_m_s = SVector::from_column_slice(take(D));
                let s = take(2);
                self.rates.push(Rates {
                    acceleration_m_s2,
                    density_rate_kg_m3_s,
                    energy_rate_w_kg,
                    velocity_gradient_per_s,
                    xsph_m_s,
                    max_viscous_mu_m_s: s[0],
                    radial_moment: s[1],
                });
                self.deviator_rate.push(Matrix3::from_column_slice(take(9)));
                let s = take(2);
                self.eq_strain_rate.push(s[0]);
                self.viscosity_alpha.push(s[1]);
                let history_words = self.materials[material as usize].history_words_per_particle();
                histories.push(take(history_words));
                if let Some(d) = &mut self.domain {
                    d.ids.push(id);
                    d.arrivals += 1;
                }
            }
        }
        self.particles.extend(&arrived);
        // Arrivals come last in each material's list, with the default history `resize` gives.
        self.update_members();
        for (k, words) in histories.iter().enumerate() {
            let i = first + k;
            let slot = self.members.slot(i);
            self.materials[self.particles.material[i] as usize].set_history_of(slot, words);
        }
        self.dashpot_power_w = self.dashpot_power_now_w();
    }

    /// Cuts at the particle count's quantiles (read off a histogram of all ranks' particles
    /// along the axis) if the largest rank holds more than [`IMBALANCE_LIMIT`] times the mean,
    /// else None.
    fn balanced_cuts(&self) -> Result<Option<Vec<f64>>, SphError> {
        let d = self.domain.as_ref().expect("a decomposed run");
        let (size, axis) = (d.comm.size(), d.axis);
        let n = self.particles.len() as f64;
        let mut load = [n, n];
        d.comm.all_reduce(&mut load[..1], ReduceOp::Max)?;
        d.comm.all_reduce(&mut load[1..], ReduceOp::Sum)?;
        let (largest, total) = (load[0], load[1]);
        if largest <= IMBALANCE_LIMIT * total / size as f64 {
            return Ok(None);
        }
        let coordinate = |i: usize| self.particles.position_m[i][axis];
        let mut span = [f64::INFINITY, f64::INFINITY];
        for i in 0..self.particles.len() {
            span[0] = span[0].min(coordinate(i));
            span[1] = span[1].min(-coordinate(i));
        }
        d.comm.all_reduce(&mut span, ReduceOp::Min)?;
        let (lo, hi) = (span[0], -span[1]);
        let bins = BINS_PER_RANK * size;
        let width = (hi - lo) / bins as f64;
        let mut histogram = vec![0.0; bins];
        for i in 0..self.particles.len() {
            let bin = ((coordinate(i) - lo) / width) as usize;
            histogram[bin.min(bins - 1)] += 1.0;
        }
        d.comm.all_reduce(&mut histogram, ReduceOp::Sum)?;
        let mut cuts = Vec::with_capacity(size - 1);
        let mut cumulative = 0.0;
        for (bin, count) in histogram.iter().enumerate() {
            cumulative += count;
            while cuts.len() < size - 1
                && cumulative >= total * (cuts.len() + 1) as f64 / size as f64
            {
                cuts.push(lo + (bin + 1) as f64 * width);
            }
        }
        Ok(Some(cuts))
    }
}

#[cfg(test)]
mod tests;
