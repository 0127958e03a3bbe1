//! The options the orbits refuse (docs/orbits.md section 1): sliding friction, whose
//! terms the Jacobian of a contact mode does not have.

use crate::support::*;
use double_helical_gear::model::{ContactLaw, FrictionLaw, GearModel, Params, Torques};
use double_helical_gear::orbits::{flow, Continuation, ContinuationSettings, OrbitError, Shooting};

/// Every friction law but `none`, helical (the paper's gear) and spur (beta = 0, whose
/// lines are held between switches): shooting, the continuation and the bare flow
/// each answer `Unsupported` naming `frictionLaw` and the law; `none` is accepted.
#[test]
fn friction_is_refused() {
    let torques = Torques::default();
    for law in [FrictionLaw::Constant, FrictionLaw::Iso14179] {
        for beta in [Params::default().beta, 0.0] {
            let p = Params {
                friction_law: law,
                mu: 0.05,
                beta,
                ..paper(6700.0, ContactLaw::Paper)
            };
            let model = GearModel::loaded(p.clone(), Some(torques.motor)).unwrap();
            let name = format!("{law:?}").to_lowercase();
            let expected = OrbitError::Unsupported(format!(
                "frictionLaw = {name}: the Jacobian of the orbits has no friction terms; \
                 the orbits need frictionLaw = none"
            ));
            let shooting = Shooting::new(&model, torques).map(|_| ()).unwrap_err();
            assert_eq!(shooting, expected, "{law:?}, beta = {beta}");
            let continuation = Continuation::new(p, torques, ContinuationSettings::default())
                .map(|_| ())
                .unwrap_err();
            assert_eq!(continuation, expected, "{law:?}, beta = {beta}");
            let y0 = model.initial_state(torques).unwrap();
            let bare = flow(&model, torques, 0.0, &y0, 1e-4, 1e-9).map(|_| ());
            assert_eq!(bare.unwrap_err(), expected, "{law:?}, beta = {beta}");
            assert!(expected.to_string().contains("frictionLaw = "));
        }
    }
    let none = GearModel::loaded(paper(6700.0, ContactLaw::Paper), Some(torques.motor));
    assert!(Shooting::new(&none.unwrap(), torques).is_ok());
}
