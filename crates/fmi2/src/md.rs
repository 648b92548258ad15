//! One `modelDescription.xml` type for FMI 2.0 (the schema
//! `fmi2ModelDescription.xsd`), derived for serde over quick-xml:
//!
//! * the exporter builds it and calls [`ModelDescription::to_xml`];
//! * the master reads other tools' files with [`ModelDescription::from_xml`],
//!   leniently: unknown elements and attributes (vendor annotations, source
//!   files) are ignored;
//! * the checker reads it with [`crate::strict::read`], which fills the same
//!   type from quick-xml's events and reports every departure from the
//!   schema with its line.
//!
//! Attribute order follows the schema, except that `start` comes before
//! `min`/`max` (the order mgfmu has always written). Optional attributes
//! are `None` when absent, so defaults are applied by the accessors and a
//! written file says exactly what was given.

use crate::variables::{self, format_real, BaseType, Causality, Initial, Variability};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename = "fmiModelDescription")]
pub struct ModelDescription {
    #[serde(rename = "@fmiVersion")]
    pub fmi_version: String,
    #[serde(rename = "@modelName")]
    pub model_name: String,
    #[serde(rename = "@guid")]
    pub guid: String,
    #[serde(rename = "@description", default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    #[serde(rename = "@author", default, skip_serializing_if = "Option::is_none")]
    pub author: Option<String>,
    #[serde(rename = "@version", default, skip_serializing_if = "Option::is_none")]
    pub version: Option<String>,
    #[serde(rename = "@copyright", default, skip_serializing_if = "Option::is_none")]
    pub copyright: Option<String>,
    #[serde(rename = "@license", default, skip_serializing_if = "Option::is_none")]
    pub license: Option<String>,
    #[serde(rename = "@generationTool", default, skip_serializing_if = "Option::is_none")]
    pub generation_tool: Option<String>,
    #[serde(rename = "@generationDateAndTime", default, skip_serializing_if = "Option::is_none")]
    pub generation_date_and_time: Option<String>,
    #[serde(rename = "@variableNamingConvention", default, skip_serializing_if = "Option::is_none")]
    pub variable_naming_convention: Option<NamingConvention>,
    #[serde(rename = "@numberOfEventIndicators", default, skip_serializing_if = "Option::is_none")]
    pub number_of_event_indicators: Option<u32>,
    #[serde(rename = "ModelExchange", default, skip_serializing_if = "Option::is_none")]
    pub model_exchange: Option<ModelExchange>,
    #[serde(rename = "CoSimulation", default, skip_serializing_if = "Option::is_none")]
    pub co_simulation: Option<CoSimulation>,
    #[serde(rename = "UnitDefinitions", default, skip_serializing_if = "Option::is_none")]
    pub unit_definitions: Option<UnitDefinitions>,
    #[serde(rename = "TypeDefinitions", default, skip_serializing_if = "Option::is_none")]
    pub type_definitions: Option<TypeDefinitions>,
    #[serde(rename = "LogCategories", default, skip_serializing_if = "Option::is_none")]
    pub log_categories: Option<LogCategories>,
    #[serde(rename = "DefaultExperiment", default, skip_serializing_if = "Option::is_none")]
    pub default_experiment: Option<DefaultExperiment>,
    #[serde(rename = "ModelVariables", default)]
    pub model_variables: ModelVariables,
    #[serde(rename = "ModelStructure", default)]
    pub model_structure: ModelStructure,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum NamingConvention {
    Flat,
    Structured,
}

/// `<ModelExchange>`: the capability flags of section 3.3.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ModelExchange {
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
    #[serde(rename = "@needsExecutionTool", default, skip_serializing_if = "Option::is_none")]
    pub needs_execution_tool: Option<bool>,
    #[serde(rename = "@completedIntegratorStepNotNeeded", default, skip_serializing_if = "Option::is_none")]
    pub completed_integrator_step_not_needed: Option<bool>,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess", default, skip_serializing_if = "Option::is_none")]
    pub can_be_instantiated_only_once_per_process: Option<bool>,
    #[serde(rename = "@canNotUseMemoryManagementFunctions", default, skip_serializing_if = "Option::is_none")]
    pub can_not_use_memory_management_functions: Option<bool>,
    #[serde(rename = "@canGetAndSetFMUstate", default, skip_serializing_if = "Option::is_none")]
    pub can_get_and_set_fmu_state: Option<bool>,
    #[serde(rename = "@canSerializeFMUstate", default, skip_serializing_if = "Option::is_none")]
    pub can_serialize_fmu_state: Option<bool>,
    #[serde(rename = "@providesDirectionalDerivative", default, skip_serializing_if = "Option::is_none")]
    pub provides_directional_derivative: Option<bool>,
}

