//! The system as the master runs it: an SSP package whose FMUs are opened
//! and whose every connector, connection and parameter binding has been
//! checked against the FMUs' model descriptions, before anything is
//! instantiated.

use super::loader::{Fmu, VarInfo, VarType};
use super::ssp::{ConnectionDef, Experiment, ParamValue, SspPackage};
use fmi::fmi2::schema::Causality;
use std::path::Path;
use std::sync::Arc;

#[derive(Debug, thiserror::Error)]
pub enum SystemError {
    #[error(transparent)]
    Ssp(#[from] super::ssp::SspError),
    #[error("component `{component}` (source `{file}`): {message}")]
    Component { component: String, file: String, message: String },
    #[error("component `{component}`, connector `{connector}`: {message}")]
    Connector { component: String, connector: String, message: String },
    #[error("connection {connection}: {message}")]
    Connection { connection: String, message: String },
    #[error("component `{component}`, parameter binding `{parameter}`: {message}")]
    Parameter { component: String, parameter: String, message: String },
    /// One of the above, with the line in the SSD it refers to.
    #[error("{file}, line {line}: {inner}")]
    At { file: String, line: usize, inner: Box<SystemError> },
}

/// `e` located at `line` of the SSD (0: unknown, left as it is).
fn at(lines: &super::ssp::SsdLines, line: Option<&usize>, e: SystemError) -> SystemError {
    match line {
        Some(&line) if line > 0 => SystemError::At { file: lines.file.clone(), line, inner: Box::new(e) },
        _ => e,
    }
}

pub struct Component {
    pub name: String,
    pub fmu: Arc<Fmu>,
    /// SSP parameter bindings, applied before initialization.
    pub parameters: Vec<(VarInfo, ParamValue)>,
}

/// A checked connection: output `from` of component `from_component`
/// feeds input `to` of `to_component`.
#[derive(Debug, Clone)]
pub struct Connection {
    pub def: ConnectionDef,
    pub from_component: usize,
    pub from: VarInfo,
    pub to_component: usize,
    pub to: VarInfo,
}

pub struct CheckedSystem {
    pub name: String,
    pub components: Vec<Component>,
    pub connections: Vec<Connection>,
    pub experiment: Experiment,
    /// Keeps an unpacked `.ssp` alive while its FMUs are used.
    pub package: SspPackage,
}

impl CheckedSystem {
    pub fn component_index(&self, name: &str) -> Option<usize> {
        self.components.iter().position(|c| c.name == name)
    }

    /// Split `component.variable` at the component whose name matches (the
    /// longest, since SSP component names may contain dots).
    pub fn split_target<'a>(&self, target: &'a str) -> Option<(usize, &'a str)> {
        let mut best: Option<(usize, &str)> = None;
        for (i, c) in self.components.iter().enumerate() {
            if let Some(rest) = target.strip_prefix(c.name.as_str()).and_then(|r| r.strip_prefix('.')) {
                if best.is_none_or(|(b, _)| self.components[b].name.len() < c.name.len()) {
                    best = Some((i, rest));
                }
            }
        }
        best
    }

    /// The components in Gauss-Seidel order: by first appearance in the
    /// connection list (start element before end element), then those in
    /// no connection, in element order.
    pub fn connection_order(&self) -> Vec<usize> {
        let mut order = Vec::new();
        for c in &self.connections {
            for i in [c.from_component, c.to_component] {
                if !order.contains(&i) {
                    order.push(i);
                }
            }
        }
        for i in 0..self.components.len() {
            if !order.contains(&i) {
                order.push(i);
            }
        }
        order
    }
}

fn kind_matches(kind: &str, causality: &Causality) -> bool {
    match kind {
        "input" => *causality == Causality::Input,
        "output" => *causality == Causality::Output,
        "parameter" => *causality == Causality::Parameter,
        "calculatedParameter" => *causality == Causality::CalculatedParameter,
        // FMI 2.0 has no inout causality.
        _ => false,
    }
}

fn value_fits(value: &ParamValue, t: VarType) -> bool {
    matches!(
        (value, t),
        (ParamValue::Real(_), VarType::Real)
            | (ParamValue::Integer(_), VarType::Real | VarType::Integer | VarType::Enumeration)
            | (ParamValue::Boolean(_), VarType::Boolean)
            | (ParamValue::String(_), VarType::String)
    )
}

/// Open an SSP (`.ssp`, folder or `.ssd`), open its FMUs and check it.
pub fn load(path: &Path) -> Result<CheckedSystem, SystemError> {
    load_with(path, &super::loader::Limits::from_env())
}

/// [`load`] with the given archive limits for the `.ssp` and its FMUs.
pub fn load_with(path: &Path, limits: &super::loader::Limits) -> Result<CheckedSystem, SystemError> {
    let package = SspPackage::open_with(path, limits)?;
    check(package)
}

