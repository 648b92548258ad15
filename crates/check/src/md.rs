//! The rules of FMI 2.0 sections 2.2.1 to 2.2.9 and 4.3.1 that go beyond
//! the schema, over what [`mgfmu_fmi2::strict::read`] read.
//!
//! The strict reader reports every schema-level problem (unknown elements
//! and attributes, unreadable attribute values, order, required children);
//! these rules never report those again. Where the reader marked an
//! attribute as present but unreadable, the rules that depend on it are
//! skipped, so one defect is one finding.

use mgfmu_fmi2::finding::Findings;
use mgfmu_fmi2::md::{ScalarVariable, TypeElements, Unknown};
use mgfmu_fmi2::strict::{Source, SourceMap};
use mgfmu_fmi2::variables::{allowed_initials, format_real, is_initial_unknown, is_structured, start_required};
use mgfmu_fmi2::{BaseType, Causality, Finding, Initial, ModelDescription, Variability};
use std::collections::{HashMap, HashSet};

/// The causality, `None` when it was written but could not be read.
pub(crate) fn causality_of(v: &ScalarVariable, source: &Source) -> Option<Causality> {
    source.readable("causality").then(|| v.causality())
}

/// The variability, `None` when it was written but could not be read.
fn variability_of(v: &ScalarVariable, source: &Source) -> Option<Variability> {
    source.readable("variability").then(|| v.variability())
}

/// The effective initial (as written, or the table's default), `None`
/// where it does not apply or depends on an attribute that could not be
/// read.
pub(crate) fn initial_of(v: &ScalarVariable, source: &Source) -> Option<Initial> {
    if !source.readable("initial") {
        return None;
    }
    if v.initial.is_some() {
        return v.initial;
    }
    causality_of(v, source)?;
    variability_of(v, source)?;
    v.initial()
}

/// The base type, `None` when there is not exactly one type element (the
/// reader reported that).
pub(crate) fn base_type_of(v: &ScalarVariable, source: &Source) -> Option<BaseType> {
    source.readable("type").then(|| v.base_type()).flatten()
}

/// The start value as attribute text, for messages: the typed value
/// written back as mgfmu writes it (`2.0`, `0.5`, `INF`), since the text
/// as read is not kept.
pub(crate) fn start_text(ty: &TypeElements<'_>) -> Option<String> {
    if let Some(r) = ty.real {
        return r.start.map(real_text);
    }
    if let Some(i) = ty.integer {
        return i.start.map(|s| s.to_string());
    }
    if let Some(b) = ty.boolean {
        return b.start.map(|s| s.to_string());
    }
    if let Some(s) = ty.string {
        return s.start.clone();
    }
    ty.enumeration.and_then(|e| e.start).map(|s| s.to_string())
}

/// An xs:double (the schema's spelling of the special values).
fn real_text(x: f64) -> String {
    if x.is_nan() {
        "NaN".into()
    } else if x.is_infinite() {
        if x > 0.0 { "INF" } else { "-INF" }.into()
    } else {
        format_real(x)
    }
}

/// The FMI 2.0 rules beyond the schema, on what the strict reader read.
/// `findings` must already hold the reader's findings: a required
/// attribute the reader reported missing is not reported again as empty.
pub(crate) fn check(md: &ModelDescription, map: &SourceMap, findings: &mut Vec<Finding>) {
    check_root(md, findings);
    check_kinds(md, map, findings);
    check_default_experiment(md, findings);
    check_types(md, findings);
    check_variables(md, map, findings);
    check_alias_sets(md, map, findings);
    check_model_structure(md, map, findings);
    check_model_exchange(md, map, findings);
}

/// Model Exchange (sections 2.2.7, 2.2.8, 3.1): a state derivative and its
/// state are continuous, each state has one derivative, a derivative's
/// dependencies are states or inputs, and `<ModelExchange>` states its
/// number of event indicators.
fn check_model_exchange(md: &ModelDescription, map: &SourceMap, findings: &mut Vec<Finding>) {
    let vars = md.variables();
    let mut seen: Vec<(u32, usize)> = Vec::new();
    let mut states: Vec<u32> = Vec::new();
    for (k, v) in vars.iter().enumerate() {
        let source = map.variable(k);
        let Some(d) = v.derivative().filter(|_| source.readable("derivative")) else { continue };
        let Some(state) = md.variable_at(d) else { continue };
        let at = format!("ScalarVariable \"{}\"", v.name);
        if variability_of(v, source).is_some_and(|x| x != Variability::Continuous) {
            findings.error("FMI2 2.2.7", &at, "a state derivative (derivative=...) must have variability continuous");
        }
        let state_source = map.variable(d as usize - 1);
        if variability_of(state, state_source).is_some_and(|x| x != Variability::Continuous) {
            let message = format!("its state \"{}\" is not continuous; a continuous-time state must be", state.name);
            findings.error("FMI2 2.2.7", &at, message);
        }
        if let Some(&(_, first)) = seen.iter().find(|(s, _)| *s == d) {
            let message = format!(
                "\"{}\" is already the derivative of \"{}\"; a state has one derivative",
                vars[first].name, state.name
            );
            findings.error("FMI2 2.2.7", &at, message);
        } else {
            seen.push((d, k));
        }
        states.push(d);
    }
    for u in md.model_structure.derivatives() {
        let Some(v) = md.variable_at(u.index) else { continue };
        for &dep in u.dependencies.iter().flatten() {
            let Some(known) = md.variable_at(dep) else { continue };
            let is_input = causality_of(known, map.variable(dep as usize - 1)) == Some(Causality::Input);
            if !(is_input || states.contains(&dep)) {
                let message =
                    format!("dependency {dep} (\"{}\") is neither an input nor a continuous-time state", known.name);
                findings.error("FMI2 2.2.8", format!("ModelStructure/Derivatives: \"{}\"", v.name), message);
            }
        }
    }
    if md.model_exchange.is_some() && md.number_of_event_indicators.is_none() && map.has_model_structure {
        findings.warning(
            "FMI2 2.2.1",
            "fmiModelDescription",
            "<ModelExchange> without numberOfEventIndicators: importers assume 0",
        );
    }
}