/// `<CoSimulation>`: the capability flags of section 4.3.1.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
    #[serde(rename = "@needsExecutionTool", default, skip_serializing_if = "Option::is_none")]
    pub needs_execution_tool: Option<bool>,
    #[serde(rename = "@canHandleVariableCommunicationStepSize", default, skip_serializing_if = "Option::is_none")]
    pub can_handle_variable_communication_step_size: Option<bool>,
    #[serde(rename = "@canInterpolateInputs", default, skip_serializing_if = "Option::is_none")]
    pub can_interpolate_inputs: Option<bool>,
    #[serde(rename = "@maxOutputDerivativeOrder", default, skip_serializing_if = "Option::is_none")]
    pub max_output_derivative_order: Option<u32>,
    #[serde(rename = "@canRunAsynchronuously", default, skip_serializing_if = "Option::is_none")]
    pub can_run_asynchronuously: Option<bool>,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess", default, skip_serializing_if = "Option::is_none")]
    pub can_be_instantiated_only_once_per_process: Option<bool>,
    #[serde(rename = "@canNotUseMemoryManagementFunctions", default, skip_serializing_if = "Option::is_none")]
    pub can_not_use_memory_management_functions: Option<bool>,
    #[serde(rename = "@canGetAndSetFMUstate", default, skip_serializing_if = "Option::is_none")]
    pub can_get_and_set_fmu_state: Option<bool>,
    #[serde(rename = "@canSerializeFMUstate", default, skip_serializing_if = "Option::is_none")]
    pub can_serialize_fmu_state: Option<bool>,
    #[serde(rename = "@providesDirectionalDerivative", default, skip_serializing_if = "Option::is_none")]
    pub provides_directional_derivative: Option<bool>,
}

/// What `<ModelExchange>` and `<CoSimulation>` share, for code that reads
/// either.
pub trait Capabilities {
    fn model_identifier(&self) -> &str;
    fn can_get_and_set_fmu_state(&self) -> bool;
    fn can_serialize_fmu_state(&self) -> bool;
    fn can_be_instantiated_only_once_per_process(&self) -> bool;
    fn can_not_use_memory_management_functions(&self) -> bool;
    fn needs_execution_tool(&self) -> bool;
}

macro_rules! capabilities {
    ($t:ty) => {
        impl Capabilities for $t {
            fn model_identifier(&self) -> &str {
                &self.model_identifier
            }
            fn can_get_and_set_fmu_state(&self) -> bool {
                self.can_get_and_set_fmu_state.unwrap_or(false)
            }
            fn can_serialize_fmu_state(&self) -> bool {
                self.can_serialize_fmu_state.unwrap_or(false)
            }
            fn can_be_instantiated_only_once_per_process(&self) -> bool {
                self.can_be_instantiated_only_once_per_process.unwrap_or(false)
            }
            fn can_not_use_memory_management_functions(&self) -> bool {
                self.can_not_use_memory_management_functions.unwrap_or(false)
            }
            fn needs_execution_tool(&self) -> bool {
                self.needs_execution_tool.unwrap_or(false)
            }
        }
    };
}
capabilities!(ModelExchange);
capabilities!(CoSimulation);

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct UnitDefinitions {
    #[serde(rename = "Unit", default)]
    pub units: Vec<Unit>,
}

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Unit {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "BaseUnit", default, skip_serializing_if = "Option::is_none")]
    pub base_unit: Option<BaseUnit>,
    #[serde(rename = "DisplayUnit", default, skip_serializing_if = "Vec::is_empty")]
    pub display_units: Vec<DisplayUnit>,
}

