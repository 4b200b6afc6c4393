//! What a run keeps of its samples: every output sample, or, for long runs,
//! the samples decimated min/max of the contact force (so no peak or dip of
//! the force is lost) to a bounded count; and, at full resolution, the
//! largest force in each sleeper bay, from which the force events of a long
//! run are found. Memory grows with the output asked for (the decimated
//! series, one record a bay), not with the number of integrator steps or
//! output samples.
//!
//! Shared by the fast model ([`super::MovingTrack::simulate_with`]) and the
//! FE reference ([`crate::reference`]).

use super::{Series, SimError};
use serde::{Deserialize, Serialize};

/// What a run keeps of its output samples.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct OutputOptions {
    /// At most this many samples in the series (≥ 4): above it, each bucket
    /// of consecutive samples keeps only the samples of its smallest and its
    /// largest contact force, in order. `None` keeps every sample.
    pub max_points: Option<usize>,
}

/// The smallest `max_points` accepted (two buckets of a minimum and a
/// maximum).
pub const MIN_OUTPUT_POINTS: usize = 4;

/// The largest contact force in one sleeper bay, at full resolution (every
/// output sample and every integrator step end).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BayPeak {
    /// Bay index k: the bay from the sleeper at k·L to the one at (k+1)·L.
    pub bay: i64,
    /// Where the largest force occurred, m.
    pub x_m: f64,
    /// The largest force, N.
    pub force_n: f64,
}

/// One sample at the output grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub t_s: f64,
    /// Contact position, m.
    pub x_m: f64,
    /// Wheel displacement, m.
    pub wheel_m: f64,
    /// Rail displacement under the wheel, m.
    pub rail_m: f64,
    /// Irregularity, m.
    pub r_m: f64,
    /// Contact force, N.
    pub force_n: f64,
}

impl Sample {
    fn first_non_finite(&self) -> Option<&'static str> {
        [
            ("x_m", self.x_m),
            ("wheel_m", self.wheel_m),
            ("rail_m", self.rail_m),
            ("irregularity_m", self.r_m),
            ("force_n", self.force_n),
        ]
        .into_iter()
        .find(|(_, v)| !v.is_finite())
        .map(|(f, _)| f)
    }
}

/// How many output samples one bucket of the decimation spans, for `n`
/// samples kept to at most `max_points` (each bucket keeps its smallest and
/// largest force): 1, no decimation, when they fit.
pub fn bucket_len(max_points: Option<usize>, n: usize) -> usize {
    match max_points {
        Some(m) if n > m => n.div_ceil((m / 2).max(1)),
        _ => 1,
    }
}

/// Records a run's output: the (possibly decimated) series and the bay
/// peaks. Feed it every output sample in order ([`Recorder::sample`]) and
/// every other full-resolution point ([`Recorder::point`]).
#[derive(Debug)]
pub struct Recorder {
    series: Series,
    bucket: usize,
    in_bucket: usize,
    lo: Option<Sample>,
    hi: Option<Sample>,
    bay_m: f64,
    peaks: Vec<BayPeak>,
    non_finite: Option<(&'static str, f64)>,
}

impl Recorder {
    /// A recorder for a run of `expected` output samples on bays of
    /// `bay_m` (sleepers at k·L).
    pub fn new(options: &OutputOptions, expected: usize, bay_m: f64) -> Result<Self, SimError> {
        if let Some(m) = options.max_points.filter(|&m| m < MIN_OUTPUT_POINTS) {
            return Err(SimError::InvalidParameter {
                field: "output.max_points",
                value: m as f64,
                reason: "must be at least 4",
            });
        }
        let bucket = bucket_len(options.max_points, expected);
        let kept = if bucket == 1 {
            expected
        } else {
            2 * expected.div_ceil(bucket)
        };
        let series = Series {
            x_m: Vec::with_capacity(kept),
            t_s: Vec::with_capacity(kept),
            wheel_m: Vec::with_capacity(kept),
            rail_m: Vec::with_capacity(kept),
            irregularity_m: Vec::with_capacity(kept),
            force_n: Vec::with_capacity(kept),
        };
        Ok(Self {
            series,
            bucket,
            in_bucket: 0,
            lo: None,
            hi: None,
            bay_m,
            peaks: Vec::new(),
            non_finite: None,
        })
    }

