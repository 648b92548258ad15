//! `modelDescription.xml`, read strictly with quick-xml's event reader (not
//! serde, so unknown elements and attributes are seen), and checked against
//! the FMI 2.0 schema's element and attribute lists and the rules of
//! sections 2.2.1 to 2.2.9 and 4.3.1.
//!
//! [`parse`] never fails: what cannot be read becomes a finding and the
//! model description holds what could be read, so the later checks (and
//! the probes) work on as much as there is.

use super::report::Report;
use crate::fmu::variables::{allowed_initials, is_structured_name, start_required, Variable, Vr};
use crate::fmu::xml::is_initial_unknown;
use crate::fmu::{Causality, Initial, VarType, Variability};
use quick_xml::events::{BytesStart, Event};
use std::collections::{HashMap, HashSet};

/// The type element of a ScalarVariable or SimpleType.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BaseType {
    Real,
    Integer,
    Boolean,
    String,
    Enumeration,
}

impl BaseType {
    fn from_element(name: &str) -> Option<Self> {
        Some(match name {
            "Real" => BaseType::Real,
            "Integer" => BaseType::Integer,
            "Boolean" => BaseType::Boolean,
            "String" => BaseType::String,
            "Enumeration" => BaseType::Enumeration,
            _ => return None,
        })
    }

    pub fn name(self) -> &'static str {
        match self {
            BaseType::Real => "Real",
            BaseType::Integer => "Integer",
            BaseType::Boolean => "Boolean",
            BaseType::String => "String",
            BaseType::Enumeration => "Enumeration",
        }
    }
}

#[derive(Debug, Clone, Default)]
pub struct ScalarVar {
    pub name: String,
    pub line: usize,
    pub vr: Option<u32>,
    pub description: Option<String>,
    /// As written (None when absent); the defaults are applied by the accessors.
    pub causality_attr: Option<String>,
    pub variability_attr: Option<String>,
    pub initial_attr: Option<String>,
    pub ty: Option<BaseType>,
    pub declared_type: Option<String>,
    pub start: Option<String>,
    pub unit: Option<String>,
    pub display_unit: Option<String>,
    pub min: Option<String>,
    pub max: Option<String>,
    pub derivative: Option<String>,
}

impl ScalarVar {
    /// Causality with the default `local`; None if the text is not a causality.
    pub fn causality(&self) -> Option<Causality> {
        self.causality_attr.as_deref().map_or(Some(Causality::Local), Causality::from_xml)
    }

    /// Variability with the default `continuous`.
    pub fn variability(&self) -> Option<Variability> {
        self.variability_attr.as_deref().map_or(Some(Variability::Continuous), Variability::from_xml)
    }

    /// The effective initial: as written, or the table's default.
    pub fn initial(&self) -> Option<Initial> {
        match self.initial_attr.as_deref() {
            Some(s) => Initial::from_xml(s),
            None => allowed_initials(self.causality()?, self.variability()?)?.first().copied(),
        }
    }

    pub fn location(&self) -> String {
        format!("ScalarVariable \"{}\" (line {})", self.name, self.line)
    }
}

#[derive(Debug, Clone, Default)]
pub struct Unknown {
    pub index: Option<usize>,
    pub line: usize,
    pub dependencies: Option<String>,
    pub dependencies_kind: Option<String>,
}

#[derive(Debug, Clone, Default)]
pub struct Kind {
    pub model_identifier: Option<String>,
    pub line: usize,
    /// Every attribute as written.
    pub attrs: HashMap<String, String>,
}

impl Kind {
    /// A boolean capability flag (schema default false).
    pub fn flag(&self, name: &str) -> bool {
        matches!(self.attrs.get(name).map(String::as_str), Some("true" | "1"))
    }

    pub fn uint(&self, name: &str) -> u32 {
        self.attrs.get(name).and_then(|s| s.parse().ok()).unwrap_or(0)
    }
}

#[derive(Debug, Clone, Copy, Default)]
pub struct DefaultExperiment {
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    pub tolerance: Option<f64>,
    pub step_size: Option<f64>,
}

#[derive(Debug, Clone, Default)]
pub struct SimpleType {
    pub ty: Option<BaseType>,
    pub unit: Option<String>,
    pub items: Vec<(String, String)>,
}

/// What was read from `modelDescription.xml`.
#[derive(Debug, Clone, Default)]
pub struct ModelDescription {
    pub root_attrs: HashMap<String, String>,
    pub co_simulation: Option<Kind>,
    pub model_exchange: Option<Kind>,
    /// Unit name -> its display unit names.
    pub units: HashMap<String, Vec<String>>,
    pub types: HashMap<String, SimpleType>,
    pub log_categories: Vec<String>,
    pub default_experiment: Option<DefaultExperiment>,
    pub vars: Vec<ScalarVar>,
    pub has_model_structure: bool,
    pub outputs: Option<Vec<Unknown>>,
    pub derivatives: Option<Vec<Unknown>>,
    pub initial_unknowns: Option<Vec<Unknown>>,
    /// False when the document could not be read to its end.
    pub complete: bool,
}

impl ModelDescription {
    pub fn guid(&self) -> Option<&str> {
        self.root_attrs.get("guid").map(String::as_str)
    }

    pub fn structured(&self) -> bool {
        self.root_attrs.get("variableNamingConvention").map(String::as_str) == Some("structured")
    }

    /// The variable at a 1-based ModelStructure index.
    pub fn var_at(&self, index: usize) -> Option<&ScalarVar> {
        index.checked_sub(1).and_then(|i| self.vars.get(i))
    }
}

const RULE_SCHEMA: &str = "FMI2 2.2 (fmi2ModelDescription.xsd)";