/// SI exponents; `None` where the exponent is 0 (the schema default).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct BaseUnit {
    #[serde(rename = "@kg", default, skip_serializing_if = "Option::is_none")]
    pub kg: Option<i32>,
    #[serde(rename = "@m", default, skip_serializing_if = "Option::is_none")]
    pub m: Option<i32>,
    #[serde(rename = "@s", default, skip_serializing_if = "Option::is_none")]
    pub s: Option<i32>,
    #[serde(rename = "@A", default, skip_serializing_if = "Option::is_none")]
    pub a: Option<i32>,
    #[serde(rename = "@K", default, skip_serializing_if = "Option::is_none")]
    pub k: Option<i32>,
    #[serde(rename = "@mol", default, skip_serializing_if = "Option::is_none")]
    pub mol: Option<i32>,
    #[serde(rename = "@cd", default, skip_serializing_if = "Option::is_none")]
    pub cd: Option<i32>,
    #[serde(rename = "@rad", default, skip_serializing_if = "Option::is_none")]
    pub rad: Option<i32>,
    #[serde(rename = "@factor", default, skip_serializing_if = "Option::is_none", serialize_with = "real_opt")]
    pub factor: Option<f64>,
    #[serde(rename = "@offset", default, skip_serializing_if = "Option::is_none", serialize_with = "real_opt")]
    pub offset: Option<f64>,
}

