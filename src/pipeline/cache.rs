//! The content-addressed store: lookup with verification, atomic publish, per-key locks, refs.

use super::key::{KeyRecord, hex_digest, output_digest};
use crate::error::{Error, IoContext, Result};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

/// Name of the manifest inside an entry.
pub const MANIFEST: &str = "manifest.json";

/// Tell the user (stderr) that a damaged entry, described by `what`, was discarded and recomputed.
pub fn warn_discarded(what: &str) {
    eprintln!("warning: discarded damaged cache entry and recomputed it: {what}");
}

/// An entry's manifest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// The entry's key.
    pub key: String,
    /// The record it is the hash of.
    pub record: KeyRecord,
    /// Output file → sha256.
    pub outputs: BTreeMap<String, String>,
    /// Digest over the outputs (what downstream keys include).
    pub output_digest: String,
    /// Wall time of the computation [s].
    pub wall_seconds: f64,
    /// gbm2d version that wrote it.
    pub tool_version: String,
    /// Git revision of the source, when known at build time.
    pub git_revision: Option<String>,
}

/// A stage's outputs: file name → bytes.
pub type Outputs = BTreeMap<String, Vec<u8>>;

/// The cache root.
#[derive(Debug, Clone)]
pub struct Cache {
    root: PathBuf,
}

/// A verified entry.
#[derive(Debug, Clone)]
pub struct Entry {
    /// Its directory.
    pub dir: PathBuf,
    /// Its manifest.
    pub manifest: Manifest,
}

impl Cache {
    /// A cache rooted at `root` (created on first write).
    pub fn new(root: impl Into<PathBuf>) -> Cache {
        Cache { root: root.into() }
    }

    /// The root directory.
    pub fn root(&self) -> &Path {
        &self.root
    }

    /// Directory of the entry for (stage, key).
    pub fn entry_dir(&self, stage: &str, key: &str) -> PathBuf {
        self.root.join(stage).join(&key[..2]).join(key)
    }

    /// Look up and verify an entry. `Ok(None)`: absent. `Err(CorruptEntry)`: present but damaged
    /// (the caller discards it with [`Cache::discard`] and recomputes).
    pub fn lookup(&self, stage: &str, key: &str) -> Result<Option<Entry>> {
        let dir = self.entry_dir(stage, key);
        if !dir.exists() {
            return Ok(None);
        }
        let corrupt = |why: String| Error::CorruptEntry {
            path: dir.clone(),
            why,
        };
        let text = fs::read(dir.join(MANIFEST))
            .map_err(|e| corrupt(format!("manifest unreadable: {e}")))?;
        let manifest: Manifest = serde_json::from_slice(&text)
            .map_err(|e| corrupt(format!("manifest malformed: {e}")))?;
        if manifest.key != key || manifest.record.key() != key {
            return Err(corrupt("manifest does not match its key".into()));
        }
        for (name, digest) in &manifest.outputs {
            let bytes = fs::read(dir.join(name))
                .map_err(|e| corrupt(format!("output {name} unreadable: {e}")))?;
            if &hex_digest(&bytes) != digest {
                return Err(corrupt(format!(
                    "output {name} does not match its sha256 (edited or truncated)"
                )));
            }
        }
        if output_digest(&manifest.outputs) != manifest.output_digest {
            return Err(corrupt("output digest does not match the outputs".into()));
        }
        Ok(Some(Entry { dir, manifest }))
    }

    /// [`Cache::lookup`], except that a damaged entry is discarded (so the caller recomputes it)
    /// and described in `damaged`.
    pub fn lookup_or_discard(
        &self,
        stage: &str,
        key: &str,
        damaged: &mut Option<String>,
    ) -> Result<Option<Entry>> {
        match self.lookup(stage, key) {
            Err(e @ Error::CorruptEntry { .. }) => {
                *damaged = Some(e.to_string());
                self.discard(stage, key)?;
                Ok(None)
            }
            found => found,
        }
    }

    /// Move a damaged entry out of the way (atomically: rename into tmp/, then delete).
    pub fn discard(&self, stage: &str, key: &str) -> Result<()> {
        let dir = self.entry_dir(stage, key);
        let tmp = self.tmp_dir()?.join(format!("discard-{key}-{}", unique()));
        fs::rename(&dir, &tmp).at(&dir)?;
        fs::remove_dir_all(&tmp).at(&tmp)
    }

    fn tmp_dir(&self) -> Result<PathBuf> {
        let t = self.root.join("tmp");
        fs::create_dir_all(&t).at(&t)?;
        Ok(t)
    }

