//! The SPHERIC archive file reader of wetbed-reference: `load_paths` on one
//! file (checksum verdict, then the two-column cm profile parser). The
//! first byte picks the file name among the archive's names (or a name
//! that is none of them), because the reader goes by name when the
//! checksum is unknown. Asserts only "no panic, no hang".

#![no_main]

use libfuzzer_sys::fuzz_target;
use wetbed_reference::archive::archive_entries;
use wetbed_reference::load_paths;

fuzz_target!(|data: &[u8]| {
    let Some((&selector, file)) = data.split_first() else {
        return;
    };
    let entries = archive_entries();
    let name = entries
        .get(usize::from(selector) % (entries.len() + 1))
        .map_or_else(|| "profile.dat".to_string(), |e| e.file_name());
    let path = wetbed_fuzz::scratch_file(&name, file);
    let _ = load_paths("fuzz", &[path]);
});