impl BaseUnit {
    /// From exponents (kg, m, s, A, K, mol, cd, rad); zeros are left out.
    pub fn from_exponents(e: [i32; 8]) -> BaseUnit {
        let nz = |v: i32| (v != 0).then_some(v);
        BaseUnit {
            kg: nz(e[0]),
            m: nz(e[1]),
            s: nz(e[2]),
            a: nz(e[3]),
            k: nz(e[4]),
            mol: nz(e[5]),
            cd: nz(e[6]),
            rad: nz(e[7]),
            factor: None,
            offset: None,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct DisplayUnit {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@factor", default, skip_serializing_if = "Option::is_none", serialize_with = "real_opt")]
    pub factor: Option<f64>,
    #[serde(rename = "@offset", default, skip_serializing_if = "Option::is_none", serialize_with = "real_opt")]
    pub offset: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct TypeDefinitions {
    #[serde(rename = "SimpleType", default)]
    pub simple_types: Vec<SimpleType>,
}

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct SimpleType {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@description", default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    // The type element: one of five (fields, not an enum, so that reading
    // ignores `<Annotations>` beside it and the strict reader can say what
    // is there; serde's flatten does not work with quick-xml's numbers).
    #[serde(rename = "Real", default, skip_serializing_if = "Option::is_none")]
    pub real: Option<Box<RealType>>,
    #[serde(rename = "Integer", default, skip_serializing_if = "Option::is_none")]
    pub integer: Option<Box<IntegerType>>,
    #[serde(rename = "Boolean", default, skip_serializing_if = "Option::is_none")]
    pub boolean: Option<Box<BooleanType>>,
    #[serde(rename = "String", default, skip_serializing_if = "Option::is_none")]
    pub string: Option<Box<StringType>>,
    #[serde(rename = "Enumeration", default, skip_serializing_if = "Option::is_none")]
    pub enumeration: Option<Box<EnumerationType>>,
}

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct LogCategories {
    #[serde(rename = "Category", default)]
    pub categories: Vec<Category>,
}

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Category {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@description", default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
}

#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct DefaultExperiment {
    #[serde(rename = "@startTime", default, skip_serializing_if = "Option::is_none", serialize_with = "real_opt")]
    pub start_time: Option<f64>,
    #[serde(rename = "@stopTime", default, skip_serializing_if = "Option::is_none", serialize_with = "real_opt")]
    pub stop_time: Option<f64>,
    #[serde(rename = "@tolerance", default, skip_serializing_if = "Option::is_none", serialize_with = "real_opt")]
    pub tolerance: Option<f64>,
    #[serde(rename = "@stepSize", default, skip_serializing_if = "Option::is_none", serialize_with = "real_opt")]
    pub step_size: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ModelVariables {
    #[serde(rename = "ScalarVariable", default)]
    pub variables: Vec<ScalarVariable>,
}

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ScalarVariable {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
    #[serde(rename = "@description", default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    #[serde(rename = "@causality", default, skip_serializing_if = "Option::is_none")]
    pub causality: Option<Causality>,
    #[serde(rename = "@variability", default, skip_serializing_if = "Option::is_none")]
    pub variability: Option<Variability>,
    #[serde(rename = "@initial", default, skip_serializing_if = "Option::is_none")]
    pub initial: Option<Initial>,
    #[serde(rename = "@canHandleMultipleSetPerTimeInstant", default, skip_serializing_if = "Option::is_none")]
    pub can_handle_multiple_set_per_time_instant: Option<bool>,
    // The type element, as in SimpleType; boxed, since a variable has one
    // of the five (a model description may hold 10^5 variables).
    #[serde(rename = "Real", default, skip_serializing_if = "Option::is_none")]
    pub real: Option<Box<RealType>>,
    #[serde(rename = "Integer", default, skip_serializing_if = "Option::is_none")]
    pub integer: Option<Box<IntegerType>>,
    #[serde(rename = "Boolean", default, skip_serializing_if = "Option::is_none")]
    pub boolean: Option<Box<BooleanType>>,
    #[serde(rename = "String", default, skip_serializing_if = "Option::is_none")]
    pub string: Option<Box<StringType>>,
    #[serde(rename = "Enumeration", default, skip_serializing_if = "Option::is_none")]
    pub enumeration: Option<Box<EnumerationType>>,
}

/// A view of the type element of a ScalarVariable or SimpleType: exactly
/// one is present in a valid file.
#[derive(Debug, Clone, Copy, Default)]
pub struct TypeElements<'a> {
    pub real: Option<&'a RealType>,
    pub integer: Option<&'a IntegerType>,
    pub boolean: Option<&'a BooleanType>,
    pub string: Option<&'a StringType>,
    pub enumeration: Option<&'a EnumerationType>,
}

macro_rules! type_elements {
    ($t:ty) => {
        impl $t {
            pub fn ty(&self) -> TypeElements<'_> {
                TypeElements {
                    real: self.real.as_deref(),
                    integer: self.integer.as_deref(),
                    boolean: self.boolean.as_deref(),
                    string: self.string.as_deref(),
                    enumeration: self.enumeration.as_deref(),
                }
            }
        }
    };
}
type_elements!(ScalarVariable);
type_elements!(SimpleType);

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct RealType {
    #[serde(rename = "@declaredType", default, skip_serializing_if = "Option::is_none")]
    pub declared_type: Option<String>,
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    #[serde(rename = "@unit", default, skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
    #[serde(rename = "@displayUnit", default, skip_serializing_if = "Option::is_none")]
    pub display_unit: Option<String>,
    #[serde(rename = "@relativeQuantity", default, skip_serializing_if = "Option::is_none")]
    pub relative_quantity: Option<bool>,
    #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none", serialize_with = "real_opt")]
    pub start: Option<f64>,
    #[serde(rename = "@min", default, skip_serializing_if = "Option::is_none", serialize_with = "real_opt")]
    pub min: Option<f64>,
    #[serde(rename = "@max", default, skip_serializing_if = "Option::is_none", serialize_with = "real_opt")]
    pub max: Option<f64>,
    #[serde(rename = "@nominal", default, skip_serializing_if = "Option::is_none", serialize_with = "real_opt")]
    pub nominal: Option<f64>,
    #[serde(rename = "@unbounded", default, skip_serializing_if = "Option::is_none")]
    pub unbounded: Option<bool>,
    /// 1-based index of the state this variable is the derivative of.
    #[serde(rename = "@derivative", default, skip_serializing_if = "Option::is_none")]
    pub derivative: Option<u32>,
    #[serde(rename = "@reinit", default, skip_serializing_if = "Option::is_none")]
    pub reinit: Option<bool>,
}

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct IntegerType {
    #[serde(rename = "@declaredType", default, skip_serializing_if = "Option::is_none")]
    pub declared_type: Option<String>,
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none")]
    pub start: Option<i32>,
    #[serde(rename = "@min", default, skip_serializing_if = "Option::is_none")]
    pub min: Option<i32>,
    #[serde(rename = "@max", default, skip_serializing_if = "Option::is_none")]
    pub max: Option<i32>,
}

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct BooleanType {
    #[serde(rename = "@declaredType", default, skip_serializing_if = "Option::is_none")]
    pub declared_type: Option<String>,
    #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none", deserialize_with = "xs_bool_opt")]
    pub start: Option<bool>,
}

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct StringType {
    #[serde(rename = "@declaredType", default, skip_serializing_if = "Option::is_none")]
    pub declared_type: Option<String>,
    #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none")]
    pub start: Option<String>,
}

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct EnumerationType {
    #[serde(rename = "@declaredType", default, skip_serializing_if = "Option::is_none")]
    pub declared_type: Option<String>,
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none")]
    pub start: Option<i32>,
    #[serde(rename = "@min", default, skip_serializing_if = "Option::is_none")]
    pub min: Option<i32>,
    #[serde(rename = "@max", default, skip_serializing_if = "Option::is_none")]
    pub max: Option<i32>,
    /// In a SimpleType: the items.
    #[serde(rename = "Item", default, skip_serializing_if = "Vec::is_empty")]
    pub items: Vec<Item>,
}

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Item {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@value")]
    pub value: i32,
    #[serde(rename = "@description", default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
}

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ModelStructure {
    #[serde(rename = "Outputs", default, skip_serializing_if = "Option::is_none")]
    pub outputs: Option<Unknowns>,
    #[serde(rename = "Derivatives", default, skip_serializing_if = "Option::is_none")]
    pub derivatives: Option<Unknowns>,
    #[serde(rename = "InitialUnknowns", default, skip_serializing_if = "Option::is_none")]
    pub initial_unknowns: Option<Unknowns>,
}

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Unknowns {
    #[serde(rename = "Unknown", default)]
    pub unknowns: Vec<Unknown>,
}

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Unknown {
    /// 1-based index into ModelVariables.
    #[serde(rename = "@index")]
    pub index: u32,
    /// `None`: depends on everything; `Some(empty)`: on nothing.
    #[serde(
        rename = "@dependencies",
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "list_opt",
        deserialize_with = "index_list_opt"
    )]
    pub dependencies: Option<Vec<u32>>,
    #[serde(
        rename = "@dependenciesKind",
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "list_opt",
        deserialize_with = "kind_list_opt"
    )]
    pub dependencies_kind: Option<Vec<DependencyKind>>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DependencyKind {
    Dependent,
    Constant,
    Fixed,
    Tunable,
    Discrete,
}

