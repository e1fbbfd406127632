//! Scenario links: a [`Scenario`] as short, versioned, hand-editable text for a URL hash, so a run
//! is shared by copying the page's address (`…/#v1.t=monza;…`).
//!
//! # Format, version 1
//!
//! ```text
//! v1.t=yas_marina;seed=1;ego=0,0,-;mode=nr;opp=reactive,60,0,-;respawn=1;dist=-
//! ```
//!
//! The version prefix `v1.`, then seven `key=value` fields separated by `;`. Every field is
//! required and appears once; decode takes them in any order, encode writes this order:
//!
//! | key | value |
//! |---|---|
//! | `t` | track id |
//! | `seed` | the seed, a decimal `u64` |
//! | `ego` | `s,n,v`: start arc length, lateral offset and speed |
//! | `mode` | `nr`, `ag`, `cd`, `rl` (the RL behaviour selector), or five custom weights `w_rl,w_v,w_a,w_pr,w_c` |
//! | `opp` | `-` (none) or up to four opponents separated by `:`, each `kind,gap,n,v` with `kind` `raceline` or `reactive` |
//! | `respawn` | `1` or `0` |
//! | `dist` | distance in m, or `-` for one lap |
//!
//! A speed of `-` is the raceline's speed there. A custom mode with NR's weights, say, reads
//! `mode=50,10,500,1e5,1e8`; two opponents `opp=raceline,60,0,-:reactive,120,-2.5,40`.
//!
//! Links use only letters, digits and `-._,;=:` (all URL-hash safe); decode rejects anything
//! outside letters, digits and ``-._~!$'()*+,;=:@`` before reading a field, and input over
//! [`MAX_LINK_BYTES`]. A leading `#` (as in `location.hash`) is ignored.
//!
//! # Numbers
//!
//! Numbers are `-?D[.D][e[-]D]` with `D` one or more ASCII digits. Encode writes the shorter of
//! Rust's `{}` and `{:e}` forms of the `f64` (`{}` on a tie): both are the shortest digits that
//! parse back to the same bits, so a decoded scenario equals the encoded one exactly, and the
//! exponent form bounds every number to 24 characters (`1e-300` instead of 300 zeros). Decode
//! rejects the other spellings `str::parse::<f64>` accepts (`+1`, `.5`, `5.`, `1E5`, `1e+5`, `inf`,
//! `NaN`) so a value has one canonical form and a tampered link fails loudly, and rejects numbers
//! that overflow to infinity. The seed is plain decimal digits within `u64`.
//!
//! # Versions
//!
//! [`decode`] dispatches on the prefix to one decoder per version; a later format gets its own
//! `v2` module next to [`v1`] and [`encode`] switches to it, while v1 links keep decoding. A
//! version this build does not know is [`LinkError::Version`].
//!
//! After parsing, decode calls [`Scenario::validate`], so out-of-range values are errors too.

use std::fmt;

use super::scenario::{EgoStart, MAX_OPPONENTS, Mode, OpponentKind, OpponentStart, Scenario};
use crate::planner::WeightSet;

/// The version [`encode`] writes.
pub const VERSION: u32 = 1;

/// Longest text [`decode`] reads, bytes. A valid scenario encodes to well under 1000 (every
/// number is at most 24 characters), so this only stops pasted junk early.
pub const MAX_LINK_BYTES: usize = 2048;

/// Why a link did not decode. Every message names the field and the offending value; opponents
/// are counted from 1 as they appear in the link.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum LinkError {
    /// The text is longer than [`MAX_LINK_BYTES`].
    TooLong {
        /// Its length, bytes.
        bytes: usize,
    },
    /// A character no link contains.
    Character {
        /// The character.
        ch: char,
        /// Its byte offset in the text (after a leading `#`).
        at: usize,
    },
    /// A version prefix this build does not read.
    Version {
        /// The prefix without its `.`, e.g. `v9`.
        version: String,
    },
    /// The text as a whole is malformed: empty, no version prefix, an empty field.
    Syntax(String),
    /// One field is unknown, duplicated, missing or malformed.
    Field {
        /// The key (`seed`) or the part of a compound field (`ego.s`, `gap`).
        field: String,
        /// The opponent (from 1) the part belongs to, if any.
        opponent: Option<usize>,
        /// The offending text, shortened if long; `None` when there is none (a missing field).
        value: Option<String>,
        /// What is wrong, e.g. "is not a number".
        problem: String,
    },
    /// The link parsed but the scenario is out of range: [`Scenario::validate`]'s message.
    Invalid(String),
}

