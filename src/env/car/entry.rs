//! Car racing's entry in the registry of worlds: what the CLI, sweeps, reports and the page
//! know of it ([`INFO`]) and what it shows of a run ([`Registered`]).

use super::{CarRacing, DistanceMode};
use crate::env::registry::{Kind, Layout, Registered, Stat, View, WorldInfo, CAR_WORK};
use serde_json::Value;

/// Car racing's row of [`crate::world::WORLDS`].
pub const INFO: WorldInfo = WorldInfo {
    kind: Kind::CarRacing,
    name: "car-racing",
    version: 1,
    label: "Car racing",
    about: "1 to 6 single-track cars with a brush tyre model on a 1.18 km track: 2 laps, no drifting past 45°, off the track or within 4 m of another car",
    tag: "cars",
    view: View::Track,
    layout: Layout::Race,
    cars: Some((1, super::MAX_CARS)),
    max_steps: 2500,
    max_steps_settable: true,
    control_period_s: 0.1,
    clamps_itself: false,
    channels: &["steering", "pedal"],
    stats: &[
        Stat { name: "laps", label: "laps counted", unit: "" },
        Stat { name: "lap1_time", label: "time of lap 1", unit: "s" },
        Stat { name: "lap2_time", label: "time of laps 1 and 2", unit: "s" },
        Stat { name: "speed", label: "mean speed over the cars", unit: "m/s" },
        Stat { name: "speed_max", label: "largest speed over the cars", unit: "m/s" },
        Stat { name: "beta_deg", label: "largest drift angle |β|", unit: "°" },
        Stat { name: "distance", label: "largest distance from the centre line", unit: "m" },
        Stat { name: "viol_beta", label: "steps with some |β| > 45°", unit: "" },
        Stat { name: "viol_track", label: "steps with some car off the track", unit: "" },
        Stat { name: "viol_collision", label: "steps with two cars within 4 m", unit: "" },
        Stat { name: "progress_laps", label: "laps driven by the slowest car", unit: "" },
        Stat { name: "cars", label: "cars", unit: "" },
    ],
    trace: "x, y of every car (m)",
    trace_len: 2,
    work: CAR_WORK,
    needs_mujoco: false,
};

/// Values per car in a car-racing [`Registered::snapshot`]: x, y, ψ, |v|, β, δ.
pub const CAR_SNAPSHOT_LEN: usize = 6;

impl Registered for CarRacing {
    fn info(&self) -> &'static WorldInfo {
        &INFO
    }
    fn car_count(&self) -> usize {
        self.num_cars()
    }
    fn max_steps(&self) -> usize {
        CarRacing::max_steps(self)
    }
    fn stats(&self, out: &mut Vec<f64>) {
        let n = self.num_cars();
        let dt = self.params().dt;
        let lap = |k: usize| self.lap_steps().get(k).map_or(f64::NAN, |&st| st as f64 * dt);
        let speeds = (0..n).map(|i| self.speed(i));
        let viol = self.violations();
        out.extend([
            self.laps() as f64,
            lap(0),
            lap(1),
            speeds.clone().sum::<f64>() / n as f64,
            speeds.fold(0.0, f64::max),
            (0..n).map(|i| self.beta(i).abs()).fold(0.0, f64::max).to_degrees(),
            (0..n).map(|i| self.distance(i)).fold(0.0, f64::max),
            viol.beta as f64,
            viol.track as f64,
            viol.collision as f64,
            (0..n).map(|i| self.progress_laps(i)).fold(f64::MAX, f64::min),
            n as f64,
        ]);
    }
    fn state_fields(&self) -> Vec<(&'static str, Value)> {
        let cars: Vec<Value> = self.cars().iter().map(|c| Value::from(c.to_array().to_vec())).collect();
        vec![("cars", Value::from(cars))]
    }
    /// [`CAR_SNAPSHOT_LEN`] values per car: x, y in m, ψ in rad, |v| in m/s, β in rad, δ in rad.
    fn snapshot(&self, out: &mut Vec<f32>) {
        for c in self.cars() {
            out.extend([c.x, c.y, c.psi, c.speed(), c.beta(), c.delta].map(|v| v as f32));
        }
    }
    fn control_period_s(&self) -> f64 {
        self.params().dt
    }
    fn variant(&self) -> &'static str {
        match self.distance_mode() {
            DistanceMode::Coarse => "coarse",
            _ => "",
        }
    }
}
