//! The reference data shipped inside the binary: the SPHERIC Test 5 d = 38 mm
//! profiles, embedded byte for byte from `reference/data/spheric-test5/`,
//! so `wetbed` needs no data files at run time.

use crate::TANK_DEPTH;
use crate::archive::{archive_entries, parse_profile_text};
use crate::profile::{Profile, ProfileSource, ReferenceSet};

/// Name of the built-in experimental set.
pub const SPHERIC_D38: &str = "spheric-d38";

/// Channel depth of the shipped profiles, m.
pub const SPHERIC_D38_DEPTH: f64 = 0.038;

/// How to cite the shipped data.
pub const CITATION: &str = "I. M. Jánosi, D. Jan, K. G. Szabó, T. Tél (2004), Turbulent drag reduction in \
     dam-break flows, Experiments in Fluids 37:219-229; distributed by SPHERIC as its Test 5 \
     (spheric-sph.org/tests/test-05, archive SPHERIC_TestCase5.zip)";

/// The shipped archive files: label and the file's bytes (CRLF, unchanged).
pub const SHIPPED_FILES: [(&str, &[u8]); 8] = [
    ("d38_1", include_bytes!("../data/spheric-test5/d38_1.dat")),
    ("d38_2", include_bytes!("../data/spheric-test5/d38_2.dat")),
    ("d38_3", include_bytes!("../data/spheric-test5/d38_3.dat")),
    ("d38_4", include_bytes!("../data/spheric-test5/d38_4.dat")),
    ("d38_5", include_bytes!("../data/spheric-test5/d38_5.dat")),
    ("d38_6", include_bytes!("../data/spheric-test5/d38_6.dat")),
    ("d38_7", include_bytes!("../data/spheric-test5/d38_7.dat")),
    ("d38_8", include_bytes!("../data/spheric-test5/d38_8.dat")),
];

/// The built-in experimental reference sets, by name.
pub fn builtin_names() -> &'static [&'static str] {
    &[SPHERIC_D38]
}

/// The SPHERIC Test 5 d = 38 mm set: 8 profiles at 0.156 ... 0.593 s, in m,
/// points in file order. Times come from the archive checksum list.
pub fn spheric_d38() -> ReferenceSet {
    let profiles = SHIPPED_FILES
        .iter()
        .map(|&(label, bytes)| shipped_profile(label, bytes))
        .collect();
    ReferenceSet {
        name: SPHERIC_D38.to_owned(),
        description: "SPHERIC Test 5 experimental free-surface profiles, d = 38 mm, H = 150 mm \
                      (Jánosi et al. 2004, Exp. Fluids 37:219-229); digitising scatter about +-0.7 cm; \
                      clock origin not documented"
            .to_owned(),
        depth: SPHERIC_D38_DEPTH,
        tank_depth: TANK_DEPTH,
        profiles,
    }
}

/// One embedded file as a profile. The bytes are compiled in and tested, so
/// a failure here is a broken build, not bad input.
fn shipped_profile(label: &str, bytes: &[u8]) -> Profile {
    let entry = archive_entries()
        .iter()
        .find(|e| e.label == label)
        .expect("every shipped file is in the checksum list");
    let text = std::str::from_utf8(bytes).expect("shipped files are ASCII");
    let (x, y) = parse_profile_text(label, text).expect("shipped files parse (tested)");
    Profile::new(label.to_owned(), entry.time, x, y, ProfileSource::Shipped)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::archive::{Verdict, verify_bytes};

    #[test]
    fn d38_set_has_eight_profiles_with_the_archive_point_counts_and_times() {
        let set = spheric_d38();
        let counts: Vec<usize> = set.profiles.iter().map(Profile::len).collect();
        assert_eq!(counts, [43, 69, 71, 52, 56, 73, 65, 66]);
        assert_eq!(
            set.times(),
            [0.156, 0.219, 0.281, 0.343, 0.406, 0.468, 0.531, 0.593]
        );
        assert_eq!((set.depth, set.tank_depth), (0.038, 0.15));
    }

    #[test]
    fn points_are_converted_to_metres_and_kept_in_file_order() {
        let set = spheric_d38();
        // d38_1.dat opens with "  37.8970   11.591" and "  38.0000   10.537".
        let close = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(a, b)| (a - b).abs() < 1e-15);
        let first = &set.profiles[0];
        assert!(close(&first.x()[..2], &[0.378970, 0.38]));
        assert!(close(&first.y()[..2], &[0.11591, 0.10537]));
        // d38_6.dat overturns: x goes 81.4656 -> 80.2096 cm (lines 45-46).
        let sixth = &set.profiles[5];
        assert!(close(&sixth.x()[44..46], &[0.814656, 0.802096]));
    }

    #[test]
    fn default_threshold_clears_the_digitising_scatter() {
        // Far-field levels read up to 4.6 cm against the true 3.8 cm: with a
        // threshold of 0.75 cm such points count as "front" and the first
        // profile's front jumps to x = 1.0 m, ahead of the later ones; with
        // 0.5 cm the first two profiles end above the level (no front in
        // view). With the default 1 cm the fronts advance steadily.
        let set = spheric_d38();
        let monotone = |track: &[(f64, f64)]| track.windows(2).all(|w| w[1].1 > w[0].1);
        let track = set.front_track(crate::DEFAULT_FRONT_THRESHOLD);
        assert_eq!(track.len(), 8);
        assert!(monotone(&track), "{track:?}");
        assert!(track.iter().all(|&(_, x)| x > 0.45 && x < 1.0), "{track:?}");
        assert!(!monotone(&set.front_track(0.0075)));
        assert_eq!(set.front_track(0.005).len(), 6);
    }

    #[test]
    fn every_shipped_file_is_genuine_and_one_changed_digit_makes_it_modified() {
        for (label, bytes) in SHIPPED_FILES {
            let name = format!("{label}.dat");
            assert_eq!(
                verify_bytes(&name, bytes),
                Verdict::Genuine(label.to_owned())
            );
            let mut changed = bytes.to_vec();
            let digit = changed.iter().position(u8::is_ascii_digit).unwrap();
            changed[digit] = if changed[digit] == b'9' {
                b'8'
            } else {
                changed[digit] + 1
            };
            assert_eq!(
                verify_bytes(&name, &changed),
                Verdict::Modified(label.to_owned())
            );
        }
    }
}
