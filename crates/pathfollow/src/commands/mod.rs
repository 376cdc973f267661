//! One module a command.

pub mod compare;
pub mod info;
pub mod sample;
