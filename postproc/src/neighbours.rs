//! A uniform cell list: the particles near a point without an all-pairs scan.

/// Particles binned into square cells (counting sort), so that every
/// particle within `cell` of a point lies in the 3 x 3 cells around it.
pub(crate) struct CellGrid {
    x0: f64,
    y0: f64,
    cell: f64,
    nx: usize,
    ny: usize,
    /// `start[c]..start[c + 1]` indexes `order` for cell `c`.
    start: Vec<u32>,
    /// Particle indices sorted by cell.
    order: Vec<u32>,
}

impl CellGrid {
    /// Bins the points; `min_cell` is the search radius the caller needs.
    /// Cells are widened when the bounding box would need more than 16
    /// cells per point (outliers far away), which keeps memory bounded and
    /// the 3 x 3 search correct.
    pub(crate) fn new(x: &[f64], y: &[f64], min_cell: f64) -> Self {
        let n = x.len();
        let (x0, x1) = crate::snapshot::min_max(x);
        let (y0, y1) = crate::snapshot::min_max(y);
        let (w, h) = if n == 0 {
            (0.0, 0.0)
        } else {
            (x1 - x0, y1 - y0)
        };
        let mut cell = min_cell;
        let cells_for = |c: f64| ((w / c).floor() + 1.0) * ((h / c).floor() + 1.0);
        let budget = (16 * n + 64) as f64;
        while cells_for(cell) > budget {
            cell *= 2.0;
        }
        let nx = (w / cell).floor() as usize + 1;
        let ny = (h / cell).floor() as usize + 1;
        let mut grid = CellGrid {
            x0: if n == 0 { 0.0 } else { x0 },
            y0: if n == 0 { 0.0 } else { y0 },
            cell,
            nx,
            ny,
            start: vec![0; nx * ny + 1],
            order: vec![0; n],
        };
        let cells: Vec<usize> = (0..n).map(|i| grid.cell_of(x[i], y[i])).collect();
        for &c in &cells {
            grid.start[c + 1] += 1;
        }
        for c in 0..nx * ny {
            grid.start[c + 1] += grid.start[c];
        }
        let mut fill = grid.start.clone();
        for (i, &c) in cells.iter().enumerate() {
            grid.order[fill[c] as usize] = i as u32;
            fill[c] += 1;
        }
        grid
    }

    fn cell_of(&self, x: f64, y: f64) -> usize {
        let (cx, cy) = self.cell_coords(x, y);
        cy as usize * self.nx + cx as usize
    }

    fn cell_coords(&self, x: f64, y: f64) -> (i64, i64) {
        let cx = ((x - self.x0) / self.cell).floor() as i64;
        let cy = ((y - self.y0) / self.cell).floor() as i64;
        (
            cx.clamp(0, self.nx as i64 - 1),
            cy.clamp(0, self.ny as i64 - 1),
        )
    }

    /// Calls `f(j)` for every particle in the 3 x 3 cells around (x, y):
    /// a superset of the particles within the search radius.
    pub(crate) fn for_each_near(&self, x: f64, y: f64, mut f: impl FnMut(usize)) {
        let cx = ((x - self.x0) / self.cell).floor() as i64;
        let cy = ((y - self.y0) / self.cell).floor() as i64;
        for gy in (cy - 1).max(0)..=(cy + 1).min(self.ny as i64 - 1) {
            let row = gy as usize * self.nx;
            let lo = (cx - 1).max(0);
            let hi = (cx + 1).min(self.nx as i64 - 1);
            if lo > hi {
                continue;
            }
            let first = self.start[row + lo as usize] as usize;
            let last = self.start[row + hi as usize + 1] as usize;
            for &j in &self.order[first..last] {
                f(j as usize);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cell search finds exactly the pairs a brute-force scan finds.
    #[test]
    fn finds_the_same_neighbours_as_a_scan() {
        let x: Vec<f64> = (0..200).map(|i| ((i * 37) % 101) as f64 * 0.013).collect();
        let y: Vec<f64> = (0..200).map(|i| ((i * 53) % 97) as f64 * 0.007).collect();
        let r = 0.05;
        let grid = CellGrid::new(&x, &y, r);
        for i in 0..x.len() {
            let mut found = Vec::new();
            grid.for_each_near(x[i], y[i], |j| {
                if (x[j] - x[i]).hypot(y[j] - y[i]) < r {
                    found.push(j)
                }
            });
            found.sort();
            let scan: Vec<usize> = (0..x.len())
                .filter(|&j| (x[j] - x[i]).hypot(y[j] - y[i]) < r)
                .collect();
            assert_eq!(found, scan);
        }
    }
}
