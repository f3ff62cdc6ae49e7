//! RANSAC for a rigid transform from putative correspondences: the robust-fitting baseline of
//! Parra Bustos et al., "A Practical Maximum Clique Algorithm for Matching with Pairwise
//! Constraints" (2019), Sec. 5, "Comparison against RANSAC".
//!
//! Fischler & Bolles, "Random Sample Consensus", CACM 1981, specialised to 3-D rigid motion:
//! - a minimal sample is 3 distinct pairs, drawn uniformly (SplitMix64 from `seed`, so the
//!   result is a function of the input and the seed);
//! - its transform is the closed-form fit of [`procrustes`](super::procrustes) (Arun et al.
//!   1987 with Umeyama's guard); a collinear or coincident sample gives no model and is skipped;
//! - the consensus set is the pairs with `‖R sᵢ + t − dᵢ‖ ≤ inlier_threshold`;
//! - adaptive stopping: after a larger consensus set of size `k` among `n`, the number of
//!   samples needed is `⌈log(1 − p) / log(1 − (k/n)³)⌉`, `p` = `confidence` (0.99 in the
//!   paper): with that many samples the probability of never drawing an all-inlier sample is
//!   below `1 − p`;
//! - a final least-squares fit on the best consensus set; the reported inliers are the pairs
//!   within the threshold of that fit.
//!
//! Optional pre-check ([`RansacSettings::precheck`]): a sample whose three pairwise distances
//! differ between the clouds by more than `2 · inlier_threshold` is rejected before any
//! model is fitted or counted. Three pairs that are inliers of one rigid motion within the
//! threshold always pass (triangle inequality), so the pre-check never rejects a sample the
//! stopping rule counts on; rejected samples still count as iterations. It only saves the
//! O(n) consensus count of samples that could not be all-inlier.

use super::procrustes::{check_pairs, fit};
use super::{GeometryError, Rigid};
use crate::clique::SplitMix64;
use crate::monitor::Monitor;
use nalgebra::Vector3;
use std::time::Instant;

/// Settings of [`ransac`].
#[derive(Clone, Debug, PartialEq)]
pub struct RansacSettings {
    /// Largest residual `‖R s + t − d‖` of an inlier, in the points' units. No default (it
    /// depends on the data); finite and > 0.
    pub inlier_threshold: f64,
    /// Probability `p` that at least one all-inlier sample is drawn, for the adaptive stop.
    /// Default 0.99 (Parra Bustos et al. 2019, Sec. 5); in (0, 1).
    pub confidence: f64,
    /// Most samples drawn, whatever the stopping rule asks. Default 1,000,000; ≥ 1.
    pub max_iterations: usize,
    /// Seed of the sampler. Default 0.
    pub seed: u64,
    /// Reject samples whose pairwise distances disagree by more than twice the threshold
    /// before counting their consensus (see the module documentation). Default true.
    pub precheck: bool,
}

impl RansacSettings {
    /// The defaults with the given inlier threshold.
    pub fn new(inlier_threshold: f64) -> RansacSettings {
        RansacSettings {
            inlier_threshold,
            confidence: 0.99,
            max_iterations: 1_000_000,
            seed: 0,
            precheck: true,
        }
    }

    /// Checks every field against its documented range.
    ///
    /// # Errors
    /// [`GeometryError::InvalidSetting`] naming the first field out of range.
    pub fn validate(&self) -> Result<(), GeometryError> {
        let bad = |name, value: String, expected| {
            Err(GeometryError::InvalidSetting {
                name,
                value,
                expected,
            })
        };
        if !(self.inlier_threshold.is_finite() && self.inlier_threshold > 0.0) {
            return bad(
                "inlier_threshold",
                self.inlier_threshold.to_string(),
                "finite and > 0",
            );
        }
        if !(self.confidence > 0.0 && self.confidence < 1.0) {
            return bad("confidence", self.confidence.to_string(), "in (0, 1)");
        }
        if self.max_iterations == 0 {
            return bad("max_iterations", "0".into(), ">= 1");
        }
        Ok(())
    }
}

/// The outcome of [`ransac`].
#[derive(Clone, Debug, PartialEq)]
pub struct RansacResult {
    /// The estimate `T_target_source`, fitted on the best consensus set.
    pub transform: Rigid,
    /// Indices of the pairs within `inlier_threshold` of `transform`, increasing.
    pub inliers: Vec<usize>,
    /// Samples drawn (including those rejected by the pre-check or degenerate).
    pub iterations: usize,
    /// Samples whose model was fitted and counted.
    pub models: usize,
    /// Whether the confidence stopping rule ended the loop (false: `max_iterations` did).
    pub converged: bool,
    /// Wall-clock time.
    pub seconds: f64,
}

