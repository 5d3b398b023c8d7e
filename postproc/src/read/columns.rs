//! Which column of a foreign dump holds which field.

use crate::PostError;
use serde::Deserialize;
use std::path::Path;

/// Names of the columns of a foreign dump (`--columns`), for CSV headers or
/// VTK point-data arrays (`NAME` or `NAME[k]` for component k; VTK
/// positions are `points[0]`, `points[1]`, `points[2]`).
///
/// Only `x` and `y` are required; a field without a column is NaN. With a
/// `kind` column, only rows whose kind is in `fluid` are kept.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ColumnMap {
    /// Horizontal position, m.
    pub x: String,
    /// Vertical position, m.
    pub y: String,
    /// Horizontal velocity, m/s.
    #[serde(default)]
    pub vx: Option<String>,
    /// Vertical velocity, m/s.
    #[serde(default)]
    pub vy: Option<String>,
    /// Pressure, Pa.
    #[serde(default)]
    pub p: Option<String>,
    /// Density, kg/m^3.
    #[serde(default)]
    pub rho: Option<String>,
    /// Particle id (else the row number).
    #[serde(default)]
    pub id: Option<String>,
    /// Particle kind, filtered by `fluid`.
    #[serde(default)]
    pub kind: Option<String>,
    /// The kind values that are fluid.
    #[serde(default)]
    pub fluid: Vec<f64>,
    /// The field separator (CSV); guessed from the header when absent.
    #[serde(default)]
    pub separator: Option<char>,
    /// Factor from the file's length unit to m, applied to positions and
    /// velocities (`0.001` for mm and mm/s); none: the file is in m.
    #[serde(default)]
    pub scale: Option<f64>,
}

/// The named column mappings.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Preset {
    /// Plain `x,y,vx,vy,p,rho` (with `id` and `kind`, fluid = 0, if present).
    Plain,
    /// DualSPHysics PartVTK `-savecsv`: `Pos.x [m]`, `Pos.z [m]` (z is
    /// vertical in its 2D runs), `Vel.x [m/s]`, `Vel.z [m/s]`,
    /// `Press [Pa]`, `Rhop [kg/m^3]`, `Idp`, `Type` (fluid = 3).
    DualSphysics,
    /// VTK: positions from the points, no fields unless mapped.
    Vtk,
}

impl ColumnMap {
    /// The mapping of a preset.
    pub fn preset(preset: Preset) -> Self {
        let s = |v: &str| Some(v.to_string());
        match preset {
            Preset::Plain => ColumnMap {
                x: "x".into(),
                y: "y".into(),
                vx: s("vx"),
                vy: s("vy"),
                p: s("p"),
                rho: s("rho"),
                id: None,
                kind: None,
                fluid: vec![0.0],
                separator: None,
                scale: None,
            },
            Preset::DualSphysics => ColumnMap {
                x: "Pos.x [m]".into(),
                y: "Pos.z [m]".into(),
                vx: s("Vel.x [m/s]"),
                vy: s("Vel.z [m/s]"),
                p: s("Press [Pa]"),
                rho: s("Rhop [kg/m^3]"),
                id: s("Idp"),
                kind: s("Type"),
                fluid: vec![3.0],
                separator: Some(';'),
                scale: None,
            },
            Preset::Vtk => ColumnMap {
                x: "points[0]".into(),
                y: "points[1]".into(),
                vx: None,
                vy: None,
                p: None,
                rho: None,
                id: None,
                kind: None,
                fluid: Vec::new(),
                separator: None,
                scale: None,
            },
        }
    }

    /// Parses `--columns`: either `key=NAME,key=NAME,...` laid over `base`
    /// (keys x, y, vx, vy, p, rho, id, kind, fluid, and scale: the factor
    /// to m of the file's lengths), or the path of a TOML file with the same
    /// keys (and `separator`).
    pub fn parse(spec: &str, base: ColumnMap) -> Result<Self, PostError> {
        if spec.ends_with(".toml") {
            let path = Path::new(spec);
            let text = std::fs::read_to_string(path).map_err(|e| PostError::io(path, e))?;
            return toml::from_str(&text).map_err(|e| PostError::input(path, e.to_string()));
        }
        let mut map = base;
        for item in spec.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            let Some((key, value)) = item.split_once('=') else {
                return Err(PostError::Invalid(format!(
                    "--columns: expected key=NAME, found {item:?}"
                )));
            };
            let value = value.trim().to_string();
            match key.trim() {
                "x" => map.x = value,
                "y" => map.y = value,
                "vx" => map.vx = Some(value),
                "vy" => map.vy = Some(value),
                "p" => map.p = Some(value),
                "rho" => map.rho = Some(value),
                "id" => map.id = Some(value),
                "kind" => map.kind = Some(value),
                "fluid" => {
                    map.fluid = vec![value.parse().map_err(|_| {
                        PostError::Invalid(format!("--columns: fluid={value}: expected a number"))
                    })?]
                }
                "scale" => {
                    map.scale = Some(value.parse().ok().filter(|s: &f64| s.is_finite() && *s > 0.0).ok_or_else(|| {
                        PostError::Invalid(format!(
                            "--columns: scale={value}: expected a positive factor to m (0.001 for mm)"
                        ))
                    })?)
                }
                other => {
                    return Err(PostError::Invalid(format!(
                        "--columns: unknown key {other:?} (expected x, y, vx, vy, p, rho, id, kind, fluid, scale)"
                    )));
                }
            }
        }
        Ok(map)
    }

    /// The fields in snapshot order with their column names (x, y, vx, vy, p, rho).
    pub(crate) fn fields(&self) -> [(&'static str, Option<&str>); 6] {
        [
            ("x", Some(self.x.as_str())),
            ("y", Some(self.y.as_str())),
            ("vx", self.vx.as_deref()),
            ("vy", self.vy.as_deref()),
            ("p", self.p.as_deref()),
            ("rho", self.rho.as_deref()),
        ]
    }
}
