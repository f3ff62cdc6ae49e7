//! KITTI Velodyne scans (Geiger et al., "Vision meets Robotics: The KITTI Dataset", IJRR
//! 2013): a headerless sequence of little-endian float32 `x y z reflectance` records.

use super::{Location, PointCloud, PointCloudError, Sink};

const RECORD: usize = 16;

/// Reads a KITTI `.bin` file into `sink`.
pub(crate) fn read(bytes: &[u8], sink: &mut Sink<'_>) -> Result<(), PointCloudError> {
    if bytes.len() % RECORD != 0 {
        let whole = bytes.len() / RECORD;
        return Err(sink.malformed(
            Location::Byte((whole * RECORD) as u64),
            format!("file truncated: {} bytes is not a whole number of 16-byte x y z intensity records (the last one has {} bytes)", bytes.len(), bytes.len() % RECORD),
        ));
    }
    sink.start(bytes.len() / RECORD, bytes.len() / RECORD, false)?;
    for (k, record) in bytes.chunks_exact(RECORD).enumerate() {
        let f = |i: usize| f32::from_le_bytes(record[4 * i..4 * i + 4].try_into().unwrap()) as f64;
        sink.push(
            [f(0), f(1), f(2)],
            None,
            Location::Byte((k * RECORD) as u64),
        )?;
    }
    Ok(())
}

/// float32 records with intensity 0 (positions are rounded to float32).
pub(crate) fn write(cloud: &PointCloud) -> Vec<u8> {
    let mut out = Vec::with_capacity(cloud.len() * RECORD);
    for p in &cloud.points {
        for x in p.iter().map(|&x| x as f32).chain([0.0f32]) {
            out.extend_from_slice(&x.to_le_bytes());
        }
    }
    out
}
