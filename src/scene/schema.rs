//! The scene file's schema: `[run]`, `[rock]`, `[jet]`, `[numerics]` and `[[probe]]` tables
//! in the units their keys name (mm, us, MPa, K), parsed into typed structs that refuse unknown
//! keys, and checked for values no scene can use.

use super::{ResolvedScene, SceneError};
use crate::eos::gruneisen::GruneisenParameters;
use crate::eos::FluidKind;
use crate::keyword::{read_gruneisen, read_hjc, KeywordError, UnitSystem};
use crate::material::crack_band::SEED_FRACTURE_ENERGY_J_M2;
use crate::material::flaws::WeibullFlaws;
use crate::material::hjc::HjcParameters;
use crate::sph::geometry::Geometry;
use crate::sph::settings::SphSettings;
use crate::sph::SphError;
use serde::Deserialize;

/// The jet fluid's equation of state in the SPH run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum JetEos {
    /// The seed's Table 1 as printed (rho0 = 1112 kg/m^3, C = 1360 m/s, S1 = 2.56, S2 = +1.986,
    /// S3 = 0.2268, gamma0 = 0.11, a = 0): not CO2 (docs/references.md), kept to reproduce the seed.
    SeedTable1,
    /// The LS-DYNA water set (docs/references.md), for water jets.
    GruneisenWater,
    /// A Grüneisen set fitted to the real fluid's Hugoniot at the jet state.
    GruneisenFitted,
    /// The real-fluid table.
    Tabulated,
    /// The Mie-Grüneisen set of `jet.keyword_file` (*MAT_NULL with *EOS_GRUNEISEN).
    Keyword,
}

impl JetEos {
    /// The choice's name in scene files (`seed-table1`, `gruneisen-water`, ...).
    pub fn name(self) -> &'static str {
        match self {
            JetEos::SeedTable1 => "seed-table1",
            JetEos::GruneisenWater => "gruneisen-water",
            JetEos::GruneisenFitted => "gruneisen-fitted",
            JetEos::Tabulated => "tabulated",
            JetEos::Keyword => "keyword",
        }
    }
}

/// The seed's Table 1 in SI units.
pub fn seed_table1() -> GruneisenParameters {
    GruneisenParameters {
        reference_density_kg_m3: 1112.0,
        c_m_s: 1360.0,
        s1: 2.56,
        s2: 1.986,
        s3: 0.2268,
        gamma0: 0.11,
        a: 0.0,
    }
}

/// `run.dimension`: the geometry a scene is built in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dimension {
    /// `2`: the plane through the jet axis (a slab: the jet is a line load).
    Plane,
    /// `3`: a quarter of the block with two symmetry planes.
    Quarter,
    /// `"3d-full"`: the whole block in 3-D, without symmetry planes (non-axisymmetric patterns
    /// such as a rim's odd azimuthal modes; a run for several ranks).
    Full,
    /// `"axisymmetric"`: the round jet in r-z, the block a cylinder of radius width / 2.
    Axisymmetric,
}

impl Dimension {
    /// Whether the scene holds the whole block, not a half or a quarter with mirror planes.
    pub fn full_block(self) -> bool {
        self == Dimension::Full
    }

    /// The SPH simulation's dimension D: 2, 3 or 2.
    pub fn sph_dimension(self) -> usize {
        match self {
            Dimension::Quarter | Dimension::Full => 3,
            Dimension::Plane | Dimension::Axisymmetric => 2,
        }
    }

    /// The solver's geometry.
    pub fn geometry(self) -> Geometry {
        match self {
            Dimension::Axisymmetric => Geometry::Axisymmetric,
            Dimension::Plane | Dimension::Quarter | Dimension::Full => Geometry::Planar,
        }
    }

    /// As the scene file and `scene check` name it.
    pub fn name(self) -> &'static str {
        match self {
            Dimension::Plane => "2-D plane",
            Dimension::Quarter => "3-D quarter",
            Dimension::Full => "3-D full block",
            Dimension::Axisymmetric => "axisymmetric r-z",
        }
    }
}

