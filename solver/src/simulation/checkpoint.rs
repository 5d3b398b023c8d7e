//! Checkpoints: the complete state a step depends on, captured and restored
//! bit for bit, in one checksummed binary file (`RUN_DIR/checkpoint`).
//!
//! A resumed run must write the same dump bytes as an uninterrupted one, so
//! the checkpoint holds every field the next step reads, in memory order
//! (the particles are sorted by cell with a *stable* sort, so their order
//! is state too): the particles (all fields, `x_prev`/`y_prev` included),
//! the rates of the last evaluation, the time, the step count and the force
//! criterion of the last momentum pass, and the reference state of the
//! Verlet neighbour list (the positions and h it was built at: the list is
//! rebuilt from them, the sort order being already restored, so its
//! candidates come in the same order). The wall models carry no state of
//! their own (the walls and the gate are functions of the case and the
//! time; wall particles, when a model has them, are particles). What the
//! step rebuilds from scratch every time (the packed pair data, the pair
//! cache) is not stored. A state added to [`Simulation`]
//! must be added here; `tests/checkpoint_resume.rs` (a run killed after a
//! checkpoint, resumed and compared dump by dump) is what proves it.
//!
//! File layout, little-endian:
//!
//! | bytes | content |
//! | --- | --- |
//! | 8 | magic `WETBEDCK` |
//! | 4 | format version (u32, [`FORMAT_VERSION`]) |
//! | 8 | payload length (u64) |
//! | payload | the sections below |
//! | 4 | CRC-32 (IEEE) of the payload |
//!
//! Payload: the wetbed version and the case (JSON text), the number of
//! dumps already written and the wall time so far, then the state. Strings
//! and arrays are a u64 length followed by the elements.

use std::path::Path;

use super::Simulation;
use crate::config::CaseConfig;
use crate::error::SolverError;
use crate::geometry::Geometry;
use crate::output::write_atomically;

/// File name of the checkpoint inside a run directory.
pub const CHECKPOINT_FILE: &str = "checkpoint";

/// The first bytes of every checkpoint.
const MAGIC: [u8; 8] = *b"WETBEDCK";

/// Version of the checkpoint layout.
pub const FORMAT_VERSION: u32 = 1;

/// Bytes before the payload: magic, version, payload length.
const HEADER_LEN: usize = 8 + 4 + 8;

/// Bytes a checkpoint takes per particle: `id` 4, `kind` 1, nine particle
/// fields, four rates and the neighbour list's x, y, h at 8 each (checked
/// against a written checkpoint by a test). A study's disk estimate uses it.
pub const BYTES_PER_PARTICLE: u64 = 4 + 1 + (9 + 4 + 3) * 8;

/// A run's checkpoint: where the run loop was and the simulation's state.
#[derive(Debug, Clone)]
pub struct Checkpoint {
    /// The case being run.
    pub case: CaseConfig,
    /// Dumps already written (the run goes on with dump number `dumps_written`).
    pub dumps_written: usize,
    /// Wall-clock time of the run so far, s.
    pub wall_time_s: f64,
    /// Simulated time of the state, s.
    pub time: f64,
    /// The encoded simulation state (see the module doc).
    state: Vec<u8>,
}

impl Simulation {
    /// Captures the state for a checkpoint of a run of `case` that has
    /// written `dumps_written` dumps in `wall_time_s` seconds.
    pub fn checkpoint(
        &self,
        case: &CaseConfig,
        dumps_written: usize,
        wall_time_s: f64,
    ) -> Checkpoint {
        let mut out = Encoder::default();
        let p = &self.particles;
        out.u32s(&p.id);
        out.u8s(&p.kind);
        for field in [
            &p.x, &p.y, &p.vx, &p.vy, &p.rho, &p.h, &p.m, &p.x_prev, &p.y_prev,
        ] {
            out.f64s(field);
        }
        let r = &self.rates;
        for field in [&r.ax, &r.ay, &r.drho, &r.dh] {
            out.f64s(field);
        }
        out.f64(self.time);
        out.u64(self.steps);
        out.f64(self.force_step);
        // The neighbour list: its order of candidates is the order of the sums.
        match self.neighbour_reference() {
            None => out.u64(0),
            Some(reference) => {
                out.u64(1);
                reference.iter().for_each(|field| out.f64s(field));
            }
        }
        Checkpoint {
            case: case.clone(),
            dumps_written,
            wall_time_s,
            time: self.time,
            state: out.bytes,
        }
    }

