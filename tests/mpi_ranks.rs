//! `rockjet run` on MPI ranks (feature `mpi`; CI runs these with Open MPI's `mpirun`): the
//! 3-D scene `tests/scenes/ranks-3d.toml` on 2 ranks against 1, its restart from a checkpoint
//! set, and a rank killed mid-run.
#![cfg(feature = "mpi")]

mod common;

use common::{assert_succeeded, fresh_path};
use std::collections::HashMap;
use std::path::Path;
use std::process::Command;

const SCENE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/scenes/ranks-3d.toml");

/// `rockjet` on `ranks` ranks (`mpirun -np`), or 1 process without mpirun, one thread each.
fn rockjet(ranks: usize, args: &[&str]) -> Command {
    let exe = env!("CARGO_BIN_EXE_rockjet");
    let mut command = if ranks == 0 {
        Command::new(exe)
    } else {
        let mut c = Command::new("mpirun");
        c.args(["-np", &ranks.to_string(), "--oversubscribe", exe]);
        // Open MPI refuses to start as root without these (CI runs as root).
        c.env("OMPI_ALLOW_RUN_AS_ROOT", "1")
            .env("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1");
        c
    };
    command.args(args).args(["--threads", "1"]);
    command
}

/// Each particle's point arrays in a snapshot (a `.vtu`, or the pieces of a `.pvtu`), by id.
fn snapshot_fields(path: &Path) -> HashMap<u64, Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    if path.extension().is_some_and(|e| e == "pvtu") {
        let mut all = HashMap::new();
        for piece in text.split("<Piece Source=\"").skip(1) {
            let name = piece.split('"').next().unwrap();
            all.extend(snapshot_fields(&path.parent().unwrap().join(name)));
        }
        return all;
    }
    // Every DataArray but the cells', as (components, numbers).
    let mut arrays: Vec<(usize, Vec<f64>)> = Vec::new();
    let mut ids = Vec::new();
    for block in text.split("<DataArray ").skip(1) {
        let (header, rest) = block.split_once('>').unwrap();
        let numbers: Vec<f64> = rest
            .split("</DataArray>")
            .next()
            .unwrap()
            .split_whitespace()
            .map(|x| x.parse().unwrap())
            .collect();
        let components = header
            .split("NumberOfComponents=\"")
            .nth(1)
            .map_or(1, |c| c.split('"').next().unwrap().parse().unwrap());
        if header.contains("Name=\"particle_id\"") {
            ids = numbers.iter().map(|&x| x as u64).collect();
        } else if !header.contains("Int64") && !header.contains("UInt8") {
            arrays.push((components, numbers));
        }
    }
    ids.iter()
        .enumerate()
        .map(|(i, &id)| {
            let fields = arrays
                .iter()
                .flat_map(|(c, v)| v[i * c..(i + 1) * c].iter().copied())
                .collect();
            (id, fields)
        })
        .collect()
}