impl DependencyKind {
    pub(crate) fn from_xml(s: &str) -> Option<Self> {
        Some(match s {
            "dependent" => DependencyKind::Dependent,
            "constant" => DependencyKind::Constant,
            "fixed" => DependencyKind::Fixed,
            "tunable" => DependencyKind::Tunable,
            "discrete" => DependencyKind::Discrete,
            _ => return None,
        })
    }

    fn xml_name(self) -> &'static str {
        match self {
            DependencyKind::Dependent => "dependent",
            DependencyKind::Constant => "constant",
            DependencyKind::Fixed => "fixed",
            DependencyKind::Tunable => "tunable",
            DependencyKind::Discrete => "discrete",
        }
    }
}

impl std::fmt::Display for DependencyKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.xml_name())
    }
}

// ---------------------------------------------------------------------------
// Attribute text

fn real_opt<S: Serializer>(v: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
    match v {
        Some(x) => s.serialize_str(&format_real(*x)),
        None => s.serialize_none(),
    }
}

fn list_opt<S: Serializer, T: std::fmt::Display>(v: &Option<Vec<T>>, s: S) -> Result<S::Ok, S::Error> {
    match v {
        Some(items) => s.serialize_str(&items.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(" ")),
        None => s.serialize_none(),
    }
}

fn index_list_opt<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Vec<u32>>, D::Error> {
    let text = String::deserialize(d)?;
    text.split_whitespace()
        .map(|t| t.parse::<u32>().map_err(|_| serde::de::Error::custom(format!("dependency `{t}` is not an index"))))
        .collect::<Result<Vec<_>, _>>()
        .map(Some)
}

fn kind_list_opt<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Vec<DependencyKind>>, D::Error> {
    let text = String::deserialize(d)?;
    text.split_whitespace()
        .map(|t| {
            DependencyKind::from_xml(t)
                .ok_or_else(|| serde::de::Error::custom(format!("`{t}` is not a dependenciesKind")))
        })
        .collect::<Result<Vec<_>, _>>()
        .map(Some)
}

fn xs_bool_opt<'de, D: Deserializer<'de>>(d: D) -> Result<Option<bool>, D::Error> {
    let text = String::deserialize(d)?;
    variables::parse_bool(&text).map(Some).ok_or_else(|| serde::de::Error::custom(format!("`{text}` is not a boolean")))
}

// ---------------------------------------------------------------------------
// Reading and writing

#[derive(Debug, Clone, PartialEq)]
pub struct ReadError(pub(crate) String);

impl std::fmt::Display for ReadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ReadError {}

