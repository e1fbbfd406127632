//! Scenario links (`overtake::sim::link`) and the Scenario's JSON form: exact round trips, the
//! pinned v1 format, strict rejection with messages naming the field; natively and in Node.

use overtake::planner::WeightSet;
use overtake::rng::Rng;
use overtake::sim::link::{self, LinkError, MAX_LINK_BYTES};
use overtake::sim::scenario::{
    DISTANCE_RANGE_M, MAX_GAP_M, MAX_OFFSET_M, MAX_OPPONENTS, MAX_SPEED_MPS, MAX_START_S_M, MIN_GAP_M,
};
use overtake::sim::{EgoStart, Mode, OpponentKind, OpponentStart, Scenario};
use wasm_bindgen_test::wasm_bindgen_test;

/// The paper's scenario on Yas Marina in v1: this string must keep decoding in every later build.
const PAPER_V1: &str = "v1.t=yas_marina;seed=1;ego=0,0,-;mode=nr;opp=reactive,60,0,-;respawn=1;dist=-";

/// A scenario exercising every field, and its v1 link (pins the number forms and separators).
fn awkward() -> (Scenario, &'static str) {
    let scenario = Scenario {
        track: "monza-2".to_owned(),
        seed: u64::MAX,
        ego: EgoStart { s_m: 5544.999999999999, n_m: 0.1 + 0.2, v_mps: Some(1e-7) },
        mode: Mode::Custom(WeightSet { raceline: 1e12, velocity: 0.0, ..WeightSet::NR }),
        opponents: vec![
            OpponentStart { kind: OpponentKind::Raceline, gap_m: 60.0, n_m: -0.0, v_mps: None },
            OpponentStart { kind: OpponentKind::Reactive, gap_m: 1500.5, n_m: -2.5, v_mps: Some(40.0) },
        ],
        respawn: false,
        distance_m: Some(5000.0),
    };
    let link = "v1.t=monza-2;seed=18446744073709551615;ego=5544.999999999999,0.30000000000000004,1e-7;\
                mode=1e12,0,500,1e5,1e8;opp=raceline,60,-0,-:reactive,1500.5,-2.5,40;respawn=0;dist=5e3";
    (scenario, link)
}

/// Equal, and bit for bit: `Debug` prints each f64 in its shortest round-trip form and tells
/// -0.0 from 0.0, which `==` does not.
fn assert_same(a: &Scenario, b: &Scenario) {
    assert_eq!(a, b);
    assert_eq!(format!("{a:?}"), format!("{b:?}"));
}

/// Encodes, checks the text is URL-hash safe and short, decodes, and compares exactly.
fn round_trip(scenario: &Scenario) {
    scenario.validate().unwrap();
    let text = link::encode(scenario);
    assert!(text.starts_with("v1."), "{text}");
    assert!(text.len() <= MAX_LINK_BYTES, "{} bytes: {text}", text.len());
    assert!(text.chars().all(|c| c.is_ascii_alphanumeric() || "-._,;=:".contains(c)), "{text}");
    let back = link::decode(&text).unwrap_or_else(|e| panic!("{text}: {e}"));
    assert_same(&back, scenario);
    assert_eq!(link::encode(&back), text);
}

/// The message of decoding `text`, which must fail.
fn error(text: &str) -> String {
    match link::decode(text) {
        Ok(s) => panic!("{text:?} decoded to {s:?}"),
        Err(e) => e.to_string(),
    }
}

/// `error(text)` contains every one of `parts`.
fn assert_rejected(text: &str, parts: &[&str]) {
    let message = error(text);
    for part in parts {
        assert!(message.contains(part), "{text:?}: message {message:?} lacks {part:?}");
    }
}

/// The awkward link with `from` replaced by `to` (which must occur exactly once).
fn tampered(from: &str, to: &str) -> String {
    let (_, text) = awkward();
    assert_eq!(text.matches(from).count(), 1, "{from}");
    text.replace(from, to)
}

