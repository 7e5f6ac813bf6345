//! gbpm is a library one can depend on without its command line: a crate outside the
//! repository that depends on it with `default-features = false` builds (its dependency tree
//! holds none of clap, indicatif, plotters, dejavu) and runs `examples/sphere_on_plane.rs` as
//! its `main`, which prints the static overlap it reaches.
//!
//! The consumer is built in debug under the target directory's scratch space
//! (`CARGO_TARGET_TMPDIR`), so a second run rebuilds only what changed; it resolves offline,
//! from the repository's `Cargo.lock` and the registry cache the repository's build filled.
//! It is built without debug information, which nothing here reads: on a fresh clone this
//! build of gbpm's whole dependency tree is the longest test of the suite (docs/tests.md).

use std::path::Path;
use std::process::Command;

fn cargo() -> Command {
    Command::new(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()))
}

#[test]
fn a_crate_outside_the_repository_builds_the_core_alone_and_runs_an_example() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir().unwrap();
    let root = dir.path();
    std::fs::create_dir(root.join("src")).unwrap();
    std::fs::write(
        root.join("Cargo.toml"),
        format!(
            "[package]\nname = \"gbpm-consumer\"\nversion = \"0.0.0\"\nedition = \"2024\"\n\
             publish = false\n\n[dependencies]\ngbpm = {{ path = {:?}, default-features = false }}\n\n\
             [workspace]\n",
            repo.display().to_string()
        ),
    )
    .unwrap();
    std::fs::copy(repo.join("Cargo.lock"), root.join("Cargo.lock")).unwrap();
    std::fs::copy(
        repo.join("examples/sphere_on_plane.rs"),
        root.join("src/main.rs"),
    )
    .unwrap();
    let target = Path::new(env!("CARGO_TARGET_TMPDIR")).join("consumer");
    let run = |args: &[&str]| {
        let out = cargo()
            .args(args)
            .args(["--offline", "--manifest-path"])
            .arg(root.join("Cargo.toml"))
            .env("CARGO_TARGET_DIR", &target)
            .env("CARGO_PROFILE_DEV_DEBUG", "0")
            .env_remove("RUSTFLAGS")
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr).to_string();
        assert!(out.status.success(), "cargo {args:?}: {stderr}");
        String::from_utf8(out.stdout).unwrap()
    };
    let tree = run(&["tree", "--edges", "normal", "--prefix", "none"]);
    assert!(tree.contains("gbpm v"), "{tree}");
    for dep in ["clap", "indicatif", "plotters", "dejavu"] {
        assert!(
            !tree.lines().any(|l| l.starts_with(&format!("{dep} v"))),
            "{dep} is built without the cli feature:\n{tree}"
        );
    }
    let stdout = run(&["run", "--quiet"]);
    assert!(stdout.contains("at rest after"), "{stdout}");
}
