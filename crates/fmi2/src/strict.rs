//! `modelDescription.xml` read strictly into the one [`ModelDescription`]
//! type: quick-xml's event reader (not serde, so unknown elements and
//! attributes are seen), every element, attribute and attribute value
//! checked against the FMI 2.0 schema (`fmi2ModelDescription.xsd`), and
//! the line of every element kept in a [`SourceMap`].
//!
//! [`read`] never fails: what cannot be read becomes a finding, and the
//! model description holds what could be read. An attribute that was
//! present but unreadable is left at `None` (or 0) and named in the
//! source map, so rules that would only repeat the defect skip it: one
//! defect, one finding.

use crate::finding::{Finding, Findings};
use crate::md::*;
use crate::variables::{parse_bool, parse_double, BaseType, Causality, Initial, Variability};
use quick_xml::events::{BytesDecl, BytesStart, Event};
use std::collections::{HashMap, HashSet};
use std::ops::ControlFlow;

/// The rule for departures from the schema itself.
pub const RULE_SCHEMA: &str = "FMI2 2.2 (fmi2ModelDescription.xsd)";

/// Where each part of the document is, and what could not be read.
#[derive(Debug, Clone, Default)]
pub struct SourceMap {
    pub model_exchange_line: usize,
    pub co_simulation_line: usize,
    /// One entry per ScalarVariable, in order.
    variables: Vec<Source>,
    pub outputs: Vec<Source>,
    pub derivatives: Vec<Source>,
    pub initial_unknowns: Vec<Source>,
    /// `<ModelStructure>` was present.
    pub has_model_structure: bool,
    /// The document was read to its end (well-formed, one root).
    pub complete: bool,
}

/// The line of one element, and its attributes that were present but could
/// not be read (already reported).
#[derive(Debug, Clone, Default)]
pub struct Source {
    pub line: usize,
    pub unreadable: Vec<&'static str>,
}

impl Source {
    pub fn readable(&self, attribute: &str) -> bool {
        !self.unreadable.contains(&attribute)
    }
}

impl SourceMap {
    /// "ScalarVariable \"x\" (line 12)" for the variable at a 0-based position.
    pub fn variable_location(&self, md: &ModelDescription, k: usize) -> String {
        let name = md.variables().get(k).map_or("", |v| v.name.as_str());
        format!("ScalarVariable \"{name}\" (line {})", self.variables.get(k).map_or(0, |s| s.line))
    }

    pub fn variable(&self, k: usize) -> &Source {
        static NONE: Source = Source { line: 0, unreadable: Vec::new() };
        self.variables.get(k).unwrap_or(&NONE)
    }
}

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
    matches!(context, "ModelExchange" | "CoSimulation")
        && name != "modelIdentifier"
        && name != "maxOutputDerivativeOrder"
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
/// the start for each event would make reading quadratic).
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

/// The attributes of one element as written, with the reporting context.
struct Attrs<'a> {
    map: HashMap<String, String>,
    at: String,
    findings: &'a mut Vec<Finding>,
    unreadable: Vec<&'static str>,
}

impl Attrs<'_> {
    fn text(&self, key: &str) -> Option<String> {
        self.map.get(key).cloned()
    }

    /// A typed attribute: `None` when absent; when present but unreadable,
    /// `None`, a finding, and the key noted as unreadable.
    fn parsed<T>(&mut self, key: &'static str, parse: impl Fn(&str) -> Option<T>, what: &str, rule: &str) -> Option<T> {
        let s = self.map.get(key)?;
        match parse(s) {
            Some(v) => Some(v),
            None => {
                let message = format!("{key}=\"{s}\" {what}");
                self.findings.error(rule, self.at.clone(), message);
                self.unreadable.push(key);
                None
            }
        }
    }

    fn boolean(&mut self, key: &'static str) -> Option<bool> {
        // The text was checked (and reported) with the other boolean attributes.
        let v = self.map.get(key).and_then(|s| parse_bool(s));
        if self.map.contains_key(key) && v.is_none() {
            self.unreadable.push(key);
        }
        v
    }

    fn real(&mut self, key: &'static str, what: &str) -> Option<f64> {
        self.parsed(key, parse_double, what, RULE_SCHEMA)
    }

    fn int(&mut self, key: &'static str, what: &str) -> Option<i32> {
        self.parsed(key, |s| s.trim().parse().ok(), what, RULE_SCHEMA)
    }

    fn uint(&mut self, key: &'static str, what: &str) -> Option<u32> {
        self.parsed(key, |s| s.trim().parse().ok(), what, RULE_SCHEMA)
    }
}

