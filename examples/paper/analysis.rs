//! Signal analysis of a steady response sampled at a whole number of samples per mesh
//! period: extremes and RMS, derivatives for the phase portraits, the amplitude spectrum,
//! the Poincare (stroboscopic) section and what it says about periodicity.
//!
//! Everything here works on plain slices so that it can be checked on synthetic signals
//! whose answers are known in closed form.

/// Largest minus smallest value (0 for an empty slice).
pub fn peak_to_peak(signal: &[f64]) -> f64 {
    if signal.is_empty() {
        return 0.0;
    }
    let (lo, hi) = min_max(signal);
    hi - lo
}

/// (smallest, largest) value; (0, 0) for an empty slice.
pub fn min_max(signal: &[f64]) -> (f64, f64) {
    if signal.is_empty() {
        return (0.0, 0.0);
    }
    signal
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        })
}

pub fn mean(signal: &[f64]) -> f64 {
    if signal.is_empty() {
        return 0.0;
    }
    signal.iter().sum::<f64>() / signal.len() as f64
}

/// Root mean square of the signal itself (not about its mean): for a force this is the
/// load a fatigue or a bearing calculation sees.
pub fn rms(signal: &[f64]) -> f64 {
    if signal.is_empty() {
        return 0.0;
    }
    (signal.iter().map(|v| v * v).sum::<f64>() / signal.len() as f64).sqrt()
}

/// The signal minus the straight line through its means over successive mesh periods. A
/// wheel's rotation contains the rigid rolling of the pair, which grows without bound; its
/// vibration is what is left. Fitting the per-period means, not the samples, keeps a
/// periodic vibration out of the fitted slope (a sine correlates with t over a window).
pub fn remove_rolling(time: &[f64], signal: &[f64], samples_per_period: usize) -> Vec<f64> {
    let n = signal.len().min(time.len());
    let spp = samples_per_period.max(1);
    let periods = n / spp;
    if periods < 2 {
        let m = mean(&signal[..n]);
        return signal[..n].iter().map(|v| v - m).collect();
    }
    let period_means: Vec<(f64, f64)> = (0..periods)
        .map(|k| {
            (
                mean(&time[k * spp..(k + 1) * spp]),
                mean(&signal[k * spp..(k + 1) * spp]),
            )
        })
        .collect();
    let t_mean = period_means.iter().map(|p| p.0).sum::<f64>() / periods as f64;
    let x_mean = period_means.iter().map(|p| p.1).sum::<f64>() / periods as f64;
    let (mut covariance, mut variance) = (0.0, 0.0);
    for (t, x) in &period_means {
        covariance += (t - t_mean) * (x - x_mean);
        variance += (t - t_mean).powi(2);
    }
    let slope = covariance / variance;
    (0..n)
        .map(|i| signal[i] - x_mean - slope * (time[i] - t_mean))
        .collect()
}

/// Derivative of a uniformly sampled signal: fourth-order central differences inside,
/// second-order one-sided differences at the two ends of the window. At 64 samples per
/// mesh period the fifth mesh harmonic is differentiated to 0.2 %.
pub fn derivative(signal: &[f64], step: f64) -> Vec<f64> {
    let n = signal.len();
    let mut rate = vec![0.0; n];
    if n < 5 {
        for (i, r) in rate.iter_mut().enumerate() {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
            if b > a {
                *r = (signal[b] - signal[a]) / ((b - a) as f64 * step);
            }
        }
        return rate;
    }
    for i in 2..n - 2 {
        rate[i] = (signal[i - 2] - 8.0 * signal[i - 1] + 8.0 * signal[i + 1] - signal[i + 2])
            / (12.0 * step);
    }
    for i in [0, 1] {
        rate[i] = (-3.0 * signal[i] + 4.0 * signal[i + 1] - signal[i + 2]) / (2.0 * step);
    }
    for i in [n - 2, n - 1] {
        rate[i] = (3.0 * signal[i] - 4.0 * signal[i - 1] + signal[i - 2]) / (2.0 * step);
    }
    rate
}

/// Single-sided amplitude spectrum of a real signal, mean removed, rectangular window.
/// Over a whole number of mesh periods every mesh harmonic falls exactly on a bin, so a
/// harmonic of amplitude A shows as A without leakage.
pub struct Spectrum {
    /// Frequency of bin k: k / (N step).
    pub frequency: Vec<f64>,
    /// Amplitude of the sinusoid at that frequency (same unit as the signal).
    pub amplitude: Vec<f64>,
}

