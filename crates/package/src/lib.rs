//! Packaging: a `.fmu` archive per model, written with the `zip` crate.
//!
//! ```text
//! modelDescription.xml
//! binaries/<platform>/<modelIdentifier>.<ext>  the model's cdylib, renamed
//! resources/model.json                         the model, its GUID and its resolved configuration
//! resources/system.toml                        the system it was exported from (for people)
//! documentation/index.html                     the variable table, for people
//! ```
//!
//! Archives are reproducible: entries in a fixed order with a fixed date.
//! [`reference`] writes the reference system as an `.ssp`.
//!
//! The binaries are either this machine's ([`Platforms::Host`], the
//! cdylibs beside the `mgfmu` executable: a development build) or the
//! release builds of linux64 (glibc 2.17), win64 and darwin64 (x86_64 and
//! arm64, joined into one universal Mach-O here) that `scripts/build-fmus`
//! cross-compiles into `target/<triple>/release/`.

mod macho;
pub mod reference;

use mgfmu_export::resources::{ResourceFile, MODEL_FILE};
use mgfmu_fmi2::Causality;
use mgfmu_import::Platform;
use mgfmu_model::{ModelInfo, VariableTable};
use mgfmu_system::{Kind, ModelConfig, System};
use std::io::Write;
use std::path::{Path, PathBuf};

#[derive(Debug, thiserror::Error)]
pub enum PackageError {
    #[error("the {kind} FMU binary was not found (looked for {looked}); build it with `cargo build --release --workspace` or pass --lib-dir")]
    LibraryNotFound { kind: &'static str, looked: String },
    #[error(
        "the {platform} binary of the {kind} FMU is not built (looked for {looked}); build the three platforms with \
         `bash scripts/build-fmus` (it installs the cross toolchain: zig and cargo-zigbuild from PyPI, the rustup \
         targets), or export this machine's development binaries only with --platforms host"
    )]
    PlatformNotBuilt { platform: Platform, kind: &'static str, looked: String },
    #[error("unknown platform `{0}` (expected host, or a comma-separated list of linux64, win64, darwin64)")]
    UnknownPlatform(String),
    #[error("cannot join {paths} into one universal Mach-O: {message}")]
    Universal { paths: String, message: String },
    #[error("cannot read the shared library {path}: {source}")]
    ReadLibrary { path: String, source: std::io::Error },
    #[error("cannot write {path}: {source}")]
    Write { path: String, source: std::io::Error },
    #[error("cannot write {path}: {source}")]
    Zip { path: String, source: zip::result::ZipError },
    #[error("{kind} model of system `{system}`: {message}")]
    Model { kind: &'static str, system: String, message: String },
}

/// The cargo package and library name of a kind's cdylib.
fn crate_library_name(kind: Kind) -> String {
    format!("mgfmu_{}_fmu", kind.name())
}

/// The file cargo writes for a kind's cdylib on a platform.
fn library_file_name(kind: Kind, platform: Platform) -> String {
    let lib = crate_library_name(kind);
    match platform {
        Platform::Linux64 => format!("lib{lib}.so"),
        Platform::Win64 => format!("{lib}.dll"),
        Platform::Darwin64 => format!("lib{lib}.dylib"),
    }
}

/// Which binaries an export packs.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Platforms {
    /// This machine's cdylibs beside the running executable (or in a given
    /// folder): the quick path for development and tests.
    Host,
    /// Release builds of these platforms from `scripts/build-fmus`.
    Built(Vec<Platform>),
}

impl Platforms {
    /// Every platform `scripts/build-fmus` builds, in archive order.
    pub const ALL: [Platform; 3] = [Platform::Linux64, Platform::Win64, Platform::Darwin64];

    pub fn all() -> Platforms {
        Platforms::Built(Self::ALL.to_vec())
    }

    /// `host`, or a comma-separated list of platform folders.
    pub fn parse(s: &str) -> Result<Platforms, PackageError> {
        if s.trim() == "host" {
            return Ok(Platforms::Host);
        }
        let mut platforms = Vec::new();
        for name in s.split(',').map(str::trim) {
            let platform = Self::ALL
                .into_iter()
                .find(|p| p.folder() == name)
                .ok_or_else(|| PackageError::UnknownPlatform(name.to_string()))?;
            if !platforms.contains(&platform) {
                platforms.push(platform);
            }
        }
        Ok(Platforms::Built(platforms))
    }
}

