//! Fiala brush tire with a single friction coefficient (peak = slide), as used by the
//! MPOPIS X1 model (Brown & Gerdes 2020; mpopis-facts.md §4.2 step 7). Written over
//! [`Lane`]s so that one car or a batch of sampled cars run the same arithmetic.

use crate::lanes::Lane;

/// Fiala coefficients of one axle for fixed (μ, C_α, F_z, F_x): the load-dependent part of
/// [`fiala`], computed once and reused while the loads do not change.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FialaAxle<L = f64> {
    /// Cornering stiffness C_α (N/rad).
    pub c1: L,
    /// C_α²/(3F_y,max).
    pub c2: L,
    /// C_α³/(27F_y,max²).
    pub c3: L,
    /// tan of the saturation angle: 3F_y,max/C_α.
    pub tan_sl: L,
    /// Friction-circle-derated peak lateral force F_y,max = √max((μF_z)² − F_x², 1e‑8) (N).
    pub fy_max: L,
}

impl<L: Lane> FialaAxle<L> {
    /// Coefficients for friction `mu`, stiffness `c_alpha` (N/rad), load `fz` (N) and the tire's
    /// own longitudinal force `fx` (N).
    #[inline(always)]
    pub fn new(mu: f64, c_alpha: f64, fz: L, fx: L) -> Self {
        let mu_fz = L::splat(mu) * fz;
        let fy_max = (mu_fz * mu_fz - fx * fx).max(L::splat(1e-8)).sqrt();
        let c = L::splat(c_alpha);
        FialaAxle {
            c1: c,
            c2: L::splat(c_alpha * c_alpha) / (L::splat(3.0) * fy_max),
            c3: L::splat(c_alpha * c_alpha * c_alpha) / (L::splat(27.0) * fy_max * fy_max),
            tan_sl: L::splat(3.0) * fy_max / c,
            fy_max,
        }
    }

    /// Lateral force from τ = tan α, whether |α| < π/2, and sign(α): below the saturation angle
    /// the cubic −C_α τ + C_α²/(3F_y,max)|τ|τ − C_α³/(27F_y,max²)τ³, beyond it −F_y,max·sign(α).
    #[inline(always)]
    pub fn force_from_tan(&self, tau: L, within_quarter_turn: L::Mask, sign_alpha: L) -> L {
        let cubic = -self.c1 * tau + self.c2 * tau.abs() * tau - self.c3 * tau * tau * tau;
        let linear_region = L::and(within_quarter_turn, tau.abs().lt(self.tan_sl));
        L::select(linear_region, cubic, -self.fy_max * sign_alpha)
    }
}

impl FialaAxle<f64> {
    /// Lateral force F_y (N) at slip angle `alpha` (rad).
    ///
    /// The reference tests |α| < atan(3F_y,max/C_α); for |α| < π/2 this is |tan α| < 3F_y,max/C_α
    /// because tan is monotone there (they can differ only within an ulp of the saturation
    /// angle, where both branches give the same force up to rounding), and it saves an atan.
    #[inline(always)]
    pub fn force(&self, alpha: f64) -> f64 {
        let within = alpha.abs() < core::f64::consts::FRAC_PI_2;
        // Beyond a quarter turn the force is saturated and τ unused: skip the tangent.
        let tau = if within { libm::tan(alpha) } else { 0.0 };
        self.force_from_tan(tau, within, alpha.signum0())
    }
}

/// Lateral force F_y (N) of one axle from its slip angle `alpha` (rad), friction coefficient
/// `mu`, cornering stiffness `c_alpha` (N/rad), normal load `fz` (N) and the tire's own
/// longitudinal force `fx` (N).
///
/// F_y,max = √max((μF_z)² − F_x², 1e‑8) (friction-circle derating). With τ = tan α, below the
/// saturation angle atan(3F_y,max/C_α) the force is the cubic
/// −C_α τ + C_α²/(3F_y,max)|τ|τ − C_α³/(27F_y,max²)τ³; beyond it, −F_y,max·sign(α).
/// The cubic reaches exactly −F_y,max·sign(α) at the saturation angle, so F_y is continuous.
#[inline]
pub fn fiala(alpha: f64, mu: f64, c_alpha: f64, fz: f64, fx: f64) -> f64 {
    FialaAxle::new(mu, c_alpha, fz, fx).force(alpha)
}