pub fn amplitude_spectrum(signal: &[f64], step: f64) -> Spectrum {
    let n = signal.len();
    if n < 2 {
        return Spectrum {
            frequency: vec![0.0],
            amplitude: vec![0.0],
        };
    }
    let m = mean(signal);
    let mut buffer: Vec<rustfft::num_complex::Complex<f64>> = signal
        .iter()
        .map(|&v| rustfft::num_complex::Complex::new(v - m, 0.0))
        .collect();
    rustfft::FftPlanner::new()
        .plan_fft_forward(n)
        .process(&mut buffer);
    let bins = n / 2 + 1;
    let resolution = 1.0 / (n as f64 * step);
    let frequency = (0..bins).map(|k| k as f64 * resolution).collect();
    let amplitude = (0..bins)
        .map(|k| {
            // The Nyquist bin (even n) and the mean have no mirror image to fold in.
            let fold = if k == 0 || (n.is_multiple_of(2) && k == n / 2) {
                1.0
            } else {
                2.0
            };
            fold * buffer[k].norm() / n as f64
        })
        .collect();
    Spectrum {
        frequency,
        amplitude,
    }
}

/// Amplitudes of mesh harmonics 1..=count, given the number of mesh periods the spectrum's
/// window spans (harmonic h sits in bin h * periods).
pub fn harmonic_amplitudes(spectrum: &Spectrum, periods: usize, count: usize) -> Vec<f64> {
    (1..=count)
        .map(|h| spectrum.amplitude.get(h * periods).copied().unwrap_or(0.0))
        .collect()
}

/// Share of the signal's variance carried by the mesh harmonics. Close to 1 for a
/// response locked to the mesh (period 1); sub-harmonics and broadband content lower it.
pub fn harmonic_power_fraction(spectrum: &Spectrum, periods: usize) -> f64 {
    let total: f64 = spectrum.amplitude.iter().skip(1).map(|a| a * a).sum();
    if total == 0.0 || periods == 0 {
        return 1.0;
    }
    let on_harmonics: f64 = spectrum
        .amplitude
        .iter()
        .enumerate()
        .skip(1)
        .filter(|(k, _)| k % periods == 0)
        .map(|(_, a)| a * a)
        .sum();
    on_harmonics / total
}

/// Sample indices of the Poincare section: one sample per mesh period, at the starts of
/// the periods after the first, so that every section's velocity is a central difference
/// (the window's two ends have only one-sided ones).
pub fn poincare_indices(samples: usize, samples_per_period: usize) -> Vec<usize> {
    let spp = samples_per_period.max(1);
    (spp..samples.saturating_sub(2)).step_by(spp).collect()
}

/// What the Poincare section says about the motion.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Motion {
    /// The section repeats every `n` mesh periods (1: locked to the mesh).
    Periodic(usize),
    /// No repetition within the longest period looked for: quasi-periodic or chaotic.
    NotPeriodic,
}

impl Motion {
    pub fn describe(self) -> String {
        match self {
            Motion::Periodic(1) => "period-1 (locked to the mesh)".to_string(),
            Motion::Periodic(n) => format!("period-{n} ({n} mesh periods)"),
            Motion::NotPeriodic => "not periodic (quasi-periodic or chaotic)".to_string(),
        }
    }
}

/// The longest repetition looked for in the Poincare section.
pub const LONGEST_PERIOD: usize = 8;

/// Classifies the Poincare points (position, velocity): the smallest n such that every
/// point lies within `tolerance` of the point n sections later, each coordinate measured
/// against its own spread over the points' trajectory (`position_scale`,
/// `velocity_scale`, e.g. the peak-to-peak values of the whole signal).
pub fn classify_motion(
    points: &[(f64, f64)],
    position_scale: f64,
    velocity_scale: f64,
    tolerance: f64,
) -> Motion {
    let ps = if position_scale > 0.0 {
        position_scale
    } else {
        1.0
    };
    let vs = if velocity_scale > 0.0 {
        velocity_scale
    } else {
        1.0
    };
    for n in 1..=LONGEST_PERIOD {
        if points.len() < 2 * n + 1 {
            break;
        }
        let repeats = points.windows(n + 1).all(|w| {
            let (a, b) = (w[0], w[n]);
            let d = (((a.0 - b.0) / ps).powi(2) + ((a.1 - b.1) / vs).powi(2)).sqrt();
            d <= tolerance
        });
        if repeats {
            return Motion::Periodic(n);
        }
    }
    Motion::NotPeriodic
}

/// Fraction of samples whose contact state equals `state` (1 drive side, 0 separated,
/// -1 back side).
pub fn fraction_in_state(contact: &[f64], state: i32) -> f64 {
    if contact.is_empty() {
        return 0.0;
    }
    contact
        .iter()
        .filter(|&&c| c.round() as i32 == state)
        .count() as f64
        / contact.len() as f64
}

/// Number of changes of contact state between consecutive samples.
pub fn state_changes(contact: &[f64]) -> usize {
    contact
        .windows(2)
        .filter(|w| w[0].round() as i32 != w[1].round() as i32)
        .count()
}
