//! `overtake merge PARTS... [--out FILE] [--json]`: combines the part files of `campaign
//! --shard` or `reproduce --shard` into the output the unsharded command gives.

use overtake::results::{self, Part, render};

use crate::args::{self, Spec};
use crate::failure::Failure;
use crate::output;

const SPEC: Spec = Spec { options: &["out"], flags: &["json"] };

/// Runs `overtake merge` with the arguments after the subcommand name.
pub fn main(argv: &[String]) -> Result<(), Failure> {
    let (parsed, files) = args::parse_with_positional("merge", argv, &SPEC)?;
    if files.is_empty() {
        return Err(Failure::usage("merge: give the part files, e.g. `overtake merge parts/*.json`"));
    }
    let parts = files
        .iter()
        .map(|file| {
            let text =
                std::fs::read_to_string(file).map_err(|e| Failure::usage(format!("merge: {file}: {e}")))?;
            Part::from_json(file, &text)
                .map(|part| (file.clone(), part))
                .map_err(|e| Failure::usage(format!("merge: {e}")))
        })
        .collect::<Result<Vec<_>, Failure>>()?;
    let merged = results::merge(&parts).map_err(Failure::usage)?;
    if render::is_campaign(&merged) {
        if parsed.value("out").is_some() {
            return Err(Failure::usage(
                "merge: --out is for reproduce parts; campaign parts print their table",
            ));
        }
        return output::campaign(&merged, parsed.flag("json"));
    }
    output::reproduce(&merged, parsed.value("out"), parsed.flag("json"), "merge")
}