/// The model description read so far, and where its parts are.
#[derive(Default)]
struct Document {
    md: ModelDescription,
    map: SourceMap,
    units_seen: HashSet<String>,
    types_seen: HashSet<String>,
}

/// The reader: the document, the elements open around the current event,
/// and where findings go.
struct Reader<'r> {
    doc: Document,
    stack: Vec<Open>,
    /// Inside a Tool annotation (or an unknown element) any content is
    /// allowed: the depth of the elements skipped, 0 outside.
    skip_depth: usize,
    seen_root: bool,
    findings: &'r mut Vec<Finding>,
}

/// Whether reading goes on after an event (`Break`: a defect after which
/// nothing more can be read).
type Flow = ControlFlow<()>;

/// Read `modelDescription.xml` (the bytes as stored in the archive),
/// reporting into `findings`.
pub fn read(bytes: &[u8], findings: &mut Vec<Finding>) -> (ModelDescription, SourceMap) {
    let text = match std::str::from_utf8(bytes) {
        Ok(t) => t,
        Err(e) => {
            findings.error("FMI2 2.2", "modelDescription.xml", format!("not UTF-8 ({e}); the schema requires UTF-8"));
            return (ModelDescription::default(), SourceMap::default());
        }
    };
    let mut reader = Reader { doc: Document::default(), stack: Vec::new(), skip_depth: 0, seen_root: false, findings };
    reader.read_document(text);
    (reader.doc.md, reader.doc.map)
}

