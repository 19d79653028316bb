//! Key records, digests and the field-level explanation of a changed key.

use serde::{Deserialize, Serialize};
use serde_json::Value;
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;

/// Version of the key-record layout.
pub const FORMAT: u32 = 1;

/// The canonical record whose sha256 is an instance's key (see the module doc of `pipeline`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KeyRecord {
    /// Layout version.
    pub format: u32,
    /// Stage name.
    pub stage: String,
    /// Stage VERSION.
    pub stage_version: u32,
    /// Instance id.
    pub instance: String,
    /// Canonical parameters (sorted keys).
    pub params: Value,
    /// Upstream instance id → output digest.
    pub upstream: BTreeMap<String, String>,
    /// Crate versions that affect the numbers.
    pub environment: BTreeMap<String, String>,
}

impl KeyRecord {
    /// Canonical bytes: serde_json with sorted maps and shortest round-trip floats.
    pub fn canonical(&self) -> Vec<u8> {
        serde_json::to_vec(&serde_json::to_value(self).expect("records serialize"))
            .expect("values serialize")
    }

    /// sha256 of the canonical bytes, hex.
    pub fn key(&self) -> String {
        hex_digest(&self.canonical())
    }
}

/// sha256 of bytes as lowercase hex.
pub fn hex_digest(bytes: &[u8]) -> String {
    let d = Sha256::digest(bytes);
    let mut s = String::with_capacity(64);
    for b in d {
        s.push_str(&format!("{b:02x}"));
    }
    s
}

/// Digest of a set of outputs: sha256 over `name\0sha256\n` lines in name order.
pub fn output_digest(files: &BTreeMap<String, String>) -> String {
    let mut s = String::new();
    for (name, digest) in files {
        s.push_str(name);
        s.push('\0');
        s.push_str(digest);
        s.push('\n');
    }
    hex_digest(s.as_bytes())
}

/// Why `new` differs from `old`, as short field-level phrases.
pub fn explain(old: &KeyRecord, new: &KeyRecord) -> Vec<String> {
    let mut why = Vec::new();
    if old.format != new.format {
        why.push(format!("key format {}->{}", old.format, new.format));
    }
    if old.stage_version != new.stage_version {
        why.push(format!(
            "{} VERSION {}->{}",
            new.stage, old.stage_version, new.stage_version
        ));
    }
    diff_value("", &old.params, &new.params, &mut why);
    for (id, d) in &new.upstream {
        match old.upstream.get(id) {
            None => why.push(format!("new upstream {id}")),
            Some(o) if o != d => why.push(format!("upstream {id} changed")),
            _ => {}
        }
    }
    for id in old.upstream.keys() {
        if !new.upstream.contains_key(id) {
            why.push(format!("upstream {id} removed"));
        }
    }
    for (k, v) in &new.environment {
        if old.environment.get(k) != Some(v) {
            why.push(format!("environment {k} changed"));
        }
    }
    if why.is_empty() {
        why.push("key record differs".into());
    }
    why
}

fn short(v: &Value) -> String {
    let s = v.to_string();
    if s.len() > 60 {
        format!("{}…", &s[..57])
    } else {
        s
    }
}

fn diff_value(path: &str, old: &Value, new: &Value, out: &mut Vec<String>) {
    match (old, new) {
        (Value::Object(a), Value::Object(b)) => {
            for (k, vb) in b {
                let p = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                match a.get(k) {
                    Some(va) => diff_value(&p, va, vb, out),
                    None => out.push(format!("{p} added ({})", short(vb))),
                }
            }
            for k in a.keys() {
                if !b.contains_key(k) {
                    let p = if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    };
                    out.push(format!("{p} removed"));
                }
            }
        }
        (Value::Array(a), Value::Array(b))
            if a.iter().chain(b).all(|v| !v.is_object() && !v.is_array()) =>
        {
            let added: Vec<String> = b.iter().filter(|v| !a.contains(v)).map(short).collect();
            let removed: Vec<String> = a.iter().filter(|v| !b.contains(v)).map(short).collect();
            if !added.is_empty() {
                out.push(format!("{path} added {}", added.join(", ")));
            }
            if !removed.is_empty() {
                out.push(format!("{path} removed {}", removed.join(", ")));
            }
            if added.is_empty() && removed.is_empty() && a != b {
                out.push(format!("{path} reordered"));
            }
        }
        (Value::Array(a), Value::Array(b)) if a.len() == b.len() => {
            for (k, (va, vb)) in a.iter().zip(b).enumerate() {
                diff_value(&format!("{path}[{k}]"), va, vb, out);
            }
        }
        _ if old != new => out.push(format!("{path} {}->{}", short(old), short(new))),
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn rec(params: Value) -> KeyRecord {
        KeyRecord {
            format: FORMAT,
            stage: "fit".into(),
            stage_version: 1,
            instance: "fit".into(),
            params,
            upstream: BTreeMap::new(),
            environment: BTreeMap::new(),
        }
    }

    #[test]
    fn explanation_names_the_changed_field() {
        let a = rec(json!({"sweep": {"orientations_deg": [0.0, 30.0]}, "seed": 1}));
        let b = rec(json!({"sweep": {"orientations_deg": [0.0, 30.0, 75.0]}, "seed": 1}));
        assert_eq!(
            explain(&a, &b),
            vec!["sweep.orientations_deg added 75.0".to_string()]
        );
        let c = rec(json!({"sweep": {"orientations_deg": [0.0, 30.0]}, "seed": 2}));
        assert_eq!(explain(&a, &c), vec!["seed 1->2".to_string()]);
        assert_ne!(a.key(), b.key());
        assert_eq!(
            a.key(),
            rec(json!({"seed": 1, "sweep": {"orientations_deg": [0.0, 30.0]}})).key()
        );
    }
}
