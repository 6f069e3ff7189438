//! LS-DYNA keyword decks for material parameters, read into the library's SI parameter sets
//! and written back: *MAT_JOHNSON_HOLMQUIST_CONCRETE (*MAT_111, also spelled
//! *MAT_HOLMQUIST_JOHNSON_COOK) for the rock; *MAT_PLASTIC_KINEMATIC (*MAT_003) and
//! *MAT_JOHNSON_COOK (*MAT_015) for the Taylor bar's metals; *MAT_NULL (*MAT_009) with
//! *EOS_GRUNEISEN (*EOS_004) for the jet fluid.
//!
//! Source: LS-DYNA Keyword User's Manual, Vol. II (Material Models), each keyword's cards:
//! - *MAT_111: (MID RO G A B C N FC), (T EPS0 EFMIN SFMAX PC UC PL UL), (D1 D2 K1 K2 K3 FS);
//! - *MAT_003: (MID RO E PR SIGY ETAN BETA), (SRC SRP FS VP); ETAN is the tangent modulus, the
//!   library's hardening modulus is H = E ETAN / (E - ETAN); the rate terms (SRC, SRP) and the
//!   kinematic mix BETA must be 0 (isotropic, rate-free: what the library's bilinear J2 is);
//! - *MAT_015: (MID RO G E PR DTF VP RATEOP), (A B N C M TM TR EPSO), (CP PC SPALL IT D1 D2 D3
//!   D4), (D5 C2/P EROD EFMIN NUMINT); the library keeps RO E PR A B N C M EPSO (its Johnson-Cook
//!   is isothermal and has no failure model);
//! - *MAT_NULL: (MID RO PC MU TEROD CEROD YM PR), of which the jet keeps RO;
//! - *EOS_GRUNEISEN: (EOSID C S1 S2 S3 GAMAO A E0), (V0); E0 = 0 and V0 = 1 (the jet enters at
//!   the reference state).
//!
//! A card is eight fields of ten characters, or comma-separated (free format); `$` starts a
//! comment line; a keyword with `_TITLE` is followed by one title line. LS-DYNA has no units of
//! its own: a deck is written in one consistent system, which the reader is told
//! ([`UnitSystem`]); the values are converted to SI. A deck may hold several of these materials
//! (the export writes the rock and the jet into one); each reader takes its own and skips the
//! others'. Any other keyword, a missing card, a non-numeric field, a blank one that has no
//! default, and a field past a card's end are errors that name the line. Blank lines are skipped,
//! so a card left wholly blank is written as a single comma.

use crate::eos::gruneisen::GruneisenParameters;
use crate::material::hjc::HjcParameters;
use crate::material::plasticity::{BilinearParameters, JohnsonCookParameters};

/// A consistent unit system of LS-DYNA decks (mass-length-time).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UnitSystem {
    /// kg, m, s: Pa, kg/m^3.
    KgMS,
    /// g, cm, us: Mbar, g/cm^3.
    GCmUs,
    /// ton, mm, s: MPa, ton/mm^3.
    TonMmS,
    /// kg, mm, ms: GPa, kg/mm^3.
    KgMmMs,
}

impl UnitSystem {
    /// Every system, with its name in scene files.
    pub const ALL: [(UnitSystem, &'static str); 4] = [
        (UnitSystem::KgMS, "kg-m-s"),
        (UnitSystem::GCmUs, "g-cm-us"),
        (UnitSystem::TonMmS, "ton-mm-s"),
        (UnitSystem::KgMmMs, "kg-mm-ms"),
    ];

    /// The system named `name` (`kg-m-s`, `g-cm-us`, `ton-mm-s`, `kg-mm-ms`).
    pub fn named(name: &str) -> Option<Self> {
        Self::ALL.iter().find(|(_, n)| *n == name).map(|(u, _)| *u)
    }

    /// Its name.
    pub fn name(self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(u, _)| *u == self)
            .map_or("", |(_, n)| n)
    }

