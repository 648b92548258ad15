//! `modelDescription.xml` generated from a model's variable table with
//! quick-xml + serde, and the GUID that ties the XML to the binary.
//!
//! The XML states the co-simulation capabilities the export layer really
//! has: variable communication step size, FMU state get/set and
//! serialization; no input interpolation, no output derivatives, no
//! directional derivatives, no asynchronous stepping.

use super::model::ModelInfo;
use super::variables::{format_real, Causality, Initial, VarType, Variable, VariableTable};
use serde::Serialize;

/// The log categories the export layer understands (`fmi2SetDebugLogging`).
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    ("logStatusWarning", "Warnings from the model (fmi2Warning)"),
    ("logStatusError", "Errors: rejected calls and failed steps (fmi2Error)"),
    ("logStatusFatal", "Fatal errors (fmi2Fatal)"),
    ("logEvents", "Model events: attack onsets, alarms, link isolation"),
    ("logCalls", "Every fmi2 function call with its arguments"),
    ("logAll", "Everything above"),
];

pub const GENERATION_TOOL: &str = concat!("mgfmu ", env!("CARGO_PKG_VERSION"));

/// The GUID of a model: a hash of its kind, identifier and complete
/// variable table (names, types, causalities, starts, units), so an FMU
/// whose resources were edited or whose XML belongs to another build is
/// refused at `fmi2Instantiate`.
pub fn guid(info: &ModelInfo, table: &VariableTable) -> String {
    let mut bytes = Vec::new();
    bytes.extend_from_slice(info.kind.as_bytes());
    bytes.push(0);
    bytes.extend_from_slice(info.model_identifier.as_bytes());
    bytes.push(0);
    // serde_json writes f64 with the shortest round-trip form: deterministic.
    bytes.extend_from_slice(serde_json::to_string(table).unwrap_or_default().as_bytes());
    let a = fnv1a64(&bytes, 0xcbf2_9ce4_8422_2325);
    let b = fnv1a64(&bytes, 0x6c62_272e_07bb_0142);
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        a >> 32,
        (a >> 16) & 0xffff,
        a & 0xffff,
        b >> 48,
        b & 0xffff_ffff_ffff
    )
}

fn fnv1a64(bytes: &[u8], seed: u64) -> u64 {
    bytes.iter().fold(seed, |h, &b| (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3))
}

/// SI base-unit exponents (kg, m, s, A, K, mol, cd, rad) of the units our
/// models use; any other unit is declared without a BaseUnit.
fn base_unit(unit: &str) -> Option<[i32; 8]> {
    Some(match unit {
        "s" => [0, 0, 1, 0, 0, 0, 0, 0],
        "Hz" | "1/s" => [0, 0, -1, 0, 0, 0, 0, 0],
        "rad" => [0, 0, 0, 0, 0, 0, 0, 1],
        "rad/s" => [0, 0, -1, 0, 0, 0, 0, 1],
        "rad/s2" => [0, 0, -2, 0, 0, 0, 0, 1],
        "W" | "var" | "VA" => [1, 2, -3, 0, 0, 0, 0, 0],
        "V" => [1, 2, -3, -1, 0, 0, 0, 0],
        "A" => [0, 0, 0, 1, 0, 0, 0, 0],
        "ohm" => [1, 2, -3, -2, 0, 0, 0, 0],
        "S" => [-1, -2, 3, 2, 0, 0, 0, 0],
        "H" => [1, 2, -2, -2, 0, 0, 0, 0],
        "F" => [-1, -2, 4, 2, 0, 0, 0, 0],
        "rad/s/W" | "rad/(s.W)" => [-1, -2, 2, 0, 0, 0, 0, 1],
        "V/var" => [0, 0, 0, -1, 0, 0, 0, 0],
        "W/s" => [1, 2, -4, 0, 0, 0, 0, 0],
        "V/s" => [1, 2, -4, -1, 0, 0, 0, 0],
        "V.s" => [1, 2, -2, -1, 0, 0, 0, 0],
        "A.s" => [0, 0, 1, 1, 0, 0, 0, 0],
        "rad.s" => [0, 0, 1, 0, 0, 0, 0, 1],
        _ => return None,
    })
}

