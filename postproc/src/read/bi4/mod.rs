//! DualSPHysics' own output folder, read natively: `Part_Head.ibi4` (the
//! case: constants and particle blocks) and `Part_NNNN.bi4` (one frame
//! each), both JBinaryData files ([`jbd`]).
//!
//! What each file holds, read from DualSPHysics' `JPartDataHead.cpp` and
//! `JPartDataBi4.cpp`:
//! - `Part_Head.ibi4`, item `JPartDataHead`: `FmtVersion` 180324, `Data2d`,
//!   `Npiece`, `Dp`, `B`, `Gamma`, `RhopZero`, `CaseNfixed`,
//!   `CaseNmoving`, `CaseNfloat`, ..., and the item `MkBlocks` (`Count`,
//!   then `MkBlock_000`, `MkBlock_001`, ... each with `Type` = `Fixed`,
//!   `Moving`, `Floating` or `Fluid` and `Count`). Ids are handed out block
//!   by block, the boundary blocks first, so the fluid ids start at the
//!   number of boundary particles.
//! - `Part_NNNN.bi4`, item `JPartDataBi4` with the item `PART_NNNN`:
//!   `TimeStep` (s), `Npok` (particles in the file) and the arrays `Idp`
//!   (uint) or `Idpd` (ullong), `Pos` (float3) or `Posd` (double3, with
//!   `SavePosDouble`), `Vel` (float3, m/s) and `Rhop` (float, kg/m^3).
//!
//! 2-D runs are in the x-z plane: z is the vertical. The pressure is not
//! stored; it is Tait's, from the density and the head's constants
//! ([`tait_pressure`]), as DualSPHysics' own post-processing tools compute it.

mod jbd;

use crate::{PostError, Snapshot};
use jbd::{Array, DataType, Item, ValueData};
use std::path::Path;

/// The name of the case header in a DualSPHysics output folder.
pub const HEAD_FILE: &str = "Part_Head.ibi4";

/// The `FmtVersion` of the `Part_Head.ibi4` layout this reader knows
/// (`JPartDataHead::FmtVersionDef`, 24 March 2018; the same in the 2023 source).
const HEAD_FMT_VERSION: i128 = 180_324;

/// The arrays a frame is read for.
const PART_ARRAYS: [&str; 6] = ["Idp", "Idpd", "Pos", "Posd", "Vel", "Rhop"];

/// The case constants and particle ranges of a DualSPHysics run, from its
/// `Part_Head.ibi4`.
#[derive(Debug, Clone, PartialEq)]
pub struct Bi4Case {
    /// Particle spacing `Dp`, m.
    pub dp: f64,
    /// Reference density `RhopZero`, kg/m^3.
    pub rho0: f64,
    /// Tait's coefficient `B` (DualSPHysics' CteB = c0^2 rho0 / gamma), Pa.
    pub b: f64,
    /// Tait's exponent `Gamma`.
    pub gamma: f64,
    /// The first fluid particle id: smaller ids are boundary particles.
    pub first_fluid_id: u64,
}

/// Tait's equation of state (Monaghan 1994; docs/model.md §3, beyond the
/// paper): P = B ((rho / rho0)^gamma - 1), Pa, with B = c0^2 rho0 / gamma
/// (DualSPHysics stores B itself).
pub fn tait_pressure(rho: f64, rho0: f64, b: f64, gamma: f64) -> f64 {
    b * ((rho / rho0).powf(gamma) - 1.0)
}

/// True for a frame file name, `Part_` + digits + `.bi4` (not the head,
/// `PartInfo.ibi4`, `PartOut_*.obi4` or a piece `Part_p00_*.bi4`).
pub fn is_bi4_part_file(path: &Path) -> bool {
    path.file_name()
        .and_then(|n| n.to_str())
        .and_then(|n| n.strip_prefix("Part_"))
        .and_then(|n| n.strip_suffix(".bi4"))
        .is_some_and(|digits| !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit()))
}