    /// SI value of one unit of density [kg/m^3], pressure [Pa] and rate [1/s].
    fn scales(self) -> [f64; 3] {
        match self {
            UnitSystem::KgMS => [1.0, 1.0, 1.0],
            UnitSystem::GCmUs => [1e3, 1e11, 1e6],
            UnitSystem::TonMmS => [1e12, 1e6, 1.0],
            UnitSystem::KgMmMs => [1e9, 1e9, 1e3],
        }
    }

    /// SI value of one of this system's units of `kind`.
    fn scale(self, kind: Kind) -> f64 {
        let [density, pressure, rate] = self.scales();
        match kind {
            Kind::Density => density,
            Kind::Pressure => pressure,
            Kind::Rate => rate,
            // Length per time: the pressure over the density is a speed squared.
            Kind::Velocity => (pressure / density).sqrt(),
            Kind::Id | Kind::Number => 1.0,
        }
    }
}

/// What a field measures.
#[derive(Clone, Copy)]
enum Kind {
    Id,
    Density,
    Pressure,
    Rate,
    Velocity,
    Number,
}

/// One keyword: its names and its cards' fields in order, with what each measures.
struct Layout {
    names: &'static [&'static str],
    cards: &'static [&'static [(&'static str, Kind)]],
    /// Fields that may be left blank, with the value a blank means (LS-DYNA's default).
    optional: &'static [(&'static str, f64)],
}

use Kind::{Density as Rho, Id, Number as No, Pressure as Pa, Rate, Velocity as Speed};

const MAT_111: Layout = Layout {
    names: &[
        "*MAT_JOHNSON_HOLMQUIST_CONCRETE",
        "*MAT_HOLMQUIST_JOHNSON_COOK",
        "*MAT_111",
    ],
    cards: &[
        &[
            ("MID", Id),
            ("RO", Rho),
            ("G", Pa),
            ("A", No),
            ("B", No),
            ("C", No),
            ("N", No),
            ("FC", Pa),
        ],
        &[
            ("T", Pa),
            ("EPS0", Rate),
            ("EFMIN", No),
            ("SFMAX", No),
            ("PC", Pa),
            ("UC", No),
            ("PL", Pa),
            ("UL", No),
        ],
        &[
            ("D1", No),
            ("D2", No),
            ("K1", Pa),
            ("K2", Pa),
            ("K3", Pa),
            ("FS", No),
        ],
    ],
    optional: &[("FS", 0.0)],
};

const MAT_003: Layout = Layout {
    names: &["*MAT_PLASTIC_KINEMATIC", "*MAT_003"],
    cards: &[
        &[
            ("MID", Id),
            ("RO", Rho),
            ("E", Pa),
            ("PR", No),
            ("SIGY", Pa),
            ("ETAN", Pa),
            ("BETA", No),
        ],
        &[("SRC", Rate), ("SRP", No), ("FS", No), ("VP", No)],
    ],
    optional: &[("SRC", 0.0), ("SRP", 0.0), ("FS", 0.0), ("VP", 0.0)],
};

const MAT_015: Layout = Layout {
    names: &["*MAT_JOHNSON_COOK", "*MAT_015"],
    cards: &[
        &[
            ("MID", Id),
            ("RO", Rho),
            ("G", Pa),
            ("E", Pa),
            ("PR", No),
            ("DTF", No),
            ("VP", No),
            ("RATEOP", No),
        ],
        &[
            ("A", Pa),
            ("B", Pa),
            ("N", No),
            ("C", No),
            ("M", No),
            ("TM", No),
            ("TR", No),
            ("EPSO", Rate),
        ],
        &[
            ("CP", No),
            ("PC", Pa),
            ("SPALL", No),
            ("IT", No),
            ("D1", No),
            ("D2", No),
            ("D3", No),
            ("D4", No),
        ],
        &[
            ("D5", No),
            ("C2/P", No),
            ("EROD", No),
            ("EFMIN", No),
            ("NUMINT", No),
        ],
    ],
    optional: &[
        ("DTF", 0.0),
        ("VP", 0.0),
        ("RATEOP", 0.0),
        ("TM", 0.0),
        ("TR", 0.0),
        ("CP", 0.0),
        ("PC", 0.0),
        ("SPALL", 0.0),
        ("IT", 0.0),
        ("D1", 0.0),
        ("D2", 0.0),
        ("D3", 0.0),
        ("D4", 0.0),
        ("D5", 0.0),
        ("C2/P", 0.0),
        ("EROD", 0.0),
        ("EFMIN", 0.0),
        ("NUMINT", 0.0),
    ],
};

