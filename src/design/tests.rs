//! Unit tests: the embedded built-in designs are exactly today's models.
use super::*;

#[test]
fn builtin_designs_are_the_hand_written_geometry() {
    let d = Design::from_toml_str(builtin("3rpr").unwrap()).unwrap();
    assert_eq!(d.geometry, Geometry::Rpr3(Rpr3::default()));
    let d = Design::from_toml_str(builtin("3prr").unwrap()).unwrap();
    assert_eq!(d.geometry, Geometry::Prr3(Prr3::default()));
}
