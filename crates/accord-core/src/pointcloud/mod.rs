//! Point clouds: the [`PointCloud`] type, readers and writers for the common formats, and
//! voxel down-sampling.
//!
//! | format | read | write | extensions |
//! |---|---|---|---|
//! | PLY (Turk 1994): ascii, binary little/big endian; any scalar type; faces skipped | yes | yes | `.ply` |
//! | PCD (PCL v0.7): ascii, binary (`binary_compressed` is reported as unsupported) | yes | yes | `.pcd` |
//! | XYZ text: whitespace or commas, 3+ columns, `#` comments | yes | yes | `.xyz`, `.txt` |
//! | XYZN text: `x y z nx ny nz` | yes | yes | `.xyzn` |
//! | NPY: `(N, 3)` float32/float64, C or Fortran order | yes | yes (float64) | `.npy` |
//! | KITTI Velodyne: float32 `x y z intensity` records | yes | yes (intensity 0) | `.bin` |
//!
//! Readers take the whole file into memory, report the first problem with the file and the
//! line (text) or byte offset (binary), and reject NaN/infinite coordinates unless asked to
//! drop them ([`ReadOptions::non_finite`]).
//!
//! The readers are strict, with no lenient mode: a file that says one thing and holds another
//! is an error naming the file and line (or byte), never a silent choice. Rows or bytes
//! beyond the elements a PLY header declares, or beyond a PCD's `POINTS` (or the shape of a
//! `.npy`), a PLY version other than `1.0`, a property, element, field or header keyword
//! given twice, and a PCD `COUNT` of 0 are all errors. Header counts never size an
//! allocation beyond what the rest of the file can hold.
//!
//! # Example
//! ```
//! use accord_core::pointcloud::{read_point_cloud, write_point_cloud, PointCloud, ReadOptions};
//! let dir = std::env::temp_dir().join(format!("accord-doc-{}", std::process::id()));
//! std::fs::create_dir_all(&dir).unwrap();
//! let path = dir.join("two.ply");
//! let cloud = PointCloud::new(vec![[0.0, 1.0, 2.0], [3.0, 4.0, 5.5]]);
//! write_point_cloud(&path, &cloud, None).unwrap();
//! let read = read_point_cloud(&path, &ReadOptions::default()).unwrap();
//! assert_eq!(read.cloud, cloud);
//! ```

mod error;
mod kitti;
mod npy;
mod pcd;
mod ply;
mod text;
mod voxel;

pub use error::{Location, PointCloudError};
pub use voxel::voxel_downsample;

use crate::monitor::Monitor;
use std::fmt;
use std::path::Path;

/// A set of 3-D points with optional per-point normals (metres by convention).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PointCloud {
    /// The positions.
    pub points: Vec<[f64; 3]>,
    /// Unit normals, one per point, if the cloud has them.
    pub normals: Option<Vec<[f64; 3]>>,
}

impl PointCloud {
    /// A cloud of `points` without normals.
    pub fn new(points: Vec<[f64; 3]>) -> PointCloud {
        PointCloud {
            points,
            normals: None,
        }
    }

    /// A cloud with normals.
    ///
    /// # Errors
    /// [`PointCloudError::InvalidInput`] if the lengths differ.
    pub fn with_normals(
        points: Vec<[f64; 3]>,
        normals: Vec<[f64; 3]>,
    ) -> Result<PointCloud, PointCloudError> {
        if points.len() != normals.len() {
            return Err(PointCloudError::InvalidInput(format!(
                "{} points but {} normals",
                points.len(),
                normals.len()
            )));
        }
        Ok(PointCloud {
            points,
            normals: Some(normals),
        })
    }

    /// The number of points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether the cloud has no points.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }
}

/// What a reader does with a point whose coordinates (or normal) are NaN or infinite.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum NonFinite {
    /// Fail with [`PointCloudError::NonFinite`] naming the point and where it is stored
    /// (the default: a NaN that reaches a solver gives a plausible wrong answer).
    #[default]
    Error,
    /// Skip the point (and its normal); the count is in [`ReadCloud::dropped`]. Organised PCD
    /// clouds mark empty pixels with NaN, so this is the usual choice for them.
    Drop,
}

/// Options of [`read_point_cloud`].
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ReadOptions {
    /// NaN/infinite coordinates: an error (default) or dropped.
    pub non_finite: NonFinite,
    /// The format; default `None`: from the file extension.
    pub format: Option<PointCloudFormat>,
}

