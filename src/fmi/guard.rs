//! The checks every exported function makes before it touches an instance: a NULL
//! component, the state machine, and panics (caught, answered with `Status::Fatal`).

use super::instance::Instance;
use super::machine::{interface_of, Allowed, Interface, ModelState, Status};
use super::table::Category;
use std::cell::{Cell, RefCell};
use std::ffi::c_void;
use std::panic::{self, AssertUnwindSafe};

thread_local! {
    static INSIDE_FMU_CALL: Cell<bool> = const { Cell::new(false) };
    static PANIC_MESSAGE: RefCell<Option<String>> = const { RefCell::new(None) };
}

/// The default panic hook prints to stderr, which an FMU must not do. This hook keeps
/// the message of a panic inside an FMI call for the instance's logger, and hands any
/// other panic (a host that links this crate as a library) to the previous hook.
///
/// The hook captures nothing (its box is zero-sized, so it allocates nothing that a
/// `dlclose` would leak); the previous hook lives in a static instead.
fn install_panic_hook() {
    type Hook = Box<dyn Fn(&panic::PanicHookInfo<'_>) + Sync + Send + 'static>;
    static PREVIOUS: std::sync::OnceLock<Hook> = std::sync::OnceLock::new();
    fn hook(info: &panic::PanicHookInfo<'_>) {
        if INSIDE_FMU_CALL.with(Cell::get) {
            PANIC_MESSAGE.with(|m| *m.borrow_mut() = Some(info.to_string()));
        } else if let Some(previous) = PREVIOUS.get() {
            previous(info);
        }
    }
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = PREVIOUS.set(panic::take_hook());
        panic::set_hook(Box::new(hook));
    });
}

/// Runs `body`, turning a panic into `Err(message)`.
pub fn catch<T>(body: impl FnOnce() -> T) -> Result<T, String> {
    install_panic_hook();
    let outer = INSIDE_FMU_CALL.with(|f| f.replace(true));
    let result = panic::catch_unwind(AssertUnwindSafe(body));
    INSIDE_FMU_CALL.with(|f| f.set(outer));
    result.map_err(|_| {
        PANIC_MESSAGE
            .with(|m| m.borrow_mut().take())
            .unwrap_or_else(|| "panic without a message".to_owned())
    })
}

/// What the checks of `with_instance` need of an instance: the gear's `Instance` and the
/// companion FMUs' instances (`super::companion`) share them (`with_guarded`).
pub trait Guarded {
    fn host(&self) -> &super::instance::Host;
    fn state(&self) -> ModelState;
    fn interface(&self) -> Interface;
    /// After a panic: the instance is fatal.
    fn set_fatal(&mut self);
}

impl Guarded for Instance {
    fn host(&self) -> &super::instance::Host {
        &self.host
    }
    fn state(&self) -> ModelState {
        self.run.state
    }
    fn interface(&self) -> Interface {
        self.run.interface
    }
    fn set_fatal(&mut self) {
        self.run.state = ModelState::Fatal;
    }
}

/// The instance behind `c` (a `Box<Instance>` made by an interface's instantiate),
/// checked: NULL is answered with `Error` (there is no logger to tell), a function of the
/// other interface (Co-Simulation or Model Exchange, `interface_of`) and a call in a state
/// the standard does not allow with `Error` and a message naming the function and the
/// rule (nothing changes); a panic in `body` makes the instance fatal and answers `Fatal`
/// with its message.
///
/// # Safety
/// `c` is NULL or an instance pointer returned by instantiation and not yet freed.
pub unsafe fn with_instance(
    c: *mut c_void,
    function: &str,
    allowed: Allowed,
    body: impl FnOnce(&mut Instance) -> Status,
) -> Status {
    unsafe { with_instance_as::<false>(c, function, allowed, body) }
}

