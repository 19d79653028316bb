//! One cycle of the engine and the contact-detection rebuild.

use super::{Contact, MIN_LEN, Solver, contact_set, grid, timestep};
use crate::contact::{
    Body, ContactLaw, Kinematics, Law, LawKind, Mode, clearly_apart, cross, kinematics,
    moments_about_centres, wall_kinematics,
};
use crate::error::{Error, Result};
use crate::geometry::Point;
use crate::record::BreakEvent;
use rayon::prelude::*;
use std::time::{Duration, Instant};

/// Contacts per block of the force loop (one bit each in the block's break mask).
const BLOCK: usize = 64;

/// Wall time per phase of the cycle.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PhaseTimes {
    /// Leapfrog update and damping.
    pub motion: Duration,
    /// Contact detection rebuilds.
    pub detection: Duration,
    /// Contact force–displacement.
    pub forces: Duration,
    /// Accumulation onto balls and ball–wall contacts.
    pub accumulation: Duration,
    /// Break events.
    pub events: Duration,
}

/// What one contact evaluation leaves for the accumulation.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct ContactOut {
    force: Point,
    m1: f64,
    m2: f64,
}

/// Bytes the force phase moves per contact and step, counted as STREAM counts a triad: the
/// contact read and its state written back, its output written, the two bodies' packed states
/// read. A lower bound on traffic (whole cache lines move, a body is shared by its contacts and
/// may be cached), for comparing the force phase's rate with the machine's memory bandwidth.
pub const FORCE_BYTES_PER_CONTACT: usize = 2 * std::mem::size_of::<Contact>()
    + std::mem::size_of::<ContactOut>()
    + 2 * std::mem::size_of::<crate::contact::Body>();

/// Which elements of a contact broke this step, and which of them in shear (bit e = element e);
/// written only for contacts that have a break, which keeps [`ContactOut`] at 32 bytes.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Broken {
    elements: u8,
    in_shear: u8,
}

#[derive(Debug, Clone, Default)]
pub(super) struct Workspace {
    out: Vec<ContactOut>,
    broken: Vec<Broken>,
    lists: contact_set::BallLists,
    ref_x: Vec<f64>,
    ref_y: Vec<f64>,
    wall_ref: Vec<Point>,
    /// Each ball's kinematic state packed contiguously, so a contact reads two cache lines instead
    /// of twelve scattered words; written by the motion pass.
    bodies: Vec<Body>,
}

/// How many contacts ahead of its use the force loop hints a contact's cache lines into L1, and how
/// many ahead the two bodies it reads (whose indices the first hint has brought in by then).
const PREFETCH_CONTACT: usize = 16;
const PREFETCH_BODIES: usize = 8;

/// A hint to bring the cache line holding `p` into L1. It changes no value (results keep their
/// bits) and never faults, so `p` may lie past the end of an allocation (hence `wrapping_add`
/// at the call sites). A no-op off x86-64.
#[inline(always)]
fn prefetch<T>(p: *const T) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: PREFETCHT0 (SSE, part of x86-64) reads no memory architecturally and never faults.
    unsafe {
        std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>(p.cast());
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = p;
}

#[inline]
fn body(b: &crate::model::Balls, i: usize) -> Body {
    Body {
        position: [b.x[i], b.y[i]],
        velocity: [b.vx[i], b.vy[i]],
        spin: b.spin[i],
        radius: b.radius[i],
    }
}

impl Solver {
    /// Advance one cycle.
    pub fn cycle(&mut self) -> Result<()> {
        let t0 = Instant::now();
        let moved = self.motion()?;
        let t1 = Instant::now();
        self.times.motion += t1 - t0;
        for w in &mut self.walls {
            for p in [&mut w.a, &mut w.b] {
                p[0] += w.velocity[0] * self.dt;
                p[1] += w.velocity[1] * self.dt;
            }
        }
        let wall_moved = self
            .walls
            .iter()
            .zip(&self.state.wall_ref)
            .map(|(w, r)| ((w.a[0] - r[0]).powi(2) + (w.a[1] - r[1]).powi(2)).sqrt())
            .fold(0.0, f64::max);
        if moved.sqrt() + wall_moved > 0.5 * self.settings.skin {
            self.rebuild();
        }
        let t2 = Instant::now();
        self.times.detection += t2 - t1;
        self.forces(self.dt);
        super::meter::add(self.balls.len() as u64);
        self.step += 1;
        self.time += self.dt;
        Ok(())
    }

    /// Run `n` cycles.
    pub fn run(&mut self, n: u64) -> Result<()> {
        for _ in 0..n {
            self.cycle()?;
        }
        Ok(())
    }