impl Reader<'_> {
    /// Every event of the document, then the checks of its end.
    fn read_document(&mut self, text: &str) {
        let mut xml = quick_xml::Reader::from_str(text);
        let mut lines = Lines { text, pos: 0, line: 1 };
        loop {
            let before = xml.buffer_position() as usize;
            let event = match xml.read_event() {
                Ok(e) => e,
                Err(e) => {
                    let line = lines.at(xml.error_position() as usize);
                    let at = format!("modelDescription.xml line {line}");
                    self.findings.error("FMI2 2.2", at, format!("not well-formed XML: {e}"));
                    return;
                }
            };
            // The event's line is that of its markup, after the whitespace before it.
            let rest = &text[before.min(text.len())..];
            let line = lines.at(before + (rest.len() - rest.trim_start().len()));
            if matches!(event, Event::Eof) {
                break;
            }
            if self.skip_depth > 0 {
                self.skip(&event);
            } else if self.event(event, line).is_break() {
                return;
            }
        }
        self.end_of_document();
    }

    /// Inside skipped content only the nesting counts.
    fn skip(&mut self, event: &Event) {
        match event {
            Event::Start(_) => self.skip_depth += 1,
            Event::End(_) => {
                self.skip_depth -= 1;
                if self.skip_depth == 0 {
                    self.close();
                }
            }
            _ => {}
        }
    }

    fn event(&mut self, event: Event, line: usize) -> Flow {
        match event {
            Event::Start(ref e) => return self.element(e, false, line),
            Event::Empty(ref e) => return self.element(e, true, line),
            Event::End(_) => self.close(),
            Event::Text(t) if !AsRef::<str>::as_ref(&t).chars().all(char::is_whitespace) => {
                let at = self.stack.last().map_or("document".to_string(), |o| format!("<{}>", o.name));
                self.findings.error(RULE_SCHEMA, format!("{at} (line {line})"), "unexpected text content");
            }
            Event::CData(_) => self.findings.error(RULE_SCHEMA, format!("line {line}"), "unexpected CDATA content"),
            Event::Decl(d) => self.declaration(&d),
            _ => {}
        }
        Flow::Continue(())
    }

    /// The XML declaration: if it names an encoding, that must be UTF-8.
    fn declaration(&mut self, decl: &BytesDecl) {
        if let Some(Ok(enc)) = decl.encoding() {
            let enc = enc.to_string();
            if !enc.eq_ignore_ascii_case("utf-8") {
                let message = format!("encoding=\"{enc}\"; the model description must be UTF-8");
                self.findings.error("FMI2 2.2", "modelDescription.xml", message);
            }
        }
    }

    /// A start (or empty) element: allowed here?, its attributes read into
    /// the document, then opened (or closed at once when empty).
    fn element(&mut self, e: &BytesStart, is_empty: bool, line: usize) -> Flow {
        let name = AsRef::<str>::as_ref(&e.name()).to_string();
        let parent = self.stack.last().map_or("", |o| o.context);
        if parent.is_empty() && self.seen_root {
            self.findings.error("FMI2 2.2", format!("<{name}> (line {line})"), "a second root element");
            return Flow::Break(());
        }
        self.seen_root = true;
        let Some(context) = child_context(parent, &name) else {
            return self.unknown_element(name, parent, is_empty, line);
        };
        self.note_child(context);
        let attributes = read_attributes(e, context, &name, line, self.findings);
        self.open(context, parent, attributes, &name, line);
        self.stack.push(Open { context, name, line, children: vec![], type_elements: 0 });
        if is_empty {
            self.close();
        } else if context == "Tool" {
            self.skip_depth = 1;
        }
        Flow::Continue(())
    }

    /// An element the schema does not allow here: one finding, its content
    /// skipped. A wrong root ends the reading.
    fn unknown_element(&mut self, name: String, parent: &str, is_empty: bool, line: usize) -> Flow {
        let at = format!("<{name}> (line {line})");
        if parent.is_empty() {
            self.findings.error("FMI2 2.2.1", at, "the root element must be <fmiModelDescription>");
            return Flow::Break(());
        }
        self.findings.error(RULE_SCHEMA, at, format!("unknown element in <{parent}>"));
        self.stack.push(Open { context: "Tool", name, line, children: vec![], type_elements: 0 });
        if is_empty {
            self.stack.pop();
        } else {
            self.skip_depth = 1;
        }
        Flow::Continue(())
    }

    /// The child in its parent's list, for the checks when the parent closes.
    fn note_child(&mut self, context: &'static str) {
        if let Some(o) = self.stack.last_mut() {
            o.children.push(context);
            if is_type_element(context) {
                o.type_elements += 1;
            }
        }
    }

    /// An element's attributes into the document, findings located where
    /// the element belongs.
    fn open(&mut self, context: &str, parent: &str, map: HashMap<String, String>, name: &str, line: usize) {
        let at = self.doc.location(context, parent, &map, name, line);
        let mut a = Attrs { map, at, findings: self.findings, unreadable: Vec::new() };
        self.doc.element(context, parent, line, &mut a);
    }

    /// The checks of an element's children, when it closes.
    fn close(&mut self) {
        let Some(open) = self.stack.pop() else { return };
        let at = format!("<{}> (line {})", open.name, open.line);
        self.check_sequence(&open, &at);
        self.check_required_children(&open, &at);
        self.check_type_elements(&open, at);
    }

    /// xs:sequence: each child at most once, in the schema's order.
    fn check_sequence(&mut self, open: &Open, at: &str) {
        let Some(order) = sequence(open.context) else { return };
        let mut last: Option<usize> = None;
        let mut seen = HashSet::new();
        for c in &open.children {
            let Some(pos) = order.iter().position(|o| o == c) else { continue };
            if !seen.insert(*c) {
                self.findings.error(RULE_SCHEMA, at, format!("<{c}> appears more than once"));
            }
            if last.is_some_and(|l| pos < l) {
                let message = format!("<{c}> is out of order (the schema's order is {})", order.join(", "));
                self.findings.error(RULE_SCHEMA, at, message);
            }
            last = Some(pos);
        }
    }

    /// minOccurs=1 children, each under the rule of the section that needs it.
    fn check_required_children(&mut self, open: &Open, at: &str) {
        for r in required_children(open.context) {
            if !open.children.contains(r) {
                let rule = match *r {
                    "ModelStructure" | "Unknown" => "FMI2 2.2.8",
                    "ModelVariables" => "FMI2 2.2.7",
                    "Item" => "FMI2 2.2.3",
                    _ => RULE_SCHEMA,
                };
                self.findings.error(rule, at, format!("required element <{r}> is missing"));
            }
        }
    }

    /// ScalarVariable and SimpleType hold exactly one type element; a
    /// variable without one has an unreadable type.
    fn check_type_elements(&mut self, open: &Open, at: String) {
        if !matches!(open.context, "ScalarVariable" | "SimpleType") || open.type_elements == 1 {
            return;
        }
        let message = format!(
            "must contain exactly one of Real, Integer, Boolean, String, Enumeration (has {})",
            open.type_elements
        );
        self.findings.error(RULE_SCHEMA, at, message);
        if open.context == "ScalarVariable" {
            if let Some(s) = self.doc.map.variables.last_mut() {
                s.unreadable.push("type");
            }
        }
    }

    /// The document must end outside every element, after one root.
    fn end_of_document(&mut self) {
        if !self.stack.is_empty() {
            self.findings.error("FMI2 2.2", "modelDescription.xml", "the document ends inside an element");
            return;
        }
        if !self.seen_root {
            self.findings.error("FMI2 2.2.1", "modelDescription.xml", "no fmiModelDescription element");
            return;
        }
        self.doc.map.complete = true;
    }
}

