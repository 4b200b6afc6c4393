//! `wheelrail`: the command-line tool over the wheelrail core.

// The CLI is native-only; under wasm32 (e.g. `wasm-pack test` building all
// targets) this binary compiles to an empty main.
#[cfg(target_arch = "wasm32")]
fn main() {}

#[cfg(not(target_arch = "wasm32"))]
use clap::{Parser, Subcommand};

/// Vertical wheel–rail interaction over welds and wheel flats (Correa et al., JSV 2012).
#[cfg(not(target_arch = "wasm32"))]
#[derive(Parser, Debug)]
#[command(name = "wheelrail", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[cfg(not(target_arch = "wasm32"))]
#[derive(Subcommand, Debug)]
enum Command {
    /// Print version and build information.
    Info,
}

#[cfg(not(target_arch = "wasm32"))]
fn main() {
    let cli = Cli::parse();
    match cli.command {
        Some(Command::Info) | None => {
            println!("wheelrail {}", wheelrail::VERSION);
        }
    }
}
