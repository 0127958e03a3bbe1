//! fmi2Get/Set/FreeFMUstate and their serialization: an fmi2FMUstate is a boxed `Run`
//! of the core (a clone of the instance's), serialized in the core's envelope.

use super::guard::with_instance;
use crate::fmi::{self, refuse, Run, Status, ANY_BUT_FATAL};
use fmi_sys::fmi2::*;

/// Stores `saved` in `*state`: a new box, or the one the host passed back for reuse.
///
/// # Safety
/// `*state` is NULL or an FMU state of this library not yet freed.
unsafe fn store(state: *mut fmi2FMUstate, saved: Run) {
    unsafe {
        if (*state).is_null() {
            *state = Box::into_raw(Box::new(saved)) as fmi2FMUstate;
        } else {
            *(*state as *mut Run) = saved;
        }
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    const F: &str = "fmi2GetFMUstate";
    unsafe {
        with_instance(c, F, ANY_BUT_FATAL, |instance| {
            if state.is_null() {
                return refuse(instance, F, "FMUstate is NULL");
            }
            store(state, instance.save());
            Status::Ok
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    const F: &str = "fmi2SetFMUstate";
    unsafe {
        with_instance(c, F, ANY_BUT_FATAL, |instance| {
            if state.is_null() {
                return refuse(instance, F, "FMUstate is NULL");
            }
            let result = instance.restore(&*(state as *const Run));
            fmi::answer(instance, F, result)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: &str = "fmi2FreeFMUstate";
    unsafe {
        with_instance(c, F, ANY_BUT_FATAL, |instance| {
            if state.is_null() {
                return refuse(instance, F, "FMUstate is NULL");
            }
            if !(*state).is_null() {
                drop(Box::from_raw(*state as *mut Run));
                *state = std::ptr::null_mut();
            }
            Status::Ok
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    const F: &str = "fmi2SerializedFMUstateSize";
    unsafe {
        with_instance(c, F, ANY_BUT_FATAL, |instance| {
            if state.is_null() || size.is_null() {
                return refuse(instance, F, "FMUstate or size is NULL");
            }
            *size = fmi::serialize(&*(state as *const Run)).len();
            Status::Ok
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    state: fmi2FMUstate,
    serialized: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    const F: &str = "fmi2SerializeFMUstate";
    unsafe {
        with_instance(c, F, ANY_BUT_FATAL, |instance| {
            if state.is_null() || serialized.is_null() {
                return refuse(instance, F, "FMUstate or serializedState is NULL");
            }
            let bytes = fmi::serialize(&*(state as *const Run));
            if size < bytes.len() {
                let message = format!("size {size} is less than the {} bytes needed", bytes.len());
                return refuse(instance, F, &message);
            }
            std::ptr::copy_nonoverlapping(bytes.as_ptr(), serialized as *mut u8, bytes.len());
            Status::Ok
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serialized: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: &str = "fmi2DeSerializeFMUstate";
    unsafe {
        with_instance(c, F, ANY_BUT_FATAL, |instance| {
            if serialized.is_null() || state.is_null() {
                return refuse(instance, F, "serializedState or FMUstate is NULL");
            }
            let bytes = std::slice::from_raw_parts(serialized as *const u8, size);
            match fmi::deserialize(bytes) {
                Ok(saved) => {
                    store(state, saved);
                    Status::Ok
                }
                Err(message) => refuse(instance, F, &format!("refused: {message}")),
            }
        })
    }
}