/// The type element of a ScalarVariable or a SimpleType.
fn is_type_element(context: &str) -> bool {
    matches!(
        context,
        "VarReal"
            | "VarInteger"
            | "VarBoolean"
            | "VarString"
            | "VarEnumeration"
            | "TypeReal"
            | "TypeInteger"
            | "TypeBoolean"
            | "TypeString"
            | "TypeEnumeration"
    )
}

/// The attributes of an element as written; every one checked against the
/// schema (known here, boolean text), every required one present.
fn read_attributes(
    e: &BytesStart,
    context: &str,
    name: &str,
    line: usize,
    findings: &mut Vec<Finding>,
) -> HashMap<String, String> {
    let (required, optional) = attributes(context);
    let mut map = HashMap::new();
    let at = format!("<{name}> (line {line})");
    for a in e.attributes().with_checks(true) {
        let a = match a {
            Ok(a) => a,
            Err(err) => {
                findings.error("FMI2 2.2", at.clone(), format!("malformed attribute: {err}"));
                continue;
            }
        };
        let key = AsRef::<str>::as_ref(&a.key).to_string();
        let value = match a.normalized_value(quick_xml::XmlVersion::Implicit1_0) {
            Ok(v) => v.into_owned(),
            Err(err) => {
                findings.error("FMI2 2.2", at.clone(), format!("attribute {key}: bad escape: {err}"));
                continue;
            }
        };
        let known = required.contains(&key.as_str()) || optional.contains(&key.as_str());
        check_attribute(context, known, &key, &value, &at, findings);
        map.insert(key, value);
    }
    for r in required {
        if !map.contains_key(*r) {
            findings.error(RULE_SCHEMA, at.clone(), format!("required attribute {r} is missing"));
        }
    }
    map
}

/// One attribute: known in its context (anything goes in a Tool), and a
/// boolean where the schema says xs:boolean.
fn check_attribute(context: &str, known: bool, key: &str, value: &str, at: &str, findings: &mut Vec<Finding>) {
    // xmlns and xsi:* are XML machinery, not FMI attributes.
    let xml_machinery = key == "xmlns" || key.starts_with("xmlns:") || key.starts_with("xsi:");
    if context != "Tool" && !xml_machinery && !known {
        findings.error(RULE_SCHEMA, at, format!("unknown attribute {key}=\"{value}\""));
    }
    if is_boolean_attribute(context, key) && parse_bool(value).is_none() {
        findings.error(RULE_SCHEMA, at, format!("{key}=\"{value}\" is not a boolean"));
    }
}

impl Document {
    /// Where an element's findings point: a variable's type element at its
    /// ScalarVariable, an Unknown within its list.
    fn location(&self, context: &str, parent: &str, map: &HashMap<String, String>, name: &str, line: usize) -> String {
        match context {
            "ScalarVariable" => {
                format!("ScalarVariable \"{}\" (line {line})", map.get("name").map_or("", String::as_str))
            }
            // A type element's attributes belong to its variable.
            "VarReal" | "VarInteger" | "VarBoolean" | "VarString" | "VarEnumeration" => {
                match (self.md.model_variables.variables.last(), self.map.variables.last()) {
                    (Some(v), Some(src)) => format!("ScalarVariable \"{}\" (line {})", v.name, src.line),
                    _ => format!("<{name}> (line {line})"),
                }
            }
            "fmiModelDescription" => "fmiModelDescription".to_string(),
            "Unknown" => format!("<{parent}>/Unknown (line {line})"),
            "DefaultExperiment" => format!("DefaultExperiment (line {line})"),
            _ => format!("<{name}> (line {line})"),
        }
    }

