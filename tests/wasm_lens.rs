//! The page's views through the wasm `Controller` (wasm32 only, in node): the lens, the
//! correlation image and the per-batch figures read the last step and leave the race untouched
//! (the same digest step for step as a controller nobody looked into), and a nominal plan placed
//! by the schedule is the one the step starts from.
#![cfg(target_arch = "wasm32")]

use js_sys::{Float64Array, Object, Reflect};
use mpopi::wasm::Controller;
use wasm_bindgen::JsValue;
use wasm_bindgen_test::wasm_bindgen_test;

fn config(env: &str, method: &str, cars: u32, disturb: &str) -> JsValue {
    let planner = Object::new();
    Reflect::set(&planner, &"method".into(), &method.into()).unwrap();
    let c = Object::new();
    for (k, v) in [("env", JsValue::from(env)), ("cars", cars.into()), ("seed", 3.into()), ("disturb", disturb.into())]
    {
        Reflect::set(&c, &k.into(), &v).unwrap();
    }
    Reflect::set(&c, &"planner".into(), &planner).unwrap();
    c.into()
}

fn get(o: &JsValue, k: &str) -> JsValue {
    Reflect::get(o, &k.into()).unwrap()
}

#[wasm_bindgen_test]
fn looking_into_a_step_leaves_the_race_as_it_was() {
    for (env, method, cars) in [("valley", "ce", 1), ("car-racing", "cma", 2), ("car-racing", "mppi", 1)] {
        let mut looked = Controller::new(config(env, method, cars, "")).unwrap();
        let mut plain = Controller::new(config(env, method, cars, "")).unwrap();
        for step in 0..4 {
            looked.step().unwrap();
            plain.step().unwrap();
            let lens = looked.lens(JsValue::NULL, 12, JsValue::UNDEFINED).unwrap();
            let its = js_sys::Array::from(&get(&lens, "iterations"));
            assert_eq!(its.length() as usize, looked.iterations());
            let grid = get(&lens, "grid");
            assert_eq!(Float64Array::new(&get(&grid, "costs")).length(), 144);
            looked.correlation(0, 50).unwrap();
            let b = looked.batches().unwrap();
            assert_eq!(Float64Array::new(&get(&b, "best")).length() as usize, looked.iterations());
            assert_eq!(looked.digest(), plain.digest(), "{env} {method}: step {step}");
        }
    }
}

#[wasm_bindgen_test]
fn the_lesson_plane_is_the_hop_plane_and_its_grid_the_landscape() {
    let mut c = Controller::new(config("valley", "ce", 1, "")).unwrap();
    c.step().unwrap();
    let spec = Object::new();
    Reflect::set(&spec, &"first".into(), &Float64Array::from(&[0.0, 0.0][..])).unwrap();
    Reflect::set(&spec, &"second".into(), &Float64Array::from(&[0.0, 1.0][..])).unwrap();
    Reflect::set(&spec, &"zero".into(), &JsValue::TRUE).unwrap();
    let range = Float64Array::from(&[-2.0, 2.0, -2.0, 2.0][..]);
    let lens = c.lens(spec.into(), 5, range.into()).unwrap();
    let names = js_sys::Array::from(&get(&lens, "names"));
    assert_eq!(names.get(0).as_string().unwrap(), "hop x at t = 0");
    // Grid point (i, j) is the hop (−2 + i, −2 + j) from the start: the landscape there plus
    // the hop's effort.
    let costs = Float64Array::new(&get(&get(&lens, "grid"), "costs")).to_vec();
    let start = mpopi::env::valley::START;
    for (j, i) in [(0, 0), (2, 3), (4, 1)] {
        let (a, b) = (-2.0 + i as f64, -2.0 + j as f64);
        let effort = mpopi::env::valley::COST_PER_METRE * mpopi::env::valley::HOP_COST * (a * a + b * b);
        let expected = mpopi::env::valley::Valley::new(30).landscape([start[0] + a, start[1] + b]) + effort;
        assert!((costs[j * 5 + i] - expected).abs() < 1e-9, "({i}, {j})");
    }
}

#[wasm_bindgen_test]
fn a_placed_nominal_plan_is_where_the_step_starts() {
    let c0 = Controller::new(config("valley", "mppi", 1, "0:nominal:1.25/0.5")).unwrap();
    let mut c = c0;
    c.step().unwrap();
    let lens = c.lens(JsValue::NULL, 3, JsValue::UNDEFINED).unwrap();
    let origin = Float64Array::new(&get(&lens, "origin")).to_vec();
    assert_eq!(origin, vec![1.25, 0.5]);
    let mut free = Controller::new(config("valley", "mppi", 1, "")).unwrap();
    free.step().unwrap();
    assert_ne!(free.digest(), c.digest());
}

/// The lens of one state: both methods' batches on one plane over one grid, rolled out once
/// from that state (the same costs for both panels), the other method's from a copy, and the
/// race untouched.
#[wasm_bindgen_test]
fn one_state_lens_gives_both_methods_one_grid_and_leaves_the_race() {
    let mut looked = Controller::new(config("car-racing", "mppi", 2, "")).unwrap();
    let mut plain = Controller::new(config("car-racing", "mppi", 2, "")).unwrap();
    let ce = Object::new();
    Reflect::set(&ce, &"method".into(), &"ce".into()).unwrap();
    for step in 0..3 {
        looked.step().unwrap();
        plain.step().unwrap();
        let pair = looked.lens_pair(ce.clone().into(), 10).unwrap();
        let (own, other) = (get(&pair, "own"), get(&pair, "other"));
        let costs = |l: &JsValue| Float64Array::new(&get(&get(l, "grid"), "costs")).to_vec();
        assert_eq!(costs(&own).len(), 100);
        assert_eq!(
            costs(&own).iter().map(|c| c.to_bits()).collect::<Vec<_>>(),
            costs(&other).iter().map(|c| c.to_bits()).collect::<Vec<_>>()
        );
        assert_eq!(Float64Array::new(&get(&own, "axes")).to_vec(), Float64Array::new(&get(&other, "axes")).to_vec());
        assert_eq!(get(&other, "method").as_string().unwrap(), "ce");
        assert_eq!(js_sys::Array::from(&get(&own, "iterations")).length(), 1);
        assert!(js_sys::Array::from(&get(&other, "iterations")).length() >= 1);
        // The two plans lie on the first axis.
        let (pa, pb) =
            (Float64Array::new(&get(&own, "plan")).to_vec(), Float64Array::new(&get(&other, "plan")).to_vec());
        assert!((pa[1] - pb[1]).abs() < 1e-9 && pb[0] > pa[0], "{pa:?} {pb:?}");
        assert_eq!(looked.digest(), plain.digest(), "step {step}");
    }
}