/// Whether the reader reported a required attribute of an element missing.
/// The typed model holds an empty string for both a missing and an empty
/// attribute; only the finding tells them apart.
fn reported_missing(findings: &[Finding], element: &str, attribute: &str) -> bool {
    let message = format!("required attribute {attribute} is missing");
    let at = format!("<{element}> (line ");
    findings.iter().any(|f| f.message == message && f.location.starts_with(&at))
}

fn check_root(md: &ModelDescription, findings: &mut Vec<Finding>) {
    let at = "fmiModelDescription";
    let missing = |findings: &[Finding], attribute| reported_missing(findings, "fmiModelDescription", attribute);
    if md.fmi_version != "2.0" && !(md.fmi_version.is_empty() && missing(findings, "fmiVersion")) {
        let message = format!("fmiVersion=\"{}\"; an FMI 2.0 model description has fmiVersion=\"2.0\"", md.fmi_version);
        findings.error("FMI2 2.2.1", at, message);
    }
    if md.guid.trim().is_empty() && !(md.guid.is_empty() && missing(findings, "guid")) {
        findings.error("FMI2 2.2.1", at, "guid is empty");
    }
    let mut seen = HashSet::new();
    for c in md.log_category_names() {
        if !seen.insert(c) {
            findings.error("FMI2 2.2.4", format!("LogCategories/Category \"{c}\""), "category defined twice");
        }
    }
}

fn is_c_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

fn check_kinds(md: &ModelDescription, map: &SourceMap, findings: &mut Vec<Finding>) {
    if md.co_simulation.is_none() && md.model_exchange.is_none() {
        findings.error("FMI2 2.2.1", "fmiModelDescription", "neither <ModelExchange> nor <CoSimulation> is present");
    } else if md.co_simulation.is_none() {
        findings.error(
            "FMI2 4.3.1",
            "fmiModelDescription",
            "no <CoSimulation> element: this is not a co-simulation FMU",
        );
    }
    let co_simulation = md.co_simulation.as_ref().map(|k| {
        let flags = (k.can_serialize_fmu_state, k.can_get_and_set_fmu_state);
        ("CoSimulation", map.co_simulation_line, k.model_identifier.as_str(), flags)
    });
    let model_exchange = md.model_exchange.as_ref().map(|k| {
        let flags = (k.can_serialize_fmu_state, k.can_get_and_set_fmu_state);
        ("ModelExchange", map.model_exchange_line, k.model_identifier.as_str(), flags)
    });
    for (name, line, id, (serialize, get_and_set)) in [co_simulation, model_exchange].into_iter().flatten() {
        let at = format!("<{name}> (line {line})");
        let absent = id.is_empty() && reported_missing(findings, name, "modelIdentifier");
        if !absent && !is_c_identifier(id) {
            let message = format!(
                "modelIdentifier=\"{id}\" is not a valid C identifier (it prefixes the function names and names the binary)"
            );
            findings.error("FMI2 2.2.1", at.clone(), message);
        }
        if serialize == Some(true) && get_and_set != Some(true) {
            let message =
                "canSerializeFMUstate=\"true\" needs canGetAndSetFMUstate=\"true\" (a state must be got to be serialized)";
            findings.error("FMI2 2.1.8", at, message);
        }
    }
}

fn check_default_experiment(md: &ModelDescription, findings: &mut Vec<Finding>) {
    let Some(de) = md.default_experiment else { return };
    let at = "DefaultExperiment";
    let start = de.start_time.unwrap_or(0.0);
    if let Some(stop) = de.stop_time {
        if !(stop.is_finite() && stop > start) {
            findings.error(
                "FMI2 2.2.5",
                at,
                format!("stopTime = {stop} is not a finite time after startTime = {start}"),
            );
        }
    }
    if let Some(h) = de.step_size {
        if !(h.is_finite() && h > 0.0) {
            findings.error("FMI2 2.2.5", at, format!("stepSize = {h} is not positive"));
        }
    }
    if let Some(t) = de.tolerance {
        if !(t.is_finite() && t > 0.0) {
            findings.error("FMI2 2.2.5", at, format!("tolerance = {t} is not positive"));
        }
    }
}

fn unit_defined(md: &ModelDescription, unit: &str) -> bool {
    md.units().iter().any(|u| u.name == unit)
}

fn check_types(md: &ModelDescription, findings: &mut Vec<Finding>) {
    // By name, as the report has always listed them.
    let mut types: Vec<_> = md.simple_types().iter().collect();
    types.sort_by(|a, b| a.name.cmp(&b.name));
    for t in types {
        let at = format!("SimpleType \"{}\"", t.name);
        if let Some(u) = t.ty().unit() {
            if !unit_defined(md, u) {
                findings.error("FMI2 2.2.2", at.clone(), format!("unit \"{u}\" is not defined in <UnitDefinitions>"));
            }
        }
        // Items whose value could not be read were reported and left out.
        let mut item_names = HashSet::new();
        let mut item_values = HashSet::new();
        for item in t.enumeration.iter().flat_map(|e| &e.items) {
            if !item_names.insert(item.name.as_str()) {
                findings.error("FMI2 2.2.3", at.clone(), format!("enumeration item \"{}\" defined twice", item.name));
            }
            if !item_values.insert(item.value) {
                findings.error("FMI2 2.2.3", at.clone(), format!("enumeration value {} used twice", item.value));
            }
        }
    }
}

