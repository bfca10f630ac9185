//! What a step reports.

/// Statistics of one [`crate::World::step`], summed over its substeps.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct StepStats {
    /// Contacts generated (kept), summed over detections: particle
    /// contacts are detected every substep (at most `CONTACTS` per
    /// substep), body contacts once per step (at most `BODY_CONTACTS`;
    /// every substep in Q16.16). Speculative contacts (within the margin,
    /// never acting) count too.
    pub contacts_found: u32,
    /// Contacts dropped because the contact array was full, summed over
    /// detections. The dropped ones are the last in canonical order.
    pub contacts_dropped: u32,
    /// Corrections skipped because their gradient was degenerate
    /// (coincident particles, collapsed triangles or tetrahedra).
    pub degenerate_skipped: u32,
    /// Particles whose speed was clamped to `max_speed`.
    pub speed_clamped: u32,
    /// Particles whose position was clamped to the world bounds.
    pub bounds_clamped: u32,
}
