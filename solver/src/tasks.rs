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
