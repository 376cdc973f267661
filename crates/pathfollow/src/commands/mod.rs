//! One module a command.

pub mod compare;
pub mod export;
pub mod info;
pub mod render;
pub mod sample;
pub mod view;
