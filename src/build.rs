//! Records the git revision the binary is built from (`GBM2D_GIT_REVISION`, read by the cache's
//! manifests and the report's timings), `-dirty` appended when what the binary is built from
//! (the sources, the report template, the manifest and lock file) differs from that revision, or
//! nothing outside a git checkout.

use std::process::Command;

fn main() {
    let git = |args: &[&str]| {
        Command::new("git")
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    // A commit moves HEAD or the branch it names: rerun then.
    if let Some(dir) = git(&["rev-parse", "--git-dir"]) {
        for f in ["HEAD", "refs/heads", "packed-refs"] {
            println!("cargo:rerun-if-changed={dir}/{f}");
        }
    }
    // An edit can make the tree dirty: rerun then too (the crate recompiles anyway).
    const BUILT_FROM: [&str; 4] = ["src", "paper/report.md.j2", "Cargo.toml", "Cargo.lock"];
    for f in BUILT_FROM {
        println!("cargo:rerun-if-changed={f}");
    }
    if let Some(rev) = git(&["rev-parse", "--short=12", "HEAD"]) {
        let mut status = vec!["status", "--porcelain", "--untracked-files=no", "--"];
        status.extend(BUILT_FROM);
        let dirty = git(&status).is_some_and(|s| !s.is_empty());
        let suffix = if dirty { "-dirty" } else { "" };
        println!("cargo:rustc-env=GBM2D_GIT_REVISION={rev}{suffix}");
    }
}