impl fmt::Display for LinkError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LinkError::TooLong { bytes } => write!(f, "link is {bytes} bytes, at most {MAX_LINK_BYTES}"),
            LinkError::Character { ch, at } => {
                write!(
                    f,
                    "link has the character {ch:?} at byte {at}; links use only letters, digits and -._~!$'()*+,;=:@"
                )
            }
            LinkError::Version { version } => {
                write!(f, "link version `{version}` is not supported (this build reads v{VERSION})")
            }
            LinkError::Syntax(message) => write!(f, "link: {message}"),
            LinkError::Field { field, opponent, value, problem } => {
                write!(f, "link field `{field}`")?;
                if let Some(i) = opponent {
                    write!(f, " of opponent {i}")?;
                }
                match value {
                    Some(v) => write!(f, ": `{v}` {problem}"),
                    None => write!(f, " {problem}"),
                }
            }
            LinkError::Invalid(message) => write!(f, "link: {message}"),
        }
    }
}

impl std::error::Error for LinkError {}

/// `scenario` as a link of the current version (without the `#`). For a scenario that passes
/// [`Scenario::validate`], `decode(&encode(s)) == Ok(s)` bit for bit; any other scenario encodes
/// to a link that decode rejects.
pub fn encode(scenario: &Scenario) -> String {
    v1::encode(scenario)
}

/// The scenario link inside a page address or URL hash: what follows the first `#` (all of
/// `text` when it has none), up to the first `&`, where the page's own options begin
/// (`…;dist=-&follow=1&at=120`). `&` is not a link character, so the cut is unambiguous, and a
/// page address pasted whole replays like its bare link.
pub fn scenario_part(text: &str) -> &str {
    let fragment = text.split_once('#').map_or(text, |(_, after)| after);
    fragment.split_once('&').map_or(fragment, |(link, _)| link)
}

/// The value of page option `key` in a page address or URL hash (`…;dist=-&follow=1&policy=careful`):
/// the first `key=value` among the `&`-separated options after the scenario link, if any. The
/// page validates its options; callers check the value they read.
pub fn page_option<'a>(text: &'a str, key: &str) -> Option<&'a str> {
    let fragment = text.split_once('#').map_or(text, |(_, after)| after);
    let (_, options) = fragment.split_once('&')?;
    options.split('&').find_map(|option| option.strip_prefix(key)?.strip_prefix('='))
}

/// The scenario a link of any supported version describes, checked with [`Scenario::validate`].
/// A leading `#` is ignored. Never panics, whatever the input.
pub fn decode(text: &str) -> Result<Scenario, LinkError> {
    // Length first, so nothing below ever walks a huge paste.
    if text.len() > MAX_LINK_BYTES {
        return Err(LinkError::TooLong { bytes: text.len() });
    }
    let text = text.strip_prefix('#').unwrap_or(text);
    if text.is_empty() {
        return Err(LinkError::Syntax(format!("the link is empty; it starts with `v{VERSION}.`")));
    }
    // The character set once here, so the per-version parsers see ASCII only and every later
    // message can quote input without escaping.
    if let Some((at, ch)) = text.char_indices().find(|&(_, c)| !is_link_char(c)) {
        return Err(LinkError::Character { ch, at });
    }
    let (version, body) = text.split_once('.').unwrap_or((text, ""));
    let is_version =
        version.len() > 1 && version.starts_with('v') && version.bytes().skip(1).all(|b| b.is_ascii_digit());
    if !is_version {
        return Err(LinkError::Syntax(format!(
            "a link starts with a version such as `v{VERSION}.`, not `{}`",
            shown(text)
        )));
    }
    let scenario = match version {
        "v1" => v1::decode(body)?,
        _ => return Err(LinkError::Version { version: shown(version) }),
    };
    scenario.validate().map_err(LinkError::Invalid)?;
    Ok(scenario)
}

/// Whether `c` may appear in a link: RFC 3986 unreserved and sub-delimiters plus `:` and `@`,
/// the characters a URL fragment carries without percent-encoding.
fn is_link_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || "-._~!$'()*+,;=:@".contains(c)
}

/// `text` cut to 32 characters (with `…`), so an error quoting a long value stays one line.
fn shown(text: &str) -> String {
    const MAX: usize = 32;
    if text.chars().count() <= MAX {
        text.to_owned()
    } else {
        text.chars().take(MAX).chain(['…']).collect()
    }
}

/// Version 1 of the format (see the module documentation).
pub mod v1 {
    use super::*;

