//! The generator every fill draws from: SplitMix64, seeded, the same sequence on any
//! platform and thread count. The one implementation is in the `geometry` crate
//! (`crates/geometry/src/splitmix64.rs`); it is named here for terrain-import's users.

pub use geometry::SplitMix64;