    /// Leapfrog update with local damping; returns the largest squared displacement since the last
    /// rebuild. Fails on a non-finite or runaway ball (the lowest such index, so the error is
    /// deterministic).
    fn motion(&mut self) -> Result<f64> {
        let dt = self.dt;
        let alpha = self.settings.damping;
        let vmax2 = self.settings.max_speed * self.settings.max_speed;
        let (rx, ry) = (&self.state.ref_x, &self.state.ref_y);
        self.state.bodies.resize(self.balls.len(), Body::default());
        let crate::model::Balls {
            x,
            y,
            vx,
            vy,
            rotation,
            spin,
            radius,
            mass,
            inertia,
            fx,
            fy,
            moment,
            ..
        } = &mut self.balls;
        let damp = |f: f64, v: f64| f - alpha * f.abs() * v.signum() * (v != 0.0) as u8 as f64;
        // Chunks of plain loops over equal-length slices: the compiler sees straight-line code it
        // can unroll, which a zip of a dozen element iterators hides from it.
        let worst = x
            .par_chunks_mut(MIN_LEN)
            .zip(y.par_chunks_mut(MIN_LEN))
            .zip(vx.par_chunks_mut(MIN_LEN).zip(vy.par_chunks_mut(MIN_LEN)))
            .zip(
                rotation
                    .par_chunks_mut(MIN_LEN)
                    .zip(spin.par_chunks_mut(MIN_LEN)),
            )
            .zip(self.state.bodies.par_chunks_mut(MIN_LEN))
            .enumerate()
            .map(|(c, ((((x, y), (vx, vy)), (rot, spin)), packed))| {
                let lo = c * MIN_LEN;
                let n = x.len();
                let hi = lo + n;
                let (fx, fy, moment) = (&fx[lo..hi], &fy[lo..hi], &moment[lo..hi]);
                let (mass, inertia, radius) = (&mass[lo..hi], &inertia[lo..hi], &radius[lo..hi]);
                let (rx, ry) = (&rx[lo..hi], &ry[lo..hi]);
                let (y, vx, vy, rot, spin, packed) = (
                    &mut y[..n],
                    &mut vx[..n],
                    &mut vy[..n],
                    &mut rot[..n],
                    &mut spin[..n],
                    &mut packed[..n],
                );
                let (mut bad, mut d2max) = (usize::MAX, 0.0f64);
                for k in 0..n {
                    let m = mass[k];
                    vx[k] += damp(fx[k], vx[k]) / m * dt;
                    vy[k] += damp(fy[k], vy[k]) / m * dt;
                    spin[k] += damp(moment[k], spin[k]) / inertia[k] * dt;
                    x[k] += vx[k] * dt;
                    y[k] += vy[k] * dt;
                    rot[k] += spin[k] * dt;
                    packed[k] = Body {
                        position: [x[k], y[k]],
                        velocity: [vx[k], vy[k]],
                        spin: spin[k],
                        radius: radius[k],
                    };
                    let v2 = vx[k] * vx[k] + vy[k] * vy[k];
                    let finite = x[k].is_finite() && y[k].is_finite() && spin[k].is_finite();
                    if (!finite || v2 > vmax2) && bad == usize::MAX {
                        bad = lo + k;
                    }
                    d2max = d2max.max((x[k] - rx[k]).powi(2) + (y[k] - ry[k]).powi(2));
                }
                (bad, d2max)
            })
            .reduce(|| (usize::MAX, 0.0), |a, c| (a.0.min(c.0), a.1.max(c.1)));
        if worst.0 != usize::MAX {
            return Err(self.unstable(worst.0));
        }
        Ok(worst.1)
    }

    /// The error for ball `i`, which left the finite numbers or exceeded the speed limit.
    fn unstable(&self, i: usize) -> Error {
        let b = &self.balls;
        Error::Unstable {
            step: self.step,
            ball: i,
            what: format!(
                "position ({:.3e}, {:.3e}) m, velocity ({:.3e}, {:.3e}) m/s (limit {:.1e} m/s)",
                b.x[i], b.y[i], b.vx[i], b.vy[i], self.settings.max_speed
            ),
        }
    }

