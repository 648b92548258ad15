//! Cost of one `do_step` of the attack model itself (no FMI layer), for the
//! pass-through and with every attack kind and both LTI attacks in force:
//! `cargo bench -p mgfmu-attack --bench step_cost`. Prints figures only.

use mgfmu_attack::AttackModel;
use mgfmu_model::fmi2::BaseType;
use mgfmu_model::{Built, SimModel, Values, VariableTable, VecLog};
use mgfmu_system::{Kind, ModelConfig, System};
use std::time::Instant;

/// Set a Real, Integer or Boolean variable by name from a number.
fn set(table: &VariableTable, values: &mut Values, name: &str, v: f64) {
    let var = table.by_name(name).unwrap_or_else(|| panic!("no variable {name}"));
    match var.ty {
        BaseType::Real => values.set(table.vr::<f64>(name).expect(name), v),
        BaseType::Integer => values.set(table.vr::<i32>(name).expect(name), v as i32),
        BaseType::Boolean => values.set(table.vr::<bool>(name).expect(name), v != 0.0),
        other => panic!("{name}: no {other:?} variables are set here"),
    }
}

fn per_step(label: &str, configure: impl Fn(&VariableTable, &mut Values)) {
    let ModelConfig::Attack(config) =
        mgfmu_system::resolve::resolve_one(&System::reference(), Kind::Attack).expect("resolve")
    else {
        unreachable!("resolve_one(Attack) gives the attack model's configuration")
    };
    let Built { mut model, table, .. } = AttackModel::build(&config).expect("attack model");
    let mut values = table.start_values();
    configure(&table, &mut values);
    let mut log = VecLog::default();
    model.initialize(&mut values, 0.0, &mut log).expect("initialize");
    let h = 1e-4;
    let n = 100_000;
    let inputs: Vec<_> = (1..=4)
        .flat_map(|j| [format!("tx[{j}].omega"), format!("tx[{j}].mP_P")])
        .map(|s| table.vr::<f64>(&s).expect("a Real input"))
        .collect();
    let t0 = Instant::now();
    for k in 0..n {
        for (m, &vr) in inputs.iter().enumerate() {
            values.set(vr, 314.0 + 1e-3 * ((k + m) % 7) as f64);
        }
        model.do_step(&mut values, k as f64 * h, h, &mut log).expect("step");
    }
    let dt = t0.elapsed();
    println!("{label}: {:.3} us per do_step ({n} steps of {h} s)", dt.as_secs_f64() * 1e6 / n as f64);
}

fn main() {
    per_step("pass-through", |_, _| {});
    per_step("all kinds + both LTI attacks in force", |t, v| {
        let links = System::reference().communication.directed_links();
        for (l, (i, j)) in links.iter().enumerate() {
            for sig in ["omega", "mP_P"] {
                let p = format!("link[{i},{j}].{sig}");
                let kind = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 7.0][l];
                set(t, v, &format!("{p}.kind"), kind);
                set(t, v, &format!("{p}.magnitude"), 0.1);
                set(t, v, &format!("{p}.delay"), 0.05);
                set(t, v, &format!("{p}.window"), 0.5);
                set(t, v, &format!("{p}.t_start"), 1.0);
            }
        }
        for j in 1..=4 {
            set(t, v, &format!("sender[{j}].omega.kind"), 4.0);
            set(t, v, &format!("sender[{j}].omega.magnitude"), 0.05);
        }
        for sig in ["omega", "mP_P"] {
            set(t, v, &format!("lti.{sig}.t_start"), 0.5);
            for k in 1..=4 {
                set(t, v, &format!("lti.{sig}.on[{k}]"), 1.0);
            }
        }
    });
}