#[derive(Serialize)]
#[serde(rename = "fmiModelDescription")]
struct ModelDescription<'a> {
    #[serde(rename = "@fmiVersion")]
    fmi_version: &'static str,
    #[serde(rename = "@modelName")]
    model_name: &'a str,
    #[serde(rename = "@guid")]
    guid: String,
    #[serde(rename = "@description")]
    description: &'a str,
    #[serde(rename = "@version")]
    version: &'static str,
    #[serde(rename = "@generationTool")]
    generation_tool: &'static str,
    #[serde(rename = "@variableNamingConvention")]
    naming: &'static str,
    #[serde(rename = "@numberOfEventIndicators")]
    event_indicators: u32,
    #[serde(rename = "CoSimulation")]
    co_simulation: CoSimulation<'a>,
    #[serde(rename = "UnitDefinitions", skip_serializing_if = "UnitDefinitions::is_empty")]
    unit_definitions: UnitDefinitions,
    #[serde(rename = "LogCategories")]
    log_categories: LogCategories,
    #[serde(rename = "DefaultExperiment")]
    default_experiment: DefaultExperimentXml,
    #[serde(rename = "ModelVariables")]
    model_variables: ModelVariables,
    #[serde(rename = "ModelStructure")]
    model_structure: ModelStructure,
}

#[derive(Serialize)]
struct CoSimulation<'a> {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: &'a str,
    #[serde(rename = "@needsExecutionTool")]
    needs_execution_tool: bool,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    variable_step: bool,
    #[serde(rename = "@canInterpolateInputs")]
    interpolate_inputs: bool,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    max_output_derivative_order: u32,
    #[serde(rename = "@canRunAsynchronuously")]
    asynchronous: bool,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    only_once_per_process: bool,
    #[serde(rename = "@canNotUseMemoryManagementFunctions")]
    no_memory_callbacks: bool,
    #[serde(rename = "@canGetAndSetFMUstate")]
    get_set_state: bool,
    #[serde(rename = "@canSerializeFMUstate")]
    serialize_state: bool,
    #[serde(rename = "@providesDirectionalDerivative")]
    directional_derivative: bool,
}

#[derive(Serialize)]
struct UnitDefinitions {
    #[serde(rename = "Unit")]
    units: Vec<UnitXml>,
}

impl UnitDefinitions {
    fn is_empty(&self) -> bool {
        self.units.is_empty()
    }
}

#[derive(Serialize)]
struct UnitXml {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "BaseUnit", skip_serializing_if = "Option::is_none")]
    base: Option<BaseUnit>,
}

#[derive(Serialize)]
struct BaseUnit {
    #[serde(rename = "@kg", skip_serializing_if = "is_zero")]
    kg: i32,
    #[serde(rename = "@m", skip_serializing_if = "is_zero")]
    m: i32,
    #[serde(rename = "@s", skip_serializing_if = "is_zero")]
    s: i32,
    #[serde(rename = "@A", skip_serializing_if = "is_zero")]
    a: i32,
    #[serde(rename = "@K", skip_serializing_if = "is_zero")]
    k: i32,
    #[serde(rename = "@mol", skip_serializing_if = "is_zero")]
    mol: i32,
    #[serde(rename = "@cd", skip_serializing_if = "is_zero")]
    cd: i32,
    #[serde(rename = "@rad", skip_serializing_if = "is_zero")]
    rad: i32,
}

fn is_zero(v: &i32) -> bool {
    *v == 0
}

#[derive(Serialize)]
struct LogCategories {
    #[serde(rename = "Category")]
    categories: Vec<Category>,
}

#[derive(Serialize)]
struct Category {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@description")]
    description: &'static str,
}

