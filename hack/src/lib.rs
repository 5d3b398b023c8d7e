//! Feature unification only: no code. See `Cargo.toml` for why it exists.
