//! Checkpoint files: a small self-describing binary format that stores every f64 by
//! its bit pattern (`f64::to_bits`), so a restart continues bit-identically (JSON
//! text would need a correctly rounding parser and cannot hold inf or NaN).
//!
//! Layout: the magic `PROPPANT-CHECKPOINT`, a format version (u32), then the fields
//! in the order the writer emits them, each length-prefixed where variable, and last the
//! CRC-32 (IEEE) of everything before it, so a damaged or truncated file is refused before
//! any field is read. Integers and floats are little-endian. Files are written to a
//! temporary file, flushed to disk and renamed into place ([`write_file`]), so a run killed
//! while writing leaves the previous checkpoint intact.

use crate::{Error, Result};
use std::path::Path;

/// Written at the start of every checkpoint file.
pub const MAGIC: &[u8] = b"PROPPANT-CHECKPOINT";
/// Bumped whenever the layout changes; older files are refused by name.
pub const VERSION: u32 = 5;

/// Appends values to a byte buffer.
#[derive(Debug, Default)]
pub struct Encoder {
    pub bytes: Vec<u8>,
}

/// Reads values back in the order they were written; every read is bounds-checked.
#[derive(Debug)]
pub struct Decoder<'a> {
    bytes: &'a [u8],
    at: usize,
    source: String,
}

/// A value that can be written to and read from a checkpoint.
pub trait Codec: Sized {
    fn encode(&self, e: &mut Encoder);
    fn decode(d: &mut Decoder) -> Result<Self>;
}

impl Encoder {
    pub fn new() -> Self {
        Self::default()
    }
    /// Write any [`Codec`] value.
    pub fn put<T: Codec>(&mut self, value: &T) {
        value.encode(self);
    }
    fn raw(&mut self, b: &[u8]) {
        self.bytes.extend_from_slice(b);
    }
}

impl<'a> Decoder<'a> {
    /// `source` names the file in error messages.
    pub fn new(bytes: &'a [u8], source: &str) -> Self {
        Self {
            bytes,
            at: 0,
            source: source.to_string(),
        }
    }
    /// Read any [`Codec`] value.
    pub fn get<T: Codec>(&mut self) -> Result<T> {
        T::decode(self)
    }
    /// An error naming the checkpoint file and what was being read.
    pub fn error(&self, what: &str) -> Error {
        Error::Io {
            path: self.source.clone(),
            detail: format!("checkpoint: {what} (at byte {})", self.at),
        }
    }
    fn take(&mut self, n: usize) -> Result<&'a [u8]> {
        if self.bytes.len() - self.at < n {
            return Err(self.error("truncated file"));
        }
        let s = &self.bytes[self.at..self.at + n];
        self.at += n;
        Ok(s)
    }
    fn array<const N: usize>(&mut self) -> Result<[u8; N]> {
        let mut a = [0u8; N];
        a.copy_from_slice(self.take(N)?);
        Ok(a)
    }
    /// True when every byte has been read.
    pub fn is_at_end(&self) -> bool {
        self.at == self.bytes.len()
    }
}

macro_rules! int_codec {
    ($($t:ty),*) => {$(
        impl Codec for $t {
            fn encode(&self, e: &mut Encoder) {
                e.raw(&self.to_le_bytes());
            }
            fn decode(d: &mut Decoder) -> Result<Self> {
                Ok(<$t>::from_le_bytes(d.array()?))
            }
        }
    )*};
}
int_codec!(u8, u16, u32, u64);

impl Codec for f64 {
    fn encode(&self, e: &mut Encoder) {
        self.to_bits().encode(e);
    }
    fn decode(d: &mut Decoder) -> Result<Self> {
        Ok(f64::from_bits(u64::decode(d)?))
    }
}