    /// Publish outputs atomically. Returns the entry now in place (ours, or another writer's if it
    /// won the race).
    pub fn publish(
        &self,
        record: &KeyRecord,
        outputs: &Outputs,
        wall_seconds: f64,
    ) -> Result<Entry> {
        let key = record.key();
        let stage = &record.stage;
        let tmp = self.tmp_dir()?.join(format!("{stage}-{key}-{}", unique()));
        fs::create_dir_all(&tmp).at(&tmp)?;
        let mut digests = BTreeMap::new();
        for (name, bytes) in outputs {
            if name == MANIFEST
                || name.contains('/')
                || name.contains('\\')
                || name.starts_with('.')
            {
                return Err(Error::Output {
                    file: name.clone(),
                    what: "not a plain output file name".into(),
                });
            }
            write_synced(&tmp.join(name), bytes)?;
            digests.insert(name.clone(), hex_digest(bytes));
        }
        let manifest = Manifest {
            key: key.clone(),
            record: record.clone(),
            output_digest: output_digest(&digests),
            outputs: digests,
            wall_seconds,
            tool_version: env!("CARGO_PKG_VERSION").to_string(),
            git_revision: option_env!("GBM2D_GIT_REVISION").map(str::to_string),
        };
        let text = serde_json::to_vec_pretty(&manifest).expect("manifests serialize");
        write_synced(&tmp.join(MANIFEST), &text)?;
        let dest = self.entry_dir(stage, &key);
        let parent = dest.parent().expect("entry dirs have parents");
        fs::create_dir_all(parent).at(parent)?;
        match fs::rename(&tmp, &dest) {
            Ok(()) => Ok(Entry {
                dir: dest,
                manifest,
            }),
            Err(_) if dest.exists() => {
                // Another writer won the race: its entry is as good as ours (same key).
                fs::remove_dir_all(&tmp).at(&tmp)?;
                match self.lookup(stage, &key)? {
                    Some(e) => Ok(e),
                    None => Err(Error::CorruptEntry {
                        path: dest,
                        why: "vanished after publish".into(),
                    }),
                }
            }
            Err(e) => Err(Error::Io {
                path: dest,
                source: e,
            }),
        }
    }

    /// Take the per-key lock; while another process computes the same key, call `waiting` with
    /// the lock file's path once, then block.
    pub fn lock(&self, key: &str, waiting: impl FnOnce(&Path)) -> Result<fs::File> {
        let dir = self.root.join("locks");
        fs::create_dir_all(&dir).at(&dir)?;
        let path = dir.join(format!("{key}.lock"));
        let f = fs::OpenOptions::new()
            .create(true)
            .truncate(false)
            .write(true)
            .open(&path)
            .at(&path)?;
        match f.try_lock() {
            Ok(()) => {}
            Err(fs::TryLockError::WouldBlock) => {
                waiting(&path);
                f.lock().at(&path)?;
            }
            Err(fs::TryLockError::Error(e)) => return Err(e).at(&path),
        }
        Ok(f)
    }

    fn ref_path(&self, study: &str, stage: &str, instance: &str) -> PathBuf {
        self.root
            .join("refs")
            .join(study)
            .join(stage)
            .join(format!("{}.json", &hex_digest(instance.as_bytes())[..24]))
    }

    /// The last key record stored for this instance of this study.
    pub fn last_record(&self, study: &str, stage: &str, instance: &str) -> Option<KeyRecord> {
        let bytes = fs::read(self.ref_path(study, stage, instance)).ok()?;
        serde_json::from_slice(&bytes).ok()
    }

    /// Remember `record` as the last one of its instance (atomic replace).
    pub fn set_last_record(&self, study: &str, record: &KeyRecord) -> Result<()> {
        let path = self.ref_path(study, &record.stage, &record.instance);
        let bytes = serde_json::to_vec_pretty(record).expect("records serialize");
        if fs::read(&path).ok().as_deref() == Some(bytes.as_slice()) {
            return Ok(());
        }
        let parent = path.parent().expect("refs have parents");
        fs::create_dir_all(parent).at(parent)?;
        let tmp = self.tmp_dir()?.join(format!("ref-{}", unique()));
        fs::write(&tmp, &bytes).at(&tmp)?;
        fs::rename(&tmp, &path).at(&path)
    }

    /// Remove what interrupted writers left in `tmp/`: items whose name carries (by [`unique`]) the
    /// id of a process that no longer runs. Items of running processes stay, so a concurrent run is
    /// never disturbed; where liveness cannot be told (no `/proc`), nothing is removed. Returns
    /// the number removed.
    pub fn remove_orphans(&self) -> Result<usize> {
        let tmp = self.root.join("tmp");
        if !tmp.is_dir() {
            return Ok(0);
        }
        remove_dead_writers(&tmp, |_| true)
    }

