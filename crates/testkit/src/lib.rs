//! Test support shared by the crates' test binaries.
//!
//! The FMU binaries are the `mgfmu-*-fmu` cdylib crates. A test that exports
//! an FMU first has cargo build them (once per test process, in the profile
//! the test runs in), so `cargo test --workspace` never packs a stale
//! binary; `MGFMU_TEST_NO_BUILD=1` skips that and uses what is there.

pub mod fmi;

use mgfmu_system::{Kind, System};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

/// The cargo target folder of the running test binary's profile
/// (`target/debug` for `target/debug/deps/tests-…`).
pub fn profile_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("current exe");
    let deps = exe.parent().expect("test binary folder");
    if deps.file_name().is_some_and(|n| n == "deps") {
        deps.parent().expect("profile folder").to_path_buf()
    } else {
        deps.to_path_buf()
    }
}

/// The folder holding the host FMU binaries, built and up to date.
pub fn lib_dir() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = profile_dir();
        if std::env::var_os("MGFMU_TEST_NO_BUILD").is_none() {
            build_fmu_crates(&dir);
        }
        dir
    })
}

fn build_fmu_crates(profile: &Path) {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut cmd = Command::new(cargo);
    cmd.current_dir(&workspace).args(["build", "--quiet"]);
    for kind in Kind::ALL {
        cmd.args(["-p", &format!("mgfmu-{}-fmu", kind.name())]);
    }
    if profile.file_name().is_some_and(|n| n == "release") {
        cmd.arg("--release");
    }
    // The test binary's own target folder, wherever CARGO_TARGET_DIR put it.
    if let Some(target) = profile.parent() {
        cmd.arg("--target-dir").arg(target);
    }
    let status = cmd.status().expect("run cargo build for the FMU crates");
    assert!(status.success(), "cargo build of the mgfmu-*-fmu crates failed");
}

/// Export the given kinds of the reference system into a fresh temp dir.
pub fn export(kinds: &[Kind]) -> (tempfile::TempDir, Vec<PathBuf>) {
    export_system(&System::reference(), kinds)
}

pub fn export_system(system: &System, kinds: &[Kind]) -> (tempfile::TempDir, Vec<PathBuf>) {
    let dir = tempfile::tempdir().expect("temp dir");
    let binaries = mgfmu_package::Binaries::host(kinds, Some(lib_dir())).expect("the FMU cdylibs are built");
    let fmus = mgfmu_package::export(system, kinds, &binaries, dir.path()).expect("export");
    (dir, fmus)
}

/// Unpack an FMU into `dest` and return `dest`.
pub fn unpack(fmu: &Path, dest: &Path) -> PathBuf {
    let file = std::fs::File::open(fmu).expect("open fmu");
    let mut zip = zip::ZipArchive::new(file).expect("zip");
    zip.extract(dest).expect("extract");
    dest.to_path_buf()
}

/// The entries of a zip archive, in archive order.
pub fn zip_entries(bytes: &[u8]) -> Vec<(String, Vec<u8>)> {
    use std::io::Read;
    let mut zip = zip::ZipArchive::new(std::io::Cursor::new(bytes)).expect("zip");
    (0..zip.len())
        .map(|i| {
            let mut f = zip.by_index(i).expect("entry");
            let mut data = Vec::new();
            f.read_to_end(&mut data).expect("read entry");
            (f.name().to_string(), data)
        })
        .collect()
}

/// The value of attribute `name` on the first element carrying it.
pub fn xml_attr(xml: &str, name: &str) -> String {
    let key = format!("{name}=\"");
    let start = xml.find(&key).unwrap_or_else(|| panic!("no {name} in XML")) + key.len();
    let end = xml[start..].find('"').expect("closing quote") + start;
    xml[start..end].to_string()
}

/// The value reference of a variable in a modelDescription.xml.
pub fn value_reference(xml: &str, variable: &str) -> u32 {
    let key = format!("name=\"{variable}\" valueReference=\"");
    let start = xml.find(&key).unwrap_or_else(|| panic!("no variable {variable}")) + key.len();
    let end = xml[start..].find('"').expect("quote") + start;
    xml[start..end].parse().expect("vr")
}

/// The workspace root (for checked-in data: systems/, scenarios/, modelDescription/).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").canonicalize().expect("workspace root")
}

/// The Python with fmpy and pythonfmu: $MGFMU_PYTHON or .venv/bin/python.
/// A missing one fails the test: the compliance checks are never skipped
/// (`.ci/run` installs it).
pub fn python() -> PathBuf {
    let path = std::env::var_os("MGFMU_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace_root().join(".venv/bin/python"));
    let ok = Command::new(&path)
        .args(["-c", "import fmpy, pythonfmu"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    assert!(
        ok,
        "{} cannot import fmpy and pythonfmu; run `bash .ci/run` (it creates .venv) or set MGFMU_PYTHON",
        path.display()
    );
    path
}

/// Run Python code with arguments; returns (success, stdout + stderr).
pub fn run_python(python: &Path, code: &str, args: &[&str]) -> (bool, String) {
    let out = Command::new(python).arg("-c").arg(code).args(args).output().expect("run python");
    let text = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    (out.status.success(), text)
}