impl Codec for usize {
    fn encode(&self, e: &mut Encoder) {
        (*self as u64).encode(e);
    }
    fn decode(d: &mut Decoder) -> Result<Self> {
        let v = u64::decode(d)?;
        usize::try_from(v).map_err(|_| d.error("length does not fit this machine"))
    }
}

impl Codec for bool {
    fn encode(&self, e: &mut Encoder) {
        (*self as u8).encode(e);
    }
    fn decode(d: &mut Decoder) -> Result<Self> {
        match u8::decode(d)? {
            0 => Ok(false),
            1 => Ok(true),
            _ => Err(d.error("a boolean byte that is neither 0 nor 1")),
        }
    }
}

impl<T: Codec + Copy + Default, const N: usize> Codec for [T; N] {
    fn encode(&self, e: &mut Encoder) {
        for v in self {
            v.encode(e);
        }
    }
    fn decode(d: &mut Decoder) -> Result<Self> {
        let mut a = [T::default(); N];
        for v in &mut a {
            *v = T::decode(d)?;
        }
        Ok(a)
    }
}

impl<T: Codec> Codec for Vec<T> {
    fn encode(&self, e: &mut Encoder) {
        self.len().encode(e);
        for v in self {
            v.encode(e);
        }
    }
    fn decode(d: &mut Decoder) -> Result<Self> {
        let n = usize::decode(d)?;
        // every element takes at least one byte: refuse absurd lengths before allocating
        if n > d.bytes.len() - d.at {
            return Err(d.error("a length longer than the rest of the file"));
        }
        let mut v = Vec::with_capacity(n);
        for _ in 0..n {
            v.push(T::decode(d)?);
        }
        Ok(v)
    }
}

impl<T: Codec> Codec for Option<T> {
    fn encode(&self, e: &mut Encoder) {
        match self {
            None => false.encode(e),
            Some(v) => {
                true.encode(e);
                v.encode(e);
            }
        }
    }
    fn decode(d: &mut Decoder) -> Result<Self> {
        Ok(if bool::decode(d)? {
            Some(T::decode(d)?)
        } else {
            None
        })
    }
}

impl Codec for String {
    fn encode(&self, e: &mut Encoder) {
        self.as_bytes().to_vec().encode(e);
    }
    fn decode(d: &mut Decoder) -> Result<Self> {
        let b: Vec<u8> = Vec::decode(d)?;
        String::from_utf8(b).map_err(|_| d.error("text that is not UTF-8"))
    }
}

impl<A: Codec, B: Codec> Codec for (A, B) {
    fn encode(&self, e: &mut Encoder) {
        self.0.encode(e);
        self.1.encode(e);
    }
    fn decode(d: &mut Decoder) -> Result<Self> {
        Ok((A::decode(d)?, B::decode(d)?))
    }
}

/// Start a checkpoint buffer: magic and version.
pub fn begin() -> Encoder {
    let mut e = Encoder::new();
    e.raw(MAGIC);
    e.put(&VERSION);
    e
}

/// The checkpoint bytes of a finished encoder: its bytes and their CRC-32.
pub fn finish(e: Encoder) -> Vec<u8> {
    let mut bytes = e.bytes;
    let checksum = crc32fast::hash(&bytes);
    bytes.extend_from_slice(&checksum.to_le_bytes());
    bytes
}

/// Bytes of the trailing checksum.
const CHECKSUM_BYTES: usize = 4;

