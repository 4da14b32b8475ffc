//! A ROS namespace option (`--ros-namespace`, `--px4-namespace`), checked.

/// A ROS namespace: `/`, or `/name[/name…]` with names of letters, digits and `_` that do not
/// start with a digit.
pub(crate) fn parse_namespace(s: &str) -> Result<String, String> {
    let ok_name = |n: &str| {
        !n.is_empty()
            && !n.starts_with(|c: char| c.is_ascii_digit())
            && n.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
    };
    match s.strip_prefix('/') {
        Some("") => Ok(s.to_string()),
        Some(rest) if rest.split('/').all(ok_name) => Ok(s.to_string()),
        _ => Err(format!(
            "{s:?} is not a ROS namespace; allowed: / or /name[/name...] of letters, digits and _"
        )),
    }
}