const MAT_NULL: Layout = Layout {
    names: &["*MAT_NULL", "*MAT_009"],
    cards: &[&[
        ("MID", Id),
        ("RO", Rho),
        ("PC", Pa),
        ("MU", No),
        ("TEROD", No),
        ("CEROD", No),
        ("YM", Pa),
        ("PR", No),
    ]],
    optional: &[
        ("PC", 0.0),
        ("MU", 0.0),
        ("TEROD", 0.0),
        ("CEROD", 0.0),
        ("YM", 0.0),
        ("PR", 0.0),
    ],
};

const EOS_GRUNEISEN: Layout = Layout {
    names: &["*EOS_GRUNEISEN", "*EOS_004"],
    cards: &[
        &[
            ("EOSID", Id),
            ("C", Speed),
            ("S1", No),
            ("S2", No),
            ("S3", No),
            ("GAMAO", No),
            ("A", No),
            ("E0", Pa),
        ],
        &[("V0", No)],
    ],
    optional: &[
        ("S2", 0.0),
        ("S3", 0.0),
        ("A", 0.0),
        ("E0", 0.0),
        ("V0", 1.0),
    ],
};

/// Every keyword this module reads: a deck may hold several materials, and each reader skips
/// the others'.
const KNOWN: [&Layout; 5] = [&MAT_111, &MAT_003, &MAT_015, &MAT_NULL, &EOS_GRUNEISEN];

/// Keywords a deck may carry around its material without meaning anything to it.
const FRAME: [&str; 2] = ["*KEYWORD", "*END"];

/// Why a deck could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("line {line}: {message}")]
pub struct KeywordError {
    /// Line of the deck (1-based).
    pub line: usize,
    /// What is wrong there.
    pub message: String,
}

/// The fields of one card line: comma-separated, or eight of ten characters.
fn fields(line: &str) -> Vec<&str> {
    if line.contains(',') {
        line.split(',').map(str::trim).collect()
    } else {
        let chars: Vec<(usize, char)> = line.char_indices().collect();
        chars
            .chunks(10)
            .map(|c| {
                let (start, end) = (c[0].0, c.last().map_or(0, |(i, ch)| i + ch.len_utf8()));
                line[start..end].trim()
            })
            .collect()
    }
}

/// One keyword as read: the line it stands on and its fields' SI values in card order.
struct Read {
    line: usize,
    values: Vec<f64>,
}

impl Read {
    /// An error about this keyword's values, at its line.
    fn refuse<T>(&self, message: String) -> Result<T, KeywordError> {
        Err(KeywordError {
            line: self.line,
            message,
        })
    }
}

/// The deck's one `layout` keyword.
fn read_one(text: &str, units: UnitSystem, layout: &Layout) -> Result<Read, KeywordError> {
    let mut all = read_deck(text, units, &[layout])?;
    Ok(all.remove(0))
}

