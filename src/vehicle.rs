//! Vehicle parameters read from JSON: size, speed and curvature limits, drag, the gg-diagram
//! and the engine's acceleration limit over speed.
//!
//! Accelerations in the limits are *apparent* (tyre force per mass): ã_x includes the force that
//! overcomes drag and slope, ã_y the lateral gravity component on banked road. The gg limit is
//! `(|ã_x|/a_x,lim)^p + (|ã_y|/a_y,max)^p ≤ 1` with `a_x,lim = ax_max` when accelerating and
//! `|ax_min|` when braking; all three tyre limits scale with `gg.speed_scale(v)` (aerodynamic
//! downforce) and with the apparent vertical load factor g̃/g supplied by the caller.

use serde::{Deserialize, Serialize};

/// Standard gravity, m/s².
pub const G_MPS2: f64 = 9.81;

/// The gg-diagram: combined tyre limits.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GgDiagram {
    /// Shape exponent p of the limit curve (1 = diamond, 2 = ellipse).
    pub p: f64,
    /// Largest forward tyre acceleration, m/s² (> 0).
    pub ax_max_mps2: f64,
    /// Largest braking tyre acceleration, m/s² (< 0).
    pub ax_min_mps2: f64,
    /// Largest lateral tyre acceleration, m/s² (> 0).
    pub ay_max_mps2: f64,
    /// Optional `[speed m/s, factor]` rows scaling all three limits (downforce); linear
    /// interpolation, clamped at the ends; absent means 1 at every speed.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub speed_scale: Vec<[f64; 2]>,
}

/// A vehicle as read from its JSON file (field names are part of the file format).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vehicle {
    /// Display name.
    pub name: String,
    /// Where the numbers come from.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub source: String,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Body length, m.
    pub length_m: f64,
    /// Body width, m.
    pub width_m: f64,
    /// Extra distance kept from track edges and other cars, m.
    pub safety_margin_m: f64,
    /// Top speed, m/s.
    pub v_max_mps: f64,
    /// Drag coefficient c: drag deceleration is c·v²/m, kg/m.
    pub drag_coeff_kg_per_m: f64,
    /// Largest path curvature the car can drive, 1/m.
    pub kappa_max_per_m: f64,
    /// Tyre limits.
    pub gg: GgDiagram,
    /// `[speed m/s, drive force / mass m/s²]` rows, without drag; linear, clamped at the ends.
    pub engine_ax_max_mps2: Vec<[f64; 2]>,
}

/// Why a vehicle file was rejected.
#[derive(Clone, Debug, PartialEq)]
pub struct VehicleError {
    /// The file or input label.
    pub file: String,
    /// What is wrong, naming the field and value.
    pub message: String,
}

impl std::fmt::Display for VehicleError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.file, self.message)
    }
}

impl std::error::Error for VehicleError {}

/// The shipped ego race car (Dallara AV-21-like), as JSON.
pub const EGO_PRESET_JSON: &str = include_str!("../vehicles/av21-ego.json");
/// The shipped opponent: the ego with 90 % of its acceleration limits, as JSON.
pub const OPPONENT_PRESET_JSON: &str = include_str!("../vehicles/av21-opponent.json");
/// Fraction of the ego's acceleration limits the paper's opponents use.
pub const OPPONENT_ACCELERATION_SCALE: f64 = 0.9;

/// Tyre limits at one speed and load, m/s² (all positive).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TyreLimits {
    /// Forward limit.
    pub ax_forward: f64,
    /// Braking limit (magnitude).
    pub ax_braking: f64,
    /// Lateral limit.
    pub ay: f64,
    /// gg exponent.
    pub p: f64,
}

impl TyreLimits {
    /// Tyre utilisation `(|ax|/ax_lim)^p + (|ay|/ay_lim)^p` of apparent accelerations (m/s²);
    /// 1 is the limit.
    pub fn utilisation(&self, ax: f64, ay: f64) -> f64 {
        let ax_lim = if ax >= 0.0 { self.ax_forward } else { self.ax_braking };
        power(ax.abs() / ax_lim, self.p) + power(ay.abs() / self.ay, self.p)
    }

    /// The longitudinal tyre acceleration left while using `ay` laterally, m/s² (≥ 0):
    /// forward when `forward`, else braking magnitude.
    pub fn ax_available(&self, ay: f64, forward: bool) -> f64 {
        let used = libm::pow((ay.abs() / self.ay).min(1.0), self.p);
        let ax_lim = if forward { self.ax_forward } else { self.ax_braking };
        ax_lim * libm::pow((1.0 - used).max(0.0), 1.0 / self.p)
    }
}

impl Vehicle {
    /// Parses and validates vehicle JSON; `file` labels errors. Unknown fields are errors.
    pub fn from_json(file: &str, text: &str) -> Result<Vehicle, VehicleError> {
        let err = |message: String| VehicleError { file: file.to_owned(), message };
        let vehicle: Vehicle = serde_json::from_str(text).map_err(|e| err(e.to_string()))?;
        vehicle.validate().map_err(err)?;
        Ok(vehicle)
    }

