//! The power balance with sliding friction (docs/model.md section 12): the work of the
//! torques equals the change of the stored energy plus the work of the dampers and of
//! the friction, less the mesh excitation's, for every contact law.

use double_helical_gear::model::mesh::N_SWITCHES;
use double_helical_gear::model::{
    ContactLaw, FrictionLaw, GearModel, GearSystem, MeshStiffness, Params, TorqueRamp, Torques,
    N_STATES,
};
use double_helical_gear::solver::{Event, Integrator, OdeSystem, Settings};
use std::f64::consts::PI;

/// A gear system whose accepted steps are integrated for the power balance: 5-point
/// Gauss-Legendre over each step's continuous extension, and the jumps of the stored
/// energy at the switches of the contact modes (a `noTension` release lets go of its
/// spring's energy).
#[derive(Clone)]
struct Balance<'a, const E: usize> {
    gear: GearSystem<'a, E, true>,
    torques: Torques,
    /// Work of the torques, dissipated in dampers and friction, work of the excitation,
    /// energy released at switches, and the motor's work (J).
    work: [f64; 5],
}

const GAUSS5: [(f64, f64); 5] = [
    (0.0, 0.568_888_888_888_888_9),
    (-0.538_469_310_105_683, 0.478_628_670_499_366_5),
    (0.538_469_310_105_683, 0.478_628_670_499_366_5),
    (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
    (0.906_179_845_938_664, 0.236_926_885_056_189_1),
];

impl<const E: usize> OdeSystem<N_STATES> for Balance<'_, E> {
    const N_EVENTS: usize = E;

    fn rhs(&self, t: f64, y: &[f64; N_STATES], dydt: &mut [f64; N_STATES]) {
        self.gear.rhs(t, y, dydt)
    }

    fn events(&self, t: f64, y: &[f64; N_STATES], g: &mut [f64]) {
        self.gear.events(t, y, g)
    }

    fn events_and_rates(&self, t: f64, y: &[f64; N_STATES], g: &mut [f64], r: &mut [f64]) {
        self.gear.events_and_rates(t, y, g, r)
    }

    fn event_states(&self) -> usize {
        self.gear.event_states()
    }

    fn switch(&mut self, t: f64, y: &[f64; N_STATES], events: &[Event]) -> Option<u32> {
        let model = self.gear.model;
        let before = model.stored_energy(self.gear.modes(), t, y);
        let changed = self.gear.switch(t, y, events);
        self.work[3] += before - model.stored_energy(self.gear.modes(), t, y);
        changed
    }

    fn observes(&self) -> bool {
        true
    }

    fn observe(
        &mut self,
        a: f64,
        b: f64,
        _end: &[f64; N_STATES],
        at: &dyn Fn(f64) -> [f64; N_STATES],
    ) {
        let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
        let (model, modes, spur) = (self.gear.model, self.gear.modes(), self.gear.spur());
        for (x, w) in GAUSS5 {
            let t = mid + half * x;
            let y = at(t);
            let p = model.power_flows(modes, spur, t, &y, self.torques);
            let input = model.mesh_powers(modes, spur, t, &y, self.torques).input;
            for (acc, v) in self.work.iter_mut().zip([
                p.torques,
                -(p.dampers + p.friction),
                p.excitation,
                0.0,
                input,
            ]) {
                *acc += w * half * v;
            }
        }
    }
}

/// The balance's residual over `t_end` in units of the motor's work, and that work.
fn residual(params: Params, torques: Torques, t_end: f64) -> (f64, f64, [f64; 5]) {
    let model = GearModel::new(params).unwrap();
    let y0 = model.initial_state(torques).unwrap();
    let settings = Settings {
        rtol: 1e-10,
        scale: model.error_scales(torques),
        h_max: 0.0,
        h_min: 0.0,
        max_steps_per_call: 0,
    };
    let mut integrator = Integrator::new(settings, 0.0, y0).unwrap();
    let start = GearSystem::new(&model, TorqueRamp::constant(torques), 0.0, &y0);
    let e0 = model.stored_energy(start.modes(), 0.0, &y0);
    let mut sys = Balance::<N_SWITCHES> {
        gear: start.with_events(),
        torques,
        work: [0.0; 5],
    };
    integrator
        .advance_to(&mut sys, t_end, &mut |_, _| {})
        .unwrap();
    let y1 = integrator.state_at_time();
    let e1 = model.stored_energy(sys.gear.modes(), t_end, &y1);
    let w = sys.work;
    let error = (e1 - e0) - (w[0] + w[1] + w[2] - w[3]);
    (error / w[4], w[4], w)
}

fn friction_everywhere(law: ContactLaw, speed: f64) -> Params {
    Params {
        speed,
        contact_law: law,
        friction_law: FrictionLaw::Constant,
        // Every damper on: the pinion's axial support too.
        xi_pz: 0.008,
        ..Params::default()
    }
}

#[test]
fn power_balance_holds_with_every_loss_for_every_contact_law() {
    let laws = [
        ContactLaw::Paper,
        ContactLaw::KelvinVoigt,
        ContactLaw::NoTension,
    ];
    for law in laws {
        let cases = [
            ("6700 rpm", 6700.0 * PI / 30.0, Torques::default()),
            (
                "rattle",
                700.0,
                Torques {
                    motor: 10.0,
                    load: 30.0,
                },
            ),
        ];
        for (name, speed, torques) in cases {
            let (relative, input, w) = residual(friction_everywhere(law, speed), torques, 0.01);
            println!(
                "{law:?}, {name}: motor work {input:.4} J, torques {:.4} J, dissipated {:.4} J, \
                 excitation {:.4} J, released {:.3e} J, residual {relative:.2e} of the motor's work",
                w[0], -w[1], w[2], w[3]
            );
            assert!(relative.abs() < 1e-6, "{law:?}, {name}: {relative:e}");
            // Friction took a real share: the balance is not the dampers' alone.
            assert!(-w[1] > 1e-3 * input, "{law:?}, {name}: {w:?}");
        }
    }
}

#[test]
fn the_iso_law_balances_too_under_either_stiffness() {
    for stiffness in [MeshStiffness::Given, MeshStiffness::Iso6336] {
        let params = Params {
            friction_law: FrictionLaw::Iso14179,
            mesh_stiffness: stiffness,
            ..friction_everywhere(ContactLaw::Paper, 6700.0 * PI / 30.0)
        };
        let (relative, input, w) = residual(params, Torques::default(), 0.01);
        println!(
            "iso14179, {stiffness:?}: residual {relative:.2e}, dissipated {:.4} J",
            -w[1]
        );
        assert!(relative.abs() < 1e-6, "{stiffness:?}: {relative:e}");
        assert!(-w[1] > 1e-3 * input, "{stiffness:?}: {w:?}");
    }
}
