//! Fiala brush tire with a single friction coefficient (peak = slide), as used by the
//! MPOPIS X1 model (Brown & Gerdes 2020; mpopis-facts.md §4.2 step 7).

/// Sign with `sign(0) = 0` (like Julia's `sign`), so zero inputs give zero forces.
#[inline(always)]
pub(crate) fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Fiala coefficients of one axle for fixed (μ, C_α, F_z, F_x): the load-dependent part of
/// [`fiala`], computed once and reused while the loads do not change.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FialaAxle {
    /// Cornering stiffness C_α (N/rad).
    pub c1: f64,
    /// C_α²/(3F_y,max).
    pub c2: f64,
    /// C_α³/(27F_y,max²).
    pub c3: f64,
    /// tan of the saturation angle: 3F_y,max/C_α.
    pub tan_sl: f64,
    /// Friction-circle-derated peak lateral force F_y,max = √max((μF_z)² − F_x², 1e‑8) (N).
    pub fy_max: f64,
}

impl FialaAxle {
    /// Coefficients for friction `mu`, stiffness `c_alpha` (N/rad), load `fz` (N) and the tire's
    /// own longitudinal force `fx` (N).
    #[inline(always)]
    pub fn new(mu: f64, c_alpha: f64, fz: f64, fx: f64) -> Self {
        let mu_fz = mu * fz;
        let fy_max = (mu_fz * mu_fz - fx * fx).max(1e-8).sqrt();
        FialaAxle {
            c1: c_alpha,
            c2: c_alpha * c_alpha / (3.0 * fy_max),
            c3: c_alpha * c_alpha * c_alpha / (27.0 * fy_max * fy_max),
            tan_sl: 3.0 * fy_max / c_alpha,
            fy_max,
        }
    }

    /// Lateral force F_y (N) at slip angle `alpha` (rad).
    ///
    /// The reference tests |α| < atan(3F_y,max/C_α); for |α| < π/2 this is |tan α| < 3F_y,max/C_α
    /// because tan is monotone there (they can differ only within an ulp of the saturation
    /// angle, where both branches give the same force up to rounding), and it saves an atan.
    #[inline(always)]
    pub fn force(&self, alpha: f64) -> f64 {
        self.force_from_tan(libm::tan(alpha), alpha.abs() < core::f64::consts::FRAC_PI_2, sign(alpha))
    }

    /// Lateral force from τ = tan α, whether |α| < π/2, and sign(α): the same law as [`Self::force`]
    /// for callers that know tan α without the angle (the car model, from velocity ratios).
    #[inline(always)]
    pub fn force_from_tan(&self, tau: f64, within_quarter_turn: bool, sign_alpha: f64) -> f64 {
        if within_quarter_turn && tau.abs() < self.tan_sl {
            -self.c1 * tau + self.c2 * tau.abs() * tau - self.c3 * tau * tau * tau
        } else {
            -self.fy_max * sign_alpha
        }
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
