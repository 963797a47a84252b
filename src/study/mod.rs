//! Studies over many poses: certified accuracy maps of a workspace ([`map`]), the
//! certified worst case over a region or along a path ([`worst`]) and the accuracy gate that
//! decides a design file's requirements ([`gate`]), and the largest scale of the error sources
//! that meets them ([`tolerance`]).
//!
//! A study returns data; writing files and drawing plots are separate steps
//! ([`crate::output`]).

pub mod gate;
pub mod map;
pub mod tolerance;
pub mod worst;