    /// One element, by its context, into the model description.
    fn element(&mut self, context: &str, parent: &str, line: usize, a: &mut Attrs) {
        match context {
            "fmiModelDescription" => root_attributes(&mut self.md, a),
            "ModelExchange" => {
                self.map.model_exchange_line = line;
                self.md.model_exchange = Some(model_exchange(a));
            }
            "CoSimulation" => {
                self.map.co_simulation_line = line;
                self.md.co_simulation = Some(co_simulation(a));
            }
            "UnitDefinitions" => self.md.unit_definitions = Some(UnitDefinitions::default()),
            "Unit" => self.unit(a, line),
            "BaseUnit" => {
                let base = base_unit(a);
                if let Some(u) = self.last_unit() {
                    u.base_unit = Some(base);
                }
            }
            "DisplayUnit" => {
                let display = display_unit(a);
                if let Some(u) = self.last_unit() {
                    u.display_units.push(display);
                }
            }
            "TypeDefinitions" => self.md.type_definitions = Some(TypeDefinitions::default()),
            "SimpleType" => self.simple_type(a, line),
            "TypeReal" | "TypeInteger" | "TypeBoolean" | "TypeString" | "TypeEnumeration" => {
                self.simple_type_element(context, a)
            }
            "Item" => self.enumeration_item(a),
            "LogCategories" => self.md.log_categories = Some(LogCategories::default()),
            "Category" => {
                let c = Category { name: a.text("name").unwrap_or_default(), description: a.text("description") };
                self.md.log_categories.get_or_insert_with(Default::default).categories.push(c);
            }
            "DefaultExperiment" => self.md.default_experiment = Some(default_experiment(a)),
            "ScalarVariable" => self.scalar_variable(a, line),
            "VarReal" | "VarInteger" | "VarBoolean" | "VarString" | "VarEnumeration" => {
                self.variable_type_element(context, a)
            }
            "ModelStructure" => self.map.has_model_structure = true,
            "Outputs" => self.md.model_structure.outputs = Some(Unknowns::default()),
            "Derivatives" => self.md.model_structure.derivatives = Some(Unknowns::default()),
            "InitialUnknowns" => self.md.model_structure.initial_unknowns = Some(Unknowns::default()),
            "Unknown" => self.unknown(parent, a, line),
            _ => {}
        }
    }

    fn last_unit(&mut self) -> Option<&mut Unit> {
        self.md.unit_definitions.as_mut().and_then(|d| d.units.last_mut())
    }

    fn last_simple_type(&mut self) -> Option<&mut SimpleType> {
        self.md.type_definitions.as_mut().and_then(|d| d.simple_types.last_mut())
    }

    /// A Unit; its name defined once.
    fn unit(&mut self, a: &mut Attrs, line: usize) {
        let name = a.text("name").unwrap_or_default();
        if a.map.contains_key("name") && !self.units_seen.insert(name.clone()) {
            a.findings.error("FMI2 2.2.2", format!("Unit \"{name}\" (line {line})"), "unit defined twice");
        }
        self.md.unit_definitions.get_or_insert_with(Default::default).units.push(Unit { name, ..Default::default() });
    }

    /// A SimpleType; its name defined once.
    fn simple_type(&mut self, a: &mut Attrs, line: usize) {
        let name = a.text("name").unwrap_or_default();
        if a.map.contains_key("name") && !self.types_seen.insert(name.clone()) {
            a.findings.error("FMI2 2.2.3", format!("SimpleType \"{name}\" (line {line})"), "type defined twice");
        }
        let t = SimpleType { name, description: a.text("description"), ..Default::default() };
        self.md.type_definitions.get_or_insert_with(Default::default).simple_types.push(t);
    }

    /// The type element (Real, Integer, ...) of the last SimpleType.
    fn simple_type_element(&mut self, context: &str, a: &mut Attrs) {
        let Some(t) = self.last_simple_type() else { return };
        match context {
            "TypeReal" => t.real = Some(Box::new(simple_real_type(a))),
            "TypeInteger" => t.integer = Some(Box::new(simple_integer_type(a))),
            "TypeBoolean" => t.boolean = Some(Box::new(BooleanType::default())),
            "TypeString" => t.string = Some(Box::new(StringType::default())),
            _ => t.enumeration = Some(Box::new(EnumerationType { quantity: a.text("quantity"), ..Default::default() })),
        }
    }