/// A cloud read from a file, with what the reader saw.
#[derive(Clone, Debug, PartialEq)]
pub struct ReadCloud {
    /// The points (and normals, if the file has `nx ny nz` / `normal_x ...`).
    pub cloud: PointCloud,
    /// The format read.
    pub format: PointCloudFormat,
    /// Points skipped for non-finite values ([`NonFinite::Drop`]); 0 otherwise.
    pub dropped: usize,
}

/// Byte order / encoding of a PLY body.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlyEncoding {
    /// `format ascii 1.0`.
    Ascii,
    /// `format binary_little_endian 1.0`.
    BinaryLittleEndian,
    /// `format binary_big_endian 1.0`.
    BinaryBigEndian,
}

/// Encoding of a PCD body.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PcdEncoding {
    /// `DATA ascii`.
    Ascii,
    /// `DATA binary` (point-major records).
    Binary,
}

/// A point-cloud file format. For reading, only the kind matters (the encoding is in the
/// header); for writing, the encoding is the one written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PointCloudFormat {
    /// PLY; written as `double` properties.
    Ply(PlyEncoding),
    /// PCD v0.7; written as `F 8` fields.
    Pcd(PcdEncoding),
    /// Text, `x y z` per line (extra columns ignored on reading).
    Xyz,
    /// Text, `x y z nx ny nz` per line.
    Xyzn,
    /// NumPy `.npy`, `(N, 3)`; written as little-endian float64, C order.
    Npy,
    /// KITTI Velodyne `.bin`: float32 `x y z intensity`; written with intensity 0.
    KittiBin,
}

impl PointCloudFormat {
    /// The format a file name implies (`.ply` → binary little-endian PLY, `.pcd` → binary
    /// PCD, `.xyz`/`.txt` → XYZ, `.xyzn`, `.npy`, `.bin` → KITTI), case-insensitive.
    pub fn from_path(path: &Path) -> Option<PointCloudFormat> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        Some(match ext.as_str() {
            "ply" => PointCloudFormat::Ply(PlyEncoding::BinaryLittleEndian),
            "pcd" => PointCloudFormat::Pcd(PcdEncoding::Binary),
            "xyz" | "txt" => PointCloudFormat::Xyz,
            "xyzn" => PointCloudFormat::Xyzn,
            "npy" => PointCloudFormat::Npy,
            "bin" => PointCloudFormat::KittiBin,
            _ => return None,
        })
    }

    /// The format's name, as [`FromStr`](std::str::FromStr) accepts it.
    pub fn name(self) -> &'static str {
        match self {
            PointCloudFormat::Ply(PlyEncoding::BinaryLittleEndian) => "ply",
            PointCloudFormat::Ply(PlyEncoding::BinaryBigEndian) => "ply_big_endian",
            PointCloudFormat::Ply(PlyEncoding::Ascii) => "ply_ascii",
            PointCloudFormat::Pcd(PcdEncoding::Binary) => "pcd",
            PointCloudFormat::Pcd(PcdEncoding::Ascii) => "pcd_ascii",
            PointCloudFormat::Xyz => "xyz",
            PointCloudFormat::Xyzn => "xyzn",
            PointCloudFormat::Npy => "npy",
            PointCloudFormat::KittiBin => "kitti",
        }
    }

    /// Every format, by [`name`](Self::name).
    pub const ALL: [PointCloudFormat; 9] = [
        PointCloudFormat::Ply(PlyEncoding::BinaryLittleEndian),
        PointCloudFormat::Ply(PlyEncoding::BinaryBigEndian),
        PointCloudFormat::Ply(PlyEncoding::Ascii),
        PointCloudFormat::Pcd(PcdEncoding::Binary),
        PointCloudFormat::Pcd(PcdEncoding::Ascii),
        PointCloudFormat::Xyz,
        PointCloudFormat::Xyzn,
        PointCloudFormat::Npy,
        PointCloudFormat::KittiBin,
    ];
}

impl fmt::Display for PointCloudFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for PointCloudFormat {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let lower = s.to_ascii_lowercase();
        PointCloudFormat::ALL
            .into_iter()
            .find(|f| f.name() == lower)
            .ok_or_else(|| {
                let names: Vec<&str> = PointCloudFormat::ALL.iter().map(|f| f.name()).collect();
                format!(
                    "unknown point-cloud format {s:?} (expected one of {})",
                    names.join(", ")
                )
            })
    }
}

/// Reads a point cloud; the format is `options.format` or else the file extension.
///
/// # Errors
/// [`PointCloudError::Io`] if the file cannot be read, [`PointCloudError::UnknownFormat`] for
/// an unknown extension, [`PointCloudError::Malformed`] / [`PointCloudError::Unsupported`]
/// with the line or byte offset of the first problem, [`PointCloudError::NonFinite`] for a
/// NaN/infinite value under [`NonFinite::Error`].
///
/// # Complexity
/// O(file size) time; the file is held in memory while it is parsed.
pub fn read_point_cloud(path: &Path, options: &ReadOptions) -> Result<ReadCloud, PointCloudError> {
    read_point_cloud_monitored(path, options, &Monitor::new())
}

