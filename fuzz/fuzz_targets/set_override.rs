//! Fuzz target `set_override`: see `monorail_vbi_verification::input_properties::set_override` for the property.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        monorail_vbi_verification::input_properties::set_override(text);
    }
});
