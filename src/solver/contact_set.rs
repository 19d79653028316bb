//! Contact-set maintenance: merging detected pairs into the persistent sorted contact list, the
//! fixed per-ball contact lists used for deterministic accumulation, and ball–wall candidates.
//! Each part runs in parallel and produces exactly what a serial pass in contact order would.

use super::grid::Candidates;
use super::{Contact, MIN_LEN, WallContact};
use crate::contact::assignment::NewContacts;
use crate::geometry::polygon::segment_distance;
use crate::model::{Balls, Wall};
use rayon::prelude::*;

/// One contact of the merged list: an old contact kept (its index) or a new candidate (i, j).
#[derive(Debug, Clone, Copy)]
enum Slot {
    Old(u32),
    New(u32, u32),
}

/// Merge candidate pairs (grouped by i, sorted) into `contacts` (sorted by (i, j)). Contacts whose
/// law [persists](crate::contact::Law::persists) are kept whatever the distance; the others (linear contacts, flat
/// joints with every element broken) are kept with their state while they are candidates and
/// deleted when they are not; a new candidate gets a fresh default contact. Tasks of `MIN_LEN`
/// balls plan their part of the list; the plans, concatenated in ball order, are then filled in.
pub fn merge(
    contacts: Vec<Contact>,
    candidates: &Candidates,
    balls: &Balls,
    new: &NewContacts,
) -> Vec<Contact> {
    let old = &contacts;
    let plans: Vec<Vec<Slot>> = (0..candidates.len().div_ceil(MIN_LEN))
        .into_par_iter()
        .map(|task| {
            let lo = (task * MIN_LEN) as u32;
            let hi = (candidates.len().min((task + 1) * MIN_LEN)) as u32;
            let mut k = old.partition_point(|c| c.i < lo);
            let mut plan = Vec::with_capacity(2 * MIN_LEN);
            for i in lo..hi {
                let mut js = candidates.of(i as usize).iter().copied().peekable();
                loop {
                    let next_old = old.get(k).filter(|c| c.i == i).map(|c| c.j);
                    match (next_old, js.peek().copied()) {
                        (None, None) => break,
                        (Some(oj), Some(nj)) if oj == nj => {
                            plan.push(Slot::Old(k as u32));
                            k += 1;
                            js.next();
                        }
                        (Some(oj), nj) if nj.is_none_or(|nj| oj < nj) => {
                            if old[k].law.persists() {
                                plan.push(Slot::Old(k as u32));
                            }
                            k += 1;
                        }
                        (_, Some(nj)) => {
                            plan.push(Slot::New(i, nj));
                            js.next();
                        }
                        (Some(_), None) => unreachable!("covered by the arm above"),
                    }
                }
            }
            plan
        })
        .collect();
    plans
        .concat()
        .into_par_iter()
        .with_min_len(MIN_LEN)
        .map(|slot| match slot {
            Slot::Old(k) => old[k as usize].clone(),
            Slot::New(i, j) => Contact {
                i,
                j,
                law: detected(new, balls, i as usize, j as usize),
            },
        })
        .collect()
}

/// The fresh contact of a detected pair i, j ([`NewContacts::ball_ball`]).
fn detected(new: &NewContacts, balls: &Balls, i: usize, j: usize) -> crate::contact::Law {
    let (r1, r2) = (balls.radius[i], balls.radius[j]);
    let gap = (balls.x[j] - balls.x[i]).hypot(balls.y[j] - balls.y[i]) - r1 - r2;
    let minerals = [balls.mineral[i] as usize, balls.mineral[j] as usize];
    new.ball_ball(minerals, [r1, r2], gap)
}

/// Per-ball contact lists in contact order: ball b's entries are `entries[start[b]..start[b + 1]]`,
/// each `contact index << 1 | (1 if the ball is piece 2)`.
#[derive(Debug, Clone, Default)]
pub struct BallLists {
    /// Start of each ball's entries (n + 1 values).
    pub start: Vec<u32>,
    /// The entries of every ball, grouped by ball.
    pub entries: Vec<u32>,
}

impl BallLists {
    /// The entries of ball `b`.
    #[inline]
    pub fn of(&self, b: usize) -> &[u32] {
        &self.entries[self.start[b] as usize..self.start[b + 1] as usize]
    }
}