/// [`read_point_cloud`] that gives up with [`PointCloudError::Stopped`] when `monitor` is
/// stopped: checked between blocks of the file while it is loaded and every 65,536 points
/// while it is parsed.
///
/// # Errors
/// As [`read_point_cloud`], [`PointCloudError::Stopped`], and
/// [`PointCloudError::OutOfMemory`] when the file itself does not fit in memory.
pub fn read_point_cloud_monitored(
    path: &Path,
    options: &ReadOptions,
    monitor: &Monitor,
) -> Result<ReadCloud, PointCloudError> {
    let file = path.display().to_string();
    let format = match options.format {
        Some(f) => f,
        None => PointCloudFormat::from_path(path).ok_or_else(|| unknown_format(path))?,
    };
    let bytes = load(path, &file, monitor)?;
    let mut sink = Sink::new(&file, options.non_finite);
    sink.monitor = Some(monitor);
    parse(&bytes, format, sink)
}

/// The whole file, read in blocks (checking `monitor` between them) into a buffer reserved
/// fallibly, so that a file larger than memory is an error rather than an abort.
fn load(path: &Path, file: &str, monitor: &Monitor) -> Result<Vec<u8>, PointCloudError> {
    use std::io::Read;
    const BLOCK: usize = 4 << 20;
    let io_error = |source| PointCloudError::Io {
        file: file.to_string(),
        source,
    };
    let mut handle = std::fs::File::open(path).map_err(io_error)?;
    let size = handle.metadata().map(|m| m.len()).unwrap_or(0);
    let mut bytes = Vec::new();
    let oom = |bytes: u128| PointCloudError::OutOfMemory {
        file: file.to_string(),
        what: "the file's contents",
        bytes,
    };
    let hint = usize::try_from(size).map_err(|_| oom(u128::from(size)))?;
    bytes
        .try_reserve_exact(hint)
        .map_err(|_| oom(u128::from(size)))?;
    loop {
        if monitor.is_stopped() {
            return Err(PointCloudError::Stopped {
                file: file.to_string(),
            });
        }
        if bytes.capacity() - bytes.len() < BLOCK {
            // the file grew, or its size was unknown: grow by blocks
            bytes
                .try_reserve(BLOCK)
                .map_err(|_| oom(bytes.len() as u128 + BLOCK as u128))?;
        }
        let at = bytes.len();
        let room = (bytes.capacity() - at).min(BLOCK);
        bytes.resize(at + room, 0);
        match handle.read(&mut bytes[at..]) {
            Ok(0) => {
                bytes.truncate(at);
                return Ok(bytes);
            }
            Ok(k) => bytes.truncate(at + k),
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => bytes.truncate(at),
            Err(e) => return Err(io_error(e)),
        }
    }
}

/// [`read_point_cloud`] on bytes already in memory; `file` is the name used in errors.
///
/// # Errors
/// As [`read_point_cloud`], except [`PointCloudError::Io`].
pub fn read_point_cloud_from_bytes(
    bytes: &[u8],
    file: &str,
    format: PointCloudFormat,
    non_finite: NonFinite,
) -> Result<ReadCloud, PointCloudError> {
    parse(bytes, format, Sink::new(file, non_finite))
}

/// Parses `bytes` as `format` into `sink`.
fn parse(
    bytes: &[u8],
    format: PointCloudFormat,
    mut sink: Sink<'_>,
) -> Result<ReadCloud, PointCloudError> {
    let format = match format {
        PointCloudFormat::Ply(_) => PointCloudFormat::Ply(ply::read(bytes, &mut sink)?),
        PointCloudFormat::Pcd(_) => PointCloudFormat::Pcd(pcd::read(bytes, &mut sink)?),
        PointCloudFormat::Xyz => {
            text::read(bytes, &mut sink, false)?;
            format
        }
        PointCloudFormat::Xyzn => {
            text::read(bytes, &mut sink, true)?;
            format
        }
        PointCloudFormat::Npy => {
            npy::read(bytes, &mut sink)?;
            format
        }
        PointCloudFormat::KittiBin => {
            kitti::read(bytes, &mut sink)?;
            format
        }
    };
    Ok(sink.finish(format))
}

