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

/// Variables that differ only in their indices, more than this many, are
/// one row of the documentation: a 10,000-DG attack FMU would otherwise
/// carry 220 MB of HTML. The reference system's largest such group (an LTI
/// matrix of 4 x 4) stays listed in full.
const DOC_FOLD_ABOVE: usize = 16;

/// A variable's name with the numbers inside its brackets replaced by
/// index letters (`rx[12,40].omega` -> `rx[i,j].omega`), and how many
/// indices it has.
fn index_pattern(name: &str) -> (String, usize) {
    const LETTERS: [char; 4] = ['i', 'j', 'k', 'l'];
    let mut out = String::with_capacity(name.len());
    let (mut depth, mut indices, mut in_number) = (0usize, 0usize, false);
    for c in name.chars() {
        let digit = c.is_ascii_digit() && depth > 0;
        if digit && !in_number {
            out.push(LETTERS.get(indices).copied().unwrap_or('n'));
            indices += 1;
        } else if !digit {
            out.push(c);
        }
        in_number = digit;
        match c {
            '[' => depth += 1,
            ']' => depth = depth.saturating_sub(1),
            _ => {}
        }
    }
    (out, indices)
}

fn start_text(start: Option<&mgfmu_model::Start>) -> String {
    start
        .map(|s| match s {
            mgfmu_model::Start::Real(x) => mgfmu_fmi2::variables::format_real(*x),
            mgfmu_model::Start::Integer(i) => i.to_string(),
            mgfmu_model::Start::Boolean(b) => b.to_string(),
            mgfmu_model::Start::String(s) => html_escape(s),
        })
        .unwrap_or_default()
}

