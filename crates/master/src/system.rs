//! The system as the master runs it: components (each a model description
//! and how to make a slave of it), connections and parameter bindings,
//! every one checked against the model descriptions before anything is
//! instantiated. [`load`] reads an SSP and opens its FMUs; [`in_process`]
//! builds the same system from mgfmu's own models in this process.

use crate::slave::{in_process_logger, FmuSlave, InProcessSlave, Slave};
use mgfmu_fmi2::md::ScalarVariable;
use mgfmu_fmi2::names::NameIndex;
use mgfmu_fmi2::{BaseType as VarType, Call, Causality, ModelDescription};
use mgfmu_import::ssp::{
    ComponentDef, ConnectionDef, Connector, Experiment, ParamValue, Parameter, Ssd, SsdLines, SspError, SspPackage,
};
use mgfmu_import::{CallRecorder, Fmu, Limits, Options};
use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

#[derive(Debug, thiserror::Error)]
pub enum SystemError {
    #[error(transparent)]
    Ssp(#[from] SspError),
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
fn at(lines: &SsdLines, line: Option<&usize>, e: SystemError) -> SystemError {
    match line {
        Some(&line) if line > 0 => SystemError::At { file: lines.file.clone(), line, inner: Box::new(e) },
        _ => e,
    }
}

/// The functions an execution calls.
const MASTER_CALLS: [Call; 13] = [
    Call::Instantiate,
    Call::FreeInstance,
    Call::SetupExperiment,
    Call::EnterInitializationMode,
    Call::ExitInitializationMode,
    Call::Terminate,
    Call::DoStep,
    Call::GetReal,
    Call::SetReal,
    Call::GetInteger,
    Call::SetInteger,
    Call::GetBoolean,
    Call::SetBoolean,
];

/// Makes a model of this process an instance of the export layer.
pub type InProcessFactory =
    Arc<dyn Fn(&str, mgfmu_export::Logger) -> Result<mgfmu_export::Instance, String> + Send + Sync>;

/// How a component's slaves are made.
#[derive(Clone)]
pub enum Source {
    /// An imported FMU.
    Fmu(Arc<Fmu>),
    /// A model of this process.
    InProcess(InProcessFactory),
}

#[derive(Clone)]
pub struct Component {
    pub name: String,
    md: Arc<ModelDescription>,
    by_name: NameIndex,
    source: Source,
    /// SSP parameter bindings, applied before initialization.
    pub(crate) parameters: Vec<(ScalarVariable, ParamValue)>,
}

impl Component {
    pub fn new(name: &str, md: Arc<ModelDescription>, source: Source) -> Component {
        let by_name = index_by_name(&md);
        Component { name: name.to_string(), md, by_name, source, parameters: Vec::new() }
    }

    pub fn variables(&self) -> &[ScalarVariable] {
        self.md.variables()
    }

    pub fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.variable_index(name).map(|k| &self.md.variables()[k])
    }

    /// Where the variable `name` is in [`Component::variables`].
    pub fn variable_index(&self, name: &str) -> Option<usize> {
        let vars = self.md.variables();
        self.by_name.get(name, |k| &vars[k as usize].name).map(|k| k as usize)
    }

    fn model_name(&self) -> &str {
        &self.md.model_name
    }

    /// Make a slave of this component.
    pub(crate) fn instantiate(&self, options: &InstanceOptions) -> Result<Box<dyn Slave>, String> {
        match &self.source {
            Source::Fmu(fmu) => instantiate_fmu(fmu, &self.name, &self.md.guid, options),
            Source::InProcess(make) => {
                let (logger, inbox) = in_process_logger(&self.name, options.logging_on);
                let instance =
                    make(&self.name, logger).map_err(|e| format!("cannot instantiate `{}`: {e}", self.name))?;
                Ok(Box::new(InProcessSlave::new(instance, inbox, options.recorder.clone())))
            }
        }
    }
}

/// fmi2Instantiate of `fmu` as the instance `name`.
fn instantiate_fmu(fmu: &Fmu, name: &str, guid: &str, options: &InstanceOptions) -> Result<Box<dyn Slave>, String> {
    let library = fmu.library().map_err(|e| e.to_string())?;
    let missing: Vec<&str> = MASTER_CALLS.iter().filter(|c| !library.has(**c)).map(|c| c.name()).collect();
    if !missing.is_empty() {
        return Err(format!(
            "cannot instantiate `{name}` from {}: the binary does not export {}",
            fmu.path.display(),
            missing.join(", ")
        ));
    }
    let import = Options { logging_on: options.logging_on, recorder: options.recorder.clone(), ..Default::default() };
    let instance = mgfmu_import::Instance::new(&library, name, guid, &fmu.resource_uri(), &import)
        .map_err(|e| format!("cannot instantiate `{name}` from {}: {e}", fmu.path.display()))?;
    Ok(Box::new(FmuSlave::new(instance)))
}

/// How the instances of a run are made: fmi2Instantiate's loggingOn and the
/// flight recorder that notes every call.
#[derive(Clone, Default)]
pub struct InstanceOptions {
    pub logging_on: bool,
    pub recorder: Option<Arc<CallRecorder>>,
}

impl InstanceOptions {
    fn same(&self, other: &InstanceOptions) -> bool {
        self.logging_on == other.logging_on
            && match (&self.recorder, &other.recorder) {
                (None, None) => true,
                (Some(a), Some(b)) => Arc::ptr_eq(a, b),
                _ => false,
            }
    }
}

/// Instances made while the system was loaded ([`load_for_run`]), one slot
/// per component: for the first run on the thread that loaded it, with
/// the same [`InstanceOptions`]. Not `Send`: an FMU's instance stays on
/// the thread that made it.
#[derive(Default)]
pub struct Instances {
    options: InstanceOptions,
    made: Vec<Option<Result<Box<dyn Slave>, String>>>,
}

impl Instances {
    /// Component `c`'s instance, if one was made with `options`.
    pub(crate) fn take(&mut self, c: usize, options: &InstanceOptions) -> Option<Result<Box<dyn Slave>, String>> {
        if !self.options.same(options) {
            return None;
        }
        self.made.get_mut(c).and_then(Option::take)
    }
}

/// A checked connection: output `from_variable` of component
/// `from_component` feeds input `to_variable` of `to_component`, each the
/// index of the variable in its component's [`Component::variables`] (no
/// copies of the variables: a 10,000-DG system has 92,500 connections);
/// [`CheckedSystem::start_of`] and [`CheckedSystem::end_of`] give them.
#[derive(Debug, Clone)]
pub struct Connection {
    pub def: ConnectionDef,
    pub from_component: usize,
    pub from_variable: usize,
    pub to_component: usize,
    pub to_variable: usize,
}

impl Connection {
    /// The output it starts at, among `components` (the system's).
    fn start<'a>(&self, components: &'a [Component]) -> &'a ScalarVariable {
        &components[self.from_component].variables()[self.from_variable]
    }

    /// The input it feeds, among `components` (the system's).
    fn end<'a>(&self, components: &'a [Component]) -> &'a ScalarVariable {
        &components[self.to_component].variables()[self.to_variable]
    }
}