    /// Contact detection: new candidate pairs, per-ball lists, wall candidates, timestep.
    pub fn rebuild(&mut self) {
        let skin = self.settings.skin;
        let candidates = grid::candidate_pairs(&self.balls, skin);
        let old = std::mem::take(&mut self.contacts);
        self.contacts = contact_set::merge(old, &candidates, &self.balls, &self.new_contacts);
        self.state.lists = contact_set::ball_lists(&self.contacts, self.balls.len());
        let old = std::mem::take(&mut self.wall_contacts);
        self.wall_contacts =
            contact_set::wall_candidates(old, &self.walls, &self.balls, skin, &self.new_contacts);
        self.state
            .out
            .resize(self.contacts.len(), ContactOut::default());
        self.state
            .broken
            .resize(self.contacts.len(), Broken::default());
        self.state.ref_x.clone_from(&self.balls.x);
        self.state.ref_y.clone_from(&self.balls.y);
        self.state.wall_ref = self.walls.iter().map(|w| w.a).collect();
        self.dt = self.settings.fixed_timestep.unwrap_or_else(|| {
            timestep::critical(
                &self.balls,
                &self.contacts,
                &self.state.lists,
                &self.wall_contacts,
                self.settings.timestep_safety,
            )
        });
        if !self.dt.is_finite() {
            // No contact at all: any step is stable; use the free-flight time over a tenth of R_min.
            self.dt = 1e-6;
        }
        self.rebuilds += 1;
    }

    /// Force–displacement for all contacts over an increment of `dt` [s] (0 = recompute forces from
    /// the current state without motion), then accumulate onto balls and walls.
    pub fn compute_forces(&mut self, dt: f64) {
        let b = &self.balls;
        self.state.bodies = (0..b.len()).map(|i| body(b, i)).collect();
        self.forces(dt);
    }

    /// [`Solver::compute_forces`] from the packed states the motion pass left.
    fn forces(&mut self, dt: f64) {
        let t0 = Instant::now();
        let bodies = &self.state.bodies;
        // Contacts go in blocks of 64: the frames of a whole block first (a short loop whose
        // square roots and divisions overlap), then the laws. Each block returns a mask of its
        // contacts with a break event; in block order (rayon's collect keeps it) they list the
        // break events in contact order without a scan over every contact.
        let masks: Vec<u64> = self
            .contacts
            .par_chunks_mut(BLOCK)
            .zip(self.state.out.par_chunks_mut(BLOCK))
            .zip(self.state.broken.par_chunks_mut(BLOCK))
            .with_min_len(MIN_LEN / BLOCK)
            .map_init(
                || [Kinematics::default(); BLOCK],
                |frames, ((contacts, out), broken)| {
                    let by_law = frame_block(contacts, out, frames, bodies, dt);
                    let mut hits = 0u64;
                    let mut finish = |k: usize, c: &Contact, r: crate::contact::Response| {
                        let (b1, b2) = (&bodies[c.i as usize], &bodies[c.j as usize]);
                        let point = frames[k].point;
                        let (m1, m2) = moments_about_centres(&r, point, b1.position, b2.position);
                        out[k] = ContactOut {
                            force: r.force,
                            m1,
                            m2,
                        };
                        if r.broken != 0 {
                            broken[k] = Broken {
                                elements: r.broken,
                                in_shear: r.broken_in_shear,
                            };
                            hits |= 1 << k;
                        }
                    };
                    for (law, mut mask) in by_law.into_iter().enumerate() {
                        while mask != 0 {
                            let k = mask.trailing_zeros() as usize;
                            mask &= mask - 1;
                            let c = &mut contacts[k];
                            let f = &frames[k];
                            let r = match (law, &mut c.law) {
                                (1, Law::FlatJoint(l)) => l.respond(f),
                                (2, Law::SmoothJoint(l)) => l.respond(f),
                                (_, l) => l.respond(f),
                            };
                            finish(k, c, r);
                        }
                    }
                    hits
                },
            )
            .collect();
        let hits: Vec<u32> = masks
            .iter()
            .enumerate()
            .flat_map(|(blk, &m)| {
                (0..BLOCK)
                    .filter(move |k| m & (1 << k) != 0)
                    .map(move |k| (blk * BLOCK + k) as u32)
            })
            .collect();
        let t1 = Instant::now();
        self.times.forces += t1 - t0;
        self.accumulate(dt);
        let t2 = Instant::now();
        self.times.accumulation += t2 - t1;
        if !hits.is_empty() {
            self.collect_events(&hits);
        }
        self.times.events += Instant::now() - t2;
    }

