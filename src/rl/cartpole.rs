//! CartPole-v1 with Gym's dynamics (Barto, Sutton & Anderson 1983; `gymnasium` CartPoleEnv):
//! the sanity anchor that the PPO code learns at all.

use super::env::{Env, StepInfo, Transition};
use super::spec::ObsSpec;
use crate::rng::Rng;

const GRAVITY: f64 = 9.8; // m/s²
const MASS_CART: f64 = 1.0; // kg
const MASS_POLE: f64 = 0.1; // kg
const TOTAL_MASS: f64 = MASS_CART + MASS_POLE;
const HALF_LENGTH: f64 = 0.5; // m, half the pole length
const POLE_MASS_LENGTH: f64 = MASS_POLE * HALF_LENGTH;
const FORCE: f64 = 10.0; // N
const TAU: f64 = 0.02; // s per step (explicit Euler)
const THETA_LIMIT: f64 = 12.0 * 2.0 * std::f64::consts::PI / 360.0; // rad
const X_LIMIT: f64 = 2.4; // m
/// Steps after which an episode is truncated (CartPole-v1's TimeLimit).
pub const MAX_STEPS: usize = 500;

/// The cart-pole: state (x m, ẋ m/s, θ rad, θ̇ rad/s); actions 0 = push left, 1 = push right;
/// reward 1 per step including the failing one. `success` means the 500 steps were survived,
/// `collision` that the pole fell or the cart left the track.
#[derive(Clone, Debug)]
pub struct CartPole {
    state: [f64; 4],
    steps: usize,
}

impl Default for CartPole {
    fn default() -> Self {
        CartPole::new()
    }
}

impl CartPole {
    /// A cart-pole at rest; call [`Env::reset`] before stepping.
    pub fn new() -> CartPole {
        CartPole { state: [0.0; 4], steps: 0 }
    }

    /// The observation layout: four ego features, nothing else.
    pub const SPEC: ObsSpec = ObsSpec { version: 1, ego: 4, opponent: 0, track_channels: 0, track_points: 0 };

    fn obs(&self) -> Vec<f32> {
        self.state.iter().map(|&v| v as f32).collect()
    }
}

impl Env for CartPole {
    fn spec(&self) -> ObsSpec {
        CartPole::SPEC
    }

    fn actions(&self) -> usize {
        2
    }

    fn reset(&mut self, seed: u64) -> Vec<f32> {
        let mut rng = Rng::new(seed);
        self.state = std::array::from_fn(|_| rng.uniform(-0.05, 0.05));
        self.steps = 0;
        self.obs()
    }

    fn step(&mut self, action: usize) -> Transition {
        let [x, x_dot, theta, theta_dot] = self.state;
        let force = if action == 1 { FORCE } else { -FORCE };
        // libm: the same trajectory natively and on wasm.
        let (sin, cos) = (libm::sin(theta), libm::cos(theta));
        let temp = (force + POLE_MASS_LENGTH * theta_dot * theta_dot * sin) / TOTAL_MASS;
        let theta_acc =
            (GRAVITY * sin - cos * temp) / (HALF_LENGTH * (4.0 / 3.0 - MASS_POLE * cos * cos / TOTAL_MASS));
        let x_acc = temp - POLE_MASS_LENGTH * theta_acc * cos / TOTAL_MASS;
        self.state =
            [x + TAU * x_dot, x_dot + TAU * x_acc, theta + TAU * theta_dot, theta_dot + TAU * theta_acc];
        self.steps += 1;
        let [x, _, theta, _] = self.state;
        let terminated = !(-X_LIMIT..=X_LIMIT).contains(&x) || !(-THETA_LIMIT..=THETA_LIMIT).contains(&theta);
        let truncated = self.steps >= MAX_STEPS;
        Transition {
            obs: self.obs(),
            reward: 1.0,
            terminated,
            truncated,
            info: StepInfo { success: truncated && !terminated, collision: terminated, shielded: false },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_euler_step_matches_gym() {
        // From the state (0, 0, 0.01, 0) pushing right, Gym gives θ̈ = (9.8·sin θ − cos θ·temp)/…
        let mut env = CartPole::new();
        env.state = [0.0, 0.0, 0.01, 0.0];
        let tr = env.step(1);
        let temp = 10.0 / 1.1;
        let th_acc = (9.8 * 0.01f64.sin() - 0.01f64.cos() * temp)
            / (0.5 * (4.0 / 3.0 - 0.1 * 0.01f64.cos().powi(2) / 1.1));
        let x_acc = temp - 0.05 * th_acc * 0.01f64.cos() / 1.1;
        assert_eq!(tr.obs, vec![0.0, (0.02 * x_acc) as f32, 0.01, (0.02 * th_acc) as f32]);
        assert!(!tr.done());
    }

    #[test]
    fn always_pushing_right_fails_and_the_time_limit_truncates() {
        let mut env = CartPole::new();
        env.reset(1);
        let steps = (1..).find(|_| env.step(1).terminated).unwrap();
        assert!((5..40).contains(&steps), "{steps}");
        env.reset(2);
        env.state = [0.0; 4];
        env.steps = MAX_STEPS - 1;
        let tr = env.step(0);
        assert!(tr.truncated && !tr.terminated && tr.info.success);
    }
}