/// The children the FMI 2.0 schema allows, by context. A context is the
/// element name, disambiguated where one name means two things.
fn child_context(parent: &str, name: &str) -> Option<&'static str> {
    Some(match (parent, name) {
        ("", "fmiModelDescription") => "fmiModelDescription",
        ("fmiModelDescription", "ModelExchange") => "ModelExchange",
        ("fmiModelDescription", "CoSimulation") => "CoSimulation",
        ("fmiModelDescription", "UnitDefinitions") => "UnitDefinitions",
        ("fmiModelDescription", "TypeDefinitions") => "TypeDefinitions",
        ("fmiModelDescription", "LogCategories") => "LogCategories",
        ("fmiModelDescription", "DefaultExperiment") => "DefaultExperiment",
        ("fmiModelDescription", "VendorAnnotations") => "VendorAnnotations",
        ("fmiModelDescription", "ModelVariables") => "ModelVariables",
        ("fmiModelDescription", "ModelStructure") => "ModelStructure",
        ("ModelExchange" | "CoSimulation", "SourceFiles") => "SourceFiles",
        ("SourceFiles", "File") => "File",
        ("UnitDefinitions", "Unit") => "Unit",
        ("Unit", "BaseUnit") => "BaseUnit",
        ("Unit", "DisplayUnit") => "DisplayUnit",
        ("TypeDefinitions", "SimpleType") => "SimpleType",
        ("SimpleType", "Real") => "TypeReal",
        ("SimpleType", "Integer") => "TypeInteger",
        ("SimpleType", "Boolean") => "TypeBoolean",
        ("SimpleType", "String") => "TypeString",
        ("SimpleType", "Enumeration") => "TypeEnumeration",
        ("TypeEnumeration", "Item") => "Item",
        ("LogCategories", "Category") => "Category",
        ("VendorAnnotations" | "Annotations", "Tool") => "Tool",
        ("ModelVariables", "ScalarVariable") => "ScalarVariable",
        ("ScalarVariable", "Real") => "VarReal",
        ("ScalarVariable", "Integer") => "VarInteger",
        ("ScalarVariable", "Boolean") => "VarBoolean",
        ("ScalarVariable", "String") => "VarString",
        ("ScalarVariable", "Enumeration") => "VarEnumeration",
        ("ScalarVariable", "Annotations") => "Annotations",
        ("ModelStructure", "Outputs") => "Outputs",
        ("ModelStructure", "Derivatives") => "Derivatives",
        ("ModelStructure", "InitialUnknowns") => "InitialUnknowns",
        ("Outputs" | "Derivatives" | "InitialUnknowns", "Unknown") => "Unknown",
        _ => return None,
    })
}

/// (required, optional) attributes of each context, from the FMI 2.0 XSDs.
fn attributes(context: &str) -> (&'static [&'static str], &'static [&'static str]) {
    const REAL_TYPE: &[&str] =
        &["quantity", "unit", "displayUnit", "relativeQuantity", "min", "max", "nominal", "unbounded"];
    match context {
        "fmiModelDescription" => (
            &["fmiVersion", "modelName", "guid"],
            &[
                "description",
                "author",
                "version",
                "copyright",
                "license",
                "generationTool",
                "generationDateAndTime",
                "variableNamingConvention",
                "numberOfEventIndicators",
            ],
        ),
        "ModelExchange" => (
            &["modelIdentifier"],
            &[
                "needsExecutionTool",
                "completedIntegratorStepNotNeeded",
                "canBeInstantiatedOnlyOncePerProcess",
                "canNotUseMemoryManagementFunctions",
                "canGetAndSetFMUstate",
                "canSerializeFMUstate",
                "providesDirectionalDerivative",
            ],
        ),
        "CoSimulation" => (
            &["modelIdentifier"],
            &[
                "needsExecutionTool",
                "canHandleVariableCommunicationStepSize",
                "canInterpolateInputs",
                "maxOutputDerivativeOrder",
                "canRunAsynchronuously",
                "canBeInstantiatedOnlyOncePerProcess",
                "canNotUseMemoryManagementFunctions",
                "canGetAndSetFMUstate",
                "canSerializeFMUstate",
                "providesDirectionalDerivative",
            ],
        ),
        "File" => (&["name"], &[]),
        "Unit" => (&["name"], &[]),
        "BaseUnit" => (&[], &["kg", "m", "s", "A", "K", "mol", "cd", "rad", "factor", "offset"]),
        "DisplayUnit" => (&["name"], &["factor", "offset"]),
        "SimpleType" => (&["name"], &["description"]),
        "TypeReal" => (&[], REAL_TYPE),
        "TypeInteger" => (&[], &["quantity", "min", "max"]),
        "TypeEnumeration" => (&[], &["quantity"]),
        "Item" => (&["name", "value"], &["description"]),
        "Category" => (&["name"], &["description"]),
        "DefaultExperiment" => (&[], &["startTime", "stopTime", "tolerance", "stepSize"]),
        "Tool" => (&["name"], &[]),
        "ScalarVariable" => (
            &["name", "valueReference"],
            &["description", "causality", "variability", "initial", "canHandleMultipleSetPerTimeInstant"],
        ),
        "VarReal" => (
            &[],
            &[
                "declaredType",
                "quantity",
                "unit",
                "displayUnit",
                "relativeQuantity",
                "min",
                "max",
                "nominal",
                "unbounded",
                "start",
                "derivative",
                "reinit",
            ],
        ),
        "VarInteger" => (&[], &["declaredType", "quantity", "min", "max", "start"]),
        "VarBoolean" | "VarString" => (&[], &["declaredType", "start"]),
        "VarEnumeration" => (&["declaredType"], &["quantity", "min", "max", "start"]),
        "Unknown" => (&["index"], &["dependencies", "dependenciesKind"]),
        _ => (&[], &[]),
    }
}

/// Attributes of xs:boolean type, whose text must be true/false/1/0.
fn is_boolean_attribute(context: &str, name: &str) -> bool {
    matches!(context, "ModelExchange" | "CoSimulation") && name != "modelIdentifier" && name != "maxOutputDerivativeOrder"
        || matches!((context, name), ("TypeReal" | "VarReal", "relativeQuantity" | "unbounded") | ("VarReal", "reinit"))
        || (context == "ScalarVariable" && name == "canHandleMultipleSetPerTimeInstant")
}

/// The order of the children of fmiModelDescription and ModelStructure
/// (xs:sequence, each at most once).
fn sequence(parent: &str) -> Option<&'static [&'static str]> {
    match parent {
        "fmiModelDescription" => Some(&[
            "ModelExchange",
            "CoSimulation",
            "UnitDefinitions",
            "TypeDefinitions",
            "LogCategories",
            "DefaultExperiment",
            "VendorAnnotations",
            "ModelVariables",
            "ModelStructure",
        ]),
        "ModelStructure" => Some(&["Outputs", "Derivatives", "InitialUnknowns"]),
        _ => None,
    }
}

/// Contexts that must have at least one child of this kind (minOccurs=1).
fn required_children(context: &str) -> &'static [&'static str] {
    match context {
        "fmiModelDescription" => &["ModelVariables", "ModelStructure"],
        "UnitDefinitions" => &["Unit"],
        "TypeDefinitions" => &["SimpleType"],
        "LogCategories" => &["Category"],
        "SourceFiles" => &["File"],
        "TypeEnumeration" => &["Item"],
        "Outputs" | "Derivatives" | "InitialUnknowns" => &["Unknown"],
        _ => &[],
    }
}

