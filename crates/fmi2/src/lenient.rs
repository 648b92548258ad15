//! The lenient reader of [`ModelDescription::from_xml`]: the serde derive
//! for the header, a hand-written quick-xml event reader for the two parts
//! that grow with the model, `<ModelVariables>` and `<ModelStructure>`.
//!
//! A 1024-DG attack FMU declares 104,116 variables (30 MB of XML); through
//! serde every attribute became a map key, a `String` and a visitor call,
//! about 60 % of loading the system. Here attributes are matched by their
//! bytes and parsed from borrowed text; only the strings a variable keeps
//! are allocated. The rules are serde's, so both readers give the same
//! value (tested on every checked-in model description and on a generated
//! 1024-DG system): unknown elements and attributes are ignored, attribute
//! values are normalized and unescaped as XML says, numbers and booleans
//! may have surrounding XML spaces, a missing required attribute or an
//! unreadable value is an error, which here names the line and the
//! variable.
//!
//! The header (fmiModelDescription's attributes and its other children:
//! ModelExchange, CoSimulation, units, types, categories, the default
//! experiment) is small; it is cut out of the text and read by serde.

use crate::md::*;
use crate::variables::{parse_bool, Causality, Initial, Variability};
use quick_xml::events::attributes::Attribute;
use quick_xml::events::{BytesStart, Event};
use quick_xml::XmlVersion;
use std::borrow::Cow;
use std::str::FromStr;

/// Read a model description; see the module documentation.
pub(crate) fn read(text: &str) -> Result<ModelDescription, ReadError> {
    let mut r = Reader { xml: quick_xml::Reader::from_str(text), text, version: XmlVersion::Implicit1_0 };
    // The header document: everything up to the end of the root's start
    // tag, the root's children other than the two read here, its end tag.
    let mut header = String::new();
    let mut root: Option<String> = None;
    let mut variables: Option<Vec<ScalarVariable>> = None;
    let mut structure: Option<ModelStructure> = None;
    loop {
        let before = r.position();
        match r.next()? {
            Event::Decl(d) if d.version().is_ok_and(|v| v == "1.1") => r.version = XmlVersion::Explicit1_1,
            Event::Start(e) if root.is_none() => {
                header.push_str(&text[..r.position()]);
                root = Some(e.name().as_ref().to_string());
            }
            // An empty root, or content after it: serde says what it makes of it.
            Event::Empty(_) if root.is_none() => return serde_read(text),
            Event::Start(e) => match e.name().as_ref() {
                "ModelVariables" => {
                    once(variables.is_some(), "ModelVariables", &r, before)?;
                    variables = Some(r.model_variables()?);
                }
                "ModelStructure" => {
                    once(structure.is_some(), "ModelStructure", &r, before)?;
                    structure = Some(r.model_structure()?);
                }
                _ => {
                    let end = e.to_end().into_owned();
                    r.xml.read_to_end(end.name()).map_err(|err| r.xml_error(err))?;
                    header.push_str(&text[before..r.position()]);
                }
            },
            Event::Empty(e) => match e.name().as_ref() {
                "ModelVariables" => {
                    once(variables.is_some(), "ModelVariables", &r, before)?;
                    variables = Some(Vec::new());
                }
                "ModelStructure" => {
                    once(structure.is_some(), "ModelStructure", &r, before)?;
                    structure = Some(ModelStructure::default());
                }
                _ => header.push_str(&text[before..r.position()]),
            },
            Event::End(_) => {
                header.push_str(&text[before..r.position()]);
                break;
            }
            Event::Eof => return serde_read(text),
            _ => {}
        }
    }
    let mut md = serde_read(&header)?;
    md.model_variables.variables = variables.unwrap_or_default();
    md.model_structure = structure.unwrap_or_default();
    Ok(md)
}

/// The serde derive's reading (the definition this reader keeps to).
pub(crate) fn serde_read(text: &str) -> Result<ModelDescription, ReadError> {
    quick_xml::de::from_str(text).map_err(|e| ReadError(e.to_string()))
}

fn once(seen: bool, what: &str, r: &Reader<'_>, at: usize) -> Result<(), ReadError> {
    if seen {
        return Err(r.error(at, format!("<{what}> appears twice in <fmiModelDescription>")));
    }
    Ok(())
}

struct Reader<'a> {
    xml: quick_xml::Reader<&'a [u8]>,
    text: &'a str,
    version: XmlVersion,
}

