//! Verlet neighbour lists built on a cell grid: O(N) per rebuild, rebuilt only when
//! something has moved more than half the skin.
//!
//! A pair (i, j), i < j, enters the list when |xⱼ − xᵢ| < rᵢ + rⱼ + s (s the skin).
//! Between rebuilds no particle and no wall moves more than s/2, so no pair can come
//! into contact unseen. The list is a half list in compressed rows: row i holds the
//! j > i, sorted, and beside each entry the contact's shear displacement, so the
//! force loop walks memory in order. On a rebuild, shear displacements are carried
//! over by merging the old and new sorted rows (a pair that stays listed keeps its
//! history; a pair that was not touching has none). Rolling moments and bond flags
//! are carried the same way; a bonded pair that leaves the list (apart by more than
//! the skin) loses its bond.
//!
//! The grid (`geometry`'s `CellGrid`, filled by counting sort) has cells of edge
//! 2·r_max + s, so every partner of i lies in the 27 cells around i's cell. The grid
//! is dense over the particles' bounding box; if that box is so sparse that the cell
//! count would exceed 8·N + 4096, the cell edge is enlarged until it does not (more
//! candidates, still linear memory).
//!
//! The particle index range is cut into *chunks* of about equal work for the
//! parallel force loop. The cut depends only on the list, never on the number of
//! threads, so results are bitwise identical on any thread count.

use crate::team::Team;
use crate::wall::TriMeshWall;
use geometry::{CellGrid, GridShape};
use glam::DVec3;

/// Particles per block when rows are built in parallel.
const BUILD_BLOCK: usize = 1024;

#[derive(Debug, Clone, Default)]
pub(crate) struct NeighbourList {
    /// Row starts, N + 1 entries.
    pub start: Vec<u32>,
    /// Partner of each entry.
    pub j: Vec<u32>,
    /// Shear displacement of each entry's contact, m (zero when not touching).
    pub shear: Vec<DVec3>,
    /// Rolling-resistance moment of each entry's contact, N·m; empty when the model
    /// has no rolling resistance.
    pub roll: Vec<DVec3>,
    /// Whether each entry's contact is bonded; empty when the model has no bonds.
    pub bond: Vec<bool>,
    /// Positions when built, m.
    pub ref_pos: Vec<DVec3>,
    /// Wall offsets when built, m.
    pub ref_wall_offset: Vec<DVec3>,
    /// Skin, m.
    pub skin: f64,
    /// Wall candidate rows: start per particle, N + 1 entries.
    pub wall_start: Vec<u32>,
    /// (wall, triangle) candidates within rᵢ + s.
    pub wall_cand: Vec<(u16, u32)>,
    /// Chunk boundaries: chunk c covers particles bounds[c]..bounds[c+1].
    pub bounds: Vec<u32>,
    /// Chunk of every particle.
    pub chunk_of: Vec<u16>,
    /// False until first built, and after particles or walls are added.
    pub valid: bool,
}

impl NeighbourList {
    /// Number of chunks.
    pub fn chunk_count(&self) -> usize {
        self.bounds.len().saturating_sub(1)
    }

    /// True when a rebuild is needed: invalid, or the largest particle displacement
    /// plus the largest wall displacement since the build exceeds skin/2.
    pub fn needs_rebuild(&self, max_disp2: f64, walls: &[TriMeshWall]) -> bool {
        if !self.valid || self.ref_wall_offset.len() != walls.len() {
            return true;
        }
        let wall_disp = walls
            .iter()
            .zip(&self.ref_wall_offset)
            .map(|(w, o)| (w.offset - *o).length())
            .fold(0.0, f64::max);
        max_disp2.sqrt() + wall_disp > 0.5 * self.skin
    }

