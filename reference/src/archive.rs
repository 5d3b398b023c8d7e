//! SPHERIC Test 5 archive files: the checksum list, the two-column profile
//! format, the genuine/modified/unknown check, and loading a user's files
//! (a folder or a list of files) as a reference set.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::LazyLock;

use serde::Serialize;
use sha2::{Digest, Sha256};

use crate::TANK_DEPTH;
use crate::error::ReferenceError;
use crate::profile::{Profile, ProfileSource, ReferenceSet};

/// Centimetres per metre: the archive files are in cm.
const CM_PER_M: f64 = 100.0;

/// The checksum list of the archive, embedded (provenance in its header and
/// in `reference/data/README.md`).
pub const CHECKSUM_LIST: &str = include_str!("../data/spheric-test5-archive-checksums.txt");

/// One file of the SPHERIC Test 5 archive, as listed in the checksum list.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ArchiveEntry {
    /// Profile label, the file name without `.dat` (`d18_1`, `d38_8`).
    pub label: String,
    /// Time of the profile (the archive snapshot's label), s.
    pub time: f64,
    /// Size of the file with LF line endings, bytes.
    pub size: u64,
    /// SHA-256 of the file with LF line endings, lower-case hex.
    pub sha256: String,
}

impl ArchiveEntry {
    /// The file name in the archive (`d38_3.dat`).
    pub fn file_name(&self) -> String {
        format!("{}.dat", self.label)
    }

    /// Channel depth of the profile, m, from its label (`d18_` is 18 mm,
    /// `d38_` is 38 mm).
    pub fn depth(&self) -> f64 {
        let millimetres: f64 = self.label[1..3]
            .parse()
            .expect("labels are checked when the list is read");
        millimetres / 1000.0
    }
}

/// The embedded checksum list, parsed once.
pub fn archive_entries() -> &'static [ArchiveEntry] {
    static ENTRIES: LazyLock<Vec<ArchiveEntry>> = LazyLock::new(|| {
        parse_checksum_list(CHECKSUM_LIST).expect("the embedded checksum list is valid (tested)")
    });
    &ENTRIES
}

/// Reads a checksum list: `#` comment lines, then lines
/// `FILE T_LABEL_S SIZE_BYTES SHA256` with FILE named `dNN_K.dat`.
pub fn parse_checksum_list(text: &str) -> Result<Vec<ArchiveEntry>, ReferenceError> {
    let mut entries = Vec::new();
    for (index, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        entries.push(parse_checksum_line(line).map_err(|message| {
            ReferenceError::ChecksumList {
                line: index + 1,
                message,
            }
        })?);
    }
    Ok(entries)
}

/// One data line of the checksum list.
fn parse_checksum_line(line: &str) -> Result<ArchiveEntry, String> {
    let fields: Vec<&str> = line.split_whitespace().collect();
    let [file, time, size, sha256] = fields[..] else {
        return Err(format!(
            "expected FILE T_LABEL_S SIZE SHA256, found {} fields",
            fields.len()
        ));
    };
    let label = file
        .strip_suffix(".dat")
        .filter(|label| is_archive_label(label))
        .ok_or_else(|| format!("expected a file name like d38_3.dat, found '{file}'"))?;
    let is_hex_digest = sha256.len() == 64 && sha256.bytes().all(|b| b.is_ascii_hexdigit());
    if !is_hex_digest {
        return Err(format!(
            "expected 64 hex digits of SHA-256, found '{sha256}'"
        ));
    }
    Ok(ArchiveEntry {
        label: label.to_owned(),
        time: time
            .parse()
            .map_err(|_| format!("expected a time in s, found '{time}'"))?,
        size: size
            .parse()
            .map_err(|_| format!("expected a size in bytes, found '{size}'"))?,
        sha256: sha256.to_ascii_lowercase(),
    })
}

/// True for `dNN_K`: two depth digits (mm), an underscore, a profile number.
fn is_archive_label(label: &str) -> bool {
    let bytes = label.as_bytes();
    bytes.len() >= 5
        && bytes[0] == b'd'
        && bytes[1..3].iter().all(u8::is_ascii_digit)
        && bytes[3] == b'_'
        && bytes[4..].iter().all(u8::is_ascii_digit)
}

