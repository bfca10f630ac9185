//! [`crate::World::load_state`]: every value validated first, then copied.

use super::codec::{all_finite, get, get_items, pieces, read, set_motor, to_q4, to_v3, In};
use super::{attachment_bytes, fixed_bytes, motor_bytes, motors, Layout, Res, SAVE_HEADER_BYTES, SAVE_MAGIC};
use crate::body::{self, Bodies};
use crate::config::WorldConfig;
use crate::constants::DAMPING_GROUPS;
use crate::constraint::Constraint;
use crate::engine::Core;
use crate::error::Error;
use crate::joint::Joint;
use crate::math::{Quat, Vec3};
use crate::particle::{self, Particles};
use crate::real::Real;
use crate::snapshot::RestoreError;
use crate::state::StateReader;
use crate::stats::StepStats;
use crate::store::{Access, Unique};

/// The payload cut into its sections (lengths checked).
struct Sections<'a> {
    fixed: &'a [u8],
    px: &'a [u8],
    pv: &'a [u8],
    pw: &'a [u8],
    pforce: &'a [u8],
    ptarget: &'a [u8],
    pflags: &'a [u8],
    /// `x, q, x_prev, q_prev, v, omega, force, torque, target_x, target_q`.
    b: [&'a [u8]; 10],
    bflags: &'a [u8],
    btimer: &'a [u8],
    bisland: &'a [u8],
    attach: &'a [u8],
    motors: &'a [u8],
}

/// Checks the header against the world's and cuts the payload.
fn sections<'a, R: Real>(header: &[u8; SAVE_HEADER_BYTES], layout: &Layout, buf: &'a [u8]) -> Res<Sections<'a>> {
    let mut i = In(buf);
    let Ok(h) = i.take(SAVE_HEADER_BYTES) else {
        let n = buf.len().min(4);
        let short = buf.get(..n) == SAVE_MAGIC.get(..n);
        return Err(if short { RestoreError::Truncated } else { RestoreError::BadMagic });
    };
    let h: &[u8; SAVE_HEADER_BYTES] = h.try_into().map_err(|_| RestoreError::Truncated)?;
    if h[0..4] != SAVE_MAGIC {
        return Err(RestoreError::BadMagic);
    }
    if h[4..8] != header[4..8] {
        return Err(RestoreError::UnsupportedVersion);
    }
    if h[8..48] != header[8..48] {
        return Err(RestoreError::LayoutMismatch);
    }
    if h[48..64] != header[48..64] {
        return Err(RestoreError::TopologyChanged);
    }
    if h[68..72] != [0; 4] {
        return Err(RestoreError::InvalidTag);
    }
    let len = u32::from_le_bytes([h[64], h[65], h[66], h[67]]) as usize;
    if len != buf.len() {
        return Err(if len > buf.len() { RestoreError::Truncated } else { RestoreError::TrailingBytes });
    }
    if len != layout.total {
        // The same fingerprint but another attachment or motor count: only
        // a made-up header gets here.
        return Err(RestoreError::TopologyChanged);
    }
    let rb = R::BYTES;
    let (n, nb) = (layout.particles, layout.bodies);
    let fixed = i.take(fixed_bytes::<R>())?;
    let (px, pv, pw) = (i.take(3 * rb * n)?, i.take(3 * rb * n)?, i.take(rb * n)?);
    let (pforce, ptarget, pflags) = (i.take(3 * rb * n)?, i.take(3 * rb * n)?, i.take(n)?);
    let mut b: [&[u8]; 10] = [&[]; 10];
    for (k, s) in b.iter_mut().enumerate() {
        // q, q_prev and target_q are quaternions.
        let reals = if matches!(k, 1 | 3 | 9) { 4 } else { 3 };
        *s = i.take(reals * rb * nb)?;
    }
    let (bflags, btimer, bisland) = (i.take(nb)?, i.take(4 * nb)?, i.take(4 * nb)?);
    let attach = i.take(layout.attachments * attachment_bytes::<R>())?;
    let motors = i.take(layout.motors * motor_bytes::<R>())?;
    if !i.0.is_empty() {
        return Err(RestoreError::TrailingBytes);
    }
    Ok(Sections { fixed, px, pv, pw, pforce, ptarget, pflags, b, bflags, btimer, bisland, attach, motors })
}

/// The fixed part, read and validated.
struct Fixed<R: Real> {
    frame: u64,
    stats: StepStats,
    config: WorldConfig<R>,
    damping: [R; DAMPING_GROUPS],
}

fn read_fixed<R: Real>(s: &[u8]) -> Res<Fixed<R>> {
    let mut r = StateReader::new_exact(s);
    let frame = r.get_u64()?;
    let mut st = [0u32; 5];
    for v in st.iter_mut() {
        *v = r.get_u32()?;
    }
    let [contacts_found, contacts_dropped, degenerate_skipped, speed_clamped, bounds_clamped] = st;
    let stats = StepStats { contacts_found, contacts_dropped, degenerate_skipped, speed_clamped, bounds_clamped };
    let config = WorldConfig::read_state(&mut r)?;
    let mut damping = [R::ZERO; DAMPING_GROUPS];
    for k in damping.iter_mut() {
        *k = r.get_real::<R>()?;
        if *k < R::ZERO || *k > R::ONE {
            return Err(RestoreError::Invalid(Error::InvalidStiffness));
        }
    }
    Ok(Fixed { frame, stats, config, damping })
}

