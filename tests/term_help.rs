//! Each world's help on its cost terms (what the page's sample card says a term means): one
//! entry per cost term name, in their order, written from the constants the reward uses.

use mpopi::env::car::{self, CarRacing, HALF_WIDTH};
use mpopi::env::cart_pole::{self, CartPole};
use mpopi::env::mujoco::{self, Robot};
use mpopi::env::{prose_number, Environment, TermHelp};
use mpopi::world::{NoRobot, World, WorldOptions, WORLDS};

fn names(help: &[TermHelp]) -> Vec<&'static str> {
    help.iter().map(|h| h.name).collect()
}

/// Every world's help names exactly its cost terms, in order, with words in both texts; the car
/// at every number of cars (the pair terms come with the second car), the robots by their rule.
#[test]
fn every_world_says_what_each_of_its_cost_terms_means() {
    let mut built = 0;
    for w in &WORLDS {
        let Ok(world) = World::<NoRobot>::build(w.name, &WorldOptions::default()) else { continue };
        let help = world.term_help();
        assert_eq!(names(&help), world.cost_terms(), "{}", w.name);
        assert!(!help.is_empty(), "{}: no cost terms to help with", w.name);
        assert!(help.iter().all(|h| !h.short.is_empty() && h.sentence.len() > h.short.len()), "{}", w.name);
        built += 1;
    }
    assert!(built >= 4, "car, MountainCar, CartPole and the lesson build without MuJoCo");
    for cars in 1..=car::MAX_CARS {
        let env = CarRacing::new(cars).unwrap();
        assert_eq!(names(&env.term_help()), env.cost_terms(), "{cars} cars");
    }
    for robot in Robot::ALL {
        assert_eq!(names(&robot.term_help()), robot.cost_terms(), "{robot:?}");
    }
}

/// The texts carry the numbers the rewards use, formatted from the constants themselves.
#[test]
fn the_help_is_written_from_the_reward_constants() {
    let env = CarRacing::new(2).unwrap();
    let help = env.term_help();
    let text = |name: &str| {
        let h = help.iter().find(|h| h.name == name).unwrap_or_else(|| panic!("{name}"));
        format!("{} | {}", h.short, h.sentence)
    };
    let n = prose_number;
    let beta_limit = n(env.params().beta_limit.to_degrees());
    assert!(text("speed bonus").contains(&format!("{}·|v|", n(car::SPEED_WEIGHT))));
    for want in [n(car::BETA_PENALTY), format!("|β| = {beta_limit}°")] {
        assert!(text("drift β").contains(&want), "{want} in {}", text("drift β"));
    }
    for want in [n(car::TRACK_PENALTY), format!("{} m", n(HALF_WIDTH))] {
        assert!(text("off track").contains(&want), "{want} in {}", text("off track"));
    }
    for name in ["pair distance", "collision"] {
        for want in [n(car::COLLISION_PENALTY), format!("{} m", n(car::COLLISION_RADIUS))] {
            assert!(text(name).contains(&want), "{want} in {}", text(name));
        }
    }
    let upright = &CartPole::new().term_help()[0].sentence;
    let angle = format!("{}°", n(cart_pole::ANGLE_LIMIT.to_degrees()));
    assert!(upright.contains(&angle) && upright.contains(&format!("{} m", n(cart_pole::POSITION_LIMIT))), "{upright}");
    let ant = Robot::Ant.term_help();
    let (low, high) = mujoco::HEALTHY_HEIGHT;
    assert!(ant[1].sentence.contains(&format!("{} to {} m", n(low), n(high))), "{}", ant[1].sentence);
    for robot in Robot::ALL {
        assert_eq!(robot.term_help().last().unwrap().short, format!("{}·Σa²", n(robot.ctrl_cost_weight())));
    }
}

/// Numbers as the texts write them: thousands grouped from 10 000 up, no float noise.
#[test]
fn prose_numbers_group_thousands_and_drop_float_noise() {
    let cases = [
        (5000.0, "5000"),
        (11_000.0, "11 000"),
        (100_000.0, "100 000"),
        (1_000_000.0, "1 000 000"),
        (0.1, "0.1"),
        (1.0, "1"),
        (2.4, "2.4"),
        (12_345.5, "12 345.5"),
        (-100_000.0, "−100 000"),
        (12.000000000000002, "12"),
        (44.99999999999999, "45"),
    ];
    for (v, want) in cases {
        assert_eq!(prose_number(v), want, "{v}");
    }
    assert_eq!(prose_number(cart_pole::ANGLE_LIMIT.to_degrees()), "12");
}