    /// Puts a captured state back. The particle count must be this
    /// simulation's (the same case builds the same lattice).
    fn restore(&mut self, state: &[u8]) -> Result<(), String> {
        let n = self.particles.len();
        let mut input = Decoder::new(state);
        let p = &mut self.particles;
        p.id = input.u32s(n, "id")?;
        p.kind = input.u8s(n, "kind")?;
        for (field, name) in [
            (&mut p.x, "x"),
            (&mut p.y, "y"),
            (&mut p.vx, "vx"),
            (&mut p.vy, "vy"),
            (&mut p.rho, "rho"),
            (&mut p.h, "h"),
            (&mut p.m, "m"),
            (&mut p.x_prev, "x_prev"),
            (&mut p.y_prev, "y_prev"),
        ] {
            *field = input.f64s(n, name)?;
        }
        let r = &mut self.rates;
        for (field, name) in [
            (&mut r.ax, "ax"),
            (&mut r.ay, "ay"),
            (&mut r.drho, "drho"),
            (&mut r.dh, "dh"),
        ] {
            *field = input.f64s(n, name)?;
        }
        self.time = input.f64("time")?;
        self.steps = input.u64("steps")?;
        self.force_step = input.f64("force_step")?;
        let built = input.u64("neighbour list flag")? == 1;
        let reference = if built {
            Some([
                input.f64s(n, "x_ref")?,
                input.f64s(n, "y_ref")?,
                input.f64s(n, "h_ref")?,
            ])
        } else {
            None
        };
        input.finish()?;
        if !valid_permutation(&self.particles.id) {
            return Err("the particle ids are not a permutation of 0..n".into());
        }
        if let Some(reference) = reference {
            self.restore_neighbours(reference)?;
        }
        // Whatever the last step cached belongs to the old state.
        self.cache.invalidate();
        Ok(())
    }
}

/// True when `ids` holds every number 0..len exactly once.
fn valid_permutation(ids: &[u32]) -> bool {
    let mut seen = vec![false; ids.len()];
    ids.iter().all(|&id| {
        let slot = seen.get_mut(id as usize);
        match slot {
            Some(s) if !*s => {
                *s = true;
                true
            }
            _ => false,
        }
    })
}

impl Checkpoint {
    /// Writes the checkpoint to `path` atomically (temporary file in the
    /// same directory, then rename), replacing the previous one.
    pub fn write(&self, path: &Path) -> Result<(), SolverError> {
        let case = serde_json::to_string(&self.case).map_err(|e| SolverError::output(path, e))?;
        let mut payload = Encoder::default();
        payload.text(env!("CARGO_PKG_VERSION"));
        payload.text(&case);
        payload.u64(self.dumps_written as u64);
        payload.f64(self.wall_time_s);
        payload.f64(self.time);
        payload.u8s(&self.state);
        let payload = payload.bytes;
        let mut file = Vec::with_capacity(HEADER_LEN + payload.len() + 4);
        file.extend_from_slice(&MAGIC);
        file.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        file.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        file.extend_from_slice(&payload);
        file.extend_from_slice(&crc32fast::hash(&payload).to_le_bytes());
        write_atomically(path, |out| {
            use std::io::Write;
            out.write_all(&file).map_err(|e| e.to_string())
        })
    }

