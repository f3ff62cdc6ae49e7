//! PCD v0.7 (Point Cloud Library file format): `DATA ascii` and `DATA binary`; fields
//! `x y z` and optionally `normal_x normal_y normal_z`, of any `SIZE`/`TYPE`, with `COUNT`.
//! `binary_compressed` (LZF) is reported as unsupported.

use super::PointCloudError;
use super::{
    header_lines, lines_from, parse_f64, push_row, show, Location, PcdEncoding, PointCloud, Sink,
};

#[derive(Clone, Copy, Debug)]
struct Field {
    size: usize,
    kind: u8, // b'F', b'I' or b'U'
    count: usize,
}

impl Field {
    fn decode(self, b: &[u8]) -> f64 {
        macro_rules! get {
            ($t:ty, $n:expr) => {
                <$t>::from_le_bytes(b[..$n].try_into().unwrap()) as f64
            };
        }
        match (self.kind, self.size) {
            (b'F', 4) => get!(f32, 4),
            (b'F', 8) => get!(f64, 8),
            (b'I', 1) => b[0] as i8 as f64,
            (b'I', 2) => get!(i16, 2),
            (b'I', 4) => get!(i32, 4),
            (b'I', 8) => get!(i64, 8),
            (b'U', 1) => b[0] as f64,
            (b'U', 2) => get!(u16, 2),
            (b'U', 4) => get!(u32, 4),
            (b'U', 8) => get!(u64, 8),
            _ => unreachable!("checked when the header was read"),
        }
    }
}

