//! NumPy `.npy` arrays (format versions 1.0, 2.0, 3.0, as specified in `numpy.lib.format`)
//! of shape `(N, 3)` and dtype float32 or float64, either byte order, C or Fortran order.

use super::{Location, PointCloud, PointCloudError, Sink};

const MAGIC: &[u8] = b"\x93NUMPY";

/// The value of `key` in the header dict text (`'descr': '<f8', ...`), unparsed.
fn dict_value<'a>(header: &'a str, key: &str) -> Option<&'a str> {
    let start = header.find(&format!("'{key}'"))? + key.len() + 2;
    let rest = header[start..].trim_start().strip_prefix(':')?.trim_start();
    let end = if rest.starts_with('(') {
        rest.find(')')? + 1
    } else {
        rest.find([',', '}']).unwrap_or(rest.len())
    };
    Some(rest[..end].trim())
}

/// Reads an `.npy` file into `sink`.
pub(crate) fn read(bytes: &[u8], sink: &mut Sink<'_>) -> Result<(), PointCloudError> {
    let at0 = Location::Byte(0);
    if !bytes.starts_with(MAGIC) || bytes.len() < 10 {
        return Err(sink.malformed(at0, "not a .npy file (no \\x93NUMPY magic)"));
    }
    let (header_len, header_start) = match bytes[6] {
        1 => (u16::from_le_bytes([bytes[8], bytes[9]]) as usize, 10),
        2 | 3 if bytes.len() >= 12 => (
            u32::from_le_bytes(bytes[8..12].try_into().unwrap()) as usize,
            12,
        ),
        v => return Err(sink.unsupported(Location::Byte(6), format!(".npy format version {v}"))),
    };
    let data_start = header_start + header_len;
    if data_start > bytes.len() {
        return Err(sink.malformed(
            Location::Byte(header_start as u64),
            "file truncated inside the .npy header",
        ));
    }
    let at = Location::Byte(header_start as u64);
    let header = std::str::from_utf8(&bytes[header_start..data_start])
        .map_err(|_| sink.malformed(at, "the .npy header is not text"))?;
    let descr = dict_value(header, "descr")
        .ok_or_else(|| sink.malformed(at, "the .npy header has no 'descr'"))?;
    let descr = descr.trim_matches(|c| c == '\'' || c == '"');
    let (big, size) = match descr {
        "<f8" | "=f8" => (false, 8),
        ">f8" => (true, 8),
        "<f4" | "=f4" => (false, 4),
        ">f4" => (true, 4),
        other => {
            return Err(sink.unsupported(
                at,
                format!(".npy dtype {other:?} (expected float32 or float64)"),
            ))
        }
    };
    let fortran = match dict_value(header, "fortran_order") {
        Some("True") => true,
        Some("False") => false,
        _ => return Err(sink.malformed(at, "the .npy header has no valid 'fortran_order'")),
    };
    let shape = dict_value(header, "shape")
        .ok_or_else(|| sink.malformed(at, "the .npy header has no 'shape'"))?;
    let dims: Vec<&str> = shape
        .trim_matches(|c| c == '(' || c == ')')
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .collect();
    let n = match dims.as_slice() {
        [n, "3"] => n
            .parse::<usize>()
            .map_err(|_| sink.malformed(at, format!("bad .npy shape {shape}")))?,
        _ => {
            return Err(sink.malformed(at, format!("the array has shape {shape}, expected (N, 3)")))
        }
    };
    let need = n
        .checked_mul(3 * size)
        .and_then(|b| b.checked_add(data_start));
    let need = match need {
        Some(need) if need <= bytes.len() => need,
        _ => return Err(sink.malformed(Location::Byte(bytes.len() as u64), format!("file truncated: shape {shape} needs {} data bytes after the header at byte {data_start}, the file has {}", n.saturating_mul(3 * size), bytes.len() - data_start))),
    };
    if need < bytes.len() {
        return Err(sink.malformed(
            Location::Byte(need as u64),
            format!(
                "{} extra bytes after the data of shape {shape} (which ends at byte {need})",
                bytes.len() - need
            ),
        ));
    }
    let value = |i: usize| -> f64 {
        let b = &bytes[data_start + i * size..];
        match (size, big) {
            (8, false) => f64::from_le_bytes(b[..8].try_into().unwrap()),
            (8, true) => f64::from_be_bytes(b[..8].try_into().unwrap()),
            (_, false) => f32::from_le_bytes(b[..4].try_into().unwrap()) as f64,
            (_, true) => f32::from_be_bytes(b[..4].try_into().unwrap()) as f64,
        }
    };
    sink.start(n, n, false)?;
    for k in 0..n {
        // Element (k, c) is at k*3 + c in C order, c*n + k in Fortran order.
        let idx = |c: usize| if fortran { c * n + k } else { k * 3 + c };
        let p = [value(idx(0)), value(idx(1)), value(idx(2))];
        sink.push(p, None, Location::Byte((data_start + idx(0) * size) as u64))?;
    }
    Ok(())
}

/// A version 1.0 `.npy` of the positions, `<f8`, C order.
pub(crate) fn write(cloud: &PointCloud) -> Vec<u8> {
    let mut header = format!(
        "{{'descr': '<f8', 'fortran_order': False, 'shape': ({}, 3), }}",
        cloud.len()
    );
    // Pad with spaces so that the data starts at a multiple of 64, ending with '\n'.
    let total = MAGIC.len() + 4 + header.len() + 1;
    header.push_str(&" ".repeat((64 - total % 64) % 64));
    header.push('\n');
    let mut out = Vec::with_capacity(10 + header.len() + cloud.len() * 24);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&[1, 0]);
    out.extend_from_slice(&(header.len() as u16).to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    for p in &cloud.points {
        for x in p {
            out.extend_from_slice(&x.to_le_bytes());
        }
    }
    out
}