/// `with_instance`; with `HOT` (the calls a master makes at every step: getting and
/// setting values, the step) the checks are compiled into the caller, which spares it an
/// indirect call; else they are behind a trait object, once in the binary for the 125
/// exported functions (a tenth of its size).
///
/// # Safety
/// As `with_instance`.
#[inline(always)]
pub unsafe fn with_instance_as<const HOT: bool>(
    c: *mut c_void,
    function: &str,
    allowed: Allowed,
    body: impl FnOnce(&mut Instance) -> Status,
) -> Status {
    // Here, where `function` is a literal, the lookup folds to a constant.
    let function = (function, interface_of(function));
    let mut body = once(body);
    if HOT {
        unsafe { checked_call(c, function, allowed, &mut body) }
    } else {
        unsafe { checked_call_shared(c, function, allowed, &mut body) }
    }
}

/// `checked_call` behind a trait object.
///
/// # Safety
/// As `with_instance`.
#[inline(never)]
unsafe fn checked_call_shared(
    c: *mut c_void,
    function: (&str, Option<Interface>),
    allowed: Allowed,
    body: &mut dyn FnMut(&mut Instance) -> Status,
) -> Status {
    unsafe { checked_call(c, function, allowed, body) }
}

/// `with_instance` for any instance type `I` (a `Box<I>` behind `c`: the companion FMUs).
///
/// # Safety
/// `c` is NULL or a `Box<I>` pointer returned by instantiation and not yet freed.
pub unsafe fn with_guarded<I: Guarded>(
    c: *mut c_void,
    function: &str,
    allowed: Allowed,
    body: impl FnOnce(&mut I) -> Status,
) -> Status {
    let function = (function, interface_of(function));
    unsafe { checked_call(c, function, allowed, &mut once(body)) }
}

/// `body` as the `FnMut` the checks take (they call it once).
#[inline(always)]
fn once<I>(body: impl FnOnce(&mut I) -> Status) -> impl FnMut(&mut I) -> Status {
    let mut body = Some(body);
    move |instance| match body.take() {
        Some(body) => body(instance),
        None => Status::Error,
    }
}

/// The checks of `with_instance`.
///
/// # Safety
/// As `with_instance`.
#[inline(always)]
unsafe fn checked_call<I: Guarded, F: FnMut(&mut I) -> Status + ?Sized>(
    c: *mut c_void,
    (function, only): (&str, Option<Interface>),
    allowed: Allowed,
    body: &mut F,
) -> Status {
    if c.is_null() {
        return Status::Error;
    }
    let instance = unsafe { &mut *(c as *mut I) };
    let version = instance.host().version;
    if !function.starts_with(version.prefix()) {
        // An instance of the other version (a broken importer): FMI 3.0's functions
        // would read past an FMI 2.0 instance.
        let message = format!(
            "{function}: this instance was instantiated through {}",
            version.name()
        );
        instance.host().error(&message);
        return Status::Error;
    }
    let interface = instance.interface();
    if let Some(only) = only.filter(|only| *only != interface) {
        let message = format!(
            "{function}: {} only; this instance is {}",
            only.name(),
            interface.name()
        );
        instance.host().error(&message);
        return Status::Error;
    }
    if !allowed.contains(&instance.state()) {
        let state = instance.state().name_in(instance.host().version);
        instance
            .host()
            .error(&format!("{function}: not allowed in state {state}"));
        return Status::Error;
    }
    instance.host().trace(format_args!("{function}"));
    let instance_ptr = c as *mut I;
    match catch(|| body(unsafe { &mut *instance_ptr })) {
        Ok(status) => status,
        Err(message) => {
            let instance = unsafe { &mut *instance_ptr };
            instance.set_fatal();
            let message = format!("{function}: internal error: {message}");
            instance.host().error(&message);
            Status::Fatal
        }
    }
}

/// Logs `message` as an error of `function` and answers `Error`.
pub fn refuse(instance: &Instance, function: &str, message: &str) -> Status {
    instance.host.error(&format!("{function}: {message}"));
    Status::Error
}

/// `Ok` or, for an error, its message logged as `refuse` does.
pub fn answer(instance: &Instance, function: &str, result: Result<(), String>) -> Status {
    match result {
        Ok(()) => Status::Ok,
        Err(message) => refuse(instance, function, &message),
    }
}