impl<'de> Deserialize<'de> for Dimension {
    fn deserialize<De: serde::Deserializer<'de>>(deserializer: De) -> Result<Self, De::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Key {
            Count(i64),
            Name(String),
            // Anything else (a float, a table) reaches the message below.
            Other(serde::de::IgnoredAny),
        }
        match Key::deserialize(deserializer)? {
            Key::Count(2) => Ok(Dimension::Plane),
            Key::Count(3) => Ok(Dimension::Quarter),
            Key::Name(name) if name == "axisymmetric" => Ok(Dimension::Axisymmetric),
            Key::Name(name) if name == "3d-full" => Ok(Dimension::Full),
            _ => Err(serde::de::Error::custom(
                "run.dimension must be 2 (the plane through the jet axis), 3 (a quarter), \"3d-full\" (the whole block) or \"axisymmetric\" (the round jet in r-z)",
            )),
        }
    }
}

/// The `[run]` table: dimension, resolution, times and memory limit.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Run {
    /// Name of the run, shown in its reports.
    pub name: String,
    /// 2 (the plane through the jet axis), 3 (a quarter), "3d-full" (the whole block) or
    /// "axisymmetric" (r-z).
    pub dimension: Dimension,
    /// Particle spacing of the rock lattice and the jet [mm].
    pub spacing_mm: f64,
    /// End time of the run [us].
    pub end_time_us: f64,
    /// Time between outputs [us].
    pub output_interval_us: f64,
    /// Time between checkpoints, taken at the first output time at or after each interval
    /// (default: every output).
    #[serde(default)]
    pub checkpoint_interval_us: Option<f64>,
    /// Refuse the scene above this estimate.
    #[serde(default = "default_memory_limit_gib")]
    pub memory_limit_gib: f64,
}

fn default_memory_limit_gib() -> f64 {
    16.0
}

/// The `[rock]` table: the HJC block below the jet.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rock {
    /// Full width of the block, both sides of the axis [mm] (default 50).
    #[serde(default = "default_rock_width_mm")]
    pub width_mm: f64,
    /// Depth of the block below its surface [mm] (default 30).
    #[serde(default = "default_rock_depth_mm")]
    pub depth_mm: f64,
    /// HJC parameters overriding the seed's Table 2 (SI names of `HjcParameters`).
    #[serde(default)]
    pub hjc: HjcParameters,
    /// An LS-DYNA deck with the rock's *MAT_111 in place of `[rock.hjc]`, relative to the scene
    /// file. The library does not read files: the caller passes the deck's text to
    /// [`Scene::with_rock_deck`], and a scene that names a deck resolves only after that.
    #[serde(default)]
    pub keyword_file: Option<String>,
    /// The deck's unit system: `kg-m-s`, `g-cm-us`, `ton-mm-s` or `kg-mm-ms` (required with a
    /// deck: LS-DYNA has no units of its own).
    #[serde(default)]
    pub keyword_units: Option<String>,
    /// Whether the deck's parameters are in `hjc`.
    #[serde(skip)]
    deck_read: bool,
    /// What a fully damaged particle keeps: `hjc-residual` (HJC's B P*^N, the seed's) or `none`
    /// (pressure only: `ShearFreeWhenFailed`).
    #[serde(default)]
    pub failed_strength: FailedStrength,
    /// Tensile fracture: `crack-band` (HJC with crack-band softening and Weibull flaws, the
    /// default), `crack-band-uniform` (the same without flaws) or `hjc` (the seed's HJC alone:
    /// tension cut at -T (1 - D), softening without a length scale).
    #[serde(default)]
    pub fracture: FractureModel,
    /// Fracture energy G_f of the crack band [J/m^2] (default 146.6: fib Model Code 2010 for
    /// the seed's fc = 48 MPa).
    #[serde(default = "default_fracture_energy_j_m2")]
    pub fracture_energy_j_m2: f64,
    /// The Weibull flaws of `crack-band` (modulus, reference volume, seed).
    #[serde(default)]
    pub flaws: WeibullFlaws,
    /// Largest random offset of a rock particle from its lattice site, per coordinate, in
    /// spacings (default 0: the regular lattice; at most 0.25). The claims' ensembles use 0.05
    /// (verification/claims.md): members that differ by a seed, not by their numerics.
    #[serde(default)]
    pub lattice_jitter: f64,
    /// Seed of the jitter's draw (default 1).
    #[serde(default = "default_lattice_seed")]
    pub lattice_seed: u64,
}

fn default_lattice_seed() -> u64 {
    1
}

/// Largest `rock.lattice_jitter` [spacings]: a quarter keeps every site inside its own cell's
/// inner half, so no two particles come closer than half a spacing.
const MAX_LATTICE_JITTER: f64 = 0.25;

