//! Integration stage: the half kicks and the drift of velocity Verlet (seed eqs 3.1-3.2,
//! LIGGGHTS' `fix nve/sphere`), the reflect and destroy boundaries applied in the drift,
//! and the gather of the per-particle force totals that precedes the second half kick
//! (fused with the next step's first half kick and drift inside a run).

use super::CHUNK;
use crate::dem::domain::Boundary;
use crate::dem::domain::Domain;
use crate::dem::neighbor::NeighborList;
use crate::dem::parameters::DampingVelocity;
use crate::dem::state::{DemSystem, DriftFlags, PairOutput};
use crate::dem::vec3::{add_assign, sub_assign};
use rayon::prelude::*;

/// The mutable motion state of one particle in the first half kick and drift.
struct ParticleMotion<'a> {
    x: &'a mut [f64; 3],
    v: &'a mut [f64; 3],
    w: &'a mut [f64; 3],
    predicted_v: &'a mut [f64; 3],
    predicted_w: &'a mut [f64; 3],
    previous_f: &'a mut [f64; 3],
    previous_t: &'a mut [f64; 3],
}

/// Constants of the first half kick and drift of one step.
#[derive(Clone, Copy)]
struct DriftContext {
    dt: f64,
    half: f64,
    predict: bool,
    /// Whether any axis reflects or destroys (otherwise the boundary test is skipped).
    bounded: bool,
    domain: Domain,
}

impl DriftContext {
    /// v += dt/2 F/m, w += dt/2 T/I, x += dt v (velocity Verlet, seed eqs 3.1-3.2);
    /// reflect; in predicted mode also v_pred = v(n+1/2) + dt/2 a(n+1) with a(n+1)
    /// extrapolated linearly from a(n) and a(n-1). `body` is (fixed, (dt/2)/m, (dt/2)/I).
    /// Adds to `flags`: left through a destroy boundary, a non-finite speed, and the speed
    /// of the drift.
    #[inline(always)]
    fn kick_and_drift(
        &self,
        body: (bool, f64, f64),
        f: &[f64; 3],
        t: &[f64; 3],
        s: ParticleMotion,
        flags: &mut DriftFlags,
    ) {
        let (fixed, a, b) = body;
        if !fixed {
            for d in 0..3 {
                s.v[d] += a * f[d];
                s.w[d] += b * t[d];
            }
            if self.predict {
                for d in 0..3 {
                    s.predicted_v[d] = s.v[d] + a * (2.0 * f[d] - s.previous_f[d]);
                    s.predicted_w[d] = s.w[d] + b * (2.0 * t[d] - s.previous_t[d]);
                }
                *s.previous_f = *f;
                *s.previous_t = *t;
            }
        } else if self.predict {
            *s.predicted_v = *s.v;
            *s.predicted_w = *s.w;
        }
        let mut gone = false;
        for d in 0..3 {
            s.x[d] += self.dt * s.v[d];
        }
        let mut speed_sq = s.v[0] * s.v[0] + s.v[1] * s.v[1] + s.v[2] * s.v[2];
        if self.predict {
            let pv = &s.predicted_v;
            speed_sq = speed_sq.max(pv[0] * pv[0] + pv[1] * pv[1] + pv[2] * pv[2]);
        }
        if self.bounded {
            let domain = &self.domain;
            for d in 0..3 {
                match domain.boundary[d] {
                    Boundary::Reflect => {
                        if s.x[d] < domain.lo[d] {
                            s.x[d] = 2.0 * domain.lo[d] - s.x[d];
                            s.v[d] = -s.v[d];
                        } else if s.x[d] > domain.hi[d] {
                            s.x[d] = 2.0 * domain.hi[d] - s.x[d];
                            s.v[d] = -s.v[d];
                        }
                    }
                    Boundary::Destroy => {
                        gone |= s.x[d] < domain.lo[d] || s.x[d] > domain.hi[d];
                    }
                    _ => {}
                }
            }
        }
        // (f64::max ignores a NaN, so it is flagged on its own)
        let moved = speed_sq.is_nan();
        flags.gone |= gone;
        flags.moved |= moved;
        // (a non-finite velocity also makes the position non-finite: `moved`, then a fault)
        flags.speed_sq = flags.speed_sq.max(speed_sq);
    }
}

