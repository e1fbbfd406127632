//! The state trace of a run, one row per car per step, exported as CSV or JSON.

use serde::Serialize;

/// One car at one step.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TraceRow {
    /// Simulated time, s.
    pub time_s: f64,
    /// Car id (0: ego).
    pub car: u32,
    /// `ego`, `raceline` or `reactive`.
    pub role: &'static str,
    /// Arc length, m (not wrapped).
    pub s: f64,
    /// Lateral offset from the raceline, m.
    pub n: f64,
    /// Position, m.
    pub x: f64,
    /// Position, m.
    pub y: f64,
    /// Heading, rad.
    pub heading: f64,
    /// Speed, m/s.
    pub v: f64,
    /// Longitudinal acceleration s̈, m/s².
    pub a: f64,
    /// Weight mode of the car's plan (`nr`, `ag`, `cd` or `custom`).
    pub mode: &'static str,
    /// Unweighted cost terms of the chosen trajectory (c_rl, c_v, c_a, c_pr, c_c).
    pub terms: [f64; 5],
    /// Its weighted total cost (infinite on a fallback step).
    pub total: f64,
    /// Whether the plan was a fallback.
    pub fallback: bool,
}

/// Column names of the CSV export.
pub const CSV_HEADER: &str =
    "time_s,car,role,s_m,n_m,x_m,y_m,heading_rad,v_mps,a_mps2,mode,c_rl,c_v,c_a,c_pr,c_c,total,fallback";

/// The rows as CSV (header first; floats in their shortest exact form).
pub fn to_csv(rows: &[TraceRow]) -> String {
    let mut out = String::with_capacity(rows.len() * 160 + CSV_HEADER.len() + 1);
    out.push_str(CSV_HEADER);
    out.push('\n');
    for r in rows {
        let [t0, t1, t2, t3, t4] = r.terms;
        out.push_str(&format!(
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
            r.time_s,
            r.car,
            r.role,
            r.s,
            r.n,
            r.x,
            r.y,
            r.heading,
            r.v,
            r.a,
            r.mode,
            t0,
            t1,
            t2,
            t3,
            t4,
            r.total,
            u8::from(r.fallback)
        ));
    }
    out
}

/// The rows as a JSON array (infinite totals become `null`).
pub fn to_json(rows: &[TraceRow]) -> String {
    serde_json::to_string(rows).unwrap_or_else(|_| "[]".to_owned())
}
