//! The X1 single-track (bicycle) car with Fiala tires, integrated at 100 Hz
//! (mpopis-facts.md §4.2), over [`Lane`]s: one car and a batch of W sampled cars run the same
//! lane-wise IEEE arithmetic (sin/cos from [`crate::lanes::sincos`]), so native, wasm and every
//! batch width agree to the bit.

use super::tire::FialaAxle;
use crate::lanes::{sincos, sincos_small, Lane};

/// Degrees to radians with plain arithmetic (no `std` float intrinsics).
const DEG: f64 = core::f64::consts::PI / 180.0;

/// Speed (m/s) below which [`X1Params::brake_hold`] may hold V_x at 0: a standstill, well above
/// the reference's ±0.11 m/s chatter and far below any slide.
pub const BRAKE_HOLD_SPEED: f64 = 0.5;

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
    /// flip its sign, but only at a standstill (speed |v| below [`BRAKE_HOLD_SPEED`]). The
    /// reference lacks this and chatters by ≈ ±0.11 m/s around V_x = 0 under sustained brake;
    /// `false` reproduces that literally. A car sliding or spinning faster than that follows the
    /// reference dynamics exactly, V_x changing sign included.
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
    /// under action (`steer`, `pedal`), both clamped to [−1, 1]. Allocation-free. This is
    /// [`X1Params::step_lanes`] on one lane, so a single car and a batch agree to the bit.
    #[inline]
    pub fn step(&self, s: &mut CarState, steer: f64, pedal: f64) {
        let mut lanes = CarLanes::splat(s);
        self.step_lanes(&mut lanes, steer, pedal);
        *s = lanes.lane(0);
    }

    /// Advances every lane of `s` by one control period under its own (`steer`, `pedal`).
    ///
    /// Lanes that drive forward (V_x > 0, the racing case) run lane-wise without branches; a
    /// lane that does not (stopped, reversing, NaN) is redone alone through
    /// `X1Params::substep_general`, whose forward case is the same arithmetic on one lane.
    #[inline(always)]
    pub fn step_lanes<L: Lane>(&self, s: &mut CarLanes<L>, steer: L, pedal: L) {
        let p = self;
        let steer = steer.clamp_to(-1.0, 1.0);
        let pedal = pedal.clamp_to(-1.0, 1.0);
        let h = L::splat(p.dt_sub);

        // Actuator: one steering rate per control step, limited to δ̇_max.
        let diff = steer * L::splat(p.delta_max) - s.delta;
        let rate = diff.signum0() * (diff.abs() / L::splat(p.dt)).min(L::splat(p.delta_rate_max));
        let pedal_forces = Pedal::new(p, pedal);
        let forward = Axles::new(p, &pedal_forces, L::splat(1.0));
        let zero = L::splat(0.0);
        // δ advances by the same angle every substep, so sin δ and cos δ follow by the angle-sum
        // rule from one sincos of δ₀ and one of rate·δt (a rotation; exact when rate = 0).
        let (mut sd, mut cd) = sincos(s.delta);
        (s.sin_psi, s.cos_psi) = sincos(s.psi);
        let (s_step, c_step) = sincos(rate * h);
        for _ in 0..p.substeps {
            s.delta = s.delta + rate * h;
            (sd, cd) = (sd * c_step + cd * s_step, cd * c_step - sd * s_step);
            let moving_forward = s.vx.gt(zero);
            if L::all(moving_forward) {
                p.substep_forward(s, &forward, &pedal_forces, sd, cd);
            } else {
                // The lanes that drive forward take the lane-wise path; the others are redone
                // one by one from their state before this substep.
                let before = *s;
                p.substep_forward(s, &forward, &pedal_forces, sd, cd);
                for i in 0..L::WIDTH {
                    if !<f64 as Lane>::gt(before.vx.get(i), 0.0) {
                        let mut one = before.extract(i);
                        p.substep_general(&mut one, &Pedal::new(p, pedal.get(i)), sd.get(i), cd.get(i));
                        s.insert(i, &one);
                    }
                }
            }
        }
        s.pedal = pedal;
    }

    /// One substep of one lane in any direction of travel (δ already advanced; sd, cd = sin δ,
    /// cos δ). Forward it is exactly the lane-wise forward substep; otherwise the slip angles
    /// come from arctangents and the forces from sign(V_x).
    fn substep_general(&self, s: &mut CarLanes<f64>, pedal: &Pedal<f64>, sd: f64, cd: f64) {
        let p = self;
        if s.vx > 0.0 {
            let forward = Axles::new(p, pedal, 1.0);
            p.substep_forward(s, &forward, pedal, sd, cd);
            return;
        }
        let svx = s.vx.signum0();
        let axles = Axles::new(p, pedal, svx);
        let f_aero = (p.cd0 + p.cd1 * s.vx.abs()) * svx;
        let alpha_f = libm::atan2(s.vy + p.a * s.r, s.vx) - s.delta;
        let alpha_r = libm::atan2(s.vy - p.b * s.r, s.vx);
        let (fyf, fyr) = (axles.front.force(alpha_f), axles.rear.force(alpha_r));
        p.integrate(s, &axles, pedal, fyf, fyr, f_aero, sd, cd);
    }

    /// One substep of lanes that all drive forward (V_x > 0), with the forward axle forces.
    ///
    /// tan α follows from velocity ratios without any arctangent: tan α_r = (V_y − b r)/V_x and
    /// tan α_f = tan(θ − δ) = (t − tan δ)/(1 + t tan δ) with t = (V_y + a r)/V_x, i.e.
    /// (N cos δ − V_x sin δ)/(V_x cos δ + N sin δ) with N = V_y + a r (one division). Since
    /// |θ| < π/2 and |δ| < π/2 (so V_x cos δ > 0), |α_f| < π/2 exactly when the denominator is
    /// positive, and sign(α_f) = sign(numerator).
    #[inline(always)]
    fn substep_forward<L: Lane>(&self, s: &mut CarLanes<L>, forward: &Axles<L>, pedal: &Pedal<L>, sd: L, cd: L) {
        let p = self;
        let f_aero = L::splat(p.cd0) + L::splat(p.cd1) * s.vx.abs();
        let lateral = s.vy + L::splat(p.a) * s.r;
        let front_num = lateral * cd - s.vx * sd;
        let front_den = s.vx * cd + lateral * sd;
        let tau_r = (s.vy - L::splat(p.b) * s.r) / s.vx;
        let one = L::splat(1.0);
        let fyf = forward.front.force_from_tan(front_num / front_den, front_den.gt(L::splat(0.0)), front_num.signum0());
        let fyr = forward.rear.force_from_tan(tau_r, one.eq(one), tau_r.signum0());
        p.integrate(s, forward, pedal, fyf, fyr, f_aero, sd, cd);
    }

    /// Semi-implicit Euler update of one substep from the axle forces.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn integrate<L: Lane>(
        &self,
        s: &mut CarLanes<L>,
        axles: &Axles<L>,
        pedal: &Pedal<L>,
        fyf: L,
        fyr: L,
        f_aero: L,
        sd: L,
        cd: L,
    ) {
        let p = self;
        let h = L::splat(p.dt_sub);
        let (fxf, fxr) = (axles.fxf, axles.fxr);
        let (inv_izz, inv_m) = (L::splat(1.0 / p.izz), L::splat(1.0 / p.m));
        let r_dot = (L::splat(p.a) * (fxf * sd + fyf * cd) - L::splat(p.b) * fyr) * inv_izz;
        let vy_dot = (fyf * cd + fxf * sd + fyr) * inv_m - s.r * s.vx;
        let vx_dot = (fxf * cd - fyf * sd + fxr - f_aero) * inv_m + s.r * s.vy;

        s.r = s.r + r_dot * h;
        let vx_new = s.vx + vx_dot * h;
        let zero = L::splat(0.0);
        let flips = (vx_new * s.vx).lt(zero);
        let standstill = (s.vx * s.vx + s.vy * s.vy).lt(L::splat(BRAKE_HOLD_SPEED * BRAKE_HOLD_SPEED));
        let hold =
            if p.brake_hold { L::and(L::and(pedal.coast, flips), standstill) } else { L::and(flips, zero.lt(zero)) };
        s.vx = L::select(hold, zero, vx_new);
        s.vy = s.vy + vy_dot * h;
        // ψ advances by r·δt: its sin and cos follow by the angle-sum rule from the previous
        // substep's (a rotation by the small angle r·δt).
        let turn = s.r * h;
        s.psi = wrap_angle(s.psi + turn);
        let (st, ct) = sincos_small(turn);
        (s.sin_psi, s.cos_psi) = (s.sin_psi * ct + s.cos_psi * st, s.cos_psi * ct - s.sin_psi * st);
        let (sp, cp) = (s.sin_psi, s.cos_psi);
        s.x = s.x + (s.vx * cp - s.vy * sp) * h;
        s.y = s.y + (s.vx * sp + s.vy * cp) * h;
    }

    /// (sin β_limit, cos β_limit): |β| > β_limit ⟺ |V_y| cos β_limit > V_x sin β_limit.
    #[inline]
    pub fn beta_limit_sincos(&self) -> (f64, f64) {
        libm::sincos(self.beta_limit)
    }
}

