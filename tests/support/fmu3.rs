//! A raw FMI 3.0 host for the packaged FMI 3.0 archive (docs/fmi.md, "FMI 3.0"): the
//! `fmi` crate cannot open that archive, so the binary is unpacked from it and loaded with
//! `fmi_sys::fmi3::Fmi3Binding`; the instantiation token and the value references come
//! from the archive's own `modelDescription.xml`. A logger captures every message, and an
//! optional closure answers the intermediate-update callback.
#![allow(dead_code)]

use fmi_sys::fmi3 as raw;
use std::ffi::{c_void, CStr, CString};
use std::io::Read;
use std::path::PathBuf;
use std::ptr::null_mut;
use std::sync::{Mutex, OnceLock};

pub const FMU3: &str = env!("DHG_FMU3_PATH");
pub const OK: raw::fmi3Status = raw::fmi3Status_fmi3OK;
pub const ERROR: raw::fmi3Status = raw::fmi3Status_fmi3Error;

/// The archive unpacked once per process: the binary's path and the description's text.
fn unpacked() -> &'static (PathBuf, String) {
    static UNPACKED: OnceLock<(PathBuf, String)> = OnceLock::new();
    UNPACKED.get_or_init(|| {
        let file = std::fs::File::open(FMU3).unwrap_or_else(|e| panic!("{FMU3}: {e}"));
        let mut zip = zip::ZipArchive::new(file).expect("the FMI 3.0 FMU is a zip archive");
        let mut read = |name: &str| {
            let mut bytes = Vec::new();
            let mut entry = zip.by_name(name).unwrap_or_else(|e| panic!("{name}: {e}"));
            entry.read_to_end(&mut bytes).expect("read an entry");
            bytes
        };
        let so = read("binaries/x86_64-linux/DoubleHelicalGear.so");
        let xml = String::from_utf8(read("modelDescription.xml")).expect("UTF-8");
        // One path for every run: each process writes its copy aside and renames it into
        // place, so a process that has the library loaded keeps its own file.
        let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("fmu3-binary");
        std::fs::create_dir_all(&dir).expect("a directory for the binary");
        let path = dir.join("DoubleHelicalGear.so");
        let aside = dir.join(format!("DoubleHelicalGear.so.{}", std::process::id()));
        std::fs::write(&aside, so).expect("write the binary");
        std::fs::rename(&aside, &path).expect("move the binary into place");
        (path, xml)
    })
}

/// The value of attribute `name` in the start tag `tag` (its text between `<` and `>`).
fn attribute<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let start = tag.find(&key)? + key.len();
    Some(&tag[start..start + tag[start..].find('"')?])
}

/// The archive's description as the tests need it: the token and each variable's element
/// name (Float64, Int32, Boolean, Enumeration), name, value reference and start.
pub struct Description {
    pub token: String,
    pub variables: Vec<(String, String, u32, Option<String>)>,
}

pub fn description() -> Description {
    let xml = &unpacked().1;
    let root = xml
        .split('<')
        .find(|t| t.starts_with("fmiModelDescription "))
        .expect("the root element");
    let token = attribute(root, "instantiationToken").expect("instantiationToken");
    let in_variables = xml
        .split("<ModelVariables>")
        .nth(1)
        .and_then(|rest| rest.split("</ModelVariables>").next())
        .expect("ModelVariables");
    let variables = in_variables
        .split('<')
        .filter_map(|tag| {
            let element = tag.split([' ', '>', '/']).next()?;
            let name = attribute(tag, "name")?;
            let vr = attribute(tag, "valueReference")?.parse().ok()?;
            let start = attribute(tag, "start").map(str::to_owned);
            Some((element.to_owned(), name.to_owned(), vr, start))
        })
        .collect();
    Description {
        token: token.to_owned(),
        variables,
    }
}

/// One captured logger call.
#[derive(Clone, Debug, PartialEq)]
pub struct Line {
    pub environment: usize,
    pub status: raw::fmi3Status,
    pub category: String,
    pub message: String,
}

/// What the intermediate-update callback does: given the update time and whether it
/// may ask for an early return, answers (earlyReturnRequested, earlyReturnTime).
pub type OnUpdate = Box<dyn FnMut(f64, bool) -> (bool, f64) + Send>;

/// The host side of the instances: their log and the intermediate-update closure, reached
/// through instanceEnvironment.
pub struct Host {
    pub log: Mutex<Vec<Line>>,
    pub on_update: Mutex<Option<OnUpdate>>,
    pub updates: Mutex<Vec<f64>>,
}

