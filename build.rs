//! With the `mujoco` feature, the binaries and tests find MuJoCo's shared library at run time
//! without a loader path set by hand: the folder mujoco-rs links from is baked in as an rpath.
fn main() {
    println!("cargo:rerun-if-env-changed=MUJOCO_DYNAMIC_LINK_DIR");
    if std::env::var_os("CARGO_FEATURE_MUJOCO").is_none() {
        return;
    }
    let dir = std::env::var("MUJOCO_DYNAMIC_LINK_DIR").unwrap_or_default();
    if !std::path::Path::new(&dir).join("libmujoco.so").exists() {
        panic!("the mujoco feature needs MuJoCo 3.3.7 in {dir:?}: run `bash scripts/mujoco.sh` first");
    }
    println!("cargo:rustc-link-arg=-Wl,-rpath,{dir}");
}
