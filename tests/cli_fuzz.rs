//! The command-line fuzz corpus: every subcommand's arguments, mutated one at a time (a value
//! made NaN, infinite, negative, zero, huge, tiny, empty, a word, not UTF-8; a flag dropped,
//! repeated or unknown), must end with exit 0, 1 or 2 within a bound, never a panic; an exit 2
//! names the flag it is about.

mod common;

#[path = "../src/testing.rs"]
mod testing;

use proptest::prelude::*;
use std::ffi::OsString;
use std::os::unix::ffi::OsStringExt;
use std::path::Path;
use std::process::Stdio;
use std::time::{Duration, Instant};

/// Values a flag is given in place of its own.
const VALUES: &[&str] = &[
    "nan",
    "inf",
    "-inf",
    "-1",
    "0",
    "1e308",
    "-1e308",
    "1e-320",
    "",
    "abc",
    "18446744073709551615",
    "99999999999999999999999",
    "-5",
    "1:2",
    "0:1e9:1e-9",
    "300:200:10",
    "330K",
    "60MPa",
    "💥",
    "/nonexistent/dir/file",
    "hjc",
    "co2",
    "--",
    "1e3",
    "3",
];

/// A command line that succeeds quickly, as (flag, value) pairs after the subcommand words.
struct Base {
    words: Vec<String>,
    flags: Vec<(String, Option<String>)>,
}

fn bases(dir: &Path) -> Vec<Base> {
    let scene = dir.join("scene.toml");
    std::fs::write(&scene, common::tiny_scene(2.0, 1.0)).unwrap();
    let s = |x: &str| x.to_string();
    let path = |name: &str| dir.join(name).to_string_lossy().into_owned();
    let flags = |pairs: &[(&str, &str)]| -> Vec<(String, Option<String>)> {
        pairs
            .iter()
            .map(|(f, v)| (s(f), (!v.is_empty()).then(|| s(v))))
            .collect()
    };
    vec![
        Base {
            words: vec![s("eos")],
            flags: flags(&[
                ("--fluid", "co2"),
                ("--temperature", "330"),
                ("--pressure", "1e7"),
                ("--model", "span-wagner"),
            ]),
        },
        Base {
            words: vec![s("nozzle")],
            flags: flags(&[
                ("--fluid", "water"),
                ("--inlet-pressure", "6e7"),
                ("--inlet-temperature", "330"),
                ("--outlet-pressure", "1e5"),
                ("--diameter", "0.008"),
                ("--length", "0.05"),
                ("--roughness", "1.5e-6"),
                ("--format", "csv"),
            ]),
        },
        Base {
            words: vec![s("nozzle")],
            flags: flags(&[
                ("--fluid", "water"),
                ("--inlet-pressure", "6e7"),
                ("--outlet-pressure", "1e5"),
                ("--sweep-temperature", "300:340:20"),
                ("--inlet", "mach"),
                ("--inlet-mach", "0.1"),
                ("--formulation", "seed"),
                ("--profile", &path("profile.csv")),
            ]),
        },
        Base {
            words: vec![s("material-point")],
            flags: flags(&[
                ("--material", "hjc"),
                ("--path", "triaxial"),
                ("--strain-max", "0.05"),
                ("--steps", "20"),
                ("--strain-rate", "1e3"),
                ("--confining-pressure", "1e7"),
                ("--output", &path("point.csv")),
                ("--unload", ""),
            ]),
        },
        Base {
            words: vec![s("scene"), s("check"), scene.to_string_lossy().into_owned()],
            flags: vec![],
        },
        Base {
            words: vec![s("run"), scene.to_string_lossy().into_owned()],
            flags: flags(&[
                ("--out", &path("run")),
                ("--stop-after-us", "1"),
                ("--threads", "1"),
            ]),
        },
        // `--list` is one of the words, so that no mutation starts the whole harness.
        Base {
            words: vec![s("verify"), s("--list")],
            flags: flags(&[
                ("--threads", "1"),
                ("--out", &path("reports")),
                ("--quick", ""),
            ]),
        },
    ]
}

#[derive(Debug, Clone)]
enum Mutation {
    Value(String),
    NotUtf8(Vec<u8>),
    Float(f64),
    DropFlag,
    DropValue,
    RepeatFlag,
    Unknown,
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        6 => prop::sample::select(VALUES).prop_map(|v| Mutation::Value(v.to_string())),
        1 => prop::collection::vec(128u8..=255, 1..4).prop_map(Mutation::NotUtf8),
        2 => any::<f64>().prop_map(Mutation::Float),
        1 => Just(Mutation::DropFlag),
        1 => Just(Mutation::DropValue),
        1 => Just(Mutation::RepeatFlag),
        1 => Just(Mutation::Unknown),
    ]
}

