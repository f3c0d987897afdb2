//! `conav` — command-line front end: argument parsing, I/O, progress and exit codes.
//! Everything numerical lives in the `conav` library.

mod csv;
mod demo_cmd;
mod eval_cmd;
mod figures_out;
mod map_cmd;
mod output;
mod paths_json;
mod progress;
mod simulate_cmd;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Provably correct robot navigation in 2-D workspaces by conformal maps onto sphere worlds.
#[derive(Parser, Debug)]
#[command(name = "conav", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Build the conformal map of a scene and report on it.
    Map(map_cmd::MapArgs),
    /// Evaluate T and T′ at the points of a CSV file (x,y rows), writing CSV to stdout.
    Eval(eval_cmd::EvalArgs),
    /// Drive the scene's robots to its goal; write trajectories, a summary and figures.
    Simulate(simulate_cmd::SimulateArgs),
    /// Reproduce the paper's simulations: figures, trajectories and report.md (default out/demo).
    Demo(demo_cmd::DemoArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Map(args) => map_cmd::run(&args),
        Command::Eval(args) => eval_cmd::run(&args),
        Command::Simulate(args) => simulate_cmd::run(&args),
        Command::Demo(args) => demo_cmd::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
