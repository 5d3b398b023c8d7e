//! A user's SPHERIC archive files on disk: checked, loaded and refused as
//! the archive list says. The shipped d38 files stand in for the archive.

use std::fs;
use std::path::{Path, PathBuf};

use wetbed_reference::builtin::SHIPPED_FILES;
use wetbed_reference::{ProfileSource, Verdict, resolve, resolve_spec, verify_file};

/// Writes the shipped files into `dir` with LF line ends (as a user who
/// unpacked the archive on Unix might have them) and returns their paths.
fn write_archive_copy(dir: &Path) -> Vec<PathBuf> {
    SHIPPED_FILES
        .iter()
        .map(|(label, bytes)| {
            let path = dir.join(format!("{label}.dat"));
            let lf = String::from_utf8(bytes.to_vec())
                .unwrap()
                .replace("\r\n", "\n");
            fs::write(&path, lf).unwrap();
            path
        })
        .collect()
}

#[test]
fn lf_copies_are_genuine_and_a_changed_digit_is_modified() {
    let dir = tempfile::tempdir().unwrap();
    let paths = write_archive_copy(dir.path());
    for (path, (label, _)) in paths.iter().zip(SHIPPED_FILES) {
        assert_eq!(
            verify_file(path).unwrap(),
            Verdict::Genuine(label.to_string())
        );
    }
    // d38_3.dat line 1 is "  37.9431    9.608": make it 37.9432.
    let third = &paths[2];
    let text = fs::read_to_string(third)
        .unwrap()
        .replacen("37.9431", "37.9432", 1);
    fs::write(third, text).unwrap();
    assert_eq!(
        verify_file(third).unwrap(),
        Verdict::Modified("d38_3".into())
    );
    // A genuine file under another name is still recognised by its bytes.
    let renamed = dir.path().join("surface.txt");
    fs::copy(&paths[0], &renamed).unwrap();
    assert_eq!(
        verify_file(&renamed).unwrap(),
        Verdict::Genuine("d38_1".into())
    );
}

#[test]
fn a_folder_is_a_reference_set_with_times_from_the_list() {
    let dir = tempfile::tempdir().unwrap();
    write_archive_copy(dir.path());
    fs::write(dir.path().join("notes.txt"), "not a profile").unwrap();
    let spec = dir.path().to_str().unwrap();
    let set = resolve(spec, 0.038).unwrap();
    assert_eq!(set.profiles.len(), 8);
    assert_eq!(
        set.times(),
        [0.156, 0.219, 0.281, 0.343, 0.406, 0.468, 0.531, 0.593]
    );
    let shipped = wetbed_reference::spheric_d38();
    for (loaded, built_in) in set.profiles.iter().zip(&shipped.profiles) {
        assert_eq!(loaded.x(), built_in.x());
        assert_eq!(loaded.y(), built_in.y());
        assert!(matches!(
            &loaded.source,
            ProfileSource::File {
                verdict: Verdict::Genuine(_),
                ..
            }
        ));
    }
    let err = resolve(spec, 0.018).unwrap_err().to_string();
    assert!(
        err.contains("is for channel depth d = 0.038 m, not d = 0.018 m"),
        "{err}"
    );
}

#[test]
fn comma_separated_files_are_ordered_by_time_and_d18_names_give_d18() {
    let dir = tempfile::tempdir().unwrap();
    // A user's d18 file: we cannot ship the real one, so this one is
    // "modified" but its name still gives its time and depth.
    let d18 = dir.path().join("d18_2.dat");
    fs::write(&d18, "37.9 9.5\r\n40.0 8.0\r\n99.0 1.8\r\n").unwrap();
    let d18_1 = dir.path().join("d18_1.dat");
    fs::write(&d18_1, "37.8 12.7\n103.0 1.8\n").unwrap();
    let spec = format!("{},{}", d18.display(), d18_1.display());
    let set = resolve(&spec, 0.018).unwrap();
    assert_eq!(set.depth, 0.018);
    let labels: Vec<&str> = set.profiles.iter().map(|p| p.label.as_str()).collect();
    assert_eq!(labels, ["d18_1", "d18_2"]);
    assert_eq!(set.times(), [0.156, 0.219]);
    assert!((set.profiles[1].x()[2] - 0.99).abs() < 1e-15);
}

#[test]
fn unusable_files_are_refused_with_their_names() {
    let dir = tempfile::tempdir().unwrap();
    let unnamed = dir.path().join("mine.dat");
    fs::write(&unnamed, "1 2\n").unwrap();
    let err = resolve_spec(unnamed.to_str().unwrap(), None)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("mine.dat: cannot tell which SPHERIC profile this is"),
        "{err}"
    );

    let broken = dir.path().join("d38_4.dat");
    fs::write(&broken, "38.0 3.8\n39.0 three\n").unwrap();
    let err = resolve_spec(broken.to_str().unwrap(), None)
        .unwrap_err()
        .to_string();
    assert!(
        err.ends_with("d38_4.dat:2:6: y: expected a number in cm, found 'three'"),
        "{err}"
    );

    let d18 = dir.path().join("d18_4.dat");
    fs::write(&d18, "38.0 1.8\n").unwrap();
    let d38 = dir.path().join("d38_1.dat");
    fs::write(&d38, "38.0 3.8\n").unwrap();
    let err = resolve_spec(&format!("{},{}", d18.display(), d38.display()), None).unwrap_err();
    assert!(err.to_string().contains("mix channel depths"), "{err}");

    let empty = tempfile::tempdir().unwrap();
    let err = resolve_spec(empty.path().to_str().unwrap(), None)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("no SPHERIC profile files in this folder"),
        "{err}"
    );
}

#[test]
fn the_same_profile_twice_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let paths = write_archive_copy(dir.path());
    let copy = dir.path().join("copy_of_first.txt");
    fs::copy(&paths[0], &copy).unwrap();
    let err =
        resolve_spec(&format!("{},{}", paths[0].display(), copy.display()), None).unwrap_err();
    assert!(err.to_string().contains("both are profile d38_1"), "{err}");
}