    /// An Item of the last SimpleType's Enumeration; one without an
    /// integer value is reported and left out.
    fn enumeration_item(&mut self, a: &mut Attrs) {
        let type_name = self.md.type_definitions.as_ref().and_then(|d| d.simple_types.last()).map(|t| t.name.clone());
        let item_name = a.text("name").unwrap_or_default();
        let value = a.map.get("value").map(|v| (v.trim().parse::<i32>().ok(), v.clone()));
        let value = match value {
            Some((Some(v), _)) => Some(v),
            Some((None, text)) => {
                let at = format!("SimpleType \"{}\"", type_name.unwrap_or_default());
                let message = format!("enumeration item \"{item_name}\": value=\"{text}\" is not an integer");
                a.findings.error("FMI2 2.2.3", at, message);
                None
            }
            None => None,
        };
        let enumeration = self.last_simple_type().and_then(|t| t.enumeration.as_mut());
        if let (Some(value), Some(t)) = (value, enumeration) {
            t.items.push(Item { name: item_name, value, description: a.text("description") });
        }
    }

    /// A ScalarVariable, and its line and unreadable attributes in the map.
    fn scalar_variable(&mut self, a: &mut Attrs, line: usize) {
        let v = ScalarVariable {
            name: a.text("name").unwrap_or_default(),
            value_reference: a.uint("valueReference", "is not an unsigned 32-bit integer").unwrap_or_default(),
            description: a.text("description"),
            causality: a.parsed("causality", Causality::from_xml, "is not an FMI 2.0 causality", RULE_SCHEMA),
            variability: a.parsed("variability", Variability::from_xml, "is not an FMI 2.0 variability", RULE_SCHEMA),
            initial: a.parsed("initial", Initial::from_xml, "is not exact, approx or calculated", RULE_SCHEMA),
            can_handle_multiple_set_per_time_instant: a.boolean("canHandleMultipleSetPerTimeInstant"),
            ..Default::default()
        };
        if !a.map.contains_key("valueReference") {
            a.unreadable.push("valueReference");
        }
        self.md.model_variables.variables.push(v);
        self.map.variables.push(Source { line, unreadable: std::mem::take(&mut a.unreadable) });
    }

    /// The type element (Real, Integer, ...) of the last ScalarVariable; its
    /// unreadable attributes are the variable's.
    fn variable_type_element(&mut self, context: &str, a: &mut Attrs) {
        let Some(v) = self.md.model_variables.variables.last_mut() else { return };
        let ty = BaseType::from_element(&context[3..]).unwrap_or(BaseType::Real);
        let invalid = format!("is not a valid {} value", ty.name());
        let invalid = invalid.as_str();
        let declared_type = a.text("declaredType");
        match ty {
            BaseType::Real => v.real = Some(Box::new(variable_real_type(a, declared_type, invalid))),
            BaseType::Integer => v.integer = Some(Box::new(variable_integer_type(a, declared_type, invalid))),
            BaseType::Boolean => {
                let start = a.parsed("start", parse_bool, invalid, RULE_SCHEMA);
                v.boolean = Some(Box::new(BooleanType { declared_type, start }))
            }
            BaseType::String => v.string = Some(Box::new(StringType { declared_type, start: a.text("start") })),
            BaseType::Enumeration => {
                v.enumeration = Some(Box::new(variable_enumeration_type(a, declared_type, invalid)))
            }
        }
        if let Some(s) = self.map.variables.last_mut() {
            s.unreadable.append(&mut a.unreadable);
        }
    }

    /// An Unknown of Outputs, Derivatives or InitialUnknowns (the parent),
    /// with its line in the map's list of the same name.
    fn unknown(&mut self, parent: &str, a: &mut Attrs, line: usize) {
        let index = a.uint("index", "is not an unsigned integer");
        if index.is_none() {
            a.unreadable.push("index");
        }
        let dependencies = dependencies(a, self.md.model_variables.variables.len());
        let dependencies_kind = dependencies_kind(a);
        let u = Unknown { index: index.unwrap_or(0), dependencies, dependencies_kind };
        let source = Source { line, unreadable: std::mem::take(&mut a.unreadable) };
        let (list, lines) = match parent {
            "Outputs" => (&mut self.md.model_structure.outputs, &mut self.map.outputs),
            "Derivatives" => (&mut self.md.model_structure.derivatives, &mut self.map.derivatives),
            _ => (&mut self.md.model_structure.initial_unknowns, &mut self.map.initial_unknowns),
        };
        list.get_or_insert_with(Default::default).unknowns.push(u);
        lines.push(source);
    }
}

