//! The page's configuration messages through the wasm `Controller` (wasm32 only, in node): a bad
//! planner value is named with its field, a long one echoed cut (not 5000 characters back), a
//! huge number in exponent form, and an unknown method answered with the core's names.
#![cfg(target_arch = "wasm32")]

use js_sys::{Object, Reflect};
use mpopi::wasm::Controller;
use mpopi::Method;
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::wasm_bindgen_test;

/// The opening race's config with one planner field set to `value`.
fn config_with(field: &str, value: JsValue) -> JsValue {
    let planner = Object::new();
    Reflect::set(&planner, &"method".into(), &"ce".into()).unwrap();
    Reflect::set(&planner, &field.into(), &value).unwrap();
    let c = Object::new();
    Reflect::set(&c, &"env".into(), &"car-racing".into()).unwrap();
    Reflect::set(&c, &"planner".into(), &planner).unwrap();
    c.into()
}

/// The message of the error the controller refuses `config` with.
fn refusal(config: JsValue) -> String {
    match Controller::new(config) {
        Ok(_) => panic!("the config was accepted"),
        Err(e) => JsValue::from(e).unchecked_into::<js_sys::Error>().message().into(),
    }
}

#[wasm_bindgen_test]
fn a_bad_value_is_named_and_echoed_short() {
    let long = "x".repeat(5000);
    let m = refusal(config_with("lambda", long.as_str().into()));
    assert!(m.contains("lambda") && m.contains("xxx…"), "{m}");
    assert!(m.chars().count() < 200, "{} characters: {m}", m.chars().count());

    let m = refusal(config_with("lambda", (-1e300).into()));
    assert!(m.contains("lambda") && m.contains("-1e300"), "{m}");

    let m = refusal(config_with("method", long.as_str().into()));
    assert!(m.chars().count() < 200, "{} characters: {m}", m.chars().count());
    assert!(m.contains(&Method::names()), "{m}");
}