/// Reads a run's `Part_Head.ibi4`: its constants and where its fluid ids
/// start. Refuses an unknown `FmtVersion`, a 3-D run, frames split in
/// pieces, non-finite or non-positive constants and inconsistent blocks.
pub fn read_bi4_head(path: &Path) -> Result<Bi4Case, PostError> {
    let root = jbd::read_file(path, "JPartDataHead", &|_| false)?;
    let version = integer(&root, "FmtVersion", path)?;
    if version != HEAD_FMT_VERSION {
        return Err(PostError::input(
            path,
            format!(
                "FmtVersion {version}: expected {HEAD_FMT_VERSION} (the Part_Head.ibi4 layout this reader knows)"
            ),
        ));
    }
    check_one_piece(&root, path)?;
    let data2d = integer(&root, "Data2d", path)?;
    if data2d != 1 {
        return Err(PostError::input(
            path,
            format!("Data2d = {data2d}: a 3-D run; expected a 2-D run (x along the tank, z up)"),
        ));
    }
    Ok(Bi4Case {
        dp: positive(&root, "Dp", path)?,
        rho0: positive(&root, "RhopZero", path)?,
        b: positive(&root, "B", path)?,
        gamma: positive(&root, "Gamma", path)?,
        first_fluid_id: first_fluid_id(&root, path)?,
    })
}

/// The time of a frame file, s (its structure is checked, its arrays are
/// skipped).
pub fn bi4_time(path: &Path) -> Result<f64, PostError> {
    let root = jbd::read_file(path, "JPartDataBi4", &|_| false)?;
    finite(part_item(&root, path)?, "TimeStep", path)
}

/// Reads a frame `Part_NNNN.bi4` of the run whose head is `case`: the
/// fluid particles (ids from `case.first_fluid_id` on), x and z as the
/// horizontal and vertical, the pressure from [`tait_pressure`], at the
/// frame's `TimeStep`. Refuses ids beyond 32 bits and non-finite or
/// non-positive data of a fluid particle.
pub fn read_bi4_part(path: &Path, case: &Bi4Case) -> Result<Snapshot, PostError> {
    let root = jbd::read_file(path, "JPartDataBi4", &|name| PART_ARRAYS.contains(&name))?;
    check_one_piece(&root, path)?;
    let part = part_item(&root, path)?;
    let time = finite(part, "TimeStep", path)?;
    let n = count(part, "Npok", path)?;
    let ids = particle_ids(part, n, path)?;
    let pos = particle_reals(
        part,
        &[("Pos", DataType::Float3), ("Posd", DataType::Double3)],
        n,
        path,
    )?;
    let vel = particle_reals(part, &[("Vel", DataType::Float3)], n, path)?;
    let rho = particle_reals(part, &[("Rhop", DataType::Float)], n, path)?;
    let mut snap = Snapshot {
        time,
        ..Snapshot::default()
    };
    for (i, &id) in ids.iter().enumerate() {
        if id < case.first_fluid_id {
            continue;
        }
        let bad = |what: &str, v: f64| {
            PostError::input(
                path,
                format!(
                    "fluid particle id {id} (particle {}): {what} is {v}: expected a finite value",
                    i + 1
                ),
            )
        };
        let (x, y, vx, vy, r) = (
            pos[3 * i],
            pos[3 * i + 2],
            vel[3 * i],
            vel[3 * i + 2],
            rho[i],
        );
        for (what, v) in [
            ("Pos.x", x),
            ("Pos.z", y),
            ("Vel.x", vx),
            ("Vel.z", vy),
            ("Rhop", r),
        ] {
            if !v.is_finite() {
                return Err(bad(what, v));
            }
        }
        if r <= 0.0 {
            return Err(PostError::input(
                path,
                format!(
                    "fluid particle id {id} (particle {}): Rhop is {r}: expected a positive density",
                    i + 1
                ),
            ));
        }
        let id = u32::try_from(id).map_err(|_| {
            PostError::input(
                path,
                format!("particle id {id} does not fit in 32 bits: expected ids below 2^32"),
            )
        })?;
        snap.id.push(id);
        snap.x.push(x);
        snap.y.push(y);
        snap.vx.push(vx);
        snap.vy.push(vy);
        snap.rho.push(r);
        snap.p.push(tait_pressure(r, case.rho0, case.b, case.gamma));
    }
    snap.validate(path)?;
    Ok(snap)
}

/// Refuses frames split in pieces (`Npiece` > 1, files `Part_pNN_*`).
fn check_one_piece(root: &Item, path: &Path) -> Result<(), PostError> {
    match root.value("Npiece") {
        None => Ok(()),
        Some(_) => match integer(root, "Npiece", path)? {
            1 => Ok(()),
            n => Err(PostError::input(
                path,
                format!(
                    "Npiece = {n}: the frames are split in pieces (Part_pNN_*.bi4), which this reader does not join; expected 1"
                ),
            )),
        },
    }
}

