//! Bounds of the dynamics over the operating region R (controller.md §5–§6b): certified
//! enclosures by branch and bound over boxes of joint positions, with centred forms of the
//! closed forms, beside sampled estimates.

pub mod centred;
pub mod forms;
pub mod search;
