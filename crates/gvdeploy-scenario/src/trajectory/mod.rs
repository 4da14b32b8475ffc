//! `trajectory.csv`: the quadrotors' 1 ms samples (time, agent, the 12 states, the 4 duty
//! cycles), written fast (a formatter byte-identical to `std`'s) and read back — one home for
//! the format.

mod fastfmt;
#[cfg(test)]
mod tests;

use fastfmt::Digits;
use gvdeploy::plant::QuadrotorSample;

/// The header line.
pub const HEADER: &str = "t,agent,x,y,z,phi,theta,psi,vx,vy,vz,wx,wy,wz,u1,u2,u3,u4";

/// Appends the rows of `trajectory.csv` for `logs` (per logged agent, 0-based, the same count of
/// samples each): `t` to 3 decimals, the agent from 1, the 12 states and 4 duty
/// cycles to 6 decimals (as `{:.3}` and `{:.6}` print them).
pub fn write_rows(out: &mut Vec<u8>, logs: &[(usize, Vec<QuadrotorSample>)]) {
    let n = logs.iter().map(|(_, l)| l.len()).min().unwrap_or(0);
    out.reserve(n * logs.len() * 160);
    let mut w = Digits::new(out);
    for k in 0..n {
        for (i, log) in logs {
            let s = &log[k];
            w.fixed::<3>(s.t);
            w.byte(b',');
            w.u64(*i as u64 + 1);
            for &v in s.state.iter().chain(s.duty.iter()) {
                w.byte(b',');
                w.fixed::<6>(v);
            }
            w.byte(b'\n');
        }
    }
}

/// One row read back: the time, the agent (counted from 1), the 12 states and the 4 duty
/// cycles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrajectoryRow {
    /// Time (s).
    pub t: f64,
    /// The agent, counted from 1.
    pub agent: usize,
    /// `x, y, z, φ, θ, ψ, vx, vy, vz, ωx, ωy, ωz`, then the duty cycles `u1 … u4`.
    pub values: [f64; 16],
}

impl TrajectoryRow {
    /// A row read back; an error saying what the line lacks for a line that is not one.
    pub fn parse(line: &str) -> Result<Self, crate::RowError> {
        let fields: Vec<&str> = line.split(',').collect();
        if fields.len() != 18 {
            return Err(format!("expected {HEADER}").into());
        }
        let num = |v: &str| {
            v.parse::<f64>()
                .map_err(|_| format!("{v:?} is not a number"))
        };
        let mut values = [0.0; 16];
        for (slot, v) in values.iter_mut().zip(&fields[2..]) {
            *slot = num(v)?;
        }
        Ok(Self {
            t: num(fields[0])?,
            agent: fields[1]
                .parse()
                .map_err(|_| format!("{:?} is not an agent", fields[1]))?,
            values,
        })
    }
}