/// The number of boundary particles, from the head's `MkBlocks` (boundary
/// blocks first), checked against `CaseNfixed + CaseNmoving + CaseNfloat`
/// where the head states them.
fn first_fluid_id(root: &Item, path: &Path) -> Result<u64, PostError> {
    let blocks = child(root, "MkBlocks", path)?;
    let mut bound = 0u64;
    let mut fluid = 0u64;
    for k in 0..count(blocks, "Count", path)? {
        let block = child(blocks, &format!("MkBlock_{k:03}"), path)?;
        let n = count(block, "Count", path)?;
        let kind = text(block, "Type", path)?;
        match kind {
            "Fixed" | "Moving" | "Floating" if fluid == 0 => bound += n,
            "Fluid" => fluid += n,
            _ => {
                return Err(PostError::input(
                    path,
                    format!(
                        "item {}: Type {kind:?}: expected Fixed, Moving or Floating before the Fluid blocks, or Fluid",
                        block.name
                    ),
                ));
            }
        }
    }
    if fluid == 0 {
        return Err(PostError::input(
            path,
            "item MkBlocks: no Fluid particles: expected at least one Fluid block",
        ));
    }
    let stated = ["CaseNfixed", "CaseNmoving", "CaseNfloat"]
        .iter()
        .map(|name| root.value(name).map(|_| count(root, name, path)))
        .collect::<Option<Result<Vec<u64>, PostError>>>()
        .transpose()?;
    if let Some(stated) = stated {
        let sum: u64 = stated.iter().sum();
        if sum != bound {
            return Err(PostError::input(
                path,
                format!(
                    "CaseNfixed + CaseNmoving + CaseNfloat = {sum}, the MkBlocks hold {bound} boundary particles: expected equal counts"
                ),
            ));
        }
    }
    Ok(bound)
}

/// The one `PART_NNNN` item of a frame file.
fn part_item<'a>(root: &'a Item, path: &Path) -> Result<&'a Item, PostError> {
    let mut parts = root.items.iter().filter(|i| i.name.starts_with("PART_"));
    match (parts.next(), parts.next()) {
        (Some(part), None) => Ok(part),
        (None, _) => Err(PostError::input(
            path,
            format!(
                "item {}: no item PART_NNNN: expected the frame's particle data",
                root.name
            ),
        )),
        (Some(_), Some(_)) => Err(PostError::input(
            path,
            format!(
                "item {}: several PART_NNNN items: expected one frame per file",
                root.name
            ),
        )),
    }
}

fn child<'a>(item: &'a Item, name: &str, path: &Path) -> Result<&'a Item, PostError> {
    item.item(name)
        .ok_or_else(|| PostError::input(path, format!("item {}: no item {name}", item.name)))
}

fn value<'a>(item: &'a Item, name: &str, path: &Path) -> Result<&'a ValueData, PostError> {
    item.value(name)
        .map(|v| &v.data)
        .ok_or_else(|| PostError::input(path, format!("item {}: no value {name}", item.name)))
}

fn wrong_type(item: &Item, name: &str, expected: &str, path: &Path) -> PostError {
    let found = item.value(name).map_or("?", |v| v.ty.name());
    PostError::input(
        path,
        format!(
            "item {}: value {name} is {found}: expected {expected}",
            item.name
        ),
    )
}

fn integer(item: &Item, name: &str, path: &Path) -> Result<i128, PostError> {
    match value(item, name, path)? {
        ValueData::Integer(v) => Ok(*v),
        _ => Err(wrong_type(item, name, "an integer", path)),
    }
}

/// A non-negative integer that fits in u64.
fn count(item: &Item, name: &str, path: &Path) -> Result<u64, PostError> {
    let v = integer(item, name, path)?;
    u64::try_from(v).map_err(|_| {
        PostError::input(
            path,
            format!(
                "item {}: value {name} is {v}: expected a count >= 0",
                item.name
            ),
        )
    })
}

fn text<'a>(item: &'a Item, name: &str, path: &Path) -> Result<&'a str, PostError> {
    match value(item, name, path)? {
        ValueData::Text(s) => Ok(s),
        _ => Err(wrong_type(item, name, "text", path)),
    }
}

