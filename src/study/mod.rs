//! The parameter-study orchestration: matrices, case ids, shards, resumable runs.
