//! The `rmures` command line: parse, call the library, print.

use clap::{Parser, Subcommand};
use rmures::cancel::{Cancel, Interrupted};
use rmures::config::{self, Override};
use rmures::resume::{DirOptions, DirRun};
use rmures::runner::{self, RunOptions};
use rmures::shard::Shard;
use rmures::store::Opening;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

/// Resilient multirobot efficient search experiments, declarative and deterministic.
///
/// An experiment is one YAML file: a graph, the robots, the target, the
/// failure model, an algorithm and how to evaluate it, optionally with a
/// sweep over any field. The same file and seed always give the same
/// results.json. See docs/yaml.md for every field.
#[derive(Parser)]
#[command(name = "rmures", version, about, long_about, after_help = EXAMPLES)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

const EXAMPLES: &str = "Examples:
  rmures run experiments/quickstart.yaml
  rmures run experiments/quickstart.yaml --set robots.count=5 --set failure.predeployment=0.2
  rmures run experiments/table2_planners.yaml        # Ctrl-C, then the same command resumes
  rmures run experiments/table2.yaml --shard 0/2 --out runs/t2-a   # half the cells (the other: 1/2)
  rmures merge runs/t2-a runs/t2-b --out runs/table2
  rmures slurm experiments/table2.yaml --out runs/table2 --tasks 8 --time 02:00:00 --submit
  rmures validate experiments/quickstart.yaml
  rmures graph museum
  rmures graph office --dot > office.dot
  rmures eval runs/fig4_toy_learners/cell000-weights.json experiments/quickstart.yaml
  rmures bench --what all
  rmures compare docs/results/planners/table2_planners_*
  rmures report docs/results/planners/table2_planners_* --out report";

const RUN_EXAMPLES: &str = "Examples:
  rmures run experiments/table2_planners.yaml      # Ctrl-C, then the same command resumes
  rmures run experiments/table2.yaml --shard 1/4 --out runs/t2-shard1
  rmures run experiments/quickstart.yaml --force   # start over: every cell runs again";

const MERGE_EXAMPLES: &str = "Examples:
  rmures run exp.yaml --shard 0/2 --out runs/a     # on one machine
  rmures run exp.yaml --shard 1/2 --out runs/b     # on another
  rmures merge runs/a runs/b --out runs/exp";

const SLURM_EXAMPLES: &str = "Examples:
  rmures slurm experiments/table3.yaml --out runs/table3 --tasks 16 --time 04:00:00 --submit
  rmures slurm exp.yaml --out runs/exp --tasks 4 --partition short --cpus 4 --sbatch=--mem=8G
  squeue -j ARRAY_ID,MERGE_ID                      # watch; logs in runs/exp/slurm/logs/
  rmures slurm exp.yaml --out runs/exp --tasks 4 --submit   # again after failed tasks";

