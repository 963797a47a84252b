//! Parsing of physical quantities with units (stub; to be written).