/// The largest difference between two snapshots' fields, each relative to that field's largest
/// magnitude in `a`.
fn largest_relative_difference(a: &HashMap<u64, Vec<f64>>, b: &HashMap<u64, Vec<f64>>) -> f64 {
    assert_eq!(a.len(), b.len(), "particle counts");
    let fields = a.values().next().unwrap().len();
    (0..fields)
        .map(|f| {
            let scale = a
                .values()
                .fold(0.0f64, |m, x| m.max(x[f].abs()))
                .max(1e-300);
            a.iter()
                .map(|(id, x)| (x[f] - b[id][f]).abs() / scale)
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}

fn steps_of(out: &Path) -> u64 {
    let summary = std::fs::read_to_string(out.join("summary.txt")).unwrap();
    let line = summary.lines().find(|l| l.starts_with("steps ")).unwrap();
    line.split_whitespace().nth(1).unwrap().parse().unwrap()
}

#[test]
fn two_ranks_agree_with_one_and_restart_from_their_checkpoint_set_bitwise() {
    let (one, two, resumed) = (fresh_path("one"), fresh_path("two"), fresh_path("resumed"));
    let path = |d: &Path| d.to_str().unwrap().to_string();
    assert_succeeded(
        &rockjet(0, &["run", SCENE, "--out", &path(&one)])
            .output()
            .unwrap(),
    );
    assert_succeeded(
        &rockjet(2, &["run", SCENE, "--out", &path(&two)])
            .output()
            .unwrap(),
    );
    let steps = steps_of(&one);
    assert!(steps >= 200, "{steps} steps");
    assert_eq!(steps_of(&two), steps);
    let last = "snapshot_0004";
    let undivided = snapshot_fields(&one.join(format!("{last}.vtu")));
    let split = snapshot_fields(&two.join(format!("{last}.pvtu")));
    let difference = largest_relative_difference(&undivided, &split);
    assert!(difference < 1e-12, "relative difference {difference:e}");

    // Stopped half-way and resumed on 2 ranks: the same bytes as the run without a break.
    assert_succeeded(
        &rockjet(
            2,
            &[
                "run",
                SCENE,
                "--out",
                &path(&resumed),
                "--stop-after-us",
                "8",
            ],
        )
        .output()
        .unwrap(),
    );
    // One rank cannot resume two ranks' set, and says how to.
    let refused = rockjet(0, &["run", SCENE, "--resume", &path(&resumed)])
        .output()
        .unwrap();
    assert_eq!(refused.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&refused.stderr).contains("mpirun -np 2"));
    assert_succeeded(
        &rockjet(2, &["run", SCENE, "--resume", &path(&resumed)])
            .output()
            .unwrap(),
    );
    for file in [
        "time_series.csv",
        "snapshot_0004_r0.vtu",
        "snapshot_0004_r1.vtu",
    ] {
        assert_eq!(
            std::fs::read(two.join(file)).unwrap(),
            std::fs::read(resumed.join(file)).unwrap(),
            "{file}"
        );
    }
    // Only the manifest's set is left.
    let pieces = std::fs::read_dir(&resumed)
        .unwrap()
        .filter(|e| {
            let name = e.as_ref().unwrap().file_name();
            let name = name.to_string_lossy();
            name.starts_with("checkpoint_") && name.ends_with(".bin")
        })
        .count();
    assert_eq!(pieces, 2);
    for d in [one, two, resumed] {
        let _ = std::fs::remove_dir_all(d);
    }
}

/// The pid of rank `rank` of the `rockjet run` writing into `out`, if it is running.
fn rank_pid(out: &Path, rank: usize) -> Option<u32> {
    let wanted = format!("OMPI_COMM_WORLD_RANK={rank}");
    std::fs::read_dir("/proc").ok()?.find_map(|entry| {
        let dir = entry.ok()?.path();
        let cmdline = std::fs::read(dir.join("cmdline")).ok()?;
        let cmdline = String::from_utf8_lossy(&cmdline);
        if !cmdline.contains(out.to_str()?) || cmdline.starts_with("mpirun") {
            return None;
        }
        let environ = std::fs::read(dir.join("environ")).ok()?;
        environ
            .split(|&b| b == 0)
            .any(|v| v == wanted.as_bytes())
            .then(|| dir.file_name()?.to_str()?.parse().ok())?
    })
}

#[test]
fn a_killed_rank_stops_the_run_and_leaves_the_last_checkpoint_set_whole() {
    let out = fresh_path("killed");
    let long_scene = out.with_extension("toml");
    let text = std::fs::read_to_string(SCENE)
        .unwrap()
        .replace("end_time_us = 16.0", "end_time_us = 4000.0");
    std::fs::write(&long_scene, text).unwrap();
    let (scene, dir) = (long_scene.to_str().unwrap(), out.to_str().unwrap());
    let child = rockjet(2, &["run", scene, "--out", dir])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Wait for the second checkpoint set (the first is at t = 0), then kill rank 1.
    let manifest = out.join("checkpoint.manifest");
    let started = std::time::Instant::now();
    let set_after_start =
        || std::fs::read_to_string(&manifest).is_ok_and(|m| !m.contains("generation 0\n"));
    while !set_after_start() {
        assert!(
            started.elapsed().as_secs() < 120,
            "no checkpoint set written"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let pid = rank_pid(&out, 1).expect("rank 1 is running");
    Command::new("kill")
        .args(["-9", &pid.to_string()])
        .status()
        .unwrap();
    let output = child.wait_with_output().unwrap();
    assert!(!output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("rank 1"), "{stderr}");
    // The manifest names a whole set, which resumes (and stops again at once with a new set).
    let text = std::fs::read_to_string(&manifest).unwrap();
    for piece in text.lines().filter_map(|l| l.strip_prefix("piece ")) {
        assert!(
            out.join(piece).exists(),
            "{piece} of the manifest is missing"
        );
    }
    let resumed = rockjet(2, &["run", scene, "--resume", dir, "--stop-after-us", "0"])
        .output()
        .unwrap();
    assert_succeeded(&resumed);
    let _ = std::fs::remove_dir_all(&out);
    let _ = std::fs::remove_file(&long_scene);
}