/// The coupling hook of one particle: the held force and torque, and the linear drag
/// coefficient beta with the particle's velocity at this force evaluation (the drift
/// velocity v(n+1/2) of the step), whose force -beta v is added.
#[derive(Clone, Copy)]
struct ExternalHook<'a> {
    force: &'a [f64; 3],
    torque: &'a [f64; 3],
    drag: f64,
    velocity: [f64; 3],
}

/// The total force and torque on one particle: `own` (its pairs and walls), then the
/// reactions of the touching near pairs `near_incoming[reactions.0..reactions.1]` in that
/// order, gravity m g and the external hook if it is in use.
#[inline(always)]
fn total_load(
    nl: &NeighborList,
    out: &[PairOutput],
    reactions: (u32, u32),
    own: ([f64; 3], [f64; 3]),
    mass: f64,
    gravity: [f64; 3],
    hook: Option<ExternalHook>,
) -> ([f64; 3], [f64; 3]) {
    let (mut fi, mut ti) = own;
    if reactions.0 != reactions.1 {
        for &k in &nl.near_incoming[reactions.0 as usize..reactions.1 as usize] {
            let k = k as usize;
            if nl.near[k].touching {
                sub_assign(&mut fi, out[k].force_on_i);
                add_assign(&mut ti, out[k].torque_on_j);
            }
        }
    }
    match hook {
        Some(h) => {
            for d in 0..3 {
                fi[d] += mass * gravity[d] + h.force[d];
                ti[d] += h.torque[d];
            }
            // (skipped at beta = 0, so an explicit exchange's sums keep every bit)
            if h.drag != 0.0 {
                // F = -beta v (the implicit drag's particle side)
                for (f, v) in fi.iter_mut().zip(h.velocity) {
                    *f -= h.drag * v;
                }
            }
        }
        None => {
            for d in 0..3 {
                fi[d] += mass * gravity[d];
            }
        }
    }
    (fi, ti)
}
impl DemSystem {
    pub(super) fn reset_predicted_velocities(&mut self) {
        let p = &self.particles;
        self.predicted_velocity.clone_from(&p.velocity);
        self.predicted_angular_velocity
            .clone_from(&p.angular_velocity);
    }

    /// Size the integration buffers (predicted velocities, previous forces) to the
    /// particle count.
    fn size_integration_buffers(&mut self) {
        let n = self.particles.len();
        for v in [
            &mut self.predicted_velocity,
            &mut self.predicted_angular_velocity,
            &mut self.previous_force,
            &mut self.previous_torque,
        ] {
            v.resize(n, [0.0; 3]);
        }
    }

    /// What the first half kick and drift of every particle needs.
    fn drift_context(&self, dt: f64) -> DriftContext {
        let domain = self.domain;
        DriftContext {
            dt,
            half: 0.5 * dt,
            predict: self.params.damping_velocity == DampingVelocity::Predicted,
            bounded: domain
                .boundary
                .iter()
                .any(|b| matches!(b, Boundary::Reflect | Boundary::Destroy)),
            domain,
        }
    }

    /// The first half kick and drift of every particle (velocity Verlet, seed eqs
    /// 3.1-3.2).
    pub(super) fn first_half_and_drift(&mut self, dt: f64) -> DriftFlags {
        self.size_integration_buffers();
        let ctx = self.drift_context(dt);
        let p = &mut self.particles;
        let (fixed, mass, inertia) = (&p.fixed, &p.mass, &p.inertia);
        p.position
            .par_chunks_mut(CHUNK)
            .zip(p.velocity.par_chunks_mut(CHUNK))
            .zip(p.angular_velocity.par_chunks_mut(CHUNK))
            .zip(p.force.par_chunks(CHUNK))
            .zip(p.torque.par_chunks(CHUNK))
            .zip(
                self.predicted_velocity
                    .par_chunks_mut(CHUNK)
                    .zip(self.predicted_angular_velocity.par_chunks_mut(CHUNK)),
            )
            .zip(
                self.previous_force
                    .par_chunks_mut(CHUNK)
                    .zip(self.previous_torque.par_chunks_mut(CHUNK)),
            )
            .enumerate()
            .map(|(c, ((((((x, v), w), f), t), (pv, pw)), (fp, tp)))| {
                let mut flags = DriftFlags::default();
                for k in 0..x.len() {
                    let i = c * CHUNK + k;
                    let state = ParticleMotion {
                        x: &mut x[k],
                        v: &mut v[k],
                        w: &mut w[k],
                        predicted_v: &mut pv[k],
                        predicted_w: &mut pw[k],
                        previous_f: &mut fp[k],
                        previous_t: &mut tp[k],
                    };
                    let body = (fixed[i], ctx.half / mass[i], ctx.half / inertia[i]);
                    ctx.kick_and_drift(body, &f[k], &t[k], state, &mut flags);
                }
                flags
            })
            .reduce(DriftFlags::default, DriftFlags::merge)
    }

