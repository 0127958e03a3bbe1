//! The mesh of one helix (MODEL.md section 3): dead-zone backlash and the contact state.

/// Dead-zone backlash function f(delta) of MODEL.md section 3 with half backlash `b`:
/// `delta - b` in drive-side contact, `0` while the teeth are separated, `delta + b` in
/// back-side contact. Continuous, piecewise linear.
#[inline(always)]
pub fn dead_zone(delta: f64, b: f64) -> f64 {
    if delta > b {
        delta - b
    } else if delta < -b {
        delta + b
    } else {
        0.0
    }
}

/// Contact state of a mesh deflection: 1 drive side (delta > b), -1 back side
/// (delta < -b), 0 separated (|delta| <= b, the boundary belongs to the separated state,
/// where f is zero either way).
#[inline(always)]
pub fn contact_state(delta: f64, b: f64) -> i32 {
    if delta > b {
        1
    } else if delta < -b {
        -1
    } else {
        0
    }
}

/// Hand sign s_i of helix i (0 = left: +1, 1 = right: -1).
pub const HAND: [f64; 2] = [1.0, -1.0];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dead_zone_branches() {
        assert_eq!(dead_zone(3.0, 1.0), 2.0);
        assert_eq!(dead_zone(0.5, 1.0), 0.0);
        assert_eq!(dead_zone(-1.0, 1.0), 0.0);
        assert_eq!(dead_zone(-3.0, 1.0), -2.0);
        assert_eq!(dead_zone(-3.0, 0.0), -3.0);
        assert_eq!(contact_state(1.0, 1.0), 0);
        assert_eq!(contact_state(1.5, 1.0), 1);
        assert_eq!(contact_state(-1.5, 1.0), -1);
        assert_eq!(contact_state(0.0, 0.0), 0);
    }
}
