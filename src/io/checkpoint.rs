//! Checkpoint files: a small self-describing binary format that stores every f64 by
//! its bit pattern (`f64::to_bits`), so a restart continues bit-identically (JSON
//! text would need a correctly rounding parser and cannot hold inf or NaN).
//!
//! Layout (version 7): a header of the magic `PROPPANT-CHECKPOINT`, the format version
//! (u32), the payload length in bytes (u64) and the CRC-32 (IEEE) of those three; then the
//! payload, the fields in the order the writer emits them, each length-prefixed where
//! variable; last the CRC-32 of everything before it. Integers and floats are
//! little-endian. [`open`] checks all of it before any field is read, so a damaged file is
//! refused with what is wrong (wrong magic, another version, truncated at byte N of M,
//! checksum mismatch) and the file's name, never a panic. Files are written to a temporary
//! file beside the target, flushed to disk and renamed into place ([`write_file`]), so a
//! run killed while writing leaves the previous checkpoint intact.
//!
//! Versions: 6 added the payload length and header checksum (5 and older are refused); 7
//! the particles' external drag coefficient (the semi-implicit exchange's particle side) and
//! the guard's contact-damping bound; 8 the resolved coupling's interior fluid momenta.

use crate::{Error, Result};
use std::path::Path;

/// Written at the start of every checkpoint file.
pub const MAGIC: &[u8] = b"PROPPANT-CHECKPOINT";
/// Bumped whenever the layout changes; older files are refused by name.
pub const VERSION: u32 = 8;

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
            return Err(self.error(&format!(
                "the state ends inside a field ({n} bytes wanted, {} left): its fields do not match this build's",
                self.bytes.len() - self.at
            )));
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

/// Bytes of the header: magic, version (u32), payload length (u64), header CRC-32 (u32).
pub const HEADER_BYTES: usize = MAGIC.len() + 4 + 8 + 4;
/// Bytes of the trailing checksum.
const CHECKSUM_BYTES: usize = 4;

/// Start a checkpoint buffer: the header (its length and checksum filled in by [`finish`]).
pub fn begin() -> Encoder {
    let mut e = Encoder::new();
    e.raw(MAGIC);
    e.put(&VERSION);
    e.put(&0u64); // payload length, set by finish
    e.put(&0u32); // header CRC-32, set by finish
    e
}

/// The checkpoint bytes of an encoder started by [`begin`]: the payload length and the
/// header's CRC-32 filled in, and the CRC-32 (IEEE) of everything before it appended.
pub fn finish(e: Encoder) -> Vec<u8> {
    let mut bytes = e.bytes;
    if bytes.len() < HEADER_BYTES {
        // not started by begin(): give it a header so the result is still a valid file
        let mut whole = begin().bytes;
        whole.extend_from_slice(&bytes);
        bytes = whole;
    }
    let payload = (bytes.len() - HEADER_BYTES) as u64;
    let at = MAGIC.len() + 4;
    bytes[at..at + 8].copy_from_slice(&payload.to_le_bytes());
    let header_crc = crc32fast::hash(&bytes[..at + 8]);
    bytes[at + 8..HEADER_BYTES].copy_from_slice(&header_crc.to_le_bytes());
    let checksum = crc32fast::hash(&bytes);
    bytes.extend_from_slice(&checksum.to_le_bytes());
    bytes
}