/// The attributes of fmiModelDescription.
fn root_attributes(md: &mut ModelDescription, a: &mut Attrs) {
    md.fmi_version = a.text("fmiVersion").unwrap_or_default();
    md.model_name = a.text("modelName").unwrap_or_default();
    md.guid = a.text("guid").unwrap_or_default();
    md.description = a.text("description");
    md.author = a.text("author");
    md.version = a.text("version");
    md.copyright = a.text("copyright");
    md.license = a.text("license");
    md.generation_tool = a.text("generationTool");
    md.generation_date_and_time = a.text("generationDateAndTime");
    md.variable_naming_convention = a.parsed(
        "variableNamingConvention",
        |s| match s {
            "flat" => Some(NamingConvention::Flat),
            "structured" => Some(NamingConvention::Structured),
            _ => None,
        },
        "is neither flat nor structured",
        "FMI2 2.2.1",
    );
    md.number_of_event_indicators = a.uint("numberOfEventIndicators", "is not an unsigned integer");
}

fn model_exchange(a: &mut Attrs) -> ModelExchange {
    ModelExchange {
        model_identifier: a.text("modelIdentifier").unwrap_or_default(),
        needs_execution_tool: a.boolean("needsExecutionTool"),
        completed_integrator_step_not_needed: a.boolean("completedIntegratorStepNotNeeded"),
        can_be_instantiated_only_once_per_process: a.boolean("canBeInstantiatedOnlyOncePerProcess"),
        can_not_use_memory_management_functions: a.boolean("canNotUseMemoryManagementFunctions"),
        can_get_and_set_fmu_state: a.boolean("canGetAndSetFMUstate"),
        can_serialize_fmu_state: a.boolean("canSerializeFMUstate"),
        provides_directional_derivative: a.boolean("providesDirectionalDerivative"),
    }
}

fn co_simulation(a: &mut Attrs) -> CoSimulation {
    CoSimulation {
        model_identifier: a.text("modelIdentifier").unwrap_or_default(),
        needs_execution_tool: a.boolean("needsExecutionTool"),
        can_handle_variable_communication_step_size: a.boolean("canHandleVariableCommunicationStepSize"),
        can_interpolate_inputs: a.boolean("canInterpolateInputs"),
        max_output_derivative_order: a.uint("maxOutputDerivativeOrder", "is not an unsigned integer"),
        can_run_asynchronuously: a.boolean("canRunAsynchronuously"),
        can_be_instantiated_only_once_per_process: a.boolean("canBeInstantiatedOnlyOncePerProcess"),
        can_not_use_memory_management_functions: a.boolean("canNotUseMemoryManagementFunctions"),
        can_get_and_set_fmu_state: a.boolean("canGetAndSetFMUstate"),
        can_serialize_fmu_state: a.boolean("canSerializeFMUstate"),
        provides_directional_derivative: a.boolean("providesDirectionalDerivative"),
    }
}

fn base_unit(a: &mut Attrs) -> BaseUnit {
    let what = "is not an integer";
    BaseUnit {
        kg: a.int("kg", what),
        m: a.int("m", what),
        s: a.int("s", what),
        a: a.int("A", what),
        k: a.int("K", what),
        mol: a.int("mol", what),
        cd: a.int("cd", what),
        rad: a.int("rad", what),
        factor: a.real("factor", "is not a number"),
        offset: a.real("offset", "is not a number"),
    }
}

fn display_unit(a: &mut Attrs) -> DisplayUnit {
    DisplayUnit {
        name: a.text("name").unwrap_or_default(),
        factor: a.real("factor", "is not a number"),
        offset: a.real("offset", "is not a number"),
    }
}

fn default_experiment(a: &mut Attrs) -> DefaultExperiment {
    let what = "is not a number";
    DefaultExperiment {
        start_time: a.real("startTime", what),
        stop_time: a.real("stopTime", what),
        tolerance: a.real("tolerance", what),
        step_size: a.real("stepSize", what),
    }
}

/// The Real element of a SimpleType.
fn simple_real_type(a: &mut Attrs) -> RealType {
    RealType {
        quantity: a.text("quantity"),
        unit: a.text("unit"),
        display_unit: a.text("displayUnit"),
        relative_quantity: a.boolean("relativeQuantity"),
        min: a.real("min", "is not a valid Real value"),
        max: a.real("max", "is not a valid Real value"),
        nominal: a.real("nominal", "is not a valid Real value"),
        unbounded: a.boolean("unbounded"),
        ..Default::default()
    }
}

/// The Integer element of a SimpleType.
fn simple_integer_type(a: &mut Attrs) -> IntegerType {
    IntegerType {
        quantity: a.text("quantity"),
        min: a.int("min", "is not a valid Integer value"),
        max: a.int("max", "is not a valid Integer value"),
        ..Default::default()
    }
}

