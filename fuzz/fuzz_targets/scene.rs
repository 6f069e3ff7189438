//! Any bytes as a scene file: parsing, checking and resolving must end in a scene or a typed
//! error, never a panic (the test suite's corpus, `src/scene/fuzz_tests.rs`, runs the mutated
//! committed scenes; this target lets libFuzzer search further).
#![no_main]

use libfuzzer_sys::fuzz_target;
use rockjet::scene::Scene;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(scene) = Scene::from_toml(text) {
        if let Ok(resolved) = scene.resolve() {
            let _ = resolved.summary();
        }
    }
});
