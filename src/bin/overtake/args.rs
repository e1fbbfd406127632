//! A small, strict command-line parser: `--name value` options and `--flag` switches.
//! Anything unknown is an error that names it, so a typo never runs with defaults.

use std::collections::BTreeMap;

/// Exit code for bad flags, files or values (the CLI contract).
pub const EXIT_USAGE: i32 = 2;

/// What a subcommand accepts.
pub struct Spec {
    /// Options that take a value, without the leading `--`.
    pub options: &'static [&'static str],
    /// Switches without a value, without the leading `--`.
    pub flags: &'static [&'static str],
}

/// Parsed options and switches of one subcommand.
#[derive(Debug, Default)]
pub struct Parsed {
    options: BTreeMap<String, String>,
    flags: Vec<String>,
}

impl Parsed {
    /// The value given for `--name`, if any.
    pub fn value(&self, name: &str) -> Option<&str> {
        self.options.get(name).map(String::as_str)
    }

    /// Whether `--name` was given.
    pub fn flag(&self, name: &str) -> bool {
        self.flags.iter().any(|f| f == name)
    }

    /// `--name` parsed as `T`, or `default` when absent; the error names flag and value.
    pub fn parse_or<T: std::str::FromStr>(&self, name: &str, default: T, what: &str) -> Result<T, String> {
        match self.value(name) {
            None => Ok(default),
            Some(raw) => raw.parse().map_err(|_| format!("--{name} `{raw}` is not {what}")),
        }
    }

    /// As [`Parsed::parse_or`], and the value must lie in `range` (NaN never does); the error
    /// names the command, the flag, the value and the range.
    pub fn parse_within<T>(
        &self,
        command: &str,
        name: &str,
        default: T,
        range: std::ops::RangeInclusive<T>,
        what: &str,
    ) -> Result<T, String>
    where
        T: std::str::FromStr + PartialOrd + std::fmt::Display,
    {
        let value = self.parse_or(name, default, what)?;
        if !range.contains(&value) {
            // The text as typed where there is one (`nan`, not the parsed `NaN`).
            let shown = self.value(name).map_or_else(|| value.to_string(), str::to_string);
            return Err(format!(
                "{command}: --{name} {shown} must be within {}..={}",
                range.start(),
                range.end()
            ));
        }
        Ok(value)
    }
}

/// Parses `args` (after the subcommand name) against `spec`; any argument that is not an
/// option is an error.
pub fn parse(command: &str, args: &[String], spec: &Spec) -> Result<Parsed, String> {
    let (parsed, positional) = parse_with_positional(command, args, spec)?;
    match positional.first() {
        Some(arg) => Err(format!("{command}: unexpected argument `{arg}`")),
        None => Ok(parsed),
    }
}

/// As [`parse`], also returning the arguments that are not options (e.g. `merge`'s files), in order.
pub fn parse_with_positional(
    command: &str,
    args: &[String],
    spec: &Spec,
) -> Result<(Parsed, Vec<String>), String> {
    let mut parsed = Parsed::default();
    let mut positional = Vec::new();
    let mut iter = args.iter();
    while let Some(arg) = iter.next() {
        let Some(name) = arg.strip_prefix("--") else {
            positional.push(arg.clone());
            continue;
        };
        let (name, inline) = match name.split_once('=') {
            Some((n, v)) => (n, Some(v.to_owned())),
            None => (name, None),
        };
        if spec.flags.contains(&name) {
            if inline.is_some() {
                return Err(format!("{command}: --{name} takes no value"));
            }
            parsed.flags.push(name.to_owned());
        } else if spec.options.contains(&name) {
            let value = match inline {
                Some(v) => v,
                None => iter.next().cloned().ok_or_else(|| format!("{command}: --{name} needs a value"))?,
            };
            if parsed.options.insert(name.to_owned(), value).is_some() {
                return Err(format!("{command}: --{name} given twice"));
            }
        } else {
            return Err(format!("{command}: unknown option `--{name}`"));
        }
    }
    Ok((parsed, positional))
}
