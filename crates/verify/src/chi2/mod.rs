//! The chi-square goodness-of-fit test of any sampler of directions against its density (the
//! method of Mitsuba 3's `chi2.py` and pbrt-v4's `bsdfs_test.cpp`), in explicit phases, with
//! expected counts integrated accurately and the power of every verdict.
//!
//! A [`Chi2Test`] takes any [`DirectionSampler`] — a BRDF at a fixed `wo` through
//! [`brdf::sampler::BrdfAt`], an environment light, a microfacet model's visible normals — and
//! a [`Chart`], the mapping from the sphere to cells. Its phases can be called and inspected
//! one by one:
//!
//! 1. [`Chi2Test::histogram`] — draws in parallel chunks, one PCG64 stream per chunk of
//!    65 536 draws (the counts do not depend on the number of threads); one bin more counts
//!    the draws that returned `None`, and draws with a non-finite direction are counted apart
//!    (they fail the test).
//! 2. [`Chi2Test::expected_counts`] — N·∫_cell pdf dω per cell, to 1 % of √E (so more
//!    accurately as N grows), on the sampler's grid when it has one, and the failure bin
//!    N·(1 − ∫ pdf) from the integration engine (see the `expected` module).
//! 3. [`Chi2Test::statistic`] — bins with expected count < 5 pooled (smallest first); Pearson's
//!    statistic; p = P(χ²_dof > statistic) (statrs); the test passes when p ≥ the Šidák level
//!    1 − (1 − α)^{1/k} for k tests. It fails outright, with the reason, on draws in cells
//!    where ∫ pdf = 0, non-finite directions, a NaN/∞ pdf, ∫ pdf > 1, or too few samples
//!    for the cells (fewer than two bins, or the pooled cells holding over half the draws).
//!    Every verdict carries its [`Power`]: the smallest total variation and lobe-width error
//!    it would have rejected with probability 0.99 (see the `power` module).
//!
//! [`Chi2Test::run`] runs the three. The chart is chosen from the sampler's hints
//! ([`Chi2Test::new`]) or given ([`Chi2Config::chart`], [`Chi2Test::with_chart`]).
//!
//! ```
//! use brdf::sampler::BrdfAt;
//! use brdf::{Phong, PhongNormalization, Rgb};
//! use verify::chi2::{ChartKind, Chi2Config, Chi2Test};
//! let model = Phong::new(200.0, Rgb::ONE, PhongNormalization::Lobe).unwrap();
//! let at = BrdfAt::new(&model, glam::DVec3::Z);
//! let test = Chi2Test::new(&at, &Chi2Config { samples: 100_000, ..Chi2Config::default() })?;
//! assert_eq!(test.chart().kind(), ChartKind::Lobe); // a sharp lobe: rings about its axis
//! let outcome = test.run();
//! assert!(outcome.passed, "{outcome:?}");
//! let power = outcome.power.unwrap();
//! assert!(power.total_variation < 0.05 && power.width_relative_error.unwrap() < 0.05);
//! # Ok::<(), verify::chi2::Chi2Error>(())
//! ```

mod chart;
mod expected;
mod histogram;
mod power;
mod statistic;

pub use chart::{Chart, ChartKind};
pub use expected::{ExpectedCounts, expected_counts, expected_counts_given};
pub use histogram::{CHUNK, Histogram, chunk_rng, histogram};
pub use power::{POWER, Power, noncentral_chi2_sf, noncentrality_for_power, width_flux};

use std::f64::consts::FRAC_PI_2;

use brdf::sampler::DirectionSampler;
use glam::DVec3;
use serde::Serialize;

use crate::integrate::{Domain, Integral, NonFinite, Trap, discover_peak};

/// Parameters of one chi-square test.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Chi2Config {
    /// Rings of the chart (bands in cos θ for the equal-area chart).
    pub rows: usize,
    /// Sectors per ring (in φ).
    pub cols: usize,
    /// Samples drawn.
    pub samples: u64,
    /// Seed (PCG64, one stream per chunk of 65536 samples: the result does not depend on the
    /// number of threads).
    pub seed: u64,
    /// Overall significance level α.
    pub significance: f64,
    /// Number of tests the level is shared among (Šidák correction).
    pub tests: usize,
    /// The chart; `None` chooses it from the sampler's hints (see [`Chi2Test::new`]).
    pub chart: Option<ChartKind>,
}

impl Default for Chi2Config {
    fn default() -> Self {
        Chi2Config {
            rows: 50,
            cols: 100,
            samples: 1_000_000,
            seed: 1,
            significance: 0.01,
            tests: 1,
            chart: None,
        }
    }
}

