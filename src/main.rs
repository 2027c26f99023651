//! `dob`: the command line (see `shared/design/architecture.md`, "Command-line contract").

fn main() {}