    /// Whether the series is decimated (fewer samples than the output grid).
    pub fn decimated(&self) -> bool {
        self.bucket > 1
    }

    /// A full-resolution point that is not an output sample (an integrator
    /// step end): counts for the bay peaks only.
    pub fn point(&mut self, x_m: f64, force_n: f64) {
        let bay = (x_m / self.bay_m).floor();
        if !bay.is_finite() || !force_n.is_finite() {
            return;
        }
        let bay = bay as i64;
        match self.peaks.last_mut() {
            Some(p) if p.bay == bay => {
                if force_n > p.force_n {
                    p.x_m = x_m;
                    p.force_n = force_n;
                }
            }
            _ => self.peaks.push(BayPeak { bay, x_m, force_n }),
        }
    }

    /// The next output sample.
    pub fn sample(&mut self, s: Sample) {
        if self.non_finite.is_none()
            && let Some(field) = s.first_non_finite()
        {
            self.non_finite = Some((field, s.t_s));
        }
        self.point(s.x_m, s.force_n);
        if self.bucket == 1 {
            self.push(&s);
            return;
        }
        // NaN compares false: a non-finite force is caught above anyway.
        if self.lo.is_none_or(|l| s.force_n < l.force_n) {
            self.lo = Some(s);
        }
        if self.hi.is_none_or(|h| s.force_n > h.force_n) {
            self.hi = Some(s);
        }
        self.in_bucket += 1;
        if self.in_bucket == self.bucket {
            self.flush();
        }
    }

    fn flush(&mut self) {
        let (lo, hi) = (self.lo.take(), self.hi.take());
        self.in_bucket = 0;
        match (lo, hi) {
            (Some(a), Some(b)) if a.x_m == b.x_m => self.push(&a),
            (Some(a), Some(b)) => {
                let (first, second) = if a.x_m < b.x_m { (a, b) } else { (b, a) };
                self.push(&first);
                self.push(&second);
            }
            (Some(a), None) | (None, Some(a)) => self.push(&a),
            (None, None) => {}
        }
    }

    fn push(&mut self, s: &Sample) {
        let series = &mut self.series;
        series.t_s.push(s.t_s);
        series.x_m.push(s.x_m);
        series.wheel_m.push(s.wheel_m);
        series.rail_m.push(s.rail_m);
        series.irregularity_m.push(s.r_m);
        series.force_n.push(s.force_n);
    }

    /// The series and the bay peaks; an error if a sample was not finite.
    pub fn finish(mut self) -> Result<(Series, Vec<BayPeak>), SimError> {
        if let Some((field, t_s)) = self.non_finite {
            return Err(SimError::NonFiniteResult { field, t_s });
        }
        self.flush();
        Ok((self.series, self.peaks))
    }
}

/// A force event of a run: a bay whose largest force is at least that of
/// both neighbouring bays (one event per impact, not one per bay it
/// spans), with the nearest sleeper.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ForceEvent {
    /// Where the force peaks, m.
    pub x_m: f64,
    /// The peak force, N.
    pub force_n: f64,
    /// The nearest sleeper's position, m (k·L).
    pub sleeper_x_m: f64,
}

