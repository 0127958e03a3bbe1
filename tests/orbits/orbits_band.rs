//! The band of scattered Poincare points below the resonance near 4900 rpm
//! (docs/orbits.md section 8, "The scattered band"): the continuation's Neimark-Sacker
//! points against a brute-force down sweep through `Simulation`.

use crate::support::*;
use double_helical_gear::model::ContactLaw;
use double_helical_gear::orbits::BifurcationKind;

/// The sweep's speed step (rpm), its first speed and its number of points.
const STEP: f64 = 25.0;
const FIRST: f64 = 5000.0;
const POINTS: usize = 21;

/// The paper's case (`paper` law, time phase): the period-1 branch continued down from
/// 4950 rpm loses its stability first at two Neimark-Sacker points, where two complex
/// pairs (the helices' in-phase and anti-phase ones) leave the unit circle within one
/// step, located one rank of modulus at a time: each with a pair on the circle to 1e-6,
/// the first between 4900 and 4925 rpm, no other bifurcation before them. A down sweep
/// (5000 to 4500 rpm, 25 rpm apart, 300 periods settled, 100 recorded) is periodic
/// above it (the Poincare points of the left mesh's deflection within 1e-5 b_n of one
/// another) and scattered from the first sweep speed below it (by more than 1e-2 b_n)
/// until it falls onto the lower branch above the fold at 4514.6 rpm (measured: the
/// Neimark-Sacker points at 4913.347 and 4908.483 rpm, |mu| - 1 of 3e-9 and 6e-9,
/// multipliers 0.768010 +- 0.640438i and 0.771381 +- 0.636374i; the sweep periodic at
/// 4925 rpm, spread 9.3e-8 b_n, scattered from 4900 to 4575 rpm, 2.7e-2 to 1.1e-1 b_n,
/// periodic again from 4550 rpm, 7.5e-7 b_n).
#[test]
fn scattered_band_begins_at_a_neimark_sacker_point() {
    let rpm = RPM;
    let (continuation, first) = paper_start(4480.0, 4960.0, 150, 4950.0, false);
    let speeds: Vec<f64> = (0..POINTS).map(|k| FIRST - STEP * k as f64).collect();
    let (branch, points) = std::thread::scope(|scope| {
        let down = scope.spawn(|| sweep(&speeds, 1000, 300, 100));
        let branch = continuation.follow(first, 1);
        (branch, down.join().unwrap())
    });
    for b in &branch.bifurcations {
        println!(
            "{:?} at {:.3} rpm, located {}, mu {:.6} {:+.6}i, |mu| - 1 = {:.1e}",
            b.kind,
            b.speed / rpm,
            b.point.is_some(),
            b.multiplier.re,
            b.multiplier.im,
            b.multiplier.norm() - 1.0
        );
    }
    let b_n = paper(FIRST, ContactLaw::Paper).b_n;
    let spreads: Vec<f64> = points
        .iter()
        .map(|p| {
            let (lo, hi) = p
                .poincare
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
                    (l.min(x), h.max(x))
                });
            (hi - lo) / b_n
        })
        .collect();
    for (s, spread) in speeds.iter().zip(&spreads) {
        println!("sweep at {s} rpm: Poincare spread {spread:.2e} b_n");
    }

    let tori: Vec<_> = branch.bifurcations.iter().take(2).collect();
    assert!(
        tori.iter()
            .all(|b| b.kind == BifurcationKind::NeimarkSacker),
        "{:?}",
        branch
            .bifurcations
            .iter()
            .map(|b| b.kind)
            .collect::<Vec<_>>()
    );
    for ns in &tori {
        let p = ns.point.as_ref().expect("located");
        let on_circle = p
            .orbit
            .multipliers
            .iter()
            .filter(|m| m.im.abs() > 1e-6)
            .map(|m| (m.norm() - 1.0).abs())
            .fold(f64::INFINITY, f64::min);
        assert!(on_circle < 1e-6, "{on_circle:e}");
        assert!((ns.multiplier.norm() - 1.0).abs() < 1e-6);
    }
    let first_ns = tori[0].speed / rpm;
    assert!((4900.0..4925.0).contains(&first_ns), "{first_ns}");
    assert!(tori[1].speed / rpm < first_ns);

    // The sweep: periodic above the first Neimark-Sacker point, scattered from the
    // first speed below it, periodic again on the lower branch above the fold.
    let below = speeds.iter().position(|&s| s < first_ns).unwrap();
    assert!(spreads[..below].iter().all(|&s| s < 1e-5), "{spreads:?}");
    let end = (below..POINTS)
        .find(|&k| spreads[k] < 1e-5)
        .expect("the band ends");
    assert!(end > below + 1, "{spreads:?}");
    assert!(spreads[below..end].iter().all(|&s| s > 1e-2), "{spreads:?}");
    assert!(spreads[end..].iter().all(|&s| s < 1e-5), "{spreads:?}");
    assert!(speeds[end] > 4514.6, "{}", speeds[end]);
    println!(
        "band from {} to {} rpm; back on a periodic orbit at {} rpm",
        speeds[below],
        speeds[end - 1],
        speeds[end]
    );
}