/// The per-ball lists of `contacts` (sorted by (i, j)) over `n` balls. Contacts where ball b is
/// piece 1 are a contiguous run (sorted by i), and every contact where b is piece 2 has a lower
/// piece 1, so it comes before that run: a ball's list is its piece-2 contacts (a counting sort by
/// j) followed by its run, and the balls fill their own lists in parallel.
pub fn ball_lists(contacts: &[Contact], n: usize) -> BallLists {
    let pairs: Vec<[u32; 2]> = contacts
        .par_iter()
        .with_min_len(MIN_LEN)
        .map(|c| [c.i, c.j])
        .collect();
    let mut first = vec![0u32; n + 1];
    let mut second = vec![0u32; n + 1];
    for &[i, j] in &pairs {
        first[i as usize + 1] += 1;
        second[j as usize + 1] += 1;
    }
    for b in 0..n {
        first[b + 1] += first[b];
        second[b + 1] += second[b];
    }
    let mut fill = second.clone();
    let mut as_piece2 = vec![0u32; pairs.len()];
    for (k, &[_, j]) in pairs.iter().enumerate() {
        as_piece2[fill[j as usize] as usize] = k as u32;
        fill[j as usize] += 1;
    }
    let start: Vec<u32> = first.iter().zip(&second).map(|(a, b)| a + b).collect();
    let mut entries = vec![0u32; 2 * pairs.len()];
    // Disjoint slices of the entries, one per task of MIN_LEN balls.
    let mut tasks = Vec::with_capacity(n.div_ceil(MIN_LEN));
    let mut rest = entries.as_mut_slice();
    for lo in (0..n).step_by(MIN_LEN) {
        let hi = n.min(lo + MIN_LEN);
        let (mine, tail) = rest.split_at_mut((start[hi] - start[lo]) as usize);
        tasks.push((lo..hi, mine));
        rest = tail;
    }
    tasks.into_par_iter().for_each(|(balls, out)| {
        let mut at = 0;
        for b in balls {
            for &k in &as_piece2[second[b] as usize..second[b + 1] as usize] {
                out[at] = (k << 1) | 1;
                at += 1;
            }
            for k in first[b]..first[b + 1] {
                out[at] = k << 1;
                at += 1;
            }
        }
    });
    BallLists { start, entries }
}