    /// Reads and verifies a checkpoint (magic, version, length, checksum,
    /// wetbed version, case). Every defect is a [`SolverError::Case`]
    /// naming the file: a bad checkpoint is bad input, never a panic.
    pub fn read(path: &Path) -> Result<Checkpoint, SolverError> {
        let bad = |message: String| SolverError::Case {
            path: path.display().to_string(),
            message,
        };
        let bytes = std::fs::read(path).map_err(|e| bad(format!("cannot read it: {e}")))?;
        let payload = verified_payload(&bytes).map_err(&bad)?;
        let mut input = Decoder::new(payload);
        let version = input.text("wetbed version").map_err(&bad)?;
        if version != env!("CARGO_PKG_VERSION") {
            return Err(bad(format!(
                "written by wetbed {version}, this is {}: a resumed run would not be bit for bit the same; rerun from scratch",
                env!("CARGO_PKG_VERSION")
            )));
        }
        let case_text = input.text("case").map_err(&bad)?;
        let case: CaseConfig = serde_json::from_str(&case_text)
            .map_err(|e| bad(format!("its case does not read as a case: {e}")))?;
        case.validate().map_err(|e| bad(format!("its case: {e}")))?;
        let dumps_written = input.u64("dumps written").map_err(&bad)? as usize;
        let wall_time_s = input.f64("wall time").map_err(&bad)?;
        let time = input.f64("time").map_err(&bad)?;
        let n = input.len_prefix("state").map_err(&bad)?;
        let state = input.take(n, "state").map_err(&bad)?.to_vec();
        input.finish().map_err(&bad)?;
        Ok(Checkpoint {
            case,
            dumps_written,
            wall_time_s,
            time,
            state,
        })
    }

    /// The simulation of the checkpoint's case on `geometry`, in the
    /// captured state.
    pub fn restore(&self, geometry: &Geometry, path: &Path) -> Result<Simulation, SolverError> {
        let mut sim = Simulation::new(&self.case, geometry)?;
        sim.restore(&self.state)
            .map_err(|message| SolverError::Case {
                path: path.display().to_string(),
                message: format!("its state does not fit the case: {message}"),
            })?;
        Ok(sim)
    }
}

/// The payload of a checkpoint file after checking magic, version, length
/// and CRC, or what is wrong with the file.
fn verified_payload(bytes: &[u8]) -> Result<&[u8], String> {
    if bytes.len() < HEADER_LEN + 4 || bytes[..8] != MAGIC {
        return Err(format!(
            "not a wetbed checkpoint (expected the magic `WETBEDCK` and at least {} bytes, found {} bytes)",
            HEADER_LEN + 4,
            bytes.len()
        ));
    }
    let version = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
    if version != FORMAT_VERSION {
        return Err(format!(
            "checkpoint format version {version}, this wetbed reads version {FORMAT_VERSION}"
        ));
    }
    let len = u64::from_le_bytes(bytes[12..20].try_into().expect("8 bytes"));
    let expected = (HEADER_LEN as u64).saturating_add(len).saturating_add(4);
    if expected != bytes.len() as u64 {
        return Err(format!(
            "truncated or padded: the header announces {expected} bytes, the file has {}",
            bytes.len()
        ));
    }
    let payload = &bytes[HEADER_LEN..bytes.len() - 4];
    let stored = u32::from_le_bytes(bytes[bytes.len() - 4..].try_into().expect("4 bytes"));
    let actual = crc32fast::hash(payload);
    if stored != actual {
        return Err(format!(
            "checksum mismatch (stored CRC-32 {stored:08x}, computed {actual:08x}): the file is corrupted"
        ));
    }
    Ok(payload)
}

/// Little-endian writer of the payload.
#[derive(Default)]
struct Encoder {
    bytes: Vec<u8>,
}

impl Encoder {
    fn u64(&mut self, v: u64) {
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }
    fn f64(&mut self, v: f64) {
        // to_bits: every bit of the value, NaN payloads included.
        self.u64(v.to_bits());
    }
    fn u8s(&mut self, v: &[u8]) {
        self.u64(v.len() as u64);
        self.bytes.extend_from_slice(v);
    }
    fn text(&mut self, v: &str) {
        self.u8s(v.as_bytes());
    }
    fn u32s(&mut self, v: &[u32]) {
        self.u64(v.len() as u64);
        self.bytes.extend(v.iter().flat_map(|x| x.to_le_bytes()));
    }
    fn f64s(&mut self, v: &[f64]) {
        self.u64(v.len() as u64);
        self.bytes
            .extend(v.iter().flat_map(|x| x.to_bits().to_le_bytes()));
    }
}