fn check_variables(md: &ModelDescription, map: &SourceMap, findings: &mut Vec<Finding>) {
    let mut first_line: HashMap<&str, usize> = HashMap::new();
    let structured = md.structured_names();
    for (k, v) in md.variables().iter().enumerate() {
        let source = map.variable(k);
        let at = map.variable_location(md, k);
        match first_line.get(v.name.as_str()) {
            Some(first) => {
                let message = format!("the name is not unique (first declared on line {first})");
                findings.error("FMI2 2.2.7", at.clone(), message);
            }
            None => {
                first_line.insert(v.name.as_str(), source.line);
            }
        }
        if v.name.is_empty() {
            findings.error("FMI2 2.2.7", at.clone(), "empty name");
        } else if structured && !is_structured(&v.name) {
            let message =
                "the name does not follow the structured naming convention (variableNamingConvention=\"structured\")";
            findings.error("FMI2 2.2.9", at.clone(), message);
        } else if v.name.chars().any(|c| c.is_control()) {
            findings.error("FMI2 2.2.9", at.clone(), "the name contains a control character");
        }
        if v.base_type().is_none() {
            // No type element at all (reported by the reader): nothing to check against.
            continue;
        }
        // `None` with several type elements: the rules that depend on the
        // type are skipped, the others still apply.
        let ty = base_type_of(v, source);
        if let (Some(c), Some(var)) = (causality_of(v, source), variability_of(v, source)) {
            check_combination(v, source, c, var, ty, &at, findings);
        }
        if let Some(ty) = ty {
            check_type_attributes(md, v, source, ty, &at, findings);
        }
    }
}

/// Section 2.2.7: variables of one base type with one valueReference are an
/// alias set (they are one value). Of a set at most one variable may be set
/// by the environment (an input or a parameter), and at most one that is
/// not a constant may have a start value (two would be two initial values
/// of one value).
fn check_alias_sets(md: &ModelDescription, map: &SourceMap, findings: &mut Vec<Finding>) {
    let mut sets: HashMap<(u32, BaseType), Vec<usize>> = HashMap::new();
    for (k, v) in md.variables().iter().enumerate() {
        let source = map.variable(k);
        let Some(ty) = base_type_of(v, source) else { continue };
        if source.readable("valueReference") {
            sets.entry((v.value_reference, ty)).or_default().push(k);
        }
    }
    let mut sets: Vec<_> = sets.into_iter().filter(|(_, ks)| ks.len() > 1).collect();
    sets.sort_by_key(|(_, ks)| ks[0]);
    for ((vr, ty), members) in sets {
        let variable = |k: usize| &md.variables()[k];
        let settable = |k: usize| {
            let source = map.variable(k);
            matches!(causality_of(variable(k), source), Some(Causality::Input | Causality::Parameter))
        };
        let has_start = |k: usize| {
            let t = variable(k).ty();
            t.start_f64().is_some() || t.string.is_some_and(|s| s.start.is_some())
        };
        let not_constant = |k: usize| variability_of(variable(k), map.variable(k)) != Some(Variability::Constant);
        let rules: [(&dyn Fn(usize) -> bool, &str); 2] = [
            (&settable, "may be set by the environment (causality input or parameter)"),
            (&|k| has_start(k) && not_constant(k), "has a start value and is not a constant"),
        ];
        for (rule, what) in rules {
            let mut offending = members.iter().copied().filter(|&k| rule(k));
            let Some(first) = offending.next() else { continue };
            for k in offending {
                let message = format!(
                    "is an alias of {} ({ty:?} valueReference {vr}) and, like it, {what}: an alias set has at most one \
                     such variable",
                    map.variable_location(md, first)
                );
                findings.error("FMI2 2.2.7", map.variable_location(md, k), message);
            }
        }
    }
}

fn check_combination(
    v: &ScalarVariable,
    source: &Source,
    c: Causality,
    var: Variability,
    ty: Option<BaseType>,
    at: &str,
    findings: &mut Vec<Finding>,
) {
    if let Some(ty) = ty.filter(|&ty| var == Variability::Continuous && ty != BaseType::Real) {
        let how = if v.variability.is_none() { " (the default when variability is not given)" } else { "" };
        findings.error(
            "FMI2 2.2.7",
            at,
            format!("a {} variable cannot be continuous{how}; only Real variables can", ty.name()),
        );
    }
    let Some(allowed) = allowed_initials(c, var) else {
        let message = format!(
            "causality=\"{}\" with variability=\"{}\" is not allowed (table of section 2.2.7)",
            c.xml_name(),
            var.xml_name()
        );
        findings.error("FMI2 2.2.7", at, message);
        return;
    };
    // An initial that could not be read was reported; what it allows is unknown.
    if !source.readable("initial") {
        return;
    }
    let initial = match v.initial {
        Some(i) => {
            if !allowed.contains(&i) {
                let legal = if allowed.is_empty() {
                    "initial must not be given".to_string()
                } else {
                    format!("allowed: {}", allowed.iter().map(|a| a.xml_name()).collect::<Vec<_>>().join(", "))
                };
                let message = format!(
                    "initial=\"{}\" is not allowed for causality=\"{}\", variability=\"{}\" ({legal})",
                    i.xml_name(),
                    c.xml_name(),
                    var.xml_name()
                );
                findings.error("FMI2 2.2.7", at, message);
                return;
            }
            Some(i)
        }
        None => allowed.first().copied(),
    };
    // A start that was written but could not be read was reported, and with
    // several type elements it is not clear whose start counts.
    if !source.readable("start") || ty.is_none() {
        return;
    }
    let required = start_required(c, initial);
    let how = initial.map_or(format!("causality=\"{}\"", c.xml_name()), |i| {
        let default = if v.initial.is_none() { " (default)" } else { "" };
        format!("causality=\"{}\", initial=\"{}\"{default}", c.xml_name(), i.xml_name())
    });
    match (required, start_text(&v.ty())) {
        (true, None) => findings.error("FMI2 2.2.7", at, format!("a start value is required ({how})")),
        (false, Some(s)) => findings.error("FMI2 2.2.7", at, format!("start=\"{s}\" is not allowed ({how})")),
        _ => {}
    }
}

