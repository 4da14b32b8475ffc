//! The options of a process that speaks PX4's topics (`gvdeploy agent --io px4`, the stand-in
//! `gvdeploy vehicle --io px4`): the vehicle's namespace and where its local frame's origin lies.

use crate::link_args::OptionError;

/// Where agent N's PX4 is: its namespace in the Zenoh network, its local origin in the workspace.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
#[serde(deny_unknown_fields)]
pub struct Px4Args {
    /// PX4: the vehicle's namespace (its zenoh module's, absolute; default /px4_N for agent N).
    #[cfg_attr(feature = "clap", arg(long, value_name = "NS"))]
    pub px4_namespace: Option<String>,
    /// PX4: the workspace point (x east, y north, m) at the vehicle's local NED origin, for a
    /// fleet whose vehicles have different local origins (default 0,0: one common origin at the
    /// workspace's).
    #[cfg_attr(feature = "clap", arg(long, value_name = "X,Y", value_parser = parse_origin))]
    pub px4_origin: Option<[f64; 2]>,
}

impl Px4Args {
    /// Agent `n`'s PX4 namespace (from 1).
    pub fn namespace(&self, n: u64) -> String {
        self.px4_namespace
            .clone()
            .unwrap_or_else(|| format!("/px4_{n}"))
    }

    /// The workspace point at the local origin.
    pub fn origin(&self) -> [f64; 2] {
        self.px4_origin.unwrap_or([0.0, 0.0])
    }

    /// The rules clap checks, for options that come as a document.
    pub(crate) fn validate(&self) -> Result<(), OptionError> {
        if let Some(ns) = &self.px4_namespace {
            crate::namespace::parse_namespace(ns).map_err(OptionError::Value)?;
        }
        if let Some([x, y]) = self.px4_origin {
            parse_origin(&format!("{x:?},{y:?}")).map_err(OptionError::Value)?;
        }
        Ok(())
    }
}

/// `X,Y`, two finite numbers.
fn parse_origin(s: &str) -> Result<[f64; 2], String> {
    let bad = || format!("{s:?} is not a point; allowed: X,Y (metres, finite)");
    let (x, y) = s.split_once(',').ok_or_else(bad)?;
    let (x, y): (f64, f64) = (
        x.trim().parse().map_err(|_| bad())?,
        y.trim().parse().map_err(|_| bad())?,
    );
    match x.is_finite() && y.is_finite() {
        true => Ok([x, y]),
        false => Err(bad()),
    }
}
