//! The `modelDescription.xml` of a model and the GUID that ties it to the
//! binary, both derived from the variable table.
//!
//! The XML states the co-simulation capabilities the export layer really
//! has: variable communication step size, FMU state get/set and
//! serialization; no input interpolation, no output derivatives, no
//! directional derivatives, no asynchronous stepping. A model with Model
//! Exchange also gets `<ModelExchange>` (same modelIdentifier: one binary
//! serves both), `derivative="..."` on its state derivatives, and
//! `<Derivatives>` with their dependencies.

use crate::model::ModelInfo;
use crate::table::{Variable, VariableTable};
use crate::values::Start;
use mgfmu_fmi2::md::{self, ModelDescription, NamingConvention, ScalarVariable, Unknown, Unknowns};
use mgfmu_fmi2::{variables, BaseType, Causality, Initial};

/// The log categories the export layer understands (`fmi2SetDebugLogging`).
const LOG_CATEGORIES: &[(&str, &str)] = &[
    ("logStatusWarning", "Warnings from the model (fmi2Warning)"),
    ("logStatusError", "Errors: rejected calls and failed steps (fmi2Error)"),
    ("logStatusFatal", "Fatal errors (fmi2Fatal)"),
    ("logEvents", "Model events: attack onsets, alarms, link isolation"),
    ("logCalls", "Every fmi2 function call with its arguments"),
    ("logAll", "Everything above"),
];

pub const GENERATION_TOOL: &str = concat!("mgfmu ", env!("CARGO_PKG_VERSION"));
const VERSION: &str = env!("CARGO_PKG_VERSION");

/// The GUID of a model: a hash of its kind, identifier and complete
/// variable table (names, types, causalities, starts, units, bounds), so an
/// FMU whose resources were edited or whose XML belongs to another build is
/// refused at `fmi2Instantiate`. Nominals and derivative dependencies too:
/// they are in the XML.
///
/// The hash is xxh3-128 of a binary encoding of the table ([`TableHash`]).
/// Every `fmi2Instantiate` computes it again; at 1024 DGs the attack FMU's
/// 104,116 variables took 47 ms as two byte-serial FNV-1a lanes over the
/// table's JSON, 20 ms as xxh3 over the JSON, 4 ms now (issue 13).
pub fn guid(info: &ModelInfo, table: &VariableTable) -> String {
    let mut h = TableHash::default();
    h.text(info.kind);
    h.text(&info.model_identifier);
    for v in table.iter() {
        h.variable(v);
    }
    let x = h.finish();
    let (a, b) = ((x >> 64) as u64, x as u64);
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        a >> 32,
        (a >> 16) & 0xffff,
        a & 0xffff,
        b >> 48,
        b & 0xffff_ffff_ffff
    )
}

/// The encoding the GUID hashes: texts end with 0xFF (a byte UTF-8 never
/// has), numbers are little-endian (f64 by its bits), an absent optional
/// field is 0 and a present one 1 and its value; enums by their XML names.
/// It is part of what a GUID means: changing it changes every GUID.
struct TableHash {
    hasher: twox_hash::XxHash3_128,
    buf: Vec<u8>,
}

impl Default for TableHash {
    fn default() -> Self {
        TableHash { hasher: twox_hash::XxHash3_128::new(), buf: Vec::with_capacity(1 << 16) }
    }
}

impl TableHash {
    fn text(&mut self, s: &str) {
        self.buf.extend_from_slice(s.as_bytes());
        self.buf.push(0xff);
    }

    fn opt<T>(&mut self, x: Option<T>, put: impl FnOnce(&mut Self, T)) {
        match x {
            None => self.buf.push(0),
            Some(x) => {
                self.buf.push(1);
                put(self, x);
            }
        }
    }

    fn f64(&mut self, x: f64) {
        self.buf.extend_from_slice(&x.to_bits().to_le_bytes());
    }

    fn u32(&mut self, x: u32) {
        self.buf.extend_from_slice(&x.to_le_bytes());
    }

    fn variable(&mut self, v: &Variable) {
        self.text(&v.name);
        self.u32(v.vr);
        self.text(v.ty.name());
        self.text(v.causality.xml_name());
        self.text(v.variability.xml_name());
        self.opt(v.initial, |h, i| h.text(i.xml_name()));
        self.buf.push(u8::from(v.initial_explicit));
        self.opt(v.start.as_ref(), |h, s| match s {
            Start::Real(x) => {
                h.buf.push(b'r');
                h.f64(*x);
            }
            Start::Integer(i) => {
                h.buf.push(b'i');
                h.buf.extend_from_slice(&i.to_le_bytes());
            }
            Start::Boolean(b) => h.buf.extend_from_slice(&[b'b', u8::from(*b)]),
            Start::String(s) => {
                h.buf.push(b's');
                h.text(s);
            }
        });
        self.opt(v.unit.as_deref(), Self::text);
        self.text(&v.description);
        self.opt(v.min, Self::f64);
        self.opt(v.max, Self::f64);
        self.opt(v.nominal, Self::f64);
        self.opt(v.derivative_of, Self::u32);
        self.opt(v.dependencies.as_deref(), |h, deps| {
            h.u32(deps.len() as u32);
            deps.iter().for_each(|&d| h.u32(d));
        });
        if self.buf.len() >= 1 << 16 {
            self.hasher.write(&self.buf);
            self.buf.clear();
        }
    }