#[derive(Subcommand)]
enum Command {
    /// Run an experiment: evaluate every cell, print a table, write DIR/results.json.
    ///
    /// Writes results.json (deterministic: a rerun gives the same bytes),
    /// results.csv, config.yaml (the resolved experiment, rerunnable) and
    /// timings.json into the output directory.
    ///
    /// Every cell is kept in DIR/cells/ the moment it is done. Interrupted
    /// (Ctrl-C, SIGTERM, a kill, a full disk), the same command resumes:
    /// finished cells are reused, the rest run, and results.json is byte for
    /// byte that of an uninterrupted run. A directory holding another
    /// experiment is refused (--force replaces it). See docs/sweeps.md.
    #[command(after_long_help = RUN_EXAMPLES)]
    Run {
        /// The experiment YAML file.
        file: PathBuf,
        #[command(flatten)]
        args: RunArgs,
        /// Run only shard I of K: the cells whose index i has i mod K = I
        /// (merge the shards' directories with `rmures merge`).
        #[arg(long, value_name = "I/K")]
        shard: Option<Shard>,
        /// Replace the output directory's earlier results (another
        /// experiment's, or this one's: every cell runs again).
        #[arg(long)]
        force: bool,
    },
    /// Assemble shard directories (of `run --shard`, or SLURM tasks) into one run directory.
    ///
    /// The inputs must hold the same experiment, computed by the same build
    /// of rmures, and together every cell; the output's results.json is then
    /// byte for byte that of one run of the whole sweep, and the output is a
    /// complete run directory (`rmures run` on it reuses every cell).
    #[command(after_long_help = MERGE_EXAMPLES)]
    Merge {
        /// The run directories to merge.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// The run directory to write.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Replace another experiment's results in the output directory.
        #[arg(long)]
        force: bool,
        /// Print no table.
        #[arg(long, short)]
        quiet: bool,
    },
    /// Write (and submit) a SLURM job array that runs the sweep as K shards, and a merge job.
    ///
    /// Writes DIR/slurm/array.sbatch (task I runs shard I/K into
    /// DIR/shards/I), DIR/slurm/merge.sbatch (merges them into DIR, after
    /// the array succeeded: `--dependency=afterok`) and
    /// DIR/slurm/FILE.yaml (the resolved experiment the tasks run).
    /// With --submit, submits both with `sbatch --parsable` and prints the
    /// job ids. After failed, cancelled or timed-out tasks, the same command
    /// submits only the unfinished shards (and a new merge job); finished
    /// cells are not redone. See docs/sweeps.md.
    #[command(after_long_help = SLURM_EXAMPLES)]
    Slurm {
        /// The experiment YAML file.
        file: PathBuf,
        /// Override any field, as for `run`.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<Override>,
        /// The run directory (the merged results land here).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Array tasks, one shard of the sweep each.
        #[arg(long, value_name = "K", value_parser = clap::value_parser!(u32).range(1..=100_000))]
        tasks: u32,
        /// SLURM partition.
        #[arg(long, value_name = "P")]
        partition: Option<String>,
        /// Time limit per task (HH:MM:SS; a task stopped by it keeps its finished cells).
        #[arg(long, value_name = "HH:MM:SS")]
        time: Option<String>,
        /// CPUs per task (the run's --threads).
        #[arg(long, value_name = "N", default_value_t = 1, value_parser = clap::value_parser!(u16).range(1..=1024))]
        cpus: u16,
        /// An extra #SBATCH line for both scripts, e.g. `--sbatch=--mem=4G` (repeatable).
        #[arg(long = "sbatch", value_name = "OPTION", allow_hyphen_values = true)]
        extra: Vec<String>,
        /// The rmures binary the tasks run [default: this one].
        #[arg(long, value_name = "PATH")]
        rmures: Option<PathBuf>,
        /// Submit the array and the merge job with sbatch.
        #[arg(long)]
        submit: bool,
        /// Replace the directory's earlier results and shards.
        #[arg(long)]
        force: bool,
    },
    /// Evaluate a learner's trained weights (a run's `cellNNN-weights.json`) on another experiment.
    ///
    /// The experiment's algorithm is replaced by the weights' greedy paths, so
    /// a policy trained under one failure model can be scored under another
    /// (same graph and team size). Writes the same files as `run`.
    Eval {
        /// The weights file written by a learner's cell (v2dn, vdn, ...).
        policy: PathBuf,
        /// The experiment YAML file to evaluate it on.
        file: PathBuf,
        #[command(flatten)]
        args: RunArgs,
    },
    /// Check an experiment file; print the resolved config and the number of cells.
    Validate {
        /// The experiment YAML file.
        file: PathBuf,
        /// Override any field, as for `run`.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<Override>,
    },
    /// Describe a graph (a built-in name or a file), or write it as Graphviz DOT.
    Graph {
        /// `museum`, `office`, `fig4_toy`, `fig3_corridor`, or a path to a .yaml/.csv graph.
        graph: String,
        /// Write Graphviz DOT to standard output instead.
        #[arg(long)]
        dot: bool,
    },
    /// Compare runs with the R-FAC paper's published figures (Tables II-V), as markdown.
    ///
    /// Each cell is matched to the paper's table by what it ran (pre-deployment
    /// failures: Table II; per-step in-execution failures: Table III; the
    /// authors' failure schedules: Table III as their code ran it; 20 targets:
    /// Table IV; a reactive target: Table V). One column per algorithm of
    /// ours (exact RS where the run has it, else Monte Carlo ± its 95 %
    /// half-width; several files with the same cells, e.g. seeds, give
    /// `mean (min-max, n=K)` over the K figures), then the paper's figures and whether we beat its best.
    Compare {
        /// results.json files, or run directories holding one.
        #[arg(required = true)]
        results: Vec<PathBuf>,
        /// A failure-free run of k = 1..N robots (experiments/team_size_no_failures.yaml):
        /// adds Table II's alive-set floor, the least RS any policy could reach
        /// if those plans were optimal.
        #[arg(long, value_name = "RESULTS")]
        floor: Option<PathBuf>,
        /// Write the tables into this markdown file instead of printing them,
        /// between its `<!-- rmures compare: begin -->` and
        /// `<!-- rmures compare: end -->` lines (e.g. docs/results.md).
        #[arg(long, value_name = "FILE")]
        into: Option<PathBuf>,
    },
    /// Draw a run's figures (SVG) and a page that shows them: DIR/index.html.
    ///
    /// From run directories (or their results.json files), one cell or whole
    /// tables with several seeds; several runs are drawn side by side (cells
    /// of one algorithm and setting with different seeds are averaged, bars
    /// giving min-max). Figures: RS against rho and against team size N (with
    /// the paper's published points where it has them), learning curves of
    /// v2dn/vdn runs (their cellNNN-learning_curve.csv), each robot's greedy
    /// path on the search graph; the page adds the `rmures compare` tables.
    /// It opens from disk with no network; the same inputs give the same bytes.
    /// See docs/report.md.
    #[command(after_help = "Example:
  rmures run experiments/quickstart.yaml --out runs/quickstart
  rmures report runs/quickstart --out runs/quickstart/report
  # then open runs/quickstart/report/index.html in a browser