/// Each of `layouts` as read (one keyword each, all present; no other keyword).
fn read_deck(
    text: &str,
    units: UnitSystem,
    layouts: &[&Layout],
) -> Result<Vec<Read>, KeywordError> {
    let at = |line: usize, message: String| KeywordError { line, message };
    let lines: Vec<(usize, &str)> = text
        .lines()
        .enumerate()
        .map(|(k, l)| (k + 1, l.trim_end()))
        .filter(|(_, l)| !l.trim().is_empty() && !l.starts_with('$'))
        .collect();
    let mut values: Vec<Option<Read>> = layouts.iter().map(|_| None).collect();
    let mut k = 0;
    while k < lines.len() {
        let (number, line) = lines[k];
        k += 1;
        let keyword = line.split_whitespace().next().unwrap_or("").to_uppercase();
        if !keyword.starts_with('*') {
            return Err(at(
                number,
                format!("expected a keyword (*...), found {line:?}"),
            ));
        }
        if FRAME.contains(&keyword.as_str()) {
            continue;
        }
        let (base, titled) = match keyword.strip_suffix("_TITLE") {
            Some(base) => (base.to_string(), true),
            None => (keyword.clone(), false),
        };
        let is = |l: &&Layout| l.names.contains(&base.as_str());
        if !layouts.iter().any(is) && KNOWN.iter().any(is) {
            // Another material's keyword (a deck holding rock and jet): its cards are skipped.
            k += usize::from(titled);
            while lines.get(k).is_some_and(|(_, l)| !l.starts_with('*')) {
                k += 1;
            }
            continue;
        }
        let Some(which) = layouts.iter().position(is) else {
            let expected: Vec<&str> = layouts.iter().map(|l| l.names[0]).collect();
            return Err(at(
                number,
                format!(
                    "{keyword} is not supported here (expected {})",
                    expected.join(" and ")
                ),
            ));
        };
        let layout = layouts[which];
        if values[which].is_some() {
            return Err(at(
                number,
                format!("a second {keyword}: the deck must hold one"),
            ));
        }
        if titled {
            k += 1;
        }
        let mut read = Vec::new();
        for card in layout.cards {
            let Some(&(card_line, text)) = lines.get(k).filter(|(_, l)| !l.starts_with('*')) else {
                // At the end of the deck: the last line read.
                let line = lines.get(k).map_or(lines[k - 1].0, |l| l.0);
                return Err(at(
                    line,
                    format!("{keyword}: the card starting with {} is missing", card[0].0),
                ));
            };
            k += 1;
            let given = fields(text);
            if let Some(extra) = given.iter().skip(card.len()).find(|f| !f.is_empty()) {
                return Err(at(
                    card_line,
                    format!(
                        "{keyword}: field {extra:?} past the card's {} fields",
                        card.len()
                    ),
                ));
            }
            for (slot, &(name, kind)) in card.iter().enumerate() {
                let field = given.get(slot).copied().unwrap_or("");
                let default = layout.optional.iter().find(|(n, _)| *n == name);
                if let (true, Some(&(_, value))) = (field.is_empty(), default) {
                    read.push(value * units.scale(kind));
                    continue;
                }
                let value: f64 = field.parse().map_err(|_| {
                    at(
                        card_line,
                        format!("{keyword}: field {name} = {field:?} is not a number"),
                    )
                })?;
                if !value.is_finite() {
                    return Err(at(
                        card_line,
                        format!("{keyword}: field {name} = {value} is not finite"),
                    ));
                }
                read.push(value * units.scale(kind));
            }
        }
        values[which] = Some(Read {
            line: number,
            values: read,
        });
    }
    let last = lines.last().map_or(1, |l| l.0);
    layouts
        .iter()
        .zip(values)
        .map(|(layout, v)| v.ok_or_else(|| at(last, format!("no {} in the deck", layout.names[0]))))
        .collect()
}

/// `si` (card order, SI) as a `layout` deck in `units`, fixed-width cards.
fn write_one(layout: &Layout, si: &[f64], units: UnitSystem, what: &str) -> String {
    let mut out = format!(
        "*KEYWORD\n$ rockjet: {what} in {} units\n{}\n",
        units.name(),
        layout.names[0]
    );
    let mut values = si.iter();
    for card in layout.cards {
        let names: String = card.iter().map(|(n, _)| format!("{n:>10}")).collect();
        out.push_str(&format!("${}\n", &names[1..]));
        for (&(_, kind), &x) in card.iter().zip(&mut values) {
            match kind {
                Kind::Id => out.push_str(&format!("{:>10}", x as u64)),
                _ => out.push_str(&format_field(x / units.scale(kind))),
            }
        }
        out.push('\n');
    }
    out.push_str("*END\n");
    out
}

