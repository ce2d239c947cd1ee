//! The paper's Table I (simulation RMSE of position, m, mean and standard
//! deviation over 10 runs), for side-by-side comparison in reports.

/// One row of the paper's Table I.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperRow {
    /// Case name (`cpc_fig8_2.5g`, ...).
    pub case: &'static str,
    /// Standard NMPC: mean RMSE (m).
    pub standard_mean: f64,
    /// Standard NMPC: standard deviation (m).
    pub standard_std: f64,
    /// LoL-NMPC: mean RMSE (m).
    pub lol_mean: f64,
    /// LoL-NMPC: standard deviation (m).
    pub lol_std: f64,
    /// The paper's gain (%).
    pub gain_percent: f64,
}

/// Table I of the paper ("RMSE for trajectory tracking in simulations").
pub const PAPER_TABLE: [PaperRow; 18] = [
    row("cpc_fig8_2.5g", 0.456, 0.013, 0.370, 0.008, 18.85),
    row("cpc_fig8_3.5g", 0.662, 0.050, 0.477, 0.018, 27.94),
    row("cpc_fig8_slanted_2.5g", 0.457, 0.007, 0.373, 0.011, 18.38),
    row("cpc_fig8_slanted_3.5g", 0.650, 0.010, 0.489, 0.036, 24.76),
    row("cpc_hypotrochoid_2.5g", 0.441, 0.014, 0.384, 0.016, 12.92),
    row("cpc_hypotrochoid_3.5g", 0.577, 0.036, 0.472, 0.017, 18.19),
    row("pmm_fig8_2.5g", 0.393, 0.012, 0.321, 0.009, 18.32),
    row("pmm_fig8_3.5g", 0.538, 0.009, 0.422, 0.014, 21.56),
    row("pmm_fig8_slanted_2.5g", 0.405, 0.010, 0.314, 0.008, 22.46),
    row("pmm_fig8_slanted_3.5g", 0.567, 0.016, 0.437, 0.016, 22.92),
    row("pmm_hypotrochoid_2.5g", 0.401, 0.011, 0.322, 0.011, 19.70),
    row("pmm_hypotrochoid_3.5g", 0.551, 0.013, 0.433, 0.016, 21.41),
    row("poly_fig8_2.5g", 0.210, 0.005, 0.153, 0.004, 27.14),
    row("poly_fig8_3.5g", 0.300, 0.011, 0.226, 0.006, 24.66),
    row("poly_fig8_slanted_2.5g", 0.216, 0.008, 0.153, 0.007, 29.16),
    row("poly_fig8_slanted_3.5g", 0.299, 0.006, 0.224, 0.011, 25.08),
    row("poly_hypotrochoid_2.5g", 0.209, 0.005, 0.150, 0.006, 28.22),
    row("poly_hypotrochoid_3.5g", 0.271, 0.006, 0.217, 0.007, 19.92),
];

/// The paper's average gain over the 18 cases (%).
pub const PAPER_AVERAGE_GAIN: f64 = 22.31;

/// The paper's largest gain (%).
pub const PAPER_MAX_GAIN: f64 = 29.16;

const fn row(case: &'static str, standard_mean: f64, standard_std: f64, lol_mean: f64, lol_std: f64, gain_percent: f64) -> PaperRow {
    PaperRow { case, standard_mean, standard_std, lol_mean, lol_std, gain_percent }
}

/// The paper's row for `case`, if it has one.
pub fn paper_row(case: &str) -> Option<&'static PaperRow> {
    PAPER_TABLE.iter().find(|row| row.case == case)
}