fn check_type_attributes(
    md: &ModelDescription,
    v: &ScalarVariable,
    source: &Source,
    ty: BaseType,
    at: &str,
    findings: &mut Vec<Finding>,
) {
    let elements = v.ty();
    let mut unit = elements.unit();
    if let Some(dt) = elements.declared_type() {
        match md.simple_types().iter().find(|t| t.name == dt) {
            None => {
                findings.error("FMI2 2.2.3", at, format!("declaredType=\"{dt}\" is not defined in <TypeDefinitions>"))
            }
            Some(t) => {
                let declared = t.ty().base_type();
                if declared.is_some_and(|d| d != ty) {
                    let message = format!(
                        "declaredType=\"{dt}\" is a {} type, the variable is {}",
                        declared.map_or("?", BaseType::name),
                        ty.name()
                    );
                    findings.error("FMI2 2.2.3", at, message);
                }
                if unit.is_none() {
                    unit = t.real.as_ref().and_then(|r| r.unit.as_deref());
                }
            }
        }
    }
    if let Some(u) = elements.unit() {
        if !unit_defined(md, u) {
            findings.error("FMI2 2.2.2", at, format!("unit=\"{u}\" is not defined in <UnitDefinitions>"));
        }
    }
    if let Some(d) = elements.real.and_then(|r| r.display_unit.as_deref()) {
        let has_display =
            |u: &str| md.units().iter().filter(|x| x.name == u).any(|x| x.display_units.iter().any(|du| du.name == d));
        match unit {
            Some(u) if has_display(u) => {}
            Some(u) => {
                findings.error("FMI2 2.2.2", at, format!("displayUnit=\"{d}\" is not a DisplayUnit of unit \"{u}\""))
            }
            None => findings.error("FMI2 2.2.2", at, format!("displayUnit=\"{d}\" without a unit")),
        }
    }
    if matches!(ty, BaseType::Real | BaseType::Integer | BaseType::Enumeration) {
        // Unreadable values are `None` here: reported by the reader.
        let (lo, hi) = elements.bounds();
        if let (Some(lo), Some(hi)) = (lo, hi) {
            if lo > hi {
                findings.error("FMI2 2.2.7", at, format!("min = {lo} > max = {hi}"));
            }
        }
        if let Some(s) = elements.start_f64() {
            if lo.is_some_and(|lo| s < lo) || hi.is_some_and(|hi| s > hi) {
                findings.error("FMI2 2.2.7", at, format!("start = {s} is outside [min, max]"));
            }
        }
    }
    if let Some(d) = v.derivative().filter(|_| source.readable("derivative")) {
        let n = md.variables().len();
        match md.variable_at(d) {
            None => findings.error(
                "FMI2 2.2.7",
                at,
                format!("derivative=\"{d}\" is not the index of a ScalarVariable (1..{n})"),
            ),
            Some(state) if state.base_type() != Some(BaseType::Real) => {
                let message = format!("derivative=\"{d}\" points at \"{}\", which is not Real", state.name);
                findings.error("FMI2 2.2.7", at, message)
            }
            _ => {}
        }
    }
}

/// A ModelStructure list with the source of each entry.
struct List<'a> {
    name: &'static str,
    unknowns: &'a [Unknown],
    sources: &'a [Source],
}

impl List<'_> {
    fn source(&self, k: usize) -> &Source {
        static NONE: Source = Source { line: 0, unreadable: Vec::new() };
        self.sources.get(k).unwrap_or(&NONE)
    }

    /// Every index could be read, so what the list lacks can be told.
    fn complete(&self) -> bool {
        (0..self.unknowns.len()).all(|k| self.source(k).readable("index"))
    }
}

/// Indices of a ModelStructure list: range and duplicates; returns the valid ones.
fn list_indices(md: &ModelDescription, list: &List<'_>, findings: &mut Vec<Finding>) -> Vec<usize> {
    let mut seen = HashSet::new();
    let mut out = Vec::new();
    let mut previous = 0;
    let n = md.variables().len();
    for (k, u) in list.unknowns.iter().enumerate() {
        let source = list.source(k);
        let at = format!("ModelStructure/{}/Unknown (line {})", list.name, source.line);
        if !source.readable("index") {
            continue;
        }
        let i = u.index as usize;
        let Some(v) = md.variable_at(u.index) else {
            findings.error("FMI2 2.2.8", at, format!("index {i} is not a ScalarVariable index (1..{n})"));
            continue;
        };
        if !seen.insert(i) {
            findings.error("FMI2 2.2.8", at, format!("index {i} (\"{}\") is listed twice", v.name));
            continue;
        }
        if i < previous {
            let message = format!("index {i} is out of order (the lists are ordered by ScalarVariable index)");
            findings.warning("FMI2 2.2.8", at.clone(), message);
        }
        previous = i;
        check_dependencies(md, u, source, &at, findings);
        out.push(i);
    }
    out
}