/// Little-endian reader of the payload; every read names what it expected.
struct Decoder<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Decoder<'a> {
    fn new(bytes: &'a [u8]) -> Self {
        Decoder { bytes, at: 0 }
    }

    /// The next `n` bytes, or an error naming the field and the offset.
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len());
        let Some(end) = end else {
            return Err(format!(
                "payload ends at byte {} inside `{what}` ({n} bytes expected at byte {})",
                self.bytes.len(),
                self.at
            ));
        };
        let slice = &self.bytes[self.at..end];
        self.at = end;
        Ok(slice)
    }

    fn u64(&mut self, what: &str) -> Result<u64, String> {
        let b = self.take(8, what)?;
        Ok(u64::from_le_bytes(b.try_into().expect("8 bytes")))
    }

    fn f64(&mut self, what: &str) -> Result<f64, String> {
        self.u64(what).map(f64::from_bits)
    }

    fn len_prefix(&mut self, what: &str) -> Result<usize, String> {
        usize::try_from(self.u64(what)?).map_err(|_| format!("`{what}`: length overflows"))
    }

    fn text(&mut self, what: &str) -> Result<String, String> {
        let n = self.len_prefix(what)?;
        let b = self.take(n, what)?;
        String::from_utf8(b.to_vec()).map_err(|_| format!("`{what}` is not UTF-8"))
    }

    /// An array of `n` elements of `size` bytes (its length prefix checked).
    fn array(&mut self, n: usize, size: usize, what: &str) -> Result<&'a [u8], String> {
        let len = self.len_prefix(what)?;
        if len != n {
            return Err(format!(
                "`{what}` has {len} elements, the case has {n} particles"
            ));
        }
        self.take(n * size, what)
    }

    fn u8s(&mut self, n: usize, what: &str) -> Result<Vec<u8>, String> {
        self.array(n, 1, what).map(<[u8]>::to_vec)
    }

    fn u32s(&mut self, n: usize, what: &str) -> Result<Vec<u32>, String> {
        let b = self.array(n, 4, what)?;
        Ok(b.chunks_exact(4)
            .map(|c| u32::from_le_bytes(c.try_into().expect("4 bytes")))
            .collect())
    }

    fn f64s(&mut self, n: usize, what: &str) -> Result<Vec<f64>, String> {
        let b = self.array(n, 8, what)?;
        Ok(b.chunks_exact(8)
            .map(|c| f64::from_bits(u64::from_le_bytes(c.try_into().expect("8 bytes"))))
            .collect())
    }

    /// Fails when bytes are left over (a layout this version does not know).
    fn finish(&self) -> Result<(), String> {
        if self.at == self.bytes.len() {
            Ok(())
        } else {
            Err(format!(
                "{} unexpected bytes after the last field",
                self.bytes.len() - self.at
            ))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{EosKind, IntegratorKind, SmoothingMode};

    /// d = 38 mm at res 2 (320 particles), reduced c0, dynamic h and
    /// leap-frog so that every captured field (h, both rate passes) matters.
    fn case() -> CaseConfig {
        CaseConfig {
            depth: 0.038,
            res: 2,
            eos: EosKind::Morris,
            c0: 12.1,
            h: SmoothingMode::Dynamic,
            integrator: IntegratorKind::Leapfrog,
            t_end: 0.05,
            ..CaseConfig::default()
        }
    }

    fn simulation() -> Simulation {
        let case = case();
        Simulation::new(&case, &Geometry::of_case(&case)).unwrap()
    }

    /// Every particle field and the scalars, as bits.
    fn bits(sim: &Simulation) -> Vec<u64> {
        let p = &sim.particles;
        let mut out: Vec<u64> = p.id.iter().map(|&v| u64::from(v)).collect();
        out.extend(p.kind.iter().map(|&v| u64::from(v)));
        for field in [
            &p.x, &p.y, &p.vx, &p.vy, &p.rho, &p.h, &p.m, &p.x_prev, &p.y_prev,
        ] {
            out.extend(field.iter().map(|v| v.to_bits()));
        }
        out.extend([sim.time.to_bits(), sim.steps, sim.force_step.to_bits()]);
        out
    }

    fn steps(sim: &mut Simulation, n: usize) {
        for _ in 0..n {
            sim.step(f64::INFINITY).unwrap();
        }
    }

    /// Two checkpoints of the same case at two resolutions (the header the
    /// same length): the size grows by [`BYTES_PER_PARTICLE`] a particle.
    #[test]
    fn bytes_per_particle_is_what_a_checkpoint_takes() {
        let dir = tempfile::tempdir().unwrap();
        let size_and_count = |res: u32| {
            let case = CaseConfig { res, ..case() };
            let mut sim = Simulation::new(&case, &Geometry::of_case(&case)).unwrap();
            // After a step, so the neighbour list (part of the state) is built.
            steps(&mut sim, 1);
            let path = dir.path().join(format!("{CHECKPOINT_FILE}-{res}"));
            sim.checkpoint(&case, 0, 0.0).write(&path).unwrap();
            let size = std::fs::metadata(&path).unwrap().len();
            (size, sim.particles.id.len() as u64)
        };
        let (small, n_small) = size_and_count(2);
        let (large, n_large) = size_and_count(3);
        assert_eq!((large - small) / (n_large - n_small), BYTES_PER_PARTICLE);
        assert_eq!((large - small) % (n_large - n_small), 0);
    }

    /// 40 steps, a checkpoint through a file, 40 more from the restored
    /// state: bit for bit the 80 steps of one uninterrupted simulation, with
    /// each second-order integrator.
    #[test]
    fn a_restored_simulation_continues_bit_for_bit() {
        for integrator in [IntegratorKind::Leapfrog, IntegratorKind::PredictorCorrector] {
            restored_continues_bit_for_bit(CaseConfig {
                integrator,
                ..case()
            });
        }
    }

    fn restored_continues_bit_for_bit(case: CaseConfig) {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(CHECKPOINT_FILE);
        let mut straight = Simulation::new(&case, &Geometry::of_case(&case)).unwrap();
        steps(&mut straight, 40);
        straight.checkpoint(&case, 3, 1.5).write(&path).unwrap();
        steps(&mut straight, 40);

        let back = Checkpoint::read(&path).unwrap();
        assert_eq!((back.dumps_written, back.wall_time_s), (3, 1.5));
        assert_eq!(back.case, case);
        let mut resumed = back.restore(&Geometry::of_case(&back.case), &path).unwrap();
        assert_eq!(resumed.steps, 40);
        steps(&mut resumed, 40);
        let (a, b) = (bits(&resumed), bits(&straight));
        let first = a.iter().zip(&b).position(|(x, y)| x != y);
        assert!(
            a.len() == b.len() && first.is_none(),
            "the resumed state differs from the uninterrupted one at word {first:?} of {} \
             (a state of Simulation is missing from the checkpoint)",
            a.len()
        );
    }

    fn written() -> (tempfile::TempDir, std::path::PathBuf, Vec<u8>) {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(CHECKPOINT_FILE);
        let mut sim = simulation();
        steps(&mut sim, 2);
        sim.checkpoint(&case(), 1, 0.1).write(&path).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        (dir, path, bytes)
    }

    fn read_error(path: &Path, bytes: &[u8]) -> String {
        std::fs::write(path, bytes).unwrap();
        let err = Checkpoint::read(path).unwrap_err();
        assert!(matches!(err, SolverError::Case { .. }), "{err}");
        let text = err.to_string();
        assert!(text.contains(&path.display().to_string()), "{text}");
        text
    }

    /// The header is 20 bytes (8 magic + 4 version + 8 length) and the CRC
    /// the last 4, so the payload length is the file length minus 24.
    #[test]
    fn the_layout_is_magic_version_length_payload_crc() {
        let (_dir, _path, bytes) = written();
        assert_eq!(&bytes[..8], b"WETBEDCK");
        assert_eq!(u32::from_le_bytes(bytes[8..12].try_into().unwrap()), 1);
        let len = u64::from_le_bytes(bytes[12..20].try_into().unwrap());
        assert_eq!(len as usize, bytes.len() - 24);
        let crc = u32::from_le_bytes(bytes[bytes.len() - 4..].try_into().unwrap());
        assert_eq!(crc, crc32fast::hash(&bytes[20..bytes.len() - 4]));
    }

    #[test]
    fn a_flipped_bit_fails_the_checksum() {
        let (_dir, path, mut bytes) = written();
        let middle = bytes.len() / 2;
        bytes[middle] ^= 0x10;
        assert!(read_error(&path, &bytes).contains("checksum mismatch"));
    }

    #[test]
    fn truncated_empty_and_foreign_files_are_named() {
        let (_dir, path, bytes) = written();
        let text = read_error(&path, &bytes[..bytes.len() - 100]);
        assert!(text.contains("truncated"), "{text}");
        let text = read_error(&path, b"");
        assert!(text.contains("not a wetbed checkpoint"), "{text}");
        let text = read_error(&path, b"PAR1 this is a parquet file, honest");
        assert!(text.contains("not a wetbed checkpoint"), "{text}");
        let mut other_version = bytes.clone();
        other_version[8] = 9;
        let text = read_error(&path, &other_version);
        assert!(text.contains("format version 9"), "{text}");
    }

    /// A checkpoint of a res-2 case restored into a res-3 case's lattice
    /// (a hand-made mismatch) is refused with the counts.
    #[test]
    fn a_state_of_another_lattice_is_refused() {
        let (_dir, path, _bytes) = written();
        let mut back = Checkpoint::read(&path).unwrap();
        back.case.res = 3;
        let Err(err) = back.restore(&Geometry::of_case(&back.case), &path) else {
            panic!("a res-2 state fitted a res-3 lattice");
        };
        let err = err.to_string();
        assert!(err.contains("elements, the case has"), "{err}");
    }

    /// Framed with a valid header and CRC, garbage payloads reach the
    /// decoder: every one (seeded xorshift bytes, 0 to 4 kB, and huge length
    /// prefixes) must be an error, never a panic.
    #[test]
    fn garbage_with_a_valid_checksum_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(CHECKPOINT_FILE);
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut byte = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 32) as u8
        };
        let mut payloads: Vec<Vec<u8>> = (0..64)
            .map(|k| (0..k * 64).map(|_| byte()).collect())
            .collect();
        payloads.push(u64::MAX.to_le_bytes().repeat(4));
        let (_dir2, _p, real) = written();
        payloads.push(real[HEADER_LEN..real.len() - 4 - 1000].to_vec());
        for payload in payloads {
            let mut file = MAGIC.to_vec();
            file.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
            file.extend_from_slice(&(payload.len() as u64).to_le_bytes());
            file.extend_from_slice(&payload);
            file.extend_from_slice(&crc32fast::hash(&payload).to_le_bytes());
            std::fs::write(&path, &file).unwrap();
            let outcome = Checkpoint::read(&path)
                .and_then(|c| c.restore(&Geometry::of_case(&c.case), &path).map(|_| ()));
            assert!(
                outcome.is_err(),
                "a {}-byte garbage payload was accepted",
                payload.len()
            );
        }
    }

    #[test]
    fn duplicated_ids_are_not_a_permutation() {
        assert!(valid_permutation(&[2, 0, 1]));
        assert!(!valid_permutation(&[0, 0, 1]));
        assert!(!valid_permutation(&[0, 3, 1]));
    }
}
