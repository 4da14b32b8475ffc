//! `positions.csv`: every live agent's real and nominal position at every step — the compact
//! record of a large fleet, one home for the run that writes it and the replay that reads it.

use gvdeploy::geometry::Vec2;
use gvdeploy::sim::StepRecord;
use std::io::Write;

/// The header line.
pub const HEADER: &str = "t,agent,real_x,real_y,nominal_x,nominal_y";

/// One row: a step's time, an agent (counted from 1), its real and nominal positions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PositionRow {
    /// Time `k Ts` (s).
    pub t: f64,
    /// The agent, counted from 1.
    pub agent: usize,
    /// Its real position.
    pub real: Vec2,
    /// Its nominal position.
    pub nominal: Vec2,
}

/// Writes a step's rows, one per agent that `live` accepts (0-based), in fleet order.
pub fn write_step(
    w: &mut impl Write,
    rec: &StepRecord,
    live: impl Fn(usize) -> bool,
) -> std::io::Result<()> {
    for a in rec.agents.iter().filter(|a| live(a.id)) {
        let (r, m) = (a.real, a.nominal);
        writeln!(w, "{},{},{},{},{},{}", rec.t, a.id + 1, r.x, r.y, m.x, m.y)?;
    }
    Ok(())
}

impl PositionRow {
    /// A row read back; an error (saying what the line lacks) for a line that is not one.
    pub fn parse(line: &str) -> Result<Self, crate::RowError> {
        let fields: Vec<&str> = line.split(',').collect();
        let [t, agent, rx, ry, nx, ny] = fields[..] else {
            return Err(format!("expected {HEADER}").into());
        };
        let num = |v: &str| {
            v.parse::<f64>()
                .map_err(|_| format!("{v:?} is not a number"))
        };
        Ok(Self {
            t: num(t)?,
            agent: agent
                .parse()
                .map_err(|_| format!("{agent:?} is not an agent"))?,
            real: Vec2::new(num(rx)?, num(ry)?),
            nominal: Vec2::new(num(nx)?, num(ny)?),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use gvdeploy::sim::{AgentRecord, Scenario, Simulation};

    #[test]
    fn rows_read_back_as_written() {
        let mut sc = Scenario::paper();
        sc.duration = 0.4;
        sc.plant = gvdeploy::sim::PlantModel::PointMass;
        let mut sim = Simulation::flown(sc.plan().unwrap(), |_| 0).unwrap();
        let rec = sim.step().clone();
        let mut out = Vec::new();
        write_step(&mut out, &rec, |i| i != 2).unwrap();
        let text = String::from_utf8(out).unwrap();
        let rows: Vec<PositionRow> = text
            .lines()
            .map(|l| PositionRow::parse(l).unwrap())
            .collect();
        assert_eq!(rows.len(), 3);
        let a: &AgentRecord = &rec.agents[3];
        assert_eq!(
            (rows[2].agent, rows[2].real, rows[2].nominal),
            (4, a.real, a.nominal)
        );
        assert!(PositionRow::parse("1,2,3").is_err());
    }
}
