//! [`crate::World::save_state`]: one array section per field.

use super::codec::{pieces_mut, put, put_items, put_motor, q4, v3, ExactSink, Out};
use super::{attachment_bytes, attachments, fixed_bytes, motor_bytes, motors, put_at, Layout, SAVE_HEADER_BYTES};
use crate::engine::Core;
use crate::real::Real;
use crate::snapshot::SnapshotError;
use crate::state::StateSink;
use crate::store::Shared;

/// [`World::save_state`] (one copy per scalar).
pub(super) fn write_state<R: Real, const RIGID: bool>(
    c: &Core<'_, R, Shared>,
    mut header: [u8; SAVE_HEADER_BYTES],
    buf: &mut [u8],
) -> Result<usize, SnapshotError> {
    let layout = Layout::of::<RIGID, _, _>(c);
    let total = layout.total;
    let too_small = SnapshotError::BufferTooSmall { needed: total };
    let len = u32::try_from(total).map_err(|_| too_small)?;
    let buf = buf.get_mut(..total).ok_or(too_small)?;
    put_at(&mut header, 64, &len.to_le_bytes());
    let mut o = Out(buf);
    for (d, &s) in o.take(SAVE_HEADER_BYTES).iter_mut().zip(&header) {
        *d = s;
    }
    let mut s = ExactSink { buf: o.take(fixed_bytes::<R>()), len: 0 };
    s.put_u64(*c.frame);
    let st = *c.last_stats;
    for v in [st.contacts_found, st.contacts_dropped, st.degenerate_skipped, st.speed_clamped, st.bounds_clamped] {
        s.put_u32(v);
    }
    c.config.write_state(&mut s);
    for &k in c.group_damping.iter() {
        s.put_real(k);
    }
    let ps = &c.particles;
    put_items(&mut o, ps.x, v3);
    put_items(&mut o, ps.v, v3);
    put_items(&mut o, ps.w, |&w| [w]);
    put_items(&mut o, ps.force, v3);
    put_items(&mut o, ps.target, v3);
    for (d, &f) in o.take(ps.flags.len()).iter_mut().zip(ps.flags.iter()) {
        *d = f;
    }
    if RIGID {
        let bs = &c.bodies;
        put_items(&mut o, bs.x, v3);
        put_items(&mut o, bs.q, q4);
        put_items(&mut o, bs.x_prev, v3);
        put_items(&mut o, bs.q_prev, q4);
        put_items(&mut o, bs.v, v3);
        put_items(&mut o, bs.omega, v3);
        put_items(&mut o, bs.force, v3);
        put_items(&mut o, bs.torque, v3);
        put_items(&mut o, bs.target_x, v3);
        put_items(&mut o, bs.target_q, q4);
        for (d, &f) in o.take(bs.flags.len()).iter_mut().zip(bs.flags.iter()) {
            *d = f;
        }
        for arr in [&bs.sleep_timer, &bs.island] {
            for (d, &v) in pieces_mut(o.take(4 * arr.len()), 4).zip(arr.iter()) {
                for (b, s) in d.iter_mut().zip(v.to_le_bytes()) {
                    *b = s;
                }
            }
        }
    }
    for (d, t) in pieces_mut(o.take(layout.attachments * attachment_bytes::<R>()), 3 * R::BYTES)
        .zip(attachments(c.constraints.slots()))
    {
        for (cc, x) in pieces_mut(d, R::BYTES).zip(v3(t)) {
            put(cc, x);
        }
    }
    if RIGID {
        for (d, j) in
            pieces_mut(o.take(layout.motors * motor_bytes::<R>()), motor_bytes::<R>()).zip(motors(c.joints.slots()))
        {
            put_motor(d, j);
        }
    }
    Ok(total)
}