/// Check the file before any field is read: magic, version, header checksum, length
/// (a truncated file is named as such, with its size and the size it should have), and
/// the checksum of the whole. Returns a decoder positioned at the first field.
pub fn open<'a>(bytes: &'a [u8], source: &str) -> Result<Decoder<'a>> {
    let refuse = |detail: String| Error::Io {
        path: source.to_string(),
        detail: format!("checkpoint refused: {detail}"),
    };
    let n = bytes.len();
    let magic = &bytes[..n.min(MAGIC.len())];
    if magic != &MAGIC[..magic.len()] {
        return Err(refuse(format!(
            "not a proppant checkpoint (wrong magic bytes: the file starts with {:?}, a checkpoint with {:?})",
            String::from_utf8_lossy(magic),
            String::from_utf8_lossy(MAGIC)
        )));
    }
    if n < MAGIC.len() + 4 {
        return Err(refuse(format!(
            "truncated at byte {n}: the file ends inside its header ({HEADER_BYTES} bytes)"
        )));
    }
    let version = u32::from_le_bytes(array(&bytes[MAGIC.len()..]));
    if version != VERSION {
        let whose = if version < VERSION {
            "an older"
        } else {
            "a newer"
        };
        return Err(refuse(format!(
            "format version {version}, written by {whose} proppant; this build reads only version {VERSION} \
             (checkpoints are not converted: restart the run from its scene, or finish it with the build that wrote it)"
        )));
    }
    if n < HEADER_BYTES {
        return Err(refuse(format!(
            "truncated at byte {n}: the file ends inside its header ({HEADER_BYTES} bytes)"
        )));
    }
    let at = MAGIC.len() + 4;
    let header_crc = u32::from_le_bytes(array(&bytes[at + 8..]));
    if crc32fast::hash(&bytes[..at + 8]) != header_crc {
        return Err(refuse(format!(
            "checksum mismatch in the header (CRC-32 of bytes 0..{}): the file is damaged",
            at + 8
        )));
    }
    let payload = u64::from_le_bytes(array(&bytes[at..]));
    let expected = (HEADER_BYTES as u64)
        .saturating_add(payload)
        .saturating_add(CHECKSUM_BYTES as u64);
    if (n as u64) < expected {
        return Err(refuse(format!(
            "truncated at byte {n} of {expected} (the header gives {payload} bytes of state and a 4-byte checksum)"
        )));
    }
    if (n as u64) > expected {
        return Err(refuse(format!(
            "{} bytes after the end of the checkpoint (the file has {n} bytes, the header gives {expected})",
            n as u64 - expected
        )));
    }
    let (body, tail) = bytes.split_at(n - CHECKSUM_BYTES);
    let stored = u32::from_le_bytes(array(tail));
    let computed = crc32fast::hash(body);
    if computed != stored {
        return Err(refuse(format!(
            "checksum mismatch (CRC-32 stored {stored:#010x}, computed {computed:#010x} over bytes 0..{}): the file is damaged",
            n - CHECKSUM_BYTES
        )));
    }
    let mut d = Decoder::new(body, source);
    d.at = HEADER_BYTES;
    Ok(d)
}

/// The first `N` bytes of `b` (callers check the length).
fn array<const N: usize>(b: &[u8]) -> [u8; N] {
    let mut a = [0u8; N];
    a.copy_from_slice(&b[..N]);
    a
}

/// Write a checkpoint to `path` atomically: the bytes go to `<path>.tmp` in the same
/// directory, which is flushed to disk (fsync) and renamed over `path`, and the directory
/// is flushed so the rename itself is on disk. A reader (or a run killed at any instant)
/// sees the previous file or the new one, never part of one; a killed writer may leave
/// the `.tmp` file, which the next write of the same checkpoint replaces.
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<()> {
    let io = |at: &Path| {
        let at = at.display().to_string();
        move |e: std::io::Error| Error::Io {
            path: at,
            detail: e.to_string(),
        }
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => std::path::PathBuf::from("."),
    };
    std::fs::create_dir_all(&dir).map_err(io(&dir))?;
    let mut tmp_name = path.file_name().unwrap_or_default().to_os_string();
    tmp_name.push(".tmp");
    let tmp = dir.join(tmp_name);
    let written = (|| {
        use std::io::Write as _;
        let mut file = std::fs::File::create(&tmp)?;
        file.write_all(bytes)?;
        // on disk before the rename makes it the checkpoint
        file.sync_all()
    })();
    if let Err(e) = written {
        let _ = std::fs::remove_file(&tmp);
        return Err(io(&tmp)(e));
    }
    std::fs::rename(&tmp, path).map_err(io(path))?;
    sync_dir(&dir).map_err(io(&dir))
}

/// Flush a directory's entries (the rename) to disk; a no-op where directories cannot be
/// opened as files.
fn sync_dir(dir: &Path) -> std::io::Result<()> {
    #[cfg(unix)]
    {
        std::fs::File::open(dir)?.sync_all()
    }
    #[cfg(not(unix))]
    {
        let _ = dir;
        Ok(())
    }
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
        // truncation is named with the size the file should have
        let cut = bytes.len() - 3;
        let message = open(&bytes[..cut], "t.bin").unwrap_err().to_string();
        assert!(
            message.contains("t.bin")
                && message.contains(&format!("truncated at byte {cut} of {}", bytes.len())),
            "{message}"
        );
        let mut longer = bytes.clone();
        longer.push(0);
        let message = open(&longer, "t.bin").unwrap_err().to_string();
        assert!(message.contains("1 bytes after the end"), "{message}");
        // an older (or newer) format version is refused by name, whatever follows
        for version in [1u32, VERSION - 1, VERSION + 1] {
            let mut other = bytes.clone();
            other[MAGIC.len()..MAGIC.len() + 4].copy_from_slice(&version.to_le_bytes());
            let message = open(&other, "t.bin").unwrap_err().to_string();
            assert!(
                message.contains(&format!("format version {version}"))
                    && message.contains(&format!("reads only version {VERSION}")),
                "{message}"
            );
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
