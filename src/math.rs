//! The transcendental functions of the model, the solver and the geometry: one pure-Rust
//! implementation (the `libm` crate, without its architecture-specific code) on every
//! target, so that Linux, Windows and aarch64 compute the same bits (`f64::sin` and the
//! like call the platform's C library, which differs in the last bit between glibc and
//! mingw's CRT). docs/decisions.md, "One math library on every platform".
//! Each function is one out-of-line copy (`inline(never)`): inlined, libm's argument
//! reduction would be copied into every instance of the right-hand side (the fast
//! trigonometry's fallback beyond 1.3e7 rad); no caller is hot enough to miss the call.

/// sin(x).
#[inline(never)]
pub fn sin(x: f64) -> f64 {
    libm::sin(x)
}

/// cos(x).
#[inline(never)]
pub fn cos(x: f64) -> f64 {
    libm::cos(x)
}

/// (sin x, cos x).
#[inline(never)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// tan(x).
#[inline(never)]
pub fn tan(x: f64) -> f64 {
    libm::tan(x)
}

/// atan(x).
#[inline(never)]
pub fn atan(x: f64) -> f64 {
    libm::atan(x)
}

/// x^y.
#[inline(never)]
pub fn powf(x: f64, y: f64) -> f64 {
    libm::pow(x, y)
}

/// e^x.
#[inline(never)]
pub fn exp(x: f64) -> f64 {
    libm::exp(x)
}

/// The natural logarithm.
#[inline(never)]
pub fn ln(x: f64) -> f64 {
    libm::log(x)
}

/// acos(x).
#[inline(never)]
pub fn acos(x: f64) -> f64 {
    libm::acos(x)
}

/// sqrt(x^2 + y^2) without overflow.
#[inline(never)]
pub fn hypot(x: f64, y: f64) -> f64 {
    libm::hypot(x, y)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The library's values against their definitions where those are exact, and the
    /// platform's to 1 ulp (the point is the same code everywhere, not other values).
    #[test]
    fn one_library_agrees_with_the_platforms_to_an_ulp() {
        let ulp = |a: f64, b: f64| (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs();
        for k in 1..2000 {
            let x = k as f64 * 0.01237 - 12.0;
            let (s, c) = sin_cos(x);
            assert_eq!(
                (s.to_bits(), c.to_bits()),
                (sin(x).to_bits(), cos(x).to_bits())
            );
            assert!(ulp(s, x.sin()) <= 1 && ulp(c, x.cos()) <= 1, "x = {x}");
            assert!(
                ulp(tan(x), x.tan()) <= 1 && ulp(atan(x), x.atan()) <= 1,
                "x = {x}"
            );
            let e = k as f64 * 1e-3;
            assert!(ulp(powf(e, -0.17), e.powf(-0.17)) <= 1, "e = {e}");
            assert!(
                ulp(exp(-x), (-x).exp()) <= 1 && ulp(ln(e), e.ln()) <= 1,
                "x = {x}"
            );
        }
        assert_eq!(powf(2.0, 10.0), 1024.0);
        assert_eq!(powf(0.25, 0.5), 0.5);
        assert_eq!(atan(1.0), std::f64::consts::FRAC_PI_4);
        assert_eq!((exp(0.0), ln(1.0)), (1.0, 0.0));
    }

    /// No call of the platform's functions is left in the product's code (outside its
    /// test modules): `f64::sin` and the like would bring the C library's bits back.
    #[test]
    fn the_product_calls_no_platform_transcendental() {
        const CALLS: [&str; 16] = [
            ".sin(",
            ".cos(",
            ".tan(",
            ".sin_cos(",
            ".asin(",
            ".acos(",
            ".atan(",
            ".atan2(",
            ".exp(",
            ".exp_m1(",
            ".ln(",
            ".ln_1p(",
            ".log10(",
            ".powf(",
            ".hypot(",
            ".mul_add(",
        ];
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
        let mut files = vec![root.clone()];
        let mut found = Vec::new();
        while let Some(path) = files.pop() {
            if path.is_dir() {
                files.extend(std::fs::read_dir(&path).unwrap().map(|e| e.unwrap().path()));
                continue;
            }
            let name = path.file_name().unwrap().to_string_lossy();
            if !name.ends_with(".rs") || name == "tests.rs" || path.ends_with("src/math.rs") {
                continue;
            }
            let text = std::fs::read_to_string(&path).unwrap();
            let product = text.split("#[cfg(test)]").next().unwrap();
            for (n, line) in product.lines().enumerate() {
                let code = line.split("//").next().unwrap();
                if let Some(call) = CALLS.iter().find(|c| code.contains(*c)) {
                    found.push(format!("{}:{}: {call}", path.display(), n + 1));
                }
            }
        }
        assert!(
            found.is_empty(),
            "platform functions in the product: {found:#?}"
        );
    }
}