#[derive(Serialize)]
struct DefaultExperimentXml {
    #[serde(rename = "@startTime")]
    start_time: String,
    #[serde(rename = "@stopTime")]
    stop_time: String,
    #[serde(rename = "@stepSize")]
    step_size: String,
    #[serde(rename = "@tolerance", skip_serializing_if = "Option::is_none")]
    tolerance: Option<String>,
}

#[derive(Serialize)]
struct ModelVariables {
    #[serde(rename = "ScalarVariable")]
    variables: Vec<ScalarVariable>,
}

#[derive(Serialize)]
struct ScalarVariable {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@description", skip_serializing_if = "String::is_empty")]
    description: String,
    #[serde(rename = "@causality")]
    causality: &'static str,
    #[serde(rename = "@variability")]
    variability: &'static str,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    initial: Option<&'static str>,
    #[serde(rename = "$value")]
    ty: TypeElement,
}

#[derive(Serialize)]
enum TypeElement {
    Real(TypeAttrs),
    Integer(TypeAttrs),
    Boolean(TypeAttrs),
}

#[derive(Serialize)]
struct TypeAttrs {
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    unit: Option<String>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<String>,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    min: Option<String>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    max: Option<String>,
}

#[derive(Serialize)]
struct ModelStructure {
    #[serde(rename = "Outputs", skip_serializing_if = "Unknowns::is_empty")]
    outputs: Unknowns,
    #[serde(rename = "InitialUnknowns", skip_serializing_if = "Unknowns::is_empty")]
    initial_unknowns: Unknowns,
}

#[derive(Serialize)]
struct Unknowns {
    #[serde(rename = "Unknown")]
    unknowns: Vec<Unknown>,
}

impl Unknowns {
    fn is_empty(&self) -> bool {
        self.unknowns.is_empty()
    }
}

#[derive(Serialize)]
struct Unknown {
    #[serde(rename = "@index")]
    index: usize,
}

fn scalar_variable(v: &Variable) -> ScalarVariable {
    let attrs = TypeAttrs {
        unit: if v.ty == VarType::Real { v.unit.clone() } else { None },
        start: v.format_start(),
        min: v.min.map(|m| super::variables::format_value(v.ty, m)),
        max: v.max.map(|m| super::variables::format_value(v.ty, m)),
    };
    ScalarVariable {
        name: v.name.clone(),
        value_reference: v.vr.0,
        description: v.description.clone(),
        causality: v.causality.xml_name(),
        variability: v.variability.xml_name(),
        initial: if v.initial_explicit { v.initial.map(Initial::xml_name) } else { None },
        ty: match v.ty {
            VarType::Real => TypeElement::Real(attrs),
            VarType::Integer => TypeElement::Integer(attrs),
            VarType::Boolean => TypeElement::Boolean(attrs),
        },
    }
}

/// FMI 2.0 section 2.2.8: InitialUnknowns of a co-simulation FMU are the
/// outputs with initial approx or calculated and the calculated parameters.
pub fn is_initial_unknown(v: &Variable) -> bool {
    match v.causality {
        Causality::Output => matches!(v.initial, Some(Initial::Approx | Initial::Calculated)),
        Causality::CalculatedParameter => true,
        _ => false,
    }
}

