//! SSP 1.0 system structure: reading `SystemStructure.ssd` (from a `.ssp`
//! zip or a folder) with quick-xml, and writing one.
//!
//! Supported: one flat system of FMU components; connectors with an
//! optional type; connections between component connectors; parameter
//! bindings on components and on the system, inline (`ssd:ParameterValues`
//! holding an `ssv:ParameterSet`) or from an `.ssv` file in the package;
//! `ssd:DefaultExperiment` start and stop time, and the macro step from the
//! Open Simulation Platform annotation that libcosim reads
//! (`com.opensimulationplatform` / `osp:FixedStepAlgorithm baseStepSize`).
//! Anything else the master would silently get wrong (nested systems,
//! connections to the system boundary, parameter mappings, signal
//! dictionaries, transformations on connections) is rejected with an error
//! that says where it is.

use crate::archive::{safe_relative_path as safe_entry_path, Limits};
use crate::fmu::unpack_zip as unpack_zip_with;
use mgfmu_fmi2::BaseType as VarType;
use quick_xml::events::Event;
use quick_xml::name::ResolveResult;
use quick_xml::NsReader;
use std::path::{Path, PathBuf};
use std::rc::Rc;
use std::sync::atomic::{AtomicUsize, Ordering};

const NS_SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
const NS_SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
const NS_SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
const NS_OSP: &str = "http://opensimulationplatform.com/SSP/OSPAnnotations";
const OSP_ANNOTATION: &str = "com.opensimulationplatform";
pub const SSD_FILE: &str = "SystemStructure.ssd";

#[derive(Debug, thiserror::Error)]
#[error("{file}: {message}")]
pub struct SspError {
    file: String,
    message: String,
}

/// A parameter value as written in an `ssv:ParameterSet`.
#[derive(Debug, Clone, PartialEq)]
pub enum ParamValue {
    Real(f64),
    Integer(i64),
    Boolean(bool),
    String(String),
}

