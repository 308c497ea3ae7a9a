//! Ctrl-C during an evaluation: the REPL's handler sets the process-wide interrupt flag,
//! the running input stops, and the session stays usable. (Its own test binary, because the
//! flag would stop other tests' scripts running in the same process.)

use stayrail::interrupt;
use stayrail::repl::Session;
use stayrail::script::ScriptEnv;
use std::time::Duration;

#[test]
fn an_interrupt_stops_a_running_input_and_keeps_the_scope() {
    let out = std::env::temp_dir().join(format!("stayrail-interrupt-{}", std::process::id()));
    let mut s = Session::new(ScriptEnv::new(out, None));
    assert!(s.eval("let i = 0;").unwrap().is_unit());
    let stopper = std::thread::spawn(|| {
        std::thread::sleep(Duration::from_millis(200));
        interrupt::request();
    });
    let src = "loop { i += 1; }";
    let err = s.eval(src).unwrap_err();
    stopper.join().unwrap();
    assert_eq!(s.describe(src, &err), "interrupted by the user");
    interrupt::clear();
    assert!(s.eval("i > 0").unwrap().as_bool().unwrap());
}
