//! The X1 single-track (bicycle) car with Fiala tires, integrated at 100 Hz
//! (mpopis-facts.md §4.2). All transcendental functions come from `libm`, so native and wasm
//! runs are bit-identical.

use super::tire::{sign, FialaAxle};

/// Degrees to radians with plain arithmetic (no `std` float intrinsics).
const DEG: f64 = core::f64::consts::PI / 180.0;

/// Vehicle and integration parameters of Stanford's X1 as used by every MPOPIS run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct X1Params {
    /// Mass m: 2000.0 kg.
    pub m: f64,
    /// Yaw inertia I_zz: 3764.0 kg·m².
    pub izz: f64,
    /// Centre-of-mass height h_cm: 0.3 m (only enters the longitudinal load transfer).
    pub h_cm: f64,
    /// Distance a = l_f from the centre of mass to the front axle: 1.53 m.
    pub a: f64,
    /// Distance b = l_r from the centre of mass to the rear axle: 1.23 m.
    pub b: f64,
    /// Constant drag C_D0: 241.0 N.
    pub cd0: f64,
    /// Linear drag C_D1: 25.1 N·s/m.
    pub cd1: f64,
    /// Front cornering stiffness C_αf: 150 000 N/rad.
    pub c_alpha_f: f64,
    /// Rear cornering stiffness C_αr: 280 000 N/rad.
    pub c_alpha_r: f64,
    /// Front friction coefficient μ_f: 0.9 (peak = slide).
    pub mu_f: f64,
    /// Rear friction coefficient μ_r: 0.9 (peak = slide).
    pub mu_r: f64,
    /// Steering limit δ_max: 18° = 0.314159 rad (road-wheel angle at steer command ±1).
    pub delta_max: f64,
    /// Steering-rate limit δ̇_max: 90°/s = 1.570796 rad/s.
    pub delta_rate_max: f64,
    /// Maximum drive force F_x,max: 7200.0 N (at pedal +1).
    pub fx_max: f64,
    /// Maximum brake force magnitude F_x,min: 22 500.0 N (at pedal −1).
    pub fx_min: f64,
    /// Front share of the brake force λ_brake: 0.6 (rear gets 0.4).
    pub brake_front: f64,
    /// Front share of the drive force λ_drive: 0.0 (rear-wheel drive).
    pub drive_front: f64,
    /// Drift-angle penalty threshold β_limit: 45° = 0.785398 rad.
    pub beta_limit: f64,
    /// Control period dt: 0.1 s (10 Hz).
    pub dt: f64,
    /// Integration step δt: 0.01 s (100 Hz).
    pub dt_sub: f64,
    /// Number of integration substeps per control step: 10 (= dt/δt).
    pub substeps: u32,
    /// Gravitational acceleration g: 9.81 m/s².
    pub g: f64,
    /// Brake hold: `true` (default) sets V_x to 0 instead of letting a braking/coasting substep
    /// flip its sign. The reference lacks this and chatters by ≈ ±0.11 m/s around V_x = 0 under
    /// sustained brake; `false` reproduces that literally. It never acts while V_x stays clear of 0.
    pub brake_hold: bool,
}

impl Default for X1Params {
    fn default() -> Self {
        X1Params {
            m: 2000.0,
            izz: 3764.0,
            h_cm: 0.3,
            a: 1.53,
            b: 1.23,
            cd0: 241.0,
            cd1: 25.1,
            c_alpha_f: 150_000.0,
            c_alpha_r: 280_000.0,
            mu_f: 0.9,
            mu_r: 0.9,
            delta_max: 18.0 * DEG,
            delta_rate_max: 90.0 * DEG,
            fx_max: 7200.0,
            fx_min: 22_500.0,
            brake_front: 0.6,
            drive_front: 0.0,
            beta_limit: 45.0 * DEG,
            dt: 0.1,
            dt_sub: 0.01,
            substeps: 10,
            g: 9.81,
            brake_hold: true,
        }
    }
}

impl X1Params {
    /// Wheelbase L = a + b (2.76 m).
    pub fn wheelbase(&self) -> f64 {
        self.a + self.b
    }

    /// Static axle loads (F_zf, F_zr) = (m g b/L, m g a/L): 8743.70 N and 10 876.30 N.
    pub fn static_loads(&self) -> (f64, f64) {
        let l = self.wheelbase();
        (self.m * self.g * self.b / l, self.m * self.g * self.a / l)
    }