/// The mutated arguments and the flag the change is about (None: a subcommand word changed).
fn mutate(base: &Base, pick: usize, change: &Mutation) -> (Vec<OsString>, Option<String>) {
    let mut args: Vec<OsString> = base.words.iter().map(OsString::from).collect();
    let slots = base.flags.len() + base.words.len();
    let at = pick % slots;
    let value_for = |change: &Mutation| -> Option<OsString> {
        match change {
            Mutation::Value(v) => Some(v.into()),
            Mutation::NotUtf8(b) => Some(OsString::from_vec(b.clone())),
            Mutation::Float(x) => Some(x.to_string().into()),
            _ => None,
        }
    };
    if at < base.words.len() {
        // A subcommand word or the scene path replaced.
        if let Some(v) = value_for(change) {
            args[at] = v;
        }
        for (flag, value) in &base.flags {
            args.push(flag.into());
            args.extend(value.iter().map(OsString::from));
        }
        return (args, None);
    }
    let target = at - base.words.len();
    for (k, (flag, value)) in base.flags.iter().enumerate() {
        if k != target {
            args.push(flag.into());
            args.extend(value.iter().map(OsString::from));
            continue;
        }
        match change {
            Mutation::DropFlag => {}
            Mutation::DropValue => args.push(flag.into()),
            Mutation::RepeatFlag => {
                for _ in 0..2 {
                    args.push(flag.into());
                    args.extend(value.iter().map(OsString::from));
                }
            }
            Mutation::Unknown => {
                args.push("--no-such-flag".into());
                args.push(flag.into());
                args.extend(value.iter().map(OsString::from));
            }
            other => {
                args.push(flag.into());
                args.extend(value_for(other));
            }
        }
    }
    let about = match change {
        Mutation::Unknown => "--no-such-flag".to_string(),
        _ => base.flags[target].0.clone(),
    };
    (args, Some(about))
}

/// The longest a case may take before it counts as a hang.
const HANG: Duration = Duration::from_secs(30);

/// Exit code and stderr of `args`; fails on a hang.
fn run(dir: &Path, args: &[OsString]) -> Result<(i32, String), TestCaseError> {
    // In the scratch folder: a dropped --out writes there, not into the repository.
    let mut child = common::rockjet()
        .current_dir(dir)
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let started = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let out = child.wait_with_output().unwrap();
            let code = status.code().unwrap_or(-1);
            return Ok((code, String::from_utf8_lossy(&out.stderr).into_owned()));
        }
        if started.elapsed() > HANG {
            let _ = child.kill();
            return Err(TestCaseError::fail(format!(
                "{args:?} still running after {HANG:?}"
            )));
        }
        std::thread::sleep(Duration::from_millis(2));
    }
}

#[test]
fn mutated_command_lines_exit_0_1_or_2_and_usage_errors_name_the_flag() {
    let dir = common::scratch("cli-fuzz");
    let bases = bases(&dir);
    for base in &bases {
        let args: Vec<OsString> = mutate(base, base.words.len(), &Mutation::Unknown).0;
        let unchanged: Vec<OsString> = args.into_iter().filter(|a| a != "--no-such-flag").collect();
        assert_eq!(run(&dir, &unchanged).unwrap().0, 0, "{unchanged:?}");
    }
    let mut runner = proptest::test_runner::TestRunner::new({
        let mut config = testing::proptest_config(2_000);
        config.failure_persistence = None;
        // A failing case can take up to the hang bound: shrink briefly.
        config.max_shrink_iters = 16;
        config
    });
    let strategy = (0..bases.len(), any::<usize>(), mutation());
    let result = runner.run(&strategy, |(base, pick, change)| {
        let (args, about) = mutate(&bases[base], pick, &change);
        let (code, stderr) = run(&dir, &args)?;
        prop_assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        prop_assert!((0..=2).contains(&code), "{args:?}: exit {code}: {stderr}");
        if code == 2 {
            if let Some(flag) = about {
                let bare = flag.trim_start_matches('-');
                // A value starting with '-' that is not a number (`-inf`, `--`) reads as a flag:
                // clap names what it met instead; bytes that are not UTF-8 clap refuses before
                // it reads any flag.
                let misread = stderr.contains("unexpected argument")
                    || stderr.contains("invalid UTF-8 was detected");
                // A dropped flag can make another one required (--sweep-temperature stands for
                // --inlet-temperature): clap names that one.
                let replaced = matches!(change, Mutation::DropFlag)
                    && stderr.contains("required arguments were not provided");
                prop_assert!(
                    stderr.contains(&flag) || stderr.contains(bare) || misread || replaced,
                    "{args:?}: exit 2 without naming {flag}: {stderr}"
                );
            }
        }
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
}