    /// Rebuilds the lists for the current positions, carrying shear histories over.
    #[allow(clippy::too_many_arguments)] // the arrays and walls as the neighbour stage holds them
    pub fn rebuild(
        &mut self,
        team: &Team<'_>,
        pos: &[DVec3],
        radius: &[f64],
        walls: &[TriMeshWall],
        skin: f64,
        rolling: bool,
        bonds: bool,
    ) {
        let n = pos.len();
        let grid = cell_grid(pos, radius, skin);
        let old = std::mem::take(self);
        let mut blocks: Vec<Option<Block>> = (0..n.div_ceil(BUILD_BLOCK)).map(|_| None).collect();
        team.for_each_mut(&mut blocks, |b, slot| {
            let lo = b * BUILD_BLOCK;
            let hi = (lo + BUILD_BLOCK).min(n);
            *slot = Some(build_block(
                lo..hi,
                pos,
                radius,
                walls,
                skin,
                &grid,
                &old,
                Carry { rolling, bonds },
            ));
        });
        let blocks: Vec<Block> = blocks.into_iter().flatten().collect();
        let mut start = Vec::with_capacity(n + 1);
        let mut wall_start = Vec::with_capacity(n + 1);
        let total: usize = blocks.iter().map(|b| b.j.len()).sum();
        let total_w: usize = blocks.iter().map(|b| b.wall_cand.len()).sum();
        let mut j = Vec::with_capacity(total);
        let mut shear = Vec::with_capacity(total);
        let mut roll = Vec::with_capacity(if rolling { total } else { 0 });
        let mut bond = Vec::with_capacity(if bonds { total } else { 0 });
        let mut wall_cand = Vec::with_capacity(total_w);
        start.push(0u32);
        wall_start.push(0u32);
        for b in blocks {
            let base = j.len() as u32;
            start.extend(b.row_end.iter().map(|e| base + e));
            let wbase = wall_cand.len() as u32;
            wall_start.extend(b.wall_row_end.iter().map(|e| wbase + e));
            j.extend_from_slice(&b.j);
            shear.extend_from_slice(&b.shear);
            roll.extend_from_slice(&b.roll);
            bond.extend_from_slice(&b.bond);
            wall_cand.extend_from_slice(&b.wall_cand);
        }
        let (bounds, chunk_of) = cut_chunks(&start, &wall_start);
        *self = NeighbourList {
            start,
            j,
            shear,
            roll,
            bond,
            ref_pos: pos.to_vec(),
            ref_wall_offset: walls.iter().map(|w| w.offset).collect(),
            skin,
            wall_start,
            wall_cand,
            bounds,
            chunk_of,
            valid: true,
        };
    }
}

struct Block {
    row_end: Vec<u32>,
    j: Vec<u32>,
    shear: Vec<DVec3>,
    roll: Vec<DVec3>,
    bond: Vec<bool>,
    wall_row_end: Vec<u32>,
    wall_cand: Vec<(u16, u32)>,
}

/// Which per-entry histories besides the shear displacement a rebuild carries.
#[derive(Clone, Copy)]
struct Carry {
    rolling: bool,
    bonds: bool,
}

#[allow(clippy::too_many_arguments)] // one block of `rebuild`: its range and all `rebuild` was given
fn build_block(
    range: std::ops::Range<usize>,
    pos: &[DVec3],
    radius: &[f64],
    walls: &[TriMeshWall],
    skin: f64,
    grid: &CellGrid<3>,
    old: &NeighbourList,
    carry: Carry,
) -> Block {
    let Carry { rolling, bonds } = carry;
    let mut b = Block {
        row_end: Vec::with_capacity(range.len()),
        j: Vec::with_capacity(range.len() * 8),
        shear: Vec::with_capacity(range.len() * 8),
        roll: Vec::new(),
        bond: Vec::new(),
        wall_row_end: Vec::with_capacity(range.len()),
        wall_cand: Vec::new(),
    };
    // Histories are carried whenever the old list has a row for the particle: a
    // list made invalid by moved or appended particles (indices never change) keeps
    // its contacts' shear, rolling and bond state.
    let old_rows = old.start.len().saturating_sub(1);
    let old_roll = old.roll.len() == old.j.len();
    let old_bond = old.bond.len() == old.j.len();
    let mut tris = Vec::new();
    for i in range {
        let row0 = b.j.len();
        let pi = pos[i];
        let ri = radius[i];
        grid.for_each_near(pi.to_array(), |j| {
            if j > i {
                let reach = ri + radius[j] + skin;
                if (pos[j] - pi).length_squared() < reach * reach {
                    b.j.push(j as u32);
                }
            }
        });
        b.j[row0..].sort_unstable();
        // Carry histories over by merging the sorted old and new rows.
        if i < old_rows {
            let (o0, o1) = (old.start[i] as usize, old.start[i + 1] as usize);
            let oj = &old.j[o0..o1];
            let mut k = 0;
            for e in row0..b.j.len() {
                let jj = b.j[e];
                while k < oj.len() && oj[k] < jj {
                    k += 1;
                }
                let same = k < oj.len() && oj[k] == jj;
                b.shear
                    .push(if same { old.shear[o0 + k] } else { DVec3::ZERO });
                if rolling {
                    b.roll.push(if same && old_roll {
                        old.roll[o0 + k]
                    } else {
                        DVec3::ZERO
                    });
                }
                if bonds {
                    b.bond.push(same && old_bond && old.bond[o0 + k]);
                }
            }
        } else {
            b.shear.resize(b.j.len(), DVec3::ZERO);
            if rolling {
                b.roll.resize(b.j.len(), DVec3::ZERO);
            }
            if bonds {
                b.bond.resize(b.j.len(), false);
            }
        }
        b.row_end.push(b.j.len() as u32);
        // Wall candidates.
        for (w, wall) in walls.iter().enumerate() {
            tris.clear();
            wall.candidates_near(pi, ri + skin, &mut tris);
            b.wall_cand.extend(tris.iter().map(|&t| (w as u16, t)));
        }
        b.wall_row_end.push(b.wall_cand.len() as u32);
    }
    b
}