/// The Real element of a ScalarVariable; `invalid` completes the message
/// for an unreadable value.
fn variable_real_type(a: &mut Attrs, declared_type: Option<String>, invalid: &str) -> RealType {
    RealType {
        declared_type,
        quantity: a.text("quantity"),
        unit: a.text("unit"),
        display_unit: a.text("displayUnit"),
        relative_quantity: a.boolean("relativeQuantity"),
        start: a.real("start", invalid),
        min: a.real("min", invalid),
        max: a.real("max", invalid),
        nominal: a.real("nominal", invalid),
        unbounded: a.boolean("unbounded"),
        derivative: a.parsed(
            "derivative",
            |s| s.trim().parse().ok(),
            "is not the index of a ScalarVariable",
            "FMI2 2.2.7",
        ),
        reinit: a.boolean("reinit"),
    }
}

fn variable_integer_type(a: &mut Attrs, declared_type: Option<String>, invalid: &str) -> IntegerType {
    IntegerType {
        declared_type,
        quantity: a.text("quantity"),
        start: a.int("start", invalid),
        min: a.int("min", invalid),
        max: a.int("max", invalid),
    }
}

fn variable_enumeration_type(a: &mut Attrs, declared_type: Option<String>, invalid: &str) -> EnumerationType {
    EnumerationType {
        declared_type,
        quantity: a.text("quantity"),
        start: a.int("start", invalid),
        min: a.int("min", invalid),
        max: a.int("max", invalid),
        items: Vec::new(),
    }
}

/// An Unknown's `dependencies`: ScalarVariable indices (of `n`), each one
/// that is not a number reported.
fn dependencies(a: &mut Attrs, n: usize) -> Option<Vec<u32>> {
    let text = a.map.get("dependencies").cloned()?;
    let mut list = Vec::new();
    for t in text.split_whitespace() {
        match t.parse::<u32>() {
            Ok(i) => list.push(i),
            Err(_) => {
                let message = format!("dependency {t} is not a ScalarVariable index (1..{n})");
                a.findings.error("FMI2 2.2.8", a.at.clone(), message);
                a.unreadable.push("dependencies");
            }
        }
    }
    Some(list)
}

/// An Unknown's `dependenciesKind`, each unknown kind reported.
fn dependencies_kind(a: &mut Attrs) -> Option<Vec<DependencyKind>> {
    let text = a.map.get("dependenciesKind").cloned()?;
    let mut list = Vec::new();
    for t in text.split_whitespace() {
        match DependencyKind::from_xml(t) {
            Some(k) => list.push(k),
            None => {
                let message =
                    format!("dependenciesKind \"{t}\" is not dependent, constant, fixed, tunable or discrete");
                a.findings.error("FMI2 2.2.8", a.at.clone(), message);
                a.unreadable.push("dependenciesKind");
            }
        }
    }
    Some(list)
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="m" guid="{1}" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="m" canHandleVariableCommunicationStepSize="true"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="1" causality="output"><Real/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="2" dependencies="1"/></Outputs><InitialUnknowns><Unknown index="2"/></InitialUnknowns></ModelStructure>
</fmiModelDescription>
"#;

    #[test]
    fn reads_the_same_type_as_serde_with_lines() {
        let mut f = Vec::new();
        let (md, map) = read(GOOD.as_bytes(), &mut f);
        assert!(f.is_empty(), "{f:?}");
        assert!(map.complete);
        assert_eq!(md, ModelDescription::from_xml(GOOD).unwrap());
        assert_eq!(map.variables[1].line, 6);
        assert_eq!(map.outputs[0].line, 8);
    }

    #[test]
    fn an_unreadable_attribute_is_one_finding_and_marked() {
        let mut f = Vec::new();
        let bad = GOOD
            .replace(r#"valueReference="1""#, r#"valueReference="-1""#)
            .replace(r#"<Real start="1"/>"#, r#"<Real start="x"/>"#);
        let (md, map) = read(bad.as_bytes(), &mut f);
        assert_eq!(f.len(), 2, "{f:?}");
        assert!(f[0].message.contains("start=\"x\" is not a valid Real value"), "{f:?}");
        assert!(!map.variables[0].readable("start"));
        assert!(!map.variables[1].readable("valueReference"));
        assert_eq!(md.variables()[0].real.as_ref().unwrap().start, None);
    }
}
