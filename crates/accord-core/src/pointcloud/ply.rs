//! PLY (Greg Turk, "The PLY Polygon File Format", 1994): ascii and binary bodies, any scalar
//! type for the vertex coordinates, other elements and list properties skipped.

use super::PointCloudError;
use super::{
    header_lines, lines_from, parse_f64, push_row, show, Location, PlyEncoding, PointCloud, Sink,
};

/// A PLY scalar type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(name: &str) -> Option<Scalar> {
        Some(match name {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }

    fn is_integer(self) -> bool {
        !matches!(self, Scalar::F32 | Scalar::F64)
    }

    /// The value at the start of `b` (which holds at least `size()` bytes).
    fn decode(self, b: &[u8], big: bool) -> f64 {
        macro_rules! get {
            ($t:ty, $n:expr) => {{
                let a: [u8; $n] = b[..$n].try_into().unwrap();
                (if big {
                    <$t>::from_be_bytes(a)
                } else {
                    <$t>::from_le_bytes(a)
                }) as f64
            }};
        }
        match self {
            Scalar::I8 => b[0] as i8 as f64,
            Scalar::U8 => b[0] as f64,
            Scalar::I16 => get!(i16, 2),
            Scalar::U16 => get!(u16, 2),
            Scalar::I32 => get!(i32, 4),
            Scalar::U32 => get!(u32, 4),
            Scalar::F32 => get!(f32, 4),
            Scalar::F64 => get!(f64, 8),
        }
    }
}

#[derive(Debug)]
enum Property {
    Scalar(Scalar),
    /// `property list <count type> <item type> name`.
    List(Scalar, Scalar),
}

#[derive(Debug)]
struct Element {
    name: String,
    count: usize,
    line: usize,
    properties: Vec<(String, Property)>,
}

impl Element {
    /// Bytes per instance if every property is a scalar.
    fn fixed_size(&self) -> Option<usize> {
        self.properties
            .iter()
            .map(|(_, p)| match p {
                Property::Scalar(s) => Some(s.size()),
                Property::List(..) => None,
            })
            .sum()
    }

    fn index(&self, name: &str) -> Option<usize> {
        self.properties.iter().position(|(n, _)| n == name)
    }
}

struct Header {
    encoding: PlyEncoding,
    elements: Vec<Element>,
    /// Byte offset of the body.
    body: usize,
    /// Line number of the first body line.
    body_line: usize,
}

