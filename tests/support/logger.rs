//! The one decoder of logger calls, shared by the FMU support (`fmu.rs`) and the
//! call-sequence harness (`reliability/host.rs`, also built into the fuzz target, which has
//! no `fmi` crate: hence a file of its own).

use std::ffi::CStr;
use std::os::raw::c_char;

/// The texts of one logger call: instance name, category, format, and the message (the
/// argument when the format is "%s", else the format itself); NULL reads as "<NULL>".
///
/// # Safety
/// Each pointer is NULL or a NUL-terminated string, as the FMU passes them.
pub unsafe fn log_texts(
    instance: *const c_char,
    category: *const c_char,
    format: *const c_char,
    argument: *const c_char,
) -> [String; 4] {
    let text = |p: *const c_char| {
        if p.is_null() {
            "<NULL>".to_owned()
        } else {
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    let format = text(format);
    let message = if format == "%s" {
        text(argument)
    } else {
        format.clone()
    };
    [text(instance), text(category), format, message]
}