    fn accumulate(&mut self, dt: f64) {
        let out = &self.state.out;
        let lists = &self.state.lists;
        let b = &mut self.balls;
        b.fx.par_iter_mut()
            .zip(b.fy.par_iter_mut())
            .zip(b.moment.par_iter_mut())
            .enumerate()
            .with_min_len(MIN_LEN)
            .for_each(|(p, ((fx, fy), m))| {
                let (mut sx, mut sy, mut sm) = (0.0, 0.0, 0.0);
                for &e in lists.of(p) {
                    let o = &out[(e >> 1) as usize];
                    if e & 1 == 1 {
                        sx += o.force[0];
                        sy += o.force[1];
                        sm += o.m2;
                    } else {
                        sx -= o.force[0];
                        sy -= o.force[1];
                        sm += o.m1;
                    }
                }
                *fx = sx;
                *fy = sy;
                *m = sm;
            });
        for w in &mut self.walls {
            w.force = [0.0, 0.0];
        }
        for c in &mut self.wall_contacts {
            let i = c.ball as usize;
            let w = &mut self.walls[c.wall as usize];
            let bd = body(b, i);
            let k = wall_kinematics(&bd, w.a, w.b, w.velocity, dt);
            let r = c.law.respond(&k);
            let arm = [k.point[0] - bd.position[0], k.point[1] - bd.position[1]];
            b.fx[i] -= r.force[0];
            b.fy[i] -= r.force[1];
            b.moment[i] -= cross(arm, r.force);
            w.force[0] += r.force[0];
            w.force[1] += r.force[1];
            (c.force, c.point) = (r.force, k.point);
        }
    }

    /// Break events of the contacts `hits` (in contact order).
    fn collect_events(&mut self, hits: &[u32]) {
        for &idx in hits {
            let idx = idx as usize;
            let o = self.state.broken[idx];
            let c = &self.contacts[idx];
            let (i, j) = (c.i as usize, c.j as usize);
            let k = kinematics(&body(&self.balls, i), &body(&self.balls, j), 0.0);
            let minerals = [self.balls.mineral[i], self.balls.mineral[j]];
            let base = BreakEvent {
                step: self.step,
                time: self.time,
                ball1: c.i,
                ball2: c.j,
                law: c.law.kind(),
                mode: Mode::Tension,
                element: 0,
                position: k.point,
                direction: k.tangent,
                length: 0.0,
                joint_normal: [0.0, 0.0],
                minerals,
                flat_boundary: c.law.kind() == LawKind::FlatJoint
                    && self.balls.grain[i] != self.balls.grain[j],
            };
            for e in c.law.breaks(o.elements, o.in_shear) {
                self.breaks.push(BreakEvent {
                    mode: e.mode,
                    element: e.element,
                    position: [
                        k.point[0] + e.offset * k.tangent[0],
                        k.point[1] + e.offset * k.tangent[1],
                    ],
                    length: e.length,
                    joint_normal: e.joint_normal,
                    ..base
                });
            }
        }
    }

    /// Force on piece 2 of ball–ball contact `k` from the last force update [N/m].
    pub fn contact_force(&self, k: usize) -> Point {
        self.state.out[k].force
    }

    /// Moment on piece 2 of ball–ball contact `k` about its centre, lever arm included, from the
    /// last force update [N·m/m].
    pub fn contact_moment(&self, k: usize) -> f64 {
        self.state.out[k].m2
    }

    /// Mean unbalanced force over mean contact force (PFC's `ratio-average`).
    pub fn unbalanced_ratio(&self) -> f64 {
        let b = &self.balls;
        let unbalanced: f64 = (0..b.len())
            .map(|i| (b.fx[i].powi(2) + b.fy[i].powi(2)).sqrt())
            .sum();
        let (mut contact, mut n) = (0.0, 0usize);
        for o in &self.state.out {
            let f = (o.force[0].powi(2) + o.force[1].powi(2)).sqrt();
            if f > 0.0 {
                contact += f;
                n += 1;
            }
        }
        for c in &self.wall_contacts {
            let f = c.law.normal_force.abs();
            if f > 0.0 {
                contact += f;
                n += 1;
            }
        }
        if n == 0 || contact == 0.0 {
            return 0.0;
        }
        (unbalanced / b.len().max(1) as f64) / (contact / n as f64)
    }

    /// Strain energy in all contacts [J/m].
    pub fn strain_energy(&self) -> f64 {
        self.contacts
            .iter()
            .map(|c| c.law.strain_energy())
            .sum::<f64>()
            + self
                .wall_contacts
                .iter()
                .map(|c| c.law.strain_energy())
                .sum::<f64>()
    }

