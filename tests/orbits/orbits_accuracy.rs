//! The continuation's monodromy (the variational equations at `monodromy_rtol`, docs/orbits.md
//! section 7) against the monodromy of the same orbit at rtol 1e-12.

use crate::support::*;
use double_helical_gear::model::Torques;
use double_helical_gear::orbits::{ContinuationSettings, Shooting, SPEED_UNIT};

/// Every 10th point of the example's default diagram (23 orbits, stable and unstable,
/// with and without contact loss): the monodromy the continuation computed (rtol 1e-6
/// for the variational equations) against that of `Shooting::map` at rtol 1e-12 from
/// the same vibration coordinates: its entries to 1e-4 of max |M|, each multiplier of
/// modulus 0.5 or more (those that can cross the unit circle) to 1e-6 of the nearest of
/// the tight ones, the smaller ones to 1e-4 (measured: 2.95e-5 of max |M|, 1.01e-8 and
/// 1.33e-5; the entries' errors lie in the strongly contracting directions).
#[test]
fn monodromy_at_its_tolerance_against_a_tight_one() {
    let (continuation, branches) = paper_diagram();
    assert_eq!(continuation.settings.monodromy_rtol, 1e-6);
    assert_eq!(ContinuationSettings::default().monodromy_rtol, 1e-6);
    let (mut worst_m, mut worst_mu, mut worst_small, mut count) = (0.0f64, 0.0f64, 0.0f64, 0);
    for p in branches[0].points.iter().step_by(10) {
        let model = continuation.model(p.coordinate).unwrap();
        let mut shooting = Shooting::with_coordinates(
            &model,
            Torques::default(),
            continuation.coordinates.clone(),
        );
        shooting.rtol = 1e-12;
        let tight = shooting.map(&p.orbit.coordinates, 1).unwrap();
        let m = &p.orbit.monodromy;
        let gap = (m - &tight.monodromy).amax() / tight.monodromy.amax();
        // Every multiplier against the nearest tight one not yet taken.
        let mut left = tight.multipliers.clone();
        let (mut mu, mut mu_small) = (0.0f64, 0.0f64);
        for m in &p.orbit.multipliers {
            let (k, d) = left
                .iter()
                .enumerate()
                .map(|(k, t)| (k, (t - m).norm()))
                .min_by(|x, y| x.1.total_cmp(&y.1))
                .unwrap();
            if m.norm() >= 0.5 {
                mu = mu.max(d);
            } else {
                mu_small = mu_small.max(d);
            }
            left.remove(k);
        }
        worst_m = worst_m.max(gap);
        worst_mu = worst_mu.max(mu);
        count += 1;
        let rpm = p.speed / SPEED_UNIT * 1000.0;
        println!(
            "{rpm:.2} rpm: monodromy {gap:.2e}, multipliers {mu:.2e}, below 0.5 {mu_small:.2e}"
        );
        worst_small = worst_small.max(mu_small);
        assert!(gap <= 1e-4, "{rpm} rpm: {gap:e}");
        assert!(mu <= 1e-6, "{rpm} rpm: {mu:e}");
        assert!(mu_small <= 1e-4, "{rpm} rpm: {mu_small:e}");
    }
    println!(
        "{count} orbits: monodromy {worst_m:.2e} of max |M|, multipliers {worst_mu:.2e}, below 0.5 {worst_small:.2e}"
    );
}