    /// Reads a vehicle file.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn load(path: &std::path::Path) -> Result<Vehicle, VehicleError> {
        let label = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| VehicleError {
            file: label.clone(),
            message: format!("cannot read the file: {e}"),
        })?;
        Vehicle::from_json(&label, &text)
    }

    /// The shipped ego preset.
    pub fn ego_preset() -> Vehicle {
        Vehicle::from_json("vehicles/av21-ego.json", EGO_PRESET_JSON).expect("the shipped preset is valid")
    }

    /// The shipped opponent preset.
    pub fn opponent_preset() -> Vehicle {
        Vehicle::from_json("vehicles/av21-opponent.json", OPPONENT_PRESET_JSON)
            .expect("the shipped preset is valid")
    }

    /// Checks every field; returns a message naming the field and value at fault.
    pub fn validate(&self) -> Result<(), String> {
        let positive = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 { Ok(()) } else { Err(format!("field {name} is {v}, must be > 0")) }
        };
        positive("mass_kg", self.mass_kg)?;
        positive("length_m", self.length_m)?;
        positive("width_m", self.width_m)?;
        positive("v_max_mps", self.v_max_mps)?;
        positive("kappa_max_per_m", self.kappa_max_per_m)?;
        positive("gg.ax_max_mps2", self.gg.ax_max_mps2)?;
        positive("gg.ay_max_mps2", self.gg.ay_max_mps2)?;
        positive("gg.-ax_min_mps2", -self.gg.ax_min_mps2)
            .map_err(|_| format!("field gg.ax_min_mps2 is {}, must be < 0", self.gg.ax_min_mps2))?;
        for (name, v) in
            [("safety_margin_m", self.safety_margin_m), ("drag_coeff_kg_per_m", self.drag_coeff_kg_per_m)]
        {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("field {name} is {v}, must be >= 0"));
            }
        }
        if !(self.gg.p.is_finite() && (0.5..=4.0).contains(&self.gg.p)) {
            return Err(format!("field gg.p is {}, must be within 0.5..=4", self.gg.p));
        }
        check_table("engine_ax_max_mps2", &self.engine_ax_max_mps2, true, false)?;
        check_table("gg.speed_scale", &self.gg.speed_scale, false, true)?;
        if self.name.trim().is_empty() {
            return Err("field name is empty".into());
        }
        Ok(())
    }

    /// Distance the car centre keeps from a track edge: half the width plus the margin, m.
    pub fn clearance_m(&self) -> f64 {
        0.5 * self.width_m + self.safety_margin_m
    }

    /// Drive force per mass the engine can give at speed `v` (m/s), m/s², without drag.
    pub fn engine_ax(&self, v: f64) -> f64 {
        interpolate(&self.engine_ax_max_mps2, v)
    }

    /// Drag deceleration c·v²/m at speed `v` (m/s), m/s².
    pub fn drag_decel(&self, v: f64) -> f64 {
        self.drag_coeff_kg_per_m * v * v / self.mass_kg
    }

    /// Tyre limits at speed `v` (m/s) and apparent vertical load factor `load` (g̃/g, 1 on flat road).
    pub fn tyre_limits(&self, v: f64, load: f64) -> TyreLimits {
        let scale = if self.gg.speed_scale.is_empty() { 1.0 } else { interpolate(&self.gg.speed_scale, v) };
        let k = scale * load.max(0.0);
        TyreLimits {
            ax_forward: self.gg.ax_max_mps2 * k,
            ax_braking: -self.gg.ax_min_mps2 * k,
            ay: self.gg.ay_max_mps2 * k,
            p: self.gg.p,
        }
    }

    /// The same car with all acceleration limits (tyres and engine) multiplied by `factor`.
    pub fn with_acceleration_scale(&self, factor: f64, name: &str) -> Vehicle {
        let mut v = self.clone();
        v.name = name.to_owned();
        v.gg.ax_max_mps2 *= factor;
        v.gg.ax_min_mps2 *= factor;
        v.gg.ay_max_mps2 *= factor;
        for row in &mut v.engine_ax_max_mps2 {
            row[1] *= factor;
        }
        v
    }
}

/// A `[x, y]` table: at least one row, x ≥ 0 strictly increasing, y finite and ≥ 0 (> 0 when
/// `positive`).
fn check_table(name: &str, rows: &[[f64; 2]], required: bool, positive: bool) -> Result<(), String> {
    if required && rows.is_empty() {
        return Err(format!("field {name} needs at least one [speed, value] row"));
    }
    for (i, [x, y]) in rows.iter().enumerate() {
        if !(x.is_finite() && *x >= 0.0) || (i > 0 && *x <= rows[i - 1][0]) {
            return Err(format!("field {name}[{i}] speed {x} must be >= 0 and above the previous row's"));
        }
        if !(y.is_finite() && (*y > 0.0 || (!positive && *y == 0.0))) {
            return Err(format!(
                "field {name}[{i}] value {y} must be {}",
                if positive { "> 0" } else { ">= 0" }
            ));
        }
    }
    Ok(())
}

/// Linear interpolation in a `[x, y]` table, clamped at both ends.
fn interpolate(rows: &[[f64; 2]], x: f64) -> f64 {
    let k = rows.partition_point(|r| r[0] <= x);
    if k == 0 {
        return rows[0][1];
    }
    if k == rows.len() {
        return rows[k - 1][1];
    }
    let ([x0, y0], [x1, y1]) = (rows[k - 1], rows[k]);
    y0 + (y1 - y0) * (x - x0) / (x1 - x0)
}

/// x^p for x ≥ 0, exact and fast for the common exponents 1, 1.5 and 2 (the planner evaluates
/// it at every trajectory point).
#[inline]
pub(crate) fn power(x: f64, p: f64) -> f64 {
    if p == 2.0 {
        x * x
    } else if p == 1.5 {
        x * libm::sqrt(x)
    } else if p == 1.0 {
        x
    } else {
        libm::pow(x, p)
    }
}