/// Writes `cloud` to `path` in `format` (default: from the extension, see
/// [`PointCloudFormat::from_path`]). Floating-point values are written so that reading
/// them back gives the same `f64` (shortest round-trip text, or `double` binary), except in
/// the KITTI format, which stores float32.
///
/// # Errors
/// [`PointCloudError::UnknownFormat`], [`PointCloudError::CannotStore`] for normals in a
/// format without them (`xyz`, `npy`, `kitti`) or an `xyzn` cloud without normals,
/// [`PointCloudError::InvalidInput`] if normals and points differ in length,
/// [`PointCloudError::Io`] if the file cannot be written.
pub fn write_point_cloud(
    path: &Path,
    cloud: &PointCloud,
    format: Option<PointCloudFormat>,
) -> Result<(), PointCloudError> {
    let file = path.display().to_string();
    let format = match format {
        Some(f) => f,
        None => PointCloudFormat::from_path(path).ok_or_else(|| unknown_format(path))?,
    };
    let bytes = write_point_cloud_to_bytes(cloud, format).map_err(|e| match e {
        PointCloudError::CannotStore { problem, .. } => PointCloudError::CannotStore {
            file: file.clone(),
            problem,
        },
        other => other,
    })?;
    std::fs::write(path, bytes).map_err(|source| PointCloudError::Io { file, source })
}

/// The bytes [`write_point_cloud`] writes.
///
/// # Errors
/// As [`write_point_cloud`], except [`PointCloudError::Io`] and
/// [`PointCloudError::UnknownFormat`]; the file name of a `CannotStore` error is empty.
pub fn write_point_cloud_to_bytes(
    cloud: &PointCloud,
    format: PointCloudFormat,
) -> Result<Vec<u8>, PointCloudError> {
    if let Some(normals) = &cloud.normals {
        if normals.len() != cloud.points.len() {
            return Err(PointCloudError::InvalidInput(format!(
                "{} points but {} normals",
                cloud.points.len(),
                normals.len()
            )));
        }
    }
    let cannot = |problem: &str| PointCloudError::CannotStore {
        file: String::new(),
        problem: format!("{problem} (format {format})"),
    };
    match format {
        PointCloudFormat::Xyz | PointCloudFormat::Npy | PointCloudFormat::KittiBin
            if cloud.normals.is_some() =>
        {
            Err(cannot(
                "this format cannot store normals; use ply, pcd or xyzn, or drop the normals",
            ))
        }
        PointCloudFormat::Xyzn if cloud.normals.is_none() => {
            Err(cannot("the cloud has no normals to write"))
        }
        PointCloudFormat::Ply(encoding) => Ok(ply::write(cloud, encoding)),
        PointCloudFormat::Pcd(encoding) => Ok(pcd::write(cloud, encoding)),
        PointCloudFormat::Xyz | PointCloudFormat::Xyzn => Ok(text::write(cloud)),
        PointCloudFormat::Npy => Ok(npy::write(cloud)),
        PointCloudFormat::KittiBin => Ok(kitti::write(cloud)),
    }
}

fn unknown_format(path: &Path) -> PointCloudError {
    PointCloudError::UnknownFormat {
        file: path.display().to_string(),
        extension: path
            .extension()
            .map(|e| e.to_string_lossy().into_owned())
            .unwrap_or_default(),
    }
}

/// Where readers put points: checks finiteness, drops or rejects, and builds the cloud.
pub(crate) struct Sink<'a> {
    pub file: &'a str,
    policy: NonFinite,
    points: Vec<[f64; 3]>,
    normals: Option<Vec<[f64; 3]>>,
    seen: usize,
    dropped: usize,
    /// Polled every 65,536 points.
    monitor: Option<&'a Monitor>,
}

impl<'a> Sink<'a> {
    fn new(file: &'a str, policy: NonFinite) -> Sink<'a> {
        Sink {
            file,
            policy,
            points: Vec::new(),
            normals: None,
            seen: 0,
            dropped: 0,
            monitor: None,
        }
    }

    /// Declares the number of points to come and whether they have normals. `declared` is
    /// the header's claim and `data_bound` the most points the rest of the file can hold;
    /// the buffers are sized by the smaller, so a header cannot allocate beyond the data.
    ///
    /// # Errors
    /// [`PointCloudError::OutOfMemory`] if even that cannot be allocated.
    pub fn start(
        &mut self,
        declared: usize,
        data_bound: usize,
        with_normals: bool,
    ) -> Result<(), PointCloudError> {
        let capacity = declared.min(data_bound);
        let oom = |what: &'static str| PointCloudError::OutOfMemory {
            file: self.file.to_string(),
            what,
            bytes: capacity as u128 * 24,
        };
        self.points
            .try_reserve(capacity)
            .map_err(|_| oom("the points"))?;
        if with_normals {
            let mut normals = Vec::new();
            normals
                .try_reserve(capacity)
                .map_err(|_| oom("the normals"))?;
            self.normals = Some(normals);
        } else {
            self.normals = None;
        }
        Ok(())
    }