impl ModelDescription {
    /// Read leniently: unknown elements and attributes are ignored.
    /// A DTD must be refused before this (see `mgfmu-import`'s unpacker).
    /// ModelVariables and ModelStructure are read by a hand-written event
    /// reader that keeps the serde derive's rules (see `lenient.rs`); errors
    /// there name the line and the variable.
    pub fn from_xml(text: &str) -> Result<ModelDescription, ReadError> {
        crate::lenient::read(text)
    }

    /// The serde derive's reading of the whole document: what
    /// [`ModelDescription::from_xml`] is tested to agree with (it is several
    /// times slower on large files).
    pub fn from_xml_serde(text: &str) -> Result<ModelDescription, ReadError> {
        crate::lenient::serde_read(text)
    }

    /// The document, UTF-8, two-space indented.
    pub fn to_xml(&self) -> String {
        let mut body = String::new();
        let mut ser = quick_xml::se::Serializer::new(&mut body);
        ser.indent(' ', 2);
        // Serializing plain structs into a String cannot fail; an empty
        // document would fail every reader.
        if self.serialize(ser).is_err() {
            body.clear();
        }
        format!("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{body}\n")
    }

    pub fn variables(&self) -> &[ScalarVariable] {
        &self.model_variables.variables
    }

    /// The variable at a 1-based ModelStructure index.
    pub fn variable_at(&self, index: u32) -> Option<&ScalarVariable> {
        (index as usize).checked_sub(1).and_then(|i| self.variables().get(i))
    }

    pub fn structured_names(&self) -> bool {
        self.variable_naming_convention == Some(NamingConvention::Structured)
    }

    pub fn units(&self) -> &[Unit] {
        self.unit_definitions.as_ref().map_or(&[], |u| &u.units)
    }

    pub fn simple_types(&self) -> &[SimpleType] {
        self.type_definitions.as_ref().map_or(&[], |t| &t.simple_types)
    }

    pub fn log_category_names(&self) -> Vec<&str> {
        self.log_categories.as_ref().map_or(Vec::new(), |l| l.categories.iter().map(|c| c.name.as_str()).collect())
    }
}

impl TypeElements<'_> {
    /// The base type of the one element present (the first, if several).
    pub fn base_type(&self) -> Option<BaseType> {
        if self.real.is_some() {
            Some(BaseType::Real)
        } else if self.integer.is_some() {
            Some(BaseType::Integer)
        } else if self.boolean.is_some() {
            Some(BaseType::Boolean)
        } else if self.string.is_some() {
            Some(BaseType::String)
        } else if self.enumeration.is_some() {
            Some(BaseType::Enumeration)
        } else {
            None
        }
    }

    pub fn declared_type(&self) -> Option<&str> {
        None.or(self.real.and_then(|t| t.declared_type.as_deref()))
            .or(self.integer.and_then(|t| t.declared_type.as_deref()))
            .or(self.boolean.and_then(|t| t.declared_type.as_deref()))
            .or(self.string.and_then(|t| t.declared_type.as_deref()))
            .or(self.enumeration.and_then(|t| t.declared_type.as_deref()))
    }

    pub fn unit(&self) -> Option<&str> {
        self.real.and_then(|r| r.unit.as_deref())
    }

    /// A numeric start value as f64 (Booleans 0/1); `None` when there is
    /// none or the variable is a String.
    pub fn start_f64(&self) -> Option<f64> {
        if let Some(r) = &self.real {
            r.start
        } else if let Some(i) = &self.integer {
            i.start.map(f64::from)
        } else if let Some(b) = &self.boolean {
            b.start.map(|b| if b { 1.0 } else { 0.0 })
        } else if let Some(e) = &self.enumeration {
            e.start.map(f64::from)
        } else {
            None
        }
    }

    /// (min, max) as f64, for Real, Integer and Enumeration.
    pub fn bounds(&self) -> (Option<f64>, Option<f64>) {
        if let Some(r) = &self.real {
            (r.min, r.max)
        } else if let Some(i) = &self.integer {
            (i.min.map(f64::from), i.max.map(f64::from))
        } else if let Some(e) = &self.enumeration {
            (e.min.map(f64::from), e.max.map(f64::from))
        } else {
            (None, None)
        }
    }
}

impl ScalarVariable {
    pub fn base_type(&self) -> Option<BaseType> {
        self.ty().base_type()
    }