pub unsafe extern "C" fn capture(
    environment: raw::fmi3InstanceEnvironment,
    status: raw::fmi3Status,
    category: raw::fmi3String,
    message: raw::fmi3String,
) {
    let text = |p: raw::fmi3String| match p.is_null() {
        true => "<NULL>".to_owned(),
        false => unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned(),
    };
    let host = unsafe { &*(environment as *const Host) };
    host.log.lock().unwrap().push(Line {
        environment: environment as usize,
        status,
        category: text(category),
        message: text(message),
    });
}

#[allow(clippy::too_many_arguments)]
unsafe extern "C" fn intermediate_update(
    environment: raw::fmi3InstanceEnvironment,
    time: raw::fmi3Float64,
    _set_requested: raw::fmi3Boolean,
    _get_allowed: raw::fmi3Boolean,
    _step_finished: raw::fmi3Boolean,
    can_return_early: raw::fmi3Boolean,
    early_return_requested: *mut raw::fmi3Boolean,
    early_return_time: *mut raw::fmi3Float64,
) {
    let host = unsafe { &*(environment as *const Host) };
    host.updates.lock().unwrap().push(time);
    let answer = host
        .on_update
        .lock()
        .unwrap()
        .as_mut()
        .map(|f| f(time, can_return_early));
    if let Some((requested, at)) = answer {
        unsafe {
            *early_return_requested = requested;
            *early_return_time = at;
        }
    }
}

/// How a Co-Simulation instance is instantiated.
#[derive(Clone, Copy, Debug, Default)]
pub struct Cs {
    pub event_mode_used: bool,
    pub early_return_allowed: bool,
    /// Give the intermediate-update callback.
    pub intermediate_update: bool,
}

pub struct Raw3 {
    pub binding: raw::Fmi3Binding,
    pub host: Box<Host>,
    pub description: Description,
    pub token: CString,
}

impl Raw3 {
    pub fn new() -> Raw3 {
        let binding = unsafe { raw::Fmi3Binding::new(&unpacked().0) }.expect("load the binary");
        let description = description();
        Raw3 {
            binding,
            host: Box::new(Host {
                log: Mutex::new(Vec::new()),
                on_update: Mutex::new(None),
                updates: Mutex::new(Vec::new()),
            }),
            token: CString::new(description.token.clone()).unwrap(),
            description,
        }
    }

    pub fn environment(&self) -> *mut c_void {
        &*self.host as *const Host as *mut c_void
    }

    /// A Co-Simulation instance with `token` (NULL if the FMU refused).
    pub fn instantiate_cs_with(&self, name: &CStr, token: &CStr, cs: Cs) -> raw::fmi3Instance {
        let update: raw::fmi3IntermediateUpdateCallback =
            cs.intermediate_update.then_some(intermediate_update);
        unsafe {
            self.binding.fmi3InstantiateCoSimulation(
                name.as_ptr(),
                token.as_ptr(),
                std::ptr::null(),
                false,
                true,
                cs.event_mode_used,
                cs.early_return_allowed,
                std::ptr::null(),
                0,
                self.environment(),
                Some(capture),
                update,
            )
        }
    }

    pub fn instantiate_cs(&self, cs: Cs) -> raw::fmi3Instance {
        let c = self.instantiate_cs_with(c"misuse3", &self.token, cs);
        assert!(!c.is_null(), "{:?}", self.take_log());
        c
    }

    pub fn instantiate_me(&self) -> raw::fmi3Instance {
        let c = unsafe {
            self.binding.fmi3InstantiateModelExchange(
                c"misuse3".as_ptr(),
                self.token.as_ptr(),
                std::ptr::null(),
                false,
                true,
                self.environment(),
                Some(capture),
            )
        };
        assert!(!c.is_null(), "{:?}", self.take_log());
        c
    }

