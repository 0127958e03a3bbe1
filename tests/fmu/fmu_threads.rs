//! Many instances per process, each in its own thread (canBeInstantiatedOnlyOncePerProcess
//! = false): four concurrent runs with different parameters equal their sequential runs.

use crate::fmu_support::*;

const CASES: [[(&str, f64); 2]; 4] = [
    [("K_ma", 2e8), ("motorTorque", 300.0)],
    [("K_ma", 1e8), ("motorTorque", 200.0)],
    [("zeta_m", 0.1), ("loadTorque", 600.0)],
    [("b_n", 0.0), ("speed", 300.0)],
];
const OUTPUTS: [&str; 5] = [
    "mesh.left.F",
    "mesh.right.F",
    "pinion.w",
    "gear.phi",
    "mesh.Fz",
];

fn run_case(case: usize) -> Vec<f64> {
    let import = import();
    let mut instance = initialized(&import, &format!("case{case}"), &CASES[case]);
    run(&mut instance, 0.0, 1e-4, 100);
    get(&import, &mut instance, &OUTPUTS)
}

#[test]
fn four_threads_give_the_sequential_results() {
    let sequential: Vec<Vec<f64>> = (0..CASES.len()).map(run_case).collect();
    let threads: Vec<_> = (0..CASES.len())
        .map(|c| std::thread::spawn(move || run_case(c)))
        .collect();
    let parallel: Vec<Vec<f64>> = threads.into_iter().map(|t| t.join().unwrap()).collect();
    assert_eq!(parallel, sequential);
    // The cases differ, so equal results are not one instance seen four times.
    for i in 0..CASES.len() {
        for j in i + 1..CASES.len() {
            assert_ne!(sequential[i], sequential[j], "cases {i} and {j}");
        }
    }
}