/// The rock's tensile fracture law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FractureModel {
    /// Crack-band softening (`crate::material::crack_band`) with Weibull flaws
    /// (`crate::material::flaws`): the default.
    #[default]
    CrackBand,
    /// Crack-band softening with one tensile strength everywhere.
    CrackBandUniform,
    /// HJC alone, as the seed ran it.
    Hjc,
}

fn default_fracture_energy_j_m2() -> f64 {
    SEED_FRACTURE_ENERGY_J_M2
}

/// The shear strength of fully damaged rock.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FailedStrength {
    /// HJC's residual strength B P*^N (the seed's choice, and the default).
    #[default]
    HjcResidual,
    /// No shear strength: the particle keeps only its pressure (`ShearFreeWhenFailed`).
    None,
}

fn default_rock_width_mm() -> f64 {
    50.0
}
fn default_rock_depth_mm() -> f64 {
    30.0
}

/// The `[jet]` table: the fluid, the nozzle that accelerates it and its EOS in the SPH run.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Jet {
    /// The jet fluid.
    pub fluid: FluidKind,
    /// Stagnation pressure at the nozzle inlet [MPa].
    pub inlet_pressure_mpa: f64,
    /// Stagnation temperature at the nozzle inlet [K].
    pub inlet_temperature_k: f64,
    /// Ambient pressure at the nozzle outlet [MPa] (default 10).
    #[serde(default = "default_outlet_pressure_mpa")]
    pub outlet_pressure_mpa: f64,
    /// Radius of the jet and the nozzle bore [mm] (default 4).
    #[serde(default = "default_jet_radius_mm")]
    pub radius_mm: f64,
    /// Gap between the jet's front and the rock surface at t = 0 [mm] (default 2).
    #[serde(default = "default_standoff_mm")]
    pub standoff_mm: f64,
    /// Height of the inlet plane above the rock surface [mm] (default 16: two jet diameters,
    /// outside the stagnation zone, so that the flow coming back up off the rock is not cut).
    #[serde(default = "default_inlet_height_mm")]
    pub inlet_height_mm: f64,
    /// How long the nozzle feeds the jet [us]; without it, until the run's end.
    #[serde(default)]
    pub duration_us: Option<f64>,
    /// The jet fluid's EOS in the SPH run.
    pub eos: JetEos,
    /// Nozzle length; the bore diameter is the jet's.
    #[serde(default = "default_nozzle_length_mm")]
    pub nozzle_length_mm: f64,
    /// Wall roughness of the nozzle bore [um] (default 1.5).
    #[serde(default = "default_roughness_um")]
    pub nozzle_roughness_um: f64,
    /// Largest tension below the ambient the jet fluid holds before it cavitates [MPa].
    #[serde(default)]
    pub tension_limit_mpa: f64,
    /// An LS-DYNA deck with the jet fluid's *MAT_NULL and *EOS_GRUNEISEN, for `eos = "keyword"`,
    /// relative to the scene file (read by the caller: [`Scene::with_decks`]).
    #[serde(default)]
    pub keyword_file: Option<String>,
    /// The deck's unit system (`kg-m-s`, `g-cm-us`, `ton-mm-s`, `kg-mm-ms`).
    #[serde(default)]
    pub keyword_units: Option<String>,
    /// The deck's Mie-Grüneisen set, once read.
    #[serde(skip)]
    pub(super) deck: Option<GruneisenParameters>,
}

fn default_outlet_pressure_mpa() -> f64 {
    10.0
}
fn default_jet_radius_mm() -> f64 {
    4.0
}
fn default_standoff_mm() -> f64 {
    2.0
}
fn default_inlet_height_mm() -> f64 {
    16.0
}
fn default_nozzle_length_mm() -> f64 {
    50.0
}
fn default_roughness_um() -> f64 {
    1.5
}

/// A point in the rock where the effective stress is recorded.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Probe {
    /// Label of the probe in the output.
    pub name: String,
    /// Distance from the jet axis [mm].
    pub radius_mm: f64,
    /// Depth below the rock surface [mm].
    pub depth_mm: f64,
}

/// A scene file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// The `[run]` table.
    pub run: Run,
    /// The `[rock]` table.
    pub rock: Rock,
    /// The `[jet]` table.
    pub jet: Jet,
    /// `[numerics]`: the solver's settings, read straight into [`SphSettings`] (its defaults
    /// for every key left out).
    #[serde(default)]
    pub numerics: SphSettings,
    /// The scene's probes; without any, the seed's that lie inside the block ([`ResolvedScene`] resolves them).
    #[serde(default, rename = "probe")]
    pub explicit_probes: Option<Vec<Probe>>,
}

