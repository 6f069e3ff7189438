//! `rockjet nozzle` end to end: the CSV columns, a sweep, the profile file, and exit 2 for bad
//! input with the flag named.

mod common;

use common::run as rockjet;

#[test]
fn csv_sweep_has_the_documented_columns_and_one_line_per_temperature() {
    let profile =
        std::env::temp_dir().join(format!("rockjet-nozzle-profile-{}.csv", std::process::id()));
    let out = rockjet(&[
        "nozzle",
        "--fluid",
        "co2",
        "--inlet-pressure",
        "60e6",
        "--outlet-pressure",
        "10e6",
        "--sweep-temperature",
        "320:340:10",
        "--format",
        "csv",
        "--profile",
        profile.to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines[0],
        "T_inlet_K,u_exit_m_s,rho_exit_kg_m3,T_exit_K,p_exit_Pa,mach_exit,mass_flow_kg_s,choked"
    );
    assert_eq!(lines.len(), 4);
    for line in &lines[1..] {
        let fields: Vec<&str> = line.split(',').collect();
        assert_eq!(fields.len(), 8);
        let u: f64 = fields[1].parse().unwrap();
        // docs/references.md's frictionless 323.8-335.1 m/s bounds the friction jet from above.
        assert!(u > 280.0 && u < 336.0, "{line}");
    }
    let profile_text = std::fs::read_to_string(&profile).unwrap();
    assert!(profile_text
        .starts_with("x_m,p_Pa,T_K,rho_kg_m3,u_m_s,mach,friction_factor_darcy,reynolds"));
    assert!(profile_text.lines().count() > 3);
    let _ = std::fs::remove_file(profile);
}

#[test]
fn bad_input_exits_2_naming_the_flag() {
    for (args, flag) in [
        (
            vec![
                "--inlet-pressure",
                "60e6",
                "--inlet-temperature",
                "340",
                "--outlet-pressure",
                "70e6",
            ],
            "--outlet-pressure",
        ),
        (
            vec![
                "--inlet-pressure",
                "-5",
                "--inlet-temperature",
                "340",
                "--outlet-pressure",
                "1e6",
            ],
            "--inlet-pressure",
        ),
        (
            vec![
                "--inlet-pressure",
                "60e6",
                "--inlet-temperature",
                "5000",
                "--outlet-pressure",
                "1e6",
            ],
            "--inlet-temperature",
        ),
        (
            vec![
                "--inlet-pressure",
                "60e6",
                "--inlet-temperature",
                "340",
                "--outlet-pressure",
                "1e6",
                "--inlet",
                "mach",
            ],
            "--inlet-mach",
        ),
        (
            vec![
                "--inlet-pressure",
                "60e6",
                "--outlet-pressure",
                "1e6",
                "--sweep-temperature",
                "340:320:10",
            ],
            "--sweep-temperature",
        ),
    ] {
        let mut all = vec!["nozzle", "--fluid", "co2"];
        all.extend(args);
        let out = rockjet(&all);
        assert_eq!(out.status.code(), Some(2), "{all:?}");
        assert!(
            String::from_utf8_lossy(&out.stderr).contains(flag),
            "{all:?}"
        );
    }
}

#[test]
fn unit_suffixes_give_the_bare_numbers_answer_and_a_wrong_unit_exits_2_naming_the_dimension() {
    let flow = |args: &[&str]| {
        let mut all = vec!["nozzle", "--fluid", "water", "--format", "csv"];
        all.extend_from_slice(args);
        let out = rockjet(&all);
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stdout).into_owned(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let bare = flow(&[
        "--inlet-pressure",
        "6e7",
        "--inlet-temperature",
        "330",
        "--outlet-pressure",
        "1e5",
        "--diameter",
        "0.008",
    ]);
    let suffixed = flow(&[
        "--inlet-pressure",
        "60MPa",
        "--inlet-temperature",
        "330K",
        "--outlet-pressure",
        "1bar",
        "--diameter",
        "8mm",
    ]);
    assert_eq!(bare.0, Some(0), "{}", bare.2);
    assert_eq!(bare, suffixed);
    let wrong = flow(&[
        "--inlet-pressure",
        "60mm",
        "--inlet-temperature",
        "330",
        "--outlet-pressure",
        "1e5",
    ]);
    assert_eq!(wrong.0, Some(2));
    assert!(
        wrong.2.contains("--inlet-pressure") && wrong.2.contains("expected a pressure"),
        "{}",
        wrong.2
    );
}