/// A sampler's lobe hint narrower than this (radians; a cosⁿ lobe with n > 8) chooses the
/// lobe chart: 50 × 100 equal-area cells of 4π/5000 sr leave a cosⁿ lobe of solid angle
/// ≈ 2π/n only ~2500/n cells.
pub const LOBE_CHART_MAX_WIDTH: f64 = 0.35;

/// A test that cannot be set up.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Chi2Error {
    /// A parameter out of range.
    #[error("chi-square test: {0}")]
    Config(String),
    /// The grid chart was asked for a sampler without a grid.
    #[error("chi-square test: the grid chart needs a sampler with a grid ({0} has none)")]
    NoGrid(String),
}

/// The outcome of one test.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Chi2Outcome {
    /// The sampler's name.
    pub sampler: String,
    /// The chart of the cells.
    pub chart: ChartKind,
    /// Samples drawn.
    pub samples: u64,
    /// Draws that returned `None`.
    pub failed_draws: u64,
    /// The chi-square statistic (NaN when the test failed before computing it).
    pub statistic: f64,
    /// Degrees of freedom (bins after pooling − 1).
    pub dof: usize,
    /// P(χ²_dof > statistic).
    pub p_value: f64,
    /// The per-test level after the Šidák correction.
    pub threshold: f64,
    /// The verdict.
    pub passed: bool,
    /// Why it failed outright (before any statistics), if it did.
    pub reason: Option<String>,
    /// ∫ pdf over the sphere (integration engine).
    pub pdf_integral: f64,
    /// Its error estimate.
    pub pdf_integral_error: f64,
    /// True when ∫ pdf was not known accurately enough for the failure bin: the test was then
    /// made conditional on the number of successful draws.
    pub conditional: bool,
    /// Bins used after pooling.
    pub bins: usize,
    /// Cells pooled together because their expected count was below 5.
    pub pooled_cells: usize,
    /// Rings of the chart.
    pub rows: usize,
    /// Sectors per ring.
    pub cols: usize,
    /// What the test could have seen, when it computed a statistic.
    pub power: Option<Power>,
    /// Observed counts per cell, row-major (row 0 at the chart's axis).
    #[serde(skip)]
    pub observed: Vec<f64>,
    /// Expected counts per cell (scaled to the successful draws when conditional).
    #[serde(skip)]
    pub expected: Vec<f64>,
}

/// One chi-square test of a sampler on a chart, in phases (see the module documentation).
pub struct Chi2Test<'a> {
    sampler: &'a dyn DirectionSampler,
    config: Chi2Config,
    chart: Chart,
    /// The axis about which the lobe-width power is stated.
    width_axis: Option<DVec3>,
    /// ∫ pdf over the sphere when the caller computed it (see [`Chi2Test::with_pdf_integral`]).
    pdf_integral: Option<Result<Integral, NonFinite>>,
}

impl<'a> Chi2Test<'a> {
    /// The test of `sampler` with the chart of `config.chart`, or when that is `None` the one
    /// its hints suggest: a grid → [`ChartKind::Grid`]; a lobe narrower than
    /// [`LOBE_CHART_MAX_WIDTH`] → [`ChartKind::Lobe`]; otherwise [`ChartKind::EqualArea`].
    /// A sampler without a lobe hint (a user's model) has its lobe found by a scan of its pdf,
    /// and that lobe chooses the chart as a hint would, so that a sharp lobe is tested on
    /// cells that resolve it (on the equal-area cells a lobe of exponent 1000 leaves about 30
    /// cells after pooling); the lobe and equal-count charts are built about it (about +z
    /// when none is found).
    pub fn new(sampler: &'a dyn DirectionSampler, config: &Chi2Config) -> Result<Self, Chi2Error> {
        validate(config)?;
        let (rows, cols) = (config.rows, config.cols);
        let hint = sampler.lobe();
        let needs_lobe = match config.chart {
            Some(ChartKind::Lobe | ChartKind::EqualCount) => true,
            Some(ChartKind::EqualArea | ChartKind::Grid) => false,
            None => sampler.grid().is_none(),
        };
        let found = if needs_lobe {
            hint.or_else(|| {
                let pdf = |w: DVec3| sampler.pdf(w);
                discover_peak(&Trap::new(&pdf), Domain::Sphere)
            })
        } else {
            hint
        };
        let kind = config.chart.unwrap_or(match (sampler.grid(), found) {
            (Some(_), _) => ChartKind::Grid,
            (None, Some(h)) if h.width < LOBE_CHART_MAX_WIDTH => ChartKind::Lobe,
            _ => ChartKind::EqualArea,
        });
        let (chart, axis) = match kind {
            ChartKind::EqualArea => (Chart::equal_area(rows, cols), hint.map(|h| h.axis)),
            ChartKind::Grid => {
                let grid = sampler.grid().ok_or_else(|| Chi2Error::NoGrid(sampler.name()))?;
                (Chart::grid(&grid, rows * cols), hint.map(|h| h.axis))
            }
            ChartKind::Lobe => {
                let h = found.unwrap_or(brdf::LobeHint::round(DVec3::Z, FRAC_PI_2));
                (Chart::lobe(h, rows, cols), found.map(|h| h.axis))
            }
            ChartKind::EqualCount => {
                let (axis, width) = found.map_or((DVec3::Z, FRAC_PI_2), |h| (h.axis, h.width));
                let pdf = |w: DVec3| sampler.pdf(w);
                (Chart::equal_count(&pdf, axis, width, rows, cols), found.map(|h| h.axis))
            }
        };
        Ok(Chi2Test { sampler, config: *config, chart, width_axis: axis, pdf_integral: None })
    }

