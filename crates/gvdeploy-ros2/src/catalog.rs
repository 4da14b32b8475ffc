//! Every message type this crate knows the definition of: ROS 2 Jazzy's ([`definitions`]) and
//! PX4's ([`px4_definitions`]), for the type hashes and the schema text.

use crate::definitions::{self, Field};
use crate::px4_definitions;

/// The fields of the message type `name` (`package/msg/Name`); `None` for a type not here.
pub fn fields(name: &str) -> Option<&'static [Field]> {
    match name.starts_with("px4_msgs/") {
        true => px4_definitions::fields(name),
        false => definitions::fields(name),
    }
}
