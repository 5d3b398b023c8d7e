//! The particle state as structure-of-arrays.

use rayon::prelude::*;

/// Particle kind, the dump's `kind` column.
pub mod kind {
    /// Fluid.
    pub const FLUID: u8 = 0;
    /// Fixed wall particle (dynamic boundary particles only).
    pub const WALL: u8 = 1;
    /// Gate particle (dynamic boundary particles only).
    pub const GATE: u8 = 2;
}

/// Positions, velocities, densities, smoothing lengths and masses of all
/// particles, one `Vec` per field. The order changes (particles are sorted
/// by cell every step); `id` is the stable identity.
#[derive(Debug, Clone, Default)]
pub struct Particles {
    /// Stable id, 0..n in lattice order.
    pub id: Vec<u32>,
    /// Kind (see [`kind`]).
    pub kind: Vec<u8>,
    /// Position x, m.
    pub x: Vec<f64>,
    /// Position y, m.
    pub y: Vec<f64>,
    /// Velocity x, m/s.
    pub vx: Vec<f64>,
    /// Velocity y, m/s.
    pub vy: Vec<f64>,
    /// Density, kg/m^3.
    pub rho: Vec<f64>,
    /// Smoothing length, m.
    pub h: Vec<f64>,
    /// Mass per unit depth, kg/m.
    pub m: Vec<f64>,
    /// Position x before the last drift, m (for the wall-crossing check).
    pub x_prev: Vec<f64>,
    /// Position y before the last drift, m.
    pub y_prev: Vec<f64>,
}

impl Particles {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Appends one particle at rest.
    pub fn push(&mut self, kind: u8, pos: [f64; 2], rho: f64, h: f64, m: f64) {
        self.id.push(self.x.len() as u32);
        self.kind.push(kind);
        self.x.push(pos[0]);
        self.y.push(pos[1]);
        self.vx.push(0.0);
        self.vy.push(0.0);
        self.rho.push(rho);
        self.h.push(h);
        self.m.push(m);
        self.x_prev.push(pos[0]);
        self.y_prev.push(pos[1]);
    }

    /// Count of particles of one kind.
    pub fn count(&self, which: u8) -> usize {
        self.kind.iter().filter(|&&k| k == which).count()
    }

    /// Reorders every field: new position k holds old particle `order[k]`.
    /// `scratch` is reused between calls so that sorting does not allocate;
    /// the fields are gathered in parallel, one task each.
    pub fn permute(&mut self, order: &[u32], scratch: &mut PermuteScratch) {
        let values = [
            &mut self.x,
            &mut self.y,
            &mut self.vx,
            &mut self.vy,
            &mut self.rho,
            &mut self.h,
            &mut self.m,
            &mut self.x_prev,
            &mut self.y_prev,
        ];
        scratch.values.resize_with(values.len(), Vec::new);
        rayon::join(
            || {
                gather(&mut self.id, order, &mut scratch.ids);
                gather(&mut self.kind, order, &mut scratch.kinds);
            },
            || permute_fields(values, order, &mut scratch.values),
        );
    }
}

/// Reorders each of `fields` by `order` (see [`Particles::permute`]), in
/// parallel, with one scratch buffer a field.
pub(crate) fn permute_fields<const N: usize>(
    fields: [&mut Vec<f64>; N],
    order: &[u32],
    scratch: &mut [Vec<f64>],
) {
    fields
        .into_par_iter()
        .zip(scratch)
        .for_each(|(field, tmp)| gather(field, order, tmp));
}

/// `v` reordered: new position k holds old `v[order[k]]`; `tmp` takes the
/// old buffer (reused by the next call, so nothing is copied back).
fn gather<T: Copy>(v: &mut Vec<T>, order: &[u32], tmp: &mut Vec<T>) {
    tmp.clear();
    tmp.extend(order.iter().map(|&k| v[k as usize]));
    std::mem::swap(v, tmp);
}

/// Reusable buffers of [`Particles::permute`].
#[derive(Debug, Clone, Default)]
pub struct PermuteScratch {
    ids: Vec<u32>,
    kinds: Vec<u8>,
    values: Vec<Vec<f64>>,
}
