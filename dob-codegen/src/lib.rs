//! Code generation: a [`dob_design`] Design becomes a standalone `#![no_std]`, allocation-free
//! controller crate (see `shared/design/architecture.md`). Filled in by the code-generation issue.
