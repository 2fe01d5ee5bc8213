//! Build script: generates the C header of the Rust ABI (cbindgen) and compiles the C++ shim
//! (cc) against the src/ tree of Debian's source package of the installed LAMMPS, which
//! tools/lammps-src.sh fetches once and caches under target/lammps-src.

use std::env;
use std::path::{Path, PathBuf};
use std::process::Command;

fn fail(msg: &str) -> ! {
    eprintln!("\nlammps-dmp build: {msg}\n");
    println!("cargo:warning=lammps-dmp: {msg}");
    std::process::exit(1);
}

fn lammps_tree(manifest: &Path) -> PathBuf {
    if let Ok(p) = env::var("DMP_LAMMPS_TREE") {
        return PathBuf::from(p);
    }
    let target = env::var("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|_| manifest.join("target"));
    let cache = target.join("lammps-src");
    let out = Command::new(manifest.join("tools/lammps-src.sh"))
        .arg(&cache)
        .output()
        .unwrap_or_else(|e| fail(&format!("cannot run tools/lammps-src.sh: {e}")));
    if !out.status.success() {
        fail(String::from_utf8_lossy(&out.stderr).trim());
    }
    PathBuf::from(String::from_utf8_lossy(&out.stdout).trim())
}

fn mpi_include_dirs() -> Vec<PathBuf> {
    let out = Command::new("mpicxx").arg("--showme:incdirs").output();
    match out {
        Ok(o) if o.status.success() => String::from_utf8_lossy(&o.stdout).split_whitespace().map(PathBuf::from).collect(),
        _ => fail("mpicxx not found: apt-get install libopenmpi-dev openmpi-bin"),
    }
}

fn main() {
    let manifest = PathBuf::from(env::var("CARGO_MANIFEST_DIR").unwrap());
    println!("cargo:rerun-if-changed=cpp-shim");
    println!("cargo:rerun-if-changed=rust/ffi.rs");
    println!("cargo:rerun-if-changed=cbindgen.toml");
    println!("cargo:rerun-if-env-changed=DMP_LAMMPS_TREE");

    if !Path::new("/usr/lib/x86_64-linux-gnu/liblammps.so").exists() && env::var("DMP_LAMMPS_TREE").is_err() {
        fail("liblammps.so not found: apt-get install lammps liblammps-dev");
    }

    // 1. the C header of rust/ffi.rs, committed as cpp-shim/dmp_core.h (rewritten only when the
    //    ABI changed; the test suite fails if the committed copy is stale)
    let cfg = cbindgen::Config::from_file(manifest.join("cbindgen.toml"))
        .unwrap_or_else(|e| fail(&format!("cbindgen.toml: {e}")));
    cbindgen::Builder::new()
        .with_config(cfg)
        .with_src(manifest.join("rust/ffi.rs"))
        .generate()
        .unwrap_or_else(|e| fail(&format!("cbindgen: {e}")))
        .write_to_file(manifest.join("cpp-shim/dmp_core.h"));

    // 2. the C++ shim
    let tree = lammps_tree(&manifest);
    let src = tree.join("src");
    if !src.join("pair.h").exists() {
        fail(&format!("{} has no LAMMPS src/pair.h", src.display()));
    }
    let mut files: Vec<PathBuf> = std::fs::read_dir(manifest.join("cpp-shim"))
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "cpp"))
        .collect();
    files.sort();
    let mut b = cc::Build::new();
    b.cpp(true)
        .files(&files)
        .include(manifest.join("cpp-shim"))
        .include(&src)
        .define("LAMMPS_SMALLBIG", None)
        .define("OMPI_SKIP_MPICXX", "1")
        .flag("-std=c++11")
        .flag_if_supported("-Wno-unused-parameter")
        // ERROR lines name the shim's sources as cpp-shim/<file>.cpp, as LAMMPS' own name src/...,
        // wherever the package was built
        .flag_if_supported(format!("-ffile-prefix-map={}/=", manifest.display()))
        .warnings(true);
    for d in mpi_include_dirs() {
        b.include(d);
    }
    b.compile("dmpshim");

    println!("cargo:rustc-link-search=native=/usr/lib/x86_64-linux-gnu");
    println!("cargo:rustc-link-lib=dylib=lammps");
    println!("cargo:rustc-link-lib=dylib=mpi");
    println!("cargo:rustc-link-lib=dylib=dl");
}
