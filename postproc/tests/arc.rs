//! ARC boundary detection on lattice blocks (docs/metric.md §5.1).

mod common;
use common::{D0, block, jitter, snapshot};
use wetbed_postproc::{Segment, Walls, detect_boundary};

const NX: usize = 12;
const NY: usize = 8;

/// Which lattice positions (i, j) are flagged.
fn flagged(walls: &Walls, radius: f64, jitter_amp: f64) -> Vec<(usize, usize)> {
    let (mut x, mut y) = block(NX, NY, 0.0, 0.0);
    jitter(&mut x, &mut y, jitter_amp, 7);
    let snap = snapshot((x, y));
    let mask = detect_boundary(&snap, walls, radius).mask(snap.len());
    (0..snap.len())
        .filter(|&k| mask[k])
        .map(|k| (k % NX, k / NX))
        .collect()
}

fn outer_ring(skip_bottom: bool) -> Vec<(usize, usize)> {
    let mut ring = Vec::new();
    for j in 0..NY {
        for i in 0..NX {
            let on_edge = i == 0 || i == NX - 1 || j == NY - 1 || (j == 0 && !skip_bottom);
            // With a bed, the bottom corners stay flagged by their side arcs.
            let bottom_corner = j == 0 && (i == 0 || i == NX - 1);
            if on_edge || bottom_corner {
                ring.push((i, j));
            }
        }
    }
    ring
}

/// Without walls exactly the outer ring is flagged: interior particles have
/// four neighbours at d0 that each cover +-acos(d0 / 2r) (> 45 degrees for
/// r > d0 / sqrt(2)), edge particles miss the outward one.
#[test]
fn a_block_without_walls_flags_exactly_its_outer_ring() {
    for radius in [0.75 * D0, D0, 1.3 * D0] {
        assert_eq!(
            flagged(&Walls::none(), radius, 0.0),
            outer_ring(false),
            "r = {radius}"
        );
    }
}

/// A bed at y = 0 (d0/2 under the bottom row) covers the downward arcs:
/// the bottom row is not flagged, except the two corners, whose sideways
/// arcs face air.
#[test]
fn a_bed_under_the_block_unflags_the_bottom_row() {
    let bed = Walls {
        segments: vec![Segment {
            a: [-1.0, 0.0],
            b: [1.0, 0.0],
        }],
    };
    assert_eq!(flagged(&bed, D0, 0.0), outer_ring(true));
}

/// Random jitter of up to 0.1 d0 per axis flags no interior particle
/// (with the default radius d0, a neighbour at up to 1.2 d0 still covers
/// +-53 degrees).
#[test]
fn jitter_of_a_tenth_flags_no_interior_particle() {
    let ring = outer_ring(false);
    let found = flagged(&Walls::none(), D0, 0.1 * D0);
    let interior: Vec<_> = found.iter().filter(|p| !ring.contains(p)).collect();
    assert!(
        interior.is_empty(),
        "interior particles flagged: {interior:?}"
    );
}

/// A lone particle is all boundary: one arc of 2 pi.
#[test]
fn a_lone_particle_has_one_full_arc() {
    let snap = snapshot((vec![0.3], vec![0.2]));
    let b = detect_boundary(&snap, &Walls::none(), D0);
    assert_eq!(b.arcs.len(), 1);
    assert!((b.arcs[0].width - std::f64::consts::TAU).abs() < 1e-12);
}
