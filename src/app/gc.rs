//! `gbm2d gc`: what interrupted writers left, and with `--keep` every unused entry.

use super::{Globals, Outcome};
use crate::config::Study;
use crate::error::Result;
use crate::pipeline::{self, Cache, Runner, Status};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// Remove dead writers' temporaries (cache and the export folders under `out_dir`) and stale
/// locks; with `keep` or `keep_quick`, every cache entry those studies do not use.
pub fn gc(g: &Globals, keep: &[PathBuf], keep_quick: bool, out_dir: &Path) -> Result<Outcome> {
    let cache = Cache::new(&g.cache_dir);
    let keep_set = if keep.is_empty() && !keep_quick {
        None
    } else {
        let mut studies = keep
            .iter()
            .map(|p| Study::load(p))
            .collect::<Result<Vec<_>>>()?;
        if keep_quick {
            studies.push(Study::quick());
        }
        let mut set = BTreeSet::new();
        for s in &studies {
            for (_, st) in Runner::new(s, &g.upstream_options()).resolve()?.statuses {
                if let Status::Hit { key } = st {
                    set.insert(key);
                }
            }
        }
        Some(set)
    };
    let (entries, mut tmp) = cache.gc(keep_set.as_ref())?;
    for folder in ["figures", "paper"] {
        let Ok(studies) = std::fs::read_dir(out_dir.join(folder)) else {
            continue;
        };
        for d in studies.flatten() {
            tmp += pipeline::cache::remove_dead_export_temporaries(&d.path())?;
        }
    }
    let mut out = Outcome::default();
    out.line(format!(
        "removed {entries} cache entries and {tmp} temporary files or stale locks"
    ));
    Ok(out)
}
