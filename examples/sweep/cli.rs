//! The command-line options of a point that the sweep and the operating map share
//! (docs/sweeps.md): how long it settles and records, the fixed parameters, the solver's
//! tolerance and the worker threads.

use crate::engine::Plan;
use crate::parameters;
use double_helical_gear::simulation::{SolverMethod, SolverOptions};

#[derive(clap::Args, Debug)]
pub struct Recording {
    /// Mesh periods settled before recording a point that starts from the equilibrium.
    #[arg(long, default_value_t = 1000)]
    pub first_settle_periods: usize,
    /// Mesh periods recorded per point (one Poincare point per period).
    #[arg(long, default_value_t = 150)]
    pub record_periods: usize,
    /// Samples per mesh period for the statistics.
    #[arg(long, default_value_t = 32)]
    pub samples_per_period: usize,
    /// A fixed parameter, NAME=VALUE with its FMI name (repeatable).
    #[arg(long = "set", value_parser = parameters::parse_assignment)]
    pub fixed: Vec<(String, String)>,
    /// Solver relative tolerance (solver.rtol).
    #[arg(long, default_value_t = 1e-6)]
    pub rtol: f64,
    /// The integrator (solver.method): dopri5 or exponential.
    #[arg(long, default_value = "dopri5", value_parser = parse_method)]
    pub method: SolverMethod,
    /// Worker threads (0: one per core).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
}

impl Recording {
    /// The points' plan, `settle_periods` settled before a point that continues from
    /// the previous one.
    pub fn plan(&self, settle_periods: usize) -> Plan {
        Plan {
            settle_periods,
            first_settle_periods: self.first_settle_periods,
            record_periods: self.record_periods,
            samples_per_period: self.samples_per_period,
            options: SolverOptions {
                rtol: self.rtol,
                method: self.method,
                ..SolverOptions::default()
            },
        }
    }

    /// rayon's pool with `threads` workers, when a number is given.
    pub fn set_threads(&self) -> Result<(), rayon::ThreadPoolBuildError> {
        if self.threads > 0 {
            rayon::ThreadPoolBuilder::new()
                .num_threads(self.threads)
                .build_global()?;
        }
        Ok(())
    }
}

/// `dopri5` or `exponential`, the FMI item names of `solver.method`.
fn parse_method(name: &str) -> Result<SolverMethod, String> {
    match name {
        "dopri5" => Ok(SolverMethod::Dopri5),
        "exponential" => Ok(SolverMethod::Exponential),
        other => Err(format!(
            "solver.method must be dopri5 or exponential, got {other:?}"
        )),
    }
}
