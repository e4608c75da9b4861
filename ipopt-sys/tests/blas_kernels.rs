//! The shim's level-1 BLAS kernels (`shim/tm_blas.cpp`) interpose libblas's
//! for Ipopt and MUMPS, so they must give the installed reference BLAS's
//! results bit for bit: every length class, increment (negative, zero,
//! strided), NaN (payloads and signs too), infinity, signed zero, subnormal and
//! tie. Overlapping
//! arguments are outside BLAS's contract (the reference's own result then
//! depends on how gfortran vectorised it), so they are not compared.

use std::ffi::{c_char, c_int, c_void, CStr, CString};

type Idamax = unsafe extern "C" fn(*const c_int, *const f64, *const c_int) -> c_int;
type Dcopy = unsafe extern "C" fn(*const c_int, *const f64, *const c_int, *mut f64, *const c_int);
type Dscal = unsafe extern "C" fn(*const c_int, *const f64, *mut f64, *const c_int);

extern "C" {
    // The shim's definitions (statically linked into this test).
    fn idamax_(n: *const c_int, x: *const f64, incx: *const c_int) -> c_int;
    fn dcopy_(n: *const c_int, x: *const f64, incx: *const c_int, y: *mut f64, incy: *const c_int);
    fn dscal_(n: *const c_int, alpha: *const f64, x: *mut f64, incx: *const c_int);
    fn dlopen(file: *const c_char, mode: c_int) -> *mut c_void;
    fn dlsym(handle: *mut c_void, name: *const c_char) -> *mut c_void;
}

const RTLD_NOW: c_int = 2;

/// Debian's reference BLAS itself: `libblas.so.3` is an alternatives link that
/// may point at OpenBLAS, whose conventions (NaN in `idamax_`) differ.
fn reference_path() -> String {
    let debian = format!(
        "/usr/lib/{}-linux-gnu/blas/libblas.so.3",
        std::env::consts::ARCH
    );
    if std::path::Path::new(&debian).exists() {
        debian
    } else {
        eprintln!("{debian} not found: comparing with libblas.so.3, whatever it is");
        "libblas.so.3".to_owned()
    }
}

/// The reference's own kernels: `dlsym` on its handle searches that library
/// first, not this executable.
struct Reference {
    idamax: Idamax,
    dcopy: Dcopy,
    dscal: Dscal,
}

fn reference() -> Reference {
    // SAFETY: dlopen/dlsym with NUL-terminated names; each symbol is the
    // Fortran BLAS routine of the signature it is transmuted to.
    unsafe {
        let path = reference_path();
        let c_path = CString::new(path.clone()).expect("no NUL in a path");
        let handle = dlopen(c_path.as_ptr(), RTLD_NOW);
        assert!(
            !handle.is_null(),
            "{path} (the reference BLAS) not loadable"
        );
        let symbol = |name: &CStr| {
            let f = dlsym(handle, name.as_ptr());
            assert!(!f.is_null(), "{path} has no {name:?}");
            f
        };
        Reference {
            idamax: std::mem::transmute::<*mut c_void, Idamax>(symbol(c"idamax_")),
            dcopy: std::mem::transmute::<*mut c_void, Dcopy>(symbol(c"dcopy_")),
            dscal: std::mem::transmute::<*mut c_void, Dscal>(symbol(c"dscal_")),
        }
    }
}

/// A signalling NaN: a copy must keep its bits, a product quiets it.
const SIGNALLING_NAN: u64 = 0x7ff4_0000_0000_0001;

/// Deterministic values spanning magnitudes and signs, with the special
/// values planted at positions that depend on `variant`.
fn values(len: usize, variant: usize) -> Vec<f64> {
    let mut v: Vec<f64> = (0..len)
        .map(|i| {
            let t = (1.7 * i as f64 + 0.3 * variant as f64).sin();
            t * 10f64.powi((i * 7 + variant) as i32 % 9 - 4)
        })
        .collect();
    if len == 0 {
        return v;
    }
    let at = |k: usize| (k * 31 + variant * 7) % len;
    match variant % 8 {
        0 => {}
        1 => v[at(1)] = f64::NAN,
        2 => {
            v[at(1)] = f64::INFINITY;
            v[at(2)] = f64::NEG_INFINITY;
        }
        3 => {
            // Ties: the same magnitude with both signs, the first must win.
            let big = 1e9;
            v[at(1)] = -big;
            v[at(2)] = big;
            v[at(3)] = -big;
        }
        4 => v
            .iter_mut()
            .for_each(|x| *x = if x.is_sign_negative() { -0.0 } else { 0.0 }),
        5 => {
            v[0] = f64::NAN;
            v[at(2)] = 1e300;
        }
        6 => {
            v[at(1)] = f64::from_bits(SIGNALLING_NAN);
            v[at(2)] = 5e-324;
        }
        _ => v
            .iter_mut()
            .for_each(|x| *x = f64::MIN_POSITIVE * x.signum() * 0.25),
    }
    v
}

/// Lengths around every unrolling and lane boundary, plus MPC-sized ones.
const LENGTHS: [i32; 20] = [
    0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 15, 16, 17, 31, 33, 64, 65, 257, 3001, 3008,
];
const INCREMENTS: [i32; 7] = [-3, -1, 0, 1, 2, 3, 7];

