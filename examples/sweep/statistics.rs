//! What one sweep point reports: its Poincare points (the mesh state once per mesh
//! period) and the statistics of its recording window, from uniform samples.

use double_helical_gear::model::Outputs;

/// The mesh state of both helices at one Poincare time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoincarePoint {
    /// Mesh periods since the start of the recording window.
    pub period: usize,
    pub time: f64,
    /// delta_i, normal mesh deflection before backlash (m), [left, right].
    pub deflection: [f64; 2],
    /// Its rate (m/s), [left, right].
    pub deflection_rate: [f64; 2],
}

impl PoincarePoint {
    pub fn from_outputs(period: usize, out: &Outputs) -> Self {
        PoincarePoint {
            period,
            time: out.time,
            deflection: out.mesh.map(|m| m.deflection),
            deflection_rate: out.mesh.map(|m| m.deflection_rate),
        }
    }
}

/// Statistics of one helix over the recording window.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HelixStatistics {
    /// Root mean square of the normal mesh force F_i (N).
    pub rms_force: f64,
    /// Largest F_i (N).
    pub max_force: f64,
    /// Dynamic factor: the largest F_i over the static force F_st,i.
    pub dynamic_factor: f64,
    /// Fraction of the samples with the teeth separated (contact state 0).
    pub contact_loss_fraction: f64,
    /// Fraction of the samples in back-side contact (contact state -1).
    pub back_side_fraction: f64,
}

/// Running sums over the samples of a window.
#[derive(Clone, Debug, Default)]
pub struct Accumulator {
    samples: usize,
    sum_force_squared: [f64; 2],
    max_force: [f64; 2],
    static_force: [f64; 2],
    separated: [usize; 2],
    back_side: [usize; 2],
}

impl Accumulator {
    pub fn add(&mut self, out: &Outputs) {
        if self.samples == 0 {
            self.max_force = [f64::NEG_INFINITY; 2];
        }
        self.samples += 1;
        for (i, mesh) in out.mesh.iter().enumerate() {
            self.sum_force_squared[i] += mesh.force * mesh.force;
            self.max_force[i] = self.max_force[i].max(mesh.force);
            self.static_force[i] = mesh.static_force;
            match mesh.contact {
                0 => self.separated[i] += 1,
                -1 => self.back_side[i] += 1,
                _ => {}
            }
        }
    }

    /// [left, right]; `None` without samples.
    pub fn finish(&self) -> Option<[HelixStatistics; 2]> {
        if self.samples == 0 {
            return None;
        }
        let n = self.samples as f64;
        Some(std::array::from_fn(|i| HelixStatistics {
            rms_force: (self.sum_force_squared[i] / n).sqrt(),
            max_force: self.max_force[i],
            dynamic_factor: self.max_force[i] / self.static_force[i],
            contact_loss_fraction: self.separated[i] as f64 / n,
            back_side_fraction: self.back_side[i] as f64 / n,
        }))
    }
}