struct Open {
    context: &'static str,
    name: String,
    line: usize,
    /// Children seen, for the sequence and minOccurs checks.
    children: Vec<&'static str>,
    /// ScalarVariable / SimpleType: number of type elements.
    type_elements: usize,
}

/// Line numbers for byte offsets that mostly move forward (counting from
/// the start for each event would make parsing quadratic).
struct Lines<'t> {
    text: &'t str,
    pos: usize,
    line: usize,
}

impl Lines<'_> {
    fn at(&mut self, pos: usize) -> usize {
        let pos = pos.min(self.text.len());
        if pos < self.pos {
            self.pos = 0;
            self.line = 1;
        }
        self.line += self.text.as_bytes()[self.pos..pos].iter().filter(|&&b| b == b'\n').count();
        self.pos = pos;
        self.line
    }
}

/// Parser state besides the model description itself.
struct Parser<'r> {
    md: ModelDescription,
    stack: Vec<Open>,
    last_unit: Option<String>,
    last_type: Option<String>,
    report: &'r mut Report,
}

/// Read `modelDescription.xml` (bytes as stored in the archive).
pub fn parse(bytes: &[u8], report: &mut Report) -> ModelDescription {
    let text = match std::str::from_utf8(bytes) {
        Ok(t) => t,
        Err(e) => {
            report.error("FMI2 2.2", "modelDescription.xml", format!("not UTF-8 ({e}); the schema requires UTF-8"));
            return ModelDescription::default();
        }
    };
    let mut p = Parser { md: ModelDescription::default(), stack: Vec::new(), last_unit: None, last_type: None, report };
    let mut reader = quick_xml::Reader::from_str(text);
    // Inside a Tool annotation (or an unknown element) any content is allowed.
    let mut skip_depth = 0usize;
    let mut seen_root = false;
    let mut lines = Lines { text, pos: 0, line: 1 };
    loop {
        let before = reader.buffer_position() as usize;
        let event = match reader.read_event() {
            Ok(e) => e,
            Err(e) => {
                let line = lines.at(reader.error_position() as usize);
                p.report.error("FMI2 2.2", format!("modelDescription.xml line {line}"), format!("not well-formed XML: {e}"));
                return p.md;
            }
        };
        let rest = &text[before.min(text.len())..];
        let line = lines.at(before + (rest.len() - rest.trim_start().len()));
        if skip_depth > 0 {
            match event {
                Event::Start(_) => skip_depth += 1,
                Event::End(_) => {
                    skip_depth -= 1;
                    if skip_depth == 0 {
                        p.close();
                    }
                }
                Event::Eof => break,
                _ => {}
            }
            continue;
        }
        match event {
            Event::Start(ref e) | Event::Empty(ref e) => {
                let is_empty = matches!(event, Event::Empty(_));
                let name = AsRef::<str>::as_ref(&e.name()).to_string();
                let parent = p.stack.last().map_or("", |o| o.context);
                if parent.is_empty() && seen_root {
                    p.report.error("FMI2 2.2", format!("<{name}> (line {line})"), "a second root element");
                    return p.md;
                }
                seen_root = true;
                let Some(context) = child_context(parent, &name) else {
                    if parent.is_empty() {
                        p.report.error("FMI2 2.2.1", format!("<{name}> (line {line})"), "the root element must be <fmiModelDescription>");
                        return p.md;
                    }
                    p.report.error(RULE_SCHEMA, format!("<{name}> (line {line})"), format!("unknown element in <{parent}>"));
                    p.stack.push(Open { context: "Tool", name, line, children: vec![], type_elements: 0 });
                    if is_empty {
                        p.stack.pop();
                    } else {
                        skip_depth = 1;
                    }
                    continue;
                };
                if let Some(o) = p.stack.last_mut() {
                    o.children.push(context);
                    if matches!(context, "VarReal" | "VarInteger" | "VarBoolean" | "VarString" | "VarEnumeration")
                        || matches!(context, "TypeReal" | "TypeInteger" | "TypeBoolean" | "TypeString" | "TypeEnumeration")
                    {
                        o.type_elements += 1;
                    }
                }
                let attrs = read_attributes(e, context, &name, line, p.report);
                p.open(context, parent, &attrs, line);
                p.stack.push(Open { context, name, line, children: vec![], type_elements: 0 });
                if is_empty {
                    p.close();
                } else if context == "Tool" {
                    skip_depth = 1;
                }
            }
            Event::End(_) => p.close(),
            Event::Text(t) if !AsRef::<str>::as_ref(&t).chars().all(char::is_whitespace) => {
                let at = p.stack.last().map_or("document".to_string(), |o| format!("<{}>", o.name));
                p.report.error(RULE_SCHEMA, format!("{at} (line {line})"), "unexpected text content");
            }
            Event::CData(_) => p.report.error(RULE_SCHEMA, format!("line {line}"), "unexpected CDATA content"),
            Event::Decl(d) => {
                if let Some(Ok(enc)) = d.encoding() {
                    let enc = enc.to_string();
                    if !enc.eq_ignore_ascii_case("utf-8") {
                        p.report.error("FMI2 2.2", "modelDescription.xml", format!("encoding=\"{enc}\"; the model description must be UTF-8"));
                    }
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    if !p.stack.is_empty() {
        p.report.error("FMI2 2.2", "modelDescription.xml", "the document ends inside an element");
        return p.md;
    }
    if !seen_root {
        p.report.error("FMI2 2.2.1", "modelDescription.xml", "no fmiModelDescription element");
        return p.md;
    }
    p.md.complete = true;
    p.md
}

fn read_attributes(e: &BytesStart, context: &str, name: &str, line: usize, report: &mut Report) -> HashMap<String, String> {
    let (required, optional) = attributes(context);
    let mut map = HashMap::new();
    let at = format!("<{name}> (line {line})");
    for a in e.attributes().with_checks(true) {
        let a = match a {
            Ok(a) => a,
            Err(err) => {
                report.error("FMI2 2.2", at.clone(), format!("malformed attribute: {err}"));
                continue;
            }
        };
        let key = AsRef::<str>::as_ref(&a.key).to_string();
        let value = match a.normalized_value(quick_xml::XmlVersion::Implicit1_0) {
            Ok(v) => v.into_owned(),
            Err(err) => {
                report.error("FMI2 2.2", at.clone(), format!("attribute {key}: bad escape: {err}"));
                continue;
            }
        };
        // xmlns and xsi:* are XML machinery, not FMI attributes.
        let xml_machinery = key == "xmlns" || key.starts_with("xmlns:") || key.starts_with("xsi:");
        if context != "Tool" && !xml_machinery && !required.contains(&key.as_str()) && !optional.contains(&key.as_str()) {
            report.error(RULE_SCHEMA, at.clone(), format!("unknown attribute {key}=\"{value}\""));
        }
        if is_boolean_attribute(context, &key) && !matches!(value.as_str(), "true" | "false" | "1" | "0") {
            report.error(RULE_SCHEMA, at.clone(), format!("{key}=\"{value}\" is not a boolean"));
        }
        map.insert(key, value);
    }
    for r in required {
        if !map.contains_key(*r) {
            report.error(RULE_SCHEMA, at.clone(), format!("required attribute {r} is missing"));
        }
    }
    map
}

impl Parser<'_> {
    fn open(&mut self, context: &str, parent: &str, a: &HashMap<String, String>, line: usize) {
        let get = |k: &str| a.get(k).cloned();
        let md = &mut self.md;
        match context {
            "fmiModelDescription" => md.root_attrs = a.clone(),
            "CoSimulation" | "ModelExchange" => {
                let kind = Kind { model_identifier: get("modelIdentifier"), line, attrs: a.clone() };
                if context == "CoSimulation" {
                    md.co_simulation = Some(kind);
                } else {
                    md.model_exchange = Some(kind);
                }
            }
            "Unit" => {
                self.last_unit = get("name");
                if let Some(n) = get("name") {
                    if md.units.insert(n.clone(), Vec::new()).is_some() {
                        self.report.error("FMI2 2.2.2", format!("Unit \"{n}\" (line {line})"), "unit defined twice");
                    }
                }
            }
            "DisplayUnit" => {
                if let (Some(n), Some(unit)) = (get("name"), self.last_unit.clone()) {
                    md.units.entry(unit).or_default().push(n);
                }
            }
            "SimpleType" => {
                self.last_type = get("name");
                if let Some(n) = get("name") {
                    if md.types.insert(n.clone(), SimpleType::default()).is_some() {
                        self.report.error("FMI2 2.2.3", format!("SimpleType \"{n}\" (line {line})"), "type defined twice");
                    }
                }
            }
            "TypeReal" | "TypeInteger" | "TypeBoolean" | "TypeString" | "TypeEnumeration" => {
                if let Some(t) = self.last_type.as_ref().and_then(|n| md.types.get_mut(n)) {
                    t.ty = BaseType::from_element(&context[4..]);
                    t.unit = get("unit");
                }
            }
            "Item" => {
                if let Some(t) = self.last_type.as_ref().and_then(|n| md.types.get_mut(n)) {
                    t.items.push((get("name").unwrap_or_default(), get("value").unwrap_or_default()));
                }
            }
            "Category" => md.log_categories.push(get("name").unwrap_or_default()),
            "DefaultExperiment" => {
                let mut de = DefaultExperiment::default();
                for (key, slot) in [
                    ("startTime", &mut de.start_time),
                    ("stopTime", &mut de.stop_time),
                    ("tolerance", &mut de.tolerance),
                    ("stepSize", &mut de.step_size),
                ] {
                    if let Some(s) = a.get(key) {
                        match parse_double(s) {
                            Some(v) => *slot = Some(v),
                            None => self.report.error(
                                RULE_SCHEMA,
                                format!("DefaultExperiment (line {line})"),
                                format!("{key}=\"{s}\" is not a number"),
                            ),
                        }
                    }
                }
                md.default_experiment = Some(de);
            }
            "ScalarVariable" => {
                let name = get("name").unwrap_or_default();
                let vr = a.get("valueReference").and_then(|s| {
                    let v = s.parse::<u32>().ok();
                    if v.is_none() {
                        self.report.error(
                            RULE_SCHEMA,
                            format!("ScalarVariable \"{name}\" (line {line})"),
                            format!("valueReference=\"{s}\" is not an unsigned 32-bit integer"),
                        );
                    }
                    v
                });
                md.vars.push(ScalarVar {
                    name,
                    line,
                    vr,
                    description: get("description"),
                    causality_attr: get("causality"),
                    variability_attr: get("variability"),
                    initial_attr: get("initial"),
                    ..Default::default()
                });
            }
            "VarReal" | "VarInteger" | "VarBoolean" | "VarString" | "VarEnumeration" => {
                if let Some(v) = md.vars.last_mut() {
                    v.ty = BaseType::from_element(&context[3..]);
                    v.declared_type = get("declaredType");
                    v.start = get("start");
                    v.unit = get("unit");
                    v.display_unit = get("displayUnit");
                    v.min = get("min");
                    v.max = get("max");
                    v.derivative = get("derivative");
                }
            }
            "ModelStructure" => md.has_model_structure = true,
            "Outputs" => md.outputs = Some(Vec::new()),
            "Derivatives" => md.derivatives = Some(Vec::new()),
            "InitialUnknowns" => md.initial_unknowns = Some(Vec::new()),
            "Unknown" => {
                let index = a.get("index").and_then(|s| {
                    let v = s.parse::<usize>().ok();
                    if v.is_none() {
                        self.report.error(RULE_SCHEMA, format!("<{parent}>/Unknown (line {line})"), format!("index=\"{s}\" is not an unsigned integer"));
                    }
                    v
                });
                let u = Unknown { index, line, dependencies: get("dependencies"), dependencies_kind: get("dependenciesKind") };
                let list = match parent {
                    "Outputs" => &mut md.outputs,
                    "Derivatives" => &mut md.derivatives,
                    _ => &mut md.initial_unknowns,
                };
                list.get_or_insert_with(Vec::new).push(u);
            }
            _ => {}
        }
    }

    fn close(&mut self) {
        let Some(open) = self.stack.pop() else { return };
        let at = format!("<{}> (line {})", open.name, open.line);
        if let Some(order) = sequence(open.context) {
            let mut last: Option<usize> = None;
            let mut seen = HashSet::new();
            for c in &open.children {
                let Some(pos) = order.iter().position(|o| o == c) else { continue };
                if !seen.insert(*c) {
                    self.report.error(RULE_SCHEMA, at.clone(), format!("<{c}> appears more than once"));
                }
                if last.is_some_and(|l| pos < l) {
                    self.report.error(
                        RULE_SCHEMA,
                        at.clone(),
                        format!("<{c}> is out of order (the schema's order is {})", order.join(", ")),
                    );
                }
                last = Some(pos);
            }
        }
        for r in required_children(open.context) {
            if !open.children.contains(r) {
                let rule = match *r {
                    "ModelStructure" | "Unknown" => "FMI2 2.2.8",
                    "ModelVariables" => "FMI2 2.2.7",
                    "Item" => "FMI2 2.2.3",
                    _ => RULE_SCHEMA,
                };
                self.report.error(rule, at.clone(), format!("required element <{r}> is missing"));
            }
        }
        if matches!(open.context, "ScalarVariable" | "SimpleType") && open.type_elements != 1 {
            self.report.error(
                RULE_SCHEMA,
                at,
                format!("must contain exactly one of Real, Integer, Boolean, String, Enumeration (has {})", open.type_elements),
            );
        }
    }
}

fn parse_double(s: &str) -> Option<f64> {
    let t = s.trim();
    match t {
        "INF" => Some(f64::INFINITY),
        "-INF" => Some(f64::NEG_INFINITY),
        "NaN" => Some(f64::NAN),
        _ if t.eq_ignore_ascii_case("inf") || t.eq_ignore_ascii_case("nan") || t.eq_ignore_ascii_case("infinity") => None,
        _ => t.parse().ok(),
    }
}

/// The FMI 2.0 rules beyond the schema, on what [`parse`] read.
pub fn check(md: &ModelDescription, report: &mut Report) {
    check_root(md, report);
    check_kinds(md, report);
    check_default_experiment(md, report);
    check_types(md, report);
    check_variables(md, report);
    check_model_structure(md, report);
}

fn check_root(md: &ModelDescription, report: &mut Report) {
    let at = "fmiModelDescription";
    match md.root_attrs.get("fmiVersion").map(String::as_str) {
        Some("2.0") | None => {}
        Some(v) => report.error("FMI2 2.2.1", at, format!("fmiVersion=\"{v}\"; an FMI 2.0 model description has fmiVersion=\"2.0\"")),
    }
    if md.guid().is_some_and(|g| g.trim().is_empty()) {
        report.error("FMI2 2.2.1", at, "guid is empty");
    }
    if let Some(n) = md.root_attrs.get("variableNamingConvention") {
        if n != "flat" && n != "structured" {
            report.error("FMI2 2.2.1", at, format!("variableNamingConvention=\"{n}\" is neither flat nor structured"));
        }
    }
    if let Some(n) = md.root_attrs.get("numberOfEventIndicators") {
        if n.parse::<u32>().is_err() {
            report.error(RULE_SCHEMA, at, format!("numberOfEventIndicators=\"{n}\" is not an unsigned integer"));
        }
    }
    let mut seen = HashSet::new();
    for c in &md.log_categories {
        if !seen.insert(c) {
            report.error("FMI2 2.2.4", format!("LogCategories/Category \"{c}\""), "category defined twice");
        }
    }
}

fn is_c_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_') && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

fn check_kinds(md: &ModelDescription, report: &mut Report) {
    if md.co_simulation.is_none() && md.model_exchange.is_none() {
        report.error("FMI2 2.2.1", "fmiModelDescription", "neither <ModelExchange> nor <CoSimulation> is present");
    } else if md.co_simulation.is_none() {
        report.error("FMI2 4.3.1", "fmiModelDescription", "no <CoSimulation> element: this is not a co-simulation FMU");
    }
    for (name, kind) in [("CoSimulation", &md.co_simulation), ("ModelExchange", &md.model_exchange)] {
        let Some(k) = kind else { continue };
        let at = format!("<{name}> (line {})", k.line);
        if let Some(id) = &k.model_identifier {
            if !is_c_identifier(id) {
                report.error("FMI2 2.2.1", at.clone(), format!("modelIdentifier=\"{id}\" is not a valid C identifier (it prefixes the function names and names the binary)"));
            }
        }
        if k.flag("canSerializeFMUstate") && !k.flag("canGetAndSetFMUstate") {
            report.error("FMI2 2.1.8", at.clone(), "canSerializeFMUstate=\"true\" needs canGetAndSetFMUstate=\"true\" (a state must be got to be serialized)");
        }
        if let Some(s) = k.attrs.get("maxOutputDerivativeOrder") {
            if s.parse::<u32>().is_err() {
                report.error(RULE_SCHEMA, at, format!("maxOutputDerivativeOrder=\"{s}\" is not an unsigned integer"));
            }
        }
    }
}

fn check_default_experiment(md: &ModelDescription, report: &mut Report) {
    let Some(de) = md.default_experiment else { return };
    let at = "DefaultExperiment";
    let start = de.start_time.unwrap_or(0.0);
    if let Some(stop) = de.stop_time {
        if !(stop.is_finite() && stop > start) {
            report.error("FMI2 2.2.5", at, format!("stopTime = {stop} is not a finite time after startTime = {start}"));
        }
    }
    if let Some(h) = de.step_size {
        if !(h.is_finite() && h > 0.0) {
            report.error("FMI2 2.2.5", at, format!("stepSize = {h} is not positive"));
        }
    }
    if let Some(t) = de.tolerance {
        if !(t.is_finite() && t > 0.0) {
            report.error("FMI2 2.2.5", at, format!("tolerance = {t} is not positive"));
        }
    }
}

fn check_types(md: &ModelDescription, report: &mut Report) {
    let mut names: Vec<_> = md.types.keys().collect();
    names.sort();
    for name in names {
        let t = &md.types[name];
        let at = format!("SimpleType \"{name}\"");
        if let Some(u) = &t.unit {
            if !md.units.contains_key(u) {
                report.error("FMI2 2.2.2", at.clone(), format!("unit \"{u}\" is not defined in <UnitDefinitions>"));
            }
        }
        let mut item_names = HashSet::new();
        let mut item_values = HashSet::new();
        for (n, v) in &t.items {
            if !item_names.insert(n) {
                report.error("FMI2 2.2.3", at.clone(), format!("enumeration item \"{n}\" defined twice"));
            }
            if v.parse::<i32>().is_err() {
                report.error("FMI2 2.2.3", at.clone(), format!("enumeration item \"{n}\": value=\"{v}\" is not an integer"));
            } else if !item_values.insert(v) {
                report.error("FMI2 2.2.3", at.clone(), format!("enumeration value {v} used twice"));
            }
        }
    }
}

/// FMI 2.0 section 2.2.9, with `der(...)` and quoted names (Q-name) too:
/// each quoted part is replaced by a plain identifier and the result is
/// checked with the variable table's grammar.
pub fn is_structured(name: &str) -> bool {
    let name = match name.strip_prefix("der(").and_then(|r| r.strip_suffix(')')) {
        Some(inner) => match inner.rsplit_once(',') {
            Some((id, order)) if !order.is_empty() && order.trim().bytes().all(|b| b.is_ascii_digit()) => id,
            _ => inner,
        },
        None => name,
    };
    let mut plain = String::with_capacity(name.len());
    let mut chars = name.chars();
    while let Some(c) = chars.next() {
        if c != '\'' {
            plain.push(c);
            continue;
        }
        let mut len = 0;
        loop {
            match chars.next() {
                None => return false,
                Some('\'') => break,
                Some('\\') => match chars.next() {
                    Some('\'' | '"' | '?' | '\\' | 'a' | 'b' | 'f' | 'n' | 'r' | 't' | 'v') => len += 1,
                    _ => return false,
                },
                Some(q) if q.is_ascii_alphanumeric() || " _!#$%&()*+,-./:;<>=?@[]^{}|~".contains(q) => len += 1,
                Some(_) => return false,
            }
        }
        if len == 0 {
            return false;
        }
        plain.push('q');
    }
    is_structured_name(&plain)
}

fn parse_value(ty: BaseType, s: &str) -> bool {
    match ty {
        BaseType::Real => parse_double(s).is_some(),
        BaseType::Integer | BaseType::Enumeration => s.trim().parse::<i32>().is_ok(),
        BaseType::Boolean => matches!(s.trim(), "true" | "false" | "1" | "0"),
        BaseType::String => true,
    }
}

/// A table `Variable` carrying the parsed causality and initial, so the
/// rules of `fmu::xml` and `fmu::variables` are applied as they are to our
/// own tables. The value type does not enter those rules.
fn as_table_variable(v: &ScalarVar, c: Causality, var: Variability) -> Variable {
    Variable {
        name: v.name.clone(),
        vr: Vr(v.vr.unwrap_or(0)),
        ty: VarType::Real,
        causality: c,
        variability: var,
        initial: v.initial(),
        initial_explicit: v.initial_attr.is_some(),
        start: None,
        unit: None,
        description: String::new(),
        min: None,
        max: None,
    }
}

fn check_variables(md: &ModelDescription, report: &mut Report) {
    let mut names: HashMap<&str, usize> = HashMap::new();
    let structured = md.structured();
    for v in &md.vars {
        let at = v.location();
        if let Some(first) = names.insert(v.name.as_str(), v.line) {
            report.error("FMI2 2.2.7", at.clone(), format!("the name is not unique (first declared on line {first})"));
        }
        if v.name.is_empty() {
            report.error("FMI2 2.2.7", at.clone(), "empty name");
        } else if structured && !is_structured(&v.name) {
            report.error("FMI2 2.2.9", at.clone(), "the name does not follow the structured naming convention (variableNamingConvention=\"structured\")");
        } else if v.name.chars().any(|c| c.is_control()) {
            report.error("FMI2 2.2.9", at.clone(), "the name contains a control character");
        }
        let causality = v.causality();
        let variability = v.variability();
        if causality.is_none() {
            report.error(RULE_SCHEMA, at.clone(), format!("causality=\"{}\" is not an FMI 2.0 causality", v.causality_attr.as_deref().unwrap_or("")));
        }
        if variability.is_none() {
            report.error(RULE_SCHEMA, at.clone(), format!("variability=\"{}\" is not an FMI 2.0 variability", v.variability_attr.as_deref().unwrap_or("")));
        }
        if let Some(i) = &v.initial_attr {
            if Initial::from_xml(i).is_none() {
                report.error(RULE_SCHEMA, at.clone(), format!("initial=\"{i}\" is not exact, approx or calculated"));
            }
        }
        let Some(ty) = v.ty else { continue };
        if let (Some(c), Some(var)) = (causality, variability) {
            check_combination(v, c, var, ty, &at, report);
        }
        check_type_attributes(md, v, ty, &at, report);
    }
}

fn check_combination(v: &ScalarVar, c: Causality, var: Variability, ty: BaseType, at: &str, report: &mut Report) {
    if var == Variability::Continuous && ty != BaseType::Real {
        let how = if v.variability_attr.is_none() { " (the default when variability is not given)" } else { "" };
        report.error("FMI2 2.2.7", at, format!("a {} variable cannot be continuous{how}; only Real variables can", ty.name()));
    }
    let Some(allowed) = allowed_initials(c, var) else {
        report.error(
            "FMI2 2.2.7",
            at,
            format!("causality=\"{}\" with variability=\"{}\" is not allowed (table of section 2.2.7)", c.xml_name(), var.xml_name()),
        );
        return;
    };
    let initial = match v.initial_attr.as_deref().map(Initial::from_xml) {
        Some(Some(i)) => {
            if !allowed.contains(&i) {
                let legal = if allowed.is_empty() {
                    "initial must not be given".to_string()
                } else {
                    format!("allowed: {}", allowed.iter().map(|a| a.xml_name()).collect::<Vec<_>>().join(", "))
                };
                report.error(
                    "FMI2 2.2.7",
                    at,
                    format!("initial=\"{}\" is not allowed for causality=\"{}\", variability=\"{}\" ({legal})", i.xml_name(), c.xml_name(), var.xml_name()),
                );
                return;
            }
            Some(i)
        }
        Some(None) => return,
        None => allowed.first().copied(),
    };
    let required = start_required(c, initial);
    let how = initial.map_or(format!("causality=\"{}\"", c.xml_name()), |i| {
        format!("causality=\"{}\", initial=\"{}\"{}", c.xml_name(), i.xml_name(), if v.initial_attr.is_none() { " (default)" } else { "" })
    });
    match (required, &v.start) {
        (true, None) => report.error("FMI2 2.2.7", at, format!("a start value is required ({how})")),
        (false, Some(s)) => report.error("FMI2 2.2.7", at, format!("start=\"{s}\" is not allowed ({how})")),
        _ => {}
    }
}

fn check_type_attributes(md: &ModelDescription, v: &ScalarVar, ty: BaseType, at: &str, report: &mut Report) {
    let mut unit = v.unit.clone();
    if let Some(dt) = &v.declared_type {
        match md.types.get(dt) {
            None => report.error("FMI2 2.2.3", at, format!("declaredType=\"{dt}\" is not defined in <TypeDefinitions>")),
            Some(t) => {
                if t.ty.is_some_and(|tt| tt != ty) {
                    report.error(
                        "FMI2 2.2.3",
                        at,
                        format!("declaredType=\"{dt}\" is a {} type, the variable is {}", t.ty.map_or("?", BaseType::name), ty.name()),
                    );
                }
                if unit.is_none() {
                    unit = t.unit.clone();
                }
            }
        }
    }
    if let Some(u) = &v.unit {
        if !md.units.contains_key(u) {
            report.error("FMI2 2.2.2", at, format!("unit=\"{u}\" is not defined in <UnitDefinitions>"));
        }
    }
    if let Some(d) = &v.display_unit {
        match &unit {
            Some(u) if md.units.get(u).is_some_and(|ds| ds.contains(d)) => {}
            Some(u) => report.error("FMI2 2.2.2", at, format!("displayUnit=\"{d}\" is not a DisplayUnit of unit \"{u}\"")),
            None => report.error("FMI2 2.2.2", at, format!("displayUnit=\"{d}\" without a unit")),
        }
    }
    for (what, s) in [("start", &v.start), ("min", &v.min), ("max", &v.max)] {
        if let Some(s) = s {
            if !parse_value(ty, s) {
                report.error(RULE_SCHEMA, at, format!("{what}=\"{s}\" is not a valid {} value", ty.name()));
            }
        }
    }
    if matches!(ty, BaseType::Real | BaseType::Integer | BaseType::Enumeration) {
        let num = |s: &Option<String>| s.as_deref().and_then(parse_double);
        let (lo, hi, start) = (num(&v.min), num(&v.max), num(&v.start));
        if let (Some(lo), Some(hi)) = (lo, hi) {
            if lo > hi {
                report.error("FMI2 2.2.7", at, format!("min = {lo} > max = {hi}"));
            }
        }
        if let Some(s) = start {
            if lo.is_some_and(|lo| s < lo) || hi.is_some_and(|hi| s > hi) {
                report.error("FMI2 2.2.7", at, format!("start = {s} is outside [min, max]"));
            }
        }
    }
    if let Some(d) = &v.derivative {
        match d.parse::<usize>().ok().and_then(|i| md.var_at(i).map(|s| (i, s))) {
            None => report.error("FMI2 2.2.7", at, format!("derivative=\"{d}\" is not the index of a ScalarVariable (1..{})", md.vars.len())),
            Some((_, state)) if state.ty != Some(BaseType::Real) => {
                report.error("FMI2 2.2.7", at, format!("derivative=\"{d}\" points at \"{}\", which is not Real", state.name))
            }
            _ => {}
        }
    }
}

/// Indices of a ModelStructure list: range and duplicates; returns the valid ones.
fn list_indices(md: &ModelDescription, list: &[Unknown], name: &str, report: &mut Report) -> Vec<usize> {
    let mut seen = HashSet::new();
    let mut out = Vec::new();
    let mut previous = 0;
    for u in list {
        let at = format!("ModelStructure/{name}/Unknown (line {})", u.line);
        let Some(i) = u.index else { continue };
        if md.var_at(i).is_none() {
            report.error("FMI2 2.2.8", at, format!("index {i} is not a ScalarVariable index (1..{})", md.vars.len()));
            continue;
        }
        if !seen.insert(i) {
            report.error("FMI2 2.2.8", at, format!("index {i} (\"{}\") is listed twice", md.vars[i - 1].name));
            continue;
        }
        if i < previous {
            report.warning("FMI2 2.2.8", at.clone(), format!("index {i} is out of order (the lists are ordered by ScalarVariable index)"));
        }
        previous = i;
        check_dependencies(md, u, &at, report);
        out.push(i);
    }
    out
}

fn check_dependencies(md: &ModelDescription, u: &Unknown, at: &str, report: &mut Report) {
    let deps: Option<Vec<&str>> = u.dependencies.as_deref().map(|d| d.split_whitespace().collect());
    let kinds: Option<Vec<&str>> = u.dependencies_kind.as_deref().map(|d| d.split_whitespace().collect());
    if let Some(deps) = &deps {
        for d in deps {
            if d.parse::<usize>().ok().and_then(|i| md.var_at(i)).is_none() {
                report.error("FMI2 2.2.8", at, format!("dependency {d} is not a ScalarVariable index (1..{})", md.vars.len()));
            }
        }
    }
    match (&deps, &kinds) {
        (None, Some(_)) => report.error("FMI2 2.2.8", at, "dependenciesKind without dependencies"),
        (Some(d), Some(k)) if d.len() != k.len() => {
            report.error("FMI2 2.2.8", at, format!("{} dependencies but {} dependenciesKind", d.len(), k.len()))
        }
        _ => {}
    }
    for k in kinds.iter().flatten() {
        if !matches!(*k, "dependent" | "constant" | "fixed" | "tunable" | "discrete") {
            report.error("FMI2 2.2.8", at, format!("dependenciesKind \"{k}\" is not dependent, constant, fixed, tunable or discrete"));
        }
    }
}

fn names(md: &ModelDescription, idx: &[usize]) -> String {
    let mut v: Vec<String> = idx.iter().map(|&i| format!("{} (index {i})", md.vars[i - 1].name)).collect();
    if v.len() > 8 {
        let n = v.len() - 8;
        v.truncate(8);
        v.push(format!("and {n} more"));
    }
    v.join(", ")
}

fn check_model_structure(md: &ModelDescription, report: &mut Report) {
    if !md.has_model_structure {
        // Reported as a missing required element by the parser.
        return;
    }
    let causality = |i: usize| md.var_at(i).and_then(ScalarVar::causality);
    // Outputs: exactly the variables with causality output.
    let expected: Vec<usize> = (1..=md.vars.len()).filter(|&i| causality(i) == Some(Causality::Output)).collect();
    let listed = list_indices(md, md.outputs.as_deref().unwrap_or(&[]), "Outputs", report);
    for &i in &listed {
        if causality(i) != Some(Causality::Output) {
            report.error(
                "FMI2 2.2.8",
                "ModelStructure/Outputs",
                format!("index {i} points at \"{}\", whose causality is {}, not output", md.vars[i - 1].name, md.vars[i - 1].causality_attr.as_deref().unwrap_or("local (default)")),
            );
        }
    }
    let missing: Vec<usize> = expected.iter().copied().filter(|i| !listed.contains(i)).collect();
    if !missing.is_empty() {
        let what = if md.outputs.is_none() { "<Outputs> is missing; it must list" } else { "<Outputs> does not list" };
        report.error("FMI2 2.2.8", "ModelStructure/Outputs", format!("{what} the output(s) {}", names(md, &missing)));
    }
    // Derivatives: each a Real with the derivative attribute.
    let derivatives = list_indices(md, md.derivatives.as_deref().unwrap_or(&[]), "Derivatives", report);
    for &i in &derivatives {
        let v = &md.vars[i - 1];
        if v.ty != Some(BaseType::Real) || v.derivative.is_none() {
            report.error("FMI2 2.2.8", "ModelStructure/Derivatives", format!("index {i} points at \"{}\", which is not a Real with a derivative attribute", v.name));
        }
    }
    for (k, v) in md.vars.iter().enumerate() {
        if v.derivative.is_some() && !derivatives.contains(&(k + 1)) {
            report.error("FMI2 2.2.8", "ModelStructure/Derivatives", format!("the state derivative \"{}\" (index {}) is not listed", v.name, k + 1));
        }
    }
    // InitialUnknowns: outputs with initial approx/calculated, calculated
    // parameters, and states and derivatives with initial approx/calculated.
    let mut required: Vec<usize> = Vec::new();
    for (k, v) in md.vars.iter().enumerate() {
        if let (Some(c), Some(var)) = (v.causality(), v.variability()) {
            if allowed_initials(c, var).is_some() && is_initial_unknown(&as_table_variable(v, c, var)) {
                required.push(k + 1);
            }
        }
    }
    for &d in &derivatives {
        let der = &md.vars[d - 1];
        let state = der.derivative.as_deref().and_then(|s| s.parse::<usize>().ok()).filter(|&s| md.var_at(s).is_some());
        for i in [Some(d), state].into_iter().flatten() {
            if matches!(md.vars[i - 1].initial(), Some(Initial::Approx | Initial::Calculated)) && !required.contains(&i) {
                required.push(i);
            }
        }
    }
    required.sort_unstable();
    let listed = list_indices(md, md.initial_unknowns.as_deref().unwrap_or(&[]), "InitialUnknowns", report);
    let missing: Vec<usize> = required.iter().copied().filter(|i| !listed.contains(i)).collect();
    let extra: Vec<usize> = listed.iter().copied().filter(|i| !required.contains(i)).collect();
    if !missing.is_empty() {
        let what = if md.initial_unknowns.is_none() { "<InitialUnknowns> is missing; it must list" } else { "<InitialUnknowns> does not list" };
        report.error("FMI2 2.2.8", "ModelStructure/InitialUnknowns", format!("{what} {}", names(md, &missing)));
    }
    if !extra.is_empty() {
        report.error(
            "FMI2 2.2.8",
            "ModelStructure/InitialUnknowns",
            format!("lists {}, which are not initial unknowns (only outputs and states with initial approx or calculated, and calculated parameters)", names(md, &extra)),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(xml: &str) -> Report {
        let mut r = Report::new("t");
        let md = parse(xml.as_bytes(), &mut r);
        check(&md, &mut r);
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
    fn each_rule_fires() {
        expect(&GOOD.replace(r#"fmiVersion="2.0""#, r#"fmiVersion="3.0""#), "FMI2 2.2.1", "fmiVersion");
        expect(&GOOD.replace("<Real declaredType=\"Speed\"/>", "<Real declaredType=\"Nope\"/>"), "FMI2 2.2.3", "Nope");
        expect(&GOOD.replace("unit=\"rad/s\" displayUnit", "unit=\"m/s\" displayUnit"), "FMI2 2.2.2", "m/s");
        expect(&GOOD.replace("<Integer start=\"3\"/>", "<Integer/>"), "FMI2 2.2.7", "start value is required");
        expect(&GOOD.replace("name=\"x\" valueReference=\"4\" initial=\"exact\"><Real start=\"0\"/>", "name=\"x\" valueReference=\"4\" initial=\"exact\"><Integer start=\"0\"/>"), "FMI2 2.2.7", "cannot be continuous");
        expect(&GOOD.replace("name=\"k\"", "name=\"2k\""), "FMI2 2.2.9", "2k");
        expect(&GOOD.replace("<Unknown index=\"4\"/>", ""), "FMI2 2.2.8", "'q x'.b");
        expect(&GOOD.replace("<Unknown index=\"4\"/>", "<Unknown index=\"4\"/><Unknown index=\"5\"/>"), "FMI2 2.2.8", "not initial unknowns");
        expect(&GOOD.replace("<Unknown index=\"2\" dependencies", "<Unknown index=\"9\" dependencies"), "FMI2 2.2.8", "index 9");
        expect(&GOOD.replace("dependencies=\"1\" ", ""), "FMI2 2.2.8", "without dependencies");
        expect(&GOOD.replace("<Outputs>", "<Oops/><Outputs>"), RULE_SCHEMA, "unknown element");
        expect(&GOOD.replace("<DefaultExperiment", "<DefaultExperiment foo=\"1\""), RULE_SCHEMA, "foo");
        expect(&GOOD.replace("<DefaultExperiment startTime=\"0\" stopTime=\"1\" stepSize=\"0.1\"/>", "").replace("<TypeDefinitions>", "<DefaultExperiment/><TypeDefinitions>"), RULE_SCHEMA, "out of order");
        expect(&GOOD.replace("</ModelVariables>", "</ModelVariables"), "FMI2 2.2", "well-formed");
        expect(&GOOD.replace("encoding=\"UTF-8\"", "encoding=\"ISO-8859-1\""), "FMI2 2.2", "must be UTF-8");
        expect(&GOOD.replace("<Real start=\"1\" unit", "<Real start=\"x1\" unit"), RULE_SCHEMA, "not a valid Real");
        expect(&GOOD.replace("canHandleVariableCommunicationStepSize=\"true\"", "canHandleVariableCommunicationStepSize=\"yes\""), RULE_SCHEMA, "not a boolean");
        expect(&GOOD.replace("causality=\"input\"><Real start=\"1\"", "causality=\"input\" initial=\"exact\"><Real start=\"1\""), "FMI2 2.2.7", "initial must not be given");
    }

    #[test]
    fn structured_names_with_quotes_and_der() {
        for ok in ["der(x)", "der(a.b[1],2)", "'a b'.c", "'x\\'y'", "a[1,2].'+'"] {
            assert!(is_structured(ok), "{ok}");
        }
        for bad in ["der(1x)", "''", "'abc", "a.'\u{7}'", "a b"] {
            assert!(!is_structured(bad), "{bad}");
        }
    }
}
