//! LS-DYNA keyword decks for the rock: *MAT_JOHNSON_HOLMQUIST_CONCRETE (*MAT_111, also spelled
//! *MAT_HOLMQUIST_JOHNSON_COOK) read into [`HjcParameters`] and written back.
//!
//! Source: LS-DYNA Keyword User's Manual, Vol. II (Material Models), *MAT_111: three cards,
//! (MID RO G A B C N FC), (T EPS0 EFMIN SFMAX PC UC PL UL), (D1 D2 K1 K2 K3 FS). A card is eight
//! fields of ten characters, or comma-separated (free format); `$` starts a comment line; a
//! keyword with `_TITLE` is followed by one title line. LS-DYNA has no units of its own: a deck
//! is written in one consistent system, which the reader is told ([`UnitSystem`]); the values are
//! converted to SI. MID and FS (the failure type, which rockjet's HJC does not use) are read and
//! checked but not kept. Every other keyword, a missing card, a blank or non-numeric field, and
//! a field past a card's end are errors that name the line.

use crate::material::hjc::HjcParameters;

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
}

/// What a field measures.
#[derive(Clone, Copy)]
enum Kind {
    Id,
    Density,
    Pressure,
    Rate,
    Number,
}

/// The *MAT_111 fields in card order, eight to a card, with what each measures.
const MAT_111: [(&str, Kind); 22] = [
    ("MID", Kind::Id),
    ("RO", Kind::Density),
    ("G", Kind::Pressure),
    ("A", Kind::Number),
    ("B", Kind::Number),
    ("C", Kind::Number),
    ("N", Kind::Number),
    ("FC", Kind::Pressure),
    ("T", Kind::Pressure),
    ("EPS0", Kind::Rate),
    ("EFMIN", Kind::Number),
    ("SFMAX", Kind::Number),
    ("PC", Kind::Pressure),
    ("UC", Kind::Number),
    ("PL", Kind::Pressure),
    ("UL", Kind::Number),
    ("D1", Kind::Number),
    ("D2", Kind::Number),
    ("K1", Kind::Pressure),
    ("K2", Kind::Pressure),
    ("K3", Kind::Pressure),
    ("FS", Kind::Number),
];

/// The keyword's names.
const NAMES: [&str; 3] = [
    "*MAT_JOHNSON_HOLMQUIST_CONCRETE",
    "*MAT_HOLMQUIST_JOHNSON_COOK",
    "*MAT_111",
];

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

/// Reads the deck's one *MAT_111 into SI parameters.
pub fn read_hjc(text: &str, units: UnitSystem) -> Result<HjcParameters, KeywordError> {
    let at = |line: usize, message: String| KeywordError { line, message };
    let lines: Vec<(usize, &str)> = text
        .lines()
        .enumerate()
        .map(|(k, l)| (k + 1, l.trim_end()))
        .filter(|(_, l)| !l.trim().is_empty() && !l.starts_with('$'))
        .collect();
    let mut values: Option<Vec<f64>> = None;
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
        if !NAMES.contains(&base.as_str()) {
            return Err(at(
                number,
                format!(
                    "{keyword} is not supported (rockjet reads {} for the rock)",
                    NAMES[0]
                ),
            ));
        }
        if values.is_some() {
            return Err(at(
                number,
                format!("a second {keyword}: the deck must hold one rock"),
            ));
        }
        if titled {
            k += 1;
        }
        let mut read = Vec::with_capacity(MAT_111.len());
        for card in MAT_111.chunks(8) {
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
                let [density, pressure, rate] = units.scales();
                read.push(match kind {
                    Kind::Density => value * density,
                    Kind::Pressure => value * pressure,
                    Kind::Rate => value * rate,
                    Kind::Id | Kind::Number => value,
                });
            }
        }
        values = Some(read);
    }
    let v = values.ok_or_else(|| {
        at(
            lines.last().map_or(1, |l| l.0),
            format!("no {} in the deck", NAMES[0]),
        )
    })?;
    // Without MID (first) and FS (last): the library's card order.
    let mut cards = [0.0; 20];
    cards.copy_from_slice(&v[1..21]);
    Ok(HjcParameters::from_mat111_cards(cards))
}

/// `p` as a *MAT_111 deck in `units`, fixed-width cards, material id `mid`.
pub fn write_hjc(p: &HjcParameters, units: UnitSystem, mid: u32) -> String {
    let [density, pressure, rate] = units.scales();
    let si = [
        f64::from(mid),
        p.density_kg_m3,
        p.shear_modulus_pa,
        p.a,
        p.b,
        p.c,
        p.n,
        p.fc_pa,
        p.tensile_strength_pa,
        p.reference_strain_rate_per_s,
        p.efmin,
        p.smax,
        p.p_crush_pa,
        p.mu_crush,
        p.p_lock_pa,
        p.mu_lock,
        p.d1,
        p.d2,
        p.k1_pa,
        p.k2_pa,
        p.k3_pa,
        0.0,
    ];
    let mut out = format!(
        "*KEYWORD\n$ rockjet: the rock's HJC parameters in {} units\n{}\n",
        units.name(),
        NAMES[0]
    );
    for (card, values) in MAT_111.chunks(8).zip(si.chunks(8)) {
        let names: String = card.iter().map(|(n, _)| format!("{n:>10}")).collect();
        out.push_str(&format!("${}\n", &names[1..]));
        for (&(_, kind), &x) in card.iter().zip(values) {
            if let Kind::Id = kind {
                out.push_str(&format!("{mid:>10}"));
                continue;
            }
            let x = match kind {
                Kind::Density => x / density,
                Kind::Pressure => x / pressure,
                Kind::Rate => x / rate,
                Kind::Id | Kind::Number => x,
            };
            out.push_str(&format_field(x));
        }
        out.push('\n');
    }
    out.push_str("*END\n");
    out
}

/// `x` in a ten-character field: the shortest decimal or E form that reads back within 1e-12
/// of it (so a value carried through another unit system's rounding prints clean again), the
/// most exact of those as long; right-aligned.
fn format_field(x: f64) -> String {
    let candidates = (0..=15usize).flat_map(|p| [format!("{x:.p$}"), format!("{x:.p$e}")]);
    let best = candidates
        .filter(|c| c.len() <= 10)
        .filter_map(|c| {
            let back: f64 = c.parse().ok()?;
            let error = (back - x).abs() / x.abs().max(f64::MIN_POSITIVE);
            (error <= 1e-12).then_some((c.len(), error, c))
        })
        .min_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let text = best.map_or_else(|| format!("{x:.3e}"), |(_, _, c)| c);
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

    fn close(a: &HjcParameters, b: &HjcParameters) -> bool {
        let (x, y) = (
            write_hjc(a, UnitSystem::KgMS, 1),
            write_hjc(b, UnitSystem::KgMS, 1),
        );
        let (x, y) = (
            read_hjc(&x, UnitSystem::KgMS).unwrap(),
            read_hjc(&y, UnitSystem::KgMS).unwrap(),
        );
        let fields = |p: &HjcParameters| {
            [
                p.density_kg_m3,
                p.shear_modulus_pa,
                p.a,
                p.b,
                p.c,
                p.n,
                p.fc_pa,
                p.tensile_strength_pa,
                p.reference_strain_rate_per_s,
                p.efmin,
                p.smax,
                p.p_crush_pa,
                p.mu_crush,
                p.p_lock_pa,
                p.mu_lock,
                p.d1,
                p.d2,
                p.k1_pa,
                p.k2_pa,
                p.k3_pa,
            ]
        };
        fields(&x)
            .iter()
            .zip(fields(&y))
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