    /// Advances `s` by one control period (`substeps` semi-implicit Euler steps of `dt_sub`)
    /// under action (`steer`, `pedal`), both clamped to [−1, 1]. Allocation-free.
    #[inline]
    pub fn step(&self, s: &mut CarState, steer: f64, pedal: f64) {
        let steer = steer.clamp(-1.0, 1.0);
        let pedal = pedal.clamp(-1.0, 1.0);
        let p = self;
        let h = p.dt_sub;
        let l = p.a + p.b;
        let mgb = p.m * p.g * p.b;
        let mga = p.m * p.g * p.a;

        // Actuator: one steering rate per control step, limited to δ̇_max.
        let target = steer * p.delta_max;
        let diff = target - s.delta;
        let rate = sign(diff) * (diff.abs() / p.dt).min(p.delta_rate_max);

        let (mut x, mut y, mut psi) = (s.x, s.y, s.psi);
        let (mut vx, mut vy, mut r, mut delta) = (s.vx, s.vy, s.r, s.delta);
        let drive = pedal > 0.0;
        let throttle = p.fx_max * pedal.max(0.0);
        let brake = p.fx_min * pedal.min(0.0);
        // Forces that depend only on the pedal and sign(V_x): recomputed when sign(V_x) changes.
        let mut loads_for = f64::NAN;
        let (mut fxf, mut fxr) = (0.0, 0.0);
        let mut tire_f = FialaAxle::new(p.mu_f, p.c_alpha_f, 1.0, 0.0);
        let mut tire_r = tire_f;
        let (mut sd, mut cd) = libm::sincos(delta);
        for _ in 0..p.substeps {
            if rate != 0.0 {
                delta += rate * h;
                (sd, cd) = libm::sincos(delta);
            }
            let svx = sign(vx);
            if svx != loads_for {
                loads_for = svx;
                let fx = throttle + brake * svx;
                (fxf, fxr) = if drive {
                    (p.drive_front * fx, (1.0 - p.drive_front) * fx)
                } else {
                    (p.brake_front * fx, (1.0 - p.brake_front) * fx)
                };
                let fzf = (mgb - p.h_cm * fx) / l;
                let fzr = (mga + p.h_cm * fx) / l;
                tire_f = FialaAxle::new(p.mu_f, p.c_alpha_f, fzf, fxf);
                tire_r = FialaAxle::new(p.mu_r, p.c_alpha_r, fzr, fxr);
            }
            let f_aero = (p.cd0 + p.cd1 * vx.abs()) * svx;
            let (fyf, fyr) = if vx > 0.0 {
                // Driving forward, tan α follows from velocity ratios without any arctangent:
                // tan α_r = (V_y − b r)/V_x and tan α_f = tan(θ − δ) = (t − tan δ)/(1 + t tan δ)
                // with t = (V_y + a r)/V_x. Since |θ| < π/2 and |δ| < π/2, |α_f| < π/2 exactly
                // when 1 + t tan δ > 0, and sign(α_f) = sign(t − tan δ).
                let t = (vy + p.a * r) / vx;
                let tan_delta = sd / cd;
                let den = 1.0 + t * tan_delta;
                let tau_r = (vy - p.b * r) / vx;
                (
                    tire_f.force_from_tan((t - tan_delta) / den, den > 0.0, sign(t - tan_delta)),
                    tire_r.force_from_tan(tau_r, true, sign(tau_r)),
                )
            } else {
                let alpha_f = libm::atan2(vy + p.a * r, vx) - delta;
                let alpha_r = libm::atan2(vy - p.b * r, vx);
                (tire_f.force(alpha_f), tire_r.force(alpha_r))
            };

            let r_dot = (p.a * (fxf * sd + fyf * cd) - p.b * fyr) / p.izz;
            let vy_dot = (fyf * cd + fxf * sd + fyr) / p.m - r * vx;
            let vx_dot = (fxf * cd - fyf * sd + fxr - f_aero) / p.m + r * vy;

            r += r_dot * h;
            let vx_new = vx + vx_dot * h;
            vx = if p.brake_hold && !drive && vx_new * vx < 0.0 { 0.0 } else { vx_new };
            vy += vy_dot * h;
            psi = wrap_angle(psi + r * h);
            let (sp, cp) = libm::sincos(psi);
            x += (vx * cp - vy * sp) * h;
            y += (vx * sp + vy * cp) * h;
        }
        *s = CarState { x, y, psi, vx, vy, r, delta, pedal };
    }
}

/// State of one car: pose, body velocities, yaw rate, road-wheel angle and last pedal command.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CarState {
    /// Position x (m), world frame.
    pub x: f64,
    /// Position y (m), world frame.
    pub y: f64,
    /// Yaw ψ (rad), counter-clockwise from +x, wrapped to (−π, π].
    pub psi: f64,
    /// Body longitudinal velocity V_x (m/s).
    pub vx: f64,
    /// Body lateral velocity V_y (m/s, positive to the left).
    pub vy: f64,
    /// Yaw rate r = ψ̇ (rad/s).
    pub r: f64,
    /// Road-wheel steering angle δ (rad, positive = left).
    pub delta: f64,
    /// Most recent pedal command in [−1, 1] (display only).
    pub pedal: f64,
}

impl CarState {
    /// A car at (`x`, `y`) with heading `psi` and forward speed `vx`; every other entry is 0.
    pub fn new(x: f64, y: f64, psi: f64, vx: f64) -> Self {
        CarState { x, y, psi, vx, ..Default::default() }
    }

    /// The state as [x, y, ψ, V_x, V_y, r, δ, pedal].
    pub fn to_array(&self) -> [f64; 8] {
        [self.x, self.y, self.psi, self.vx, self.vy, self.r, self.delta, self.pedal]
    }

    /// Builds a state from [x, y, ψ, V_x, V_y, r, δ, pedal].
    pub fn from_array(a: [f64; 8]) -> Self {
        CarState { x: a[0], y: a[1], psi: a[2], vx: a[3], vy: a[4], r: a[5], delta: a[6], pedal: a[7] }
    }

    /// Speed |v| = √(V_x² + V_y²) (m/s).
    pub fn speed(&self) -> f64 {
        (self.vx * self.vx + self.vy * self.vy).sqrt()
    }

    /// Drift angle β = atan2(V_y, V_x) (rad).
    pub fn beta(&self) -> f64 {
        libm::atan2(self.vy, self.vx)
    }
}

/// Wraps an angle that is at most one turn outside (−π, π] back into it. Cheaper than the
/// reference's atan2(sin ψ, cos ψ) and equal to it up to rounding (the golden test holds to 1e-9).
#[inline(always)]
fn wrap_angle(psi: f64) -> f64 {
    use core::f64::consts::PI;
    if psi > PI {
        psi - 2.0 * PI
    } else if psi <= -PI {
        psi + 2.0 * PI
    } else {
        psi
    }
}