/// Validates the particle sections against the world's particles: the
/// checks of [`Particles::read_state`] on the saved fields, with the
/// liveness of every slot fixed by the world. Branch-free accumulation, so
/// the loop runs at memory speed.
fn check_particles<R: Real, A: Access>(ps: &Particles<'_, R, A>, s: &Sections<'_>) -> Res<()> {
    let finite = all_finite::<R>(s.px)
        & all_finite::<R>(s.pv)
        & all_finite::<R>(s.pw)
        & all_finite::<R>(s.pforce)
        & all_finite::<R>(s.ptarget);
    if !finite {
        return Err(RestoreError::NonFinite);
    }
    let (mut tag, mut mass, mut dirty) = (false, false, false);
    let v = 3 * R::BYTES;
    let slots = ps.flags.iter().zip(s.pflags).zip(pieces(s.pw, R::BYTES));
    let vecs = pieces(s.px, v).zip(pieces(s.pv, v)).zip(pieces(s.pforce, v).zip(pieces(s.ptarget, v)));
    for (((&cur, &f), w), ((x, vel), (force, target))) in slots.zip(vecs) {
        tag |= f & !(particle::ALIVE | particle::HAS_TARGET) != 0 || (f ^ cur) & particle::ALIVE != 0;
        let w = get::<R>(w).unwrap_or(R::ZERO);
        if cur & particle::ALIVE != 0 {
            mass |= w < R::ZERO;
        } else {
            // A removed slot is all zero ([`Particles::kill`]).
            let zero = |c: &[u8]| read::<R, 3>(c).0 == [R::ZERO; 3];
            dirty |= f != 0 || w != R::ZERO || !(zero(x) && zero(vel) && zero(force) && zero(target));
        }
    }
    if tag {
        Err(RestoreError::InvalidTag)
    } else if mass {
        Err(RestoreError::Invalid(Error::InvalidMass))
    } else if dirty {
        Err(RestoreError::DeadSlotNotEmpty)
    } else {
        Ok(())
    }
}

/// Validates the body sections against the world's bodies: the checks of
/// [`Bodies::read_state`] on the saved fields (unit quaternions, meaningful
/// flags, liveness unchanged, sleeping bodies dynamic, at rest, inside the
/// bounds and in an island of this world, removed slots empty).
fn check_bodies<R: Real, A: Access>(bs: &Bodies<'_, R, A>, s: &Sections<'_>, bounds: R) -> Res<()> {
    use body::{ALIVE, HAS_TARGET, NO_SLEEP, SLEEPING};
    if !s.b.iter().all(|a| all_finite::<R>(a)) {
        return Err(RestoreError::NonFinite);
    }
    let n = bs.len();
    let tol = R::from_ratio(1, 100_000).max(R::EPSILON * R::from_int(16));
    let unit = |q: Quat<R>| (q.length_squared() - R::ONE).abs() <= tol;
    let [x, q, xp, qp, v, om, f, t, tx, tq] = s.b;
    let (v3s, q4s) = (3 * R::BYTES, 4 * R::BYTES);
    let poses = pieces(x, v3s).zip(pieces(q, q4s)).zip(pieces(xp, v3s).zip(pieces(qp, q4s)));
    let motion = pieces(v, v3s).zip(pieces(om, v3s)).zip(pieces(f, v3s).zip(pieces(t, v3s)));
    let target = pieces(tx, v3s).zip(pieces(tq, q4s));
    let words = pieces(s.btimer, 4).zip(pieces(s.bisland, 4));
    let word = |c: &[u8]| {
        let mut a = [0u8; 4];
        for (d, &b) in a.iter_mut().zip(c) {
            *d = b;
        }
        u32::from_le_bytes(a)
    };
    let all = poses.zip(motion).zip(target.zip(words)).zip(s.bflags.iter().zip(bs.flags.iter()));
    for (i, (((((x, q), (xp, qp)), ((v, om), (f, t))), ((tx, tq), (timer, island))), (&fl, &cur))) in all.enumerate() {
        let (x, q, xp, qp) = (to_v3(read(x).0), to_q4(read(q).0), to_v3(read(xp).0), to_q4(read(qp).0));
        let (v, om, f, t) = (to_v3(read(v).0), to_v3(read(om).0), to_v3(read(f).0), to_v3(read(t).0));
        let (tx, tq) = (to_v3(read(tx).0), to_q4(read(tq).0));
        let (timer, island) = (word(timer), word(island));
        if fl & !(ALIVE | HAS_TARGET | SLEEPING | NO_SLEEP) != 0 || (fl ^ cur) & ALIVE != 0 {
            return Err(RestoreError::InvalidTag);
        }
        let sleeping = fl & SLEEPING != 0;
        if fl & ALIVE != 0 {
            if !unit(q) || !unit(qp) || !unit(tq) {
                return Err(RestoreError::Invalid(Error::InvalidSize));
            }
            let dynamic = bs.has_mass(i);
            let inside = x.abs().clamp(Vec3::ZERO, Vec3::splat(bounds)) == x.abs();
            let at_rest = [v, om, f, t] == [Vec3::ZERO; 4] && inside;
            if sleeping && (fl & HAS_TARGET != 0 || !dynamic || island as usize >= n || !at_rest) {
                return Err(RestoreError::InvalidTag);
            }
            if !sleeping && island != 0 {
                return Err(RestoreError::InvalidTag);
            }
        } else {
            let (z, id) = (Vec3::ZERO, Quat::IDENTITY);
            let empty =
                fl == 0 && timer == 0 && island == 0 && [x, xp, v, om, f, t, tx] == [z; 7] && [q, qp, tq] == [id; 3];
            if !empty {
                return Err(RestoreError::DeadSlotNotEmpty);
            }
        }
    }
    Ok(())
}