    /// The keys in the order encode writes them.
    const KEYS: [&str; 7] = ["t", "seed", "ego", "mode", "opp", "respawn", "dist"];

    /// `scenario` as a v1 link.
    pub fn encode(scenario: &Scenario) -> String {
        let mut out = String::with_capacity(96);
        out.push_str("v1.t=");
        out.push_str(&scenario.track);
        out.push_str(";seed=");
        out.push_str(&scenario.seed.to_string());
        let e = &scenario.ego;
        out.push_str(";ego=");
        push_list(&mut out, &[number(e.s_m), number(e.n_m), optional(e.v_mps)]);
        out.push_str(";mode=");
        match &scenario.mode {
            Mode::Custom(w) => push_list(&mut out, &w.as_array().map(number)),
            preset => out.push_str(preset.name()),
        }
        out.push_str(";opp=");
        if scenario.opponents.is_empty() {
            out.push('-');
        }
        for (i, o) in scenario.opponents.iter().enumerate() {
            if i > 0 {
                out.push(':');
            }
            out.push_str(o.kind.name());
            out.push(',');
            push_list(&mut out, &[number(o.gap_m), number(o.n_m), optional(o.v_mps)]);
        }
        out.push_str(";respawn=");
        out.push(if scenario.respawn { '1' } else { '0' });
        out.push_str(";dist=");
        out.push_str(&optional(scenario.distance_m));
        out
    }

    /// The scenario in a v1 link's `body` (the text after `v1.`), not yet validated.
    pub fn decode(body: &str) -> Result<Scenario, LinkError> {
        if body.is_empty() {
            return Err(LinkError::Syntax("the link has a version but no fields".to_owned()));
        }
        let mut values: [Option<&str>; KEYS.len()] = [None; KEYS.len()];
        for (i, field) in body.split(';').enumerate() {
            if field.is_empty() {
                return Err(LinkError::Syntax(format!("field {} is empty (a stray `;`?)", i + 1)));
            }
            let Some((key, value)) = field.split_once('=') else {
                return Err(field_error(shown(field), None, None, "is not key=value"));
            };
            let Some(slot) = KEYS.iter().position(|k| *k == key) else {
                let problem = format!("is not a v1 key (the keys are {})", KEYS.join(", "));
                return Err(field_error(shown(key), None, Some(value), &problem));
            };
            if values[slot].is_some() {
                return Err(field_error(key.to_owned(), None, Some(value), "repeats a field given before"));
            }
            values[slot] = Some(value);
        }
        if let Some(slot) = values.iter().position(Option::is_none) {
            return Err(field_error(KEYS[slot].to_owned(), None, None, "is missing"));
        }
        let [track, seed, ego, mode, opp, respawn, dist] = values.map(Option::unwrap_or_default);

        // Digits only: `u64::from_str` would also take a leading `+`.
        let seed = Some(seed)
            .filter(|t| !t.is_empty() && t.bytes().all(|b| b.is_ascii_digit()))
            .and_then(|t| t.parse::<u64>().ok())
            .ok_or_else(|| {
                field_error("seed".to_owned(), None, Some(seed), "is not a whole number in 0..=2^64-1")
            })?;
        let [s, n, v] = parts::<3>(ego, "ego", None, "s,n,v")?;
        let ego = EgoStart {
            s_m: parse_number(s, "ego.s", None)?,
            n_m: parse_number(n, "ego.n", None)?,
            v_mps: parse_optional(v, "ego.v", None)?,
        };
        let mode = match Mode::preset(mode) {
            Some(preset) => preset,
            None if !mode.contains(',') && !is_number(mode) => {
                return Err(field_error(
                    "mode".to_owned(),
                    None,
                    Some(mode),
                    "is not nr, ag, cd, rl or five weights w_rl,w_v,w_a,w_pr,w_c",
                ));
            }
            None => {
                let w = parts::<5>(mode, "mode", None, "w_rl,w_v,w_a,w_pr,w_c")?;
                let mut weights = [0.0; 5];
                for (slot, (text, name)) in
                    weights.iter_mut().zip(w.iter().zip(["w_rl", "w_v", "w_a", "w_pr", "w_c"]))
                {
                    *slot = parse_number(text, &format!("mode.{name}"), None)?;
                }
                // Unchecked here: validate reports a weight out of range with the others.
                let [raceline, velocity, acceleration, proximity, collision] = weights;
                Mode::Custom(WeightSet { raceline, velocity, acceleration, proximity, collision })
            }
        };
        let opponents = if opp == "-" { Vec::new() } else { parse_opponents(opp)? };
        let respawn = match respawn {
            "1" => true,
            "0" => false,
            other => return Err(field_error("respawn".to_owned(), None, Some(other), "must be 1 or 0")),
        };
        let distance_m = parse_optional(dist, "dist", None)?;
        Ok(Scenario { track: track.to_owned(), seed, ego, mode, opponents, respawn, distance_m })
    }

