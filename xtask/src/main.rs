//! `cargo xtask <task>`: everything that is not `cargo build` or `cargo test`.

fn main() -> anyhow::Result<()> {
    let task = std::env::args().nth(1);
    match task.as_deref() {
        None | Some("help") | Some("--help") => {
            println!("usage: cargo xtask <task>");
            Ok(())
        }
        Some(other) => anyhow::bail!("unknown task `{other}`; run `cargo xtask help`"),
    }
}
