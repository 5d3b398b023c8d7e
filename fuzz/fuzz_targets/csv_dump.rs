//! The CSV dump readers of wetbed-postproc: `read_csv_dump` with the plain
//! mapping (separator guessed), with id and kind columns, with a fixed
//! separator, and `read_dualsphysics_csv`. The first byte picks the reader;
//! the rest is the file. Asserts only "no panic, no hang".

#![no_main]

use libfuzzer_sys::fuzz_target;
use wetbed_postproc::read::{ColumnMap, Preset, read_csv_dump, read_dualsphysics_csv};

fuzz_target!(|data: &[u8]| {
    let Some((&selector, file)) = data.split_first() else {
        return;
    };
    let path = wetbed_fuzz::scratch_file("dump.csv", file);
    let plain = ColumnMap::preset(Preset::Plain);
    let _ = match selector % 4 {
        0 => read_csv_dump(&path, &plain).map(drop),
        1 => {
            let map = ColumnMap {
                id: Some("id".into()),
                kind: Some("kind".into()),
                ..plain
            };
            read_csv_dump(&path, &map).map(drop)
        }
        2 => {
            let map = ColumnMap {
                separator: Some(';'),
                ..plain
            };
            read_csv_dump(&path, &map).map(drop)
        }
        _ => read_dualsphysics_csv(&path).map(drop),
    };
});
