//! How the per-particle loops split into rayon tasks (the pair loop and the
//! list build split in blocks of [`crate::neighbours::BLOCK`]). Nothing here
//! changes a result: these loops are element by element or exact reductions.

/// Fewest particles per task in the loops that evaluate a model (equation
/// of state, walls, rates, checks). Why 256: at 1024 the paper's res-4 case
/// (1,314 particles) never split, so on two threads these loops ran on one
/// (2-thread physical-c0 bench 2.65 / 2.13 / 2.08 s -> 2.42 / 1.80 / 1.75 s
/// to t = 0.05 s; one thread unchanged).
pub const MODEL_MIN_LEN: usize = 256;

/// Fewest particles per task in the loops of a few flops a particle (the
/// kicks, the drift, copies, the list's staleness test): below this a split
/// costs more than it saves.
pub const STREAM_MIN_LEN: usize = 4096;

/// Most blocks per task in the pair loop's passes: rayon splits a loop only
/// as deep as its thread count asks unless a task is stolen, so a thread
/// the host holds up can keep a quarter of a pass to itself while the other
/// waits; tasks of at most four blocks leave the other thread work to take.
/// Modern bench on 2 threads against unbounded tasks (interleaved, the
/// calm runs): 1.85x / 1.88x the 1-thread rate against 1.83x / 1.85x
/// (medians of two series), one thread unchanged.
pub const PAIR_BLOCKS_MAX_LEN: usize = 4;
