//! Finds Debian's Ipopt 3.11 with pkg-config (version and include paths only),
//! compiles the C++ shim (and its BLAS kernels) with `cc` and runs bindgen over the C interface and
//! the shim header.

use std::env;
use std::path::PathBuf;

const INSTALL_HINT: &str = "install the Debian packages: \
     apt-get install -y coinor-libipopt-dev libclang-dev pkg-config \
     (or run scripts/install-deps)";

fn main() {
    println!("cargo:rerun-if-changed=shim/tm_ipopt_shim.h");
    println!("cargo:rerun-if-changed=shim/tm_ipopt_shim.cpp");
    println!("cargo:rerun-if-changed=shim/tm_blas.cpp");
    println!("cargo:rerun-if-changed=build.rs");
    let include_dirs = probe_ipopt();
    compile_shim(&include_dirs);
    // Only libipopt itself: ipopt.pc also lists -llapack -lblas, whose dev
    // symlinks are absent on a clean Debian machine.
    println!("cargo:rustc-link-lib=dylib=ipopt");
    generate_bindings(&include_dirs);
}

fn probe_ipopt() -> Vec<PathBuf> {
    let lib = pkg_config::Config::new()
        .range_version("3.11".."3.12")
        .cargo_metadata(false)
        .probe("ipopt")
        .unwrap_or_else(|e| fail(&format!("Ipopt 3.11 not found by pkg-config ({e})")));
    println!("cargo:version={}", lib.version);
    println!("cargo:include={}", join_paths(&lib.include_paths));
    for path in &lib.link_paths {
        println!("cargo:rustc-link-search=native={}", path.display());
    }
    if lib.include_paths.is_empty() {
        return vec![PathBuf::from("/usr/include/coin")];
    }
    lib.include_paths
}

fn compile_shim(include_dirs: &[PathBuf]) {
    let mut build = cc::Build::new();
    build
        .cpp(true)
        .file("shim/tm_ipopt_shim.cpp")
        .file("shim/tm_blas.cpp")
        .flag_if_supported("-std=c++11")
        .flag_if_supported("-Wno-unused-parameter")
        // tm_blas.cpp must round like the reference BLAS: no fused multiply-add.
        .flag_if_supported("-ffp-contract=off")
        // Debian's IpoptConfig needs this to find <cstddef>.
        .define("HAVE_CSTDDEF", None);
    for dir in include_dirs {
        build.include(dir);
    }
    build.compile("tm_ipopt_shim");
}

fn generate_bindings(include_dirs: &[PathBuf]) {
    let mut builder = bindgen::Builder::default()
        .header("shim/tm_ipopt_shim.h")
        .allowlist_function("tm_(app|mumps|kkt|blas)_.*")
        .allowlist_type("Tm.*")
        .allowlist_type("(Eval_.*_CB|Intermediate_CB|Number|Index|Int|Bool)")
        .allowlist_function("(CreateIpoptProblem|FreeIpoptProblem|IpoptSolve)")
        .allowlist_function("(AddIpopt.*Option|OpenIpoptOutputFile|SetIpoptProblemScaling)")
        .allowlist_type("ApplicationReturnStatus|AlgorithmMode")
        // Plain integer constants: an unknown status from C stays a value.
        .default_enum_style(bindgen::EnumVariation::Consts)
        .layout_tests(true)
        .generate_comments(false);
    for dir in include_dirs {
        builder = builder.clang_arg(format!("-I{}", dir.display()));
    }
    // bindgen panics (rather than erring) when libclang cannot be loaded.
    let generated = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| builder.generate()));
    let bindings = match generated {
        Ok(Ok(b)) => b,
        Ok(Err(e)) => fail(&format!("bindgen failed ({e})")),
        Err(_) => fail("bindgen could not load libclang"),
    };
    let out = PathBuf::from(env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
    bindings
        .write_to_file(out.join("bindings.rs"))
        .unwrap_or_else(|e| fail(&format!("cannot write bindings: {e}")));
}

fn join_paths(paths: &[PathBuf]) -> String {
    let parts: Vec<String> = paths.iter().map(|p| p.display().to_string()).collect();
    parts.join(":")
}

fn fail(reason: &str) -> ! {
    eprintln!("error: ipopt-sys: {reason}; {INSTALL_HINT}");
    std::process::exit(1);
}
