//! The report crate's one integration-test binary: hand-built run records (no DEM run)
//! checked against hand-computed numbers, and the files written read back.

mod charts;
mod fixtures;
mod markdown;
mod mcap;
mod observed;
mod paper_data;
mod stability;
mod summary;
mod tables;
mod vtk;