/// The `count` largest force events among `peaks` (bays in order), largest
/// first. A bay is an event when its peak is ≥ the previous bay's and > the
/// next bay's (a plateau counts once); the first and last bays of the run
/// compare with their one neighbour.
pub fn force_events(peaks: &[BayPeak], bay_m: f64, count: usize) -> Vec<ForceEvent> {
    // The `count` largest kept in order as they come (no general sort: a
    // few events of many bays, and a smaller page module).
    let mut events: Vec<ForceEvent> = Vec::with_capacity(count + 1);
    for k in 0..peaks.len() {
        let f = peaks[k].force_n;
        let before = k == 0 || f >= peaks[k - 1].force_n;
        let after = k + 1 == peaks.len() || f > peaks[k + 1].force_n;
        if !(before && after) || count == 0 {
            continue;
        }
        // After every event of at least this force (earlier ones first).
        let at = events.partition_point(|e| e.force_n >= f);
        if at < count {
            let p = peaks[k];
            events.insert(
                at,
                ForceEvent {
                    x_m: p.x_m,
                    force_n: p.force_n,
                    sleeper_x_m: (p.x_m / bay_m).round() * bay_m,
                },
            );
            events.truncate(count);
        }
    }
    events
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(k: usize, f: f64) -> Sample {
        Sample {
            t_s: k as f64,
            x_m: k as f64 * 1e-3,
            wheel_m: 0.0,
            rail_m: 0.0,
            r_m: 0.0,
            force_n: f,
        }
    }

    /// Every sample is kept below the limit; above it the series keeps each
    /// bucket's smallest and largest force, in order, and so the run's
    /// extremes, whatever their place.
    #[test]
    fn decimation_keeps_the_extremes_in_order() {
        let force =
            |k: usize| ((k as f64) * 0.37).sin() * 100.0 + if k == 7777 { 1e4 } else { 0.0 };
        let n = 10_001;
        let mut all = Recorder::new(&OutputOptions::default(), n, 0.6).unwrap();
        let mut few = Recorder::new(
            &OutputOptions {
                max_points: Some(1000),
            },
            n,
            0.6,
        )
        .unwrap();
        for k in 0..n {
            all.sample(sample(k, force(k)));
            few.sample(sample(k, force(k)));
        }
        assert!(few.decimated() && !all.decimated());
        let (a, pa) = all.finish().unwrap();
        let (b, pb) = few.finish().unwrap();
        assert_eq!(a.len(), n);
        assert!(b.len() <= 1000 && b.len() > 900, "{}", b.len());
        assert!(b.x_m.windows(2).all(|w| w[0] < w[1]));
        let max = |s: &Series| s.force_n.iter().copied().fold(f64::MIN, f64::max);
        let min = |s: &Series| s.force_n.iter().copied().fold(f64::MAX, f64::min);
        assert_eq!(max(&a), max(&b));
        assert_eq!(min(&a), min(&b));
        assert_eq!(pa, pb);
    }

    #[test]
    fn a_non_finite_sample_is_an_error_even_when_decimated_away() {
        let mut r = Recorder::new(
            &OutputOptions {
                max_points: Some(4),
            },
            100,
            0.6,
        )
        .unwrap();
        for k in 0..100 {
            let mut s = sample(k, 1.0);
            if k == 50 {
                s.rail_m = f64::NAN;
            }
            r.sample(s);
        }
        assert!(matches!(
            r.finish(),
            Err(SimError::NonFiniteResult {
                field: "rail_m",
                ..
            })
        ));
        assert!(
            Recorder::new(
                &OutputOptions {
                    max_points: Some(3)
                },
                10,
                0.6
            )
            .is_err()
        );
    }

    /// One event per impact: an impact spanning two bays counts once, at
    /// its larger bay; events are the largest first, with the nearest
    /// sleeper.
    #[test]
    fn events_are_local_maxima_of_the_bay_peaks() {
        let p = |bay: i64, x: f64, f: f64| BayPeak {
            bay,
            x_m: x,
            force_n: f,
        };
        let peaks = [
            p(0, 0.1, 100.0),
            p(1, 0.7, 101.0),
            p(2, 1.4, 150.0),
            p(3, 1.85, 140.0),
            p(4, 2.5, 100.0),
            p(5, 3.2, 120.0),
            p(6, 3.7, 100.0),
        ];
        let e = force_events(&peaks, 0.6, 10);
        let xs: Vec<f64> = e.iter().map(|e| e.x_m).collect();
        assert_eq!(xs, vec![1.4, 3.2]);
        assert!((e[0].sleeper_x_m - 1.2).abs() < 1e-12);
        assert!((e[1].sleeper_x_m - 3.0).abs() < 1e-12);
        assert_eq!(force_events(&peaks, 0.6, 1).len(), 1);
    }
}
