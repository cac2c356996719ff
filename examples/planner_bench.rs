//! `cargo run --release --example planner_bench [robots]`: planner speed figures.
fn main() -> anyhow::Result<()> {
    let n = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(5);
    print!("{}", rmures::algo::planner_bench::report(n)?);
    Ok(())
}