pub struct CheckedSystem {
    pub name: String,
    pub components: Vec<Component>,
    pub connections: Vec<Connection>,
    pub experiment: Experiment,
    /// Keeps an unpacked `.ssp` alive while its FMUs are used.
    pub package: Option<SspPackage>,
}

impl CheckedSystem {
    /// The output connection `c` starts at.
    pub fn start_of(&self, c: &Connection) -> &ScalarVariable {
        c.start(&self.components)
    }

    /// The input connection `c` feeds.
    pub fn end_of(&self, c: &Connection) -> &ScalarVariable {
        c.end(&self.components)
    }

    pub fn component_index(&self, name: &str) -> Option<usize> {
        self.components.iter().position(|c| c.name == name)
    }

    /// Split `component.variable` at the component whose name matches (the
    /// longest, since SSP component names may contain dots).
    pub(crate) fn split_target<'a>(&self, target: &'a str) -> Option<(usize, &'a str)> {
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

    /// The system of components `owned` (indices, kept in this order) and
    /// the connections among them; connections to the other components are
    /// left to the caller (a federate's boundary).
    pub(crate) fn subset(&self, owned: &[usize]) -> CheckedSystem {
        let index = |c: usize| owned.iter().position(|&o| o == c);
        let connections = self
            .connections
            .iter()
            .filter_map(|c| {
                let (from_component, to_component) = (index(c.from_component)?, index(c.to_component)?);
                Some(Connection { from_component, to_component, ..c.clone() })
            })
            .collect();
        CheckedSystem {
            name: self.name.clone(),
            components: owned.iter().map(|&c| self.components[c].clone()).collect(),
            connections,
            experiment: self.experiment.clone(),
            package: None,
        }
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

fn kind_matches(kind: &str, causality: Causality) -> bool {
    match kind {
        "input" => causality == Causality::Input,
        "output" => causality == Causality::Output,
        "parameter" => causality == Causality::Parameter,
        "calculatedParameter" => causality == Causality::CalculatedParameter,
        // FMI 2.0 has no inout causality.
        _ => false,
    }
}

fn value_fits(value: &ParamValue, t: Option<VarType>) -> bool {
    let Some(t) = t else { return false };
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
    load_with(path, &Limits::from_env())
}

/// [`load`] with the given archive limits for the `.ssp` and its FMUs.
fn load_with(path: &Path, limits: &Limits) -> Result<CheckedSystem, SystemError> {
    let (package, prefetched) = SspPackage::open_prefetching(path, limits, |p| open_fmu(p, limits))?;
    check(package, prefetched)
}

fn index_by_name(md: &ModelDescription) -> NameIndex {
    let vars = md.variables();
    NameIndex::of(vars.len(), |k| &vars[k as usize].name)
}

/// An FMU opened ahead of its component, with the index of its variables by
/// name, made on the thread that opened it (at 1024 DGs the three take
/// 10-15 ms, which the loading thread then does not spend).
struct Opened {
    fmu: Arc<Fmu>,
    by_name: NameIndex,
}

fn open_fmu(path: &Path, limits: &Limits) -> Result<Opened, mgfmu_import::LoadError> {
    let fmu = Fmu::open_with(path, limits)?;
    let by_name = index_by_name(fmu.model_description());
    Ok(Opened { fmu, by_name })
}

/// [`load`] for one run on this thread: each FMU is instantiated here for
/// the first component that uses it as soon as it is open, while the other
/// thread still opens the rest (fmi2Instantiate of a large model is a
/// quarter of loading it). The instances serve the first execution with the
/// same `options` ([`crate::run_loaded`]); components without one (a
/// second component of an FMU) are instantiated then, as in [`load`].
/// Nothing else changes: a system that does not check is an error as
/// before (its instances are freed), and an instance that could not be
/// made is the first run's error, as it would be without this.
pub fn load_for_run(path: &Path, options: &InstanceOptions) -> Result<(CheckedSystem, Instances), SystemError> {
    let limits = Limits::from_env();
    let mut made: Vec<Option<Result<Box<dyn Slave>, String>>> = Vec::new();
    let mut ready =
        |ready: mgfmu_import::ssp::Ready<'_>, path: &Path, opened: &Result<Opened, mgfmu_import::LoadError>| {
            let Ok(Opened { fmu, .. }) = opened else { return };
            made.resize_with(ready.ssd.components.len(), || None);
            // The component the prefetched FMU will serve: the first with this source.
            let first = ready.ssd.components.iter().position(|c| ready.resolve(&c.source).is_ok_and(|p| p == path));
            if let Some(ci) = first.filter(|&ci| made[ci].is_none()) {
                let name = &ready.ssd.components[ci].name;
                let guid = &fmu.model_description().guid;
                made[ci] = Some(instantiate_fmu(fmu, name, guid, options));
            }
        };
    let (package, prefetched) = SspPackage::open_prefetching_with(path, &limits, |p| open_fmu(p, &limits), &mut ready)?;
    let system = check(package, prefetched)?;
    Ok((system, Instances { options: options.clone(), made }))
}

/// An FMU opened ahead of its component, with the path it was opened from.
type Prefetched = (std::path::PathBuf, Result<Opened, mgfmu_import::LoadError>);

fn check(package: SspPackage, prefetched: Vec<Prefetched>) -> Result<CheckedSystem, SystemError> {
    let ssd = &package.ssd;
    let components = open_components(&package, prefetched)?;
    let declared = Declared::of(ssd);
    let mut connections: Vec<Connection> = Vec::new();
    let mut fed = HashMap::new();
    for (di, def) in ssd.connections.iter().enumerate() {
        let connection = check_connection(ssd, &declared, &package.lines, &components, &connections, &fed, di, def)?;
        fed.insert((connection.to_component, connection.end(&components).value_reference), connections.len());
        connections.push(connection);
    }
    let name = if ssd.name.is_empty() { ssd.system_name.clone() } else { ssd.name.clone() };
    let experiment = ssd.experiment.clone();
    Ok(CheckedSystem { name, components, connections, experiment, package: Some(package) })
}

/// Every component of the SSD, in order; the first failure is the one
/// reported. `prefetched` FMUs (opened on two threads while the SSD was
/// read, [`SspPackage::open_prefetching`]) serve the first component whose
/// source resolves to their path; a component without one (a second
/// component of the same FMU, a source the prefetch did not see) opens its
/// FMU here. No FMU code has run yet: fmi2Instantiate comes later, on the
/// thread that runs the system.
fn open_components(package: &SspPackage, prefetched: Vec<Prefetched>) -> Result<Vec<Component>, SystemError> {
    let mut ready: Vec<Option<Prefetched>> = prefetched.into_iter().map(Some).collect();
    let mut take = |source: &str| {
        let path = package.resolve(source).ok()?;
        let slot = ready.iter_mut().find(|r| r.as_ref().is_some_and(|(p, _)| *p == path))?;
        slot.take().map(|(_, fmu)| fmu)
    };
    package.ssd.components.iter().enumerate().map(|(ci, c)| open_component(package, ci, c, take(&c.source))).collect()
}

/// The `ci`-th component of the SSD: its FMU opened, its connectors and
/// parameter bindings checked against the FMU's variables.
fn open_component(
    package: &SspPackage,
    ci: usize,
    c: &ComponentDef,
    early: Option<Result<Opened, mgfmu_import::LoadError>>,
) -> Result<Component, SystemError> {
    let lines = &package.lines;
    let cerr = |message: String| {
        at(
            lines,
            lines.components.get(ci),
            SystemError::Component { component: c.name.clone(), file: c.source.clone(), message },
        )
    };
    let path = package.resolve(&c.source).map_err(cerr)?;
    if !path.is_file() {
        return Err(cerr(format!("the FMU {} does not exist", path.display())));
    }
    let Opened { fmu, by_name } =
        early.unwrap_or_else(|| open_fmu(&path, &package.limits)).map_err(|e| cerr(e.to_string()))?;
    let md = fmu.shared_model_description();
    let mut component =
        Component { name: c.name.clone(), md, by_name, source: Source::Fmu(fmu), parameters: Vec::new() };
    for (ki, k) in c.connectors.iter().enumerate() {
        let kline = lines.connectors.get(ci).and_then(|l| l.get(ki));
        check_connector(&component, k).map_err(|message| {
            let e = SystemError::Connector { component: c.name.clone(), connector: k.name.clone(), message };
            at(lines, kline, e)
        })?;
    }
    let mut parameters = Vec::new();
    for (pi, p) in c.parameters.iter().enumerate() {
        let pline = lines.parameters.get(ci).and_then(|l| l.get(pi));
        let binding = check_parameter(&component, p).map_err(|message| {
            let e = SystemError::Parameter { component: c.name.clone(), parameter: p.name.clone(), message };
            at(lines, pline, e)
        })?;
        parameters.push(binding);
    }
    component.parameters = parameters;
    Ok(component)
}

/// A connector names a variable of the FMU, of its causality and type.
fn check_connector(component: &Component, k: &Connector) -> Result<(), String> {
    let v = component.variable(&k.name).ok_or_else(|| {
        format!("the FMU `{}` has no variable of that name{}", component.model_name(), suggest(component, &k.name))
    })?;
    if !kind_matches(&k.kind, v.causality()) {
        return Err(format!("connector kind `{}` does not match the variable's causality `{}`", k.kind, v.causality()));
    }
    if let Some(t) = k.var_type {
        if Some(t) != v.base_type() {
            return Err(format!("connector type {} does not match the variable's type {}", t.name(), type_name(v)));
        }
    }
    Ok(())
}

/// A parameter binding names a variable settable before initialization,
/// and its value fits the variable's type.
fn check_parameter(component: &Component, p: &Parameter) -> Result<(ScalarVariable, ParamValue), String> {
    let v = component
        .variable(&p.name)
        .ok_or_else(|| format!("the FMU has no variable of that name{}", suggest(component, &p.name)))?;
    if !v.settable_before_init() {
        return Err(format!(
            "`{}` ({}, {}) cannot be set before initialization",
            v.name,
            v.causality(),
            v.variability()
        ));
    }
    if !value_fits(&p.value, v.base_type()) {
        return Err(format!("a {} value for a {} variable", p.value.type_name(), type_name(v)));
    }
    Ok((v.clone(), p.value.clone()))
}

/// The `di`-th connection of the SSD: from an output to an input of the
/// same type (not String), the input fed by no earlier connection.
/// The connector names each SSD component declares, for lookups by name
/// (a large system has thousands of connectors per component).
struct Declared<'a>(Vec<std::collections::HashSet<&'a str>>);

