//! Writes the reconstructed Nanping slope: `bed.stl`, `ground.asc` and `README.md` into
//! the given directory (default `data/nanping`), and the quick CI variant (same shape,
//! coarser meshes) into its `quick/` subdirectory.
//!
//! `cargo run --release -p terrain-import --example gen_nanping -- data/nanping`

use std::path::PathBuf;

use terrain_import::nanping::{NanpingResolution, NanpingSlope};

fn main() -> anyhow::Result<()> {
    let dir = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "data/nanping".into()),
    );
    for (res, sub) in [
        (NanpingResolution::full(), None),
        (NanpingResolution::quick(), Some("quick")),
    ] {
        let t0 = std::time::Instant::now();
        let slope = NanpingSlope::generate(res);
        let out = sub.map_or(dir.clone(), |s| dir.join(s));
        slope.write_to(&out)?;
        let n = slope.measure();
        println!(
            "{} ({:.2} s): {n:#?}",
            out.display(),
            t0.elapsed().as_secs_f64()
        );
        println!(
            "  calibrated: face {:.3}°..{:.3}° tangents, T_body = {:.4} m",
            slope.shape.tan_min.atan().to_degrees(),
            slope.shape.tan_top.atan().to_degrees(),
            slope.shape.t_body_m
        );
    }
    Ok(())
}
