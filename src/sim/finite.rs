//! Whether a world's state is all finite numbers: every car's Frenet state, ground speed,
//! footprint and heading, and its plan's chosen trajectory (points, polynomials, cost terms) and
//! continuation. A NaN that gets into one car spreads to the others through the predictions and
//! would otherwise show only as a strange digest, so the soak test checks after every step.

use super::car::{Car, Role};
use super::setup::Setup;
use super::world::World;
use crate::planner::FrenetState;

/// The first non-finite quantity of any car in `world`, as "car ID (ROLE): WHAT is VALUE";
/// `None` when everything is finite.
pub fn non_finite(world: &World) -> Option<String> {
    world.cars.iter().find_map(|car| car_non_finite(world.setup(), car))
}

/// The first non-finite quantity of `car` on `setup`'s track (see [`non_finite`]), or a chosen
/// candidate index outside the plan.
pub fn car_non_finite(setup: &Setup, car: &Car) -> Option<String> {
    first_bad(setup, car).map(|(what, value)| format!("car {} ({}): {what} is {value}", car.id, role(car)))
}

fn role(car: &Car) -> &'static str {
    match car.role {
        Role::Ego => "ego",
        Role::Opponent(kind) => kind.name(),
    }
}

/// The name and value of the first non-finite quantity.
fn first_bad(setup: &Setup, car: &Car) -> Option<(String, f64)> {
    if let Some(bad) = bad_state("state", &car.state) {
        return Some(bad);
    }
    // What the trace and the page derive from the state: ground speed, position and heading.
    let kappa = car.reference(setup).line().at(car.state.s).kappa;
    let print = car.footprint(setup, &car.state);
    let derived = [
        ("ground speed", car.state.speed(kappa)),
        ("position x", print.centre.x),
        ("position y", print.centre.y),
        ("heading", libm::atan2(print.forward.y, print.forward.x)),
    ];
    if let Some(bad) = first_of(&derived) {
        return Some(bad);
    }
    if let Some(plan) = &car.plan {
        let c = plan.chosen;
        let cands = &plan.candidates;
        if c >= cands.count || c >= cands.lon.len() || c >= cands.lat.len() || c >= cands.terms.len() {
            return Some((format!("plan.chosen {c} of {} candidates", cands.count), f64::NAN));
        }
        let span = c * cands.points..(c + 1) * cands.points;
        let (xs, ys) = (cands.x.get(span.clone()).unwrap_or_default(), cands.y.get(span).unwrap_or_default());
        for (k, (&x, &y)) in xs.iter().zip(ys).enumerate() {
            // Named only on failure: this runs for every car at every step.
            if !x.is_finite() {
                return Some((format!("plan point {k} x"), x));
            }
            if !y.is_finite() {
                return Some((format!("plan point {k} y"), y));
            }
        }
        for (k, &t) in setup.config.times().iter().enumerate() {
            if let Some(bad) = bad_state(&format!("plan point {k}"), &plan.state_at(t)) {
                return Some(bad);
            }
        }
        let [rl, v, a, pr, col] = cands.terms[c].as_array();
        let terms =
            [("raceline", rl), ("velocity", v), ("acceleration", a), ("proximity", pr), ("collision", col)];
        if let Some((name, value)) = first_of(&terms) {
            return Some((format!("plan term {name}"), value));
        }
    }
    let cont = car.continuation.as_ref()?;
    let lon = cont.lon.c.iter().map(|&v| ("continuation s(t) coefficient", v));
    let lat = cont.lat.c.iter().map(|&v| ("continuation n(t) coefficient", v));
    let coefficients: Vec<(&str, f64)> = lon.chain(lat).collect();
    first_of(&coefficients)
}

/// The first non-finite field of `state`, named `prefix.field`.
fn bad_state(prefix: &str, st: &FrenetState) -> Option<(String, f64)> {
    let fields = [
        ("s", st.s),
        ("s_dot", st.s_dot),
        ("s_ddot", st.s_ddot),
        ("n", st.n),
        ("n_dot", st.n_dot),
        ("n_ddot", st.n_ddot),
    ];
    first_of(&fields).map(|(n, v)| (format!("{prefix}.{n}"), v))
}

/// The first named value that is not finite.
fn first_of(values: &[(&str, f64)]) -> Option<(String, f64)> {
    values.iter().find(|(_, v)| !v.is_finite()).map(|&(n, v)| (n.to_owned(), v))
}
