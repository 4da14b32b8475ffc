//! The wall clock as the processes stamp their messages and records with it.

use std::time::SystemTime;

/// `t` in nanoseconds since the Unix epoch (0 before it).
pub(crate) fn unix_ns(t: SystemTime) -> u64 {
    t.duration_since(SystemTime::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos() as u64)
}

/// Now, in nanoseconds since the Unix epoch.
pub(crate) fn now_ns() -> u64 {
    unix_ns(SystemTime::now())
}

/// Now, in microseconds since the Unix epoch (PX4's messages' real-time stamps).
pub(crate) fn now_micros() -> u64 {
    now_ns() / 1000
}
