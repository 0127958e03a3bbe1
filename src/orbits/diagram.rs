//! The bifurcation diagram in the speed or the torque level (docs/orbits.md,
//! "Continuation"): the period-1 branch from the lower end of the range, started on the
//! orbit a simulation
//! settles on, and at each located period doubling the branch of twice the period, up
//! to a largest period.

use super::branch::{BifurcationKind, Branch};
use super::continuation::Continuation;
use super::OrbitError;
use crate::simulation::{Simulation, SolverOptions};

/// Mesh periods simulated from the equilibrium before the first shooting.
const SETTLING_PERIODS: usize = 300;

impl Continuation {
    /// The state a simulation from the equilibrium reaches after `SETTLING_PERIODS`
    /// mesh periods at the parameter's `value` (rad/s or the level), at a whole number
    /// of periods (t = 0 of the forcing).
    pub fn settled(&self, value: f64) -> Result<[f64; crate::model::N_STATES], OrbitError> {
        let (params, torques) = self.at(value / self.parameter.unit());
        let failed = |e: crate::simulation::SimError| OrbitError::Solver(e.to_string());
        let options = SolverOptions {
            rtol: 1e-9,
            ..SolverOptions::default()
        };
        let mut sim = Simulation::new(params, options, torques, 0.0).map_err(failed)?;
        let period = 2.0 * std::f64::consts::PI / sim.geometry().w_h;
        sim.advance_to(SETTLING_PERIODS as f64 * period)
            .map_err(failed)?;
        Ok(sim.state())
    }

    /// The period-1 branch from the lower end of the range upwards, and the branches of
    /// period 2, 4, ... up to `max_period` born at its period doublings. `progress` is
    /// told of each branch when it is done.
    pub fn diagram(
        &self,
        max_period: usize,
        progress: &mut dyn FnMut(&Branch),
    ) -> Result<Vec<Branch>, OrbitError> {
        let from = self.settings.from;
        let guess = self.settled(from)?;
        let first = self.first_point(&guess, from, 1, true)?;
        let mut branches = vec![self.follow(first, 1)];
        progress(&branches[0]);
        let mut next = 0;
        while next < branches.len() {
            let (period, doublings): (usize, Vec<_>) = {
                let b = &branches[next];
                (
                    b.period,
                    b.bifurcations
                        .iter()
                        .enumerate()
                        .filter(|(_, f)| f.kind == BifurcationKind::PeriodDoubling)
                        .filter_map(|(i, f)| Some((i, f.point.clone()?)))
                        .collect(),
                )
            };
            let parent = next;
            next += 1;
            if 2 * period > max_period {
                continue;
            }
            // A doubling where a branch of twice the period already came back is not
            // started again: each return marks the doubling nearest to it.
            let mut visited = vec![false; doublings.len()];
            for k in 0..doublings.len() {
                if visited[k] {
                    continue;
                }
                let (bifurcation, at) = doublings[k].clone();
                match self.doubled(&at, period) {
                    Ok(start) => {
                        let mut b = self.follow(start, 2 * period);
                        b.born_at = Some((parent, bifurcation));
                        if let Some(speed) = b.returned {
                            let nearest = (0..doublings.len()).min_by(|&i, &j| {
                                let d = |i: usize| (self.value(&doublings[i].1) - speed).abs();
                                d(i).total_cmp(&d(j))
                            });
                            if let Some(i) = nearest {
                                visited[i] = true;
                            }
                        }
                        progress(&b);
                        branches.push(b);
                    }
                    Err(e) => {
                        let mut b = Branch {
                            period: 2 * period,
                            points: Vec::new(),
                            bifurcations: Vec::new(),
                            returned: None,
                            born_at: Some((parent, bifurcation)),
                            end: format!(
                                "not started at the doubling at {}: {e}",
                                self.describe(self.value(&at))
                            ),
                        };
                        progress(&b);
                        b.points.clear();
                        branches.push(b);
                    }
                }
            }
        }
        Ok(branches)
    }
}