fn parse_header(bytes: &[u8], sink: &Sink<'_>) -> Result<Header, PointCloudError> {
    let bad = |line: usize, problem: String| sink.malformed(Location::Line(line), problem);
    let mut encoding = None;
    let mut elements: Vec<Element> = Vec::new();
    for (line, raw, offset) in header_lines(bytes) {
        // Lossy: comments written in Latin-1 must not fail the read; keywords are ASCII.
        let text = String::from_utf8_lossy(raw);
        let text = text.as_ref();
        let words: Vec<&str> = text.split_whitespace().collect();
        if line == 1 {
            if text.trim_end() != "ply" {
                return Err(bad(
                    line,
                    format!(
                        "not a PLY file: the first line is {:?}, expected \"ply\"",
                        show(raw)
                    ),
                ));
            }
            continue;
        }
        match words.first().copied() {
            None | Some("comment") | Some("obj_info") => {}
            Some("format") => {
                if encoding.is_some() {
                    return Err(bad(line, "a second format line".into()));
                }
                encoding = Some(match words.get(1).copied() {
                    Some("ascii") => PlyEncoding::Ascii,
                    Some("binary_little_endian") => PlyEncoding::BinaryLittleEndian,
                    Some("binary_big_endian") => PlyEncoding::BinaryBigEndian,
                    other => {
                        return Err(bad(line, format!("unknown PLY format {:?} (expected ascii, binary_little_endian or binary_big_endian)", other.unwrap_or(""))));
                    }
                });
                // Only version 1.0 exists; another number is a format accord cannot know.
                match &words[2..] {
                    ["1.0"] => {}
                    [version] => {
                        return Err(bad(
                            line,
                            format!("unsupported PLY version {version:?} (expected 1.0)"),
                        ))
                    }
                    _ => return Err(bad(line, "expected \"format <encoding> 1.0\"".into())),
                }
            }
            Some("element") => {
                let (Some(name), Some(count), None) = (words.get(1), words.get(2), words.get(3))
                else {
                    return Err(bad(line, "expected \"element <name> <count>\"".into()));
                };
                let count = count.parse::<usize>().map_err(|_| {
                    bad(
                        line,
                        format!("element count {count:?} is not a non-negative integer"),
                    )
                })?;
                if let Some(e) = elements.iter().find(|e| e.name == *name) {
                    return Err(bad(
                        line,
                        format!(
                            "a second element {name:?} (the first is on line {})",
                            e.line
                        ),
                    ));
                }
                elements.push(Element {
                    name: name.to_string(),
                    count,
                    line,
                    properties: vec![],
                });
            }
            Some("property") => {
                let Some(element) = elements.last_mut() else {
                    return Err(bad(line, "property before any element".into()));
                };
                let scalar = |name: &str| {
                    Scalar::parse(name)
                        .ok_or_else(|| bad(line, format!("unknown property type {name:?}")))
                };
                let (name, property) = match words.as_slice() {
                    ["property", "list", count, item, name] => {
                        let count = scalar(count)?;
                        if !count.is_integer() {
                            return Err(bad(
                                line,
                                "a list count type must be an integer type".into(),
                            ));
                        }
                        (name, Property::List(count, scalar(item)?))
                    }
                    ["property", ty, name] if *ty != "list" => {
                        (name, Property::Scalar(scalar(ty)?))
                    }
                    _ => {
                        return Err(bad(line, "expected \"property <type> <name>\" or \"property list <count type> <item type> <name>\"".into()));
                    }
                };
                if element.index(name).is_some() {
                    return Err(bad(
                        line,
                        format!(
                            "property {name:?} appears twice in element {:?}",
                            element.name
                        ),
                    ));
                }
                element.properties.push((name.to_string(), property));
            }
            Some("end_header") => {
                let encoding =
                    encoding.ok_or_else(|| bad(line, "no format line before end_header".into()))?;
                return Ok(Header {
                    encoding,
                    elements,
                    body: offset.min(bytes.len()),
                    body_line: line + 1,
                });
            }
            Some(other) => return Err(bad(line, format!("unknown header keyword {other:?}"))),
        }
    }
    Err(sink.malformed(Location::Line(1), "the header has no end_header line"))
}

/// Which properties of the vertex element hold x, y, z and (optionally) nx, ny, nz.
struct VertexLayout {
    xyz: [usize; 3],
    normal: Option<[usize; 3]>,
}

fn vertex_layout(element: &Element, sink: &Sink<'_>) -> Result<VertexLayout, PointCloudError> {
    let at = Location::Line(element.line);
    let find = |names: [&str; 3]| names.map(|n| element.index(n));
    let scalar_only = |idx: [usize; 3]| -> Result<[usize; 3], PointCloudError> {
        for i in idx {
            if let (name, Property::List(..)) = &element.properties[i] {
                return Err(sink.malformed(
                    at,
                    format!("vertex property {name} is a list, expected a scalar"),
                ));
            }
        }
        Ok(idx)
    };
    let xyz = match find(["x", "y", "z"]) {
        [Some(x), Some(y), Some(z)] => scalar_only([x, y, z])?,
        _ => return Err(sink.malformed(at, "the vertex element lacks x, y or z")),
    };
    let normal = match find(["nx", "ny", "nz"]) {
        [Some(x), Some(y), Some(z)] => Some(scalar_only([x, y, z])?),
        [None, None, None] => None,
        _ => {
            return Err(sink.malformed(at, "the vertex element has some but not all of nx, ny, nz"))
        }
    };
    Ok(VertexLayout { xyz, normal })
}