/// The pedal's forces for one control step: drive (pedal > 0) or brake and coast.
#[derive(Clone, Copy)]
struct Pedal<L: Lane> {
    drive: L::Mask,
    coast: L::Mask,
    throttle: L,
    brake: L,
}

impl<L: Lane> Pedal<L> {
    #[inline(always)]
    fn new(p: &X1Params, pedal: L) -> Self {
        let zero = L::splat(0.0);
        let drive = pedal.gt(zero);
        Pedal {
            drive,
            coast: L::or(pedal.lt(zero), pedal.eq(zero)),
            throttle: L::splat(p.fx_max) * pedal.max(zero),
            brake: L::splat(p.fx_min) * pedal.min(zero),
        }
    }
}

/// Longitudinal tire forces and Fiala coefficients of both axles for one sign of V_x.
#[derive(Clone, Copy)]
struct Axles<L: Lane> {
    fxf: L,
    fxr: L,
    front: FialaAxle<L>,
    rear: FialaAxle<L>,
}

impl<L: Lane> Axles<L> {
    #[inline(always)]
    fn new(p: &X1Params, pedal: &Pedal<L>, svx: L) -> Self {
        let fx = pedal.throttle + pedal.brake * svx;
        let share = L::select(pedal.drive, L::splat(p.drive_front), L::splat(p.brake_front));
        let (fxf, fxr) = (share * fx, (L::splat(1.0) - share) * fx);
        let l = L::splat(p.a + p.b);
        let h_fx = L::splat(p.h_cm) * fx;
        let fzf = (L::splat(p.m * p.g * p.b) - h_fx) / l;
        let fzr = (L::splat(p.m * p.g * p.a) + h_fx) / l;
        Axles {
            fxf,
            fxr,
            front: FialaAxle::new(p.mu_f, p.c_alpha_f, fzf, fxf),
            rear: FialaAxle::new(p.mu_r, p.c_alpha_r, fzr, fxr),
        }
    }
}

