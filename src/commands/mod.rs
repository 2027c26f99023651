//! One module per subcommand.

pub mod certify;
pub mod design;
pub mod generate;
pub mod model;
pub mod simulate;