/// Samples needed for confidence `p` when a fraction `w` of the pairs are inliers:
/// `⌈log(1 − p) / log(1 − w³)⌉` (`usize::MAX` when `w³` underflows to 0).
fn needed_samples(p: f64, w: f64) -> usize {
    let all_inlier = w * w * w;
    if all_inlier >= 1.0 {
        return 1;
    }
    let denominator = (-all_inlier).ln_1p();
    if denominator == 0.0 {
        return usize::MAX;
    }
    let k = ((1.0 - p).ln() / denominator).ceil();
    if k >= usize::MAX as f64 {
        usize::MAX
    } else {
        k.max(1.0) as usize
    }
}

/// A uniform index in `0..n` (Lemire's multiply-shift; the bias is below `n / 2⁶⁴`).
fn index(rng: &mut SplitMix64, n: usize) -> usize {
    ((rng.next_u64() as u128 * n as u128) >> 64) as usize
}

/// Three distinct uniform indices in `0..n` (`n >= 3`): the second and third are drawn from
/// the remaining `n - 1` and `n - 2` and shifted past the ones already taken.
fn sample3(rng: &mut SplitMix64, n: usize) -> [usize; 3] {
    let a = index(rng, n);
    let mut b = index(rng, n - 1);
    b += usize::from(b >= a);
    let (lo, hi) = (a.min(b), a.max(b));
    let mut c = index(rng, n - 2);
    c += usize::from(c >= lo);
    c += usize::from(c >= hi);
    [a, b, c]
}

fn dist(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    (Vector3::from(*a) - Vector3::from(*b)).norm()
}

fn consensus(t: &Rigid, src: &[[f64; 3]], dst: &[[f64; 3]], threshold2: f64) -> usize {
    src.iter()
        .zip(dst)
        .filter(|(s, d)| {
            (Vector3::from(t.apply(**s)) - Vector3::from(**d)).norm_squared() <= threshold2
        })
        .count()
}

/// Estimates `T_target_source` from putative pairs `dst[i] ≈ T src[i]`, most of which may be
/// outliers, by RANSAC with 3-point samples and the confidence stopping rule (see the module
/// documentation).
///
/// # Arguments
/// - `src`, `dst`: the pairs.
/// - `settings`: threshold, confidence, iteration cap, seed, pre-check.
///
/// # Errors
/// [`GeometryError::InvalidSetting`]; the input errors of
/// [`estimate_rigid`](super::estimate_rigid) (fewer than 3 pairs, lengths differ, NaN/inf);
/// [`GeometryError::Degenerate`] if no sample gave a model with at least 3 inliers within
/// `max_iterations` (e.g. all points collinear), so there is no transform to report.
///
/// # Complexity
/// O(n) per counted sample, at most `max_iterations` samples; O(n) memory.
///
/// # Example
/// ```
/// use accord_core::geometry::{ransac, RansacSettings, Rigid};
/// let truth = Rigid::from_axis_angle([1.0, 1.0, 0.0], 0.8, [0.1, 0.2, 0.3]);
/// let src: Vec<[f64; 3]> = (0..40).map(|i| [i as f64, (i * i % 11) as f64, (i % 5) as f64]).collect();
/// let mut dst = truth.apply_all(&src);
/// for (k, d) in dst.iter_mut().enumerate().filter(|(k, _)| k % 2 == 0) {
///     *d = [k as f64 * 7.0 % 13.0, 50.0 - k as f64, 3.0]; // half are outliers
/// }
/// let r = ransac(&src, &dst, &RansacSettings::new(1e-6)).unwrap();
/// assert_eq!(r.inliers.len(), 20);
/// assert!((r.transform.rotation - truth.rotation).abs().max() < 1e-9);
/// ```
pub fn ransac(
    src: &[[f64; 3]],
    dst: &[[f64; 3]],
    settings: &RansacSettings,
) -> Result<RansacResult, GeometryError> {
    ransac_monitored(src, dst, settings, &Monitor::new())
}