/// How many chunks the force loop of `particles` particles is cut into: one per
/// 1 024 particles, between 1 and 32. It depends on the particle count only, so the
/// cut (and every sum) is the same whatever the number of threads.
pub(crate) fn chunks_for(particles: usize) -> usize {
    (particles / 1024).clamp(1, 32)
}

/// Cuts particles into chunks of about equal work (pairs + wall candidates + one per
/// particle), [`chunks_for`] of them.
fn cut_chunks(start: &[u32], wall_start: &[u32]) -> (Vec<u32>, Vec<u16>) {
    let n = start.len() - 1;
    let chunks = chunks_for(n);
    let work = |i: usize| (start[i] + wall_start[i]) as u64 + i as u64;
    let total = work(n).max(1);
    let mut bounds = vec![0u32];
    let mut i = 0usize;
    for c in 1..chunks {
        let target = total * c as u64 / chunks as u64;
        while i < n && work(i) < target {
            i += 1;
        }
        if i as u32 > *bounds.last().unwrap() && i < n {
            bounds.push(i as u32);
        }
    }
    bounds.push(n as u32);
    let mut chunk_of = vec![0u16; n];
    for c in 0..bounds.len() - 1 {
        for k in bounds[c]..bounds[c + 1] {
            chunk_of[k as usize] = c as u16;
        }
    }
    (bounds, chunk_of)
}

/// The cell grid of a rebuild: cells of edge 2·r_max + s over the particles' bounding
/// box, enlarged by factors of 1.5 until there are at most 8·N + 4096 cells, holding
/// the particle indices by counting sort.
fn cell_grid(pos: &[DVec3], radius: &[f64], skin: f64) -> CellGrid<3> {
    let n = pos.len();
    let r_max = radius.iter().copied().fold(0.0, f64::max);
    let (mut lo, mut hi) = (DVec3::splat(f64::MAX), DVec3::splat(f64::MIN));
    for p in pos {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    if n == 0 {
        lo = DVec3::ZERO;
        hi = DVec3::ZERO;
    }
    let (lo, hi) = (lo.to_array(), hi.to_array());
    let mut h = (2.0 * r_max + skin).max(1e-12);
    let cap = 8 * n + 4096;
    let mut dims = GridShape::dims_covering(lo, hi, h);
    while dims.iter().map(|&d| d as u128).product::<u128>() > cap as u128 {
        h *= 1.5;
        dims = GridShape::dims_covering(lo, hi, h);
    }
    CellGrid::with_points(
        GridShape::new(lo, h, dims),
        pos.iter().map(|p| p.to_array()),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chunks_cover_all_particles_in_order() {
        let start: Vec<u32> = (0..=5000u32).map(|i| i * 3).collect();
        let wall_start = vec![0u32; 5001];
        let (b, of) = cut_chunks(&start, &wall_start);
        assert_eq!(b[0], 0);
        assert_eq!(*b.last().unwrap(), 5000);
        assert!(b.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(b.len() - 1, 4);
        assert_eq!(of[0], 0);
        assert_eq!(of[4999] as usize, b.len() - 2);
    }
}
