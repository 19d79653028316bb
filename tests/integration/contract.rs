//! The cache-key contract, tested the way a stale result would show: for every leaf field of the
//! small test study (and every field of the quick study the test study lacks), one edit to another
//! valid value, a cold run of the edited study, and for every stage instance: if its output bytes
//! differ from the unedited study's, its key must differ too (otherwise a warm cache would serve
//! the old bytes). Slow (one cold run of the test study per field), so `#[ignore]`d; `.ci/run`
//! runs it.

use super::common::{TINY, scratch};
use gbm2d::config::Study;
use gbm2d::pipeline::{Plan, Status};
use std::collections::BTreeMap;
use toml::Value;

const QUICK: &str = include_str!("../../pipeline/quick.toml");

/// One edit for each key of the schema that neither test study sets (so it keeps its default in
/// both), merged into the test study; keys that are only valid together are set together. A key
/// added to the schema that is in neither study nor here fails
/// `every_study_key_is_edited_by_the_contract`, so no field goes silently unchecked.
const UNSET_KEY_EDITS: &[&str] = &[
    "default_contact.model = \"flat_joint\"",
    "grain_boundary.kinematics = \"flat\"",
    "grain_boundary.kratio = 1.0",
    "loading.fast_phase = { velocity_factor = 4.0, until_crack_fraction = 0.01 }",
    "particles.far_pairs = \"slit\"\nparticles.bonding_gap_ratio = 0.05",
];

/// A leaf's path without array indices (`minerals[2].fj_emod_gpa` → `minerals.fj_emod_gpa`), as
/// [`gbm2d::config::study_keys`] names keys.
fn generic(p: &str) -> String {
    p.split('[')
        .map(|s| s.split_once(']').map_or(s, |x| x.1))
        .collect()
}

/// `doc` with the tables and values of `fragment` merged in.
fn merged(doc: &Value, fragment: &Value) -> Value {
    let mut d = doc.clone();
    let mut fields = Vec::new();
    leaves(fragment, "", &mut fields);
    for (path, v) in fields {
        *at(&mut d, &path) = v;
    }
    d
}

/// Every study key is set by the test study, by the quick study, or by one of
/// [`UNSET_KEY_EDITS`]: the list of fields the contract edits comes from the schema, not from
/// what the two studies happen to hold.
#[test]
fn every_study_key_is_edited_by_the_contract() {
    let mut set = Vec::new();
    for doc in [TINY, QUICK]
        .into_iter()
        .chain(UNSET_KEY_EDITS.iter().copied())
    {
        leaves(&toml::from_str(doc).unwrap(), "", &mut set);
    }
    let set: Vec<String> = set.iter().map(|(p, _)| generic(p)).collect();
    let unset: Vec<String> = gbm2d::config::study_keys()
        .into_iter()
        .filter(|k| !set.contains(k))
        .collect();
    assert!(
        unset.is_empty(),
        "study keys no contract edit touches (add one to UNSET_KEY_EDITS): {unset:?}"
    );
    // Each edit is a valid study that differs from the test study.
    let tiny: Value = toml::from_str(TINY).unwrap();
    let base = Study::parse(TINY, "tiny.toml").unwrap();
    for e in UNSET_KEY_EDITS {
        let d = merged(&tiny, &toml::from_str(e).unwrap());
        let s = Study::parse(&toml::to_string(&d).unwrap(), "tiny.toml")
            .unwrap_or_else(|err| panic!("{e:?} is not a valid edit: {err}"));
        assert!(s != base, "{e:?} changes nothing");
    }
}

/// Every leaf of a TOML document: (path such as `minerals[2].fj_emod_gpa`, value). An empty array
/// counts as one leaf (it can be given an element); a non-empty array's elements are leaves.
fn leaves(v: &Value, path: &str, out: &mut Vec<(String, Value)>) {
    match v {
        Value::Table(t) => {
            for (k, x) in t {
                let p = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                leaves(x, &p, out);
            }
        }
        Value::Array(a) if !a.is_empty() => {
            for (i, x) in a.iter().enumerate() {
                leaves(x, &format!("{path}[{i}]"), out);
            }
        }
        _ => out.push((path.to_string(), v.clone())),
    }
}

/// The value at `path`, created (as a table entry) when missing.
fn at<'a>(v: &'a mut Value, path: &str) -> &'a mut Value {
    let mut cur = v;
    let parts: Vec<&str> = path.split('.').collect();
    for (n, part) in parts.iter().enumerate() {
        let (key, index) = match part.split_once('[') {
            Some((k, i)) => (k, Some(i.trim_end_matches(']').parse::<usize>().unwrap())),
            None => (*part, None),
        };
        // A missing table on the way is created; a missing leaf is a placeholder to overwrite.
        let missing = if n + 1 < parts.len() {
            Value::Table(Default::default())
        } else {
            Value::Integer(0)
        };
        cur = cur.as_table_mut().unwrap().entry(key).or_insert(missing);
        if let Some(i) = index {
            cur = &mut cur.as_array_mut().unwrap()[i];
        }
    }
    cur
}

/// Candidate new values for a leaf, most natural first.
fn candidates(v: &Value) -> Vec<Value> {
    match v {
        Value::Float(x) => [x * 1.1, x * 0.9, x + 1.0, x + 0.05]
            .into_iter()
            .filter(|y| y != x)
            .map(Value::Float)
            .collect(),
        Value::Integer(n) => vec![Value::Integer(n + 1), Value::Integer(n - 1)],
        Value::Boolean(b) => vec![Value::Boolean(!b)],
        Value::String(s) => vec![Value::String(format!("{s}x"))],
        Value::Array(_) => vec![Value::Array(vec![Value::String("T1".into())])],
        // A whole table is an edit of its own (see UNSET_KEY_EDITS).
        Value::Table(_) => Vec::new(),
        other => panic!("no edit for {other:?}"),
    }
}