    /// The `opp` field's opponents (`kind,gap,n,v` separated by `:`).
    fn parse_opponents(opp: &str) -> Result<Vec<OpponentStart>, LinkError> {
        let count = opp.split(':').count();
        if count > MAX_OPPONENTS {
            let problem = format!("lists {count} opponents, at most {MAX_OPPONENTS}");
            return Err(field_error("opp".to_owned(), None, Some(opp), &problem));
        }
        opp.split(':')
            .enumerate()
            .map(|(i, item)| {
                let index = Some(i + 1);
                let [kind, gap, n, v] = parts::<4>(item, "opp", index, "kind,gap,n,v")?;
                let kind = OpponentKind::from_name(kind).ok_or_else(|| {
                    field_error("kind".to_owned(), index, Some(kind), "is not raceline or reactive")
                })?;
                Ok(OpponentStart {
                    kind,
                    gap_m: parse_number(gap, "gap", index)?,
                    n_m: parse_number(n, "n", index)?,
                    v_mps: parse_optional(v, "v", index)?,
                })
            })
            .collect()
    }

    /// The `N` comma-separated parts of `value`, or an error naming the expected `layout`.
    fn parts<'a, const N: usize>(
        value: &'a str,
        field: &str,
        opponent: Option<usize>,
        layout: &str,
    ) -> Result<[&'a str; N], LinkError> {
        let list: Vec<&str> = value.split(',').collect();
        list.try_into().map_err(|list: Vec<&str>| {
            let problem = format!("has {} values, expected {N} ({layout})", list.len());
            field_error(field.to_owned(), opponent, Some(value), &problem)
        })
    }

    /// `text` as a finite number in the link's number syntax.
    fn parse_number(text: &str, field: &str, opponent: Option<usize>) -> Result<f64, LinkError> {
        if !is_number(text) {
            let problem = "is not a number (links write plain decimals such as 60, -2.5 or 1e-7)";
            return Err(field_error(field.to_owned(), opponent, Some(text), problem));
        }
        match text.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(field_error(field.to_owned(), opponent, Some(text), "is too large for a number")),
        }
    }

    /// `-` as `None`, anything else as [`parse_number`].
    fn parse_optional(text: &str, field: &str, opponent: Option<usize>) -> Result<Option<f64>, LinkError> {
        if text == "-" { Ok(None) } else { parse_number(text, field, opponent).map(Some) }
    }

    /// Whether `text` is `-?D[.D][e[-]D]` (D: one or more ASCII digits).
    fn is_number(text: &str) -> bool {
        let b = text.as_bytes();
        let mut i = usize::from(b.first() == Some(&b'-'));
        let digits = |i: &mut usize| {
            let start = *i;
            while b.get(*i).is_some_and(u8::is_ascii_digit) {
                *i += 1;
            }
            *i > start
        };
        if !digits(&mut i) {
            return false;
        }
        if b.get(i) == Some(&b'.') {
            i += 1;
            if !digits(&mut i) {
                return false;
            }
        }
        if b.get(i) == Some(&b'e') {
            i += 1;
            if b.get(i) == Some(&b'-') {
                i += 1;
            }
            if !digits(&mut i) {
                return false;
            }
        }
        i == b.len()
    }

    /// A field error; `value` is shortened for the message.
    fn field_error(field: String, opponent: Option<usize>, value: Option<&str>, problem: &str) -> LinkError {
        LinkError::Field { field, opponent, value: value.map(shown), problem: problem.to_owned() }
    }

    /// `v` in the shorter of its `{}` and `{:e}` forms (see the module documentation).
    fn number(v: f64) -> String {
        let (plain, exponent) = (format!("{v}"), format!("{v:e}"));
        if exponent.len() < plain.len() { exponent } else { plain }
    }

    /// `v` as [`number`], `None` as `-`.
    fn optional(v: Option<f64>) -> String {
        v.map_or_else(|| "-".to_owned(), number)
    }

    /// `items` joined by `,`.
    fn push_list(out: &mut String, items: &[String]) {
        out.push_str(&items.join(","));
    }
}
