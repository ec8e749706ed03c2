//! Statistics and PASS/FAIL on hand-made values.

use gonio_calc::Stats;

#[test]
fn statistics_of_a_hand_made_grid() {
    let s = Stats::of(&[100.0, 200.0, 300.0, 400.0]);
    assert_eq!(s.e_avg, 250.0);
    assert_eq!(s.e_min, 100.0);
    assert_eq!(s.e_max, 400.0);
    assert_eq!(s.u0, Some(0.4));
    assert_eq!(s.ud, Some(0.25));
    assert_eq!(s.pass(None, None), None);
    assert_eq!(s.pass(Some(250.0), Some(0.4)), Some(true));
    assert_eq!(s.pass(Some(251.0), None), Some(false));
    assert_eq!(s.pass(None, Some(0.41)), Some(false));
    assert_eq!(s.pass(Some(100.0), Some(0.41)), Some(false));
}

#[test]
fn a_dark_grid_has_no_uniformity_and_fails_a_uniformity_requirement() {
    let s = Stats::of(&[0.0; 6]);
    assert_eq!((s.e_avg, s.e_min, s.e_max), (0.0, 0.0, 0.0));
    assert_eq!((s.u0, s.ud), (None, None));
    assert_eq!(s.pass(Some(0.0), None), Some(true));
    assert_eq!(s.pass(None, Some(0.1)), Some(false));
}