/// Reads a PLY file into `sink`; returns its encoding.
pub(crate) fn read(bytes: &[u8], sink: &mut Sink<'_>) -> Result<PlyEncoding, PointCloudError> {
    let header = parse_header(bytes, sink)?;
    let Some(vi) = header.elements.iter().position(|e| e.name == "vertex") else {
        return Err(sink.malformed(
            Location::Line(header.body_line - 1),
            "no vertex element in the header",
        ));
    };
    let layout = vertex_layout(&header.elements[vi], sink)?;
    let vertex = &header.elements[vi];
    // Every property of a vertex takes a token (ascii: a byte and a separator at least) or
    // its bytes (binary), so the body bounds how many vertices can be there.
    let body = bytes.len() - header.body;
    let min_bytes: usize = vertex
        .properties
        .iter()
        .map(|(_, p)| match (header.encoding, p) {
            (PlyEncoding::Ascii, _) => 2,
            (_, Property::Scalar(s)) => s.size(),
            (_, Property::List(count, _)) => count.size(),
        })
        .sum();
    sink.start(
        vertex.count,
        body / min_bytes.max(1),
        layout.normal.is_some(),
    )?;
    match header.encoding {
        PlyEncoding::Ascii => read_ascii(bytes, &header, vi, &layout, sink)?,
        e => read_binary(
            bytes,
            &header,
            vi,
            &layout,
            e == PlyEncoding::BinaryBigEndian,
            sink,
        )?,
    }
    Ok(header.encoding)
}

fn pick(values: &[f64], idx: [usize; 3]) -> [f64; 3] {
    idx.map(|i| values[i])
}

/// Skips the lines of `elements` (one line per instance), keeping `last_line` current.
fn skip_lines<'a>(
    lines: &mut impl Iterator<Item = (usize, &'a [u8])>,
    elements: &[Element],
    last_line: &mut usize,
    sink: &Sink<'_>,
) -> Result<(), PointCloudError> {
    for element in elements {
        for k in 0..element.count {
            match lines.next() {
                Some((line, _)) => *last_line = line,
                None => {
                    return Err(sink.malformed(
                        Location::Line(*last_line + 1),
                        format!(
                            "file ends after {k} of the {} {} lines",
                            element.count, element.name
                        ),
                    ))
                }
            }
        }
    }
    Ok(())
}

fn read_ascii(
    bytes: &[u8],
    header: &Header,
    vi: usize,
    layout: &VertexLayout,
    sink: &mut Sink<'_>,
) -> Result<(), PointCloudError> {
    // One instance per line (every PLY writer does this); blank lines are skipped.
    let mut lines = lines_from(bytes, header.body, header.body_line)
        .filter(|(_, l)| l.iter().any(|b| !b.is_ascii_whitespace()));
    let mut last_line = header.body_line;
    skip_lines(&mut lines, &header.elements[..vi], &mut last_line, sink)?;
    let vertex = &header.elements[vi];
    let mut values = vec![0.0; vertex.properties.len()];
    for k in 0..vertex.count {
        let Some((line, text)) = lines.next() else {
            return Err(sink.malformed(
                Location::Line(last_line + 1),
                format!(
                    "file ends after {k} of the {} vertices declared in the header",
                    vertex.count
                ),
            ));
        };
        last_line = line;
        let at = Location::Line(line);
        let mut tokens = text
            .split(|b| b.is_ascii_whitespace())
            .filter(|t| !t.is_empty());
        let mut next = |what: &str| -> Result<f64, PointCloudError> {
            let token = tokens.next().ok_or_else(|| {
                sink.malformed(at, format!("vertex line ends before property {what}"))
            })?;
            parse_f64(token).ok_or_else(|| {
                sink.malformed(
                    at,
                    format!(
                        "property {what}: expected a number, found {:?}",
                        show(token)
                    ),
                )
            })
        };
        for (i, (name, property)) in vertex.properties.iter().enumerate() {
            match property {
                Property::Scalar(_) => values[i] = next(name)?,
                Property::List(..) => {
                    let n = next(name)?;
                    if n < 0.0 || n.fract() != 0.0 {
                        return Err(sink.malformed(at, format!("list {name}: bad count {n}")));
                    }
                    for _ in 0..n as usize {
                        next(name)?;
                    }
                }
            }
        }
        if let Some(extra) = tokens.next() {
            return Err(sink.malformed(
                at,
                format!(
                    "extra value {:?} after the {} vertex properties",
                    show(extra),
                    vertex.properties.len()
                ),
            ));
        }
        sink.push(
            pick(&values, layout.xyz),
            layout.normal.map(|n| pick(&values, n)),
            at,
        )?;
    }
    skip_lines(&mut lines, &header.elements[vi + 1..], &mut last_line, sink)?;
    if let Some((line, _)) = lines.next() {
        return Err(sink.malformed(
            Location::Line(line),
            format!("more data than the header declares (its elements end on line {last_line})"),
        ));
    }
    Ok(())
}