/// The cargo target folders (under `target/`) where `scripts/build-fmus`
/// puts a platform's release binaries. linux64 is built for glibc 2.17
/// (`x86_64-unknown-linux-gnu.2.17` in cargo-zigbuild's spelling; the folder
/// drops the suffix); darwin64 is built per processor, and the export joins
/// the x86_64 and arm64 images into one universal Mach-O.
pub fn build_folders(platform: Platform) -> &'static [&'static str] {
    match platform {
        Platform::Linux64 => &["x86_64-unknown-linux-gnu"],
        Platform::Win64 => &["x86_64-pc-windows-gnu"],
        Platform::Darwin64 => &["x86_64-apple-darwin", "aarch64-apple-darwin"],
    }
}

/// The binaries an export packs: per kind, per platform, the file (or, for
/// a universal darwin64 binary, the one-processor files joined into it).
#[derive(Debug, Clone, Default)]
pub struct Binaries {
    files: Vec<(Kind, Platform, Vec<PathBuf>)>,
}

impl Binaries {
    /// The host platform's binaries of `kinds` in `dir`, or beside the
    /// running executable (cargo puts the cdylibs next to `mgfmu`; test
    /// binaries sit one level deeper, in `deps/`), or in `$MGFMU_LIB_DIR`.
    pub fn host(kinds: &[Kind], dir: Option<&Path>) -> Result<Binaries, PackageError> {
        let platform = Platform::host().unwrap_or(Platform::Linux64);
        let mut dirs = Vec::new();
        match dir {
            Some(d) => dirs.push(d.to_path_buf()),
            None => {
                if let Some(d) = std::env::var_os("MGFMU_LIB_DIR") {
                    dirs.push(PathBuf::from(d));
                }
                if let Ok(exe) = std::env::current_exe() {
                    if let Some(d) = exe.parent() {
                        dirs.push(d.to_path_buf());
                        if let Some(up) = d.parent() {
                            dirs.push(up.to_path_buf());
                        }
                    }
                }
            }
        }
        let mut files = Vec::new();
        for &kind in kinds {
            let name = library_file_name(kind, platform);
            let candidates: Vec<PathBuf> = dirs.iter().map(|d| d.join(&name)).collect();
            let found =
                candidates.iter().find(|p| p.is_file()).cloned().ok_or_else(|| PackageError::LibraryNotFound {
                    kind: kind.name(),
                    looked: candidates.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", "),
                })?;
            files.push((kind, platform, vec![found]));
        }
        Ok(Binaries { files })
    }

    /// The release builds of `platforms` in `<target>/<build folder>/release/`,
    /// `<target>` being `target_dir`, or else `$CARGO_TARGET_DIR`, the cargo
    /// target folder the running executable sits in, or `./target`.
    pub fn built(kinds: &[Kind], platforms: &[Platform], target_dir: Option<&Path>) -> Result<Binaries, PackageError> {
        let mut targets = Vec::new();
        match target_dir {
            Some(d) => targets.push(d.to_path_buf()),
            None => {
                if let Some(d) = std::env::var_os("CARGO_TARGET_DIR") {
                    targets.push(PathBuf::from(d));
                }
                // target/<profile>/mgfmu, or target/<profile>/deps/<test>.
                if let Ok(exe) = std::env::current_exe() {
                    targets.extend(exe.ancestors().skip(2).take(2).map(Path::to_path_buf));
                }
                targets.push(PathBuf::from("target"));
            }
        }
        let mut files = Vec::new();
        for &platform in platforms {
            for &kind in kinds {
                let name = library_file_name(kind, platform);
                let mut images = Vec::new();
                for folder in build_folders(platform) {
                    let candidates: Vec<PathBuf> =
                        targets.iter().map(|t| t.join(folder).join("release").join(&name)).collect();
                    let found = candidates.iter().find(|p| p.is_file()).cloned().ok_or_else(|| {
                        PackageError::PlatformNotBuilt {
                            platform,
                            kind: kind.name(),
                            looked: candidates.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", "),
                        }
                    })?;
                    images.push(found);
                }
                files.push((kind, platform, images));
            }
        }
        Ok(Binaries { files })
    }

    /// [`Binaries::host`] (from `lib_dir`) or [`Binaries::built`] (from `target_dir`).
    pub fn of_platforms(
        kinds: &[Kind],
        platforms: &Platforms,
        lib_dir: Option<&Path>,
        target_dir: Option<&Path>,
    ) -> Result<Binaries, PackageError> {
        match platforms {
            Platforms::Host => Binaries::host(kinds, lib_dir),
            Platforms::Built(list) => Binaries::built(kinds, list, target_dir),
        }
    }

    fn of(&self, kind: Kind) -> impl Iterator<Item = &(Kind, Platform, Vec<PathBuf>)> {
        self.files.iter().filter(move |(k, _, _)| *k == kind)
    }
}