    /// Causality with the schema default (local).
    pub fn causality(&self) -> Causality {
        self.causality.unwrap_or(Causality::DEFAULT)
    }

    /// Variability with the schema default (continuous).
    pub fn variability(&self) -> Variability {
        self.variability.unwrap_or(Variability::DEFAULT)
    }

    /// The effective initial: as written, or the table's default.
    pub fn initial(&self) -> Option<Initial> {
        variables::effective_initial(self.causality(), self.variability(), self.initial)
    }

    pub fn settable_before_init(&self) -> bool {
        variables::settable_before_init(self.causality(), self.variability(), self.initial())
    }

    pub fn settable_during_run(&self) -> bool {
        variables::settable_during_run(self.causality(), self.variability())
    }

    pub fn derivative(&self) -> Option<u32> {
        self.real.as_ref().and_then(|r| r.derivative)
    }
}

impl ModelStructure {
    pub fn outputs(&self) -> &[Unknown] {
        self.outputs.as_ref().map_or(&[], |u| &u.unknowns)
    }

    pub fn derivatives(&self) -> &[Unknown] {
        self.derivatives.as_ref().map_or(&[], |u| &u.unknowns)
    }

    pub fn initial_unknowns(&self) -> &[Unknown] {
        self.initial_unknowns.as_ref().map_or(&[], |u| &u.unknowns)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SAMPLE: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="m" guid="{1}" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="m" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="1">
    <SourceFiles><File name="a.c"/></SourceFiles>
  </CoSimulation>
  <UnitDefinitions><Unit name="rad/s"><BaseUnit s="-1" rad="1"/><DisplayUnit name="rpm" factor="9.55"/></Unit></UnitDefinitions>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <VendorAnnotations><Tool name="x"><y/></Tool></VendorAnnotations>
  <ModelVariables>
    <ScalarVariable name="u[1]" valueReference="0" causality="input"><Real start="1" unit="rad/s"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="1" causality="output"><Real/><Annotations><Tool name="t"/></Annotations></ScalarVariable>
    <ScalarVariable name="k" valueReference="2" causality="parameter" variability="fixed"><Integer start="3"/></ScalarVariable>
    <ScalarVariable name="on" valueReference="3" causality="parameter" variability="tunable"><Boolean start="1"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="2" dependencies="1" dependenciesKind="dependent"/></Outputs>
    <InitialUnknowns><Unknown index="2" dependencies=""/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"#;

    #[test]
    fn reads_other_tools_files_leniently() {
        let md = ModelDescription::from_xml(SAMPLE).unwrap();
        assert_eq!(md.guid, "{1}");
        let cs = md.co_simulation.as_ref().unwrap();
        assert!(cs.can_get_and_set_fmu_state());
        assert_eq!(md.variables().len(), 4);
        assert_eq!(md.variables()[0].causality(), Causality::Input);
        assert_eq!(md.variables()[0].ty().start_f64(), Some(1.0));
        assert_eq!(md.variables()[1].base_type(), Some(BaseType::Real));
        assert_eq!(md.variables()[1].initial(), Some(Initial::Calculated));
        assert_eq!(md.variables()[2].integer.as_ref().unwrap().start, Some(3));
        assert_eq!(md.variables()[3].boolean.as_ref().unwrap().start, Some(true));
        assert!(md.variables()[3].settable_during_run());
        assert_eq!(md.model_structure.outputs()[0].dependencies, Some(vec![1]));
        assert_eq!(md.model_structure.initial_unknowns()[0].dependencies, Some(vec![]));
        assert_eq!(md.units()[0].display_units[0].factor, Some(9.55));
        assert_eq!(md.default_experiment.unwrap().stop_time, Some(1.0));
    }

    #[test]
    fn writes_what_it_reads() {
        let md = ModelDescription::from_xml(SAMPLE).unwrap();
        let xml = md.to_xml();
        assert!(xml.contains(r#"<Real unit="rad/s" start="1.0"/>"#), "{xml}");
        assert!(xml.contains(r#"<Boolean start="true"/>"#), "{xml}");
        assert!(xml.contains(r#"<Unknown index="2" dependencies="1" dependenciesKind="dependent"/>"#), "{xml}");
        assert!(xml.contains(r#"<BaseUnit s="-1" rad="1"/>"#), "{xml}");
        assert_eq!(ModelDescription::from_xml(&xml).unwrap(), md);
    }
}
