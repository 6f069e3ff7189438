//! Unit suffixes on the command line: `--inlet-pressure 60MPa`, `--temperature 330K`,
//! `--diameter 8mm`, `--strain-rate 1e3/s`, `--stop-after-us 0.2ms`. A bare number keeps the
//! flag's own unit (SI, or us for `--stop-after-us`); a unit of another dimension is an error
//! that names the dimension expected (clap adds the flag).

/// What a flag measures.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Dimension {
    Pressure,
    Temperature,
    Length,
    Time,
    StrainRate,
}

impl Dimension {
    fn name(self) -> &'static str {
        match self {
            Dimension::Pressure => "pressure",
            Dimension::Temperature => "temperature",
            Dimension::Length => "length",
            Dimension::Time => "time",
            Dimension::StrainRate => "strain rate",
        }
    }

    /// Its units, for the error message.
    fn units(self) -> String {
        UNITS
            .iter()
            .filter(|u| u.1 == self)
            .map(|u| u.0)
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// Suffix, dimension, and the SI value of x in that unit: x * scale + offset.
const UNITS: &[(&str, Dimension, f64, f64)] = &[
    ("Pa", Dimension::Pressure, 1.0, 0.0),
    ("kPa", Dimension::Pressure, 1e3, 0.0),
    ("MPa", Dimension::Pressure, 1e6, 0.0),
    ("GPa", Dimension::Pressure, 1e9, 0.0),
    ("bar", Dimension::Pressure, 1e5, 0.0),
    ("K", Dimension::Temperature, 1.0, 0.0),
    ("C", Dimension::Temperature, 1.0, 273.15),
    ("m", Dimension::Length, 1.0, 0.0),
    ("cm", Dimension::Length, 1e-2, 0.0),
    ("mm", Dimension::Length, 1e-3, 0.0),
    ("um", Dimension::Length, 1e-6, 0.0),
    ("s", Dimension::Time, 1.0, 0.0),
    ("ms", Dimension::Time, 1e-3, 0.0),
    ("us", Dimension::Time, 1e-6, 0.0),
    ("ns", Dimension::Time, 1e-9, 0.0),
    ("/s", Dimension::StrainRate, 1.0, 0.0),
    ("1/s", Dimension::StrainRate, 1.0, 0.0),
];

/// `text` as a value of `dimension` in the unit `bare`: a bare number is taken as it is, one with
/// a suffix is converted.
fn parse(text: &str, dimension: Dimension, bare: &str) -> Result<f64, String> {
    let text = text.trim();
    if let Ok(x) = text.parse::<f64>() {
        return Ok(x);
    }
    let expected = || format!("a {} ({})", dimension.name(), dimension.units());
    // The longest leading number; the rest is the unit.
    let split = (1..text.len())
        .rev()
        .filter(|&k| text.is_char_boundary(k))
        .find(|&k| text[..k].trim_end().parse::<f64>().is_ok());
    let Some(k) = split else {
        return Err(format!("{text:?} is not a number; expected {}", expected()));
    };
    let number: f64 = text[..k].trim_end().parse().map_err(|_| expected())?;
    let unit = text[k..].trim();
    let to_si = |suffix: &str| UNITS.iter().find(|u| u.0 == suffix);
    let (bare_scale, bare_offset) = to_si(bare).map_or((1.0, 0.0), |u| (u.2, u.3));
    match to_si(unit) {
        Some(&(_, d, scale, offset)) if d == dimension => {
            Ok((number * scale + offset - bare_offset) / bare_scale)
        }
        Some(&(_, d, ..)) => Err(format!(
            "{unit} is a unit of {}; expected {}",
            d.name(),
            expected()
        )),
        None => Err(format!("unknown unit {unit:?}; expected {}", expected())),
    }
}

/// A pressure [Pa]: bare, or with Pa, kPa, MPa, GPa or bar.
pub fn pressure_pa(text: &str) -> Result<f64, String> {
    parse(text, Dimension::Pressure, "Pa")
}

/// A temperature [K]: bare, or with K or C.
pub fn temperature_k(text: &str) -> Result<f64, String> {
    parse(text, Dimension::Temperature, "K")
}

/// A length [m]: bare, or with m, cm, mm or um.
pub fn length_m(text: &str) -> Result<f64, String> {
    parse(text, Dimension::Length, "m")
}

/// A time [us]: bare, or with s, ms, us or ns.
pub fn time_us(text: &str) -> Result<f64, String> {
    parse(text, Dimension::Time, "us")
}

/// A strain rate [1/s]: bare, or with /s or 1/s.
pub fn strain_rate_per_s(text: &str) -> Result<f64, String> {
    parse(text, Dimension::StrainRate, "/s")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suffixes_convert_and_bare_numbers_keep_the_flags_unit() {
        assert_eq!(pressure_pa("6e7"), Ok(6e7));
        assert_eq!(pressure_pa("60MPa"), Ok(60e6));
        assert_eq!(pressure_pa("60 MPa"), Ok(60e6));
        assert_eq!(pressure_pa("2.5bar"), Ok(2.5e5));
        assert_eq!(temperature_k("330K"), Ok(330.0));
        assert_eq!(temperature_k("56.85C"), Ok(56.85 + 273.15));
        assert_eq!(length_m("8mm"), Ok(8e-3));
        assert_eq!(length_m("1.5um"), Ok(1.5e-6));
        assert_eq!(strain_rate_per_s("1e3/s"), Ok(1e3));
        assert_eq!(time_us("7"), Ok(7.0));
        // Converted through SI: equal to rounding.
        let close = |x: Result<f64, String>, y: f64| (x.unwrap() / y - 1.0).abs() < 1e-15;
        assert!(close(time_us("0.2ms"), 200.0));
        assert!(close(time_us("5e-6s"), 5.0));
    }

    #[test]
    fn a_wrong_or_unknown_unit_names_the_dimension_expected() {
        let e = pressure_pa("60mm").unwrap_err();
        assert!(
            e.contains("mm is a unit of length") && e.contains("expected a pressure"),
            "{e}"
        );
        let e = temperature_k("330F").unwrap_err();
        assert!(
            e.contains("unknown unit \"F\"") && e.contains("temperature"),
            "{e}"
        );
        let e = length_m("abc").unwrap_err();
        assert!(e.contains("not a number") && e.contains("length"), "{e}");
    }
}