  # every Table II planner beside the three learner seeds:
  rmures report docs/results/planners/table2_planners_* docs/results/learners/table2_learners*.json --out report")]
    Report {
        /// Run directories written by `rmures run`, or results.json files.
        #[arg(required = true, value_name = "RUN")]
        runs: Vec<PathBuf>,
        /// Where to write index.html and the SVGs (created if needed; figures
        /// of an earlier report there that this one does not make are removed).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// A failure-free run of k = 1..N robots: adds the alive-set floor to
        /// the Table II comparison (as `compare --floor`).
        #[arg(long, value_name = "RESULTS")]
        floor: Option<PathBuf>,
        /// Which settings get a path drawing: `auto` (every setting on graphs of
        /// at most 30 nodes, else one per graph and failure model: most robots,
        /// least rho), `all`, or `none`.
        #[arg(long, value_name = "WHICH", default_value = "auto")]
        paths: rmures::figures::PathSelection,
    },
    /// Measure speed and print figures: the engine (Monte Carlo and exact
    /// evaluation on MUSEUM), the planners, and learner training.
    Bench {
        /// What to measure.
        #[arg(long, value_enum, default_value_t = BenchWhat::Engine)]
        what: BenchWhat,
        /// Training epochs for `--what training` (30000 = paper scale).
        #[arg(long, default_value_t = 30_000)]
        epochs: u64,
        /// Monte Carlo episodes to time.
        #[arg(long, default_value_t = 400_000)]
        runs: u64,
        /// Worker threads [default: one per core].
        #[arg(long)]
        threads: Option<usize>,
        /// Team sizes of `--what planners`' scale cells (MUSEUM up to 8,
        /// the 10x10 grid up to 15, a 20x20 grid beyond; 64 takes minutes
        /// per planner); the flag with no value for none.
        #[arg(long, value_delimiter = ',', num_args = 0.., default_value = "5,15")]
        planner_sizes: Vec<usize>,
    },
}

/// Options shared by `run` and `eval`.
#[derive(clap::Args)]
struct RunArgs {
    /// Override any field: `--set robots.count=4`, `--set failure.in_execution=[0.1,0]`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<Override>,
    /// Output directory [default: runs/<experiment name>, or <name>-eval for eval].
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Worker threads [default: one per core]: up to N cells run at once
    /// (as many as three quarters of the free memory holds at the cells'
    /// `evaluation.memory_budget_mib`), each also in parallel inside.
    /// Results do not depend on it.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..=1024))]
    threads: Option<u16>,
    /// Print no table and no progress bar.
    #[arg(long, short)]
    quiet: bool,
}

impl RunArgs {
    /// `--out`, or `runs/<name>`.
    fn dir(&self, name: &str) -> PathBuf {
        self.out
            .clone()
            .unwrap_or_else(|| PathBuf::from("runs").join(name))
    }
    fn options(&self) -> RunOptions {
        RunOptions {
            threads: self.threads.map(usize::from),
            ..Default::default()
        }
    }
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum BenchWhat {
    /// Monte Carlo throughput and exact-evaluation time.
    Engine,
    /// resilient_planner planning time and FHPE time per decision (5 robots).
    Planners,
    /// One paper-scale training of every learner on MUSEUM, 5 robots, and the projected tables cost.
    Training,
    /// Everything.
    All,
}

fn init_logging() {
    use tracing_subscriber::EnvFilter;
    let filter = EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new("warn"));
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .with_ansi(std::io::stderr().is_terminal())
        .try_init();
}