/// documentation/index.html: what the model is and every variable (groups
/// of more than [`DOC_FOLD_ABOVE`] that differ only in their indices as
/// one row each).
fn documentation(info: &ModelInfo, table: &VariableTable) -> String {
    use std::collections::HashMap;
    // Each variable with indices in its name is in the group of its
    // (pattern, causality, variability, unit); `members` in table order.
    let mut group_of: HashMap<(String, &str, &str, Option<&str>), usize> = HashMap::new();
    let mut groups: Vec<(String, Vec<usize>)> = Vec::new();
    let mut in_group: Vec<Option<usize>> = Vec::with_capacity(table.len());
    for (k, v) in table.iter().enumerate() {
        let (pattern, indices) = index_pattern(&v.name);
        if indices == 0 {
            in_group.push(None);
            continue;
        }
        let key = (pattern.clone(), v.causality.xml_name(), v.variability.xml_name(), v.unit.as_deref());
        let g = *group_of.entry(key).or_insert_with(|| {
            groups.push((pattern, Vec::new()));
            groups.len() - 1
        });
        groups[g].1.push(k);
        in_group.push(Some(g));
    }
    let vars: Vec<_> = table.iter().collect();
    let mut rows = String::new();
    let mut folded = 0usize;
    for (k, v) in vars.iter().enumerate() {
        let group = in_group[k].map(|g| &groups[g]).filter(|(_, members)| members.len() > DOC_FOLD_ABOVE);
        let (vr, name, start, description) = match group {
            Some((_, members)) if members[0] != k => continue,
            Some((pattern, members)) => {
                folded += 1;
                let first_start = start_text(v.start.as_ref());
                let same_start = members.iter().all(|&m| start_text(vars[m].start.as_ref()) == first_start);
                (
                    format!("{}, ... ({} variables)", v.vr, members.len()),
                    html_escape(pattern),
                    if same_start { first_start } else { "varies".to_string() },
                    format!("{}: {}", html_escape(&v.name), html_escape(&v.description)),
                )
            }
            None => (v.vr.to_string(), html_escape(&v.name), start_text(v.start.as_ref()), html_escape(&v.description)),
        };
        rows.push_str(&format!(
            "<tr><td>{vr}</td><td>{name}</td><td>{}</td><td>{}</td><td>{}</td><td>{start}</td><td>{description}</td></tr>\n",
            v.causality.xml_name(),
            v.variability.xml_name(),
            v.unit.as_deref().map(html_escape).unwrap_or_default(),
        ));
    }
    let n_in = table.iter().filter(|v| v.causality == Causality::Input).count();
    let n_out = table.iter().filter(|v| v.causality == Causality::Output).count();
    let folding = if folded > 0 {
        format!(
            " Groups of more than {DOC_FOLD_ABOVE} variables that differ only in their indices ({folded} groups) are one \
             row each; modelDescription.xml lists every variable."
        )
    } else {
        String::new()
    };
    format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{name}</title></head><body>\n\
         <h1>{name}</h1>\n<p>{desc}</p>\n<p>FMI 2.0 Co-Simulation, modelIdentifier <code>{id}</code>, \
         generated by {tool}. {n} variables ({n_in} inputs, {n_out} outputs). Units are SI.{folding}</p>\n\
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

/// zlib's level 3 rather than its default 6: a 1024-DG export 20 % faster
/// (deflate was a third of it), its FMUs 6 % larger (the model descriptions
/// are repetitive either way).
const DEFLATE_LEVEL: i64 = 3;

/// Write a zip in the given order, atomically: entries deflated, FMUs
/// (already archives) stored.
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
        // An FMU in an SSP is itself deflated: stored, it costs neither the
        // export nor the load an inflate.
        let (method, level) = if name.ends_with(".fmu") {
            (zip::CompressionMethod::Stored, None)
        } else {
            (zip::CompressionMethod::Deflated, Some(DEFLATE_LEVEL))
        };
        let options = zip::write::SimpleFileOptions::default()
            .compression_method(method)
            .compression_level(level)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn index_patterns_replace_the_numbers_in_brackets() {
        assert_eq!(index_pattern("rx[12,40].omega"), ("rx[i,j].omega".to_string(), 2));
        assert_eq!(index_pattern("der(dq.dg[3].i_ld)"), ("der(dq.dg[i].i_ld)".to_string(), 1));
        assert_eq!(index_pattern("lti.omega.F[1,2]"), ("lti.omega.F[i,j]".to_string(), 2));
        assert_eq!(index_pattern("beta2"), ("beta2".to_string(), 0));
    }

    /// The reference system's page lists every variable; a 64-DG attack
    /// FMU's folds its per-link groups into one row each, with their count.
    #[test]
    fn the_documentation_folds_large_index_groups_only() {
        let system = System::reference();
        let (info, table) = describe(Kind::Attack, &system).unwrap();
        let page = documentation(&info, &table);
        assert!(!page.contains("are one row each"));
        for v in table.iter() {
            assert!(page.contains(&format!("<td>{}</td>", html_escape(&v.name))), "{} missing", v.name);
        }

        let system = mgfmu_system::generated_system(64, 7);
        let (info, table) = describe(Kind::Attack, &system).unwrap();
        let page = documentation(&info, &table);
        let rx: Vec<_> = table.iter().filter(|v| index_pattern(&v.name).0 == "rx[i,j].omega").collect();
        assert!(rx.len() > DOC_FOLD_ABOVE, "{} receivers", rx.len());
        let row = format!("<tr><td>{}, ... ({} variables)</td><td>rx[i,j].omega</td>", rx[0].vr, rx.len());
        assert!(page.contains(&row), "no folded row {row}");
        assert!(page.contains(&format!("{}: {}", rx[0].name, html_escape(&rx[0].description))));
        assert!(!page.contains(&format!("<td>{}</td>", rx[1].name)), "a folded member is listed");
        assert!(page.contains("are one row each; modelDescription.xml lists every variable"));
        // A group whose start values differ says so (each link's noise has
        // its own seed); one whose starts agree shows the value.
        let row_of = |pattern: &str| {
            page.lines().find(|l| l.contains(&format!("<td>{pattern}</td>"))).unwrap_or_default().to_string()
        };
        assert!(row_of("link[i,j].omega.seed").contains("<td>varies</td>"), "{}", row_of("link[i,j].omega.seed"));
        assert!(row_of("link[i,j].omega.t_rec").contains("<td>0.0</td>"), "{}", row_of("link[i,j].omega.t_rec"));
    }
}