#[wasm_bindgen_test(unsupported = test)]
fn golden_v1_links_keep_decoding() {
    let paper = Scenario::paper("yas_marina", OpponentKind::Reactive, Mode::Nr);
    assert_eq!(link::encode(&paper), PAPER_V1);
    assert_same(&link::decode(PAPER_V1).unwrap(), &paper);
    let (scenario, text) = awkward();
    assert_eq!(link::encode(&scenario), text);
    assert_same(&link::decode(text).unwrap(), &scenario);
    // A location.hash, and fields in another order, read the same.
    assert_same(&link::decode(&format!("#{PAPER_V1}")).unwrap(), &paper);
    let shuffled = "v1.dist=-;respawn=1;opp=reactive,60,0,-;mode=nr;ego=0,0,-;seed=1;t=yas_marina";
    assert_same(&link::decode(shuffled).unwrap(), &paper);
}

#[wasm_bindgen_test(unsupported = test)]
fn scenarios_round_trip_exactly() {
    let (awkward, _) = awkward();
    round_trip(&awkward);
    for mode in [Mode::Nr, Mode::Ag, Mode::Cd, Mode::Custom(WeightSet::NR), Mode::Rl] {
        for kind in [OpponentKind::Raceline, OpponentKind::Reactive] {
            round_trip(&Scenario::paper("yas_marina", kind, mode));
        }
    }
    // Every Option combination, 0..=4 opponents alternating kinds, extreme and awkward numbers.
    let speeds = [None, Some(0.0), Some(MAX_SPEED_MPS), Some(0.1 + 0.2), Some(1e-7)];
    let distances = [None, Some(DISTANCE_RANGE_M.0), Some(DISTANCE_RANGE_M.1), Some(5544.999999999999)];
    for count in 0..=MAX_OPPONENTS {
        for (i, &ego_v) in speeds.iter().enumerate() {
            for &distance_m in &distances {
                let opponents = (0..count)
                    .map(|k| OpponentStart {
                        kind: if k % 2 == 0 { OpponentKind::Reactive } else { OpponentKind::Raceline },
                        gap_m: [MIN_GAP_M, MAX_GAP_M, 60.0, 100.0 / 3.0][k % 4],
                        n_m: [-MAX_OFFSET_M, MAX_OFFSET_M, 5e-324, -f64::MIN_POSITIVE][k % 4],
                        v_mps: speeds[(i + k + 1) % speeds.len()],
                    })
                    .collect();
                round_trip(&Scenario {
                    track: "a".to_owned(),
                    seed: [0, 1, u64::MAX][count % 3],
                    ego: EgoStart { s_m: [0.0, MAX_START_S_M, 1e-300][i % 3], n_m: -1.5, v_mps: ego_v },
                    mode: Mode::Custom(WeightSet {
                        raceline: 1e12,
                        velocity: 0.0,
                        acceleration: 0.1 + 0.2,
                        proximity: 1e-7,
                        collision: 5544.999999999999,
                    }),
                    opponents,
                    respawn: count % 2 == 0,
                    distance_m,
                });
            }
        }
    }
}

#[wasm_bindgen_test(unsupported = test)]
fn the_longest_valid_scenario_fits_the_limit() {
    // Every number at its longest form (24 characters), the longest track name, four opponents.
    let long = -1.2345678901234567e-300;
    let w = 1.2345678901234567e-300;
    let scenario = Scenario {
        track: "x".repeat(64),
        seed: u64::MAX,
        ego: EgoStart { s_m: w, n_m: long, v_mps: Some(w) },
        mode: Mode::Custom(WeightSet {
            raceline: w,
            velocity: w,
            acceleration: w,
            proximity: w,
            collision: w,
        }),
        opponents: vec![
            OpponentStart {
                kind: OpponentKind::Reactive,
                gap_m: 1234.5678901234567,
                n_m: long,
                v_mps: Some(w)
            };
            MAX_OPPONENTS
        ],
        respawn: true,
        distance_m: Some(12345.678901234567),
    };
    let text = link::encode(&scenario);
    assert!(text.len() < 1000, "{} bytes", text.len());
    round_trip(&scenario);
}

