//! Streamlines in the gridded velocity field (docs/metric.md §5.5, the paper's Figure 3 right).

use crate::GridFields;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The seed of the streamline generator: fixed, so every run draws the same lines.
pub const STREAMLINE_SEED: u64 = 2015;

/// Bilinear interpolation of (vx, vy) at (x, y) from the four grid nodes
/// around it (m/s); `None` unless all four are fluid (the line has left
/// the fluid).
pub fn velocity_at(grid: &GridFields, vx: &[f64], vy: &[f64], x: f64, y: f64) -> Option<[f64; 2]> {
    let s = &grid.spec;
    let fx = (x - s.x0) / s.dx;
    let fy = (y - s.y0) / s.dy;
    if !(fx >= 0.0 && fy >= 0.0) {
        return None;
    }
    let (i, j) = (fx.floor() as usize, fy.floor() as usize);
    if i + 1 >= s.nx || j + 1 >= s.ny {
        return None;
    }
    let (tx, ty) = (fx - i as f64, fy - j as f64);
    let corners = [
        j * s.nx + i,
        j * s.nx + i + 1,
        (j + 1) * s.nx + i,
        (j + 1) * s.nx + i + 1,
    ];
    if corners.iter().any(|&n| !grid.fluid[n]) {
        return None;
    }
    let weights = [
        (1.0 - tx) * (1.0 - ty),
        tx * (1.0 - ty),
        (1.0 - tx) * ty,
        tx * ty,
    ];
    let mut v = [0.0; 2];
    for (n, w) in corners.iter().zip(weights) {
        v[0] += w * vx[*n];
        v[1] += w * vy[*n];
    }
    Some(v)
}

/// One classical Runge-Kutta (RK4) step of dx/dt = v(x) of length `h` (s);
/// `None` when any stage leaves the fluid.
pub fn rk4_step(
    field: &impl Fn([f64; 2]) -> Option<[f64; 2]>,
    p: [f64; 2],
    h: f64,
) -> Option<[f64; 2]> {
    let at = |q: [f64; 2], k: [f64; 2], c: f64| [q[0] + c * k[0], q[1] + c * k[1]];
    let k1 = field(p)?;
    let k2 = field(at(p, k1, h / 2.0))?;
    let k3 = field(at(p, k2, h / 2.0))?;
    let k4 = field(at(p, k3, h))?;
    Some([
        p[0] + h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]),
        p[1] + h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]),
    ])
}

/// `seeds` streamlines from fluid grid nodes drawn with a ChaCha8 generator
/// seeded by `rng_seed` (reproducible), each integrated downstream by RK4
/// on the bilinear velocity, with steps of half a grid cell at the local
/// speed, until it leaves the fluid, stalls (speed below 1e-9 m/s) or has
/// taken 2 (nx + ny) steps. Returns the polylines (m). Needs the fields
/// `vx` and `vy`; returns no lines when they are missing.
pub fn streamlines(grid: &GridFields, seeds: usize, rng_seed: u64) -> Vec<Vec<[f64; 2]>> {
    let (Some(vx), Some(vy)) = (grid.field("vx"), grid.field("vy")) else {
        return Vec::new();
    };
    let wet: Vec<usize> = (0..grid.spec.len()).filter(|&n| grid.fluid[n]).collect();
    if wet.is_empty() {
        return Vec::new();
    }
    let mut rng = ChaCha8Rng::seed_from_u64(rng_seed);
    let field = |p: [f64; 2]| velocity_at(grid, &vx, &vy, p[0], p[1]);
    let cell = grid.spec.dx.min(grid.spec.dy);
    let max_steps = 2 * (grid.spec.nx + grid.spec.ny);
    (0..seeds)
        .map(|_| {
            let n = wet[rng.random_range(0..wet.len())];
            let s = &grid.spec;
            let mut p = [s.x(n % s.nx), s.y(n / s.nx)];
            let mut line = vec![p];
            for _ in 0..max_steps {
                let Some(v) = field(p) else { break };
                let speed = v[0].hypot(v[1]);
                if speed < 1e-9 {
                    break;
                }
                let Some(q) = rk4_step(&field, p, 0.5 * cell / speed) else {
                    break;
                };
                p = q;
                line.push(p);
            }
            line
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rigid rotation v = (-y, x): one RK4 step of h = 0.1 from (1, 0)
    /// keeps the radius to within the method's h^5/120 = 8.3e-8 per step.
    #[test]
    fn rk4_follows_a_circle() {
        let field = |p: [f64; 2]| Some([-p[1], p[0]]);
        let mut p = [1.0, 0.0];
        for _ in 0..10 {
            p = rk4_step(&field, p, 0.1).unwrap();
        }
        assert!((p[0].hypot(p[1]) - 1.0).abs() < 1e-6);
        assert!((p[1].atan2(p[0]) - 1.0).abs() < 1e-6);
    }
}
