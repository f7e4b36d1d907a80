//! A proportional–integral controller, used to drive joint motors towards a reference angle.

use serde::{Deserialize, Serialize};

/// PI controller: `output = kp * e + ki * ∫e dt`, clamped to `±max_output`, with the integral
/// frozen while the output saturates (conditional integration, to avoid wind-up).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PiController {
    /// Proportional gain (output units per error unit; 1/s for angle → motor speed).
    pub kp: f32,
    /// Integral gain (output units per error unit per second; 1/s² for angle → motor speed).
    pub ki: f32,
    /// Output limit (e.g. largest motor speed, rad/s).
    pub max_output: f32,
    integral: f32,
}

impl PiController {
    /// A controller with gains `kp`, `ki` and output limit `max_output` (> 0).
    pub fn new(kp: f32, ki: f32, max_output: f32) -> PiController {
        PiController {
            kp,
            ki,
            max_output,
            integral: 0.0,
        }
    }

    /// The output for error `error` (reference − measured) over a step of `dt` seconds.
    pub fn update(&mut self, error: f32, dt: f32) -> f32 {
        let candidate = self.integral + error * dt;
        let unclamped = self.kp * error + self.ki * candidate;
        if unclamped.abs() <= self.max_output {
            self.integral = candidate;
            unclamped
        } else {
            (self.kp * error + self.ki * self.integral).clamp(-self.max_output, self.max_output)
        }
    }

    /// Clears the integral.
    /// Like [`update`](Self::update) but without integrating: for steps in which the actuator
    /// the output drives is saturated (conditional-integration anti-windup), so that the
    /// integral does not grow while the error cannot be corrected and overshoot once it can.
    pub fn update_held(&mut self, error: f32) -> f32 {
        (self.kp * error + self.ki * self.integral).clamp(-self.max_output, self.max_output)
    }

    pub fn reset(&mut self) {
        self.integral = 0.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integral_removes_steady_state_error_of_a_biased_plant() {
        // Plant: angle' = u - bias (a motor that loses `bias` rad/s to a load). P alone settles
        // at error bias/kp; the integral term must remove it.
        let (kp, ki, bias, dt) = (20.0, 100.0, 1.0, 1e-3);
        let mut c = PiController::new(kp, ki, 50.0);
        let mut angle = 0.0f32;
        for _ in 0..5000 {
            let u = c.update(1.0 - angle, dt);
            angle += (u - bias) * dt;
        }
        // After 5 s (>> the closed-loop time constant ~0.05 s) the error is at round-off level.
        assert!((angle - 1.0).abs() < 1e-4, "angle {angle}");
    }

    #[test]
    fn held_update_does_not_integrate() {
        let mut c = PiController::new(2.0, 10.0, 100.0);
        c.update(1.0, 0.1);
        // Integral 0.1 now: a held update gives kp·e + ki·0.1 and leaves it there.
        assert_eq!(c.update_held(1.0), 3.0);
        assert_eq!(c.update_held(1.0), 3.0);
        assert!((c.update(1.0, 0.1) - 4.0).abs() < 1e-6);
    }

    #[test]
    fn output_is_clamped() {
        let mut c = PiController::new(1000.0, 0.0, 5.0);
        assert_eq!(c.update(1.0, 1e-3), 5.0);
        assert_eq!(c.update(-1.0, 1e-3), -5.0);
    }
}