/// What the checksum check says of a file.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case", tag = "verdict", content = "label")]
pub enum Verdict {
    /// The file is the archive's file with this label, byte for byte (up to
    /// line endings).
    Genuine(String),
    /// The file is named like the archive file with this label, but its
    /// bytes differ.
    Modified(String),
    /// Neither its bytes nor its name are the archive's.
    Unknown,
}

impl std::fmt::Display for Verdict {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Verdict::Genuine(label) => write!(f, "genuine ({label})"),
            Verdict::Modified(label) => write!(f, "modified ({label})"),
            Verdict::Unknown => f.write_str("unknown"),
        }
    }
}

/// SHA-256 (lower-case hex) of the bytes with every CRLF turned into LF,
/// the form the checksum list was made from.
pub fn normalised_sha256(bytes: &[u8]) -> String {
    let mut hasher = Sha256::new();
    let mut rest = bytes;
    while let Some(cr) = rest.windows(2).position(|w| w == b"\r\n") {
        hasher.update(&rest[..cr]);
        rest = &rest[cr + 1..];
    }
    hasher.update(rest);
    hasher
        .finalize()
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// Checks a file's bytes against the archive list. `file_name` (the last
/// path component) is used only when the bytes are not genuine, to tell a
/// modified archive file from an unknown one.
pub fn verify_bytes(file_name: &str, bytes: &[u8]) -> Verdict {
    let digest = normalised_sha256(bytes);
    if let Some(entry) = archive_entries().iter().find(|e| e.sha256 == digest) {
        return Verdict::Genuine(entry.label.clone());
    }
    match entry_named(file_name) {
        Some(entry) => Verdict::Modified(entry.label.clone()),
        None => Verdict::Unknown,
    }
}

/// Reads and checks one file.
pub fn verify_file(path: &Path) -> Result<Verdict, ReferenceError> {
    let bytes = read(path)?;
    Ok(verify_bytes(&file_name(path), &bytes))
}

/// The archive entry whose file name (`d38_3.dat`) or label (`d38_3`)
/// equals `file_name`.
fn entry_named(file_name: &str) -> Option<&'static ArchiveEntry> {
    let label = file_name.strip_suffix(".dat").unwrap_or(file_name);
    archive_entries().iter().find(|e| e.label == label)
}

/// Parses a two-column profile (x y in cm, whitespace-separated, CRLF or LF
/// line ends, blank lines allowed) into x and y in m, in file order.
/// `file` names the source in error messages.
pub fn parse_profile_text(file: &str, text: &str) -> Result<(Vec<f64>, Vec<f64>), ReferenceError> {
    let mut xs = Vec::new();
    let mut ys = Vec::new();
    for (index, line) in text.lines().enumerate() {
        let error = |column: usize, message: String| ReferenceError::Parse {
            file: file.to_owned(),
            line: index + 1,
            column,
            message,
        };
        let tokens = tokens_with_columns(line);
        match tokens[..] {
            [] => continue,
            [(x_column, x), (y_column, y)] => {
                xs.push(parse_cm(x).map_err(|m| error(x_column, format!("x: {m}")))?);
                ys.push(parse_cm(y).map_err(|m| error(y_column, format!("y: {m}")))?);
            }
            _ => {
                let column = tokens.get(2).map_or(1, |t| t.0);
                let message = format!("expected two columns (x y in cm), found {}", tokens.len());
                return Err(error(column, message));
            }
        }
    }
    if xs.is_empty() {
        return Err(ReferenceError::Parse {
            file: file.to_owned(),
            line: 1,
            column: 1,
            message: "no points: expected lines of two columns (x y in cm)".to_owned(),
        });
    }
    Ok((xs, ys))
}

