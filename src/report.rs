//! Human-readable reports (stub; to be written).