fn check_dependencies(md: &ModelDescription, u: &Unknown, source: &Source, at: &str, findings: &mut Vec<Finding>) {
    let n = md.variables().len();
    // Tokens that are not numbers were reported by the reader and left out.
    for &d in u.dependencies.iter().flatten() {
        if md.variable_at(d).is_none() {
            findings.error("FMI2 2.2.8", at, format!("dependency {d} is not a ScalarVariable index (1..{n})"));
        }
    }
    match (&u.dependencies, &u.dependencies_kind) {
        (None, Some(_)) => findings.error("FMI2 2.2.8", at, "dependenciesKind without dependencies"),
        // With a token left out, the two counts say nothing.
        (Some(d), Some(k))
            if d.len() != k.len() && source.readable("dependencies") && source.readable("dependenciesKind") =>
        {
            findings.error("FMI2 2.2.8", at, format!("{} dependencies but {} dependenciesKind", d.len(), k.len()))
        }
        _ => {}
    }
}

fn names(md: &ModelDescription, idx: &[usize]) -> String {
    let vars = md.variables();
    let mut v: Vec<String> = idx.iter().map(|&i| format!("{} (index {i})", vars[i - 1].name)).collect();
    if v.len() > 8 {
        let n = v.len() - 8;
        v.truncate(8);
        v.push(format!("and {n} more"));
    }
    v.join(", ")
}

