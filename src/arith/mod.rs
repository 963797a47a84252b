//! Numbers: outward-rounded intervals ([`interval`]), the number types the models are written
//! over ([`scalar`], forward-mode differentiation [`ad`]), small dense linear algebra
//! ([`linalg`]) and exact unit-suffixed quantities ([`quantity`]). The lowest layer: it knows
//! no robot.

pub mod ad;
pub mod interval;
pub mod linalg;
pub mod quantity;
pub mod scalar;