/// The valid edited studies for one field, most natural first: `value` itself when the test study
/// lacks the field (a quick-study value), then [`candidates`]. An area fraction moves 0.01 to the
/// next mineral (fractions must sum to 1); a gapped fraction comes with an initial gap (a gapped
/// joint starts open).
fn edits(doc: &Value, path: &str, value: &Value, added: bool) -> Vec<Study> {
    let mut tries = Vec::new();
    if added {
        let mut d = doc.clone();
        *at(&mut d, path) = value.clone();
        tries.push(d);
    }
    if let (Some(rest), Value::Float(x)) = (path.strip_prefix("minerals["), value)
        && rest.ends_with("].area_fraction")
    {
        let k: usize = rest.split(']').next().unwrap().parse().unwrap();
        let n = doc["minerals"].as_array().unwrap().len();
        let mut d = doc.clone();
        *at(&mut d, path) = Value::Float(x + 0.01);
        let other = format!("minerals[{}].area_fraction", (k + 1) % n);
        let y = at(&mut d, &other).as_float().unwrap();
        *at(&mut d, &other) = Value::Float(y - 0.01);
        tries.push(d);
    }
    for c in candidates(value) {
        let mut d = doc.clone();
        *at(&mut d, path) = c;
        if let Some(m) = path.strip_suffix(".fj_gapped_fraction") {
            let gap = at(&mut d, &format!("{m}.fj_initial_gap_ratio"));
            if gap.as_float().is_none_or(|g| g <= 0.0) {
                *gap = Value::Float(0.05);
            }
        }
        tries.push(d);
    }
    let base = Study::parse(&toml::to_string(doc).unwrap(), "tiny.toml").unwrap();
    tries
        .into_iter()
        .filter_map(|d| Study::parse(&toml::to_string(&d).unwrap(), "tiny.toml").ok())
        .filter(|s| *s != base)
        .collect()
}

/// Cold run of a study: instance id → (key, output digest); `None` if the run fails (an edit can
/// be valid and still unbuildable, e.g. a packing that cannot reach its porosity).
fn cold(study: &Study) -> Option<BTreeMap<String, (String, String)>> {
    let s = scratch();
    let report = gbm2d::pipeline::Runner::new(study, &s.opts).run().ok()?;
    let plan = Plan::new(study);
    Some(
        report
            .instances
            .into_iter()
            .map(|(id, status)| {
                let Status::Computed { key, .. } = status else {
                    panic!("{id} not computed in a cold run: {status:?}")
                };
                let stage = plan.instances[plan.find(&id).unwrap()].stage.name();
                let entry = s.cache.lookup(stage, &key).unwrap().unwrap();
                (id, (key, entry.manifest.output_digest))
            })
            .collect(),
    )
}

#[test]
#[ignore = "one cold run of the test study per field (~15 min); .ci/run runs it"]
fn every_field_edit_that_changes_an_instances_outputs_changes_its_key() {
    let tiny: Value = toml::from_str(TINY).unwrap();
    let quick: Value = toml::from_str(QUICK).unwrap();
    let mut fields = Vec::new();
    leaves(&tiny, "", &mut fields);
    // Fields the quick study sets and the test study leaves at their defaults.
    let mut quick_fields = Vec::new();
    leaves(&quick, "", &mut quick_fields);
    let have: Vec<String> = fields.iter().map(|(p, _)| generic(p)).collect();
    let mut extra: Vec<(String, Value)> = Vec::new();
    for (p, v) in quick_fields {
        let g = generic(&p);
        if !have.contains(&g) && !extra.iter().any(|(q, _)| generic(q) == g) {
            extra.push((p, v));
        }
    }
    fields.extend(extra.iter().cloned());

    let base = cold(&Study::parse(TINY, "tiny.toml").unwrap()).unwrap();
    let mut uncovered = Vec::new();
    let mut stale = Vec::new();
    let mut covered = Vec::new();
    let unset_edits = UNSET_KEY_EDITS.iter().map(|e| {
        let d = merged(&tiny, &toml::from_str(e).unwrap());
        let study = Study::parse(&toml::to_string(&d).unwrap(), "tiny.toml").unwrap();
        (e.replace('\n', "; "), vec![study])
    });
    let field_edits = fields.iter().map(|(path, value)| {
        let added = extra.iter().any(|(p, _)| p == path);
        (path.clone(), edits(&tiny, path, value, added))
    });
    for (path, tries) in field_edits.chain(unset_edits) {
        let Some(after) = tries.iter().find_map(cold) else {
            uncovered.push(path.clone());
            continue;
        };
        let mut changed = 0;
        for (id, (key, digest)) in &after {
            if let Some((k0, d0)) = base.get(id)
                && d0 != digest
            {
                changed += 1;
                if k0 == key {
                    stale.push(format!("{path}: {id} has new outputs under its old key"));
                }
            }
        }
        covered.push(format!("{path} ({changed} instances with new outputs)"));
    }
    eprintln!(
        "contract: {} fields covered, {} added from the quick study:\n  {}",
        covered.len(),
        extra.len(),
        covered.join("\n  ")
    );
    assert!(stale.is_empty(), "stale results:\n{}", stale.join("\n"));
    assert!(
        uncovered.is_empty(),
        "no valid one-field edit: {uncovered:?}"
    );
    assert!(covered.len() >= 90, "only {} fields", covered.len());
}
