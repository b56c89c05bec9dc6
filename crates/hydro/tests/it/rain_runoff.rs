//! Rain on surface nodes, runoff, the downslope option and the hyetograph file.

use hydro::{
    FluxLaw, HydroConfig, HydroModel, Hyetograph, OverflowPolicy, OwnedNetwork, Scheme,
    Table1Reading, VanGenuchtenParams,
};

#[test]
fn the_papers_rain_below_ks_all_infiltrates() {
    // 21 mm in 4 h (1.46e-6 m/s < Ks = 2.46e-6 m/s) on a 1 m column of the Table 1 soil.
    for reading in [Table1Reading::A, Table1Reading::B] {
        let s = VanGenuchtenParams::table1(reading).build().unwrap();
        let net = OwnedNetwork::column(20, 0.05, 1.0);
        let mut m = HydroModel::new(&net, s, &[0.15; 20], HydroConfig::default()).unwrap();
        let i = 0.021 / 14_400.0;
        m.set_rain(
            &[(19, 1.0)],
            Hyetograph::from_steps(&[(0.0, i), (14_400.0, 0.0)]).unwrap(),
        )
        .unwrap();
        let rep = m.advance(6.0 * 3600.0, Scheme::Implicit).unwrap();
        let mb = m.mass_balance();
        println!("{reading:?}: {} steps, {mb}", rep.steps);
        assert_eq!(mb.runoff_m3, 0.0);
        // The rain integral is exact up to summation round-off over the steps.
        assert!(
            (mb.rain_in_m3 - 0.021).abs() < 1e-15 * 1e3,
            "{}",
            mb.rain_in_m3
        );
        assert!((mb.storage_m3 - mb.initial_storage_m3 - 0.021).abs() < 1e-12);
    }
}

#[test]
fn rain_the_soil_cannot_take_becomes_runoff() {
    let s = VanGenuchtenParams::table1(Table1Reading::A)
        .build()
        .unwrap();
    let net = OwnedNetwork::column(10, 0.1, 1.0);
    let mut m = HydroModel::new(&net, s, &[0.38; 10], HydroConfig::default()).unwrap();
    m.set_rain(
        &[(9, 1.0)],
        Hyetograph::constant(20.0 * s.ks_m_per_s()).unwrap(),
    )
    .unwrap();
    let rep = m.advance(3600.0, Scheme::Implicit).unwrap();
    let mb = m.mass_balance();
    assert!(mb.runoff_m3 > 0.5 * mb.rain_in_m3, "{mb}");
    assert_eq!(rep.runoff_m3, mb.runoff_m3);
    assert!(m.first_runoff_s().is_some());
    assert!(mb.relative_residual().abs() < 1e-12, "{mb}");
}

#[test]
fn overflow_can_pass_downslope_instead_of_running_off() {
    // Two nodes side by side on a slope, no diffusion worth mentioning between them
    // (tiny constant D): rain on the saturated upper one.
    let s = VanGenuchtenParams::table1(Table1Reading::A)
        .build()
        .unwrap();
    let mut net = OwnedNetwork::new(3);
    net.add_node(1e-3, 0.0);
    net.add_node(1e-3, 0.5);
    net.add_edge(
        0,
        1,
        0.05,
        0.05,
        glam::DVec3::new(1.0, 0.0, 1.0).normalize(),
    );
    let run = |policy| {
        let cfg = HydroConfig {
            flux_law: FluxLaw::ConstantDiffusivity { d_m2_per_s: 1e-12 },
            overflow: policy,
            ..Default::default()
        };
        let mut m = HydroModel::new(&net, s, &[0.1, s.theta_s()], cfg).unwrap();
        m.set_rain(&[(1, 0.01)], Hyetograph::constant(1e-5).unwrap())
            .unwrap();
        m.advance(600.0, Scheme::Explicit).unwrap();
        let mb = m.mass_balance();
        assert!(mb.relative_residual().abs() < 1e-12, "{mb}");
        (m.theta().to_vec(), mb)
    };
    let (t_run, mb_run) = run(OverflowPolicy::Runoff);
    let (t_pass, mb_pass) = run(OverflowPolicy::PassDownslope);
    // 600 s × 1e-5 m/s × 0.01 m² = 6e-5 m³ of rain; the lower node has 3e-4 m³ of room.
    assert!((mb_run.runoff_m3 - 6e-5).abs() < 1e-9, "{mb_run}");
    assert!(mb_pass.runoff_m3 == 0.0, "{mb_pass}");
    assert!(t_pass[0] > t_run[0] + 0.05);
}

#[test]
fn hyetograph_file_loads_and_bad_file_is_named() {
    let dir = std::env::temp_dir().join(format!("hydro-it-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = dir.join("rain.csv");
    std::fs::write(&good, "time_s,intensity_m_per_s\n0,1.4583e-6\n14400,0\n").unwrap();
    let h = Hyetograph::from_csv_path(&good).unwrap();
    assert!((h.depth_between_m(0.0, 1e5) - 0.021).abs() < 1e-6);
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, "time_s,intensity_m_per_s\n0,-1\n").unwrap();
    let msg = Hyetograph::from_csv_path(&bad).unwrap_err().to_string();
    assert_eq!(
        msg,
        format!(
            "hyetograph {} line 2: intensity -1 m/s must be finite and >= 0",
            bad.display()
        )
    );
    let missing = dir.join("missing.csv");
    assert!(Hyetograph::from_csv_path(&missing)
        .unwrap_err()
        .to_string()
        .contains("missing.csv"));
    std::fs::remove_dir_all(&dir).ok();
}