impl<'a> Declared<'a> {
    fn of(ssd: &'a Ssd) -> Declared<'a> {
        Declared(ssd.components.iter().map(|c| c.connectors.iter().map(|k| k.name.as_str()).collect()).collect())
    }
}

/// `fed`: (component, value reference) of each earlier connection's input,
/// and that connection's index in `earlier`.
#[allow(clippy::too_many_arguments)]
fn check_connection(
    ssd: &Ssd,
    declared: &Declared<'_>,
    lines: &SsdLines,
    components: &[Component],
    earlier: &[Connection],
    fed: &HashMap<(usize, u32), usize>,
    di: usize,
    def: &ConnectionDef,
) -> Result<Connection, SystemError> {
    // Formatted only for an error (9,472 connections at 1024 DGs).
    let err = |message: String| {
        at(lines, lines.connections.get(di), SystemError::Connection { connection: def.to_string(), message })
    };
    let end = |element: &str, connector: &str, role: &str| {
        connection_end(ssd, declared, components, element, connector, role).map_err(err)
    };
    let (fi, from_variable) = end(&def.start_element, &def.start_connector, "start")?;
    let (ti, to_variable) = end(&def.end_element, &def.end_connector, "end")?;
    let (from, to) = (&components[fi].variables()[from_variable], &components[ti].variables()[to_variable]);
    if from.causality() != Causality::Output {
        return Err(err(format!("the start `{}` is a {} , not an output", from.name, from.causality())));
    }
    if to.causality() != Causality::Input {
        return Err(err(format!("the end `{}` is a {}, not an input", to.name, to.causality())));
    }
    if from.base_type() != to.base_type() {
        return Err(err(format!(
            "type mismatch: `{}` is {} but `{}` is {}",
            from.name,
            type_name(from),
            to.name,
            type_name(to)
        )));
    }
    if matches!(from.base_type(), Some(VarType::String) | None) {
        return Err(err("String connections are not supported".into()));
    }
    if let Some(other) = fed.get(&(ti, to.value_reference)).map(|&k| &earlier[k]) {
        return Err(err(format!("the input is already fed by {}", other.def)));
    }
    Ok(Connection { def: def.clone(), from_component: fi, from_variable, to_component: ti, to_variable })
}

/// One end (the `role`: start or end) of a connection: a component, and
/// (the index of) a connector it declares that is a variable of its FMU.
fn connection_end(
    ssd: &Ssd,
    declared: &Declared<'_>,
    components: &[Component],
    element: &str,
    connector: &str,
    role: &str,
) -> Result<(usize, usize), String> {
    let ci = ssd
        .components
        .iter()
        .position(|c| c.name == element)
        .ok_or_else(|| format!("there is no component `{element}` (the {role})"))?;
    let declared = declared.0[ci].contains(connector);
    let comp = &components[ci];
    match (declared, comp.variable_index(connector)) {
        (true, Some(k)) => Ok((ci, k)),
        (false, Some(_)) => Err(format!(
            "component `{element}` declares no connector `{connector}` (the FMU has the variable; add an ssd:Connector)"
        )),
        (_, None) => Err(format!("component `{element}` has no connector `{connector}`{}", suggest(comp, connector))),
    }
}

/// mgfmu's own three models for `system`, in this process, coupled by the
/// port convention ([`mgfmu_system::ports`]) as the reference SSP couples
/// their FMUs: the same components, in the same order, with the same names.
pub fn in_process(system: &mgfmu_system::System) -> Result<CheckedSystem, String> {
    use mgfmu_system::{Kind, ModelConfig};
    let order = [Kind::Plant, Kind::Attack, Kind::Controller];
    let configs = mgfmu_system::resolve::resolve(system, &order).map_err(|e| e.to_string())?;
    let mut components = Vec::new();
    let mut tables = Vec::new();
    for config in configs {
        let kind = config.kind();
        let (info, table) = config.describe().map_err(|e| format!("{} model: {e}", kind.name()))?;
        let md = Arc::new(mgfmu_model::model_description(&info, &table));
        let make: InProcessFactory = match config {
            ModelConfig::Attack(c) => Arc::new(move |name, logger| {
                mgfmu_export::Instance::in_process::<mgfmu_attack::AttackModel>(name, &c, logger).map_err(|e| e.0)
            }),
            ModelConfig::Controller(c) => Arc::new(move |name, logger| {
                mgfmu_export::Instance::in_process::<mgfmu_controller::Controller>(name, &c, logger).map_err(|e| e.0)
            }),
            ModelConfig::Plant(c) => Arc::new(move |name, logger| {
                mgfmu_export::Instance::in_process::<mgfmu_plant::Plant>(name, &c, logger).map_err(|e| e.0)
            }),
        };
        components.push(Component::new(kind.name(), md, Source::InProcess(make)));
        tables.push(table);
    }
    let links = mgfmu_system::ports::connections(system, &tables[0], &tables[1], &tables[2])?;
    let index = |k: Kind| order.iter().position(|o| *o == k).unwrap_or(0);
    let mut connections = Vec::new();
    for l in links {
        let (fi, ti) = (index(l.from), index(l.to));
        let var = |ci: usize, name: &str| {
            components[ci]
                .variable_index(name)
                .ok_or_else(|| format!("`{}` has no variable `{name}`", components[ci].name))
        };
        connections.push(Connection {
            def: ConnectionDef {
                start_element: l.from.name().into(),
                start_connector: l.from_var.clone(),
                end_element: l.to.name().into(),
                end_connector: l.to_var.clone(),
            },
            from_component: fi,
            from_variable: var(fi, &l.from_var)?,
            to_component: ti,
            to_variable: var(ti, &l.to_var)?,
        });
    }
    let step =
        components.iter().filter_map(|c| c.md.default_experiment.and_then(|d| d.step_size)).fold(0.0_f64, f64::max);
    Ok(CheckedSystem {
        name: system.name.clone(),
        components,
        connections,
        experiment: Experiment { start: Some(0.0), stop: Some(10.0), step: Some(step) },
        package: None,
    })
}

fn type_name(v: &ScalarVariable) -> &'static str {
    v.base_type().map_or("untyped", VarType::name)
}

/// " (did you mean `x`?)" for the closest variable name, if any is close.
pub(crate) fn suggest(component: &Component, name: &str) -> String {
    let best = component.variables().iter().map(|v| (edit_distance(&v.name, name), &v.name)).min_by_key(|(d, _)| *d);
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
