//! Profiling aid: runs one benchmark kernel (N = 100, 25 000 steps) in a loop, for
//! `perf record ./target/release/examples/profile harvest|ridge|rls`.
use echoleg::esn::ReadoutKind;
use echoleg::esn::bench::BenchCase;

fn main() -> echoleg::Result<()> {
    let kernel = std::env::args().nth(1).unwrap_or_else(|| "harvest".into());
    let mut case = BenchCase::new(100, 25_000)?;
    case.harvest()?;
    for _ in 0..10 {
        match kernel.as_str() {
            "ridge" => case.fit(ReadoutKind::Ridge)?,
            "rls" => case.fit(ReadoutKind::Rls)?,
            _ => case.harvest()?,
        }
    }
    Ok(())
}