impl ParamValue {
    pub fn type_name(&self) -> &'static str {
        match self {
            ParamValue::Real(_) => "Real",
            ParamValue::Integer(_) => "Integer",
            ParamValue::Boolean(_) => "Boolean",
            ParamValue::String(_) => "String",
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// Variable name inside the component (prefix already stripped).
    pub name: String,
    pub value: ParamValue,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Connector {
    pub name: String,
    /// input, output, inout, parameter, calculatedParameter.
    pub kind: String,
    pub var_type: Option<VarType>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ComponentDef {
    pub name: String,
    /// The FMU, relative to the SSP root.
    pub source: String,
    pub connectors: Vec<Connector>,
    pub parameters: Vec<Parameter>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ConnectionDef {
    pub start_element: String,
    pub start_connector: String,
    pub end_element: String,
    pub end_connector: String,
}

impl std::fmt::Display for ConnectionDef {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}.{} -> {}.{}", self.start_element, self.start_connector, self.end_element, self.end_connector)
    }
}

#[derive(Debug, Clone, Default, PartialEq)]
pub struct Experiment {
    pub start: Option<f64>,
    pub stop: Option<f64>,
    pub step: Option<f64>,
}

/// The parsed system structure.
#[derive(Debug, Clone, PartialEq)]
pub struct Ssd {
    pub name: String,
    pub system_name: String,
    pub components: Vec<ComponentDef>,
    pub connections: Vec<ConnectionDef>,
    pub experiment: Experiment,
}

/// Where each element of the parsed SSD is (1-based lines of its start
/// tag), for the system check's messages. Parameters from an `.ssv` file
/// point at their `ssd:ParameterBinding`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SsdLines {
    /// The SSD as messages show it (`x.ssp:SystemStructure.ssd`).
    pub file: String,
    pub components: Vec<usize>,
    pub connectors: Vec<Vec<usize>>,
    pub parameters: Vec<Vec<usize>>,
    pub connections: Vec<usize>,
}

/// Where an SSP lives: a folder, or a `.ssp` unpacked into a temporary
/// folder (removed on drop).
pub struct SspPackage {
    root: PathBuf,
    _unpacked: Option<tempfile::TempDir>,
    pub ssd: Ssd,
    /// The archive limits for the `.ssp` and the FMUs it names.
    pub limits: Limits,
    pub lines: SsdLines,
}

impl SspPackage {
    /// Open a `.ssp` archive, a folder holding `SystemStructure.ssd`, or a
    /// `.ssd` file directly (its folder is the root), with the given archive
    /// limits (also used for the FMUs).
    pub fn open_with(path: &Path, limits: &Limits) -> Result<SspPackage, SspError> {
        Ok(SspPackage::open_inner::<()>(path, limits, None, &mut |_: Ready<'_>, _: &Path, _: &()| {})?.0)
    }

    /// [`SspPackage::open_with`], and `prefetch` run, on a second thread
    /// while the SSD is read and then on both, for every FMU file the SSD
    /// text names in a `source="....fmu"` attribute (a plain scan: a source
    /// it misses is simply not prefetched), the largest first. Each result
    /// comes with the path [`SspPackage::resolve`] gives for that source.
    /// At 1024 DGs reading the SSD takes as long as opening one FMU.
    pub fn open_prefetching<T: Send>(
        path: &Path,
        limits: &Limits,
        prefetch: impl Fn(&Path) -> T + Sync,
    ) -> Result<(SspPackage, Vec<(PathBuf, T)>), SspError> {
        SspPackage::open_inner(path, limits, Some(&prefetch), &mut |_: Ready<'_>, _: &Path, _: &T| {})
    }

    /// [`SspPackage::open_prefetching`], and `ready` called on this thread
    /// with each prefetched result as soon as it is there (in the order they
    /// complete, also those of the other thread), once the SSD was read:
    /// the caller can start on an FMU while the others are still opening.
    pub fn open_prefetching_with<T: Send>(
        path: &Path,
        limits: &Limits,
        prefetch: impl Fn(&Path) -> T + Sync,
        ready: &mut dyn FnMut(Ready<'_>, &Path, &T),
    ) -> Result<(SspPackage, Vec<(PathBuf, T)>), SspError> {
        SspPackage::open_inner(path, limits, Some(&prefetch), ready)
    }

    fn open_inner<T: Send>(
        path: &Path,
        limits: &Limits,
        prefetch: Option<&(dyn Fn(&Path) -> T + Sync)>,
        ready: &mut dyn FnMut(Ready<'_>, &Path, &T),
    ) -> Result<(SspPackage, Vec<(PathBuf, T)>), SspError> {
        let shown = path.display().to_string();
        let err = |message: String| SspError { file: shown.clone(), message };
        let is_ssd = path.is_file() && path.extension().is_some_and(|e| e == "ssd");
        let (root, unpacked, kept) = if path.is_dir() {
            (path.to_path_buf(), None, None)
        } else if is_ssd {
            (path.parent().map(Path::to_path_buf).unwrap_or_default(), None, None)
        } else if path.is_file() {
            let dir = tempfile::Builder::new()
                .prefix("mgfmu-ssp-")
                .tempdir()
                .map_err(|e| err(format!("cannot create a temporary folder: {e}")))?;
            let kept = unpack_zip_with(path, dir.path(), limits, SSD_FILE).map_err(|e| err(e.to_string()))?;
            (dir.path().to_path_buf(), Some(dir), kept)
        } else {
            return Err(err("no such file or folder".into()));
        };
        let ssd_path = if is_ssd { path.to_path_buf() } else { root.join(SSD_FILE) };
        let text = match kept {
            Some(bytes) => String::from_utf8(bytes).map_err(|e| format!("it is not UTF-8: {e}")),
            None => std::fs::read_to_string(&ssd_path).map_err(|e| e.to_string()),
        }
        .map_err(|e| err(format!("cannot read {SSD_FILE}: {e}")))?;
        let in_zip = unpacked.is_some();
        let mut hinted: Vec<PathBuf> = Vec::new();
        for source in prefetch.map(|_| fmu_sources_named(&text)).unwrap_or_default() {
            if let Ok(p) = resolve_source(&root, &source, in_zip) {
                if p.is_file() && !hinted.contains(&p) {
                    hinted.push(p);
                }
            }
        }
        let hinted = largest_first(hinted);
        let next = AtomicUsize::new(0);
        let take = || hinted.get(next.fetch_add(1, Ordering::Relaxed));
        let (parsed, prefetched) = std::thread::scope(|scope| {
            let (done_tx, done_rx) = std::sync::mpsc::channel::<(PathBuf, T)>();
            let helper = match prefetch {
                Some(f) if !hinted.is_empty() => Some(scope.spawn(move || {
                    while let Some(p) = take() {
                        if done_tx.send((p.clone(), f(p))).is_err() {
                            break;
                        }
                    }
                })),
                _ => {
                    drop(done_tx);
                    None
                }
            };
            let parsed = parse_ssd_located(&text, &format!("{shown}:{SSD_FILE}"), &|source: &str| {
                read_package_file(&root, source, in_zip)
            });
            let mut prefetched = Vec::new();
            match (&parsed, prefetch) {
                (Ok((ssd, _)), Some(f)) => {
                    let resolve = |source: &str| resolve_source(&root, source, in_zip);
                    let mut arrived = |(p, result): (PathBuf, T), done: &mut Vec<(PathBuf, T)>| {
                        ready(Ready { ssd, resolve: &resolve }, &p, &result);
                        done.push((p, result));
                    };
                    loop {
                        while let Ok(x) = done_rx.try_recv() {
                            arrived(x, &mut prefetched);
                        }
                        if let Some(p) = take() {
                            let result = f(p);
                            arrived((p.clone(), result), &mut prefetched);
                            continue;
                        }
                        // Nothing left to start: what the helper still opens.
                        match done_rx.recv() {
                            Ok(x) => arrived(x, &mut prefetched),
                            Err(_) => break,
                        }
                    }
                }
                _ => {
                    // Nothing will be opened: let the helper stop.
                    next.store(usize::MAX / 2, Ordering::Relaxed);
                    drop(done_rx);
                }
            }
            if let Some(h) = helper {
                h.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic));
            }
            (parsed, prefetched)
        });
        let (ssd, lines) = parsed?;
        Ok((SspPackage { root, _unpacked: unpacked, ssd, limits: *limits, lines }, prefetched))
    }

    /// The path of a component's FMU. Inside a `.ssp` the source must stay
    /// inside the package; a folder system may point anywhere relative.
    pub fn resolve(&self, source: &str) -> Result<PathBuf, String> {
        resolve_source(&self.root, source, self._unpacked.is_some())
    }
}

/// What [`SspPackage::open_prefetching_with`] tells of the package while
/// it opens the FMUs: the SSD as read, and where a component's source is.
#[derive(Clone, Copy)]
pub struct Ready<'a> {
    pub ssd: &'a Ssd,
    resolve: &'a dyn Fn(&str) -> Result<PathBuf, String>,
}

impl Ready<'_> {
    /// As [`SspPackage::resolve`].
    pub fn resolve(&self, source: &str) -> Result<PathBuf, String> {
        (self.resolve)(source)
    }
}

/// Largest first, by what the archives unpack to (the work of opening
/// one, which their file sizes do not tell: a 30 MB model description
/// deflates to 1 MB), so that the last FMU to start is a short one.
fn largest_first(paths: Vec<PathBuf>) -> Vec<PathBuf> {
    let mut sized: Vec<(u64, PathBuf)> = paths.into_iter().map(|p| (unpacked_size(&p), p)).collect();
    sized.sort_by_key(|(size, _)| std::cmp::Reverse(*size));
    sized.into_iter().map(|(_, p)| p).collect()
}

/// What an FMU archive unpacks to (its central directory's sizes), 0 when
/// it cannot be read: an ordering hint only, the unpacker checks the archive.
fn unpacked_size(path: &Path) -> u64 {
    let size = std::fs::File::open(path)
        .ok()
        .and_then(|f| zip::ZipArchive::new(std::io::BufReader::new(f)).ok())
        .and_then(|z| z.decompressed_size());
    size.map_or(0, |s| u64::try_from(s).unwrap_or(u64::MAX))
}

/// The values of `source="...fmu"` attributes in an SSD's text, unescaped,
/// in order; a hint only (see [`SspPackage::open_prefetching`]).
fn fmu_sources_named(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    for (at, _) in text.match_indices("source=") {
        let rest = &text[at + "source=".len()..];
        let Some(quote) = rest.chars().next().filter(|c| *c == '"' || *c == '\'') else { continue };
        let Some(end) = rest[1..].find(quote) else { continue };
        let raw = &rest[1..1 + end];
        if raw.len() > 4 && raw.as_bytes()[raw.len() - 4..].eq_ignore_ascii_case(b".fmu") {
            if let Ok(value) = quick_xml::escape::unescape(raw) {
                out.push(value.into_owned());
            }
        }
    }
    out
}

fn resolve_source(root: &Path, source: &str, in_zip: bool) -> Result<PathBuf, String> {
    let rel = source.strip_prefix("./").unwrap_or(source);
    if let Some(abs) = rel.strip_prefix("file://") {
        if in_zip {
            return Err(format!("source `{source}` points outside the .ssp package"));
        }
        return Ok(PathBuf::from(abs));
    }
    if rel.contains("://") {
        return Err(format!("source `{source}`: only files in the package are supported"));
    }
    if in_zip {
        let p = safe_entry_path(rel).map_err(|why| format!("source `{source}` {why}"))?;
        Ok(root.join(p))
    } else {
        Ok(root.join(rel))
    }
}

fn read_package_file(root: &Path, source: &str, in_zip: bool) -> Result<String, String> {
    let path = resolve_source(root, source, in_zip)?;
    std::fs::read_to_string(&path).map_err(|e| format!("cannot read `{source}`: {e}"))
}

// ---------------------------------------------------------------- parsing

/// A minimal element tree with resolved namespaces. Namespaces, element
/// and attribute names come from a handful of texts, shared ([`Interned`]):
/// a 1024-DG SSD has some 40,000 elements.
#[derive(Debug, Clone)]
struct Node {
    ns: Rc<str>,
    local: Rc<str>,
    attrs: Vec<(Rc<str>, String)>,
    children: Vec<Node>,
    /// Byte offset of the start tag, for messages.
    pos: u64,
}

impl Node {
    fn attr(&self, name: &str) -> Option<&str> {
        self.attrs.iter().find(|(k, _)| &**k == name).map(|(_, v)| v.as_str())
    }
    fn children<'a>(&'a self, ns: &'a str, local: &'a str) -> impl Iterator<Item = &'a Node> + 'a {
        self.children.iter().filter(move |c| &*c.ns == ns && &*c.local == local)
    }
    fn child(&self, ns: &str, local: &str) -> Option<&Node> {
        self.children.iter().find(|c| &*c.ns == ns && &*c.local == local)
    }
}

/// The distinct names of one document, each allocated once.
#[derive(Default)]
struct Interned(Vec<Rc<str>>);

impl Interned {
    fn get(&mut self, s: &str) -> Rc<str> {
        if let Some(r) = self.0.iter().find(|r| &***r == s) {
            return r.clone();
        }
        let r: Rc<str> = Rc::from(s);
        self.0.push(r.clone());
        r
    }
}

fn line_of(text: &str, pos: u64) -> usize {
    let end = (pos as usize).min(text.len());
    let key = (text.as_ptr() as usize, text.len());
    let indexed = LINE_INDEX.with(|c| {
        c.borrow().as_ref().filter(|(p, l, _)| (*p, *l) == key).map(|(_, _, nl)| nl.partition_point(|&o| o < end) + 1)
    });
    indexed.unwrap_or_else(|| text.as_bytes()[..end].iter().filter(|&&b| b == b'\n').count() + 1)
}

thread_local! {
    /// The newline offsets of the SSD text being parsed (pointer, length,
    /// offsets), set by [`LineIndex`] for the duration of one parse: counting
    /// from the start for every element was quadratic, a minute for the SSD
    /// of a 1024-DG system.
    static LINE_INDEX: std::cell::RefCell<Option<(usize, usize, Vec<usize>)>> = const { std::cell::RefCell::new(None) };
}

/// While alive, [`line_of`] answers for `text` by binary search; the
/// previous index comes back when it is dropped, so no index outlives its
/// text.
struct LineIndex(Option<(usize, usize, Vec<usize>)>);

impl LineIndex {
    fn new(text: &str) -> LineIndex {
        let nl: Vec<usize> = text.bytes().enumerate().filter(|&(_, b)| b == b'\n').map(|(i, _)| i).collect();
        LineIndex(LINE_INDEX.with(|c| c.replace(Some((text.as_ptr() as usize, text.len(), nl)))))
    }
}

impl Drop for LineIndex {
    fn drop(&mut self) {
        let prev = self.0.take();
        LINE_INDEX.with(|c| *c.borrow_mut() = prev);
    }
}

fn parse_tree(text: &str, file: &str) -> Result<Node, SspError> {
    let err = |message: String| SspError { file: file.to_string(), message };
    crate::archive::refuse_dtd(text.as_bytes()).map_err(err)?;
    let mut reader = NsReader::from_str(text);
    let mut names = Interned::default();
    let mut stack: Vec<Node> = Vec::new();
    let mut root: Option<Node> = None;
    loop {
        let pos = reader.buffer_position();
        let read = reader.read_resolved_event();
        let (resolved, event) = match read {
            Ok(x) => x,
            Err(e) => {
                let msg = e.to_string();
                return Err(err(format!("line {}: malformed XML: {msg}", line_of(text, reader.error_position()))));
            }
        };
        let ns = match &resolved {
            ResolveResult::Bound(n) => names.get(<_ as AsRef<str>>::as_ref(&n)),
            ResolveResult::Unbound => names.get(""),
            ResolveResult::Unknown(p) => {
                return Err(err(format!("line {}: undeclared namespace prefix `{p}`", line_of(text, pos))))
            }
        };
        match event {
            Event::Start(ref e) | Event::Empty(ref e) => {
                let mut attrs = Vec::new();
                for a in e.attributes() {
                    let a = a.map_err(|e| err(format!("line {}: bad attribute: {e}", line_of(text, pos))))?;
                    let key = a.key;
                    if key.as_namespace_binding().is_some() {
                        continue;
                    }
                    let local = names.get(<_ as AsRef<str>>::as_ref(&key.local_name()));
                    let value = a
                        .normalized_value(quick_xml::XmlVersion::Implicit1_0)
                        .map_err(|e| err(format!("line {}: attribute `{local}`: {e}", line_of(text, pos))))?
                        .into_owned();
                    attrs.push((local, value));
                }
                let node = Node {
                    ns,
                    local: names.get(<_ as AsRef<str>>::as_ref(&e.local_name())),
                    attrs,
                    children: Vec::new(),
                    pos,
                };
                if matches!(event, Event::Start(_)) {
                    stack.push(node);
                } else if let Some(parent) = stack.last_mut() {
                    parent.children.push(node);
                } else {
                    root = Some(node);
                }
            }
            Event::End(_) => {
                let node = stack.pop().ok_or_else(|| err("unbalanced end tag".into()))?;
                if let Some(parent) = stack.last_mut() {
                    parent.children.push(node);
                } else {
                    root = Some(node);
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    root.ok_or_else(|| err("empty document".into()))
}

fn parse_f64(node: &Node, attr: &str, text: &str, file: &str) -> Result<Option<f64>, SspError> {
    match node.attr(attr) {
        None => Ok(None),
        Some(v) => v.trim().parse::<f64>().map(Some).map_err(|_| SspError {
            file: file.to_string(),
            message: format!("line {}: {attr} = `{v}` is not a number", line_of(text, node.pos)),
        }),
    }
}

fn connector_type(node: &Node) -> Option<VarType> {
    node.children.iter().filter(|c| &*c.ns == NS_SSC).find_map(|c| match &*c.local {
        "Real" => Some(VarType::Real),
        "Integer" => Some(VarType::Integer),
        "Boolean" => Some(VarType::Boolean),
        "String" => Some(VarType::String),
        "Enumeration" => Some(VarType::Enumeration),
        _ => None,
    })
}

/// The parameters of a set, each with the line of its `ssv:Parameter`.
fn parse_parameter_set(set: &Node, text: &str, file: &str) -> Result<Vec<(Parameter, usize)>, SspError> {
    let err = |node: &Node, message: String| SspError {
        file: file.to_string(),
        message: format!("line {}: {message}", line_of(text, node.pos)),
    };
    let mut out = Vec::new();
    for params in set.children(NS_SSV, "Parameters") {
        for p in params.children(NS_SSV, "Parameter") {
            let name = p.attr("name").ok_or_else(|| err(p, "ssv:Parameter without a name".into()))?.to_string();
            let typed = p
                .children
                .iter()
                .find(|c| &*c.ns == NS_SSV)
                .ok_or_else(|| err(p, format!("parameter `{name}` has no value element")))?;
            let raw = typed.attr("value").ok_or_else(|| err(typed, format!("parameter `{name}` has no value")))?;
            let bad = |what: &str| err(typed, format!("parameter `{name}`: `{raw}` is not a valid {what}"));
            let value = match &*typed.local {
                "Real" => ParamValue::Real(raw.trim().parse().map_err(|_| bad("Real"))?),
                "Integer" | "Enumeration" => ParamValue::Integer(raw.trim().parse().map_err(|_| bad("Integer"))?),
                "Boolean" => ParamValue::Boolean(match raw.trim() {
                    "true" | "1" => true,
                    "false" | "0" => false,
                    _ => return Err(bad("Boolean")),
                }),
                "String" => ParamValue::String(raw.to_string()),
                other => return Err(err(typed, format!("parameter `{name}`: unsupported value type ssv:{other}"))),
            };
            out.push((Parameter { name, value }, line_of(text, p.pos)));
        }
    }
    Ok(out)
}

/// The parameters of an element's `ssd:ParameterBindings`, prefixes stripped.
/// The parameters of an element's `ssd:ParameterBindings`, prefixes
/// stripped, with the line of each one's binding.
fn parse_bindings_located(
    element: &Node,
    text: &str,
    file: &str,
    read: &dyn Fn(&str) -> Result<String, String>,
) -> Result<Vec<(Parameter, usize)>, SspError> {
    let err = |node: &Node, message: String| SspError {
        file: file.to_string(),
        message: format!("line {}: {message}", line_of(text, node.pos)),
    };
    let mut out = Vec::new();
    let Some(bindings) = element.child(NS_SSD, "ParameterBindings") else { return Ok(out) };
    for b in bindings.children(NS_SSD, "ParameterBinding") {
        if b.child(NS_SSD, "ParameterMapping").is_some() {
            return Err(err(b, "parameter mappings (ssd:ParameterMapping) are not supported".into()));
        }
        let mut params = Vec::new();
        if let Some(source) = b.attr("source") {
            let ssv_text = read(source).map_err(|m| err(b, m))?;
            let ssv_file = format!("{file} -> {source}");
            let root = parse_tree(&ssv_text, &ssv_file)?;
            if !(&*root.ns == NS_SSV && &*root.local == "ParameterSet") {
                return Err(err(b, format!("`{source}` is not an ssv:ParameterSet")));
            }
            // Messages point at the binding: the lines are the .ssv file's.
            let here = line_of(text, b.pos);
            params.extend(parse_parameter_set(&root, &ssv_text, &ssv_file)?.into_iter().map(|(p, _)| (p, here)));
        }
        if let Some(values) = b.child(NS_SSD, "ParameterValues") {
            for set in values.children(NS_SSV, "ParameterSet") {
                params.extend(parse_parameter_set(set, text, file)?);
            }
        }
        let prefix = b.attr("prefix").unwrap_or("");
        for (p, p_line) in params {
            match p.name.strip_prefix(prefix) {
                Some(rest) => out.push((Parameter { name: rest.to_string(), value: p.value }, p_line)),
                None => {
                    return Err(err(
                        b,
                        format!("parameter `{}` does not start with the binding's prefix `{prefix}`", p.name),
                    ))
                }
            }
        }
    }
    Ok(out)
}

fn parse_connectors(element: &Node, text: &str, file: &str) -> Result<Vec<Connector>, SspError> {
    let mut out = Vec::new();
    if let Some(cs) = element.child(NS_SSD, "Connectors") {
        for c in cs.children(NS_SSD, "Connector") {
            let missing = |what: &str| SspError {
                file: file.to_string(),
                message: format!("line {}: ssd:Connector without {what}", line_of(text, c.pos)),
            };
            out.push(Connector {
                name: c.attr("name").ok_or_else(|| missing("a name"))?.to_string(),
                kind: c.attr("kind").ok_or_else(|| missing("a kind"))?.to_string(),
                var_type: connector_type(c),
            });
        }
    }
    Ok(out)
}

fn parse_experiment(de: &Node, text: &str, file: &str) -> Result<Experiment, SspError> {
    let mut ex = Experiment {
        start: parse_f64(de, "startTime", text, file)?,
        stop: parse_f64(de, "stopTime", text, file)?,
        step: None,
    };
    for anns in de.children(NS_SSD, "Annotations") {
        for ann in anns.children(NS_SSC, "Annotation") {
            if ann.attr("type") != Some(OSP_ANNOTATION) {
                continue;
            }
            for alg in ann.children(NS_OSP, "Algorithm") {
                if let Some(fixed) = alg.child(NS_OSP, "FixedStepAlgorithm") {
                    ex.step = parse_f64(fixed, "baseStepSize", text, file)?;
                }
            }
        }
    }
    Ok(ex)
}

/// [`parse_ssd_located`] without the locations.
#[cfg(test)]
fn parse_ssd(text: &str, file: &str, read: &dyn Fn(&str) -> Result<String, String>) -> Result<Ssd, SspError> {
    parse_ssd_located(text, file, read).map(|(ssd, _)| ssd)
}

/// Parse the text of a `SystemStructure.ssd`, with where each element is.
/// `read` reads other files of the package (referenced `.ssv` parameter
/// sets).
fn parse_ssd_located(
    text: &str,
    file: &str,
    read: &dyn Fn(&str) -> Result<String, String>,
) -> Result<(Ssd, SsdLines), SspError> {
    let _lines = LineIndex::new(text);
    let mut r = SsdReader { text, file, read, lines: SsdLines { file: file.to_string(), ..Default::default() } };
    let root = parse_tree(text, file)?;
    r.check_root(&root)?;
    let name = root.attr("name").unwrap_or("").to_string();
    let system = root.child(NS_SSD, "System").ok_or_else(|| r.at(&root, "no ssd:System element".into()))?;
    if system.child(NS_SSD, "SignalDictionaries").is_some() {
        return Err(r.at(system, "signal dictionaries are not supported".into()));
    }
    let system_name = system.attr("name").unwrap_or("").to_string();
    let mut components = r.components(system)?;
    r.bind_system_parameters(system, &mut components)?;
    let connections = r.connections(system)?;
    let experiment = match root.child(NS_SSD, "DefaultExperiment") {
        Some(de) => parse_experiment(de, text, file)?,
        None => Experiment::default(),
    };
    Ok((Ssd { name, system_name, components, connections, experiment }, r.lines))
}

/// The SSD being read: its text and name for messages, how to read the
/// package's other files, and the lines of what was read so far.
struct SsdReader<'a> {
    text: &'a str,
    file: &'a str,
    read: &'a dyn Fn(&str) -> Result<String, String>,
    lines: SsdLines,
}

impl SsdReader<'_> {
    /// An error at `node`'s line.
    fn at(&self, node: &Node, message: String) -> SspError {
        SspError { file: self.file.to_string(), message: format!("line {}: {message}", line_of(self.text, node.pos)) }
    }

    /// ssd:SystemStructureDescription, SSP version 1.x.
    fn check_root(&self, root: &Node) -> Result<(), SspError> {
        if !(&*root.ns == NS_SSD && &*root.local == "SystemStructureDescription") {
            return Err(self.at(
                root,
                format!(
                    "the root element is `{}` in namespace `{}`, not ssd:SystemStructureDescription ({NS_SSD})",
                    root.local, root.ns
                ),
            ));
        }
        match root.attr("version") {
            Some(v) if v.starts_with("1.") => Ok(()),
            Some(v) => Err(self.at(root, format!("SSP version {v} is not supported (1.x is)"))),
            None => Err(self.at(root, "the version attribute is missing".into())),
        }
    }

    /// The system's elements: FMU components only.
    fn components(&mut self, system: &Node) -> Result<Vec<ComponentDef>, SspError> {
        let mut components = Vec::new();
        let Some(elements) = system.child(NS_SSD, "Elements") else { return Ok(components) };
        for e in &elements.children {
            match (&*e.ns, &*e.local) {
                (NS_SSD, "Component") => {
                    let component = self.component(e, &components)?;
                    components.push(component);
                }
                (NS_SSD, "System") => return Err(self.at(e, "nested systems are not supported".into())),
                (NS_SSD, other) => return Err(self.at(e, format!("ssd:{other} elements are not supported"))),
                _ => {}
            }
        }
        Ok(components)
    }

    /// One ssd:Component (named apart from the `earlier` ones), with its
    /// connectors and parameter bindings, and their lines.
    fn component(&mut self, e: &Node, earlier: &[ComponentDef]) -> Result<ComponentDef, SspError> {
        let text = self.text;
        let cname = e.attr("name").ok_or_else(|| self.at(e, "ssd:Component without a name".into()))?;
        let source = e.attr("source").ok_or_else(|| self.at(e, format!("component `{cname}` has no source")))?;
        if let Some(t) = e.attr("type") {
            if t != "application/x-fmu-sharedlibrary" {
                return Err(self.at(e, format!("component `{cname}` has type `{t}`; only FMUs are supported")));
            }
        }
        if earlier.iter().any(|c| c.name == cname) {
            return Err(self.at(e, format!("two components are named `{cname}`")));
        }
        let (params, param_lines): (Vec<Parameter>, Vec<usize>) =
            parse_bindings_located(e, text, self.file, self.read)?.into_iter().unzip();
        self.lines.components.push(line_of(text, e.pos));
        self.lines.connectors.push(
            e.child(NS_SSD, "Connectors")
                .map(|cs| cs.children(NS_SSD, "Connector").map(|c| line_of(text, c.pos)).collect())
                .unwrap_or_default(),
        );
        self.lines.parameters.push(param_lines);
        Ok(ComponentDef {
            name: cname.to_string(),
            source: source.to_string(),
            connectors: parse_connectors(e, text, self.file)?,
            parameters: params,
        })
    }

    /// System-level bindings name `component.variable`; they go to the
    /// component, after its own (higher levels take precedence, SSP 1.0).
    fn bind_system_parameters(&mut self, system: &Node, components: &mut [ComponentDef]) -> Result<(), SspError> {
        for (p, p_line) in parse_bindings_located(system, self.text, self.file, self.read)? {
            let Some((cname, var)) = p.name.split_once('.') else {
                return Err(self.at(
                    system,
                    format!("system parameter `{}` does not name a component (`component.variable`)", p.name),
                ));
            };
            let Some(c) = components.iter_mut().find(|c| c.name == cname) else {
                return Err(self.at(system, format!("system parameter `{}`: there is no component `{cname}`", p.name)));
            };
            c.parameters.push(Parameter { name: var.to_string(), value: p.value });
            if let Some(ci) = components.iter().position(|c| c.name == cname) {
                self.lines.parameters[ci].push(p_line);
            }
        }
        Ok(())
    }

    /// The system's connections, with their lines.
    fn connections(&mut self, system: &Node) -> Result<Vec<ConnectionDef>, SspError> {
        let mut connections = Vec::new();
        let Some(cs) = system.child(NS_SSD, "Connections") else { return Ok(connections) };
        for c in cs.children(NS_SSD, "Connection") {
            connections.push(self.connection(c)?);
            self.lines.connections.push(line_of(self.text, c.pos));
        }
        Ok(connections)
    }

    /// One ssd:Connection between two components' connectors, without
    /// transformations.
    fn connection(&self, c: &Node) -> Result<ConnectionDef, SspError> {
        let (se, sc, ee, ec) =
            (c.attr("startElement"), c.attr("startConnector"), c.attr("endElement"), c.attr("endConnector"));
        // Only an error shows the connection (40,000 of them at 1024 DGs).
        let shown = || {
            format!(
                "{}.{} -> {}.{}",
                se.unwrap_or("<system>"),
                sc.unwrap_or("?"),
                ee.unwrap_or("<system>"),
                ec.unwrap_or("?")
            )
        };
        let (Some(sc), Some(ec)) = (sc, ec) else {
            return Err(self.at(c, format!("connection {} lacks startConnector or endConnector", shown())));
        };
        let (Some(se), Some(ee)) = (se, ee) else {
            return Err(
                self.at(c, format!("connection {} connects to the system boundary, which is not supported", shown()))
            );
        };
        if c.children.iter().any(|t| &*t.ns == NS_SSC && t.local.ends_with("Transformation")) {
            return Err(self.at(c, format!("connection {}: transformations are not supported", shown())));
        }
        Ok(ConnectionDef {
            start_element: se.to_string(),
            start_connector: sc.to_string(),
            end_element: ee.to_string(),
            end_connector: ec.to_string(),
        })
    }
}

// ---------------------------------------------------------------- writing

fn esc(s: &str) -> String {
    quick_xml::escape::escape(s).into_owned()
}

fn type_element(t: VarType) -> &'static str {
    match t {
        VarType::Real => "<ssc:Real/>",
        VarType::Integer => "<ssc:Integer/>",
        VarType::Boolean => "<ssc:Boolean/>",
        VarType::String => "<ssc:String/>",
        VarType::Enumeration => "<ssc:Enumeration name=\"\"/>",
    }
}

fn format_value(v: &ParamValue) -> (String, &'static str) {
    match v {
        ParamValue::Real(x) => (format!("{x:?}"), "Real"),
        ParamValue::Integer(i) => (i.to_string(), "Integer"),
        ParamValue::Boolean(b) => (b.to_string(), "Boolean"),
        ParamValue::String(s) => (esc(s), "String"),
    }
}

/// Write an SSP 1.0 `SystemStructure.ssd` (valid against the SSP 1.0 XSD).
pub fn write_ssd(ssd: &Ssd) -> String {
    let mut x = String::new();
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    x.push_str(&format!(
        "<ssd:SystemStructureDescription xmlns:ssc=\"{NS_SSC}\" xmlns:ssd=\"{NS_SSD}\" xmlns:ssv=\"{NS_SSV}\" \
         xmlns:osp=\"{NS_OSP}\" version=\"1.0\" name=\"{}\" generationTool=\"mgfmu {}\">\n",
        esc(&ssd.name),
        env!("CARGO_PKG_VERSION")
    ));
    x.push_str(&format!("  <ssd:System name=\"{}\">\n", esc(&ssd.system_name)));
    x.push_str("    <ssd:Elements>\n");
    for c in &ssd.components {
        x.push_str(&format!(
            "      <ssd:Component name=\"{}\" type=\"application/x-fmu-sharedlibrary\" source=\"{}\">\n",
            esc(&c.name),
            esc(&c.source)
        ));
        if !c.connectors.is_empty() {
            x.push_str("        <ssd:Connectors>\n");
            for k in &c.connectors {
                match k.var_type {
                    Some(t) => x.push_str(&format!(
                        "          <ssd:Connector name=\"{}\" kind=\"{}\">{}</ssd:Connector>\n",
                        esc(&k.name),
                        esc(&k.kind),
                        type_element(t)
                    )),
                    None => x.push_str(&format!(
                        "          <ssd:Connector name=\"{}\" kind=\"{}\"/>\n",
                        esc(&k.name),
                        esc(&k.kind)
                    )),
                }
            }
            x.push_str("        </ssd:Connectors>\n");
        }
        if !c.parameters.is_empty() {
            x.push_str("        <ssd:ParameterBindings>\n          <ssd:ParameterBinding>\n            <ssd:ParameterValues>\n");
            x.push_str(&format!(
                "              <ssv:ParameterSet version=\"1.0\" name=\"{}\">\n                <ssv:Parameters>\n",
                esc(&c.name)
            ));
            for p in &c.parameters {
                let (v, t) = format_value(&p.value);
                x.push_str(&format!(
                    "                  <ssv:Parameter name=\"{}\"><ssv:{t} value=\"{v}\"/></ssv:Parameter>\n",
                    esc(&p.name)
                ));
            }
            x.push_str("                </ssv:Parameters>\n              </ssv:ParameterSet>\n");
            x.push_str("            </ssd:ParameterValues>\n          </ssd:ParameterBinding>\n        </ssd:ParameterBindings>\n");
        }
        x.push_str("      </ssd:Component>\n");
    }
    x.push_str("    </ssd:Elements>\n");
    if !ssd.connections.is_empty() {
        x.push_str("    <ssd:Connections>\n");
        for c in &ssd.connections {
            x.push_str(&format!(
                "      <ssd:Connection startElement=\"{}\" startConnector=\"{}\" endElement=\"{}\" endConnector=\"{}\"/>\n",
                esc(&c.start_element),
                esc(&c.start_connector),
                esc(&c.end_element),
                esc(&c.end_connector)
            ));
        }
        x.push_str("    </ssd:Connections>\n");
    }
    x.push_str("  </ssd:System>\n");
    let ex = &ssd.experiment;
    if ex.start.is_some() || ex.stop.is_some() || ex.step.is_some() {
        let mut attrs = String::new();
        if let Some(s) = ex.start {
            attrs.push_str(&format!(" startTime=\"{s:?}\""));
        }
        if let Some(s) = ex.stop {
            attrs.push_str(&format!(" stopTime=\"{s:?}\""));
        }
        match ex.step {
            Some(h) => x.push_str(&format!(
                "  <ssd:DefaultExperiment{attrs}>\n    <ssd:Annotations>\n      <ssc:Annotation type=\"{OSP_ANNOTATION}\">\n        \
                 <osp:Algorithm><osp:FixedStepAlgorithm baseStepSize=\"{h:?}\"/></osp:Algorithm>\n      </ssc:Annotation>\n    \
                 </ssd:Annotations>\n  </ssd:DefaultExperiment>\n"
            )),
            None => x.push_str(&format!("  <ssd:DefaultExperiment{attrs}/>\n")),
        }
    }
    x.push_str("</ssd:SystemStructureDescription>\n");
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_prefetch_hints_are_the_fmu_sources_the_text_names() {
        let text = "<ssd:Component name=\"a\" source=\"resources/a.fmu\"/>\n\
                    <ssd:Component name='b' source='resources/b&amp;c.FMU'/>\n\
                    <ssd:ParameterBinding source=\"resources/p.ssv\"/>\n\
                    <x source=\"r/\u{3c9}\u{3c9}\"/> <y source=\"unclosed.fmu";
        assert_eq!(fmu_sources_named(text), ["resources/a.fmu", "resources/b&c.FMU"]);
    }

    fn zip_of(path: &Path, entry: &[u8]) {
        let mut z = zip::ZipWriter::new(std::fs::File::create(path).unwrap());
        z.start_file("modelDescription.xml", zip::write::SimpleFileOptions::default()).unwrap();
        std::io::Write::write_all(&mut z, entry).unwrap();
        z.finish().unwrap();
    }

    #[test]
    fn prefetched_fmus_are_ready_on_the_calling_thread_once_each_largest_first() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir(dir.path().join("resources")).unwrap();
        // a.fmu: the larger file (incompressible bytes); b.fmu: the larger
        // model (1 MB of zeros deflates to 1 kB).
        let mut seed = 1u64;
        let noise: Vec<u8> = (0..100_000)
            .map(|_| {
                seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                (seed >> 56) as u8
            })
            .collect();
        let (a, b) = (dir.path().join("resources/a.fmu"), dir.path().join("resources/b.fmu"));
        zip_of(&a, &noise);
        zip_of(&b, &vec![0u8; 1_000_000]);
        assert!(std::fs::metadata(&a).unwrap().len() > std::fs::metadata(&b).unwrap().len());
        assert_eq!(largest_first(vec![a.clone(), b.clone()]), [b.clone(), a.clone()]);
        std::fs::write(dir.path().join(SSD_FILE), write_ssd(&sample())).unwrap();
        let caller = std::thread::current().id();
        let mut seen: Vec<(PathBuf, usize)> = Vec::new();
        let (package, prefetched) = SspPackage::open_prefetching_with(
            dir.path(),
            &Limits::default(),
            |p| p.file_name().unwrap().to_string_lossy().into_owned(),
            &mut |ready, path, name| {
                assert_eq!(std::thread::current().id(), caller, "ready is called on the calling thread");
                assert_eq!(ready.resolve("resources/a.fmu").unwrap(), a);
                assert_eq!(*name, path.file_name().unwrap().to_string_lossy());
                seen.push((path.to_path_buf(), ready.ssd.components.len()));
            },
        )
        .unwrap();
        seen.sort();
        assert_eq!(seen, [(a.clone(), 2), (b.clone(), 2)], "each once, with the SSD as read");
        let mut got: Vec<PathBuf> = prefetched.into_iter().map(|(p, _)| p).collect();
        got.sort();
        assert_eq!(got, [a, b]);
        assert_eq!(package.ssd.components.len(), 2);
    }

    fn no_files(_: &str) -> Result<String, String> {
        Err("no files".into())
    }

    fn sample() -> Ssd {
        Ssd {
            name: "demo".into(),
            system_name: "root".into(),
            components: vec![
                ComponentDef {
                    name: "a".into(),
                    source: "resources/a.fmu".into(),
                    connectors: vec![Connector {
                        name: "y[1]".into(),
                        kind: "output".into(),
                        var_type: Some(VarType::Real),
                    }],
                    parameters: vec![
                        Parameter { name: "k".into(), value: ParamValue::Real(0.1) },
                        Parameter { name: "on".into(), value: ParamValue::Boolean(true) },
                        Parameter { name: "n".into(), value: ParamValue::Integer(-3) },
                    ],
                },
                ComponentDef {
                    name: "b & c".into(),
                    source: "resources/b.fmu".into(),
                    connectors: vec![Connector { name: "u".into(), kind: "input".into(), var_type: None }],
                    parameters: vec![],
                },
            ],
            connections: vec![ConnectionDef {
                start_element: "a".into(),
                start_connector: "y[1]".into(),
                end_element: "b & c".into(),
                end_connector: "u".into(),
            }],
            experiment: Experiment { start: Some(0.0), stop: Some(2.5), step: Some(1e-3) },
        }
    }

    #[test]
    fn write_then_parse_round_trips() {
        let s = sample();
        let text = write_ssd(&s);
        let back = parse_ssd(&text, "x.ssd", &no_files).unwrap();
        assert_eq!(back, s);
    }

    #[test]
    fn errors_say_where() {
        let text = write_ssd(&sample()).replace("stopTime=\"2.5\"", "stopTime=\"soon\"");
        let e = parse_ssd(&text, "x.ssd", &no_files).unwrap_err().to_string();
        assert!(e.contains("x.ssd") && e.contains("stopTime = `soon`") && e.contains("line "), "{e}");

        let text = write_ssd(&sample()).replace("<ssv:Real value=\"0.1\"/>", "<ssv:Real value=\"x\"/>");
        let e = parse_ssd(&text, "x.ssd", &no_files).unwrap_err().to_string();
        assert!(e.contains("parameter `k`") && e.contains("not a valid Real"), "{e}");

        let text = write_ssd(&sample()).replace(" startElement=\"a\"", "");
        let e = parse_ssd(&text, "x.ssd", &no_files).unwrap_err().to_string();
        assert!(e.contains("<system>.y[1] -> b & c.u") && e.contains("system boundary"), "{e}");

        let e = parse_ssd("<a><b></a>", "bad.ssd", &no_files).unwrap_err().to_string();
        assert!(e.contains("bad.ssd") && e.contains("malformed"), "{e}");
    }

    #[test]
    fn unsafe_sources_are_refused_inside_a_package() {
        let root = Path::new("/tmp/root");
        assert!(resolve_source(root, "../x.fmu", true).unwrap_err().contains(".."));
        assert!(resolve_source(root, "/etc/x.fmu", true).is_err());
        assert!(resolve_source(root, "file:///etc/x.fmu", true).is_err());
        assert_eq!(resolve_source(root, "./resources/a.fmu", true).unwrap(), root.join("resources/a.fmu"));
        assert_eq!(resolve_source(root, "../fmus/a.fmu", false).unwrap(), root.join("../fmus/a.fmu"));
    }
}