/// Elements a BLAS call with `n`, `inc` may touch (1 for inc = 0).
fn span(n: i32, inc: i32) -> usize {
    if n <= 0 {
        1
    } else {
        1 + (n as usize - 1) * inc.unsigned_abs() as usize
    }
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn the_shim_serves_the_blas_kernels_unless_told_not_to() {
    // SAFETY: returns a static NUL-terminated string.
    let name = unsafe { CStr::from_ptr(ipopt_sys::tm_blas_kernels()) };
    assert_eq!(name.to_str().unwrap(), "tm_blas: idamax dcopy dscal");
}

#[test]
fn idamax_is_the_reference_index_for_every_input() {
    let blas = reference();
    let mut cases = 0;
    for n in LENGTHS {
        for inc in INCREMENTS {
            for variant in 0..16 {
                let x = values(span(n, inc), variant);
                // SAFETY: x holds span(n, inc) elements, what the call reads.
                let (ours, theirs) = unsafe {
                    (
                        idamax_(&n, x.as_ptr(), &inc),
                        (blas.idamax)(&n, x.as_ptr(), &inc),
                    )
                };
                assert_eq!(ours, theirs, "n {n} inc {inc} variant {variant}: {x:?}");
                cases += 1;
            }
        }
    }
    let negative = -4;
    let x = values(4, 0);
    // SAFETY: n < 0 reads nothing.
    let (ours, theirs) = unsafe {
        (
            idamax_(&negative, x.as_ptr(), &1),
            (blas.idamax)(&negative, x.as_ptr(), &1),
        )
    };
    assert_eq!((ours, theirs), (0, 0));
    assert!(cases > 2000);
}

#[test]
fn dcopy_writes_the_reference_bytes_for_every_increment_and_overlap() {
    let blas = reference();
    for n in LENGTHS {
        for incx in INCREMENTS {
            for incy in INCREMENTS.iter().copied().filter(|&i| i != 0) {
                for variant in [0, 1, 6] {
                    let x = values(span(n, incx), variant);
                    let y0 = values(span(n, incy), variant + 3);
                    let (mut ours, mut theirs) = (y0.clone(), y0);
                    // SAFETY: x and y hold the spans the call reads and writes.
                    unsafe {
                        dcopy_(&n, x.as_ptr(), &incx, ours.as_mut_ptr(), &incy);
                        (blas.dcopy)(&n, x.as_ptr(), &incx, theirs.as_mut_ptr(), &incy);
                    }
                    assert_eq!(bits(&ours), bits(&theirs), "n {n} incx {incx} incy {incy}");
                }
            }
        }
    }
}

#[test]
fn dscal_scales_like_the_reference() {
    let blas = reference();
    let alphas = [
        0.0,
        -0.0,
        1.0,
        -1.0,
        0.37,
        1e300,
        f64::NAN,
        f64::INFINITY,
        5e-324,
    ];
    for n in LENGTHS {
        for inc in INCREMENTS {
            for alpha in alphas {
                for variant in 0..8 {
                    let x0 = values(span(n, inc), variant);
                    let (mut ours, mut theirs) = (x0.clone(), x0);
                    // SAFETY: x holds span(n, inc) elements.
                    unsafe {
                        dscal_(&n, &alpha, ours.as_mut_ptr(), &inc);
                        (blas.dscal)(&n, &alpha, theirs.as_mut_ptr(), &inc);
                    }
                    assert_eq!(bits(&ours), bits(&theirs), "n {n} inc {inc} alpha {alpha}");
                }
            }
        }
    }
}

/// NaN meets NaN: x86 keeps the first operand's, so the product's operand order
/// decides the payload and the sign. A quiet, a negative and a payload NaN as α
/// against x's NaNs, on odd lengths (where a vector body leaves a scalar tail).
#[test]
fn dscal_keeps_the_reference_nan_when_alpha_and_x_are_both_nan() {
    let blas = reference();
    let nans = [
        0x7ff8_0000_0000_0000u64,
        0xfff8_0000_0000_0000,
        0x7ff8_0000_dead_0001,
    ];
    let x_nans = [
        0xfff8_0000_0000_0000u64,
        SIGNALLING_NAN,
        0x7ff8_0000_0000_0bad,
    ];
    for n in [1, 2, 3, 5, 9, 17] {
        for alpha in nans
            .map(f64::from_bits)
            .into_iter()
            .chain([2.5, f64::INFINITY, 0.0])
        {
            let x0: Vec<f64> = (0..n as usize)
                .map(|i| f64::from_bits(x_nans[i % x_nans.len()]))
                .collect();
            let (mut ours, mut theirs) = (x0.clone(), x0);
            // SAFETY: x holds n elements.
            unsafe {
                dscal_(&n, &alpha, ours.as_mut_ptr(), &1);
                (blas.dscal)(&n, &alpha, theirs.as_mut_ptr(), &1);
            }
            assert_eq!(
                bits(&ours),
                bits(&theirs),
                "n {n} alpha {:#x}",
                alpha.to_bits()
            );
        }
    }
}