/// Whitespace-separated tokens of a line with their 1-based character column.
fn tokens_with_columns(line: &str) -> Vec<(usize, &str)> {
    let mut tokens = Vec::new();
    let mut start: Option<usize> = None;
    let chars: Vec<(usize, char)> = line.char_indices().collect();
    for (column, &(byte, c)) in chars.iter().enumerate() {
        match (c.is_whitespace(), start) {
            (false, None) => start = Some(column),
            (true, Some(first)) => {
                tokens.push((first + 1, &line[chars[first].0..byte]));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(first) = start {
        tokens.push((first + 1, &line[chars[first].0..]));
    }
    tokens
}

/// A finite number in cm, converted to m.
fn parse_cm(token: &str) -> Result<f64, String> {
    match token.parse::<f64>() {
        Ok(value) if value.is_finite() => Ok(value / CM_PER_M),
        _ => Err(format!("expected a number in cm, found '{token}'")),
    }
}

/// Loads a user's SPHERIC archive files as a reference set. Each path is a
/// file or a folder; a folder contributes its files named like archive
/// profiles (`d18_1.dat`..`d38_8.dat`). A file's profile is the archive
/// entry with the same checksum, or else the one with its name; its
/// verdict is kept in [`ProfileSource::File`]. `name` becomes the set's
/// name.
pub fn load_paths(name: &str, paths: &[PathBuf]) -> Result<ReferenceSet, ReferenceError> {
    let mut files = Vec::new();
    for path in paths {
        if path.is_dir() {
            files.extend(archive_files_in(path)?);
        } else {
            files.push(path.clone());
        }
    }
    let mut by_label: BTreeMap<String, (PathBuf, Profile)> = BTreeMap::new();
    for file in files {
        let profile = load_file(&file)?;
        if let Some((first, _)) = by_label.get(&profile.label) {
            return Err(ReferenceError::DuplicateProfile {
                label: profile.label,
                first: first.clone(),
                second: file,
            });
        }
        by_label.insert(profile.label.clone(), (file, profile));
    }
    let mut profiles: Vec<Profile> = by_label.into_values().map(|(_, p)| p).collect();
    profiles.sort_by(|a, b| a.time.total_cmp(&b.time));
    let depth = common_depth(&profiles)?;
    Ok(ReferenceSet {
        name: name.to_owned(),
        description: format!(
            "SPHERIC Test 5 archive files (d = {:.0} mm, H = 150 mm, Janosi et al. 2004) from {name}",
            depth * 1000.0
        ),
        depth,
        tank_depth: TANK_DEPTH,
        profiles,
    })
}

/// The files in a folder named like archive profiles, by name.
fn archive_files_in(folder: &Path) -> Result<Vec<PathBuf>, ReferenceError> {
    let io_error = |source| ReferenceError::Io {
        path: folder.to_owned(),
        source,
    };
    let mut files = Vec::new();
    for entry in std::fs::read_dir(folder).map_err(io_error)? {
        let path = entry.map_err(io_error)?.path();
        if path.is_file() && entry_named(&file_name(&path)).is_some() {
            files.push(path);
        }
    }
    if files.is_empty() {
        return Err(ReferenceError::EmptyFolder {
            path: folder.to_owned(),
        });
    }
    files.sort();
    Ok(files)
}

/// Reads, checks and parses one archive file.
fn load_file(path: &Path) -> Result<Profile, ReferenceError> {
    let bytes = read(path)?;
    let verdict = verify_bytes(&file_name(path), &bytes);
    let label = match &verdict {
        Verdict::Genuine(label) | Verdict::Modified(label) => label.clone(),
        Verdict::Unknown => {
            return Err(ReferenceError::UnnamedProfile {
                path: path.to_owned(),
            });
        }
    };
    let entry = entry_named(&label).expect("verdict labels come from the list");
    let shown = path.display().to_string();
    let text = String::from_utf8_lossy(&bytes);
    let (x, y) = parse_profile_text(&shown, &text)?;
    let source = ProfileSource::File {
        path: path.to_owned(),
        verdict,
    };
    Ok(Profile::new(label, entry.time, x, y, source))
}

/// The one channel depth of all profiles (from their labels).
fn common_depth(profiles: &[Profile]) -> Result<f64, ReferenceError> {
    let depths: Vec<f64> = profiles
        .iter()
        .map(|p| {
            entry_named(&p.label)
                .expect("labels come from the list")
                .depth()
        })
        .collect();
    let first = depths[0];
    match depths.iter().find(|&&d| d != first) {
        Some(&second) => Err(ReferenceError::MixedDepths { first, second }),
        None => Ok(first),
    }
}

/// The last component of a path, as text.
fn file_name(path: &Path) -> String {
    path.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// The largest profile file read, bytes. The archive's files hold a few
/// hundred points (under 10 kB); anything near this is not a profile, and
/// is refused before it is read into memory (a 2 GB line, say).
pub const MAX_PROFILE_BYTES: u64 = 4 << 20;

/// Reads a whole profile file, naming it on failure; refuses files larger
/// than [`MAX_PROFILE_BYTES`].
fn read(path: &Path) -> Result<Vec<u8>, ReferenceError> {
    let io = |source| ReferenceError::Io {
        path: path.to_owned(),
        source,
    };
    let size = std::fs::metadata(path).map_err(io)?.len();
    if size > MAX_PROFILE_BYTES {
        return Err(ReferenceError::Parse {
            file: path.display().to_string(),
            line: 1,
            column: 1,
            message: format!(
                "{size} bytes: too large for a profile (two columns x y in cm, at most {MAX_PROFILE_BYTES} bytes expected)"
            ),
        });
    }
    std::fs::read(path).map_err(io)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_list_has_every_archive_file_with_its_time() {
        let entries = archive_entries();
        assert_eq!(entries.len(), 15);
        let d18: Vec<&str> = entries
            .iter()
            .filter(|e| e.depth() == 0.018)
            .map(|e| e.label.as_str())
            .collect();
        assert_eq!(
            d18,
            [
                "d18_1", "d18_2", "d18_3", "d18_4", "d18_5", "d18_6", "d18_7"
            ]
        );
        let d38_8 = entries.iter().find(|e| e.label == "d38_8").unwrap();
        assert_eq!((d38_8.time, d38_8.size), (0.593, 1254));
        assert_eq!(d38_8.file_name(), "d38_8.dat");
    }

    #[test]
    fn malformed_checksum_lines_are_named() {
        let err = parse_checksum_list("# c\nd38_1.dat 0.156 817\n").unwrap_err();
        assert_eq!(
            err.to_string(),
            "checksum list line 2: expected FILE T_LABEL_S SIZE SHA256, found 3 fields"
        );
        let err = parse_checksum_list("x.dat 0.1 1 00\n").unwrap_err();
        assert!(
            err.to_string()
                .contains("expected a file name like d38_3.dat, found 'x.dat'")
        );
    }

    #[test]
    fn sha256_ignores_crlf_only() {
        // SHA-256 of "abc\n" (sha256sum of `printf 'abc\n'`).
        let lf = "edeaaff3f1774ad2888673770c6d64097e391bc362d7d6fb34982ddf0efd18cb";
        assert_eq!(normalised_sha256(b"abc\n"), lf);
        assert_eq!(normalised_sha256(b"abc\r\n"), lf);
        assert_ne!(normalised_sha256(b"abc\r"), lf);
    }

    #[test]
    fn verdict_uses_bytes_first_then_name() {
        assert_eq!(
            verify_bytes("d38_3.dat", b"1 2\n"),
            Verdict::Modified("d38_3".into())
        );
        assert_eq!(
            verify_bytes("d18_7", b"1 2\n"),
            Verdict::Modified("d18_7".into())
        );
        assert_eq!(verify_bytes("mine.dat", b"1 2\n"), Verdict::Unknown);
        assert_eq!(
            Verdict::Genuine("d38_1".into()).to_string(),
            "genuine (d38_1)"
        );
    }

    #[test]
    fn profile_text_in_cm_becomes_metres_in_file_order() {
        let (x, y) = parse_profile_text("f", "  38.5  10.0\r\n\r\n 37.0 2.5\r\n").unwrap();
        assert_eq!(x, vec![0.385, 0.37]);
        assert_eq!(y, vec![0.1, 0.025]);
    }

    #[test]
    fn parse_errors_name_file_line_and_column() {
        let err = parse_profile_text("p.dat", "1 2\n 3.0  x4\n").unwrap_err();
        assert_eq!(
            err.to_string(),
            "p.dat:2:7: y: expected a number in cm, found 'x4'"
        );
        let err = parse_profile_text("p.dat", "1 2 3\n").unwrap_err();
        assert_eq!(
            err.to_string(),
            "p.dat:1:5: expected two columns (x y in cm), found 3"
        );
        let err = parse_profile_text("p.dat", "7\n").unwrap_err();
        assert_eq!(
            err.to_string(),
            "p.dat:1:1: expected two columns (x y in cm), found 1"
        );
        let err = parse_profile_text("p.dat", "inf 1\n").unwrap_err();
        assert_eq!(
            err.to_string(),
            "p.dat:1:1: x: expected a number in cm, found 'inf'"
        );
        let err = parse_profile_text("p.dat", "\r\n").unwrap_err();
        assert!(err.to_string().starts_with("p.dat:1:1: no points"));
    }
}