fn model_error(config: &ModelConfig, system: &System, message: String) -> PackageError {
    PackageError::Model { kind: config.kind().name(), system: system.name.clone(), message }
}

/// The resolved configurations of `kinds`, with errors that name the model.
fn configs(system: &System, kinds: &[Kind]) -> Result<Vec<ModelConfig>, PackageError> {
    mgfmu_system::resolve::resolve(system, kinds).map_err(|e| PackageError::Model {
        kind: e.kind,
        system: e.system,
        message: e.message,
    })
}

/// A kind's metadata and variable table for `system`.
pub fn describe(kind: Kind, system: &System) -> Result<(ModelInfo, VariableTable), PackageError> {
    let config = configs(system, &[kind])?.remove(0);
    config.describe().map_err(|e| model_error(&config, system, e.0))
}

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// documentation/index.html: what the model is and every variable.
fn documentation(info: &ModelInfo, table: &VariableTable) -> String {
    let mut rows = String::new();
    for v in table.iter() {
        let start = v.start.as_ref().map(|s| match s {
            mgfmu_model::Start::Real(x) => mgfmu_fmi2::variables::format_real(*x),
            mgfmu_model::Start::Integer(i) => i.to_string(),
            mgfmu_model::Start::Boolean(b) => b.to_string(),
            mgfmu_model::Start::String(s) => html_escape(s),
        });
        rows.push_str(&format!(
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            v.vr,
            html_escape(&v.name),
            v.causality.xml_name(),
            v.variability.xml_name(),
            v.unit.as_deref().map(html_escape).unwrap_or_default(),
            start.unwrap_or_default(),
            html_escape(&v.description)
        ));
    }
    let n_in = table.iter().filter(|v| v.causality == Causality::Input).count();
    let n_out = table.iter().filter(|v| v.causality == Causality::Output).count();
    format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{name}</title></head><body>\n\
         <h1>{name}</h1>\n<p>{desc}</p>\n<p>FMI 2.0 Co-Simulation, modelIdentifier <code>{id}</code>, \
         generated by {tool}. {n} variables ({n_in} inputs, {n_out} outputs). Units are SI.</p>\n\
         <table border=\"1\"><tr><th>vr</th><th>name</th><th>causality</th><th>variability</th>\
         <th>unit</th><th>start</th><th>description</th></tr>\n{rows}</table>\n</body></html>\n",
        name = html_escape(&info.model_name),
        desc = html_escape(&info.description),
        id = info.model_identifier,
        tool = mgfmu_model::describe::GENERATION_TOOL,
        n = table.len(),
    )
}

/// `resources/model.json` of a configuration.
fn model_file(config: &ModelConfig, guid: &str) -> Vec<u8> {
    fn file<C: serde::Serialize>(model: &str, guid: &str, config: &C) -> Vec<u8> {
        let f = ResourceFile { model: model.to_string(), guid: guid.to_string(), config };
        // Serializing plain data into memory cannot fail.
        serde_json::to_vec(&f).unwrap_or_default()
    }
    let kind = config.kind().name();
    match config {
        ModelConfig::Attack(c) => file(kind, guid, c),
        ModelConfig::Controller(c) => file(kind, guid, c),
        ModelConfig::Plant(c) => file(kind, guid, c),
    }
}

/// Write one `.fmu`. The archive is first written beside the target and
/// renamed into place, so a failure never leaves a truncated FMU.
fn write_fmu(
    config: &ModelConfig,
    system: &System,
    binaries: &[(Platform, Vec<u8>)],
    out: &Path,
) -> Result<(), PackageError> {
    let (info, table) = config.describe().map_err(|e| model_error(config, system, e.0))?;
    let md = mgfmu_model::model_description(&info, &table);
    let id = &info.model_identifier;
    let mut entries: Vec<(String, Vec<u8>)> = vec![("modelDescription.xml".into(), md.to_xml().into_bytes())];
    for (platform, bytes) in binaries {
        entries.push((platform.binary_path(id), bytes.clone()));
    }
    entries.push((format!("resources/{MODEL_FILE}"), model_file(config, &md.guid)));
    entries.push(("resources/system.toml".into(), system.to_toml().into_bytes()));
    entries.push(("documentation/index.html".into(), documentation(&info, &table).into_bytes()));
    write_zip(out, &entries)
}