fn read_binary(
    bytes: &[u8],
    header: &Header,
    vi: usize,
    layout: &VertexLayout,
    big: bool,
    sink: &mut Sink<'_>,
) -> Result<(), PointCloudError> {
    let mut pos = header.body;
    let truncated = |sink: &Sink<'_>, pos: usize, what: String| {
        sink.malformed(
            Location::Byte(pos as u64),
            format!(
                "file truncated: {what} ends past the end of the file ({} bytes)",
                bytes.len()
            ),
        )
    };
    // Skips one instance of `element` starting at `pos`; returns the position after it.
    let skip = |sink: &Sink<'_>,
                element: &Element,
                mut pos: usize,
                k: usize|
     -> Result<usize, PointCloudError> {
        for (name, property) in &element.properties {
            let size = match property {
                Property::Scalar(s) => s.size(),
                Property::List(count, item) => {
                    if pos + count.size() > bytes.len() {
                        return Err(truncated(sink, pos, format!("{} {k}", element.name)));
                    }
                    let n = count.decode(&bytes[pos..], big);
                    if n < 0.0 {
                        return Err(sink.malformed(
                            Location::Byte(pos as u64),
                            format!(
                                "list {name} of {} {k} has a negative count {n}",
                                element.name
                            ),
                        ));
                    }
                    pos += count.size();
                    n as usize * item.size()
                }
            };
            pos += size;
        }
        if pos > bytes.len() {
            return Err(truncated(sink, pos, format!("{} {k}", element.name)));
        }
        Ok(pos)
    };
    // Skips whole elements starting at `pos`; returns the position after them.
    let skip_elements = |sink: &Sink<'_>, elements: &[Element], mut pos: usize| {
        for element in elements {
            match element.fixed_size() {
                Some(size) => {
                    let end = element
                        .count
                        .checked_mul(size)
                        .and_then(|n| n.checked_add(pos));
                    match end {
                        Some(end) if end <= bytes.len() => pos = end,
                        _ => {
                            return Err(truncated(
                                sink,
                                pos,
                                format!("the {} {} elements", element.count, element.name),
                            ))
                        }
                    }
                }
                None => {
                    for k in 0..element.count {
                        pos = skip(sink, element, pos, k)?;
                    }
                }
            }
        }
        Ok(pos)
    };
    pos = skip_elements(sink, &header.elements[..vi], pos)?;
    let vertex = &header.elements[vi];
    // Byte offsets of the wanted properties within a vertex (when it has no lists).
    let fixed = vertex.fixed_size();
    let mut offsets = Vec::with_capacity(vertex.properties.len());
    let mut o = 0;
    for (_, property) in &vertex.properties {
        offsets.push(o);
        if let Property::Scalar(s) = property {
            o += s.size();
        }
    }
    let scalar = |i: usize| match vertex.properties[i].1 {
        Property::Scalar(s) => s,
        Property::List(..) => unreachable!("vertex_layout checked scalars"),
    };
    let xyz_types = layout.xyz.map(scalar);
    let normal_types = layout.normal.map(|n| n.map(scalar));
    if let Some(size) = fixed {
        let end = vertex
            .count
            .checked_mul(size)
            .and_then(|n| n.checked_add(pos));
        if end.is_none_or(|end| end > bytes.len()) {
            let whole = (bytes.len().saturating_sub(pos)) / size.max(1);
            return Err(truncated(
                sink,
                pos + whole * size,
                format!("vertex {whole} of {}", vertex.count),
            ));
        }
    }
    let mut start_of = vec![0usize; vertex.properties.len()];
    for k in 0..vertex.count {
        let record = pos;
        match fixed {
            Some(size) => {
                for (s, o) in start_of.iter_mut().zip(&offsets) {
                    *s = record + o;
                }
                pos += size;
            }
            None => {
                // Walk the properties to find where each one starts.
                let mut p = record;
                for (i, (_, property)) in vertex.properties.iter().enumerate() {
                    start_of[i] = p;
                    p = match property {
                        Property::Scalar(s) => p + s.size(),
                        Property::List(count, item) => {
                            if p + count.size() > bytes.len() {
                                return Err(truncated(sink, p, format!("vertex {k}")));
                            }
                            let n = count.decode(&bytes[p..], big);
                            if n < 0.0 {
                                return Err(sink.malformed(
                                    Location::Byte(p as u64),
                                    format!("list of vertex {k} has a negative count {n}"),
                                ));
                            }
                            p + count.size() + n as usize * item.size()
                        }
                    };
                }
                if p > bytes.len() {
                    return Err(truncated(sink, record, format!("vertex {k}")));
                }
                pos = p;
            }
        }
        let get = |idx: [usize; 3], types: [Scalar; 3]| {
            [0, 1, 2].map(|c| types[c].decode(&bytes[start_of[idx[c]]..], big))
        };
        let p = get(layout.xyz, xyz_types);
        let n = layout.normal.zip(normal_types).map(|(i, t)| get(i, t));
        sink.push(p, n, Location::Byte(record as u64))?;
    }
    let end = skip_elements(sink, &header.elements[vi + 1..], pos)?;
    if end < bytes.len() {
        return Err(sink.malformed(
            Location::Byte(end as u64),
            format!(
                "{} bytes after the last element the header declares",
                bytes.len() - end
            ),
        ));
    }
    Ok(())
}