    pub(super) fn destroy_outside(&mut self) {
        let domain = self.domain;
        let keep: Vec<bool> = self
            .particles
            .position
            .iter()
            .map(|x| {
                (0..3).all(|d| {
                    domain.boundary[d] != Boundary::Destroy
                        || (x[d] >= domain.lo[d] && x[d] <= domain.hi[d])
                })
            })
            .collect();
        let removed = self.remove_particles(&keep);
        self.removed_count += removed as u64;
    }

    /// Each particle adds the reactions of the pairs in which it is the partner (in
    /// increasing order of the pair's first particle), gravity and the external hook; then
    /// (in a step) the second half kick, and with `fuse` the next step's first half kick and
    /// drift. Returns whether a non-finite value appeared, and the drift flags when fused.
    pub(super) fn gather_body_forces_and_kick(
        &mut self,
        kick: Option<f64>,
        fuse: bool,
        block: std::ops::Range<usize>,
    ) -> (bool, Option<DriftFlags>) {
        let g = self.params.gravity;
        let fuse = fuse && kick.is_some();
        self.size_integration_buffers();
        let ctx = self.drift_context(kick.unwrap_or(0.0));
        let nl = &self.neighbors;
        let out = &self.pair_output;
        let p = &mut self.particles;
        let external = self.external_active;
        let (mass, inertia, fixed, ext_f, ext_t, ext_drag) = (
            &p.mass,
            &p.inertia,
            &p.fixed,
            &p.external_force,
            &p.external_torque,
            &p.external_drag,
        );
        let b = block.clone();
        let len = b.len();
        let (suspicious, flags) = p.force[b.clone()]
            .par_chunks_mut(CHUNK)
            .zip(p.torque[b.clone()].par_chunks_mut(CHUNK))
            .zip(
                self.block_force[..len]
                    .par_chunks(CHUNK)
                    .zip(self.block_torque[..len].par_chunks(CHUNK)),
            )
            .zip(p.velocity[b.clone()].par_chunks_mut(CHUNK))
            .zip(p.angular_velocity[b.clone()].par_chunks_mut(CHUNK))
            .zip(p.position[b.clone()].par_chunks_mut(CHUNK))
            .zip(
                self.predicted_velocity[b.clone()]
                    .par_chunks_mut(CHUNK)
                    .zip(self.predicted_angular_velocity[b.clone()].par_chunks_mut(CHUNK)),
            )
            .zip(
                self.previous_force[b.clone()]
                    .par_chunks_mut(CHUNK)
                    .zip(self.previous_torque[b].par_chunks_mut(CHUNK)),
            )
            .enumerate()
            .map(
                |(c, (((((((f, t), (sf, st)), v), w), x), (pv, pw)), (fp, tp)))| {
                    // this chunk's slices, all of length n (so the loop indexes without checks)
                    let n = f.len();
                    let i0 = block.start + c * CHUNK;
                    let (t, v, w, x) = (&mut t[..n], &mut v[..n], &mut w[..n], &mut x[..n]);
                    let (sf, st) = (&sf[..n], &st[..n]);
                    let (mass, inertia, fixed) =
                        (&mass[i0..i0 + n], &inertia[i0..i0 + n], &fixed[i0..i0 + n]);
                    let (ext_f, ext_t) = (&ext_f[i0..i0 + n], &ext_t[i0..i0 + n]);
                    let ext_drag = &ext_drag[i0..i0 + n];
                    let incoming_start = &nl.near_incoming_start[i0..i0 + n + 1];
                    let mut all_finite = true;
                    let mut flags = DriftFlags::default();
                    if fuse && !ctx.predict && !ctx.bounded {
                        // the common path of a run, unswitched: the same arithmetic in the same
                        // order as the general loop below (and kick_and_drift) for this case
                        let (dt, half) = (ctx.dt, ctx.half);
                        let mut largest_speed_sq = 0.0;
                        for k in 0..n {
                            let hook = external.then(|| ExternalHook {
                                force: &ext_f[k],
                                torque: &ext_t[k],
                                drag: ext_drag[k],
                                velocity: v[k],
                            });
                            let reactions = (incoming_start[k], incoming_start[k + 1]);
                            let (fi, ti) =
                                total_load(nl, out, reactions, (sf[k], st[k]), mass[k], g, hook);
                            let (a, b) = (half / mass[k], half / inertia[k]);
                            let (mut vk, mut wk) = (v[k], w[k]);
                            if !fixed[k] {
                                for d in 0..3 {
                                    vk[d] += a * fi[d];
                                    wk[d] += b * ti[d];
                                }
                            }
                            let sum = (vk[0] + vk[1] + vk[2]) + (wk[0] + wk[1] + wk[2]);
                            if !sum.is_finite() {
                                // a fused step keeps the total only for the fault report
                                f[k] = fi;
                                t[k] = ti;
                                all_finite = false;
                            }
                            if !fixed[k] {
                                for d in 0..3 {
                                    vk[d] += a * fi[d];
                                    wk[d] += b * ti[d];
                                }
                            }
                            v[k] = vk;
                            w[k] = wk;
                            let mut xk = x[k];
                            for d in 0..3 {
                                xk[d] += dt * vk[d];
                            }
                            x[k] = xk;
                            let speed_sq = vk[0] * vk[0] + vk[1] * vk[1] + vk[2] * vk[2];
                            // a NaN speed needs no flag here: it comes from a non-finite force
                            // or velocity, which the test above already reports (a fault)
                            if speed_sq > largest_speed_sq {
                                largest_speed_sq = speed_sq;
                            }
                        }
                        flags.speed_sq = largest_speed_sq;
                        return (!all_finite, flags);
                    }
                    for k in 0..n {
                        let hook = external.then(|| ExternalHook {
                            force: &ext_f[k],
                            torque: &ext_t[k],
                            drag: ext_drag[k],
                            velocity: v[k],
                        });
                        let reactions = (incoming_start[k], incoming_start[k + 1]);
                        let (fi, ti) =
                            total_load(nl, out, reactions, (sf[k], st[k]), mass[k], g, hook);
                        f[k] = fi;
                        t[k] = ti;
                        // the half-step kick factors (dt/2)/m, (dt/2)/I of this step and the next
                        let (a, b) = (ctx.half / mass[k], ctx.half / inertia[k]);
                        if kick.is_some() && !fixed[k] {
                            for d in 0..3 {
                                v[k][d] += a * fi[d];
                                w[k][d] += b * ti[d];
                            }
                        }
                        // NaN/inf detector: a sum of finite terms is finite (or overflows, which
                        // only costs a scan in check_faults). After a kick the new velocities
                        // carry any non-finite force or torque (and any overflow); a fixed
                        // particle's own force is not applied, but a non-finite contact force
                        // also reaches its partner.
                        let probe = if kick.is_some() {
                            (v[k], w[k])
                        } else {
                            (fi, ti)
                        };
                        let sum = (probe.0[0] + probe.0[1] + probe.0[2])
                            + (probe.1[0] + probe.1[1] + probe.1[2]);
                        all_finite &= sum.is_finite();
                        if fuse {
                            let state = ParticleMotion {
                                x: &mut x[k],
                                v: &mut v[k],
                                w: &mut w[k],
                                predicted_v: &mut pv[k],
                                predicted_w: &mut pw[k],
                                previous_f: &mut fp[k],
                                previous_t: &mut tp[k],
                            };
                            let body = (fixed[k], a, b);
                            ctx.kick_and_drift(body, &fi, &ti, state, &mut flags);
                        }
                    }
                    (!all_finite, flags)
                },
            )
            .reduce(
                || (false, DriftFlags::default()),
                |a, b| (a.0 || b.0, a.1.merge(b.1)),
            );
        (suspicious, fuse.then_some(flags))
    }
}