/// The attributes of one element, borrowed where no unescaping was needed:
/// the first INLINE on the stack (a ScalarVariable or its type element has
/// at most a dozen), any further ones in `more`.
struct Attrs<'a> {
    inline: [(&'a str, Cow<'a, str>); INLINE],
    len: usize,
    more: Vec<(&'a str, Cow<'a, str>)>,
}

const INLINE: usize = 12;

impl<'a> Attrs<'a> {
    fn new() -> Self {
        Attrs { inline: std::array::from_fn(|_| ("", Cow::Borrowed(""))), len: 0, more: Vec::new() }
    }

    fn push(&mut self, key: &'a str, value: Cow<'a, str>) {
        if self.len < INLINE {
            self.inline[self.len] = (key, value);
            self.len += 1;
        } else {
            self.more.push((key, value));
        }
    }

    fn entries(&self) -> impl Iterator<Item = &(&'a str, Cow<'a, str>)> {
        self.inline[..self.len].iter().chain(&self.more)
    }

    fn get(&self, key: &str) -> Option<&str> {
        self.entries().find(|(k, _)| *k == key).map(|(_, v)| v.as_ref())
    }

    /// The value of `key`, moved out; the entry's key becomes "" (no
    /// attribute has an empty name), so `key` is not found again.
    fn take(&mut self, key: &str) -> Option<String> {
        let (len, inline, more) = (self.len, &mut self.inline, &mut self.more);
        let entry = inline[..len].iter_mut().chain(more.iter_mut()).find(|(k, _)| *k == key)?;
        entry.0 = "";
        Some(std::mem::take(&mut entry.1).into_owned())
    }
}

/// What trim_xml_spaces does: XML's four space characters.
fn trim_xml(s: &str) -> &str {
    s.trim_matches([' ', '\t', '\r', '\n'])
}

impl<'a> Reader<'a> {
    fn position(&self) -> usize {
        self.xml.buffer_position() as usize
    }

