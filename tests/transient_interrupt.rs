//! Requirement: Ctrl-C (the process-wide interrupt flag) stops a transient run at its next
//! check with `Error::Interrupted`, leaving the last committed state; clearing the flag lets
//! the run go on. (A test binary of its own: the flag is process-wide.)

use stayrail::model::Model;
use stayrail::solve::newmark::{Initial, Newmark, NodeValue, TransientOptions};
use stayrail::solve::State;
use stayrail::Error;

#[test]
fn interrupt_stops_the_run_and_keeps_the_committed_state() {
    let mut md = Model::new();
    let a = md.add_node([0.0, 0.0, 0.0]).unwrap();
    let b = md.add_node([1.0, 0.0, 0.0]).unwrap();
    md.fix(a, "all").unwrap();
    md.fix(b, "y z").unwrap();
    md.add_spring(a, b, [400.0, 0.0, 0.0], [0.0; 3]).unwrap();
    md.add_mass(b, 1.0).unwrap();
    let opts = TransientOptions {
        dt: 0.01,
        duration: 0.1,
        progress: false,
        initial: Initial {
            disp: vec![NodeValue {
                node: b,
                dof: 0,
                value: 0.01,
            }],
            vel: vec![],
        },
        ..TransientOptions::default()
    };
    let (mut nm, mut ts) = Newmark::new(&md, &State::undeformed(&md), &opts).unwrap();
    nm.step(&mut ts).unwrap();
    let committed = ts.clone();
    stayrail::interrupt::request();
    let e = nm.step(&mut ts);
    stayrail::interrupt::clear();
    assert!(matches!(e, Err(Error::Interrupted)), "{e:?}");
    assert_eq!(ts, committed);
    nm.step(&mut ts).unwrap();
    assert_eq!(ts.step, 2);
}