/// `answer` for the end of initialization: a model built with warnings (the ISO
/// regression's validity limits, docs/model.md section 11) answers `Warning`, each logged
/// under logStatusWarning.
pub fn answer_initialization(
    instance: &Instance,
    function: &str,
    result: Result<(), String>,
) -> Status {
    if result.is_err() {
        return answer(instance, function, result);
    }
    let warnings = instance.run.initialization_warnings();
    for w in &warnings {
        let message = format!("{function}: {w}");
        instance
            .host
            .log(Status::Warning, Category::StatusWarning, &message);
    }
    if warnings.is_empty() {
        Status::Ok
    } else {
        Status::Warning
    }
}

/// `n` elements at `ptr` as a slice; NULL is allowed only for `n == 0`.
///
/// # Safety
/// A non-NULL `ptr` points to `n` valid elements.
pub unsafe fn slice<'a, T>(ptr: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if ptr.is_null() {
        None
    } else {
        Some(unsafe { std::slice::from_raw_parts(ptr, n) })
    }
}

/// # Safety
/// A non-NULL `ptr` points to `n` writable elements.
pub unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if ptr.is_null() {
        None
    } else {
        Some(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
    }
}

/// The wrappers of `with_instance` for one interface version (its component type and its
/// status, translated by its `status`): `with_instance`, `with_instance_hot` and `refused`
/// (a function answered with an error and `message` whatever its arguments, in the states
/// of `allowed`; in others it is refused for its state).
macro_rules! version_wrappers {
    ($component:ty, $status:ty) => {
        /// The core's `with_instance` on this version's instance.
        ///
        /// # Safety
        /// `c` is NULL or an instance of this version's instantiation, not yet freed.
        pub unsafe fn with_instance(
            c: $component,
            function: &str,
            allowed: $crate::fmi::Allowed,
            body: impl FnOnce(&mut $crate::fmi::Instance) -> $crate::fmi::Status,
        ) -> $status {
            status(unsafe { $crate::fmi::with_instance(c, function, allowed, body) })
        }

        /// The core's `with_instance_hot` (the calls of every step: values, the step).
        ///
        /// # Safety
        /// As `with_instance`.
        #[inline(always)]
        pub unsafe fn with_instance_hot(
            c: $component,
            function: &str,
            allowed: $crate::fmi::Allowed,
            body: impl FnOnce(&mut $crate::fmi::Instance) -> $crate::fmi::Status,
        ) -> $status {
            status(unsafe { $crate::fmi::with_instance_as::<true>(c, function, allowed, body) })
        }

        /// `with_instance` for a body that answers with a result (an error's message
        /// logged and answered as an error).
        ///
        /// # Safety
        /// As `with_instance`.
        pub unsafe fn with_result(
            c: $component,
            function: &str,
            allowed: $crate::fmi::Allowed,
            body: impl FnOnce(&mut $crate::fmi::Instance) -> Result<(), String>,
        ) -> $status {
            let answered = |i: &mut $crate::fmi::Instance| {
                let result = body(i);
                $crate::fmi::answer(i, function, result)
            };
            unsafe { with_instance(c, function, allowed, answered) }
        }

        /// A function answered with an error and `message` whatever its arguments.
        ///
        /// # Safety
        /// As `with_instance`.
        pub unsafe fn refused(
            c: $component,
            function: &str,
            allowed: $crate::fmi::Allowed,
            message: &str,
        ) -> $status {
            let refuse = |i: &mut $crate::fmi::Instance| $crate::fmi::refuse(i, function, message);
            unsafe { with_instance(c, function, allowed, refuse) }
        }
    };
}
pub(crate) use version_wrappers;

/// Exported functions that take the instance alone (`$component`, answering `$status`):
/// each a checked call, `with_instance` or `with_result` of its version, of its body in
/// the states `allowed`, under its own name.
macro_rules! instance_calls {
    ($component:ty => $status:ty; $($(#[$doc:meta])* $name:ident($allowed:expr) => $with:ident($body:expr);)*) => {
        $(
            $(#[$doc])*
            #[cfg_attr(feature = "gear-fmu", no_mangle)]
            pub unsafe extern "C" fn $name(c: $component) -> $status {
                unsafe { $with(c, stringify!($name), $allowed, $body) }
            }
        )*
    };
}
pub(crate) use instance_calls;
