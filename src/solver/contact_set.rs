//! Contact-set maintenance: merging detected pairs into the persistent sorted contact list, the
//! fixed per-ball contact lists used for deterministic accumulation, and ball–wall candidates.

use super::grid::Candidates;
use super::{Contact, NewContacts, WallContact};
use crate::contact::Law;
use crate::geometry::polygon::segment_distance;
use crate::model::{Balls, Wall};

/// Merge candidate pairs (grouped by i, sorted) into `contacts` (sorted by (i, j)). Contacts whose
/// law [persists](Law::persists) are kept whatever the distance; the others (linear contacts, flat
/// joints with every element broken) are kept with their state while they are candidates and
/// deleted when they are not; a new candidate gets a fresh default contact.
pub fn merge(
    contacts: Vec<Contact>,
    candidates: &Candidates,
    balls: &Balls,
    new: &NewContacts,
) -> Vec<Contact> {
    let mut out = Vec::with_capacity(candidates.pairs().max(contacts.len()));
    let mut old = contacts.into_iter().peekable();
    for (i, js) in candidates.iter() {
        let i = i as u32;
        let mut js = js.iter().copied().peekable();
        loop {
            let next_old = old.peek().filter(|c| c.i == i).map(|c| c.j);
            let next_new = js.peek().copied();
            match (next_old, next_new) {
                (None, None) => break,
                (Some(oj), Some(nj)) if oj == nj => {
                    out.push(old.next().expect("peeked"));
                    js.next();
                }
                (Some(oj), nj) if nj.is_none_or(|nj| oj < nj) => {
                    let c = old.next().expect("peeked");
                    if c.law.persists() {
                        out.push(c);
                    }
                }
                (_, Some(nj)) => {
                    js.next();
                    let law = new.ball_ball(balls, i as usize, nj as usize);
                    out.push(Contact {
                        i,
                        j: nj,
                        law: Law::Linear(law),
                    });
                }
                (Some(_), None) => unreachable!("covered by the arm above"),
            }
        }
        // Old contacts of balls with no candidates at all.
        while let Some(c) = old.peek() {
            if c.i != i {
                break;
            }
            let c = old.next().expect("peeked");
            if c.law.persists() {
                out.push(c);
            }
        }
    }
    out
}

/// Per-ball contact lists in contact order: entry = contact index << 1 | (1 if the ball is piece 2).
pub fn ball_lists(contacts: &[Contact], n: usize) -> (Vec<u32>, Vec<u32>) {
    let mut start = vec![0u32; n + 1];
    for c in contacts {
        start[c.i as usize + 1] += 1;
        start[c.j as usize + 1] += 1;
    }
    for k in 0..n {
        start[k + 1] += start[k];
    }
    let mut fill = start.clone();
    let mut entries = vec![0u32; start[n] as usize];
    for (k, c) in contacts.iter().enumerate() {
        let k = k as u32;
        entries[fill[c.i as usize] as usize] = k << 1;
        fill[c.i as usize] += 1;
        entries[fill[c.j as usize] as usize] = (k << 1) | 1;
        fill[c.j as usize] += 1;
    }
    (start, entries)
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
        for b in 0..balls.len() {
            let (d, _) = segment_distance(wall.a, wall.b, balls.position(b));
            if d - balls.radius[b] >= skin {
                continue;
            }
            let key = (w as u32, b as u32);
            while old.peek().is_some_and(|c| (c.wall, c.ball) < key) {
                old.next();
            }
            let law = match old.peek() {
                Some(c) if (c.wall, c.ball) == key => old.next().expect("peeked").law,
                _ => new.ball_wall(balls, b),
            };
            out.push(WallContact {
                ball: b as u32,
                wall: w as u32,
                law,
            });
        }
    }
    out
}