/// Reads the deck's one *MAT_111 into SI parameters.
pub fn read_hjc(text: &str, units: UnitSystem) -> Result<HjcParameters, KeywordError> {
    let v = read_one(text, units, &MAT_111)?.values;
    // Without MID (first) and FS (last): the library's card order.
    let mut cards = [0.0; 20];
    cards.copy_from_slice(&v[1..21]);
    Ok(HjcParameters::from_mat111_cards(cards))
}

/// Reads the deck's one *MAT_PLASTIC_KINEMATIC into bilinear J2 parameters (isotropic, rate-free:
/// BETA = 1, SRC = SRP = 0; H = E ETAN / (E - ETAN)).
pub fn read_bilinear(text: &str, units: UnitSystem) -> Result<BilinearParameters, KeywordError> {
    let card = read_one(text, units, &MAT_003)?;
    let v = &card.values;
    let (e, etan, beta, src, srp) = (v[2], v[5], v[6], v[7], v[8]);
    let refuse = |message| card.refuse(message);
    if beta != 1.0 {
        return refuse(format!(
            "BETA = {beta}: rockjet's bilinear J2 hardens isotropically (BETA = 1)"
        ));
    }
    if src != 0.0 || srp != 0.0 {
        return refuse(format!(
            "SRC = {src}, SRP = {srp}: rockjet's bilinear J2 has no rate term (0, 0)"
        ));
    }
    if !(0.0..e).contains(&etan) {
        return refuse(format!("ETAN = {etan} Pa must lie in [0, E = {e} Pa)"));
    }
    Ok(BilinearParameters {
        density_kg_m3: v[1],
        youngs_modulus_pa: e,
        poisson_ratio: v[3],
        yield_stress_pa: v[4],
        hardening_modulus_pa: e * etan / (e - etan),
    })
}

/// Reads the deck's one *MAT_JOHNSON_COOK into Johnson-Cook parameters (E and PR given: G, the
/// thermal and the failure fields are read and not kept).
pub fn read_johnson_cook(
    text: &str,
    units: UnitSystem,
) -> Result<JohnsonCookParameters, KeywordError> {
    let v = read_one(text, units, &MAT_015)?.values;
    Ok(JohnsonCookParameters {
        density_kg_m3: v[1],
        youngs_modulus_pa: v[3],
        poisson_ratio: v[4],
        a_pa: v[8],
        b_pa: v[9],
        n: v[10],
        c: v[11],
        m: v[12],
        reference_strain_rate_per_s: v[15],
    })
}

/// Reads the deck's *MAT_NULL and *EOS_GRUNEISEN into a Mie-Grüneisen set (the density from
/// MAT_NULL's RO). The jet enters at the reference state, so E0 must be 0 and V0 1; MAT_NULL's
/// cutoff, viscosity and erosion fields are read and not kept (the scene sets its own
/// `jet.tension_limit_mpa`, and the fluid's viscosity is the solver's).
pub fn read_gruneisen(text: &str, units: UnitSystem) -> Result<GruneisenParameters, KeywordError> {
    let decks = read_deck(text, units, &[&MAT_NULL, &EOS_GRUNEISEN])?;
    let (null, eos) = (&decks[0].values, &decks[1].values);
    let (e0, v0) = (eos[7], eos[8]);
    if e0 != 0.0 || v0 != 1.0 {
        return decks[1].refuse(format!(
            "E0 = {e0}, V0 = {v0}: the jet enters at the reference state (E0 = 0, V0 = 1)"
        ));
    }
    Ok(GruneisenParameters {
        reference_density_kg_m3: null[1],
        c_m_s: eos[1],
        s1: eos[2],
        s2: eos[3],
        s3: eos[4],
        gamma0: eos[5],
        a: eos[6],
    })
}

