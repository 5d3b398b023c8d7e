//! The case TOML of wetbed-solver: `CaseConfig::from_path` (parse, the
//! line/column error message, validation). A case that parses and
//! validates must survive a round trip through TOML serialisation
//! unchanged. Otherwise asserts only "no panic, no hang".

#![no_main]

use libfuzzer_sys::fuzz_target;
use wetbed_solver::CaseConfig;

fuzz_target!(|data: &[u8]| {
    let path = wetbed_fuzz::scratch_file("case.toml", data);
    let Ok(case) = CaseConfig::from_path(&path) else {
        return;
    };
    let text = toml::to_string(&case).expect("a valid case serialises to TOML");
    let again: CaseConfig = toml::from_str(&text).expect("a serialised case parses back");
    assert_eq!(case, again, "the case changed in a TOML round trip:\n{text}");
});