#[wasm_bindgen_test(unsupported = test)]
fn structural_errors_name_the_field() {
    assert_rejected(
        &tampered(";dist=5e3", ";dist=5e3;foo=1"),
        &["link field `foo`: `1` is not a v1 key", "seed"],
    );
    assert_rejected(
        &tampered(";respawn=0", ";respawn=0;seed=2"),
        &["link field `seed`: `2` repeats a field"],
    );
    assert_rejected(&tampered(";dist=5e3", ""), &["link field `dist` is missing"]);
    assert_rejected(&tampered(";dist=5e3", ";dist=5e3;"), &["field 8 is empty"]);
    assert_rejected(&tampered(";dist=5e3", ";dist"), &["link field `dist` is not key=value"]);
    assert_rejected("v1.", &["no fields"]);
    assert_rejected(
        &tampered("ego=5544.999999999999,", "ego="),
        &["`ego`", "has 2 values, expected 3 (s,n,v)"],
    );
    assert_rejected(&tampered("raceline,60,-0,-", "raceline,60,-0"), &["`opp` of opponent 1", "expected 4"]);
    assert_rejected(
        &tampered("raceline,", "racecar,"),
        &["link field `kind` of opponent 1: `racecar` is not"],
    );
    assert_rejected(&tampered("respawn=0", "respawn=yes"), &["link field `respawn`: `yes` must be 1 or 0"]);
    assert_rejected(&tampered("respawn=0", "respawn=0x"), &["`respawn`: `0x`"]);
    // Wrong weight counts, an unknown preset, too many opponents.
    assert_rejected(&tampered("1e12,0,500,1e5,1e8", "1,2,3"), &["`mode`: `1,2,3` has 3 values, expected 5"]);
    assert_rejected(&tampered("1e12,0,500,1e5,1e8", "1,2,3,4,5,6"), &["has 6 values, expected 5"]);
    assert_rejected(
        &tampered("1e12,0,500,1e5,1e8", "fast"),
        &["`mode`: `fast` is not nr, ag, cd, rl or five"],
    );
    assert_rejected(&tampered("1e12,0,500,1e5,1e8", "NR"), &["`NR` is not nr"]);
    let five = ["reactive,60,0,-"; 5].join(":");
    assert_rejected(
        &tampered("raceline,60,-0,-:reactive,1500.5,-2.5,40", &five),
        &["lists 5 opponents, at most 4"],
    );
}

#[wasm_bindgen_test(unsupported = test)]
fn malformed_numbers_are_rejected() {
    assert_eq!(
        error(&tampered("reactive,1500.5", "reactive,abc")),
        "link field `gap` of opponent 2: `abc` is not a number (links write plain decimals such as 60, -2.5 or 1e-7)"
    );
    for bad in [
        "NaN", "nan", "inf", "-inf", "infinity", "+1", ".5", "5.", "1E5", "1e+5", "0x10", "1_0", "", "1e",
        "--1",
    ] {
        let message = error(&tampered("-2.5,40", &format!("-2.5,{bad}")));
        assert!(
            message.contains(&format!("link field `v` of opponent 2: `{bad}` is not a number")),
            "{message}"
        );
    }
    assert_rejected(&tampered("dist=5e3", "dist=1e400"), &["`dist`: `1e400` is too large"]);
    assert_rejected(&tampered("dist=5e3", "dist=-1e309"), &["`dist`: `-1e309` is too large"]);
    assert_rejected(
        &tampered("ego=5544.999999999999", "ego=1,5"),
        &["`ego`: `1,5,0.30000000000000004,1e-7` has 4"],
    );
    assert_rejected(&tampered("1e12,0", "1e12,-"), &["link field `mode.w_v`: `-` is not a number"]);
    for seed in ["-1", "+1", "18446744073709551616", "1.0", "", "1e3"] {
        let message = error(&tampered("seed=18446744073709551615", &format!("seed={seed}")));
        assert!(message.contains(&format!("link field `seed`: `{seed}` is not a whole number")), "{message}");
    }
}

