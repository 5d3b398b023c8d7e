//! The case: every parameter of one simulation (ARCHITECTURE.md contract 1).
//!
//! Field names equal the `wetbed run` flag names (`-` turned into `_`), enum
//! values are kebab-case, every field has a default, unknown keys are an
//! error. A case is read from a TOML file or from the `case` key of a
//! `run.json`, so a finished run can be repeated from its manifest alone.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::SolverError;

/// Equation of state (docs/model.md §3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum EosKind {
    /// Gruneisen, Eq. (8)-(9), Table 1 (the paper's default).
    Gruneisen,
    /// Linear polynomial, Eq. (10)-(11).
    LinearPolynomial,
    /// Morris, Eq. (12).
    Morris,
    /// Tait (Monaghan 1994), beyond the paper.
    Tait,
}

/// Smoothing-length mode (docs/model.md §2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SmoothingMode {
    /// h = h0 for every particle and all time.
    Static,
    /// h evolves by Eq. (17), clamped to [0.5 h0, 1.5 h0].
    Dynamic,
}

/// Wall model (docs/model.md §4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WallKind {
    /// Penalty node-to-surface contact on rigid segments (the paper's).
    Penalty,
    /// Dynamic boundary particles (Crespo et al. 2007).
    Dbc,
}

/// Time integration scheme (docs/model.md §2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum IntegratorKind {
    /// First order, the paper's: v, rho, h from the rates at step n, then x from the new v.
    SymplecticEuler,
    /// Second order kick-drift-kick leap-frog.
    Leapfrog,
    /// Second order symplectic predictor-corrector (DualSPHysics' default):
    /// both rates of a state from one pass, two passes per step.
    PredictorCorrector,
}

/// Pressure term of the momentum equation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MomentumForm {
    /// (P_i + P_j) / (rho_i rho_j), Eq. (15) as printed.
    Paper,
    /// P_i / rho_i^2 + P_j / rho_j^2, the common symmetric alternative.
    SquaredDensity,
}

/// The factor in front of Eq. (17).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SmoothingFactor {
    /// 1/dim = 1/2 in 2D, from h ~ (m/rho)^(1/dim) (the default of docs/model.md §2.5).
    InverseDim,
    /// 1/3, as the paper prints (LS-DYNA's 3D value).
    Printed,
}

/// Smoothing kernel (docs/model.md §2; Wendland C2 beyond the paper).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum KernelKind {
    /// Cubic B-spline, Eq. (4)-(5) (the paper's).
    CubicSpline,
    /// Wendland C2 (Wendland 1995), alpha_D = 7/(4 pi h^2), support 2h.
    WendlandC2,
}

/// Density diffusion in the continuity equation (delta-SPH), beyond the paper.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DiffusionKind {
    /// Eq. (1) alone, as in the paper.
    None,
    /// Molteni and Colagrossi (2009).
    Molteni,
    /// Fourtakas et al. (2019): Molteni's term less its hydrostatic part.
    Fourtakas,
}

/// Which coefficient of Eq. (13) each of (q1, q2) is (docs/model.md §2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum QConvention {
    /// Eq. (13) as printed: q1 multiplies the linear (c-scaled) term, q2
    /// the quadratic one.
    Eq13,
    /// LS-DYNA's bulk-viscosity naming: Q1 is the quadratic coefficient, Q2
    /// the linear one (see [`crate::viscosity::ViscosityCoefficients::read`]).
    LsDyna,
}

/// A named set of case values; the keys given beside it override it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Preset {
    /// Current weakly compressible practice: Tait EOS, c0 = 20 sqrt(g H),
    /// DBC walls, Fourtakas delta-SPH 0.1, DualSPHysics' symplectic
    /// predictor-corrector at CFL 0.4 (measured on d = 38 mm res 10: stable
    /// to CFL 0.8, mean error 11.70 % against 11.76 % with leap-frog at
    /// CFL 0.2, the preset before; README "Speed").
    Modern,
}

impl Preset {
    /// Sets the fields this preset fixes (and `preset` itself) on `case`;
    /// the others are left as they are.
    pub fn apply(self, case: &mut CaseConfig) {
        match self {
            Preset::Modern => {
                case.eos = EosKind::Tait;
                case.c0 = 20.0 * (crate::constants::GRAVITY * crate::constants::TANK_DEPTH).sqrt();
                case.walls = WallKind::Dbc;
                case.density_diffusion = DiffusionKind::Fourtakas;
                case.delta = 0.1;
                case.integrator = IntegratorKind::PredictorCorrector;
                case.cfl = 0.4;
            }
        }
        case.preset = Some(self);
    }
}