/// `p` as a *MAT_NULL with its *EOS_GRUNEISEN in `units` (material and EOS id `mid`).
pub fn write_gruneisen(p: &GruneisenParameters, units: UnitSystem, mid: u32) -> String {
    let id = f64::from(mid);
    let null = write_one(
        &MAT_NULL,
        &[id, p.reference_density_kg_m3, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        units,
        "the jet fluid",
    );
    let eos = write_one(
        &EOS_GRUNEISEN,
        &[id, p.c_m_s, p.s1, p.s2, p.s3, p.gamma0, p.a, 0.0, 1.0],
        units,
        "its Mie-Grüneisen EOS",
    );
    // One deck: the second keyword's frame lines go.
    let body = |deck: &str| -> String {
        deck.lines()
            .filter(|l| *l != "*KEYWORD" && *l != "*END")
            .map(|l| format!("{l}\n"))
            .collect()
    };
    format!("*KEYWORD\n{}{}*END\n", body(&null), body(&eos))
}

/// `p` as a *MAT_PLASTIC_KINEMATIC deck (ETAN = E H / (E + H), BETA = 1) in `units`.
pub fn write_bilinear(p: &BilinearParameters, units: UnitSystem, mid: u32) -> String {
    let (e, h) = (p.youngs_modulus_pa, p.hardening_modulus_pa);
    let si = [
        f64::from(mid),
        p.density_kg_m3,
        e,
        p.poisson_ratio,
        p.yield_stress_pa,
        e * h / (e + h),
        1.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ];
    write_one(&MAT_003, &si, units, "bilinear J2 metal")
}

/// `p` as a *MAT_JOHNSON_COOK deck in `units` (G from E and PR; the unused fields 0).
pub fn write_johnson_cook(p: &JohnsonCookParameters, units: UnitSystem, mid: u32) -> String {
    let g = p.youngs_modulus_pa / (2.0 * (1.0 + p.poisson_ratio));
    let mut si = vec![0.0; 29];
    si[..5].copy_from_slice(&[
        f64::from(mid),
        p.density_kg_m3,
        g,
        p.youngs_modulus_pa,
        p.poisson_ratio,
    ]);
    si[8..16].copy_from_slice(&[
        p.a_pa,
        p.b_pa,
        p.n,
        p.c,
        p.m,
        0.0,
        0.0,
        p.reference_strain_rate_per_s,
    ]);
    write_one(&MAT_015, &si, units, "Johnson-Cook metal")
}

/// `p` as a *MAT_111 deck in `units`, fixed-width cards, material id `mid`.
pub fn write_hjc(p: &HjcParameters, units: UnitSystem, mid: u32) -> String {
    // MID, the library's card order, FS = 0.
    let mut si = vec![f64::from(mid)];
    si.extend(p.to_mat111_cards());
    si.push(0.0);
    write_one(&MAT_111, &si, units, "the rock's HJC parameters")
}

/// `x` in a ten-character field: the shortest decimal or E form that reads back within 1e-12
/// of it (so a value carried through another unit system's rounding prints clean again), the
/// most exact of those as long; when none is that close, the most exact form that fits (the
/// shorter of equals, so that writing what was read gives the same card). Right-aligned.
fn format_field(x: f64) -> String {
    let fitting: Vec<(usize, f64, String)> = (0..=15usize)
        .flat_map(|p| [format!("{x:.p$}"), format!("{x:.p$e}")])
        .filter(|c| c.len() <= 10)
        .filter_map(|c| {
            let back: f64 = c.parse().ok()?;
            let error = (back - x).abs() / x.abs().max(f64::MIN_POSITIVE);
            Some((c.len(), error, c))
        })
        .collect();
    let close = fitting
        .iter()
        .filter(|c| c.1 <= 1e-12)
        .min_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let text = close
        .or_else(|| {
            fitting
                .iter()
                .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)))
        })
        .map_or_else(|| format!("{x:.3e}"), |c| c.2.clone());
    format!("{text:>10}")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The seed's Table 2 (the default parameters) as a fixed-width deck in g-cm-us.
    const TABLE_2_G_CM_US: &str = "\
*KEYWORD
$ the seed's Table 2 in g-cm-us (Mbar)
*MAT_JOHNSON_HOLMQUIST_CONCRETE_TITLE
concrete 48 MPa
$      MID        RO         G         A         B         C         N        FC
         1      2.44  0.148600      0.79      1.60     0.007      0.61  0.000480