    /// Into initialization mode (start time 0, no tolerance, no stop time).
    pub fn enter_initialization(&self, c: raw::fmi3Instance) {
        let status = unsafe {
            self.binding
                .fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0)
        };
        assert_eq!(status, OK, "{:?}", self.take_log());
    }

    /// Through initialization (start time 0) with `reals` set in initialization mode.
    pub fn initialize(&self, c: raw::fmi3Instance, reals: &[(&str, f64)]) {
        let b = &self.binding;
        unsafe {
            assert_eq!(
                b.fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
                OK
            );
            for (name, value) in reals {
                assert_eq!(
                    b.fmi3SetFloat64(c, &self.vr(name), 1, value, 1),
                    OK,
                    "{name}"
                );
            }
            assert_eq!(b.fmi3ExitInitializationMode(c), OK, "{:?}", self.take_log());
        }
        self.take_log();
    }

    /// From initialization mode on: `reals` set, then fmi3ExitInitializationMode.
    pub fn initialize_from_initialization_mode(&self, c: raw::fmi3Instance, reals: &[(&str, f64)]) {
        let b = &self.binding;
        unsafe {
            for (name, value) in reals {
                assert_eq!(
                    b.fmi3SetFloat64(c, &self.vr(name), 1, value, 1),
                    OK,
                    "{name}"
                );
            }
            assert_eq!(b.fmi3ExitInitializationMode(c), OK, "{:?}", self.take_log());
        }
        self.take_log();
    }

    pub fn vr(&self, name: &str) -> u32 {
        self.variable(name).2
    }

    /// (element, name, value reference, start) of the variable `name`.
    pub fn variable(&self, name: &str) -> &(String, String, u32, Option<String>) {
        (self.description.variables.iter())
            .find(|v| v.1 == name)
            .unwrap_or_else(|| panic!("no variable {name} in the FMI 3.0 description"))
    }

    pub fn get_f64(&self, c: raw::fmi3Instance, name: &str) -> f64 {
        let mut value = f64::NAN;
        let status = unsafe {
            self.binding
                .fmi3GetFloat64(c, &self.vr(name), 1, &mut value, 1)
        };
        assert_eq!(status, OK, "{name}: {:?}", self.take_log());
        value
    }

    /// Bits of several Float64 variables, to compare before and after a refused call.
    pub fn bits(&self, c: raw::fmi3Instance, names: &[&str]) -> Vec<u64> {
        names.iter().map(|n| self.get_f64(c, n).to_bits()).collect()
    }

    /// The whole instance as serialized FMU-state bytes (a refused call keeps them).
    pub fn snapshot(&self, c: raw::fmi3Instance) -> Vec<u8> {
        let b = &self.binding;
        let mut state: raw::fmi3FMUState = null_mut();
        let mut size = 0;
        unsafe {
            assert_eq!(b.fmi3GetFMUState(c, &mut state), OK);
            assert_eq!(b.fmi3SerializedFMUStateSize(c, state, &mut size), OK);
            let mut bytes = vec![0u8; size];
            assert_eq!(
                b.fmi3SerializeFMUState(c, state, bytes.as_mut_ptr(), size),
                OK
            );
            assert_eq!(b.fmi3FreeFMUState(c, &mut state), OK);
            self.take_log();
            bytes
        }
    }

    /// A step of `h` from `t` that must complete (no early return asked for).
    pub fn step(&self, c: raw::fmi3Instance, t: f64, h: f64) -> raw::fmi3Status {
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, f64::NAN);
        unsafe {
            self.binding.fmi3DoStep(
                c,
                t,
                h,
                true,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        }
    }

    pub fn take_log(&self) -> Vec<Line> {
        std::mem::take(&mut *self.host.log.lock().unwrap())
    }

    /// The single error logged since the last look (category logStatusError, this host's
    /// environment), as its message.
    pub fn one_error(&self) -> String {
        let errors: Vec<Line> = (self.take_log().into_iter())
            .filter(|l| l.status == ERROR)
            .collect();
        assert_eq!(errors.len(), 1, "{errors:#?}");
        assert_eq!(errors[0].category, "logStatusError");
        assert_eq!(errors[0].environment, self.environment() as usize);
        errors[0].message.clone()
    }

    pub fn set_on_update(&self, f: Option<OnUpdate>) {
        *self.host.on_update.lock().unwrap() = f;
    }

    pub fn free(&self, c: raw::fmi3Instance) {
        unsafe { self.binding.fmi3FreeInstance(c) };
        self.take_log();
    }
}

/// A call answers fmi3Error, logs exactly `message` and leaves the instance's serialized
/// state as it was.
#[macro_export]
macro_rules! refused {
    ($raw:expr, $c:expr, $call:expr, $message:expr) => {{
        let before = $raw.snapshot($c);
        // The calls are of the FMU's C functions: the macro is their unsafe block.
        #[allow(unused_unsafe, clippy::macro_metavars_in_unsafe)]
        let status = unsafe { $call };
        assert_eq!(status, ERROR, "{}", $message);
        assert_eq!($raw.one_error(), $message);
        assert!(
            $raw.snapshot($c) == before,
            "{} changed the instance",
            $message
        );
    }};
}

/// fmi3UpdateDiscreteStates with every out-argument given.
pub fn update_discrete_states(raw: &Raw3, c: raw::fmi3Instance) -> u32 {
    let (mut a, mut b, mut d, mut e, mut f, mut t) = (false, false, false, false, false, 0.0);
    unsafe {
        (raw.binding).fmi3UpdateDiscreteStates(c, &mut a, &mut b, &mut d, &mut e, &mut f, &mut t)
    }
}
