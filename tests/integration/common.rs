//! Helpers: a temporary project directory and a way to run the binary in it.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

pub const TINY: &str = include_str!("../data/tiny.toml");

/// A fresh temporary directory holding `tiny.toml`.
pub fn project() -> tempfile::TempDir {
    let d = tempfile::tempdir().expect("temp dir");
    std::fs::write(d.path().join("tiny.toml"), TINY).expect("write study");
    d
}

/// A pipeline cache in a fresh temporary directory, for running stage instances in process.
pub struct Scratch {
    /// Keeps the directory alive while the scratch lives.
    pub _dir: tempfile::TempDir,
    /// Quiet run options over it.
    pub opts: gbm2d::pipeline::Options,
    /// Its cache.
    pub cache: gbm2d::pipeline::cache::Cache,
}

/// An empty [`Scratch`].
pub fn scratch() -> Scratch {
    let dir = tempfile::tempdir().expect("temp dir");
    let opts = gbm2d::pipeline::Options {
        cache_dir: dir.path().join("cache"),
        out_root: dir.path().to_path_buf(),
        force: vec![],
        quiet: true,
        cost_limit_core_hours: None,
    };
    let cache = gbm2d::pipeline::cache::Cache::new(&opts.cache_dir);
    Scratch {
        _dir: dir,
        opts,
        cache,
    }
}

/// Run gbm2d with `args` in `dir`.
pub fn gbm2d(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gbm2d"))
        .current_dir(dir)
        .env_remove("GBM2D_CACHE")
        .args(args)
        .output()
        .expect("run gbm2d")
}

/// Run and require success; returns stdout.
pub fn ok(dir: &Path, args: &[&str]) -> String {
    let o = gbm2d(dir, args);
    assert!(
        o.status.success(),
        "gbm2d {args:?} failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Ids of instances computed by a run, from its non-quiet output.
pub fn computed(stdout: &str) -> Vec<String> {
    let mut v: Vec<String> = stdout
        .lines()
        .filter(|l| l.contains(": computed in"))
        .map(|l| l.split(": computed").next().unwrap_or_default().to_string())
        .collect();
    v.sort();
    v
}

/// Every file below `dir` with its bytes, sorted by path.
pub fn tree(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).expect("read dir") {
            let p = e.expect("entry").path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p.strip_prefix(dir).expect("prefix").to_path_buf();
                out.push((rel, std::fs::read(&p).expect("read")));
            }
        }
    }
    out.sort();
    out
}
