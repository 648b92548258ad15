//! The reference graph for unit tests, read from the embedded reference
//! system file (the system crate builds on this crate, so it is not used).

use crate::config::Communication;

pub(crate) fn reference_communication() -> Communication {
    let text = include_str!("../../../systems/reference.toml");
    let value: toml::Table = text.parse().expect("the reference system is TOML");
    value["communication"].clone().try_into().expect("the [communication] section")
}