/// [`World::load_state`] (one copy per scalar): validate everything, then
/// apply.
pub(super) fn load_state<R: Real, const RIGID: bool>(
    c: &mut Core<'_, R, Unique>,
    header: &[u8; SAVE_HEADER_BYTES],
    buf: &[u8],
) -> Res<()> {
    let layout = Layout::of::<RIGID, _, _>(c);
    let s = sections::<R>(header, &layout, buf)?;
    // 1. Validate (nothing is written).
    let fixed = read_fixed::<R>(s.fixed)?;
    let passes = fixed.config.passes();
    check_particles(&c.particles, &s)?;
    if RIGID {
        check_bodies(&c.bodies, &s, fixed.config.bounds)?;
    }
    if !all_finite::<R>(s.attach) {
        return Err(RestoreError::NonFinite);
    }
    if RIGID {
        for (j, d) in motors(c.joints.slots()).zip(pieces(s.motors, motor_bytes::<R>())) {
            set_motor(&mut j.clone(), d, passes)?;
        }
    }
    // 2. Apply: cannot fail (the same checks passed on the same bytes).
    *c.frame = fixed.frame;
    *c.last_stats = fixed.stats;
    *c.config = fixed.config;
    *c.group_damping = fixed.damping;
    let ps = &mut c.particles;
    get_items(s.px, &mut ps.x[..], to_v3);
    for (p, &x) in ps.p.iter_mut().zip(ps.x.iter()) {
        *p = x;
    }
    get_items(s.pv, &mut ps.v[..], to_v3);
    get_items(s.pw, &mut ps.w[..], |[w]| w);
    get_items(s.pforce, &mut ps.force[..], to_v3);
    get_items(s.ptarget, &mut ps.target[..], to_v3);
    for (d, &f) in ps.flags.iter_mut().zip(s.pflags) {
        *d = f;
    }
    if RIGID {
        let bs = &mut c.bodies;
        let [x, q, xp, qp, v, om, f, t, tx, tq] = s.b;
        get_items(x, &mut bs.x[..], to_v3);
        get_items(q, &mut bs.q[..], to_q4);
        get_items(xp, &mut bs.x_prev[..], to_v3);
        get_items(qp, &mut bs.q_prev[..], to_q4);
        get_items(v, &mut bs.v[..], to_v3);
        get_items(om, &mut bs.omega[..], to_v3);
        get_items(f, &mut bs.force[..], to_v3);
        get_items(t, &mut bs.torque[..], to_v3);
        get_items(tx, &mut bs.target_x[..], to_v3);
        get_items(tq, &mut bs.target_q[..], to_q4);
        for (d, &fl) in bs.flags.iter_mut().zip(s.bflags) {
            *d = fl;
        }
        for (arr, src) in [(&mut bs.sleep_timer[..], s.btimer), (&mut bs.island[..], s.bisland)] {
            for (d, c) in arr.iter_mut().zip(pieces(src, 4)) {
                let mut a = [0u8; 4];
                for (x, &b) in a.iter_mut().zip(c) {
                    *x = b;
                }
                *d = u32::from_le_bytes(a);
            }
        }
    }
    let targets = c.constraints.slots_mut().iter_mut().filter_map(|s| match &mut s.item {
        Some(Constraint::Attachment(a)) => Some(&mut a.target),
        _ => None,
    });
    for (t, d) in targets.zip(pieces(s.attach, attachment_bytes::<R>())) {
        *t = to_v3(read(d).0);
    }
    if RIGID {
        let joints = c.joints.slots_mut().iter_mut().filter_map(|s| match &mut s.item {
            Some(j @ (Joint::Hinge(_) | Joint::Prismatic(_))) => Some(j),
            _ => None,
        });
        for (j, d) in joints.zip(pieces(s.motors, motor_bytes::<R>())) {
            let _ = set_motor(j, d, passes);
        }
    }
    // The constraints' and joints' `k'` follow the loaded pass count.
    c.refresh_stiffness::<RIGID>();
    Ok(())
}