fn main() -> ExitCode {
    init_logging();
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}

/// This command line, to repeat it (arguments quoted where the shell needs it).
fn this_command() -> String {
    let quote = |a: String| {
        if !a.is_empty()
            && a.bytes()
                .all(|b| b.is_ascii_alphanumeric() || b"-_./=:,+@%".contains(&b))
        {
            a
        } else {
            format!("'{}'", a.replace('\'', r"'\''"))
        }
    };
    std::iter::once("rmures".to_string())
        .chain(std::env::args().skip(1).map(quote))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The one line printed when a run stops on a signal.
fn interrupted_line(signal: i32, dir: &Path) -> String {
    format!(
        "interrupted by {}: the finished cells are kept in {}; to resume, run the same command again: {}",
        Interrupted { signal }.signal_name(),
        dir.display(),
        this_command()
    )
}

/// `rmures run`: a resumable run directory, stopped cleanly by SIGINT/SIGTERM.
fn run_in_dir(
    exp: &config::Experiment,
    args: &RunArgs,
    shard: Option<Shard>,
    force: bool,
) -> anyhow::Result<()> {
    let dir = args.dir(&exp.name);
    let cancel = Cancel::new();
    let shown = dir.clone();
    rmures::signals::install(cancel.clone(), Duration::from_millis(500), move |sig| {
        interrupted_line(sig, &shown)
    })?;
    let run = DirRun::open(&dir, exp, &DirOptions { force, shard })?;
    let selected = run.selected().len();
    if !args.quiet {
        let d = dir.display();
        match run.opening() {
            Opening::Resumed if run.reused() > 0 => eprintln!(
                "resuming {d}: {} of {selected} cells already done, reused",
                run.reused()
            ),
            Opening::Recompute(why) => eprintln!("note: {d}: {why}; every cell runs again"),
            Opening::Replaced(what) => eprintln!("replacing {what} in {d} (--force)"),
            _ => {}
        }
    }
    let progress = rmures::progress::Progress::new(args.quiet);
    let opts = RunOptions {
        cancel: cancel.clone(),
        ..args.options()
    };
    let result = run.run(&opts, &progress);
    progress.finish();
    let done = match result {
        Ok(done) => done,
        Err(e) => match e.downcast_ref::<Interrupted>() {
            Some(i) => cancel.exit(i.signal, &interrupted_line(i.signal, &dir)),
            None => return Err(e),
        },
    };
    if args.quiet {
        return Ok(());
    }
    print!("{}", rmures::report::table(&done.output));
    let counts = format!(
        "{} cells: {} run now, {} reused",
        selected, done.ran, done.reused
    );
    match shard {
        Some(s) if !done.complete() => println!(
            "shard {s} done ({counts}) in {}; the directory holds {} of the {} cells: assemble the shards with `rmures merge DIR... --out DIR`",
            dir.display(),
            done.held,
            done.total
        ),
        _ => println!("wrote {} ({counts})", dir.join("results.json").display()),
    }
    Ok(())
}

/// Writes a run's files (to `--out`, or `runs/<default_dir>`) and prints its table.
fn write_and_print(
    args: &RunArgs,
    exp: &config::Experiment,
    output: &runner::RunOutput,
    default_dir: &str,
) -> anyhow::Result<()> {
    let dir = args.dir(default_dir);
    rmures::report::write_run(&dir, exp, output)?;
    if !args.quiet {
        print!("{}", rmures::report::table(output));
        println!("wrote {}", dir.join("results.json").display());
    }
    Ok(())
}

fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Run {
            file,
            args,
            shard,
            force,
        } => {
            let exp = config::load(&file, &args.sets)?;
            run_in_dir(&exp, &args, shard, force)
        }
        Command::Merge {
            dirs,
            out,
            force,
            quiet,
        } => {
            let merged = rmures::merge::merge(&dirs, &out, force)?;
            if !quiet {
                print!("{}", rmures::report::table(&merged.output));
                println!(
                    "merged {} cells from {} directories into {}",
                    merged.output.cells.len(),
                    dirs.len(),
                    out.join("results.json").display()
                );
            }
            Ok(())
        }
        Command::Slurm {
            file,
            sets,
            out,
            tasks,
            partition,
            time,
            cpus,
            extra,
            rmures,
            submit,
            force,
        } => {
            let exp = config::load(&file, &sets)?;
            let rmures = match rmures {
                Some(p) => p,
                None => std::env::current_exe()?,
            };
            let opts = rmures::slurm::SlurmOptions {
                tasks: tasks as usize,
                partition,
                time,
                cpus: cpus as usize,
                extra,
                rmures,
                force,
            };
            let plan = rmures::slurm::write(&exp, &out, &opts)?;
            println!(
                "wrote {} ({} tasks, {} cells) and {}",
                plan.array.display(),
                plan.tasks,
                exp.cells.len(),
                plan.merge.display()
            );
            if !submit {
                println!(
                    "submit with: {} --submit\n  (or by hand: jid=$(sbatch --parsable {}) && sbatch --dependency=afterok:$jid {})",
                    this_command(),
                    plan.array.display(),
                    plan.merge.display()
                );
                return Ok(());
            }
            let sub = rmures::slurm::submit(&plan)?;
            let logs = plan.dir.join("slurm/logs");
            match (&sub.array, &sub.merge) {
                (None, None) => println!(
                    "nothing to submit: {} already holds every cell and the merged results",
                    plan.dir.display()
                ),
                (None, Some(m)) => println!(
                    "every shard is complete; submitted merge job {m}\nwatch: squeue -j {m}   logs: {}\nresults: {} once it has run",
                    logs.display(),
                    plan.dir.join("results.json").display()
                ),
                (Some((a, ids)), m) => {
                    let m = m.as_deref().unwrap_or("-");
                    println!(
                        "submitted job array {a} (tasks {}) and merge job {m} (runs once every task succeeded)\nwatch: squeue -j {a},{m}   logs: {}\nresults: {} once job {m} has run; after failed or timed-out tasks, run this command again (finished cells are not redone)",
                        rmures::slurm::ranges(ids),
                        logs.display(),
                        plan.dir.join("results.json").display()
                    );
                }
            }
            Ok(())
        }
        Command::Eval { policy, file, args } => {
            let weights = rmures::algo::LearnerWeights::load(&policy)?;
            let exp = config::load(&file, &args.sets)?;
            let output = runner::eval_weights(&exp, &weights, &args.options(), &())?;
            write_and_print(&args, &exp, &output, &format!("{}-eval", exp.name))
        }
        Command::Validate { file, sets } => {
            let exp = config::load(&file, &sets)?;
            print!("{}", rmures::report::resolved_yaml(&exp));
            println!(
                "# {}: valid, {} cell{}",
                exp.file,
                exp.cells.len(),
                if exp.cells.len() == 1 { "" } else { "s" }
            );
            Ok(())
        }
        Command::Graph { graph, dot } => {
            let g = rmures::config::graphs::load_named(&graph)?;
            if dot {
                print!("{}", g.to_dot());
            } else {
                print!("{}", g.describe());
            }
            Ok(())
        }
        Command::Compare {
            results,
            floor,
            into,
        } => {
            let tables = rmures::paper::compare(&results, floor.as_deref())?;
            match into {
                Some(f) => {
                    rmures::paper::write_into(&f, &tables)?;
                    eprintln!("wrote the tables into {}", f.display());
                }
                None => print!("{tables}"),
            }
            Ok(())
        }
        Command::Report {
            runs,
            out,
            floor,
            paths,
        } => {
            let opts = rmures::figures::Options { out, floor, paths };
            let files = rmures::figures::report(&runs, &opts)?;
            eprintln!(
                "wrote {} files; open {}",
                files.len(),
                opts.out.join("index.html").display()
            );
            Ok(())
        }
        Command::Bench {
            what,
            epochs,
            runs,
            threads,
            planner_sizes,
        } => {
            if matches!(what, BenchWhat::Engine | BenchWhat::All) {
                print!("{}", rmures::bench::engine::run(runs, threads)?);
            }
            if matches!(what, BenchWhat::Planners | BenchWhat::All) {
                println!();
                print!("{}", rmures::bench::planners::report(5)?);
                if !planner_sizes.is_empty() {
                    println!();
                    print!("{}", rmures::bench::planners::scale_report(&planner_sizes)?);
                }
            }
            if matches!(what, BenchWhat::Training | BenchWhat::All) {
                println!();
                print!("{}", rmures::bench::training::report(epochs)?);
            }
            Ok(())
        }
    }
}