    fn finish(mut self) -> u128 {
        self.hasher.write(&self.buf);
        self.hasher.finish_128()
    }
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
        "A/s" => [0, 0, -1, 1, 0, 0, 0, 0],
        "var/s" => [1, 2, -4, 0, 0, 0, 0, 0],
        _ => return None,
    })
}

fn scalar_variable(v: &Variable) -> ScalarVariable {
    let (lo, hi) = (v.min, v.max);
    let mut sv = ScalarVariable {
        name: v.name.clone(),
        value_reference: v.vr,
        description: (!v.description.is_empty()).then(|| v.description.to_string()),
        causality: Some(v.causality),
        variability: Some(v.variability),
        initial: if v.initial_explicit { v.initial } else { None },
        ..Default::default()
    };
    match (v.ty, &v.start) {
        (BaseType::Real, start) => {
            sv.real = Some(Box::new(md::RealType {
                unit: v.unit.as_deref().map(str::to_string),
                start: start.as_ref().and_then(Start::as_f64),
                min: lo,
                max: hi,
                nominal: v.nominal,
                // ScalarVariable indices are 1-based, value references 0-based.
                derivative: v.derivative_of.map(|s| s + 1),
                ..Default::default()
            }))
        }
        (BaseType::Integer | BaseType::Enumeration, start) => {
            sv.integer = Some(Box::new(md::IntegerType {
                start: start.as_ref().and_then(Start::as_f64).map(|x| x as i32),
                min: lo.map(|x| x as i32),
                max: hi.map(|x| x as i32),
                ..Default::default()
            }))
        }
        (BaseType::Boolean, start) => {
            sv.boolean = Some(Box::new(md::BooleanType {
                start: start.as_ref().and_then(Start::as_f64).map(|x| x != 0.0),
                ..Default::default()
            }))
        }
        (BaseType::String, start) => {
            let start = match start {
                Some(Start::String(s)) => Some(s.clone()),
                _ => None,
            };
            sv.string = Some(Box::new(md::StringType { start, ..Default::default() }))
        }
    }
    sv
}