/// [`ransac`] that gives up with [`GeometryError::Stopped`] when `monitor` is stopped (polled
/// before every sample).
///
/// # Errors
/// As [`ransac`], and [`GeometryError::Stopped`].
pub fn ransac_monitored(
    src: &[[f64; 3]],
    dst: &[[f64; 3]],
    settings: &RansacSettings,
    monitor: &Monitor,
) -> Result<RansacResult, GeometryError> {
    let start = Instant::now();
    settings.validate()?;
    check_pairs(src, dst)?;
    let n = src.len();
    let threshold2 = settings.inlier_threshold * settings.inlier_threshold;
    let pair_tolerance = 2.0 * settings.inlier_threshold;
    let mut rng = SplitMix64::new(settings.seed);
    let mut best: Option<(Rigid, usize)> = None;
    let mut needed = settings.max_iterations;
    let (mut iterations, mut models) = (0, 0);
    while iterations < needed.min(settings.max_iterations) {
        if monitor.is_stopped() {
            return Err(GeometryError::Stopped);
        }
        iterations += 1;
        let sample = sample3(&mut rng, n);
        let [a, b, c] = sample;
        if settings.precheck {
            let consistent = [(a, b), (a, c), (b, c)].iter().all(|&(i, j)| {
                (dist(&src[i], &src[j]) - dist(&dst[i], &dst[j])).abs() <= pair_tolerance
            });
            if !consistent {
                continue;
            }
        }
        let s = sample.map(|i| src[i]);
        let d = sample.map(|i| dst[i]);
        let Ok(t) = fit(&s, &d, |_| 1.0) else {
            continue;
        };
        models += 1;
        let count = consensus(&t, src, dst, threshold2);
        if best.as_ref().is_none_or(|&(_, k)| count > k) {
            best = Some((t, count));
            needed = needed_samples(settings.confidence, count as f64 / n as f64);
        }
    }
    let converged = iterations >= needed;
    let best_t = match best {
        Some((t, k)) if k >= 3 => t,
        _ => {
            return Err(GeometryError::Degenerate(format!(
                "no sample of {iterations} gave a transform with at least 3 inliers"
            )))
        }
    };
    let within = |t: &Rigid| -> Vec<bool> {
        src.iter()
            .zip(dst)
            .map(|(s, d)| {
                (Vector3::from(t.apply(*s)) - Vector3::from(*d)).norm_squared() <= threshold2
            })
            .collect()
    };
    let mask = within(&best_t);
    // The consensus set of a 3-point model can itself be degenerate (collinear); then the
    // sample's own transform is the answer.
    let transform = fit(src, dst, |i| if mask[i] { 1.0 } else { 0.0 }).unwrap_or(best_t);
    let inliers = within(&transform)
        .into_iter()
        .enumerate()
        .filter_map(|(i, ok)| ok.then_some(i))
        .collect();
    Ok(RansacResult {
        transform,
        inliers,
        iterations,
        models,
        converged,
        seconds: start.elapsed().as_secs_f64(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn needed_samples_matches_the_formula() {
        // w = 0.5: log(0.01) / log(1 - 1/8) = 34.49 -> 35.
        assert_eq!(needed_samples(0.99, 0.5), 35);
        assert_eq!(needed_samples(0.99, 1.0), 1);
        // w = 0.01: about 4.6 million samples.
        let k = needed_samples(0.99, 0.01);
        assert!((4_600_000..4_610_000).contains(&k), "{k}");
        assert_eq!(needed_samples(0.99, 0.0), usize::MAX);
    }

    #[test]
    fn samples_are_distinct_and_in_range() {
        let mut rng = SplitMix64::new(5);
        for n in [3usize, 4, 10] {
            let mut seen = vec![0usize; n];
            for _ in 0..3000 {
                let [a, b, c] = sample3(&mut rng, n);
                for i in [a, b, c] {
                    seen[i] += 1;
                }
                assert!(a < n && b < n && c < n);
                assert!(a != b && a != c && b != c, "{a} {b} {c}");
            }
            // Uniform: each index is in a sample with probability 3/n.
            let want = 9000.0 / n as f64;
            assert!(
                seen.iter().all(|&k| (k as f64 - want).abs() < 0.15 * want),
                "{seen:?}"
            );
        }
    }

    #[test]
    fn settings_are_validated() {
        let ok = RansacSettings::new(0.1);
        assert!(ok.validate().is_ok());
        for bad in [
            RansacSettings {
                inlier_threshold: 0.0,
                ..ok.clone()
            },
            RansacSettings {
                confidence: 1.0,
                ..ok.clone()
            },
            RansacSettings {
                confidence: f64::NAN,
                ..ok.clone()
            },
            RansacSettings {
                max_iterations: 0,
                ..ok.clone()
            },
        ] {
            assert!(matches!(
                bad.validate(),
                Err(GeometryError::InvalidSetting { .. })
            ));
        }
    }
}
