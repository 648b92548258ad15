//! Shared test support: export FMUs into a temporary folder, unpack them,
//! read their XML, find Python with fmpy.
#![allow(dead_code)]

pub mod fmi;

use mgfmu::models::Kind;
use mgfmu::system::System;
use std::path::{Path, PathBuf};

/// Export the given kinds of the reference system into a fresh temp dir.
pub fn export(kinds: &[Kind]) -> (tempfile::TempDir, Vec<PathBuf>) {
    export_system(&System::reference(), kinds)
}

pub fn export_system(system: &System, kinds: &[Kind]) -> (tempfile::TempDir, Vec<PathBuf>) {
    let dir = tempfile::tempdir().expect("temp dir");
    let lib = mgfmu::package::find_library(None).expect("libmgfmu.so is built beside the test binary");
    let fmus = mgfmu::package::export(system, kinds, &lib, dir.path()).expect("export");
    (dir, fmus)
}

/// Unpack an FMU into `dest` and return `dest`.
pub fn unpack(fmu: &Path, dest: &Path) -> PathBuf {
    let file = std::fs::File::open(fmu).expect("open fmu");
    let mut zip = zip::ZipArchive::new(file).expect("zip");
    zip.extract(dest).expect("extract");
    dest.to_path_buf()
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

/// The Python with fmpy and pythonfmu: $MGFMU_PYTHON or .venv/bin/python.
/// A missing one fails the test: the compliance checks are never skipped
/// (`.ci/run` installs it).
pub fn python() -> PathBuf {
    let path = std::env::var_os("MGFMU_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join(".venv/bin/python"));
    let ok = std::process::Command::new(&path)
        .args(["-c", "import fmpy, pythonfmu"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    assert!(ok, "{} cannot import fmpy and pythonfmu; run `bash .ci/run` (it creates .venv) or set MGFMU_PYTHON", path.display());
    path
}

/// Run Python code with arguments; returns (success, stdout + stderr).
pub fn run_python(python: &Path, code: &str, args: &[&str]) -> (bool, String) {
    let out = std::process::Command::new(python).arg("-c").arg(code).args(args).output().expect("run python");
    let text = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    (out.status.success(), text)
}
