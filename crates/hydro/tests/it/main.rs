//! hydro integration tests.