    /// The test of `sampler` on a chart of the caller's (`config.rows`, `cols` and `chart` are
    /// then unused). The lobe-width power is stated about the sampler's lobe axis, if any.
    pub fn with_chart(
        sampler: &'a dyn DirectionSampler,
        config: &Chi2Config,
        chart: Chart,
    ) -> Result<Self, Chi2Error> {
        validate(config)?;
        let width_axis = sampler.lobe().map(|h| h.axis);
        Ok(Chi2Test { sampler, config: *config, chart, width_axis, pdf_integral: None })
    }

    /// The test with ∫ pdf over the sphere already computed by the engine (the same integral
    /// [`expected_counts`] would compute: `verify` computes it once for `pdf_normalization` and
    /// `sampling`); ignored on the grid chart, whose cells sum to it.
    pub fn with_pdf_integral(self, integral: Result<Integral, NonFinite>) -> Self {
        Chi2Test { pdf_integral: Some(integral), ..self }
    }

    /// The chart of the cells.
    pub fn chart(&self) -> &Chart {
        &self.chart
    }

    /// The configuration.
    pub fn config(&self) -> &Chi2Config {
        &self.config
    }

    /// Phase 1: the histogram of the draws (see [`histogram`]).
    pub fn histogram(&self) -> Histogram {
        histogram(self.sampler, &self.chart, self.config.samples, self.config.seed)
    }

    /// Phase 2: the expected counts (see [`expected_counts`]). With the histogram's cell
    /// counts, cells where the pdf looks 0 and no draw landed are not integrated.
    pub fn expected_counts(&self, observed: Option<&Histogram>) -> ExpectedCounts {
        expected_counts_given(
            self.sampler,
            &self.chart,
            self.config.samples,
            observed.map(|h| h.cells.as_slice()),
            self.pdf_integral,
        )
    }

    /// Phase 3: pooling, the statistic, the verdict and its power.
    pub fn statistic(&self, observed: &Histogram, expected: &ExpectedCounts) -> Chi2Outcome {
        statistic::evaluate(self, observed, expected)
    }

    /// The three phases.
    pub fn run(&self) -> Chi2Outcome {
        let h = self.histogram();
        let e = self.expected_counts(Some(&h));
        self.statistic(&h, &e)
    }
}

fn validate(c: &Chi2Config) -> Result<(), Chi2Error> {
    if c.rows < 2 || c.cols < 1 {
        return Err(Chi2Error::Config(format!(
            "{} × {} cells: at least 2 rows and 1 column",
            c.rows, c.cols
        )));
    }
    if c.samples == 0 {
        return Err(Chi2Error::Config("0 samples".into()));
    }
    if !(c.significance > 0.0 && c.significance < 1.0) {
        return Err(Chi2Error::Config(format!(
            "significance {}: must be in (0, 1)",
            c.significance
        )));
    }
    Ok(())
}

/// Runs the test of `sampler` with the chart `config` asks for (see [`Chi2Test::new`]).
pub fn chi2_test(
    sampler: &dyn DirectionSampler,
    config: &Chi2Config,
) -> Result<Chi2Outcome, Chi2Error> {
    Ok(Chi2Test::new(sampler, config)?.run())
}

#[cfg(test)]
mod tests;