fn positive(key: &'static str, value: f64) -> Result<f64, SceneError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(SceneError::Invalid {
            key,
            value,
            reason: "must be finite and positive",
        })
    }
}

impl Scene {
    /// Parses and checks a scene; TOML errors name the key and line.
    pub fn from_toml(text: &str) -> Result<Self, SceneError> {
        let scene: Scene = toml::from_str(text).map_err(|e| SceneError::Parse(e.to_string()))?;
        scene.check()?;
        Ok(scene)
    }

    fn check(&self) -> Result<(), SceneError> {
        positive("run.spacing_mm", self.run.spacing_mm)?;
        positive("run.end_time_us", self.run.end_time_us)?;
        positive("run.output_interval_us", self.run.output_interval_us)?;
        if let Some(interval) = self.run.checkpoint_interval_us {
            positive("run.checkpoint_interval_us", interval)?;
        }
        positive("run.memory_limit_gib", self.run.memory_limit_gib)?;
        positive("rock.width_mm", self.rock.width_mm)?;
        positive("rock.depth_mm", self.rock.depth_mm)?;
        positive("jet.radius_mm", self.jet.radius_mm)?;
        positive("jet.inlet_pressure_mpa", self.jet.inlet_pressure_mpa)?;
        positive("jet.inlet_temperature_k", self.jet.inlet_temperature_k)?;
        positive("jet.outlet_pressure_mpa", self.jet.outlet_pressure_mpa)?;
        positive("jet.nozzle_length_mm", self.jet.nozzle_length_mm)?;
        if self.jet.outlet_pressure_mpa >= self.jet.inlet_pressure_mpa {
            return Err(SceneError::Invalid {
                key: "jet.outlet_pressure_mpa",
                value: self.jet.outlet_pressure_mpa,
                reason: "must be below jet.inlet_pressure_mpa",
            });
        }
        self.check_numerics()?;
        if !(self.jet.tension_limit_mpa.is_finite() && self.jet.tension_limit_mpa >= 0.0) {
            return Err(SceneError::Invalid {
                key: "jet.tension_limit_mpa",
                value: self.jet.tension_limit_mpa,
                reason: "must be finite and not negative",
            });
        }
        for probe in self.explicit_probes.iter().flatten() {
            if !self.inside_rock(probe) {
                return Err(SceneError::Invalid {
                    key: "probe",
                    value: probe.radius_mm,
                    reason: "a probe must lie inside the rock (radius_mm within half of rock.width_mm, depth_mm within rock.depth_mm)",
                });
            }
        }
        if !(self.jet.standoff_mm.is_finite() && self.jet.standoff_mm >= 0.0) {
            return Err(SceneError::Invalid {
                key: "jet.standoff_mm",
                value: self.jet.standoff_mm,
                reason: "must be finite and not negative",
            });
        }
        if let Some(duration) = self.jet.duration_us {
            positive("jet.duration_us", duration)?;
        }
        let lowest_inlet_mm =
            self.jet.standoff_mm + super::jet::INLET_ROWS as f64 * self.run.spacing_mm;
        if !(self.jet.inlet_height_mm.is_finite() && self.jet.inlet_height_mm >= lowest_inlet_mm) {
            return Err(SceneError::Invalid {
                key: "jet.inlet_height_mm",
                value: self.jet.inlet_height_mm,
                reason:
                    "must be at least jet.standoff_mm plus the inlet's buffer (4 run.spacing_mm)",
            });
        }
        if !(0.0..=MAX_LATTICE_JITTER).contains(&self.rock.lattice_jitter) {
            return Err(SceneError::Invalid {
                key: "rock.lattice_jitter",
                value: self.rock.lattice_jitter,
                reason: "the jitter is a fraction of the spacing between 0 and 0.25",
            });
        }
        if self.run.spacing_mm > self.jet.radius_mm {
            return Err(SceneError::Invalid {
                key: "run.spacing_mm",
                value: self.run.spacing_mm,
                reason: "must be below jet.radius_mm (the jet needs particles across it)",
            });
        }
        Ok(())
    }