fn check_model_structure(md: &ModelDescription, map: &SourceMap, findings: &mut Vec<Finding>) {
    if !map.has_model_structure {
        // Reported as a missing required element by the reader.
        return;
    }
    let vars = md.variables();
    let causality = |i: usize| causality_of(&vars[i - 1], map.variable(i - 1));
    let structure = &md.model_structure;
    // Outputs: exactly the variables with causality output.
    let outputs = List { name: "Outputs", unknowns: structure.outputs(), sources: &map.outputs };
    let expected: Vec<usize> = (1..=vars.len()).filter(|&i| causality(i) == Some(Causality::Output)).collect();
    let listed = list_indices(md, &outputs, findings);
    for &i in &listed {
        let v = &vars[i - 1];
        if !map.variable(i - 1).readable("causality") {
            continue;
        }
        if causality(i) != Some(Causality::Output) {
            let shown = v.causality.map_or("local (default)", Causality::xml_name);
            let message = format!("index {i} points at \"{}\", whose causality is {shown}, not output", v.name);
            findings.error("FMI2 2.2.8", "ModelStructure/Outputs", message);
        }
    }
    let missing: Vec<usize> = expected.iter().copied().filter(|i| !listed.contains(i)).collect();
    if !missing.is_empty() && outputs.complete() {
        let what =
            if structure.outputs.is_none() { "<Outputs> is missing; it must list" } else { "<Outputs> does not list" };
        findings.error("FMI2 2.2.8", "ModelStructure/Outputs", format!("{what} the output(s) {}", names(md, &missing)));
    }
    // Derivatives: each a Real with the derivative attribute.
    let derivatives_list = List { name: "Derivatives", unknowns: structure.derivatives(), sources: &map.derivatives };
    let derivatives = list_indices(md, &derivatives_list, findings);
    for &i in &derivatives {
        let (v, source) = (&vars[i - 1], map.variable(i - 1));
        if !source.readable("derivative") || !source.readable("type") {
            continue;
        }
        if v.base_type() != Some(BaseType::Real) || v.derivative().is_none() {
            let message =
                format!("index {i} points at \"{}\", which is not a Real with a derivative attribute", v.name);
            findings.error("FMI2 2.2.8", "ModelStructure/Derivatives", message);
        }
    }
    if derivatives_list.complete() {
        for (k, v) in vars.iter().enumerate() {
            if v.derivative().is_some() && !derivatives.contains(&(k + 1)) {
                let message = format!("the state derivative \"{}\" (index {}) is not listed", v.name, k + 1);
                findings.error("FMI2 2.2.8", "ModelStructure/Derivatives", message);
            }
        }
    }
    // InitialUnknowns: outputs with initial approx/calculated, calculated
    // parameters, and states and derivatives with initial approx/calculated.
    let mut required: Vec<usize> = Vec::new();
    for (k, v) in vars.iter().enumerate() {
        let source = map.variable(k);
        if let (Some(c), Some(var)) = (causality_of(v, source), variability_of(v, source)) {
            if allowed_initials(c, var).is_some() && is_initial_unknown(c, initial_of(v, source)) {
                required.push(k + 1);
            }
        }
    }
    for &d in &derivatives {
        let state = vars[d - 1].derivative().filter(|&s| md.variable_at(s).is_some()).map(|s| s as usize);
        for i in [Some(d), state].into_iter().flatten() {
            let approx_or_calculated =
                matches!(initial_of(&vars[i - 1], map.variable(i - 1)), Some(Initial::Approx | Initial::Calculated));
            if approx_or_calculated && !required.contains(&i) {
                required.push(i);
            }
        }
    }
    required.sort_unstable();
    let initial_unknowns =
        List { name: "InitialUnknowns", unknowns: structure.initial_unknowns(), sources: &map.initial_unknowns };
    let listed = list_indices(md, &initial_unknowns, findings);
    let missing: Vec<usize> = required.iter().copied().filter(|i| !listed.contains(i)).collect();
    let extra: Vec<usize> = listed.iter().copied().filter(|i| !required.contains(i)).collect();
    if !missing.is_empty() && initial_unknowns.complete() {
        let what = if structure.initial_unknowns.is_none() {
            "<InitialUnknowns> is missing; it must list"
        } else {
            "<InitialUnknowns> does not list"
        };
        findings.error("FMI2 2.2.8", "ModelStructure/InitialUnknowns", format!("{what} {}", names(md, &missing)));
    }
    if !extra.is_empty() {
        let message = format!(
            "lists {}, which are not initial unknowns (only outputs and states with initial approx or calculated, and calculated parameters)",
            names(md, &extra)
        );
        findings.error("FMI2 2.2.8", "ModelStructure/InitialUnknowns", message);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::Report;
    use mgfmu_fmi2::strict::{self, RULE_SCHEMA};

    fn run(xml: &str) -> Report {
        let mut r = Report::new("t");
        let (md, map) = strict::read(xml.as_bytes(), &mut r.findings);
        check(&md, &map, &mut r.findings);
        r
    }

    const GOOD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="m" guid="{1}" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="m" canHandleVariableCommunicationStepSize="true"/>
  <UnitDefinitions><Unit name="rad/s"><BaseUnit s="-1" rad="1"/><DisplayUnit name="rpm" factor="9.55"/></Unit></UnitDefinitions>
  <TypeDefinitions><SimpleType name="Speed"><Real unit="rad/s"/></SimpleType></TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <ScalarVariable name="u[1]" valueReference="0" causality="input"><Real start="1" unit="rad/s" displayUnit="rpm"/></ScalarVariable>
    <ScalarVariable name="y.a" valueReference="1" causality="output"><Real declaredType="Speed"/></ScalarVariable>
    <ScalarVariable name="k" valueReference="2" causality="parameter" variability="fixed"><Integer start="3"/></ScalarVariable>
    <ScalarVariable name="'q x'.b" valueReference="3" causality="calculatedParameter" variability="fixed"><Real/></ScalarVariable>
    <ScalarVariable name="x" valueReference="4" initial="exact"><Real start="0"/><Annotations><Tool name="t"><any x="1"><deeper/></any></Tool></Annotations></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="2" dependencies="1" dependenciesKind="dependent"/></Outputs>
    <InitialUnknowns><Unknown index="2"/><Unknown index="4"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"#;

    /// GOOD with a state x (index 5) and its derivative der(x) (index 6),
    /// offered for Model Exchange.
    fn good_me() -> String {
        GOOD.replace(
            "<CoSimulation",
            "<ModelExchange modelIdentifier=\"m\"/>\n  <CoSimulation",
        )
        .replace("guid=\"{1}\"", "guid=\"{1}\" numberOfEventIndicators=\"1\"")
        .replace(
            "</ModelVariables>",
            "  <ScalarVariable name=\"der(x)\" valueReference=\"5\"><Real derivative=\"5\"/></ScalarVariable>\n  </ModelVariables>",
        )
        .replace("<InitialUnknowns>", "<Derivatives><Unknown index=\"6\" dependencies=\"1 5\"/></Derivatives>\n    <InitialUnknowns>")
        .replace("<Unknown index=\"4\"/></InitialUnknowns>", "<Unknown index=\"4\"/><Unknown index=\"6\"/></InitialUnknowns>")
    }

    #[test]
    fn model_exchange_rules() {
        let good = good_me();
        let r = run(&good);
        assert!(r.findings.is_empty(), "{}", r.text());
        expect(&good.replace("dependencies=\"1 5\"", "dependencies=\"2 5\""), "FMI2 2.2.8", "neither an input nor");
        expect(
            &good.replace(
                "initial=\"exact\"><Real start=\"0\"/>",
                "variability=\"discrete\" initial=\"exact\"><Real start=\"0\"/>",
            ),
            "FMI2 2.2.7",
            "is not continuous",
        );
        let twice = good
            .replace(
                "</ModelVariables>",
                "  <ScalarVariable name=\"der(x).b\" valueReference=\"6\"><Real derivative=\"5\"/></ScalarVariable>\n  </ModelVariables>",
            )
            .replace("dependencies=\"1 5\"/>", "dependencies=\"1 5\"/><Unknown index=\"7\"/>")
            .replace("<Unknown index=\"6\"/></InitialUnknowns>", "<Unknown index=\"6\"/><Unknown index=\"7\"/></InitialUnknowns>");
        expect(&twice, "FMI2 2.2.7", "a state has one derivative");
        expect(&good.replace(" numberOfEventIndicators=\"1\"", ""), "FMI2 2.2.1", "numberOfEventIndicators");
    }

    #[test]
    fn a_correct_description_has_no_findings() {
        let r = run(GOOD);
        assert!(r.findings.is_empty(), "{}", r.text());
    }

    fn expect(xml: &str, rule: &str, needle: &str) {
        let r = run(xml);
        assert!(
            r.findings.iter().any(|f| f.rule == rule && (f.message.contains(needle) || f.location.contains(needle))),
            "expected [{rule}] `{needle}`:\n{}",
            r.text()
        );
    }

    #[test]
    fn alias_sets_have_one_start_value_and_one_settable_variable() {
        // x takes u[1]'s valueReference: two start values for one value.
        let two_starts = GOOD.replace(r#"name="x" valueReference="4""#, r#"name="x" valueReference="0""#);
        let r = run(&two_starts);
        let alias: Vec<_> = r.findings.iter().filter(|f| f.message.contains("alias")).collect();
        assert_eq!(alias.len(), 1, "{}", r.text());
        assert!(alias[0].location.contains("\"x\"") && alias[0].message.contains("start value"), "{}", r.text());
        // An input and a parameter sharing an Integer valueReference: both settable.
        let settable = GOOD.replace(
            r#"<ScalarVariable name="k" valueReference="2" causality="parameter" variability="fixed"><Integer start="3"/>"#,
            r#"<ScalarVariable name="k" valueReference="2" causality="parameter" variability="fixed"><Integer start="3"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="2" causality="input"><Integer/>"#,
        );
        let r = run(&settable);
        assert!(r.findings.iter().any(|f| f.message.contains("set by the environment")), "{}", r.text());
        // An alias without a start value of its own is fine; so is a shared
        // valueReference across base types (different values).
        let fine = GOOD.replace(r#"name="'q x'.b" valueReference="3""#, r#"name="'q x'.b" valueReference="4""#);
        let r = run(&fine);
        assert!(!r.findings.iter().any(|f| f.message.contains("alias")), "{}", r.text());
        let typed = GOOD.replace(r#"name="k" valueReference="2""#, r#"name="k" valueReference="0""#);
        let r = run(&typed);
        assert!(!r.findings.iter().any(|f| f.message.contains("alias")), "{}", r.text());
    }

    #[test]
    fn each_rule_fires() {
        expect(&GOOD.replace(r#"fmiVersion="2.0""#, r#"fmiVersion="3.0""#), "FMI2 2.2.1", "fmiVersion");
        expect(&GOOD.replace("<Real declaredType=\"Speed\"/>", "<Real declaredType=\"Nope\"/>"), "FMI2 2.2.3", "Nope");
        expect(&GOOD.replace("unit=\"rad/s\" displayUnit", "unit=\"m/s\" displayUnit"), "FMI2 2.2.2", "m/s");
        expect(&GOOD.replace("<Integer start=\"3\"/>", "<Integer/>"), "FMI2 2.2.7", "start value is required");
        expect(
            &GOOD.replace(
                "name=\"x\" valueReference=\"4\" initial=\"exact\"><Real start=\"0\"/>",
                "name=\"x\" valueReference=\"4\" initial=\"exact\"><Integer start=\"0\"/>",
            ),
            "FMI2 2.2.7",
            "cannot be continuous",
        );
        expect(&GOOD.replace("name=\"k\"", "name=\"2k\""), "FMI2 2.2.9", "2k");
        expect(&GOOD.replace("<Unknown index=\"4\"/>", ""), "FMI2 2.2.8", "'q x'.b");
        expect(
            &GOOD.replace("<Unknown index=\"4\"/>", "<Unknown index=\"4\"/><Unknown index=\"5\"/>"),
            "FMI2 2.2.8",
            "not initial unknowns",
        );
        expect(
            &GOOD.replace("<Unknown index=\"2\" dependencies", "<Unknown index=\"9\" dependencies"),
            "FMI2 2.2.8",
            "index 9",
        );
        expect(&GOOD.replace("dependencies=\"1\" ", ""), "FMI2 2.2.8", "without dependencies");
        expect(&GOOD.replace("<Outputs>", "<Oops/><Outputs>"), RULE_SCHEMA, "unknown element");
        expect(&GOOD.replace("<DefaultExperiment", "<DefaultExperiment foo=\"1\""), RULE_SCHEMA, "foo");
        expect(
            &GOOD
                .replace("<DefaultExperiment startTime=\"0\" stopTime=\"1\" stepSize=\"0.1\"/>", "")
                .replace("<TypeDefinitions>", "<DefaultExperiment/><TypeDefinitions>"),
            RULE_SCHEMA,
            "out of order",
        );
        expect(&GOOD.replace("</ModelVariables>", "</ModelVariables"), "FMI2 2.2", "well-formed");
        expect(&GOOD.replace("encoding=\"UTF-8\"", "encoding=\"ISO-8859-1\""), "FMI2 2.2", "must be UTF-8");
        expect(&GOOD.replace("<Real start=\"1\" unit", "<Real start=\"x1\" unit"), RULE_SCHEMA, "not a valid Real");
        expect(
            &GOOD.replace(
                "canHandleVariableCommunicationStepSize=\"true\"",
                "canHandleVariableCommunicationStepSize=\"yes\"",
            ),
            RULE_SCHEMA,
            "not a boolean",
        );
        expect(
            &GOOD.replace(
                "causality=\"input\"><Real start=\"1\"",
                "causality=\"input\" initial=\"exact\"><Real start=\"1\"",
            ),
            "FMI2 2.2.7",
            "initial must not be given",
        );
    }

    #[test]
    fn more_rules_fire_with_their_messages() {
        let r = run(&GOOD.replace("<Real declaredType=\"Speed\"/>", "<Real declaredType=\"Speed\" start=\"1.5\"/>"));
        let m = "start=\"1.5\" is not allowed (causality=\"output\", initial=\"calculated\" (default))";
        assert!(
            r.findings.iter().any(|f| f.message == m && f.location == "ScalarVariable \"y.a\" (line 9)"),
            "{}",
            r.text()
        );
        let r = run(&GOOD.replace("<Real start=\"0\"/>", "<Real start=\"0\" min=\"1\" max=\"0\"/>"));
        assert!(r.findings.iter().any(|f| f.message == "min = 1 > max = 0"), "{}", r.text());
        assert!(r.findings.iter().any(|f| f.message == "start = 0 is outside [min, max]"), "{}", r.text());
        let r = run(&GOOD.replace("causality=\"calculatedParameter\"", "causality=\"output\""));
        let m = "<Outputs> does not list the output(s) 'q x'.b (index 4)";
        assert!(r.findings.iter().any(|f| f.message == m && f.location == "ModelStructure/Outputs"), "{}", r.text());
        let r = run(&GOOD.replace("name=\"k\"", "name=\"u[1]\""));
        assert!(
            r.findings.iter().any(|f| f.message == "the name is not unique (first declared on line 8)"),
            "{}",
            r.text()
        );
        let r = run(&GOOD.replace(
            "<CoSimulation modelIdentifier=\"m\"",
            "<CoSimulation modelIdentifier=\"1m\" canSerializeFMUstate=\"true\"",
        ));
        assert!(
            r.findings.iter().any(|f| f.rule == "FMI2 2.1.8" && f.location == "<CoSimulation> (line 3)"),
            "{}",
            r.text()
        );
        assert!(
            r.findings.iter().any(|f| f.message.starts_with("modelIdentifier=\"1m\" is not a valid C identifier")),
            "{}",
            r.text()
        );
        let r = run(&GOOD.replace(
            "name=\"x\" valueReference=\"4\" initial=\"exact\"><Real start=\"0\"/>",
            "name=\"x\" valueReference=\"4\" initial=\"sometimes\"><Integer start=\"0\"/>",
        ));
        assert!(r.findings.iter().any(|f| f.message.contains("cannot be continuous")), "{}", r.text());
        let r = run(&GOOD.replace("<Integer start=\"3\"/>", "<Integer start=\"3\"/><Real/>"));
        assert!(r.findings.iter().any(|f| f.message.starts_with("must contain exactly one of")), "{}", r.text());
        let r = run(&GOOD.replace(
            "causality=\"parameter\" variability=\"fixed\"><Integer start=\"3\"/>",
            "causality=\"parameter\"><Integer start=\"3\"/><Real/>",
        ));
        assert!(
            r.findings.iter().any(|f| f.message.contains("with variability=\"continuous\" is not allowed")),
            "{}",
            r.text()
        );
        let r = run(&GOOD.replace("<Real/>", "<Real derivative=\"2\"/>"));
        let m = "the state derivative \"'q x'.b\" (index 4) is not listed";
        assert!(r.findings.iter().any(|f| f.message == m), "{}", r.text());
    }

    /// A defect the strict reader reports is one finding: no rule repeats
    /// it or reports what follows only from the value that could not be read.
    #[test]
    fn reader_defects_are_reported_once() {
        let enumeration = "<SimpleType name=\"Speed\"><Real unit=\"rad/s\"/></SimpleType><SimpleType name=\"E\"><Enumeration><Item name=\"a\" value=\"one\"/></Enumeration></SimpleType>";
        let cases = [
            GOOD.replace(
                "name=\"u[1]\" valueReference=\"0\" causality=\"input\"",
                "name=\"u[1]\" valueReference=\"0\" causality=\"inptu\"",
            ),
            GOOD.replace("<Real start=\"1\" unit", "<Real start=\"x1\" unit"),
            GOOD.replace("<Integer start=\"3\"/>", "<Integer start=\"3.5\"/>"),
            GOOD.replace("initial=\"exact\"><Real", "initial=\"sometimes\"><Real"),
            GOOD.replace("variability=\"fixed\"><Integer", "variability=\"steady\"><Integer"),
            GOOD.replace("dependenciesKind=\"dependent\"", "dependenciesKind=\"dependant\""),
            GOOD.replace("dependencies=\"1\"", "dependencies=\"one\""),
            GOOD.replace("variableNamingConvention=\"structured\"", "variableNamingConvention=\"tree\""),
            GOOD.replace("guid=\"{1}\"", "guid=\"{1}\" numberOfEventIndicators=\"-1\""),
            GOOD.replace("canHandleVariableCommunicationStepSize=\"true\"", "maxOutputDerivativeOrder=\"x\""),
            GOOD.replace("<Real/>", "<Real derivative=\"two\"/>"),
            GOOD.replace("<SimpleType name=\"Speed\"><Real unit=\"rad/s\"/></SimpleType>", enumeration),
            GOOD.replace("<Unknown index=\"2\" dependencies", "<Unknown index=\"second\" dependencies"),
            GOOD.replace("<Unknown index=\"4\"/>", "<Unknown/>"),
            GOOD.replace("guid=\"{1}\" ", ""),
            GOOD.replace("fmiVersion=\"2.0\" ", ""),
            GOOD.replace("<CoSimulation modelIdentifier=\"m\" ", "<CoSimulation "),
        ];
        for xml in &cases {
            let r = run(xml);
            assert_eq!(r.findings.len(), 1, "{}", r.text());
        }
    }

    #[test]
    fn start_values_are_shown_as_written() {
        let mut md = ModelDescription::default();
        md.model_variables.variables.push(ScalarVariable::default());
        let v = &mut md.model_variables.variables[0];
        v.real = Some(Box::default());
        for (x, text) in [(1.0, "1.0"), (1.5, "1.5"), (1e300, "1e300"), (f64::INFINITY, "INF"), (f64::NAN, "NaN")] {
            v.real.as_mut().unwrap().start = Some(x);
            assert_eq!(start_text(&v.ty()).as_deref(), Some(text));
        }
    }
}