$        T      EPS0     EFMIN     SFMAX        PC        UC        PL        UL
  0.000040    1.0E-6      0.01       7.0  0.000160     0.001     0.008      0.10
$       D1        D2        K1        K2        K3        FS
      0.04       1.0     0.850    -1.710     2.080       0.0
*END
";

    /// The same in ton-mm-s (MPa), comma-separated.
    const TABLE_2_TON_MM_S: &str = "\
*MAT_111
1, 2.44e-9, 14860, 0.79, 1.60, 0.007, 0.61, 48
4, 1, 0.01, 7, 16, 0.001, 800, 0.10
0.04, 1.0, 85000, -171000, 208000, 0
";

    /// Equal to 1e-12 relative: a g-cm-us card carries each value through a power of ten.
    fn close(a: &HjcParameters, b: &HjcParameters) -> bool {
        let (x, y) = (a.to_mat111_cards(), b.to_mat111_cards());
        x.iter()
            .zip(y)
            .all(|(u, v)| (u - v).abs() <= 1e-12 * u.abs().max(v.abs()))
    }

    #[test]
    fn the_seeds_table_2_in_two_unit_systems_reads_as_the_default_parameters() {
        let seed = HjcParameters::default();
        let fixed = read_hjc(TABLE_2_G_CM_US, UnitSystem::GCmUs).unwrap();
        let free = read_hjc(TABLE_2_TON_MM_S, UnitSystem::TonMmS).unwrap();
        assert!(close(&fixed, &seed), "{fixed:?}");
        assert!(close(&free, &seed), "{free:?}");
    }

    #[test]
    fn export_then_import_is_exact_in_every_unit_system() {
        let seed = HjcParameters::default();
        for (units, _) in UnitSystem::ALL {
            let deck = write_hjc(&seed, units, 7);
            let back = read_hjc(&deck, units).unwrap();
            let again = write_hjc(&back, units, 7);
            assert_eq!(deck, again, "{}", units.name());
        }
        // In SI every field fits ten characters exactly.
        assert_eq!(
            read_hjc(&write_hjc(&seed, UnitSystem::KgMS, 1), UnitSystem::KgMS).unwrap(),
            seed
        );
    }

    #[test]
    fn the_metals_round_trip_and_the_kinematic_or_rate_forms_are_refused() {
        let copper = BilinearParameters::default();
        for (units, _) in UnitSystem::ALL {
            let deck = write_bilinear(&copper, units, 2);
            let back = read_bilinear(&deck, units).unwrap();
            assert_eq!(write_bilinear(&back, units, 2), deck, "{}", units.name());
            // ETAN keeps 6-7 significant digits in its ten characters (fewer with a two-digit
            // exponent); H = E ETAN / (E - ETAN) inherits that.
            assert!((back.hardening_modulus_pa / copper.hardening_modulus_pa - 1.0).abs() < 1e-5);
        }
        let jc = JohnsonCookParameters::default();
        let deck = write_johnson_cook(&jc, UnitSystem::KgMS, 3);
        assert_eq!(read_johnson_cook(&deck, UnitSystem::KgMS).unwrap(), jc);
        // The Taylor copper as a user would type it: E = 117 GPa, ETAN = E H / (E + H).
        let typed =
            "*MAT_PLASTIC_KINEMATIC\n1, 8.93e-9, 117000, 0.35, 400, 99.91462, 1.0\n0, 0, 0, 0\n";
        let read = read_bilinear(typed, UnitSystem::TonMmS).unwrap();
        assert!(
            (read.hardening_modulus_pa / 100e6 - 1.0).abs() < 1e-5,
            "{read:?}"
        );
        let kinematic = typed.replace(", 1.0\n", ", 0.0\n");
        let e = read_bilinear(&kinematic, UnitSystem::TonMmS).unwrap_err();
        assert!(e.line == 1 && e.message.contains("BETA"), "{e}");
        let rate = typed.replace("0, 0, 0, 0", "40, 5, 0, 0");
        assert!(read_bilinear(&rate, UnitSystem::TonMmS)
            .unwrap_err()
            .message
            .contains("SRC"));
    }

    #[test]
    fn the_ls_dyna_water_reads_from_a_null_material_and_its_eos_in_two_systems() {
        let water = GruneisenParameters::water_ls_dyna();
        for (units, _) in UnitSystem::ALL {
            let deck = write_gruneisen(&water, units, 4);
            let back = read_gruneisen(&deck, units).unwrap();
            assert_eq!(write_gruneisen(&back, units, 4), deck, "{}", units.name());
            assert!((back.c_m_s / water.c_m_s - 1.0).abs() < 1e-12, "{back:?}");
        }
        // As typed in g-cm-us (C in cm/us), card 2 left blank: V0 = 1.
        let typed = "*MAT_NULL\n1, 1.0\n*EOS_GRUNEISEN\n1, 0.148, 1.75, 0, 0, 0.28, 0, 0\n\n";
        let e = read_gruneisen(typed, UnitSystem::GCmUs).unwrap_err();
        assert!(
            e.message.contains("the card starting with V0 is missing"),
            "{e}"
        );
        let typed = typed.replace("0.28, 0, 0\n\n", "0.28, 0, 0\n,\n");
        let read = read_gruneisen(&typed, UnitSystem::GCmUs).unwrap();
        assert!((read.c_m_s - 1480.0).abs() < 1e-9 && read.reference_density_kg_m3 == 1000.0);
        let heated = typed.replace("0.28, 0, 0\n", "0.28, 0, 1e-5\n");
        // Named at the *EOS_GRUNEISEN line, not the deck's first *MAT_.
        let e = read_gruneisen(&heated, UnitSystem::GCmUs).unwrap_err();
        assert!(e.line == 3 && e.message.contains("E0"), "{e}");
    }

    #[test]
    fn bad_decks_name_their_line() {
        let cases = [
            (TABLE_2_TON_MM_S.replace("0.79", "0.7x9"), 2, "field A"),
            (
                TABLE_2_TON_MM_S.replace(", 0\n", ", 0, 5\n"),
                4,
                "past the card",
            ),
            (
                TABLE_2_TON_MM_S.replace("0.04, 1.0, 85000, -171000, 208000, 0\n", ""),
                3,
                "the card starting with D1 is missing",
            ),
            (
                format!("{TABLE_2_TON_MM_S}*MAT_ELASTIC\n1, 2\n"),
                5,
                "*MAT_ELASTIC is not supported",
            ),
            (
                format!("{TABLE_2_TON_MM_S}{TABLE_2_TON_MM_S}"),
                5,
                "a second",
            ),
            (
                "*KEYWORD\n*END\n".to_string(),
                2,
                "no *MAT_JOHNSON_HOLMQUIST_CONCRETE",
            ),
            ("rubbish\n".to_string(), 1, "expected a keyword"),
        ];
        for (deck, line, says) in cases {
            let e = read_hjc(&deck, UnitSystem::TonMmS).unwrap_err();
            assert_eq!(e.line, line, "{e}");
            assert!(e.message.contains(says), "{e}");
        }
    }
}