/// Ball–wall candidates (surface distance below `skin`), merged with the existing contacts' state.
pub fn wall_candidates(
    old: Vec<WallContact>,
    walls: &[Wall],
    balls: &Balls,
    skin: f64,
    new: &NewContacts,
) -> Vec<WallContact> {
    let mut out = Vec::new();
    let mut old = old.into_iter().peekable();
    for (w, wall) in walls.iter().enumerate() {
        let near: Vec<u32> = (0..balls.len() as u32)
            .into_par_iter()
            .with_min_len(MIN_LEN)
            .filter(|&b| {
                let (d, _) = segment_distance(wall.a, wall.b, balls.position(b as usize));
                d - balls.radius[b as usize] < skin
            })
            .collect();
        for b in near {
            let key = (w as u32, b);
            while old.peek().is_some_and(|c| (c.wall, c.ball) < key) {
                old.next();
            }
            let law = match old.peek() {
                Some(c) if (c.wall, c.ball) == key => old.next().expect("peeked").law,
                _ => new.ball_wall(balls.radius[b as usize]),
            };
            out.push(WallContact {
                ball: b,
                wall: w as u32,
                law,
                force: [0.0, 0.0],
                point: [0.0, 0.0],
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::JointParams;
    use crate::contact::flat_joint::FlatJoint;
    use crate::contact::{Law, Linear};
    use crate::rng::{stream, uniform};
    use crate::solver::candidate_pairs;
    use crate::solver::grid::tests::random_balls;
    use std::collections::BTreeMap;

    /// Over several tasks of balls the merge keeps exactly what the rule keeps: every old contact
    /// whose law persists, every old contact still a candidate (with its state), a fresh contact
    /// for every new candidate, nothing else, sorted by (i, j).
    #[test]
    fn merge_keeps_persisting_and_candidate_contacts_and_adds_the_new_candidates() {
        let mut rng = stream(13, "test", "merge", 0);
        let n = 2 * MIN_LEN + 37;
        let (_, radii, balls) = random_balls("merge", n);
        let candidates = candidate_pairs(&balls, 2e-4);
        let new = NewContacts::linear(60e9, 1.5, 0.5);
        let params = JointParams {
            kn: 1e14,
            ks: 5e13,
            tensile: 1e7,
            cohesion: 1e8,
            tan_friction_angle: 0.2,
            friction: 0.5,
        };
        // Old contacts: half the candidates, marked by their state, and as many pairs that are not
        // candidates, half of them bonded flat joints (kept) and half linear contacts (dropped).
        let mut old = BTreeMap::new();
        for (i, js) in candidates.iter() {
            for &j in js {
                if uniform(&mut rng, 0.0, 1.0) < 0.5 {
                    let mut l = Linear::new(1.0, 1.0, 0.5);
                    l.normal_force = old.len() as f64 + 1.0;
                    old.insert((i as u32, j), Law::Linear(l));
                }
            }
        }
        let marked = old.len();
        while old.len() < 2 * marked {
            let a = uniform(&mut rng, 0.0, n as f64) as u32;
            let b = uniform(&mut rng, 0.0, n as f64) as u32;
            let (i, j) = (a.min(b), a.max(b));
            if i == j || candidates.of(i as usize).contains(&j) {
                continue;
            }
            let law = if old.len() % 2 == 0 {
                Law::FlatJoint(FlatJoint::bonded(
                    params,
                    radii[i as usize],
                    radii[j as usize],
                    4,
                ))
            } else {
                Law::Linear(Linear::new(1.0, 1.0, 0.5))
            };
            old.insert((i, j), law);
        }
        let mut expected: BTreeMap<(u32, u32), Law> = old
            .iter()
            .filter(|((i, j), law)| law.persists() || candidates.of(*i as usize).contains(j))
            .map(|(k, law)| (*k, law.clone()))
            .collect();
        for (i, js) in candidates.iter() {
            for &j in js {
                expected
                    .entry((i as u32, j))
                    .or_insert_with(|| detected(&new, &balls, i, j as usize));
            }
        }
        let as_contacts = |m: BTreeMap<(u32, u32), Law>| -> Vec<Contact> {
            m.into_iter()
                .map(|((i, j), law)| Contact { i, j, law })
                .collect()
        };
        let kept_flat = expected
            .values()
            .filter(|l| matches!(l, Law::FlatJoint(_)))
            .count();
        let merged = merge(as_contacts(old), &candidates, &balls, &new);
        assert_eq!(merged, as_contacts(expected));
        // Every case occurred: candidates kept with their state, flat joints kept, linear
        // non-candidates dropped, fresh candidates added.
        assert!(marked > n && kept_flat > 0 && kept_flat < marked);
        assert!(merged.len() > marked + kept_flat);
    }

    /// Every ball's list holds exactly its contacts, in contact order, each tagged with the ball's
    /// side — what one serial pass over the contacts gives — over several tasks of balls,
    /// including balls with no contact at all.
    #[test]
    fn ball_lists_are_each_balls_contacts_in_contact_order() {
        let mut rng = stream(11, "test", "ball_lists", 0);
        let n = 2 * MIN_LEN + 37;
        let mut contacts: Vec<Contact> = (0..4 * n)
            .map(|_| {
                let a = uniform(&mut rng, 0.0, n as f64) as u32;
                let b = uniform(&mut rng, 0.0, n as f64) as u32;
                (a.min(b), a.max(b))
            })
            // Ball 5 is left without contacts.
            .filter(|&(i, j)| i != j && i != 5 && j != 5)
            .map(|(i, j)| Contact {
                i,
                j,
                law: Law::Linear(Linear::new(1.0, 1.0, 0.5)),
            })
            .collect();
        contacts.sort_by_key(|c| (c.i, c.j));
        contacts.dedup_by_key(|c| (c.i, c.j));
        let lists = ball_lists(&contacts, n);
        let mut serial = vec![Vec::new(); n];
        for (k, c) in contacts.iter().enumerate() {
            let k = k as u32;
            serial[c.i as usize].push(k << 1);
            serial[c.j as usize].push((k << 1) | 1);
        }
        for (b, expected) in serial.iter().enumerate() {
            assert_eq!(lists.of(b), expected.as_slice(), "ball {b}");
        }
        assert!(serial[5].is_empty() && contacts.len() > 3 * n);
    }
}