    fn next(&mut self) -> Result<Event<'a>, ReadError> {
        self.xml.read_event().map_err(|e| self.xml_error(e))
    }

    fn line(&self, at: usize) -> usize {
        1 + self.text.as_bytes()[..at.min(self.text.len())].iter().filter(|&&b| b == b'\n').count()
    }

    fn error(&self, at: usize, message: String) -> ReadError {
        ReadError(format!("modelDescription.xml line {}: {message}", self.line(at)))
    }

    fn xml_error(&self, e: quick_xml::Error) -> ReadError {
        self.error(self.xml.error_position() as usize, format!("not well-formed XML: {e}"))
    }

    fn attributes<'e>(&self, e: &'e BytesStart<'_>, at: usize, element: &str) -> Result<Attrs<'e>, ReadError> {
        let mut list = Attrs::new();
        // quick-xml's own duplicate check allocates a list per element (two
        // per variable); the keys are at hand here anyway.
        for a in e.attributes().with_checks(false) {
            let a: Attribute<'e> = a.map_err(|err| self.error(at, format!("<{element}>: {err}")))?;
            let key = a.key.into_inner();
            if list.entries().any(|(k, _)| *k == key) {
                return Err(self.error(at, format!("<{element}>: the attribute {key} appears twice")));
            }
            let value =
                a.normalized_value(self.version).map_err(|err| self.error(at, format!("<{element}>: {err}")))?;
            list.push(key, value);
        }
        Ok(list)
    }

    /// The children of `<ModelVariables>`, to its end tag.
    fn model_variables(&mut self) -> Result<Vec<ScalarVariable>, ReadError> {
        let mut out = Vec::new();
        loop {
            let at = self.position();
            match self.next()? {
                Event::Start(e) if e.name().as_ref() == "ScalarVariable" => {
                    let mut v = self.scalar_variable(&e, at)?;
                    self.variable_content(&mut v, at)?;
                    out.push(v);
                }
                Event::Empty(e) if e.name().as_ref() == "ScalarVariable" => out.push(self.scalar_variable(&e, at)?),
                Event::Start(e) => self.skip(&e)?,
                Event::End(_) => return Ok(out),
                Event::Eof => return Err(self.error(at, "the document ends inside <ModelVariables>".into())),
                _ => {}
            }
        }
    }

    fn skip(&mut self, e: &BytesStart<'a>) -> Result<(), ReadError> {
        let end = e.to_end().into_owned();
        self.xml.read_to_end(end.name()).map_err(|err| self.xml_error(err))?;
        Ok(())
    }

    fn scalar_variable(&self, e: &BytesStart<'a>, at: usize) -> Result<ScalarVariable, ReadError> {
        let mut a = self.attributes(e, at, "ScalarVariable")?;
        let Some(name) = a.take("name") else {
            return Err(self.error(at, "<ScalarVariable> without the required attribute name".into()));
        };
        let ctx = Ctx { r: self, at, name: &name };
        let Some(vr) = a.get("valueReference") else {
            return Err(ctx.error("the required attribute valueReference is missing"));
        };
        let value_reference = ctx.number::<u32>("valueReference", vr)?;
        Ok(ScalarVariable {
            value_reference,
            description: a.take("description"),
            causality: ctx.enumerated(&a, "causality", Causality::from_xml)?,
            variability: ctx.enumerated(&a, "variability", Variability::from_xml)?,
            initial: ctx.enumerated(&a, "initial", Initial::from_xml)?,
            can_handle_multiple_set_per_time_instant: ctx.opt_bool(&a, "canHandleMultipleSetPerTimeInstant")?,
            name,
            ..ScalarVariable::default()
        })
    }

    /// The type element (and whatever else) inside a ScalarVariable.
    fn variable_content(&mut self, v: &mut ScalarVariable, start: usize) -> Result<(), ReadError> {
        loop {
            let at = self.position();
            let (e, empty) = match self.next()? {
                Event::Start(e) => (e, false),
                Event::Empty(e) => (e, true),
                Event::End(_) => return Ok(()),
                Event::Eof => {
                    return Err(self.error(start, format!("the document ends inside ScalarVariable \"{}\"", v.name)))
                }
                _ => continue,
            };
            // A type element's content (none in FMI 2.0) and other
            // elements (Annotations) are skipped.
            self.type_element(v, &e, at)?;
            if !empty {
                self.skip(&e)?;
            }
        }
    }

    /// Reads a type element into `v`; other elements are ignored.
    fn type_element(&self, v: &mut ScalarVariable, e: &BytesStart<'a>, at: usize) -> Result<(), ReadError> {
        let name = e.name();
        let element = match name.as_ref() {
            "Real" => "Real",
            "Integer" => "Integer",
            "Boolean" => "Boolean",
            "String" => "String",
            "Enumeration" => "Enumeration",
            _ => return Ok(()),
        };
        let mut a = self.attributes(e, at, element)?;
        let ctx = Ctx { r: self, at, name: &v.name };
        let twice = || ctx.error(&format!("<{element}> appears twice"));
        match element {
            "Real" => {
                if v.real.is_some() {
                    return Err(twice());
                }
                v.real = Some(Box::new(RealType {
                    relative_quantity: ctx.opt_bool(&a, "relativeQuantity")?,
                    start: ctx.opt_number(&a, "start")?,
                    min: ctx.opt_number(&a, "min")?,
                    max: ctx.opt_number(&a, "max")?,
                    nominal: ctx.opt_number(&a, "nominal")?,
                    unbounded: ctx.opt_bool(&a, "unbounded")?,
                    derivative: ctx.opt_number(&a, "derivative")?,
                    reinit: ctx.opt_bool(&a, "reinit")?,
                    declared_type: a.take("declaredType"),
                    quantity: a.take("quantity"),
                    unit: a.take("unit"),
                    display_unit: a.take("displayUnit"),
                }));
            }
            "Integer" => {
                if v.integer.is_some() {
                    return Err(twice());
                }
                v.integer = Some(Box::new(IntegerType {
                    start: ctx.opt_number(&a, "start")?,
                    min: ctx.opt_number(&a, "min")?,
                    max: ctx.opt_number(&a, "max")?,
                    declared_type: a.take("declaredType"),
                    quantity: a.take("quantity"),
                }));
            }
            "Boolean" => {
                if v.boolean.is_some() {
                    return Err(twice());
                }
                // `start` through xs_bool_opt: no spaces allowed around it.
                let start = match a.get("start") {
                    Some(s) => {
                        Some(parse_bool(s).ok_or_else(|| ctx.error(&format!("start=\"{s}\" is not a boolean")))?)
                    }
                    None => None,
                };
                v.boolean = Some(Box::new(BooleanType { start, declared_type: a.take("declaredType") }));
            }
            "String" => {
                if v.string.is_some() {
                    return Err(twice());
                }
                v.string = Some(Box::new(StringType { declared_type: a.take("declaredType"), start: a.take("start") }));
            }
            _ => {
                if v.enumeration.is_some() {
                    return Err(twice());
                }
                v.enumeration = Some(Box::new(EnumerationType {
                    start: ctx.opt_number(&a, "start")?,
                    min: ctx.opt_number(&a, "min")?,
                    max: ctx.opt_number(&a, "max")?,
                    declared_type: a.take("declaredType"),
                    quantity: a.take("quantity"),
                    items: Vec::new(),
                }));
            }
        }
        Ok(())
    }

    /// The children of `<ModelStructure>`, to its end tag.
    fn model_structure(&mut self) -> Result<ModelStructure, ReadError> {
        let mut out = ModelStructure::default();
        loop {
            let at = self.position();
            let (e, empty) = match self.next()? {
                Event::Start(e) => (e, false),
                Event::Empty(e) => (e, true),
                Event::End(_) => return Ok(out),
                Event::Eof => return Err(self.error(at, "the document ends inside <ModelStructure>".into())),
                _ => continue,
            };
            let slot = match e.name().as_ref() {
                "Outputs" => &mut out.outputs,
                "Derivatives" => &mut out.derivatives,
                "InitialUnknowns" => &mut out.initial_unknowns,
                _ => {
                    if !empty {
                        self.skip(&e)?;
                    }
                    continue;
                }
            };
            if slot.is_some() {
                let what = e.name().as_ref().to_string();
                return Err(self.error(at, format!("<{what}> appears twice in <ModelStructure>")));
            }
            let unknowns = if empty { Vec::new() } else { self.unknowns()? };
            *slot = Some(Unknowns { unknowns });
        }
    }

    fn unknowns(&mut self) -> Result<Vec<Unknown>, ReadError> {
        let mut out = Vec::new();
        loop {
            let at = self.position();
            let (e, empty) = match self.next()? {
                Event::Start(e) => (e, false),
                Event::Empty(e) => (e, true),
                Event::End(_) => return Ok(out),
                Event::Eof => return Err(self.error(at, "the document ends inside <ModelStructure>".into())),
                _ => continue,
            };
            if e.name().as_ref() == "Unknown" {
                out.push(self.unknown(&e, at)?);
            }
            if !empty {
                self.skip(&e)?;
            }
        }
    }

    fn unknown(&self, e: &BytesStart<'a>, at: usize) -> Result<Unknown, ReadError> {
        let a = self.attributes(e, at, "Unknown")?;
        let err = |m: String| self.error(at, format!("<Unknown>: {m}"));
        let index = a.get("index").ok_or_else(|| err("the required attribute index is missing".into()))?;
        let index = trim_xml(index).parse::<u32>().map_err(|_| err(format!("index=\"{index}\" is not an index")))?;
        let dependencies = match a.get("dependencies") {
            Some(text) => Some(
                text.split_whitespace()
                    .map(|t| t.parse::<u32>().map_err(|_| err(format!("dependency `{t}` is not an index"))))
                    .collect::<Result<Vec<_>, _>>()?,
            ),
            None => None,
        };
        let dependencies_kind = match a.get("dependenciesKind") {
            Some(text) => Some(
                text.split_whitespace()
                    .map(|t| DependencyKind::from_xml(t).ok_or_else(|| err(format!("`{t}` is not a dependenciesKind"))))
                    .collect::<Result<Vec<_>, _>>()?,
            ),
            None => None,
        };
        Ok(Unknown { index, dependencies, dependencies_kind })
    }
}