#[wasm_bindgen_test(unsupported = test)]
fn out_of_range_values_are_rejected() {
    assert_eq!(
        error(&tampered("reactive,1500.5", "reactive,5000")),
        "link: opponents[1].gap_m is 5000, must be within 6..=2000"
    );
    assert_rejected(&tampered("raceline,60", "raceline,5"), &["opponents[0].gap_m is 5"]);
    assert_rejected(
        &tampered("0.30000000000000004", "50"),
        &["link: ego.n_m is 50, must be within -30..=30"],
    );
    assert_rejected(
        &tampered("ego=5544.999999999999", "ego=-5"),
        &["link: ego.s_m is -5, must be within 0..=100000"],
    );
    assert_rejected(&tampered(",1e-7;", ",-1;"), &["ego.v_mps is -1"]);
    assert_rejected(&tampered("-2.5,40", "-2.5,-40"), &["opponents[1].v_mps is -40"]);
    assert_rejected(
        &tampered("mode=1e12", "mode=-1"),
        &["link: mode custom: weight w_rl is -1, must be within 0..=1e12"],
    );
    assert_rejected(&tampered("mode=1e12", "mode=1.5e12"), &["weight w_rl is 1500000000000"]);
    assert_rejected(&tampered("dist=5e3", "dist=50"), &["distance_m is 50"]);
    assert_rejected(&tampered("t=monza-2", "t="), &["track ``"]);
    assert_rejected(&tampered("t=monza-2", "t=a.b"), &["track `a.b` must be"]);
    assert_rejected(&tampered("t=monza-2", &format!("t={}", "a".repeat(65))), &["must be 1-64"]);
}

#[wasm_bindgen_test(unsupported = test)]
fn versions_garbage_and_size_are_rejected() {
    assert_eq!(error("v9.t=yas_marina"), "link version `v9` is not supported (this build reads v1)");
    assert_eq!(error("#v2"), "link version `v2` is not supported (this build reads v1)");
    assert_rejected("v01.t=a", &["version `v01`"]);
    assert_rejected(
        &PAPER_V1[3..],
        &["starts with a version such as `v1.`, not `t=yas_marina;seed=1;ego=0,0,-;mo…`"],
    );
    assert_rejected("v.t=a", &["starts with a version"]);
    assert_rejected("V1.t=a", &["starts with a version"]);
    assert_rejected("", &["empty"]);
    assert_rejected("#", &["empty"]);
    assert_eq!(
        error("v1.t=ÿas"),
        "link has the character 'ÿ' at byte 5; links use only letters, digits and -._~!$'()*+,;=:@"
    );
    assert_rejected("v1.t=a b", &["' ' at byte 6"]);
    assert_rejected("v1.t=a%3B", &["'%' at byte 6"]);
    assert_rejected("v1.t=\u{0}", &["'\\0' at byte 5"]);
    assert_rejected("ÿÿÿÿ", &["'ÿ' at byte 0"]);
    assert_rejected("##v1.t=a", &["'#' at byte 0"]);
    assert_rejected(&format!("{PAPER_V1}&x=1"), &["'&'"]);
    // Too long, in bytes, even when every character is multi-byte.
    assert_eq!(error(&format!("v1.t={}", "a".repeat(3000))), "link is 3005 bytes, at most 2048");
    assert_rejected(&"ÿ".repeat(1025), &["link is 2050 bytes, at most 2048"]);
    assert!(matches!(link::decode(&"a".repeat(2049)), Err(LinkError::TooLong { bytes: 2049 })));
    // A long value is quoted shortened, so the message stays readable.
    let message = error(&tampered("dist=5e3", &format!("dist={}", "9".repeat(400))));
    assert!(message.contains("`dist`: `99999999999999999999999999999999…` is too large"), "{message}");
    assert!(message.len() < 120, "{message}");
}

#[wasm_bindgen_test(unsupported = test)]
fn errors_are_structured() {
    let e = link::decode(&tampered("reactive,1500.5", "reactive,abc")).unwrap_err();
    match &e {
        LinkError::Field { field, opponent, value, .. } => {
            assert_eq!((field.as_str(), *opponent, value.as_deref()), ("gap", Some(2), Some("abc")));
        }
        other => panic!("{other:?}"),
    }
    let source: &dyn std::error::Error = &e;
    assert!(source.to_string().starts_with("link field `gap`"));
    assert!(matches!(link::decode("v3.x"), Err(LinkError::Version { version }) if version == "v3"));
    assert!(matches!(link::decode("v1.t=ÿ"), Err(LinkError::Character { ch: 'ÿ', at: 5 })));
    assert!(matches!(link::decode(&tampered("dist=5e3", "dist=50")), Err(LinkError::Invalid(_))));
}

