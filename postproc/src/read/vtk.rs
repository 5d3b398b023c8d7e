//! VTK dumps (`.vtp` PolyData, legacy `.vtk`) read with vtkio.

use super::ColumnMap;
use crate::{PostError, Snapshot};
use std::path::Path;
use vtkio::model::{Attribute, DataSet, Piece};

/// Reads the points and point-data arrays of a VTK file (PolyData or
/// UnstructuredGrid, first piece). `map` names arrays as `NAME` or
/// `NAME[k]` and positions as `points[k]`; when `map.y` is `points[1]` and
/// every point has y = 0 but not z = 0 (a 2D x-z run, as DualSPHysics
/// writes), z is taken as the vertical axis. Without a kind column every
/// point is fluid.
pub fn read_vtk_dump(path: &Path, map: &ColumnMap) -> Result<Snapshot, PostError> {
    let vtk = vtkio::Vtk::import(path)
        .map_err(|e| PostError::input(path, format!("not a readable VTK file: {e}")))?;
    let bad = |m: String| PostError::input(path, m);
    let (points, arrays) = match vtk.data {
        DataSet::PolyData { pieces, .. } => {
            let piece = first_piece(pieces, path)?;
            (piece.points, piece.data.point)
        }
        DataSet::UnstructuredGrid { pieces, .. } => {
            let piece = first_piece(pieces, path)?;
            (piece.points, piece.data.point)
        }
        _ => return Err(bad("expected PolyData or UnstructuredGrid points".into())),
    };
    let points: Vec<f64> = points
        .cast_into()
        .ok_or_else(|| bad("points are not numbers".into()))?;
    let n = points.len() / 3;
    let mut y_name = map.y.clone();
    if y_name == "points[1]"
        && (0..n).all(|i| points[3 * i + 1] == 0.0)
        && (0..n).any(|i| points[3 * i + 2] != 0.0)
    {
        y_name = "points[2]".into();
    }
    let get =
        |name: &str| -> Result<Vec<f64>, PostError> { component(name, &points, &arrays, n, path) };
    let optional = |name: &Option<String>| -> Result<Vec<f64>, PostError> {
        name.as_deref()
            .map(get)
            .unwrap_or_else(|| Ok(vec![f64::NAN; n]))
    };
    let keep: Vec<bool> = match &map.kind {
        Some(k) => get(k)?.iter().map(|v| map.fluid.contains(v)).collect(),
        None => vec![true; n],
    };
    let ids: Vec<f64> = match &map.id {
        Some(name) => get(name)?,
        None => (0..n).map(|i| i as f64).collect(),
    };
    let filter = |v: Vec<f64>| {
        v.into_iter()
            .zip(&keep)
            .filter(|(_, k)| **k)
            .map(|(v, _)| v)
            .collect::<Vec<f64>>()
    };
    let ids = filter(ids);
    if let Some(i) = ids
        .iter()
        .position(|&v| !(v >= 0.0 && v <= f64::from(u32::MAX) && v.fract() == 0.0))
    {
        return Err(bad(format!(
            "fluid point {}: expected a particle id (a whole number from 0 to {}), found {}",
            i + 1,
            u32::MAX,
            ids[i]
        )));
    }
    let snap = Snapshot {
        time: f64::NAN,
        id: ids.into_iter().map(|v| v as u32).collect(),
        x: filter(get(&map.x)?),
        y: filter(get(&y_name)?),
        vx: filter(optional(&map.vx)?),
        vy: filter(optional(&map.vy)?),
        p: filter(optional(&map.p)?),
        rho: filter(optional(&map.rho)?),
    };
    snap.validate(path)?;
    Ok(snap)
}

fn first_piece<P>(pieces: Vec<Piece<P>>, path: &Path) -> Result<P, PostError>
where
    P: vtkio::model::PieceData,
{
    let piece = pieces
        .into_iter()
        .next()
        .ok_or_else(|| PostError::input(path, "the file has no piece"))?;
    piece
        .into_loaded_piece_data(path.parent())
        .map_err(|e| PostError::input(path, format!("cannot load its piece: {e}")))
}

/// `points[k]`, `NAME` (a one-component array) or `NAME[k]`.
fn component(
    name: &str,
    points: &[f64],
    arrays: &[Attribute],
    n: usize,
    path: &Path,
) -> Result<Vec<f64>, PostError> {
    let (base, index) = match name.strip_suffix(']').and_then(|s| s.rsplit_once('[')) {
        Some((base, k)) => {
            let k: usize = k
                .parse()
                .map_err(|_| PostError::input(path, format!("{name:?}: bad component index")))?;
            (base, Some(k))
        }
        None => (name, None),
    };
    if base == "points" {
        let k = index.unwrap_or(0).min(2);
        return Ok((0..n).map(|i| points[3 * i + k]).collect());
    }
    let found = arrays.iter().find_map(|a| match a {
        Attribute::DataArray(d) if d.name == base => Some(d),
        _ => None,
    });
    let Some(array) = found else {
        let have: Vec<&str> = arrays.iter().map(|a| a.name()).collect();
        return Err(PostError::input(
            path,
            format!("no point-data array {base:?} (it has {})", have.join(", ")),
        ));
    };
    let comps = array.num_comp();
    let k = index.unwrap_or(0);
    if k >= comps {
        return Err(PostError::input(
            path,
            format!("{name:?}: the array has {comps} components"),
        ));
    }
    let values: Vec<f64> = array
        .data
        .clone()
        .cast_into()
        .ok_or_else(|| PostError::input(path, format!("{base:?} is not numeric")))?;
    if values.len() != n * comps {
        return Err(PostError::input(
            path,
            format!("{base:?} has {} values for {n} points", values.len()),
        ));
    }
    Ok((0..n).map(|i| values[i * comps + k]).collect())
}