    pub(super) fn inside_rock(&self, probe: &Probe) -> bool {
        (0.0..=0.5 * self.rock.width_mm).contains(&probe.radius_mm)
            && (0.0..=self.rock.depth_mm).contains(&probe.depth_mm)
    }

    fn check_numerics(&self) -> Result<(), SceneError> {
        self.numerics.check().map_err(|e| match e {
            SphError::InvalidSetting {
                name,
                value,
                reason,
            } => SceneError::Numerics {
                setting: name,
                value,
                reason,
            },
            other => SceneError::Build(other.to_string()),
        })
    }

    /// The scene resolved into SI units with its nozzle flow and jet fluid ([`ResolvedScene`]).
    pub fn resolve(&self) -> Result<ResolvedScene, SceneError> {
        let unread = |key, file: &Option<String>, read: bool| match (file, read) {
            (Some(file), false) => Err(SceneError::Unsupported {
                key,
                value: file.clone(),
                reason: "the deck has not been read (Scene::with_decks)",
            }),
            _ => Ok(()),
        };
        unread(
            "rock.keyword_file",
            &self.rock.keyword_file,
            self.rock.deck_read,
        )?;
        unread(
            "jet.keyword_file",
            &self.jet.keyword_file,
            self.jet.deck.is_some(),
        )?;
        if (self.jet.eos == JetEos::Keyword) != self.jet.keyword_file.is_some() {
            return Err(SceneError::Unsupported {
                key: "jet.eos",
                value: self.jet.eos.name().into(),
                reason: "eos = \"keyword\" and jet.keyword_file go together",
            });
        }
        ResolvedScene::new(self.clone())
    }

    /// The jet's Mie-Grüneisen set when the scene fixes one (the seed's Table 1, the LS-DYNA
    /// water, a deck's); None for `gruneisen-fitted` and `tabulated`, which come from the
    /// nozzle's exit state ([`ResolvedScene`] holds the fitted set).
    pub fn printed_jet_gruneisen(&self) -> Option<GruneisenParameters> {
        match self.jet.eos {
            JetEos::SeedTable1 => Some(seed_table1()),
            JetEos::GruneisenWater => Some(GruneisenParameters::water_ls_dyna()),
            JetEos::Keyword => self.jet.deck,
            JetEos::GruneisenFitted | JetEos::Tabulated => None,
        }
    }

    /// The scene with its LS-DYNA decks read ([`crate::keyword`]): `rock.keyword_file` (the
    /// rock's *MAT_111, in place of `[rock.hjc]`) and `jet.keyword_file` (the fluid's *MAT_NULL
    /// and *EOS_GRUNEISEN). `read` gives a deck's text from its name as the scene writes it (the
    /// library reads no files); its error is the reason.
    pub fn with_decks(
        mut self,
        mut read: impl FnMut(&str) -> Result<String, String>,
    ) -> Result<Self, SceneError> {
        let units = |key: &'static str, name: &Option<String>| {
            let name = name.clone().unwrap_or_default();
            UnitSystem::named(&name).ok_or(SceneError::Unsupported {
                key,
                value: name,
                reason: "a deck needs its unit system: kg-m-s, g-cm-us, ton-mm-s or kg-mm-ms",
            })
        };
        let failed = |file: String| {
            move |e: KeywordError| SceneError::Keyword {
                file,
                line: e.line,
                message: e.message,
            }
        };
        let unreadable = |file: String| {
            move |reason: String| SceneError::Keyword {
                file,
                line: 0,
                message: format!("cannot read it: {reason}"),
            }
        };
        if let Some(file) = self.rock.keyword_file.clone() {
            let system = units("rock.keyword_units", &self.rock.keyword_units)?;
            if self.rock.hjc != HjcParameters::default() {
                return Err(SceneError::Unsupported {
                    key: "rock.keyword_file",
                    value: file,
                    reason: "give the rock's parameters in [rock.hjc] or in the deck, not both",
                });
            }
            let text = read(&file).map_err(unreadable(file.clone()))?;
            self.rock.hjc = read_hjc(&text, system).map_err(failed(file))?;
            self.rock.deck_read = true;
        }
        if let Some(file) = self.jet.keyword_file.clone() {
            let system = units("jet.keyword_units", &self.jet.keyword_units)?;
            let text = read(&file).map_err(unreadable(file.clone()))?;
            self.jet.deck = Some(read_gruneisen(&text, system).map_err(failed(file))?);
        }
        Ok(self)
    }
}
