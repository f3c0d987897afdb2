//! The release build and the test build resolve every shared dependency with the same features,
//! so `cargo test --release` after `cargo build --release` (the README's two commands) compiles
//! no dependency a second time. A dev-dependency that turns on a feature of a shared crate (as
//! criterion's ciborium does for serde's `alloc`) breaks this; the workspace manifest pins such
//! features on the normal side.

use std::collections::{BTreeMap, BTreeSet};
use std::process::Command;

/// `package version → feature sets` as `cargo tree` resolves them for the given packages
/// (`--workspace`, or none for the default members `cargo run` builds) and edge kinds (a
/// package built both as a build-dependency and as a normal one may have two).
fn resolved_features(packages: &[&str], edges: &str) -> BTreeMap<String, BTreeSet<String>> {
    let out = Command::new(env!("CARGO"))
        .arg("tree")
        .args(packages)
        .args(["--offline", "--locked", "--prefix", "none"])
        .args(["-e", edges, "-f", "{p}|{f}"])
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .output()
        .expect("cargo tree runs");
    assert!(
        out.status.success(),
        "cargo tree -e {edges} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut resolved = BTreeMap::<String, BTreeSet<String>>::new();
    for line in String::from_utf8(out.stdout).expect("utf-8").lines() {
        let Some((package, features)) = line.split_once('|') else {
            continue;
        };
        // Drop "(*)" (repeated) and "(proc-macro)" markers; keep "name vX.Y.Z".
        let package = package.split(" (").next().unwrap_or("").trim().to_string();
        let features = features.trim_end_matches(" (*)").trim().to_string();
        resolved.entry(package).or_default().insert(features);
    }
    resolved
}

#[test]
fn test_build_reuses_the_release_builds_dependencies() {
    // `cargo run --release -- demo` builds the default members; the test command builds every
    // member but the Python extension (which maturin builds: pyo3's macros turn on syn features
    // of their own) with its dev-dependencies.
    let normal = resolved_features(&[], "normal,build");
    let with_dev = resolved_features(
        &["--workspace", "--exclude", "conav-py"],
        "normal,build,dev",
    );
    assert!(
        normal.len() > 50,
        "only {} packages resolved: cargo tree's output format changed?",
        normal.len()
    );
    let differing: Vec<String> = normal
        .iter()
        .filter_map(|(package, features)| match with_dev.get(package) {
            Some(dev) if dev != features => Some(format!(
                "{package}: {features:?} vs {dev:?} with dev-dependencies"
            )),
            _ => None,
        })
        .collect();
    assert!(
        differing.is_empty(),
        "the test build compiles these dependencies again with other features (pin the \
         features in the workspace manifest):\n{}",
        differing.join("\n")
    );
}