    /// Ball–ball contacts by law: flat joints, smooth joints, linear contacts whose balls touch,
    /// linear candidates whose balls are apart.
    pub fn contacts_by_law(&self) -> [usize; 4] {
        let mut n = [0; 4];
        for c in &self.contacts {
            let k = match c.law.kind() {
                LawKind::FlatJoint => 0,
                LawKind::SmoothJoint => 1,
                LawKind::Linear => {
                    let b = &self.balls;
                    let (i, j) = (c.i as usize, c.j as usize);
                    2 + clearly_apart(&body(b, i), &body(b, j)) as usize
                }
            };
            n[k] += 1;
        }
        n
    }

    /// Each ball's average stress from the forces of the last update, σ = (1/πR²) Σ_c (x_c − x) ⊗ f_c
    /// over its ball–ball and ball–wall contacts (x_c the contact point, f_c the force on the ball;
    /// contact moments carry no stress here), symmetrised, tension positive: [σ_xx, σ_yy, σ_xy]
    /// [Pa]. The balls' σ·πR² sum to the boundary's Σ x ⊗ t, so their area-weighted sum over the
    /// specimen's area is its mean stress.
    pub fn ball_stresses(&self) -> Vec<[f64; 3]> {
        let b = &self.balls;
        let mut s = vec![[0.0; 4]; b.len()];
        let mut add = |ball: usize, point: Point, f: Point| {
            let l = [point[0] - b.x[ball], point[1] - b.y[ball]];
            let t = &mut s[ball];
            t[0] += l[0] * f[0];
            t[1] += l[1] * f[1];
            t[2] += l[0] * f[1];
            t[3] += l[1] * f[0];
        };
        for (c, o) in self.contacts.iter().zip(&self.state.out) {
            if o.force == [0.0, 0.0] {
                continue;
            }
            let (i, j) = (c.i as usize, c.j as usize);
            let point = kinematics(&body(b, i), &body(b, j), 0.0).point;
            add(i, point, [-o.force[0], -o.force[1]]);
            add(j, point, o.force);
        }
        for c in &self.wall_contacts {
            add(c.ball as usize, c.point, [-c.force[0], -c.force[1]]);
        }
        s.iter()
            .zip(&b.radius)
            .map(|(t, r)| {
                let a = std::f64::consts::PI * r * r;
                [t[0] / a, t[1] / a, 0.5 * (t[2] + t[3]) / a]
            })
            .collect()
    }

    /// Number of intact bond elements by law (flat-joint elements, smooth joints).
    pub fn intact_bonds(&self) -> (u64, u64) {
        let (mut fj, mut sj) = (0, 0);
        for c in &self.contacts {
            let n = c.law.bonded_elements() as u64;
            match c.law.kind() {
                LawKind::FlatJoint => fj += n,
                LawKind::SmoothJoint => sj += n,
                LawKind::Linear => {}
            }
        }
        (fj, sj)
    }
}

/// The first pass over one block of the force loop: each contact's frame in `frames`, sorted
/// into one bit mask per law (linear, flat joint, smooth joint) so that the second pass runs each
/// law over its own contacts instead of branching on the law per contact. Most linear contacts
/// are detection candidates that do not touch: their response is known without the frame (a
/// zero force, whose moments add nothing), so they are answered here and left out of the masks.
#[inline(always)]
fn frame_block(
    contacts: &mut [Contact],
    out: &mut [ContactOut],
    frames: &mut [Kinematics; BLOCK],
    bodies: &[Body],
    dt: f64,
) -> [u64; 3] {
    let mut by_law = [0u64; 3];
    // The contact stream and the bodies it gathers miss the cache often enough that hints ahead
    // of use pay (README "Performance"). The hint for a contact past this block lands in the next
    // one, which this task usually takes next.
    let base = contacts.as_ptr();
    for k in 0..contacts.len() {
        let ahead = base.wrapping_add(k + PREFETCH_CONTACT).cast::<u8>();
        for line in (0..size_of::<Contact>()).step_by(64) {
            prefetch(ahead.wrapping_add(line));
        }
        if let Some(a) = contacts.get(k + PREFETCH_BODIES) {
            prefetch(bodies.as_ptr().wrapping_add(a.i as usize));
            prefetch(bodies.as_ptr().wrapping_add(a.j as usize));
        }
        let c = &mut contacts[k];
        let (b1, b2) = (&bodies[c.i as usize], &bodies[c.j as usize]);
        let law = match &mut c.law {
            Law::Linear(l) if clearly_apart(b1, b2) => {
                l.separate();
                out[k] = ContactOut::default();
                continue;
            }
            Law::Linear(_) => 0,
            Law::FlatJoint(_) => 1,
            Law::SmoothJoint(_) => 2,
        };
        frames[k] = kinematics(b1, b2, dt);
        by_law[law] |= 1 << k;
    }
    by_law
}
