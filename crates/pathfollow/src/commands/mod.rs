//! One module a command.

pub(crate) mod compare;
pub(crate) mod export;
pub(crate) mod info;
pub(crate) mod points;
pub(crate) mod render;
pub(crate) mod sample;
pub(crate) mod tilt;
pub(crate) mod view;
