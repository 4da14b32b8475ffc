//! [`Message`]: one agent's broadcast of one step, as the protocol reads it — its rectangle, its
//! bounds on motion, its acknowledgements and its leash. The bytes it travels as are the
//! transport's (`gvdeploy-zenoh`'s `wire`); the core does no I/O.

use crate::geometry::Vec2;
use crate::voronoi::{Heard, Leash, UncertainRect};

/// A broadcast of the protocol: what an agent tells the fleet at each step (its fields, in
/// the order of the payload of `docs/protocol.md`; the bytes are the transport's).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Message {
    /// The fleet's id.
    pub fleet: u64,
    /// The sender (0-based).
    pub id: u32,
    /// The control step of the broadcast.
    pub step: u64,
    /// The sender's wall clock at sending (ns), for latency figures only.
    pub sent_ns: u64,
    /// `x̄_id(step)`.
    pub nominal: Vec2,
    /// `R0_id`.
    pub half_extent: Vec2,
    /// The per-axis bound of the sender's `U ⊖ K S`.
    pub speed: Vec2,
    /// The half-extents of the box bounding the sender's `S̃ ⊕ S`.
    pub tube: Vec2,
    /// The sender's declared bound on half-diagonals.
    pub h_bound: f64,
    /// The sender's last nominal input `v̄(step − 1)` (zero before its first step).
    pub input: Vec2,
    /// The sender's limit on the change of its nominal input per period (`2 max σ` when it has
    /// none).
    pub input_change: f64,
    /// The sender's acknowledgement: one past the oldest of the latest steps it has heard from
    /// each live agent of the fleet (it had heard every live agent up to `heard_floor − 1`; 0:
    /// some live agent not yet), when it sent this.
    pub heard_floor: u64,
    /// The sender's acknowledgement per agent, for fleets of up to 64: bit `j` set when it had
    /// heard agent `j`'s broadcast of the step before this one's (`step − 1`).
    pub heard_mask: u64,
    /// The sender's leash, if it flies one.
    pub leash: Option<Leash>,
    /// The sender's acknowledgement of the others' leashes, for fleets of up to 64: bit `j` is
    /// the parity of the newest epoch of agent `j`'s leash it had heard when it sent this.
    pub leash_mask: u64,
}

impl Message {
    /// The broadcast as heard, for [`Heard::at_step`].
    pub fn heard(&self) -> Heard {
        Heard {
            step: self.step,
            rect: UncertainRect::new_unchecked(self.nominal, self.half_extent),
            speed: self.speed,
            input: self.input,
            input_change: self.input_change,
            leash: self.leash,
        }
    }
}