/// Write a zip with deflated entries in the given order, atomically.
pub fn write_zip(out: &Path, entries: &[(String, Vec<u8>)]) -> Result<(), PackageError> {
    let tmp = out.with_extension("partial");
    let werr = |source| PackageError::Write { path: tmp.display().to_string(), source };
    let zerr = |source| PackageError::Zip { path: tmp.display().to_string(), source };
    let file = std::fs::File::create(&tmp).map_err(werr)?;
    let mut zip = zip::ZipWriter::new(file);
    let date = zip::DateTime::from_date_and_time(2024, 1, 1, 0, 0, 0).unwrap_or_default();
    for (name, data) in entries {
        let binary = name.starts_with("binaries/");
        let mode = if binary { 0o755 } else { 0o644 };
        let options = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated)
            .last_modified_time(date)
            .unix_permissions(mode);
        zip.start_file(name.as_str(), options).map_err(zerr)?;
        zip.write_all(data).map_err(werr)?;
    }
    zip.finish().map_err(zerr)?;
    std::fs::rename(&tmp, out).map_err(|source| PackageError::Write { path: out.display().to_string(), source })
}

/// `mgfmu export`: one FMU per kind into `dir`; returns the paths written.
pub fn export(system: &System, kinds: &[Kind], binaries: &Binaries, dir: &Path) -> Result<Vec<PathBuf>, PackageError> {
    let configs = configs(system, kinds)?;
    write_fmus(system, &configs, binaries, dir)
}

/// [`export`], plus `<dir>/<system>.ssp` when all three kinds are exported,
/// from one resolution of the system. Returns the FMUs and the SSP written.
pub fn export_with_ssp(
    system: &System,
    kinds: &[Kind],
    binaries: &Binaries,
    dir: &Path,
) -> Result<(Vec<PathBuf>, Option<PathBuf>), PackageError> {
    let configs = configs(system, kinds)?;
    let fmus = write_fmus(system, &configs, binaries, dir)?;
    let complete = Kind::ALL.iter().all(|k| kinds.contains(k));
    let ssp = if complete { Some(reference::write_ssp_of(system, &configs, dir)?) } else { None };
    Ok((fmus, ssp))
}

fn write_fmus(
    system: &System,
    configs: &[ModelConfig],
    binaries: &Binaries,
    dir: &Path,
) -> Result<Vec<PathBuf>, PackageError> {
    std::fs::create_dir_all(dir).map_err(|source| PackageError::Write { path: dir.display().to_string(), source })?;
    let mut written = Vec::new();
    for config in configs {
        let kind = config.kind();
        let mut bins = Vec::new();
        for (_, platform, paths) in binaries.of(kind) {
            let mut images = Vec::new();
            for path in paths {
                let bytes = std::fs::read(path)
                    .map_err(|source| PackageError::ReadLibrary { path: path.display().to_string(), source })?;
                images.push(bytes);
            }
            let bytes = if images.len() == 1 {
                images.remove(0)
            } else {
                macho::universal(&images).map_err(|message| PackageError::Universal {
                    paths: paths.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(" + "),
                    message,
                })?
            };
            bins.push((*platform, bytes));
        }
        let out = dir.join(format!("{}.fmu", kind.model_identifier()));
        write_fmu(config, system, &bins, &out)?;
        written.push(out);
    }
    Ok(written)
}

/// The generated modelDescription.xml of each kind, keyed by file name
/// (`<modelIdentifier>.xml`), as checked in under `modelDescription/`.
pub fn model_descriptions(system: &System, kinds: &[Kind]) -> Result<Vec<(String, String)>, PackageError> {
    configs(system, kinds)?
        .iter()
        .map(|config| {
            let (info, table) = config.describe().map_err(|e| model_error(config, system, e.0))?;
            Ok((format!("{}.xml", info.model_identifier), mgfmu_model::model_description(&info, &table).to_xml()))
        })
        .collect()
}