    /// Remove the temporaries of writers that are gone (a running writer's stay), stale locks, and
    /// (when `keep` is given) every entry whose key is not in `keep`. Returns the number of entries
    /// and temporary items removed.
    pub fn gc(&self, keep: Option<&std::collections::BTreeSet<String>>) -> Result<(usize, usize)> {
        let mut tmp_removed = self.remove_orphans()?;
        let locks = self.root.join("locks");
        if locks.exists() {
            for e in fs::read_dir(&locks).at(&locks)? {
                let p = e.at(&locks)?.path();
                // A lock held by a running process stays; try_lock tells.
                if let Ok(f) = fs::OpenOptions::new().write(true).open(&p)
                    && f.try_lock().is_ok()
                {
                    fs::remove_file(&p).at(&p)?;
                    tmp_removed += 1;
                }
            }
        }
        let mut removed = 0;
        if let Some(keep) = keep
            && self.root.exists()
        {
            for stage in super::StageKind::ALL.iter().map(|s| s.name()) {
                let sdir = self.root.join(stage);
                if !sdir.exists() {
                    continue;
                }
                for shard in fs::read_dir(&sdir).at(&sdir)? {
                    let shard = shard.at(&sdir)?.path();
                    for entry in fs::read_dir(&shard).at(&shard)? {
                        let p = entry.at(&shard)?.path();
                        let key = p
                            .file_name()
                            .and_then(|s| s.to_str())
                            .unwrap_or_default()
                            .to_string();
                        if !keep.contains(&key) {
                            fs::remove_dir_all(&p).at(&p)?;
                            removed += 1;
                        }
                    }
                }
            }
        }
        Ok((removed, tmp_removed))
    }
}

fn write_synced(path: &Path, bytes: &[u8]) -> Result<()> {
    use std::io::Write;
    let mut f = fs::File::create(path).at(path)?;
    f.write_all(bytes).at(path)?;
    f.sync_all().at(path)
}

/// A name unique to this process and moment (for temporary directories and files only; never
/// hashed).
/// Remove the items of `dir` whose name passes `ours` and ends in a [`unique`] suffix (optionally
/// followed by `.tmp`) of a process that no longer runs; a live writer's stay. Returns how many
/// went. Nothing is removed where process ids cannot be checked (no `/proc`).
pub(super) fn remove_dead_writers(dir: &Path, ours: impl Fn(&str) -> bool) -> Result<usize> {
    if !Path::new("/proc/self").exists() {
        return Ok(0);
    }
    let mut removed = 0;
    for e in fs::read_dir(dir).at(dir)? {
        let p = e.at(dir)?.path();
        let name = p.file_name().and_then(|n| n.to_str()).unwrap_or_default();
        if !ours(name) {
            continue;
        }
        // unique() ends names with "-{pid}-{nanos}-{counter}".
        let stem = name.strip_suffix(".tmp").unwrap_or(name);
        let Some(pid) = stem.rsplit('-').nth(2).and_then(|s| s.parse::<u32>().ok()) else {
            continue;
        };
        if Path::new(&format!("/proc/{pid}")).exists() {
            continue;
        }
        match if p.is_dir() {
            fs::remove_dir_all(&p)
        } else {
            fs::remove_file(&p)
        } {
            Ok(()) => removed += 1,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(e).at(&p),
        }
    }
    Ok(removed)
}

/// Remove what writers that are gone left in an export folder (`figures/<study>/`,
/// `paper/<study>/`): hidden `.tmp` files only, never an output.
pub fn remove_dead_export_temporaries(dir: &Path) -> Result<usize> {
    if !dir.is_dir() {
        return Ok(0);
    }
    remove_dead_writers(dir, |n| n.starts_with('.') && n.ends_with(".tmp"))
}

pub(super) fn unique() -> String {
    use std::sync::atomic::{AtomicU64, Ordering};
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos())
        .unwrap_or(0);
    format!(
        "{}-{}-{}",
        std::process::id(),
        nanos,
        COUNTER.fetch_add(1, Ordering::Relaxed)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A held lock makes the next taker say what it waits for (once) before it blocks; a free
    /// lock is taken silently.
    #[test]
    fn a_taker_of_a_held_lock_is_told_what_it_waits_for() {
        let dir = tempfile::tempdir().unwrap();
        let cache = Cache::new(dir.path());
        let held = cache.lock("k", |_| panic!("a free lock waits")).unwrap();
        let mut told = Vec::new();
        let mut held = Some(held);
        // The callback runs before blocking: releasing the holder there lets the taker proceed.
        let _taken = cache
            .lock("k", |path| {
                told.push(path.to_path_buf());
                drop(held.take());
            })
            .unwrap();
        assert_eq!(told, [dir.path().join("locks/k.lock")]);
    }
}
