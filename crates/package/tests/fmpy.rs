//! Our FMUs in FMPy: `fmpy validate` reports no problem and
//! `simulate_fmu` runs each in co-simulation with its defaults.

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
