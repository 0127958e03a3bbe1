//! `fmi2_companion_exports!(Model)`: the FMI 2.0 common and Co-Simulation functions of
//! one companion FMU, exported under their standard names from the crate that invokes it
//! (companions/motor, companions/load; docs/decisions.md, "Companion FMUs"). Each is a
//! call of the generic function in `crate::fmi2::companion`; each signature is checked
//! against the header's `fmi2XxxTYPE`.

#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_companion_forward {
    ($model:ty; $($name:ident: $header:ident ($($arg:ident: $ty:ty),*) -> $ret:ty => $body:expr;)*) => {
        $(
            #[no_mangle]
            pub unsafe extern "C" fn $name($($arg: $ty),*) -> $ret {
                #[allow(unused_unsafe)]
                unsafe { $body }
            }
            const _: $header = Some($name);
        )*
    };
}

/// Exports the FMI 2.0 Co-Simulation functions of the companion model `$model`.
#[macro_export]
macro_rules! fmi2_companion_exports {
    ($model:ty) => {
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        mod fmi2_exports {
            use super::*;
            use $crate::fmi::{GET_VALUES, SET_VALUES};
            use $crate::fmi2::companion as c;
            use $crate::fmi_sys::fmi2::*;
            type M = $model;
            const NO_STATE: &str = "FMU states are not provided (canGetAndSetFMUstate=false)";
            const NO_DERIVATIVES: &str =
                "derivatives are not provided (canInterpolateInputs=false, maxOutputDerivativeOrder=0, providesDirectionalDerivative=false)";
            const NO_STATUS: &str = "only fmi2GetRealStatus(fmi2LastSuccessfulTime) is provided";
            $crate::__fmi2_companion_forward! { M;
                fmi2GetTypesPlatform: fmi2GetTypesPlatformTYPE () -> *const ::std::os::raw::c_char => c"default".as_ptr();
                fmi2GetVersion: fmi2GetVersionTYPE () -> *const ::std::os::raw::c_char => c"2.0".as_ptr();
                fmi2SetDebugLogging: fmi2SetDebugLoggingTYPE (i: fmi2Component, on: fmi2Boolean, n: usize, cat: *const fmi2String) -> fmi2Status => c::set_debug_logging::<M>(i, on, n, cat);
                fmi2Instantiate: fmi2InstantiateTYPE (name: fmi2String, ty: fmi2Type, guid: fmi2String, res: fmi2String, f: *const fmi2CallbackFunctions, _v: fmi2Boolean, on: fmi2Boolean) -> fmi2Component => c::instantiate::<M>(c::InstantiateArgs { instance_name: name, fmu_type: ty, fmu_guid: guid, fmu_resource_location: res, functions: f, logging_on: on });
                fmi2FreeInstance: fmi2FreeInstanceTYPE (i: fmi2Component) -> () => c::free_instance::<M>(i);
                fmi2SetupExperiment: fmi2SetupExperimentTYPE (i: fmi2Component, td: fmi2Boolean, tol: fmi2Real, t0: fmi2Real, sd: fmi2Boolean, t1: fmi2Real) -> fmi2Status => c::setup_experiment::<M>(i, td, tol, t0, sd, t1);
                fmi2EnterInitializationMode: fmi2EnterInitializationModeTYPE (i: fmi2Component) -> fmi2Status => c::enter_initialization_mode::<M>(i);
                fmi2ExitInitializationMode: fmi2ExitInitializationModeTYPE (i: fmi2Component) -> fmi2Status => c::exit_initialization_mode::<M>(i);
                fmi2Terminate: fmi2TerminateTYPE (i: fmi2Component) -> fmi2Status => c::terminate::<M>(i);
                fmi2Reset: fmi2ResetTYPE (i: fmi2Component) -> fmi2Status => c::reset::<M>(i);
                fmi2GetReal: fmi2GetRealTYPE (i: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2Real) -> fmi2Status => c::get_real::<M>(i, vr, n, v);
                fmi2GetInteger: fmi2GetIntegerTYPE (i: fmi2Component, _vr: *const fmi2ValueReference, n: usize, _v: *mut fmi2Integer) -> fmi2Status => c::no_variables_of_type::<M>(i, "fmi2GetInteger", GET_VALUES, n);
                fmi2GetBoolean: fmi2GetBooleanTYPE (i: fmi2Component, _vr: *const fmi2ValueReference, n: usize, _v: *mut fmi2Boolean) -> fmi2Status => c::no_variables_of_type::<M>(i, "fmi2GetBoolean", GET_VALUES, n);
                fmi2GetString: fmi2GetStringTYPE (i: fmi2Component, _vr: *const fmi2ValueReference, n: usize, _v: *mut fmi2String) -> fmi2Status => c::no_variables_of_type::<M>(i, "fmi2GetString", GET_VALUES, n);
                fmi2SetReal: fmi2SetRealTYPE (i: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2Real) -> fmi2Status => c::set_real::<M>(i, vr, n, v);
                fmi2SetInteger: fmi2SetIntegerTYPE (i: fmi2Component, _vr: *const fmi2ValueReference, n: usize, _v: *const fmi2Integer) -> fmi2Status => c::no_variables_of_type::<M>(i, "fmi2SetInteger", SET_VALUES, n);
                fmi2SetBoolean: fmi2SetBooleanTYPE (i: fmi2Component, _vr: *const fmi2ValueReference, n: usize, _v: *const fmi2Boolean) -> fmi2Status => c::no_variables_of_type::<M>(i, "fmi2SetBoolean", SET_VALUES, n);
                fmi2SetString: fmi2SetStringTYPE (i: fmi2Component, _vr: *const fmi2ValueReference, n: usize, _v: *const fmi2String) -> fmi2Status => c::no_variables_of_type::<M>(i, "fmi2SetString", SET_VALUES, n);
                fmi2GetFMUstate: fmi2GetFMUstateTYPE (i: fmi2Component, _s: *mut fmi2FMUstate) -> fmi2Status => c::not_provided::<M>(i, "fmi2GetFMUstate", NO_STATE);
                fmi2SetFMUstate: fmi2SetFMUstateTYPE (i: fmi2Component, _s: fmi2FMUstate) -> fmi2Status => c::not_provided::<M>(i, "fmi2SetFMUstate", NO_STATE);
                fmi2FreeFMUstate: fmi2FreeFMUstateTYPE (i: fmi2Component, _s: *mut fmi2FMUstate) -> fmi2Status => c::not_provided::<M>(i, "fmi2FreeFMUstate", NO_STATE);
                fmi2SerializedFMUstateSize: fmi2SerializedFMUstateSizeTYPE (i: fmi2Component, _s: fmi2FMUstate, _n: *mut usize) -> fmi2Status => c::not_provided::<M>(i, "fmi2SerializedFMUstateSize", NO_STATE);
                fmi2SerializeFMUstate: fmi2SerializeFMUstateTYPE (i: fmi2Component, _s: fmi2FMUstate, _b: *mut fmi2Byte, _n: usize) -> fmi2Status => c::not_provided::<M>(i, "fmi2SerializeFMUstate", NO_STATE);
                fmi2DeSerializeFMUstate: fmi2DeSerializeFMUstateTYPE (i: fmi2Component, _b: *const fmi2Byte, _n: usize, _s: *mut fmi2FMUstate) -> fmi2Status => c::not_provided::<M>(i, "fmi2DeSerializeFMUstate", NO_STATE);
                fmi2GetDirectionalDerivative: fmi2GetDirectionalDerivativeTYPE (i: fmi2Component, _u: *const fmi2ValueReference, _nu: usize, _k: *const fmi2ValueReference, _nk: usize, _dk: *const fmi2Real, _du: *mut fmi2Real) -> fmi2Status => c::not_provided::<M>(i, "fmi2GetDirectionalDerivative", NO_DERIVATIVES);
                fmi2SetRealInputDerivatives: fmi2SetRealInputDerivativesTYPE (i: fmi2Component, _vr: *const fmi2ValueReference, _n: usize, _o: *const fmi2Integer, _v: *const fmi2Real) -> fmi2Status => c::not_provided::<M>(i, "fmi2SetRealInputDerivatives", NO_DERIVATIVES);
                fmi2GetRealOutputDerivatives: fmi2GetRealOutputDerivativesTYPE (i: fmi2Component, _vr: *const fmi2ValueReference, _n: usize, _o: *const fmi2Integer, _v: *mut fmi2Real) -> fmi2Status => c::not_provided::<M>(i, "fmi2GetRealOutputDerivatives", NO_DERIVATIVES);
                fmi2DoStep: fmi2DoStepTYPE (i: fmi2Component, t: fmi2Real, h: fmi2Real, _no_prior: fmi2Boolean) -> fmi2Status => c::do_step::<M>(i, t, h);
                fmi2CancelStep: fmi2CancelStepTYPE (i: fmi2Component) -> fmi2Status => c::not_provided::<M>(i, "fmi2CancelStep", "steps are synchronous (canRunAsynchronuously=false)");
                fmi2GetStatus: fmi2GetStatusTYPE (i: fmi2Component, _k: fmi2StatusKind, _v: *mut fmi2Status) -> fmi2Status => c::not_provided::<M>(i, "fmi2GetStatus", NO_STATUS);
                fmi2GetRealStatus: fmi2GetRealStatusTYPE (i: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Real) -> fmi2Status => c::get_real_status::<M>(i, k, v);
                fmi2GetIntegerStatus: fmi2GetIntegerStatusTYPE (i: fmi2Component, _k: fmi2StatusKind, _v: *mut fmi2Integer) -> fmi2Status => c::not_provided::<M>(i, "fmi2GetIntegerStatus", NO_STATUS);
                fmi2GetBooleanStatus: fmi2GetBooleanStatusTYPE (i: fmi2Component, _k: fmi2StatusKind, _v: *mut fmi2Boolean) -> fmi2Status => c::not_provided::<M>(i, "fmi2GetBooleanStatus", NO_STATUS);
                fmi2GetStringStatus: fmi2GetStringStatusTYPE (i: fmi2Component, _k: fmi2StatusKind, _v: *mut fmi2String) -> fmi2Status => c::not_provided::<M>(i, "fmi2GetStringStatus", NO_STATUS);
            }
        }
    };
}
