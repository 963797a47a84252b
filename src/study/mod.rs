//! Studies over many poses: certified accuracy maps of a workspace ([`map`]) and the
//! certified worst case over a region or along a path ([`worst`]).
//!
//! A study returns data; writing files and drawing plots are separate steps
//! ([`crate::output`]).

pub mod map;
pub mod worst;