/// Check magic and version; returns a decoder positioned after them.
pub fn open<'a>(bytes: &'a [u8], source: &str) -> Result<Decoder<'a>> {
    let mut d = Decoder::new(bytes, source);
    if d.take(MAGIC.len()).ok() != Some(MAGIC) {
        return Err(d.error("not a proppant checkpoint (wrong magic bytes)"));
    }
    let version: u32 = d.get()?;
    if version != VERSION {
        return Err(Error::Io {
            path: source.to_string(),
            detail: format!(
                "checkpoint format version {version}; this build reads version {VERSION}"
            ),
        });
    }
    let header = d.at;
    if bytes.len() < header + CHECKSUM_BYTES {
        return Err(d.error("truncated file (no checksum)"));
    }
    let (body, tail) = bytes.split_at(bytes.len() - CHECKSUM_BYTES);
    let stored = u32::from_le_bytes([tail[0], tail[1], tail[2], tail[3]]);
    if crc32fast::hash(body) != stored {
        return Err(Error::Io {
            path: source.to_string(),
            detail: "checkpoint: checksum mismatch: the file is damaged or truncated".into(),
        });
    }
    let mut d = Decoder::new(body, source);
    d.at = header;
    Ok(d)
}

/// Write a buffer to `path` atomically (temporary file, then rename).
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<()> {
    let io = |e: std::io::Error| Error::Io {
        path: path.display().to_string(),
        detail: e.to_string(),
    };
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(io)?;
    }
    let tmp = path.with_extension("tmp");
    {
        use std::io::Write as _;
        let mut file = std::fs::File::create(&tmp).map_err(io)?;
        file.write_all(bytes).map_err(io)?;
        // on disk before the rename makes it the checkpoint
        file.sync_all().map_err(io)?;
    }
    std::fs::rename(&tmp, path).map_err(io)
}

/// Read a whole checkpoint file.
pub fn read_file(path: &Path) -> Result<Vec<u8>> {
    std::fs::read(path).map_err(|e| Error::Io {
        path: path.display().to_string(),
        detail: e.to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_round_trip_bit_for_bit() {
        let mut e = begin();
        let floats = vec![0.1, -0.0, f64::INFINITY, f64::MIN_POSITIVE, 1.0 / 3.0];
        e.put(&floats);
        e.put(&Some([1.5f64, -2.0, 3.25]));
        e.put(&(7u64, "héllo".to_string()));
        e.put(&vec![true, false]);
        e.put(&f64::NAN);
        let bytes = finish(e);
        let mut d = open(&bytes, "t.bin").unwrap();
        let back: Vec<f64> = d.get().unwrap();
        assert!(back
            .iter()
            .zip(&floats)
            .all(|(a, b)| a.to_bits() == b.to_bits()));
        assert_eq!(
            d.get::<Option<[f64; 3]>>().unwrap(),
            Some([1.5, -2.0, 3.25])
        );
        assert_eq!(d.get::<(u64, String)>().unwrap(), (7, "héllo".to_string()));
        assert_eq!(d.get::<Vec<bool>>().unwrap(), vec![true, false]);
        assert!(d.get::<f64>().unwrap().is_nan());
        assert!(d.is_at_end());
    }

    #[test]
    fn damaged_files_are_refused_not_panicked_on() {
        let mut e = begin();
        e.put(&vec![1.0f64; 10]);
        let bytes = finish(e);
        for cut in [0, 5, MAGIC.len() + 2, bytes.len() - 1] {
            let r = open(&bytes[..cut], "t.bin").and_then(|mut d| d.get::<Vec<f64>>());
            assert!(r.is_err(), "cut at {cut}");
        }
        let mut wrong = bytes.clone();
        wrong[0] = b'X';
        assert!(open(&wrong, "t.bin")
            .unwrap_err()
            .to_string()
            .contains("magic"));
        // one flipped bit anywhere after the header is caught by the checksum
        for at in [MAGIC.len() + 4, bytes.len() / 2, bytes.len() - 1] {
            let mut flipped = bytes.clone();
            flipped[at] ^= 1;
            let message = open(&flipped, "t.bin").unwrap_err().to_string();
            assert!(message.contains("checksum"), "byte {at}: {message}");
        }
        // a huge length prefix must not allocate
        let mut e = begin();
        e.put(&u64::MAX);
        assert!(open(&finish(e), "t.bin")
            .unwrap()
            .get::<Vec<f64>>()
            .is_err());
    }
}
