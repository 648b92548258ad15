//! Our FMUs in FMPy: `fmpy validate` reports no problem and
//! `simulate_fmu` runs each in co-simulation with its defaults, and the
//! plant and the controller in Model Exchange.

use mgfmu_system::Kind;
use mgfmu_testkit as common;

#[test]
fn fmpy_validates_every_fmu_with_zero_problems() {
    let python = common::python();
    let (_dir, fmus) = common::export(&Kind::ALL);
    for fmu in &fmus {
        let code = "import sys\nfrom fmpy.validation import validate_fmu\n\
                    problems = validate_fmu(sys.argv[1])\n\
                    print(len(problems))\nfor p in problems: print(p)";
        let (ok, out) = common::run_python(&python, code, &[fmu.to_str().unwrap()]);
        assert!(ok, "{}: {out}", fmu.display());
        assert_eq!(out.lines().next(), Some("0"), "{}: fmpy found problems:\n{out}", fmu.display());
    }
}

#[test]
fn fmpy_simulates_every_fmu_in_co_simulation() {
    let python = common::python();
    let (_dir, fmus) = common::export(&Kind::ALL);
    for fmu in &fmus {
        let code = "import sys, numpy as np\nfrom fmpy import simulate_fmu, read_model_description\n\
                    md = read_model_description(sys.argv[1])\n\
                    r = simulate_fmu(sys.argv[1], fmi_type='CoSimulation')\n\
                    names = [n for n in r.dtype.names if n != 'time']\n\
                    finite = all(np.all(np.isfinite(r[n])) for n in names)\n\
                    print(len(r), len(names), r['time'][-1], md.defaultExperiment.stopTime, finite)";
        let (ok, out) = common::run_python(&python, code, &[fmu.to_str().unwrap()]);
        assert!(ok, "{}: {out}", fmu.display());
        let last = out.lines().last().unwrap_or_default();
        let f: Vec<&str> = last.split_whitespace().collect();
        assert_eq!(f.len(), 5, "{out}");
        let rows: usize = f[0].parse().unwrap();
        let cols: usize = f[1].parse().unwrap();
        let (t_end, t_stop): (f64, f64) = (f[2].parse().unwrap(), f[3].parse().unwrap());
        assert!(rows > 10 && cols > 0, "{out}");
        assert!((t_end - t_stop).abs() < 1e-9, "ran to the default stop time: {out}");
        assert_eq!(f[4], "True", "all outputs finite: {out}");
    }
}

/// The plant and the controller in FMPy's Model Exchange (its CVode, tight
/// tolerances), alone with their default inputs: the run reaches the
/// default stop time with finite outputs, and the last outputs are those of
/// FMPy's co-simulation run to 1e-6 of each output's largest magnitude over
/// the run (co-simulation integrates with fixed RK4 substeps and its inputs
/// are constant here, so the two differ by integration error only). The
/// scale is at least the variable's nominal (1 where none is declared), as
/// the integrator's own tolerances are: the plant's angle dg[2].delta is 0 in
/// co-simulation and drifts to 1.4e-10 rad in 10 s under CVode at rtol 1e-10
/// (a frequency error of 1.4e-11 rad/s on 314 rad/s), which a plain relative
/// error would report as 0.14.
#[test]
fn fmpy_simulates_plant_and_controller_in_model_exchange() {
    let python = common::python();
    let (_dir, fmus) = common::export(&[Kind::Plant, Kind::Controller]);
    for fmu in &fmus {
        let code = "import sys, numpy as np\nfrom fmpy import simulate_fmu, read_model_description\n\
                    md = read_model_description(sys.argv[1])\n\
                    me = simulate_fmu(sys.argv[1], fmi_type='ModelExchange', solver='CVode', \
                    relative_tolerance=1e-10, output_interval=1e-2)\n\
                    cs = simulate_fmu(sys.argv[1], fmi_type='CoSimulation', output_interval=1e-2)\n\
                    names = [n for n in me.dtype.names if n != 'time']\n\
                    finite = all(np.all(np.isfinite(me[n])) for n in names)\n\
                    reals = [n for n in names if me[n].dtype.kind == 'f']\n\
                    same = all(me[n][-1] == cs[n][-1] for n in names if n not in reals)\n\
                    nominal = {v.name: float(v.nominal or 1.0) for v in md.modelVariables}\n\
                    worst = max(abs(me[n][-1] - cs[n][-1]) / max(np.max(np.abs(cs[n])), nominal[n]) for n in reals)\n\
                    worst = worst if same else float('inf')\n\
                    print(len(me), len(names), me['time'][-1], md.defaultExperiment.stopTime, finite, worst)";
        let (ok, out) = common::run_python(&python, code, &[fmu.to_str().unwrap()]);
        assert!(ok, "{}: {out}", fmu.display());
        let last = out.lines().last().unwrap_or_default();
        println!("{}: {last}", fmu.display());
        let f: Vec<&str> = last.split_whitespace().collect();
        assert_eq!(f.len(), 6, "{out}");
        let rows: usize = f[0].parse().unwrap();
        let (t_end, t_stop): (f64, f64) = (f[2].parse().unwrap(), f[3].parse().unwrap());
        assert!(rows > 10, "{out}");
        assert!((t_end - t_stop).abs() < 1e-9, "ran to the default stop time: {out}");
        assert_eq!(f[4], "True", "all outputs finite: {out}");
        let worst: f64 = f[5].parse().unwrap();
        assert!(worst <= 1e-6, "Model Exchange vs co-simulation at the stop time: {worst:e}\n{out}");
    }
}
