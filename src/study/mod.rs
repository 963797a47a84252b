//! Studies over many poses: certified accuracy maps of a workspace ([`map`]).
//!
//! A study returns data; writing files and drawing plots are separate steps
//! ([`crate::output`]).

pub mod map;