/// Reads a PCD file into `sink`; returns its encoding.
pub(crate) fn read(bytes: &[u8], sink: &mut Sink<'_>) -> Result<PcdEncoding, PointCloudError> {
    let mut names: Option<(usize, Vec<String>)> = None;
    let mut sizes: Option<(usize, Vec<usize>)> = None;
    let mut types: Option<(usize, Vec<u8>)> = None;
    let mut counts: Option<(usize, Vec<usize>)> = None;
    let (mut width, mut height, mut points) = (None, None, None);
    let mut data = None;
    // The line of each keyword seen: a keyword given twice is an error, not a silent override.
    let mut seen: Vec<(String, usize)> = Vec::new();
    for (line, raw, next) in header_lines(bytes) {
        let at = Location::Line(line);
        // Lossy: comments written in Latin-1 must not fail the read; keywords are ASCII.
        let text = String::from_utf8_lossy(raw);
        let text = text.split('#').next().unwrap_or("");
        let words: Vec<&str> = text.split_whitespace().collect();
        let Some((&key, rest)) = words.split_first() else {
            continue;
        };
        let ints = |what: &str| -> Result<Vec<usize>, PointCloudError> {
            rest.iter()
                .map(|w| {
                    w.parse::<usize>().map_err(|_| {
                        sink.malformed(at, format!("{what}: {w:?} is not a non-negative integer"))
                    })
                })
                .collect()
        };
        let upper = key.to_ascii_uppercase();
        if let Some((_, first)) = seen.iter().find(|(k, _)| *k == upper) {
            return Err(sink.malformed(
                at,
                format!("second {upper} line (the first is on line {first})"),
            ));
        }
        seen.push((upper.clone(), line));
        match upper.as_str() {
            "VERSION" | "VIEWPOINT" => {}
            "FIELDS" => names = Some((line, rest.iter().map(|s| s.to_string()).collect())),
            "SIZE" => sizes = Some((line, ints("SIZE")?)),
            "TYPE" => {
                let mut t = Vec::new();
                for w in rest {
                    match w.as_bytes() {
                        [k @ (b'F' | b'I' | b'U')] => t.push(*k),
                        _ => return Err(sink.malformed(at, format!("TYPE {w:?} is not F, I or U"))),
                    }
                }
                types = Some((line, t));
            }
            "COUNT" => counts = Some((line, ints("COUNT")?)),
            "WIDTH" | "HEIGHT" | "POINTS" => {
                let v = ints(key)?;
                if v.len() != 1 {
                    return Err(sink.malformed(at, format!("{key} takes one value")));
                }
                match key.to_ascii_uppercase().as_str() {
                    "WIDTH" => width = Some(v[0]),
                    "HEIGHT" => height = Some(v[0]),
                    _ => points = Some(v[0]),
                }
            }
            "DATA" => {
                let encoding =
                    match rest.first().copied() {
                        Some("ascii") => PcdEncoding::Ascii,
                        Some("binary") => PcdEncoding::Binary,
                        Some("binary_compressed") => return Err(sink.unsupported(
                            at,
                            "PCD DATA binary_compressed (LZF); convert the file to binary or ascii",
                        )),
                        other => {
                            return Err(sink.malformed(
                                at,
                                format!(
                                    "unknown DATA {:?} (expected ascii or binary)",
                                    other.unwrap_or("")
                                ),
                            ))
                        }
                    };
                data = Some((line, encoding, next));
                break;
            }
            other => return Err(sink.malformed(at, format!("unknown header keyword {other:?}"))),
        }
    }
    let Some((data_line, encoding, offset)) = data else {
        return Err(sink.malformed(
            Location::Line(1),
            "not a PCD file: no DATA line in the header",
        ));
    };
    let at = Location::Line(data_line);
    let (names_line, names) =
        names.ok_or_else(|| sink.malformed(at, "no FIELDS line before DATA"))?;
    let n_fields = names.len();
    for (i, name) in names.iter().enumerate() {
        if names[..i].contains(name) {
            return Err(sink.malformed(
                Location::Line(names_line),
                format!("field {name} appears twice in FIELDS"),
            ));
        }
    }
    let check_len = |what: &str, line: usize, len: usize| {
        if len != n_fields {
            Err(sink.malformed(
                Location::Line(line),
                format!("{what} has {len} values but FIELDS has {n_fields}"),
            ))
        } else {
            Ok(())
        }
    };
    let (sizes_line, sizes) =
        sizes.ok_or_else(|| sink.malformed(at, "no SIZE line before DATA"))?;
    check_len("SIZE", sizes_line, sizes.len())?;
    let (types_line, types) =
        types.ok_or_else(|| sink.malformed(at, "no TYPE line before DATA"))?;
    check_len("TYPE", types_line, types.len())?;
    let (counts_line, counts) = match counts {
        Some((line, c)) => {
            check_len("COUNT", line, c.len())?;
            (line, c)
        }
        None => (data_line, vec![1; n_fields]),
    };
    let mut fields = Vec::with_capacity(n_fields);
    for i in 0..n_fields {
        if counts[i] == 0 {
            return Err(sink.malformed(
                Location::Line(counts_line),
                format!(
                    "field {}: COUNT 0 (every field has at least one value)",
                    names[i]
                ),
            ));
        }
        let ok = matches!(
            (types[i], sizes[i]),
            (b'F', 4 | 8) | (b'I' | b'U', 1 | 2 | 4 | 8)
        );
        if !ok {
            return Err(sink.malformed(
                Location::Line(types_line),
                format!(
                    "field {}: TYPE {} with SIZE {} is not a valid combination",
                    names[i], types[i] as char, sizes[i]
                ),
            ));
        }
        fields.push(Field {
            size: sizes[i],
            kind: types[i],
            count: counts[i],
        });
    }
    let find = |name: &str| names.iter().position(|n| n == name);
    let xyz = match [find("x"), find("y"), find("z")] {
        [Some(x), Some(y), Some(z)] => [x, y, z],
        _ => return Err(sink.malformed(Location::Line(names_line), "FIELDS lacks x, y or z")),
    };
    let normal = match [find("normal_x"), find("normal_y"), find("normal_z")] {
        [Some(x), Some(y), Some(z)] => Some([x, y, z]),
        [None, None, None] => None,
        _ => {
            return Err(sink.malformed(
                Location::Line(names_line),
                "FIELDS has some but not all of normal_x, normal_y, normal_z",
            ))
        }
    };
    let n = match (points, width, height) {
        (Some(p), Some(w), Some(h)) if w.checked_mul(h) != Some(p) => {
            return Err(sink.malformed(
                at,
                format!("POINTS {p} differs from WIDTH x HEIGHT = {w} x {h}"),
            ))
        }
        (Some(p), _, _) => p,
        (None, Some(w), h) => w
            .checked_mul(h.unwrap_or(1))
            .ok_or_else(|| sink.malformed(at, "WIDTH x HEIGHT overflows"))?,
        (None, None, _) => return Err(sink.malformed(at, "neither POINTS nor WIDTH in the header")),
    };
    // Value index of the first element of each field within a point.
    let mut first_value = Vec::with_capacity(n_fields);
    let mut byte_offset = Vec::with_capacity(n_fields);
    let (mut values, mut bytes_per_point) = (0usize, 0usize);
    let too_wide = || {
        sink.malformed(
            Location::Line(counts_line),
            "COUNT x SIZE overflows: a point would be larger than any file",
        )
    };
    for f in &fields {
        first_value.push(values);
        byte_offset.push(bytes_per_point);
        values = values.checked_add(f.count).ok_or_else(too_wide)?;
        bytes_per_point = f
            .size
            .checked_mul(f.count)
            .and_then(|b| b.checked_add(bytes_per_point))
            .ok_or_else(too_wide)?;
    }
    let body = bytes.len() - offset.min(bytes.len());
    // Sizes the file itself bounds: an ascii point is `values` numbers, each a byte and a
    // separator at least; a binary point is `bytes_per_point` bytes.
    let data_bound = match encoding {
        PcdEncoding::Ascii => {
            if n > 0 && values > body / 2 + 1 {
                return Err(sink.malformed(
                    Location::Line(counts_line),
                    format!(
                        "a point has {values} values (COUNT), more than the {body} bytes of data can hold"
                    ),
                ));
            }
            body / (2 * values).max(1)
        }
        PcdEncoding::Binary => n,
    };
    if encoding == PcdEncoding::Binary {
        let need = n
            .checked_mul(bytes_per_point)
            .and_then(|b| b.checked_add(offset));
        if need.is_none_or(|need| need > bytes.len()) {
            let whole = body / bytes_per_point.max(1);
            return Err(sink.malformed(
                Location::Byte((offset + whole * bytes_per_point) as u64),
                format!(
                    "file truncated: point {whole} of {n} ends past the end of the file ({} bytes)",
                    bytes.len()
                ),
            ));
        }
    }
    sink.start(n, data_bound, normal.is_some())?;
    match encoding {
        PcdEncoding::Ascii => {
            let mut lines = lines_from(bytes, offset, data_line + 1)
                .filter(|(_, l)| l.iter().any(|b| !b.is_ascii_whitespace()));
            let mut row = vec![0.0; if n > 0 { values } else { 0 }];
            let mut last = data_line;
            for k in 0..n {
                let Some((line, text)) = lines.next() else {
                    return Err(sink.malformed(
                        Location::Line(last + 1),
                        format!("file ends after {k} of the {n} points declared in the header"),
                    ));
                };
                last = line;
                let at = Location::Line(line);
                let mut count = 0;
                for token in text
                    .split(|b| b.is_ascii_whitespace())
                    .filter(|t| !t.is_empty())
                {
                    if count == values {
                        return Err(sink.malformed(
                            at,
                            format!("more than the {values} values per point of the header"),
                        ));
                    }
                    row[count] = parse_f64(token).ok_or_else(|| {
                        sink.malformed(at, format!("expected a number, found {:?}", show(token)))
                    })?;
                    count += 1;
                }
                if count < values {
                    return Err(sink.malformed(
                        at,
                        format!("expected {values} values per point, found {count}"),
                    ));
                }
                let get = |idx: [usize; 3]| idx.map(|i| row[first_value[i]]);
                sink.push(get(xyz), normal.map(get), at)?;
            }
            if let Some((line, _)) = lines.next() {
                return Err(sink.malformed(
                    Location::Line(line),
                    format!(
                        "more points than the {n} declared in the header (POINTS, WIDTH x HEIGHT)"
                    ),
                ));
            }
        }
        PcdEncoding::Binary => {
            for k in 0..n {
                let record = offset + k * bytes_per_point;
                let get = |idx: [usize; 3]| {
                    idx.map(|i| fields[i].decode(&bytes[record + byte_offset[i]..]))
                };
                sink.push(get(xyz), normal.map(get), Location::Byte(record as u64))?;
            }
            let end = offset + n * bytes_per_point;
            if end < bytes.len() {
                return Err(sink.malformed(
                    Location::Byte(end as u64),
                    format!(
                        "{} bytes after the {n} points declared in the header (POINTS, WIDTH x HEIGHT)",
                        bytes.len() - end
                    ),
                ));
            }
        }
    }
    Ok(encoding)
}