/// The complete `modelDescription.xml` of a model.
pub fn model_description(info: &ModelInfo, table: &VariableTable) -> String {
    let units = table
        .iter()
        .filter(|v| v.ty == VarType::Real)
        .filter_map(|v| v.unit.as_deref())
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .map(|name| UnitXml {
            name: name.to_string(),
            base: base_unit(name).map(|e| BaseUnit {
                kg: e[0],
                m: e[1],
                s: e[2],
                a: e[3],
                k: e[4],
                mol: e[5],
                cd: e[6],
                rad: e[7],
            }),
        })
        .collect();
    // ScalarVariable indices are 1-based in ModelStructure.
    let index_of = |pred: &dyn Fn(&Variable) -> bool| -> Unknowns {
        Unknowns {
            unknowns: table
                .iter()
                .enumerate()
                .filter(|(_, v)| pred(v))
                .map(|(i, _)| Unknown { index: i + 1 })
                .collect(),
        }
    };
    let de = &info.default_experiment;
    let md = ModelDescription {
        fmi_version: "2.0",
        model_name: &info.model_name,
        guid: guid(info, table),
        description: &info.description,
        version: env!("CARGO_PKG_VERSION"),
        generation_tool: GENERATION_TOOL,
        naming: "structured",
        event_indicators: 0,
        co_simulation: CoSimulation {
            model_identifier: &info.model_identifier,
            needs_execution_tool: false,
            variable_step: true,
            interpolate_inputs: false,
            max_output_derivative_order: 0,
            asynchronous: false,
            only_once_per_process: false,
            no_memory_callbacks: true,
            get_set_state: true,
            serialize_state: true,
            directional_derivative: false,
        },
        unit_definitions: UnitDefinitions { units },
        log_categories: LogCategories {
            categories: LOG_CATEGORIES.iter().map(|&(name, description)| Category { name, description }).collect(),
        },
        default_experiment: DefaultExperimentXml {
            start_time: format_real(de.start_time),
            stop_time: format_real(de.stop_time),
            step_size: format_real(de.step_size),
            tolerance: de.tolerance.map(format_real),
        },
        model_variables: ModelVariables { variables: table.iter().map(scalar_variable).collect() },
        model_structure: ModelStructure {
            outputs: index_of(&|v| v.causality == Causality::Output),
            initial_unknowns: index_of(&is_initial_unknown),
        },
    };
    let mut body = String::new();
    let mut ser = quick_xml::se::Serializer::new(&mut body);
    ser.indent(' ', 2);
    // Serialization of these plain structs cannot fail; an empty document
    // would be caught by every XML test.
    if md.serialize(ser).is_err() {
        body.clear();
    }
    format!("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{body}\n")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmu::model::DefaultExperiment;
    use crate::fmu::variables::VarSpec;

    fn sample() -> (ModelInfo, VariableTable) {
        let mut t = VariableTable::new();
        t.add(VarSpec::real("tx[1].omega", "sent <frequency> & \"more\"").input(314.0).unit("rad/s")).unwrap();
        t.add(VarSpec::real("rx[2,1].omega", "received").output().unit("rad/s")).unwrap();
        t.add(VarSpec::boolean("on", "switch").tunable(1.0)).unwrap();
        t.add(VarSpec::integer("k", "kind").parameter(3.0)).unwrap();
        let info = ModelInfo {
            kind: "test",
            model_name: "t".into(),
            model_identifier: "t".into(),
            description: "d".into(),
            default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 1.0, step_size: 1e-3, tolerance: None },
        };
        (info, t)
    }

    #[test]
    fn xml_has_the_declared_structure() {
        let (info, t) = sample();
        let xml = model_description(&info, &t);
        assert!(xml.contains(r#"fmiVersion="2.0""#), "{xml}");
        assert!(xml.contains(r#"<Real unit="rad/s" start="314.0"/>"#), "{xml}");
        assert!(xml.contains("&lt;frequency&gt; &amp; &quot;more&quot;"), "{xml}");
        assert!(xml.contains(r#"<Boolean start="true"/>"#), "{xml}");
        assert!(xml.contains(r#"<Integer start="3"/>"#), "{xml}");
        assert!(xml.contains("<Outputs>\n      <Unknown index=\"2\"/>"), "{xml}");
        assert!(xml.contains(r#"<Unit name="rad/s">"#), "{xml}");
    }

    #[test]
    fn guid_changes_with_the_table() {
        let (info, t) = sample();
        let (_, mut t2) = sample();
        t2.add(VarSpec::real("extra", "").output()).unwrap();
        assert_ne!(guid(&info, &t), guid(&info, &t2));
        assert_eq!(guid(&info, &t), guid(&info, &sample().1));
        assert_eq!(guid(&info, &t).len(), 38);
    }
}
