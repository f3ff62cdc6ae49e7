//! XYZ text clouds: one point per line, values separated by whitespace and/or commas, `#`
//! starting a comment; `x y z` in the first three columns (further columns, such as colour or
//! intensity, are ignored), or `x y z nx ny nz` for XYZN.

use super::{lines_from, parse_f64, push_row, show, Location, PointCloud, PointCloudError, Sink};

/// Reads an XYZ (or, with `normals`, XYZN) file into `sink`.
pub(crate) fn read(
    bytes: &[u8],
    sink: &mut Sink<'_>,
    normals: bool,
) -> Result<(), PointCloudError> {
    let need = if normals { 6 } else { 3 };
    // A point takes at least `2 need` bytes (`need` one-digit values, separators, newline).
    sink.start(bytes.len() / 16, bytes.len() / (2 * need), normals)?;
    // Every data line must have the column count of the first one: a ragged file is corrupt.
    let mut columns = None;
    let mut values = [0.0f64; 6];
    for (line, raw) in lines_from(bytes, 0, 1) {
        let at = Location::Line(line);
        let data = raw.split(|&b| b == b'#').next().unwrap_or(&[]);
        let mut count = 0;
        for token in data
            .split(|&b| b.is_ascii_whitespace() || b == b',')
            .filter(|t| !t.is_empty())
        {
            if count < need {
                values[count] = parse_f64(token).ok_or_else(|| {
                    sink.malformed(
                        at,
                        format!(
                            "column {}: expected a number, found {:?}",
                            count + 1,
                            show(token)
                        ),
                    )
                })?;
            }
            count += 1;
        }
        if count == 0 {
            continue;
        }
        if count < need {
            return Err(sink.malformed(
                at,
                format!("expected at least {need} columns, found {count}"),
            ));
        }
        match columns {
            None => columns = Some((count, line)),
            Some((c, first)) if c != count => {
                return Err(
                    sink.malformed(at, format!("{count} columns, but line {first} has {c}"))
                );
            }
            _ => {}
        }
        let p = [values[0], values[1], values[2]];
        let n = normals.then(|| [values[3], values[4], values[5]]);
        sink.push(p, n, at)?;
    }
    Ok(())
}

/// `x y z` (and `nx ny nz` if the cloud has normals) per line.
pub(crate) fn write(cloud: &PointCloud) -> Vec<u8> {
    let mut out = Vec::with_capacity(cloud.len() * 60);
    for (i, p) in cloud.points.iter().enumerate() {
        let n = cloud.normals.as_ref().map(|v| v[i]);
        push_row(&mut out, p.iter().chain(n.iter().flatten()));
    }
    out
}
