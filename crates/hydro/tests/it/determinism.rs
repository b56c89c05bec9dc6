//! Results do not depend on the rayon thread count: bitwise identical on 1 and 2 threads
//! (per-node and per-edge values are independent; every sum runs in a fixed order).

use hydro::{
    HydroConfig, HydroModel, Hyetograph, OwnedNetwork, Scheme, Table1Reading, VanGenuchtenParams,
};

fn run(threads: usize, scheme: Scheme) -> (Vec<f64>, f64) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        // 22³ = 10 648 nodes: above the parallel threshold.
        let (nx, a) = (22, 0.1);
        let net = OwnedNetwork::cubic_lattice(nx, nx, nx, a);
        let s = VanGenuchtenParams::table1(Table1Reading::B)
            .build()
            .unwrap();
        let n = nx * nx * nx;
        let theta: Vec<f64> = (0..n)
            .map(|i| 0.1 + 0.2 * ((i * 7919) % 1000) as f64 / 1000.0)
            .collect();
        let mut m = HydroModel::new(&net, s, &theta, HydroConfig::default()).unwrap();
        let top: Vec<(usize, f64)> = (n - nx * nx..n).map(|i| (i, a * a)).collect();
        m.set_rain(&top, Hyetograph::constant(1e-5).unwrap())
            .unwrap();
        match scheme {
            Scheme::Explicit => {
                for _ in 0..10 {
                    let lim = m.step_limit();
                    m.step_explicit(0.8 * lim.stability_s).unwrap();
                }
            }
            Scheme::Implicit => {
                m.step_implicit(60.0).unwrap();
            }
        }
        (m.theta().to_vec(), m.mass_balance().storage_m3)
    })
}

#[test]
fn one_and_two_threads_give_bitwise_identical_results() {
    for scheme in [Scheme::Explicit, Scheme::Implicit] {
        let (a, sa) = run(1, scheme);
        let (b, sb) = run(2, scheme);
        assert!(
            a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()),
            "{scheme:?} differs"
        );
        assert_eq!(sa.to_bits(), sb.to_bits());
    }
}