/// A PLY file of `cloud` (`double` x y z [nx ny nz]).
pub(crate) fn write(cloud: &PointCloud, encoding: PlyEncoding) -> Vec<u8> {
    let format = match encoding {
        PlyEncoding::Ascii => "ascii",
        PlyEncoding::BinaryLittleEndian => "binary_little_endian",
        PlyEncoding::BinaryBigEndian => "binary_big_endian",
    };
    let mut header = format!(
        "ply\nformat {format} 1.0\ncomment written by accord\nelement vertex {}\nproperty double x\nproperty double y\nproperty double z\n",
        cloud.len()
    );
    if cloud.normals.is_some() {
        header.push_str("property double nx\nproperty double ny\nproperty double nz\n");
    }
    header.push_str("end_header\n");
    let mut out = header.into_bytes();
    let row_values = if cloud.normals.is_some() { 6 } else { 3 };
    out.reserve(
        cloud.len()
            * row_values
            * if encoding == PlyEncoding::Ascii {
                20
            } else {
                8
            },
    );
    for (i, p) in cloud.points.iter().enumerate() {
        let n = cloud.normals.as_ref().map(|n| n[i]);
        let values = p.iter().chain(n.iter().flatten());
        match encoding {
            PlyEncoding::Ascii => push_row(&mut out, values),
            PlyEncoding::BinaryLittleEndian => {
                values.for_each(|x| out.extend_from_slice(&x.to_le_bytes()))
            }
            PlyEncoding::BinaryBigEndian => {
                values.for_each(|x| out.extend_from_slice(&x.to_be_bytes()))
            }
        }
    }
    out
}