/// The states of W cars in structure-of-arrays form (one lane each), for batched rollouts.
#[derive(Clone, Copy, Debug)]
pub struct CarLanes<L> {
    /// Positions x (m).
    pub x: L,
    /// Positions y (m).
    pub y: L,
    /// Yaws ψ (rad).
    pub psi: L,
    /// Body longitudinal velocities V_x (m/s).
    pub vx: L,
    /// Body lateral velocities V_y (m/s).
    pub vy: L,
    /// Yaw rates r (rad/s).
    pub r: L,
    /// Road-wheel angles δ (rad).
    pub delta: L,
    /// Last pedal commands.
    pub pedal: L,
    /// sin ψ and cos ψ, carried from substep to substep within a control step (set from ψ at
    /// the start of each [`X1Params::step_lanes`]).
    pub sin_psi: L,
    /// See `sin_psi`.
    pub cos_psi: L,
}

impl<L: Lane> CarLanes<L> {
    /// Every lane holds `s`.
    #[inline(always)]
    pub fn splat(s: &CarState) -> Self {
        CarLanes {
            x: L::splat(s.x),
            y: L::splat(s.y),
            psi: L::splat(s.psi),
            vx: L::splat(s.vx),
            vy: L::splat(s.vy),
            r: L::splat(s.r),
            delta: L::splat(s.delta),
            pedal: L::splat(s.pedal),
            sin_psi: L::splat(0.0),
            cos_psi: L::splat(1.0),
        }
    }