/// A random f64 within `lo..=hi`, often an awkward one: long digit strings, tiny magnitudes,
/// signed zero, the ends of the range.
fn draw(rng: &mut Rng, lo: f64, hi: f64) -> f64 {
    let specials =
        [0.0, -0.0, 0.1 + 0.2, 1e-7, 5e-324, f64::MIN_POSITIVE, 5544.999999999999, 1.0 / 3.0, lo, hi];
    let v = match rng.below(6) {
        0 => rng.uniform(lo, hi),
        1 => (rng.uniform(lo, hi) * 10.0).round() / 10.0,
        2 => specials[rng.below(specials.len() as u64) as usize],
        3 => rng.uniform(lo, hi) * 10f64.powi(-(rng.below(320) as i32)),
        4 => f64::from_bits(rng.next_u64()),
        _ => rng.uniform(lo, hi).round(),
    };
    if v.is_finite() && (lo..=hi).contains(&v) { v } else { rng.uniform(lo, hi) }
}

/// `None` or a [`draw`], even odds.
fn maybe(rng: &mut Rng, lo: f64, hi: f64) -> Option<f64> {
    if rng.below(2) == 0 { None } else { Some(draw(rng, lo, hi)) }
}

/// A random valid scenario.
fn random_scenario(rng: &mut Rng) -> Scenario {
    const TRACK_CHARS: &[u8] = b"abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-";
    let track_len = 1 + rng.below(64) as usize;
    let track =
        (0..track_len).map(|_| TRACK_CHARS[rng.below(TRACK_CHARS.len() as u64) as usize] as char).collect();
    let seed = match rng.below(4) {
        0 => u64::MAX,
        1 => rng.below(1000),
        _ => rng.next_u64(),
    };
    let ego = EgoStart {
        s_m: draw(rng, 0.0, MAX_START_S_M),
        n_m: draw(rng, -MAX_OFFSET_M, MAX_OFFSET_M),
        v_mps: maybe(rng, 0.0, MAX_SPEED_MPS),
    };
    let mode = match rng.below(4) {
        0 => Mode::Nr,
        1 => Mode::Ag,
        2 => Mode::Cd,
        _ => {
            let mut w = [0.0; 5];
            w.iter_mut().for_each(|x| *x = draw(rng, 0.0, 1e12));
            Mode::Custom(WeightSet::from_array(w).unwrap())
        }
    };
    let opponents = (0..rng.below(MAX_OPPONENTS as u64 + 1))
        .map(|_| OpponentStart {
            kind: if rng.below(2) == 0 { OpponentKind::Raceline } else { OpponentKind::Reactive },
            gap_m: draw(rng, MIN_GAP_M, MAX_GAP_M),
            n_m: draw(rng, -MAX_OFFSET_M, MAX_OFFSET_M),
            v_mps: maybe(rng, 0.0, MAX_SPEED_MPS),
        })
        .collect();
    let respawn = rng.below(2) == 0;
    let distance_m = maybe(rng, DISTANCE_RANGE_M.0, DISTANCE_RANGE_M.1);
    Scenario { track, seed, ego, mode, opponents, respawn, distance_m }
}

#[wasm_bindgen_test(unsupported = test)]
fn random_scenarios_round_trip_exactly() {
    let mut rng = Rng::new(20240607);
    for _ in 0..500 {
        round_trip(&random_scenario(&mut rng));
    }
}