/// A PCD v0.7 file of `cloud` (`F 8` fields).
pub(crate) fn write(cloud: &PointCloud, encoding: PcdEncoding) -> Vec<u8> {
    let with_normals = cloud.normals.is_some();
    let (fields, k) = if with_normals {
        ("x y z normal_x normal_y normal_z", 6)
    } else {
        ("x y z", 3)
    };
    let ones = vec!["1"; k].join(" ");
    let eights = vec!["8"; k].join(" ");
    let fs = vec!["F"; k].join(" ");
    let n = cloud.len();
    let data = match encoding {
        PcdEncoding::Ascii => "ascii",
        PcdEncoding::Binary => "binary",
    };
    let header = format!(
        "# .PCD v0.7 - Point Cloud Data file format (written by accord)\nVERSION 0.7\nFIELDS {fields}\nSIZE {eights}\nTYPE {fs}\nCOUNT {ones}\nWIDTH {n}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {n}\nDATA {data}\n"
    );
    let mut out = header.into_bytes();
    for (i, p) in cloud.points.iter().enumerate() {
        let normal = cloud.normals.as_ref().map(|v| v[i]);
        let values = p.iter().chain(normal.iter().flatten());
        match encoding {
            PcdEncoding::Ascii => push_row(&mut out, values),
            PcdEncoding::Binary => values.for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
        }
    }
    out
}
