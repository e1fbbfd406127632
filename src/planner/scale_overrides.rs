//! The cost-term scalings as text, `name=value,name=value`: how the command line's `--scales`
//! changes them for a calibration run, and how its JSON reports the ones it used.

use super::CostScales;

/// One scaling a text may set: its name there, what it is, and its field.
struct Field {
    name: &'static str,
    what: &'static str,
    get: fn(&CostScales) -> f64,
    set: fn(&mut CostScales, f64),
    /// Whether +∞ is a meaningful value (the headway's "off").
    infinite_ok: bool,
    /// Largest allowed value.
    max: f64,
}

impl Field {
    /// A scaling that takes any finite value from 0 up.
    const fn new(
        name: &'static str,
        what: &'static str,
        get: fn(&CostScales) -> f64,
        set: fn(&mut CostScales, f64),
    ) -> Field {
        Field { name, what, get, set, infinite_ok: false, max: f64::MAX }
    }

    /// The same, at most `max`.
    const fn at_most(self, max: f64) -> Field {
        Field { max, ..self }
    }

    /// The same, +∞ allowed too.
    const fn or_infinite(self) -> Field {
        Field { infinite_ok: true, max: f64::INFINITY, ..self }
    }
}

/// The [`Field`] of `CostScales::$field`, called `$name` in texts.
macro_rules! field {
    ($name:literal, $field:ident, $what:literal) => {
        Field::new($name, $what, |c| c.$field, |c, v| c.$field = v)
    };
}

const FIELDS: [Field; 11] = [
    field!("k_s", proximity_ks, "longitudinal decay of the proximity Gaussian, 1/m²"),
    field!("k_n", proximity_kn, "lateral decay of the proximity Gaussian, 1/m²"),
    field!("margin", collision_margin_m, "extra distance of the collision footprints, m").at_most(10.0),
    field!("overspeed", overspeed_factor, "factor on the squared speed excess"),
    field!("fade", proximity_fade, "fade k_f of the proximity term over the horizon"),
    field!("collision", collision_scale, "scale of the collision term"),
    field!("headway", proximity_headway_mps, "headway speed of the proximity Gaussian, m/s (inf: off)")
        .or_infinite(),
    field!("raceline", raceline_scale, "factor on the raceline term"),
    field!("pinch", proximity_pinch_s, "look-ahead of the proximity pinch, s (0: off)").at_most(10.0),
    field!("rear", proximity_rear_factor, "factor on the proximity gap to a car behind (inf: ignored)")
        .or_infinite(),
    field!(
        "brake",
        ego_braking_slack_mps2,
        "deceleration beyond its prediction the ego allows a car ahead, m/s²"
    )
    .at_most(50.0),
];

impl CostScales {
    /// `self` with the scalings named in `text` (`name=value` pairs, comma-separated) replaced.
    /// Names: `k_s`, `k_n`, `margin`, `overspeed`, `fade`, `collision`, `headway` (which takes
    /// `inf`), `raceline`, `pinch`, `rear` (which takes `inf`) and `brake`; see [`CostScales`]
    /// for their units. An unknown or repeated name, a value that is not a number, or one out of
    /// range is an error naming the pair; `self` is left as it was.
    pub fn with_overrides(self, text: &str) -> Result<CostScales, String> {
        let mut scales = self;
        let mut seen: Vec<&str> = Vec::new();
        for pair in text.split(',') {
            let pair = pair.trim();
            let (name, value) = pair.split_once('=').ok_or_else(|| {
                format!("`{pair}` must be name=value (names: {})", CostScales::override_names())
            })?;
            let (name, value) = (name.trim(), value.trim());
            let field = FIELDS.iter().find(|f| f.name == name).ok_or_else(|| {
                format!("`{name}` is not a scaling (names: {})", CostScales::override_names())
            })?;
            if seen.contains(&name) {
                return Err(format!("`{name}` is given twice"));
            }
            seen.push(field.name);
            let parsed: f64 =
                value.parse().map_err(|_| format!("`{name}={value}`: {value:?} is not a number"))?;
            let in_range = parsed >= 0.0
                && parsed <= field.max
                && (parsed.is_finite() || (field.infinite_ok && parsed == f64::INFINITY));
            if !in_range {
                let upper =
                    if field.max < f64::MAX { format!(" and at most {}", field.max) } else { String::new() };
                let inf = if field.infinite_ok { ", or inf" } else { "" };
                return Err(format!(
                    "`{name}={value}`: {name} ({}) must be a number at least 0{upper}{inf}",
                    field.what
                ));
            }
            (field.set)(&mut scales, parsed);
        }
        Ok(scales)
    }

    /// The names [`CostScales::with_overrides`] accepts, comma-separated.
    pub fn override_names() -> String {
        FIELDS.iter().map(|f| f.name).collect::<Vec<_>>().join(", ")
    }

    /// Every scaling as `name=value` pairs in the order of [`CostScales::with_overrides`]'s
    /// names; `CostScales::default().with_overrides(&s.to_text())` gives `s` back exactly.
    pub fn to_text(&self) -> String {
        FIELDS.iter().map(|f| format!("{}={}", f.name, (f.get)(self))).collect::<Vec<_>>().join(",")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    #[wasm_bindgen_test(unsupported = test)]
    fn overrides_replace_only_the_named_scalings() {
        let base = CostScales::default();
        let changed = base.with_overrides("k_n=0.2, raceline=0.5,pinch=1.5,headway=inf,rear=3").unwrap();
        assert_eq!(changed.proximity_kn, 0.2);
        assert_eq!(changed.raceline_scale, 0.5);
        assert_eq!(changed.proximity_pinch_s, 1.5);
        assert_eq!(changed.proximity_headway_mps, f64::INFINITY);
        assert_eq!(changed.proximity_rear_factor, 3.0);
        assert_eq!(
            CostScales {
                proximity_kn: 0.1,
                raceline_scale: 0.111,
                proximity_pinch_s: 2.5,
                proximity_rear_factor: 1.0,
                ..changed
            },
            base
        );
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn text_round_trips_every_scaling() {
        let scales =
            CostScales::default().with_overrides("k_s=0.03,margin=1.25,headway=15,pinch=2,rear=inf").unwrap();
        assert_eq!(CostScales::default().with_overrides(&scales.to_text()).unwrap(), scales);
        assert!(CostScales::default().to_text().starts_with("k_s=0.012,k_n=0.1,margin=0.5,"));
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn bad_pairs_are_refused_naming_the_pair() {
        let cases = [
            ("k_n", "`k_n` must be name=value"),
            ("bogus=1", "`bogus` is not a scaling"),
            ("k_n=0.2,k_n=0.3", "`k_n` is given twice"),
            ("k_n=x", "`k_n=x`: \"x\" is not a number"),
            ("k_n=-1", "`k_n=-1`: k_n"),
            ("pinch=11", "at most 10"),
            ("k_s=inf", "`k_s=inf`"),
            ("raceline=NaN", "`raceline=NaN`"),
            ("", "`` must be name=value"),
        ];
        for (text, expected) in cases {
            let error = CostScales::default().with_overrides(text).unwrap_err();
            assert!(error.contains(expected), "{text:?}: {error}");
        }
    }
}