#[wasm_bindgen_test(unsupported = test)]
fn mutated_links_never_panic() {
    // Replacement characters: the link alphabet, characters a link never has, multi-byte ones.
    let pool: Vec<char> = "abcvtsegmodrp019-.,;=:_~!$'()*+@#% &/?\u{0}\u{7f}ÿé€𝄞".chars().collect();
    let mut rng = Rng::new(99);
    let (mut decoded, mut rejected) = (0, 0);
    for i in 0..2000 {
        let base = if i % 2 == 0 { awkward().1.to_owned() } else { link::encode(&random_scenario(&mut rng)) };
        let mut chars: Vec<char> = base.chars().collect();
        let at = rng.below(chars.len() as u64 + 1) as usize;
        let ch = pool[rng.below(pool.len() as u64) as usize];
        match rng.below(3) {
            0 if at < chars.len() => chars[at] = ch,
            1 if at < chars.len() => {
                chars.remove(at);
            }
            _ => chars.insert(at, ch),
        }
        let text: String = chars.into_iter().collect();
        match link::decode(&text) {
            Ok(scenario) => {
                scenario.validate().unwrap_or_else(|e| panic!("{text}: decoded but {e}"));
                // Whatever decoded re-encodes to a link that decodes to it again.
                assert_same(&link::decode(&link::encode(&scenario)).unwrap(), &scenario);
                decoded += 1;
            }
            Err(e) => {
                assert!(e.to_string().starts_with("link"), "{e}");
                rejected += 1;
            }
        }
    }
    // Both outcomes occur: some edits stay valid (a digit for a digit), most break the link.
    assert!(decoded > 50 && rejected > 500, "decoded {decoded}, rejected {rejected}");
}

#[wasm_bindgen_test(unsupported = test)]
fn json_round_trips_exactly() {
    let json = r#"{"track":"monza","seed":18446744073709551615,"ego":{"s_m":5544.999999999999,"n_m":0.30000000000000004,"v_mps":null},"mode":{"custom":{"raceline":1000000000000.0,"velocity":0.0,"acceleration":1e-7,"proximity":100000.0,"collision":-0.0}},"opponents":[{"kind":"raceline","gap_m":60.0,"n_m":-2.5,"v_mps":40.0},{"kind":"reactive","gap_m":6.0,"n_m":0.0,"v_mps":null}],"respawn":true,"distance_m":null}"#;
    let scenario: Scenario = serde_json::from_str(json).unwrap();
    assert_eq!(serde_json::to_string(&scenario).unwrap(), json);
    assert_eq!(scenario.seed, u64::MAX);
    assert_eq!(scenario.ego.n_m, 0.1 + 0.2);
    let paper = Scenario::paper("yas_marina", OpponentKind::Raceline, Mode::Ag);
    let paper_json = serde_json::to_string(&paper).unwrap();
    assert!(paper_json.contains(r#""mode":"ag""#), "{paper_json}");
    assert_same(&serde_json::from_str(&paper_json).unwrap(), &paper);
    // Random scenarios too: every f64 must come back with the same bits.
    let mut rng = Rng::new(5);
    for _ in 0..500 {
        let scenario = random_scenario(&mut rng);
        let text = serde_json::to_string(&scenario).unwrap();
        let back: Scenario = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{text}: {e}"));
        assert_same(&back, &scenario);
    }
}

#[wasm_bindgen_test(unsupported = test)]
fn a_page_address_carries_its_scenario_link_before_the_view_options() {
    let page = format!("http://127.0.0.1:8000/#{PAPER_V1}&follow=0&infeasible=1&at=120");
    assert_eq!(link::scenario_part(&page), PAPER_V1);
    assert_eq!(link::scenario_part(&format!("#{PAPER_V1}&at=3")), PAPER_V1);
    assert_eq!(link::scenario_part(PAPER_V1), PAPER_V1);
    assert_eq!(link::scenario_part("#"), "");
    assert_same(&link::decode(link::scenario_part(&page)).unwrap(), &link::decode(PAPER_V1).unwrap());
    assert_eq!(link::page_option(&page, "infeasible"), Some("1"));
    assert_eq!(link::page_option(&page, "at"), Some("120"));
    assert_eq!(link::page_option(&format!("#{PAPER_V1}&policy=careful"), "policy"), Some("careful"));
    // Only options count: not the link's own fields, not a key that merely starts alike.
    assert_eq!(link::page_option(&page, "seed"), None);
    assert_eq!(link::page_option(&format!("{PAPER_V1}&policyx=1"), "policy"), None);
    assert_eq!(link::page_option(PAPER_V1, "policy"), None);
    // The options are not part of a link: decoding the whole hash is refused at the `&`.
    let err = link::decode(&format!("{PAPER_V1}&at=3")).unwrap_err();
    assert!(err.to_string().contains('&'), "{err}");
}
