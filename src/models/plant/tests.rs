use super::*;
use crate::fmu::VecLog;

#[test]
fn explore() {
    let s = System::reference();
    let net = Network::from_system(&s).unwrap();
    for sc in [1.0, 1.5] {
        let mut scale = vec![1.0; 5];
        scale[1] = sc; scale[3] = sc;
        let op = powerflow::solve(&net, powerflow::Mode::Secondary { omega: 314.0 }, &vec![338.8; 4], &scale).unwrap();
        eprintln!("scale {sc}: P {:?} Q {:?} E {:?} wn {:?} delta {:?}", op.p, op.q, op.e, op.omega_n, op.delta);
    }
    let b = build(&s).unwrap();
    eprintln!("{} vars", b.table.len());
    let _ = VecLog::default();
}