    /// Lane `i` as a one-lane batch, including its carried sin ψ and cos ψ.
    #[inline(always)]
    pub fn extract(&self, i: usize) -> CarLanes<f64> {
        let mut one = CarLanes::splat(&self.lane(i));
        one.sin_psi = self.sin_psi.get(i);
        one.cos_psi = self.cos_psi.get(i);
        one
    }

    /// Writes a one-lane batch into lane `i`.
    #[inline(always)]
    pub fn insert(&mut self, i: usize, one: &CarLanes<f64>) {
        self.set_lane(i, &one.lane(0));
        self.sin_psi.set(i, one.sin_psi);
        self.cos_psi.set(i, one.cos_psi);
    }

    /// The state in lane `i`.
    #[inline(always)]
    pub fn lane(&self, i: usize) -> CarState {
        CarState {
            x: self.x.get(i),
            y: self.y.get(i),
            psi: self.psi.get(i),
            vx: self.vx.get(i),
            vy: self.vy.get(i),
            r: self.r.get(i),
            delta: self.delta.get(i),
            pedal: self.pedal.get(i),
        }
    }

    /// Writes `s` into lane `i`.
    #[inline(always)]
    pub fn set_lane(&mut self, i: usize, s: &CarState) {
        self.x.set(i, s.x);
        self.y.set(i, s.y);
        self.psi.set(i, s.psi);
        self.vx.set(i, s.vx);
        self.vy.set(i, s.vy);
        self.r.set(i, s.r);
        self.delta.set(i, s.delta);
        self.pedal.set(i, s.pedal);
    }

    /// Speeds |v| = √(V_x² + V_y²).
    #[inline(always)]
    pub fn speed(&self) -> L {
        (self.vx * self.vx + self.vy * self.vy).sqrt()
    }

    /// Lanes whose drift angle exceeds the limit given by its (sin, cos):
    /// |atan2(V_y, V_x)| > β_limit ⟺ |V_y| cos β_limit > V_x sin β_limit (β_limit in (0, π/2)).
    #[inline(always)]
    pub fn drifting(&self, (sin_limit, cos_limit): (f64, f64)) -> L::Mask {
        (self.vx * L::splat(sin_limit)).lt(self.vy.abs() * L::splat(cos_limit))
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

/// Wraps an angle that is at most one turn outside (−π, π] back into it, lane-wise. Cheaper
/// than the reference's atan2(sin ψ, cos ψ) and equal to it up to rounding (the golden test
/// holds to 1e-9).
#[inline(always)]
fn wrap_angle<L: Lane>(psi: L) -> L {
    use core::f64::consts::PI;
    let (pi, two_pi) = (L::splat(PI), L::splat(2.0 * PI));
    let low = L::or(psi.lt(-pi), psi.eq(-pi));
    L::select(psi.gt(pi), psi - two_pi, L::select(low, psi + two_pi, psi))
}