fn finite(item: &Item, name: &str, path: &Path) -> Result<f64, PostError> {
    match value(item, name, path)? {
        ValueData::Real(v) if v.is_finite() => Ok(*v),
        ValueData::Real(v) => Err(PostError::input(
            path,
            format!(
                "item {}: value {name} is {v}: expected a finite number",
                item.name
            ),
        )),
        _ => Err(wrong_type(item, name, "a float or double", path)),
    }
}

fn positive(item: &Item, name: &str, path: &Path) -> Result<f64, PostError> {
    let v = finite(item, name, path)?;
    if v <= 0.0 {
        return Err(PostError::input(
            path,
            format!(
                "item {}: value {name} is {v}: expected a number > 0",
                item.name
            ),
        ));
    }
    Ok(v)
}

/// The first of `names` that `part` holds, checked for its type and for
/// one element per particle (`n`), with its bytes.
fn particle_array<'a>(
    part: &'a Item,
    names: &[(&str, DataType)],
    n: u64,
    path: &Path,
) -> Result<(&'a Array, &'a [u8]), PostError> {
    let listed = names
        .iter()
        .map(|(name, _)| *name)
        .collect::<Vec<_>>()
        .join(" or ");
    let (array, expected) = names
        .iter()
        .find_map(|(name, ty)| part.array(name).map(|a| (a, *ty)))
        .ok_or_else(|| PostError::input(path, format!("item {}: no array {listed}", part.name)))?;
    if array.ty != expected {
        return Err(PostError::input(
            path,
            format!(
                "item {}: array {} is {}: expected {}",
                part.name,
                array.name,
                array.ty.name(),
                expected.name()
            ),
        ));
    }
    if u64::from(array.count) != n {
        return Err(PostError::input(
            path,
            format!(
                "item {}: array {} has {} elements, Npok is {n}: expected one per particle",
                part.name, array.name, array.count
            ),
        ));
    }
    let bytes = array
        .data
        .as_deref()
        .expect("the reader loads every array of PART_ARRAYS");
    Ok((array, bytes))
}

/// The particle ids, from `Idp` (u32) or `Idpd` (u64).
fn particle_ids(part: &Item, n: u64, path: &Path) -> Result<Vec<u64>, PostError> {
    let names = [("Idp", DataType::Uint), ("Idpd", DataType::Ullong)];
    let (array, bytes) = particle_array(part, &names, n, path)?;
    Ok(match array.ty {
        DataType::Uint => bytes
            .chunks_exact(4)
            .map(|b| u32::from_le_bytes(b.try_into().expect("4 bytes")) as u64)
            .collect(),
        _ => bytes
            .chunks_exact(8)
            .map(|b| u64::from_le_bytes(b.try_into().expect("8 bytes")))
            .collect(),
    })
}

/// A real array (float, float3, double3) as f64, components in a row.
fn particle_reals(
    part: &Item,
    names: &[(&str, DataType)],
    n: u64,
    path: &Path,
) -> Result<Vec<f64>, PostError> {
    let (array, bytes) = particle_array(part, names, n, path)?;
    Ok(match array.ty {
        DataType::Double3 => bytes
            .chunks_exact(8)
            .map(|b| f64::from_le_bytes(b.try_into().expect("8 bytes")))
            .collect(),
        _ => bytes
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes(b.try_into().expect("4 bytes")) as f64)
            .collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// By hand: 1.01^7 = 1.0721353521070, so P = 81226.796875 x 0.0721353521070
    /// = 5859.3236 Pa; 0.99^7 = 0.9320653479070, P = -5518.1142 Pa; at rho0, 0.
    #[test]
    fn tait_pressure_matches_hand_values() {
        let b = 81_226.796875;
        assert!((tait_pressure(1010.0, 1000.0, b, 7.0) - 5859.3236).abs() < 1e-4);
        assert!((tait_pressure(990.0, 1000.0, b, 7.0) + 5518.1142).abs() < 1e-4);
        assert_eq!(tait_pressure(1000.0, 1000.0, b, 7.0), 0.0);
    }

    #[test]
    fn only_frame_names_are_frames() {
        for name in ["Part_0002.bi4", "Part_12345.bi4"] {
            assert!(is_bi4_part_file(Path::new(name)), "{name}");
        }
        for name in [
            "Part_Head.ibi4",
            "PartInfo.ibi4",
            "Part_p00_0002.bi4",
            "Part_.bi4",
            "case.bi4",
            "Part_0002.csv",
        ] {
            assert!(!is_bi4_part_file(Path::new(name)), "{name}");
        }
    }
}