/// Declares [`CaseConfig`] (every field with its default) and its mirror
/// `GivenKeys` (every field optional), from ONE list of fields: a case
/// file is read as the keys it gives, laid over the defaults of its
/// `preset` (or the plain defaults), so that keys beside a preset override
/// it and a run.json, which lists every key, reads back as itself.
macro_rules! case_fields {
    ($( $(#[doc = $doc:literal])* $field:ident : $ty:ty = $default:expr; )*) => {
        /// Every parameter of one simulation. See the crate-level table in
        /// ARCHITECTURE.md (contract 1) for the meaning of each field.
        #[derive(Debug, Clone, PartialEq, Serialize)]
        pub struct CaseConfig {
            $( $(#[doc = $doc])* pub $field: $ty, )*
        }

        impl Default for CaseConfig {
            fn default() -> Self {
                CaseConfig { $( $field: $default, )* }
            }
        }

        /// The keys a case file gives (unknown keys are an error).
        #[derive(Deserialize)]
        #[serde(deny_unknown_fields)]
        struct GivenKeys {
            $( #[serde(default)] $field: Option<$ty>, )*
        }

        impl GivenKeys {
            /// `case` with every given key set.
            fn over(self, mut case: CaseConfig) -> CaseConfig {
                $( if let Some(v) = self.$field { case.$field = v; } )*
                case
            }
        }
    };
}

case_fields! {
    /// Channel water depth d, m.
    depth: f64 = 0.018;
    /// Resolution N: d0 = depth / N (ignored when `dp` is set).
    res: u32 = 4;
    /// Particle spacing d0, m (overrides `res`).
    dp: Option<f64> = None;
    /// Equation of state.
    eos: EosKind = EosKind::Gruneisen;
    /// First artificial-viscosity coefficient q1 (the linear one of Eq. (13)
    /// under `q_convention = "eq13"`, the quadratic one under `"ls-dyna"`).
    q1: f64 = 0.1;
    /// Second artificial-viscosity coefficient q2 (the quadratic one of
    /// Eq. (13) under `"eq13"`, the linear one under `"ls-dyna"`).
    q2: f64 = 0.0;
    /// Which term of Eq. (13) q1 and q2 multiply.
    q_convention: QConvention = QConvention::Eq13;
    /// Water height in the tank at rest (behind the gate), m: docs/model.md §1's H =
    /// 0.15, or 0.168 for the paper's particle counts.
    tank_fill: f64 = crate::constants::TANK_DEPTH;
    /// Smoothing-length mode.
    h: SmoothingMode = SmoothingMode::Static;
    /// Wall model.
    walls: WallKind = WallKind::Penalty;
    /// Wall segment length / d0.
    wall_scale: f64 = 1.0;
    /// Speed of sound c0, m/s.
    c0: f64 = 1484.0;
    /// Courant number C_CFL of Eq. (16).
    cfl: f64 = 0.3;
    /// Time integration scheme.
    integrator: IntegratorKind = IntegratorKind::SymplecticEuler;
    /// End time, s.
    t_end: f64 = 0.488;
    /// Regular dump interval, s; 0 turns regular dumps off (t = 0, `at` and
    /// `t_end` are still dumped).
    dump_every: f64 = 0.05;
    /// Extra exact dump times, s.
    at: Vec<f64> = Vec::new();
    /// Also write each dump as VTK PolyData (.vtp).
    vtk: bool = false;
    /// Pressure term of the momentum equation (Eq. (15) or the squared-density form).
    momentum: MomentumForm = MomentumForm::Paper;
    /// Factor of Eq. (17): 1/dim (default) or the printed 1/3.
    h_factor: SmoothingFactor = SmoothingFactor::InverseDim;
    /// Gruneisen initial internal energy per unit initial volume E0 at the
    /// physical c0 = 1484 m/s, Pa (J/m^3). Table 1 prints 3.072e5 "J/kg";
    /// LS-DYNA's E0 is per unit volume, and docs/model.md §3.1 reads it so (about
    /// 34 kPa of background pressure at rest). At another c0 the EOS uses
    /// e0 (c0/1484)^2 (see `eos::gruneisen::energy_at`).
    e0: f64 = crate::eos::gruneisen::TABLE1_E0;
    /// Blow-up bound on |rho/rho0 - 1|.
    density_bound: f64 = 0.3;
    /// Simulated time between checkpoints (`RUN_DIR/checkpoint`, for
    /// `wetbed run --resume`), s; 0 writes none. Results do not depend on it.
    checkpoint_every: f64 = 0.0;
    /// Smoothing kernel.
    kernel: KernelKind = KernelKind::CubicSpline;
    /// Density diffusion (delta-SPH) in the continuity equation.
    density_diffusion: DiffusionKind = DiffusionKind::None;
    /// The delta coefficient of the density diffusion (dimensionless).
    delta: f64 = 0.1;
    /// Zeroth-order Shepard density filter every this many steps; 0 = off.
    shepard: u32 = 0;
    /// The preset the case started from (its values are in the other
    /// fields; keys given beside it override it).
    preset: Option<Preset> = None;
    /// Pressure probe position [x, y], m; none = the dam break's default,
    /// x = 0.5 m, 1.5 d0 above the bed.
    probe: Option<[f64; 2]> = None;
    /// Probe sampling interval, s; 0 = no probe.
    probe_every: f64 = 1e-4;
}

impl<'de> Deserialize<'de> for CaseConfig {
    /// The given keys over the defaults of their `preset`, if any.
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let given = GivenKeys::deserialize(d)?;
        let mut base = CaseConfig::default();
        if let Some(Some(preset)) = given.preset {
            preset.apply(&mut base);
        }
        Ok(given.over(base))
    }
}

impl CaseConfig {
    /// This case with the keys of `keys` laid over it, as a case file's
    /// keys are laid over the defaults: a `preset` among them first, then
    /// every other key. The command line's flags come this way, through
    /// the same key table as a case file, so a flag and its key never
    /// differ. An unknown key or a value of the wrong type is an error
    /// naming it.
    pub fn with_keys(mut self, keys: serde_json::Value) -> Result<CaseConfig, String> {
        let given = GivenKeys::deserialize(keys).map_err(|e| e.to_string())?;
        if let Some(Some(preset)) = given.preset {
            preset.apply(&mut self);
        }
        Ok(given.over(self))
    }
}

/// The part of a run.json a case is taken from: only its `case` key.
#[derive(Deserialize)]
struct RunJsonCase {
    case: CaseConfig,
}

impl CaseConfig {
    /// Reads a case from a TOML case file, or from the `case` key of a
    /// `run.json` (any file ending in `.json`). Errors name the file and the
    /// line and column of the offending key or value.
    pub fn from_path(path: &Path) -> Result<CaseConfig, SolverError> {
        let text = std::fs::read_to_string(path).map_err(|e| SolverError::Case {
            path: path.display().to_string(),
            message: format!("cannot read it: {e}"),
        })?;
        let is_json = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("json"));
        let parsed = if is_json {
            serde_json::from_str::<RunJsonCase>(&text)
                .map(|r| r.case)
                .map_err(|e| format!("line {}, column {}: {e}", e.line(), e.column()))
        } else {
            toml::from_str::<CaseConfig>(&text).map_err(|e| describe_toml_error(&text, &e))
        };
        let case = parsed.map_err(|message| SolverError::Case {
            path: path.display().to_string(),
            message,
        })?;
        case.validate().map_err(|message| SolverError::Case {
            path: path.display().to_string(),
            message,
        })?;
        Ok(case)
    }

    /// The case as far as its results go: the same case with checkpoints
    /// off (writing a checkpoint changes nothing a run computes, so a
    /// finished run is the same run whatever its checkpoint interval).
    pub fn identity(&self) -> CaseConfig {
        CaseConfig {
            checkpoint_every: 0.0,
            ..self.clone()
        }
    }

    /// Particle spacing d0, m: `dp` when set, else depth / res.
    pub fn d0(&self) -> f64 {
        self.dp.unwrap_or(self.depth / f64::from(self.res))
    }

    /// Checks ranges; the message names the field and what was expected.
    pub fn validate(&self) -> Result<(), String> {
        fn positive(name: &str, v: f64) -> Result<(), String> {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(format!("`{name}` must be a positive number, got {v}"))
            }
        }
        positive("depth", self.depth)?;
        positive("tank_fill", self.tank_fill)?;
        if self.tank_fill >= crate::constants::WALL_HEIGHT {
            return Err(format!(
                "`tank_fill` must be below the wall height {} m, got {}",
                crate::constants::WALL_HEIGHT,
                self.tank_fill
            ));
        }
        if self.depth >= self.tank_fill {
            return Err(format!(
                "`depth` must be below the tank fill `tank_fill` = {} m, got {}",
                self.tank_fill, self.depth
            ));
        }
        if self.res == 0 {
            return Err("`res` must be at least 1".into());
        }
        if let Some(dp) = self.dp {
            positive("dp", dp)?;
        }
        let d0 = self.d0();
        if d0 > self.depth {
            return Err(format!(
                "the particle spacing {d0} m is larger than the channel depth {} m",
                self.depth
            ));
        }
        if d0 < 1e-4 {
            return Err(format!(
                "the particle spacing {d0} m is below 0.1 mm (millions of particles)"
            ));
        }
        if !(self.q1 >= 0.0 && self.q2 >= 0.0 && self.q1.is_finite() && self.q2.is_finite()) {
            return Err(format!(
                "`q1` and `q2` must be non-negative, got {} and {}",
                self.q1, self.q2
            ));
        }
        positive("wall_scale", self.wall_scale)?;
        positive("c0", self.c0)?;
        positive("cfl", self.cfl)?;
        if self.cfl > 1.0 {
            return Err(format!("`cfl` must be at most 1, got {}", self.cfl));
        }
        positive("t_end", self.t_end)?;
        if !(self.dump_every >= 0.0 && self.dump_every.is_finite()) {
            return Err(format!(
                "`dump_every` must be >= 0 (0 = off), got {}",
                self.dump_every
            ));
        }
        if let Some(t) = self
            .at
            .iter()
            .find(|t| !(t.is_finite() && **t >= 0.0 && **t <= self.t_end))
        {
            return Err(format!(
                "dump time {t} in `at` is outside [0, t_end = {}]",
                self.t_end
            ));
        }
        if !self.e0.is_finite() {
            return Err(format!("`e0` must be finite, got {}", self.e0));
        }
        positive("density_bound", self.density_bound)?;
        if !(self.delta >= 0.0 && self.delta.is_finite()) {
            return Err(format!("`delta` must be >= 0, got {}", self.delta));
        }
        if !(self.probe_every >= 0.0 && self.probe_every.is_finite()) {
            return Err(format!(
                "`probe_every` must be >= 0 s (0 = off), got {}",
                self.probe_every
            ));
        }
        if let Some(p) = self.probe.filter(|p| !p.iter().all(|v| v.is_finite())) {
            return Err(format!(
                "`probe` must be two finite numbers [x, y], got {p:?}"
            ));
        }
        if !(self.checkpoint_every >= 0.0 && self.checkpoint_every.is_finite()) {
            return Err(format!(
                "`checkpoint_every` must be >= 0 s (0 = off), got {}",
                self.checkpoint_every
            ));
        }
        Ok(())
    }
}

/// "line L, column C: message" for a TOML error (the span is a byte range).
fn describe_toml_error(text: &str, err: &toml::de::Error) -> String {
    match err.span() {
        Some(span) => {
            let (line, column) = wetbed_io::line_column(text, span.start);
            format!("line {line}, column {column}: {}", err.message())
        }
        None => err.message().to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wetbed_io::layout;

    #[test]
    fn toml_error_names_line_and_column() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("case.toml");
        std::fs::write(&path, "depth = 0.038\nres = 4\nq3 = 1.0\n").unwrap();
        let err = CaseConfig::from_path(&path).unwrap_err().to_string();
        assert!(err.contains("case.toml"), "{err}");
        assert!(err.contains("line 3, column 1"), "{err}");
        assert!(err.contains("q3"), "{err}");
    }

    /// Non-ASCII text before and at the error: TOML forbids `é` in a bare
    /// key, so `réglage = 1` on line 2 fails at its `é`, column 2 (the `à`
    /// of line 1 must not shift anything).
    #[test]
    fn toml_error_after_non_ascii_text_names_line_and_column() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("case.toml");
        std::fs::write(&path, "depth = 0.038 # hauteur à l'aval\nréglage = 1\n").unwrap();
        let err = CaseConfig::from_path(&path).unwrap_err().to_string();
        assert!(err.contains("line 2, column 2"), "{err}");
        assert!(err.contains("unquoted key"), "{err}");
    }

    #[test]
    fn toml_bad_enum_value_is_explained() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("case.toml");
        std::fs::write(&path, "eos = \"ideal-gas\"\n").unwrap();
        let err = CaseConfig::from_path(&path).unwrap_err().to_string();
        assert!(err.contains("line 1, column 7"), "{err}");
        assert!(err.contains("morris"), "{err}");
    }

    #[test]
    fn run_json_case_key_is_read() {
        let dir = tempfile::tempdir().unwrap();
        let path = layout::run_json(dir.path());
        let case = CaseConfig {
            depth: 0.038,
            eos: EosKind::Morris,
            at: vec![0.113, 0.3],
            ..CaseConfig::default()
        };
        let json = serde_json::json!({"format_version": 1, "case": case, "status": "finished"});
        std::fs::write(&path, serde_json::to_string_pretty(&json).unwrap()).unwrap();
        assert_eq!(CaseConfig::from_path(&path).unwrap(), case);
    }

    /// A run.json written before `q_convention` and `tank_fill` existed
    /// reads with their defaults (eq13, 0.15 m); given, they are read.
    #[test]
    fn keys_added_later_default_when_absent() {
        let dir = tempfile::tempdir().unwrap();
        let path = layout::run_json(dir.path());
        let mut old = serde_json::to_value(CaseConfig::default()).unwrap();
        let keys = old.as_object_mut().unwrap();
        keys.remove("q_convention");
        keys.remove("tank_fill");
        let json = serde_json::json!({"format_version": 1, "case": old});
        std::fs::write(&path, json.to_string()).unwrap();
        let case = CaseConfig::from_path(&path).unwrap();
        assert_eq!(case.q_convention, QConvention::Eq13);
        assert_eq!(case.tank_fill, crate::constants::TANK_DEPTH);
        let given: CaseConfig =
            toml::from_str("q_convention = \"ls-dyna\"\ntank_fill = 0.168\n").unwrap();
        assert_eq!(
            (given.q_convention, given.tank_fill),
            (QConvention::LsDyna, 0.168)
        );
    }

    #[test]
    fn tank_fill_must_hold_the_channel_depth_and_stay_in_the_walls() {
        let low = CaseConfig {
            depth: 0.038,
            tank_fill: 0.03,
            ..CaseConfig::default()
        };
        assert!(low.validate().unwrap_err().contains("tank_fill"));
        let high = CaseConfig {
            tank_fill: 0.31,
            ..CaseConfig::default()
        };
        assert!(high.validate().unwrap_err().contains("wall height"));
        let paper = CaseConfig {
            tank_fill: 0.168,
            ..CaseConfig::default()
        };
        assert_eq!(paper.validate(), Ok(()));
    }

    #[test]
    fn run_json_error_has_line_and_column() {
        let dir = tempfile::tempdir().unwrap();
        let path = layout::run_json(dir.path());
        std::fs::write(&path, "{\n  \"case\": {\n    \"res\": -4\n  }\n}\n").unwrap();
        let err = CaseConfig::from_path(&path).unwrap_err().to_string();
        assert!(err.contains("line 3"), "{err}");
    }

    #[test]
    fn out_of_range_values_are_rejected() {
        let bad = CaseConfig {
            at: vec![0.6],
            t_end: 0.55,
            ..CaseConfig::default()
        };
        assert!(bad.validate().unwrap_err().contains("at"));
        let bad = CaseConfig {
            res: 0,
            ..CaseConfig::default()
        };
        assert!(bad.validate().unwrap_err().contains("res"));
    }

    /// `preset = "modern"` fills the preset's fields; a key beside it wins;
    /// c0 = 20 sqrt(9.81 * 0.15) = 20 * 1.2130539 = 24.261079 m/s.
    #[test]
    fn preset_fills_fields_and_given_keys_override_it() {
        let case: CaseConfig = toml::from_str("preset = \"modern\"\ncfl = 0.1\nres = 6\n").unwrap();
        assert_eq!(case.preset, Some(Preset::Modern));
        assert_eq!(case.eos, EosKind::Tait);
        assert_eq!(case.walls, WallKind::Dbc);
        assert_eq!(case.integrator, IntegratorKind::PredictorCorrector);
        assert_eq!(case.density_diffusion, DiffusionKind::Fourtakas);
        assert!((case.c0 - 24.261_079).abs() < 1e-6, "{}", case.c0);
        assert_eq!((case.cfl, case.res), (0.1, 6));
        let plain: CaseConfig = toml::from_str("cfl = 0.1\n").unwrap();
        assert_eq!(plain.eos, EosKind::Gruneisen);
    }

    /// A run.json lists every key, so a preset case reads back as itself,
    /// overrides included.
    #[test]
    fn preset_case_round_trips_through_json() {
        let mut case = CaseConfig::default();
        Preset::Modern.apply(&mut case);
        case.eos = EosKind::Morris;
        case.probe = Some([0.6, 0.01]);
        let back: CaseConfig =
            serde_json::from_str(&serde_json::to_string(&case).unwrap()).unwrap();
        assert_eq!(back, case);
    }

    #[test]
    fn d0_follows_res_or_dp() {
        let case = CaseConfig::default();
        assert_eq!(case.d0(), 0.018 / 4.0);
        let case = CaseConfig {
            dp: Some(0.002),
            ..CaseConfig::default()
        };
        assert_eq!(case.d0(), 0.002);
    }
}
