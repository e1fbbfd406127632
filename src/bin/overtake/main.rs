//! `overtake`: the native command line of the Overtake sandbox.

#[cfg(not(target_arch = "wasm32"))]
mod args;
#[cfg(not(target_arch = "wasm32"))]
mod author;
#[cfg(not(target_arch = "wasm32"))]
mod bench;
#[cfg(not(target_arch = "wasm32"))]
mod campaign_cmd;
#[cfg(not(target_arch = "wasm32"))]
mod circuits;
#[cfg(not(target_arch = "wasm32"))]
mod distill;
#[cfg(not(target_arch = "wasm32"))]
mod failure;
#[cfg(not(target_arch = "wasm32"))]
mod inputs;
#[cfg(not(target_arch = "wasm32"))]
mod lap;
#[cfg(not(target_arch = "wasm32"))]
mod lap_time;
#[cfg(not(target_arch = "wasm32"))]
mod merge;
#[cfg(not(target_arch = "wasm32"))]
mod output;
#[cfg(not(target_arch = "wasm32"))]
mod raceline_cmd;
#[cfg(not(target_arch = "wasm32"))]
mod reproduce;
#[cfg(not(target_arch = "wasm32"))]
mod run;
#[cfg(not(target_arch = "wasm32"))]
mod runtime;
#[cfg(not(target_arch = "wasm32"))]
mod select_cmd;
#[cfg(not(target_arch = "wasm32"))]
mod serve;
#[cfg(not(target_arch = "wasm32"))]
mod soak;
#[cfg(not(target_arch = "wasm32"))]
mod train;

#[cfg(not(target_arch = "wasm32"))]
const USAGE: &str = "\
usage: overtake <command> [options]

commands:
  serve [--port N] [--bind ADDR] [--root DIR]   serve the page (default 127.0.0.1:8000, root .)
  author --layout FILE --out FILE.json          build a track file from a layout of straights and arcs
  lap-time --track FILE [--line raceline|centerline] [--vehicle FILE] [--json]
                                                lap time of the speed profile
  lap --track FILE --mode nr|ag|cd|custom [--weights W,W,W,W,W] [--relative] [--scales K=V,...]
      [--vehicle FILE] [--json]                 one car drives one lap with the planner
  bench planner [--grid 15x40] [--relative] [--track FILE] [--runs N] [--json]
                                                time one planning cycle with one opponent ahead
  run (--link TEXT | --scenario FILE.json | --track FILE|ID [--mode nr|ag|cd|custom] [--weights W,..]
      [--opponent raceline|reactive|none] [--gap M] [--offset M] [--ego-s M] [--ego-n M] [--seed N]
      [--distance M] [--no-respawn]) [--track FILE] [--trace FILE.csv|FILE.json] [--json]
                                                run one scenario; print its metrics, link and digest
  campaign --track FILE|ID --opponent raceline|reactive --modes nr,ag,cd[,rl] [--policy FILE]
      [--scenarios N] [--seed N] [--threads N] [--scales K=V,...] [--shard K/N [--out PART.json]]
      [--prediction last-plan|current-plan|response] [--json]
                                                the paper's Table I for one track and opponent kind
  reproduce --tracks DIR [--quick] [--out FILE.md] [--shard K/N] [--threads N] [--policy FILE]
      [--scenarios N] [--distance M] [--wasm-timings FILE] [--json]
                                                the paper's Tables I-III, runtime and a sweep of DIR
  merge PARTS... [--out FILE.md] [--json]       combine the part files of --shard runs
  train [--track FILE|ID,...] [--steps N] [--envs N] [--seed N] [--threads N] --out FILE.safetensors
      [--respawn] [--episode-steps N] [--failure-penalty X] [--save-every N] [--init FILE]
      [--learning-rate X] [--closeness-penalty X] [--braking-starts F] [--log FILE.jsonl]
      [--prediction last-plan|current-plan|response] [--obs-version 1|2] [--json]
                                                train the RL behaviour selector with PPO
  select --policies FILE[,FILE...] [--scenarios N] [--seed N] [--threads N]
      [--max-time-ratio R] [--prediction last-plan|current-plan|response] [--json]
                                                rank policies on our own tracks, name the best
  distill [--policy FILE] --out FILE.safetensors [--track FILE|ID,...] [--opponents raceline,reactive]
      [--scenarios N] [--seed N] [--shield S] [--rounds N] [--epochs N] [--learning-rate X]
      [--foresight-weight W] [--logit-anchor W] [--threads N] [--prediction last-plan|current-plan|response] [--json]
                                                teach the policy the lookahead shield's choices
  raceline --track FILE [--vehicle FILE] --out FILE.json
                                                optimise the raceline, write a track file caching it
  soak --tracks DIR [--laps N] [--threads N] [--json]
                                                every track in DIR x nr,ag,cd,rl, alone and with a
                                                reactive opponent: no panic, every state finite
  help                                          this text";

#[cfg(not(target_arch = "wasm32"))]
fn main() {
    let argv: Vec<String> = std::env::args().skip(1).collect();
    let Some((command, rest)) = argv.split_first() else {
        eprintln!("{USAGE}");
        std::process::exit(args::EXIT_USAGE);
    };
    let outcome = match command.as_str() {
        "serve" => serve::main(rest),
        "author" => author::main(rest),
        "lap-time" => lap_time::main(rest),
        "lap" => lap::main(rest),
        "bench" => bench::main(rest),
        "raceline" => raceline_cmd::main(rest),
        "run" => run::main(rest),
        "campaign" => campaign_cmd::main(rest),
        "reproduce" => reproduce::main(rest),
        "merge" => merge::main(rest),
        "train" => train::main(rest),
        "select" => select_cmd::main(rest),
        "distill" => distill::main(rest),
        "soak" => soak::main(rest),
        "help" | "--help" | "-h" => {
            println!("{USAGE}");
            Ok(())
        }
        other => Err(failure::Failure::usage(format!("unknown command `{other}` (try `overtake help`)"))),
    };
    if let Err(failure) = outcome {
        eprintln!("overtake: {}", failure.message);
        std::process::exit(failure.code);
    }
}

// The CLI is native only; the wasm build of this target exists only because cargo builds every
// target for `cargo test --target wasm32-unknown-unknown`.
#[cfg(target_arch = "wasm32")]
fn main() {}
