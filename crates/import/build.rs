fn main() {
    // The importer-side logger shim (see csrc/log_shim.c).
    println!("cargo:rerun-if-changed=csrc/log_shim.c");
    cc::Build::new().file("csrc/log_shim.c").warnings(true).compile("mgfmu_log_shim");
}