    /// One point (and its normal, if the cloud has normals) stored at `at`.
    pub fn push(
        &mut self,
        p: [f64; 3],
        n: Option<[f64; 3]>,
        at: Location,
    ) -> Result<(), PointCloudError> {
        let index = self.seen;
        self.seen += 1;
        if index & 0xffff == 0 && self.monitor.is_some_and(Monitor::is_stopped) {
            return Err(PointCloudError::Stopped {
                file: self.file.to_string(),
            });
        }
        let bad = if !p.iter().all(|x| x.is_finite()) {
            Some(("coordinate", p))
        } else {
            n.filter(|n| !n.iter().all(|x| x.is_finite()))
                .map(|n| ("normal", n))
        };
        if let Some((what, value)) = bad {
            return match self.policy {
                NonFinite::Drop => {
                    self.dropped += 1;
                    Ok(())
                }
                NonFinite::Error => Err(PointCloudError::NonFinite {
                    file: self.file.to_string(),
                    at,
                    index,
                    what,
                    value,
                }),
            };
        }
        self.points.push(p);
        if let (Some(normals), Some(n)) = (self.normals.as_mut(), n) {
            normals.push(n);
        }
        Ok(())
    }

    /// A [`PointCloudError::Malformed`] for this file.
    pub fn malformed(&self, at: Location, problem: impl Into<String>) -> PointCloudError {
        PointCloudError::Malformed {
            file: self.file.to_string(),
            at,
            problem: problem.into(),
        }
    }

    /// A [`PointCloudError::Unsupported`] for this file.
    pub fn unsupported(&self, at: Location, problem: impl Into<String>) -> PointCloudError {
        PointCloudError::Unsupported {
            file: self.file.to_string(),
            at,
            problem: problem.into(),
        }
    }

    fn finish(self, format: PointCloudFormat) -> ReadCloud {
        ReadCloud {
            cloud: PointCloud {
                points: self.points,
                normals: self.normals,
            },
            format,
            dropped: self.dropped,
        }
    }
}

/// Text lines of `bytes[start..]` with their 1-based numbers (first line = `first_line`), the
/// line ending (`\n` or `\r\n`) removed.
pub(crate) fn lines_from(
    bytes: &[u8],
    start: usize,
    first_line: usize,
) -> impl Iterator<Item = (usize, &[u8])> {
    bytes[start.min(bytes.len())..]
        .split(|&b| b == b'\n')
        .enumerate()
        .map(move |(i, l)| (first_line + i, l.strip_suffix(b"\r").unwrap_or(l)))
}

/// Header lines of `bytes`: `(1-based line number, line without its ending, byte offset of
/// the next line)`, for readers whose body starts right after a header line.
pub(crate) fn header_lines(bytes: &[u8]) -> impl Iterator<Item = (usize, &[u8], usize)> {
    let mut offset = 0;
    let mut line = 0;
    std::iter::from_fn(move || {
        if offset >= bytes.len() {
            return None;
        }
        line += 1;
        let (raw, next) = match bytes[offset..].iter().position(|&b| b == b'\n') {
            Some(i) => (&bytes[offset..offset + i], offset + i + 1),
            None => (&bytes[offset..], bytes.len()),
        };
        offset = next;
        Some((line, raw.strip_suffix(b"\r").unwrap_or(raw), next))
    })
}

/// Parses a text token as `f64` (`nan`, `inf` accepted, to be judged by the sink).
pub(crate) fn parse_f64(token: &[u8]) -> Option<f64> {
    std::str::from_utf8(token).ok()?.parse::<f64>().ok()
}

/// A token shortened for an error message.
pub(crate) fn show(token: &[u8]) -> String {
    let s = String::from_utf8_lossy(token);
    if s.chars().count() > 40 {
        format!("{}...", s.chars().take(40).collect::<String>())
    } else {
        s.into_owned()
    }
}

/// One text row: the values separated by spaces, in shortest round-trip form (Rust's
/// `Display` for `f64` reads back as the same value), and a newline.
pub(crate) fn push_row<'a>(out: &mut Vec<u8>, values: impl Iterator<Item = &'a f64>) {
    use std::io::Write;
    for (j, x) in values.enumerate() {
        if j > 0 {
            out.push(b' ');
        }
        let _ = write!(out, "{x}");
    }
    out.push(b'\n');
}