pub fn check(package: SspPackage) -> Result<CheckedSystem, SystemError> {
    let ssd = package.ssd.clone();
    let mut components = Vec::new();
    let lines = &package.lines;
    for (ci, c) in ssd.components.iter().enumerate() {
        let cerr = |message: String| {
            at(lines, lines.components.get(ci), SystemError::Component { component: c.name.clone(), file: c.source.clone(), message })
        };
        let path = package.resolve(&c.source).map_err(cerr)?;
        if !path.is_file() {
            return Err(cerr(format!("the FMU {} does not exist", path.display())));
        }
        let fmu = Fmu::open_with(&path, &package.limits).map_err(|e| cerr(e.to_string()))?;
        for (ki, k) in c.connectors.iter().enumerate() {
            let kline = lines.connectors.get(ci).and_then(|l| l.get(ki));
            let kerr = |message: String| at(lines, kline, SystemError::Connector { component: c.name.clone(), connector: k.name.clone(), message });
            let v = fmu.variable(&k.name).ok_or_else(|| {
                kerr(format!("the FMU `{}` has no variable of that name{}", fmu.model_name(), suggest(&fmu, &k.name)))
            })?;
            if !kind_matches(&k.kind, &v.causality) {
                return Err(kerr(format!("connector kind `{}` does not match the variable's causality `{}`", k.kind, v.causality)));
            }
            if let Some(t) = k.var_type {
                if t != v.var_type {
                    return Err(kerr(format!("connector type {} does not match the variable's type {}", t.name(), v.var_type.name())));
                }
            }
        }
        let mut parameters = Vec::new();
        for (pi, p) in c.parameters.iter().enumerate() {
            let pline = lines.parameters.get(ci).and_then(|l| l.get(pi));
            let perr = |message: String| at(lines, pline, SystemError::Parameter { component: c.name.clone(), parameter: p.name.clone(), message });
            let v = fmu
                .variable(&p.name)
                .ok_or_else(|| perr(format!("the FMU has no variable of that name{}", suggest(&fmu, &p.name))))?;
            if !v.settable_before_init {
                return Err(perr(format!("`{}` ({}, {}) cannot be set before initialization", v.name, v.causality, v.variability)));
            }
            if !value_fits(&p.value, v.var_type) {
                return Err(perr(format!("a {} value for a {} variable", p.value.type_name(), v.var_type.name())));
            }
            parameters.push((v.clone(), p.value.clone()));
        }
        components.push(Component { name: c.name.clone(), fmu, parameters });
    }

    let mut connections: Vec<Connection> = Vec::new();
    for (di, def) in ssd.connections.iter().enumerate() {
        let shown = def.to_string();
        let err = |message: String| at(lines, lines.connections.get(di), SystemError::Connection { connection: shown.clone(), message });
        let find = |element: &str, connector: &str, role: &str| -> Result<(usize, VarInfo), SystemError> {
            let ci = ssd
                .components
                .iter()
                .position(|c| c.name == element)
                .ok_or_else(|| err(format!("there is no component `{element}` (the {role})")))?;
            let declared = ssd.components[ci].connectors.iter().any(|k| k.name == connector);
            let fmu = &components[ci].fmu;
            match (declared, fmu.variable(connector)) {
                (true, Some(v)) => Ok((ci, v.clone())),
                (false, Some(_)) => Err(err(format!("component `{element}` declares no connector `{connector}` (the FMU has the variable; add an ssd:Connector)"))),
                (_, None) => Err(err(format!(
                    "component `{element}` has no connector `{connector}`{}",
                    suggest(fmu, connector)
                ))),
            }
        };
        let (fi, from) = find(&def.start_element, &def.start_connector, "start")?;
        let (ti, to) = find(&def.end_element, &def.end_connector, "end")?;
        if from.causality != Causality::Output {
            return Err(err(format!("the start `{}` is a {} , not an output", from.name, from.causality)));
        }
        if to.causality != Causality::Input {
            return Err(err(format!("the end `{}` is a {}, not an input", to.name, to.causality)));
        }
        if from.var_type != to.var_type {
            return Err(err(format!(
                "type mismatch: `{}` is {} but `{}` is {}",
                from.name,
                from.var_type.name(),
                to.name,
                to.var_type.name()
            )));
        }
        if matches!(from.var_type, VarType::String) {
            return Err(err("String connections are not supported".into()));
        }
        if let Some(other) = connections.iter().find(|c| c.to_component == ti && c.to.vr == to.vr) {
            return Err(err(format!("the input is already fed by {}", other.def)));
        }
        connections.push(Connection { def: def.clone(), from_component: fi, from, to_component: ti, to });
    }
    Ok(CheckedSystem {
        name: if ssd.name.is_empty() { ssd.system_name.clone() } else { ssd.name.clone() },
        components,
        connections,
        experiment: ssd.experiment.clone(),
        package,
    })
}

/// " (did you mean `x`?)" for the closest variable name, if any is close.
pub fn suggest(fmu: &Fmu, name: &str) -> String {
    let best = fmu
        .variables()
        .iter()
        .map(|v| (edit_distance(&v.name, name), &v.name))
        .min_by_key(|(d, _)| *d);
    match best {
        Some((d, n)) if d <= 3.max(name.len() / 4) => format!(" (did you mean `{n}`?)"),
        _ => String::new(),
    }
}

fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, &cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + usize::from(ca != cb)).min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}