/// The complete model description of a model.
pub fn model_description(info: &ModelInfo, table: &VariableTable) -> ModelDescription {
    let units: Vec<md::Unit> = table
        .iter()
        .filter(|v| v.ty == BaseType::Real)
        .filter_map(|v| v.unit.as_deref())
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .map(|name| md::Unit {
            name: name.to_string(),
            base_unit: base_unit(name).map(md::BaseUnit::from_exponents),
            display_units: Vec::new(),
        })
        .collect();
    // ScalarVariable indices are 1-based in ModelStructure.
    let index_of = |pred: &dyn Fn(&Variable) -> bool| -> Option<Unknowns> {
        let unknowns: Vec<Unknown> = table
            .iter()
            .enumerate()
            .filter(|(_, v)| pred(v))
            .map(|(i, _)| Unknown { index: i as u32 + 1, ..Default::default() })
            .collect();
        (!unknowns.is_empty()).then_some(Unknowns { unknowns })
    };
    let de = &info.default_experiment;
    let states = table.states();
    let derivatives: Vec<Unknown> = states
        .iter()
        .map(|&(_, d)| Unknown {
            index: d + 1,
            dependencies: table
                .get(d)
                .and_then(|v| v.dependencies.as_ref())
                .map(|k| k.iter().map(|vr| vr + 1).collect()),
            ..Default::default()
        })
        .collect();
    // Section 2.2.8 (c): states and state derivatives with initial approx
    // or calculated are initial unknowns too.
    let calculated =
        |vr: u32| table.get(vr).is_some_and(|v| matches!(v.initial, Some(Initial::Approx | Initial::Calculated)));
    let mut initial: Vec<u32> = table
        .iter()
        .filter(|v| variables::is_initial_unknown(v.causality, v.initial))
        .map(|v| v.vr)
        .chain(states.iter().flat_map(|&(s, d)| [s, d]).filter(|&vr| calculated(vr)))
        .collect();
    initial.sort_unstable();
    initial.dedup();
    let initial_unknowns = (!initial.is_empty()).then(|| Unknowns {
        unknowns: initial.iter().map(|&vr| Unknown { index: vr + 1, ..Default::default() }).collect(),
    });
    let model_exchange = info.model_exchange.map(|_| md::ModelExchange {
        model_identifier: info.model_identifier.clone(),
        needs_execution_tool: Some(false),
        // fmi2CompletedIntegratorStep has nothing to do in these models.
        completed_integrator_step_not_needed: Some(true),
        can_be_instantiated_only_once_per_process: Some(false),
        can_not_use_memory_management_functions: Some(true),
        can_get_and_set_fmu_state: Some(true),
        can_serialize_fmu_state: Some(true),
        provides_directional_derivative: Some(false),
    });
    ModelDescription {
        fmi_version: "2.0".into(),
        model_name: info.model_name.clone(),
        guid: guid(info, table),
        description: Some(info.description.clone()),
        version: Some(VERSION.into()),
        generation_tool: Some(GENERATION_TOOL.into()),
        variable_naming_convention: Some(NamingConvention::Structured),
        number_of_event_indicators: Some(info.model_exchange.map_or(0, |m| m.event_indicators as u32)),
        model_exchange,
        co_simulation: Some(md::CoSimulation {
            model_identifier: info.model_identifier.clone(),
            needs_execution_tool: Some(false),
            can_handle_variable_communication_step_size: Some(true),
            can_interpolate_inputs: Some(false),
            max_output_derivative_order: Some(0),
            can_run_asynchronuously: Some(false),
            can_be_instantiated_only_once_per_process: Some(false),
            can_not_use_memory_management_functions: Some(true),
            can_get_and_set_fmu_state: Some(true),
            can_serialize_fmu_state: Some(true),
            provides_directional_derivative: Some(false),
        }),
        unit_definitions: (!units.is_empty()).then_some(md::UnitDefinitions { units }),
        log_categories: Some(md::LogCategories {
            categories: LOG_CATEGORIES
                .iter()
                .map(|&(name, description)| md::Category { name: name.into(), description: Some(description.into()) })
                .collect(),
        }),
        default_experiment: Some(md::DefaultExperiment {
            start_time: Some(de.start_time),
            stop_time: Some(de.stop_time),
            tolerance: de.tolerance,
            step_size: Some(de.step_size),
        }),
        model_variables: md::ModelVariables { variables: table.iter().map(scalar_variable).collect() },
        model_structure: md::ModelStructure {
            outputs: index_of(&|v| v.causality == Causality::Output),
            derivatives: (!derivatives.is_empty()).then_some(Unknowns { unknowns: derivatives }),
            initial_unknowns,
        },
        ..Default::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::DefaultExperiment;
    use crate::table::{Declare, TableError};
    use crate::values::Vr;

    fn sample() -> (ModelInfo, VariableTable) {
        let mut t = VariableTable::new();
        let mut d = Declare::new(&mut t);
        d.real("tx[1].omega", "sent <frequency> & \"more\"").input(314.0).unit("rad/s").add().unwrap();
        d.real("rx[2,1].omega", "received").output().unit("rad/s").add().unwrap();
        d.boolean("on", "switch").tunable(true).add().unwrap();
        d.integer("k", "kind").parameter(3).add().unwrap();
        let info = ModelInfo {
            kind: "test",
            model_name: "t".into(),
            model_identifier: "t".into(),
            description: "d".into(),
            default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 1.0, step_size: 1e-3, tolerance: None },
            model_exchange: None,
        };
        (info, t)
    }

    #[test]
    fn xml_has_the_declared_structure() {
        let (info, t) = sample();
        let xml = model_description(&info, &t).to_xml();
        assert!(xml.contains(r#"fmiVersion="2.0""#), "{xml}");
        assert!(xml.contains(r#"<Real unit="rad/s" start="314.0"/>"#), "{xml}");
        assert!(xml.contains("&lt;frequency&gt; &amp; &quot;more&quot;"), "{xml}");
        assert!(xml.contains(r#"<Boolean start="true"/>"#), "{xml}");
        assert!(xml.contains(r#"<Integer start="3"/>"#), "{xml}");
        assert!(xml.contains("<Outputs>\n      <Unknown index=\"2\"/>"), "{xml}");
        assert!(xml.contains(r#"<Unit name="rad/s">"#), "{xml}");
        assert!(xml.contains(r#"<DefaultExperiment startTime="0.0" stopTime="1.0" stepSize="0.001"/>"#), "{xml}");
        assert_eq!(ModelDescription::from_xml(&xml).unwrap(), model_description(&info, &t));
    }

    #[test]
    fn model_exchange_adds_its_element_states_and_derivatives() {
        let (mut info, mut t) = sample();
        let plain_guid = guid(&info, &t);
        let mut d = Declare::new(&mut t);
        let x = d.real("x", "a state (rad)").output().unit("rad").nominal(2.0).add().unwrap();
        let u = t.vr::<f64>("tx[1].omega").unwrap();
        let mut d = Declare::new(&mut t);
        d.derivative(x, "dx/dt (rad/s)").unit("rad/s").depends_on(vec![x.vr(), u.vr()]).add().unwrap();
        info.model_exchange = Some(crate::ModelExchangeInfo { event_indicators: 3 });
        let md = model_description(&info, &t);
        let xml = md.to_xml();
        assert!(xml.contains(r#"numberOfEventIndicators="3""#), "{xml}");
        assert!(xml.contains(r#"<ModelExchange modelIdentifier="t""#), "{xml}");
        assert!(xml.contains(r#"<CoSimulation modelIdentifier="t""#), "{xml}");
        assert!(xml.contains(r#"name="der(x)" valueReference="5""#), "{xml}");
        assert!(xml.contains(r#"<Real unit="rad/s" derivative="5"/>"#), "{xml}");
        assert!(xml.contains(r#"<Real unit="rad" nominal="2.0"/>"#), "{xml}");
        assert!(xml.contains("<Derivatives>\n      <Unknown index=\"6\" dependencies=\"1 5\"/>"), "{xml}");
        let initial: Vec<u32> = md.model_structure.initial_unknowns().iter().map(|u| u.index).collect();
        assert_eq!(initial, vec![2, 5, 6], "the output, the state (also an output) and its derivative");
        assert_eq!(t.states(), vec![(4, 5)]);
        assert_eq!(ModelDescription::from_xml(&xml).unwrap(), md);
        assert_ne!(guid(&info, &t), plain_guid);
        // A table without derivatives hashes as it always has.
        let (info0, t0) = sample();
        assert_eq!(guid(&info0, &t0), plain_guid);
    }

    #[test]
    fn derivative_declarations_are_checked() {
        let (_, mut t) = sample();
        let y = t.vr::<f64>("rx[2,1].omega").unwrap();
        let on = Vr::<f64>::new(t.vr::<bool>("on").unwrap().vr(), 0);
        let mut d = Declare::new(&mut t);
        d.derivative(y, "").unit("rad/s2").add().unwrap();
        assert!(matches!(d.derivative(y, "").add(), Err(TableError::Duplicate(_))));
        assert!(matches!(d.derivative(on, "").add(), Err(TableError::Derivative { .. })), "not a continuous Real");
        assert!(matches!(d.derivative(Vr::new(99, 0), "").add(), Err(TableError::BadName(_))), "no such state");
    }

    #[test]
    fn guid_changes_with_the_table() {
        let (info, t) = sample();
        let (_, mut t2) = sample();
        Declare::new(&mut t2).real("extra", "").output().add().unwrap();
        assert_ne!(guid(&info, &t), guid(&info, &t2));
        assert_eq!(guid(&info, &t), guid(&info, &sample().1));
        assert_eq!(guid(&info, &t).len(), 38);
    }

    /// Every field the XML states moves the GUID, also those the JSON form
    /// of the table had left out (nominal); a text cannot run into the
    /// next field (the names "ab" + "" and "a" + "b" differ).
    #[test]
    fn guid_covers_every_field() {
        let (info, base) = sample();
        let variant = |f: &dyn Fn(&mut Declare<'_>)| {
            let (_, mut t) = sample();
            f(&mut Declare::new(&mut t));
            guid(&info, &t)
        };
        let plain = variant(&|d| {
            d.real("x", "").output().add().unwrap();
        });
        let others = [
            variant(&|d| {
                d.real("x", "").output().nominal(2.0).add().unwrap();
            }),
            variant(&|d| {
                d.real("x", "").output().unit("V").add().unwrap();
            }),
            variant(&|d| {
                d.real("x", "d").output().add().unwrap();
            }),
            variant(&|d| {
                d.real("x", "").output().min(0.0).add().unwrap();
            }),
            variant(&|d| {
                d.real("x", "").output().max(0.0).add().unwrap();
            }),
            variant(&|d| {
                d.real("x", "").input(0.0).add().unwrap();
            }),
            variant(&|d| {
                d.real("x", "").input(-0.0).add().unwrap();
            }),
        ];
        for (k, g) in others.iter().enumerate() {
            assert_ne!(&plain, g, "variant {k}");
            assert!(others[k + 1..].iter().all(|h| h != g), "variant {k} collides with a later one");
        }
        assert_ne!(guid(&info, &base), plain);
        let ab = variant(&|d| {
            d.real("ab", "").output().add().unwrap();
        });
        let a_b = variant(&|d| {
            d.real("a", "b").output().add().unwrap();
        });
        assert_ne!(ab, a_b);
    }
}