/// Where a variable's attributes are read, for the errors.
struct Ctx<'r, 'a> {
    r: &'r Reader<'a>,
    at: usize,
    name: &'r str,
}

impl Ctx<'_, '_> {
    fn error(&self, message: &str) -> ReadError {
        self.r.error(self.at, format!("ScalarVariable \"{}\": {message}", self.name))
    }

    fn number<T: FromStr>(&self, key: &str, text: &str) -> Result<T, ReadError> {
        trim_xml(text).parse::<T>().map_err(|_| self.error(&format!("{key}=\"{text}\" is not a valid number")))
    }

    fn opt_number<T: FromStr>(&self, a: &Attrs<'_>, key: &str) -> Result<Option<T>, ReadError> {
        a.get(key).map(|t| self.number(key, t)).transpose()
    }

    fn opt_bool(&self, a: &Attrs<'_>, key: &str) -> Result<Option<bool>, ReadError> {
        let Some(text) = a.get(key) else { return Ok(None) };
        match trim_xml(text) {
            "1" | "true" => Ok(Some(true)),
            "0" | "false" => Ok(Some(false)),
            _ => Err(self.error(&format!("{key}=\"{text}\" is not a boolean"))),
        }
    }

    fn enumerated<T>(&self, a: &Attrs<'_>, key: &str, parse: fn(&str) -> Option<T>) -> Result<Option<T>, ReadError> {
        let Some(text) = a.get(key) else { return Ok(None) };
        parse(text).map(Some).ok_or_else(|| self.error(&format!("{key}=\"{text}\" is not a valid {key}")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn both(text: &str) -> (Result<ModelDescription, ReadError>, Result<ModelDescription, ReadError>) {
        (read(text), serde_read(text))
    }

    fn same(label: &str, text: &str) -> ModelDescription {
        let (fast, serde) = both(text);
        let serde = serde.unwrap_or_else(|e| panic!("{label}: serde: {e}"));
        let fast = fast.unwrap_or_else(|e| panic!("{label}: fast: {e}"));
        assert_eq!(fast, serde, "{label}");
        fast
    }

    const ROOT: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="m" guid="{1}" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="m" canGetAndSetFMUstate=" 1 "/>
  <DefaultExperiment stopTime="1"/>
  <ModelVariables>
"#;
    const TAIL: &str = r#"  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="1" dependencies=" 1  2" dependenciesKind="dependent fixed"/></Outputs>
    <Derivatives/>
    <InitialUnknowns><Unknown index="1" dependencies=""></Unknown></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"#;

    fn doc(variables: &str) -> String {
        format!("{ROOT}{variables}\n{TAIL}")
    }

    #[test]
    fn reads_the_checked_in_model_descriptions_as_serde_does() {
        for (label, text) in [
            ("attack", include_str!("../../../modelDescription/mgfmu_attack.xml")),
            ("controller", include_str!("../../../modelDescription/mgfmu_controller.xml")),
            ("plant", include_str!("../../../modelDescription/mgfmu_plant.xml")),
            ("hostile", include_str!("../../../tests/data/hostile_md.xml")),
            ("crasher", include_str!("../../../tests/data/crasher_md.xml")),
        ] {
            let md = same(label, text);
            assert!(!md.variables().is_empty(), "{label}");
        }
    }

    /// Escapes, attribute-value normalization, XML spaces around numbers,
    /// every type element, unknown attributes and elements, comments, empty
    /// elements: the serde derive's value.
    #[test]
    fn reads_what_serde_reads_in_the_corners() {
        let text = doc(concat!(
            "<!-- a comment --><ScalarVariable name=\"a&amp;b[1]\" valueReference=\" 7 \" description=\"x&#10;y\tz &lt;\" ",
            "causality=\"input\" vendor:x=\"1\"><Real start=\" 1e3 \" min=\"-INF\" max=\"inf\" nominal=\"2.\" unit=\"rad/s\" ",
            "relativeQuantity=\"false\" derivative=\"1\" reinit=\"1\" other=\"q\"/><Annotations><Tool name=\"t\"><x/></Tool>",
            "</Annotations></ScalarVariable>\n",
            "<ScalarVariable name=\"i\" valueReference=\"1\" variability=\"discrete\" initial=\"exact\">",
            "<Integer start=\"-3\" min=\"-5\" max=\"5\" quantity=\"n\" declaredType=\"T\"/></ScalarVariable>\n",
            "<ScalarVariable name=\"b\" valueReference=\"2\" causality=\"parameter\" variability=\"tunable\" ",
            "canHandleMultipleSetPerTimeInstant=\"true\"><Boolean start=\"0\"/></ScalarVariable>\n",
            "<ScalarVariable name=\"s\" valueReference=\"3\"><String start=\"&quot;q&quot;\"/></ScalarVariable>\n",
            "<ScalarVariable name=\"e\" valueReference=\"4\"><Enumeration declaredType=\"E\" start=\"2\"></Enumeration>",
            "</ScalarVariable>\n",
            "<ScalarVariable name=\"none\" valueReference=\"5\"/>\n",
            "<Unexpected><ScalarVariable name=\"hidden\" valueReference=\"9\"/></Unexpected>\n",
        ));
        let md = same("corners", &text);
        assert_eq!(md.variables().len(), 6);
        assert_eq!(md.variables()[0].name, "a&b[1]");
        assert_eq!(
            md.variables()[0].description.as_deref(),
            Some("x\ny z <"),
            "a character reference is kept, a tab becomes a space"
        );
        assert_eq!(md.variables()[0].real.as_ref().unwrap().start, Some(1e3));
        assert_eq!(md.model_structure.outputs()[0].dependencies, Some(vec![1, 2]));
        assert_eq!(md.model_structure.initial_unknowns()[0].dependencies, Some(vec![]));
        assert!(md.co_simulation.as_ref().unwrap().can_get_and_set_fmu_state());
        same("no variables", &doc(""));
        same(
            "empty parts",
            &format!("{}<ModelVariables/><ModelStructure/></fmiModelDescription>", &ROOT[..ROOT.len() - 19]),
        );
    }

    fn error(text: &str) -> String {
        let (fast, serde) = both(text);
        assert!(serde.is_err(), "serde accepts what the fast reader is asked to refuse");
        fast.expect_err("an error").0
    }

    #[test]
    fn attributes_beyond_the_inline_ones_are_found_and_taken_once() {
        let keys: Vec<String> = (0..INLINE + 3).map(|k| format!("a{k}")).collect();
        let mut a = Attrs::new();
        for (k, key) in keys.iter().enumerate() {
            a.push(key, Cow::Owned(k.to_string()));
        }
        for (k, key) in keys.iter().enumerate() {
            assert_eq!(a.get(key), Some(k.to_string().as_str()));
        }
        let last = &keys[INLINE + 2];
        assert_eq!(a.take(last).as_deref(), Some((INLINE + 2).to_string().as_str()));
        assert_eq!(a.take(last), None);
        assert_eq!(a.take("a0").as_deref(), Some("0"));
        assert_eq!(a.get("a0"), None);
    }

    /// What serde refuses is refused, and the message says where.
    #[test]
    fn errors_name_the_line_and_the_variable() {
        let line = ROOT.lines().count() + 2;
        for (variables, wanted) in [
            (
                "<ScalarVariable name=\"x\"><Real/></ScalarVariable>",
                "ScalarVariable \"x\": the required attribute valueReference",
            ),
            ("<ScalarVariable valueReference=\"1\"><Real/></ScalarVariable>", "without the required attribute name"),
            (
                "<ScalarVariable name=\"x\" valueReference=\"-1\"><Real/></ScalarVariable>",
                "ScalarVariable \"x\": valueReference=\"-1\"",
            ),
            ("<ScalarVariable name=\"x\" valueReference=\"1\"><Real start=\"1,5\"/></ScalarVariable>", "start=\"1,5\""),
            (
                "<ScalarVariable name=\"x\" valueReference=\"1\" causality=\"sideways\"><Real/></ScalarVariable>",
                "causality=\"sideways\"",
            ),
            (
                "<ScalarVariable name=\"x\" valueReference=\"1\"><Boolean start=\"yes\"/></ScalarVariable>",
                "start=\"yes\"",
            ),
            ("<ScalarVariable name=\"x\" valueReference=\"1\"><Real/><Real/></ScalarVariable>", "<Real> appears twice"),
            (
                "<ScalarVariable name=\"x\" valueReference=\"1\" causality=\"input\" causality=\"output\"/>",
                "causality appears twice",
            ),
            (
                "<ScalarVariable name=\"x\" valueReference=\"1\"><Real start=\"1\" start=\"2\"/></ScalarVariable>",
                "start appears twice",
            ),
            ("<ScalarVariable name=\"x\" name=\"y\" valueReference=\"1\"><Real/></ScalarVariable>", "ScalarVariable"),
            ("<ScalarVariable name=\"x\" valueReference=\"1\"><Real></ScalarVariable>", "not well-formed XML"),
        ] {
            let text = doc(&format!("\n{variables}"));
            let message = error(&text);
            assert!(message.contains(wanted), "{variables}: {message}");
            assert!(message.contains(&format!("line {line}")), "{variables}: {message} (line {line})");
        }
        let bad_dependency = doc("").replace("dependencies=\" 1  2\"", "dependencies=\"1 x\"");
        assert!(error(&bad_dependency).contains("dependency `x` is not an index"), "{}", error(&bad_dependency));
    }
}
