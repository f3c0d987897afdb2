//! The Lyapunov check on hand-made samples: tolerance relative to V(0), NaN never passes.

use conav::C64;
use conav::mission::LyapunovCheck;
use conav::sim::Sample;

fn samples(values: &[f64]) -> Vec<Sample> {
    values
        .iter()
        .enumerate()
        .map(|(j, &v)| Sample {
            t: j as f64,
            x: C64::new(0.0, 0.0),
            v: C64::new(0.0, 0.0),
            phi: v,
            lyapunov: v,
        })
        .collect()
}

#[test]
fn increases_beyond_the_tolerance_fail() {
    let ok = LyapunovCheck::of(&samples(&[1.0, 0.5, 0.25, 0.25]), 1e-10);
    assert!(ok.non_increasing, "{ok:?}");
    assert_eq!(
        (ok.samples, ok.max_increase, ok.max_increase_at),
        (4, 0.0, 3)
    );

    let tiny = LyapunovCheck::of(&samples(&[1.0, 0.5, 0.5 + 5e-11, 0.1]), 1e-10);
    assert!(tiny.non_increasing, "within 1e-10·V(0): {tiny:?}");

    let bad = LyapunovCheck::of(&samples(&[1.0, 0.5, 0.6, 0.1]), 1e-10);
    assert!(!bad.non_increasing, "{bad:?}");
    assert_eq!(bad.max_increase_at, 2);
    assert!((bad.max_increase - 0.1).abs() < 1e-15, "{bad:?}");
    assert_eq!(bad.tolerance, 1e-10);
}

#[test]
fn nan_and_short_runs() {
    let nan = LyapunovCheck::of(&samples(&[1.0, f64::NAN, 0.1]), 1e-10);
    assert!(!nan.non_increasing && nan.max_increase.is_nan(), "{nan:?}");
    let one = LyapunovCheck::of(&samples(&[0.7]), 1e-10);
    assert!(one.non_increasing && one.max_increase == 0.0, "{one:?}");
}
