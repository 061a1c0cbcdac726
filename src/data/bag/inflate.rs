//! Chunk decompressors for the `mcap` crate's sans-I/O reader that inflate in bounded
//! pieces: one zstd block (at most 128 KiB of output) or one lz4 block (at most 4 MiB) at a
//! time, handed out as the reader asks. So reading a bag costs the record being read, the
//! zstd window (at most [`BAG_WINDOW_BYTES`]) and one block, never the chunk it came in,
//! however much a chunk inflates to. Pure Rust (ruzstd's frame decoder, lz4_flex's
//! block decoder), so the page reads what the CLI reads.
//!
//! The frame and block headers are parsed here to pass each decoder exactly one block:
//! given more, ruzstd decodes every whole block it is given before returning, and 4 bytes
//! of RLE block can stand for 128 KiB.

use mcap::McapError;
use mcap::sans_io::decompressor::{DecompressResult, Decompressor};
use ruzstd::decoding::FrameDecoder;

use crate::limits::BAG_WINDOW_BYTES;

fn error(name: &str, message: impl std::fmt::Display) -> McapError {
    McapError::DecompressionError(format!("{name} chunk: {message}"))
}

/// Where a decoder is in its stream.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Step {
    /// Before a frame's header.
    Header,
    /// Skipping the rest of a skippable frame.
    Skip(u64),
    /// Inside a frame: blocks, then (zstd) the content checksum or (lz4) the end mark.
    Blocks,
}

/// What a decode loop does at a frame's start.
enum Start {
    /// Wait: fewer than the 8 bytes that tell.
    More,
    /// Go on: a skippable frame's header (the same magic numbers in zstd and lz4) was read,
    /// and the step is now to skip its body.
    Skipped,
    /// Read the header of a frame of the decoder's own kind.
    Frame,
}

/// Where a decoder is in its stream and what it waits for: the part both decoders share.
struct Cursor {
    step: Step,
    /// Bytes the next step needs, for `next_read_size`.
    need: usize,
}

impl Cursor {
    /// At the start of a chunk, waiting for `need` bytes.
    fn new(need: usize) -> Self {
        Self {
            step: Step::Header,
            need,
        }
    }

    /// Reads the start of a frame of `name`'s `magic` number in `rest`: a skippable
    /// frame's 8-byte header is consumed and the step set to skip its body.
    fn start(
        &mut self,
        name: &str,
        magic: u32,
        rest: &[u8],
        consumed: &mut usize,
    ) -> mcap::McapResult<Start> {
        let Some(head) = rest.get(..8) else {
            self.need = 8;
            return Ok(Start::More);
        };
        let found = u32::from_le_bytes([head[0], head[1], head[2], head[3]]);
        if found & 0xFFFF_FFF0 == 0x184D_2A50 {
            self.step = Step::Skip(u64::from(u32::from_le_bytes([
                head[4], head[5], head[6], head[7],
            ])));
            *consumed += 8;
            return Ok(Start::Skipped);
        }
        if found != magic {
            return Err(error(
                name,
                format!("a frame starts with {found:#010x}, not {name}'s magic number"),
            ));
        }
        Ok(Start::Frame)
    }

    /// Skips up to `left` bytes of a skippable frame in `rest`; true when the frame goes on
    /// past `rest` and the decoder waits for more.
    fn skip(&mut self, left: u64, rest: &[u8], consumed: &mut usize) -> bool {
        let n = rest.len().min(usize::try_from(left).unwrap_or(usize::MAX));
        *consumed += n;
        let left = left - n as u64;
        if left == 0 {
            self.step = Step::Header;
            return false;
        }
        self.step = Step::Skip(left);
        self.need = usize::try_from(left).unwrap_or(usize::MAX).min(1 << 16);
        true
    }
}

/// A zstd chunk decoder that decodes one block a call.
pub struct Zstd {
    decoder: FrameDecoder,
    pos: Cursor,
    /// The current frame's header says a content checksum follows its last block.
    checksum: bool,
    /// The current frame's last block has been decoded.
    last: bool,
}

/// The most bytes a zstd frame header has (magic, descriptor, window, dictionary, size).
const ZSTD_HEADER_MAX: usize = 18;
const ZSTD_MAGIC: u32 = 0xFD2F_B528;

impl Zstd {
    /// A decoder that refuses frames whose window is over [`BAG_WINDOW_BYTES`].
    pub fn new() -> Self {
        let mut decoder = FrameDecoder::new();
        decoder.set_max_window_size(BAG_WINDOW_BYTES as u64);
        Self {
            decoder,
            pos: Cursor::new(ZSTD_HEADER_MAX),
            checksum: false,
            last: false,
        }
    }

    /// The size of the frame header at the start of `src`, once its descriptor is there.
    fn header_len(src: &[u8]) -> Option<usize> {
        let fhd = *src.get(4)?;
        let single = fhd & 0x20 != 0;
        let fcs = match fhd >> 6 {
            0 => usize::from(single),
            1 => 2,
            2 => 4,
            _ => 8,
        };
        let dict = [0, 1, 2, 4][usize::from(fhd & 3)];
        Some(5 + usize::from(!single) + dict + fcs)
    }
}

impl Decompressor for Zstd {
    fn name(&self) -> &'static str {
        "zstd"
    }

    fn next_read_size(&self) -> usize {
        self.pos.need
    }

    fn decompress(&mut self, src: &[u8], dst: &mut [u8]) -> mcap::McapResult<DecompressResult> {
        let (mut consumed, mut wrote) = (0, 0);
        loop {
            let rest = &src[consumed..];
            match self.pos.step {
                Step::Header => {
                    match self.pos.start("zstd", ZSTD_MAGIC, rest, &mut consumed)? {
                        Start::More => break,
                        Start::Skipped => continue,
                        Start::Frame => {}
                    }
                    let len = Self::header_len(rest).unwrap_or(ZSTD_HEADER_MAX);
                    if rest.len() < len {
                        self.pos.need = len;
                        break;
                    }
                    let mut header = &rest[..len];
                    self.decoder
                        .reset(&mut header)
                        .map_err(|e| error("zstd", e))?;
                    self.checksum = rest[4] & 0x04 != 0;
                    self.last = false;
                    self.pos.step = Step::Blocks;
                    consumed += len;
                }
                Step::Skip(left) => {
                    if self.pos.skip(left, rest, &mut consumed) {
                        break;
                    }
                }
                Step::Blocks => {
                    // The checksum after the last block first: until ruzstd has it, it
                    // does not count the frame as finished, and drains nothing.
                    if self.last && self.checksum {
                        if rest.len() < 4 {
                            self.pos.need = 4;
                            break;
                        }
                        let (n, _) = self
                            .decoder
                            .decode_from_to(&rest[..4], &mut [])
                            .map_err(|e| error("zstd", e))?;
                        consumed += n.max(4);
                        self.checksum = false;
                        continue;
                    }
                    // Decoded output next: a block is decoded only when the last is out.
                    if wrote < dst.len() {
                        let (_, n) = self
                            .decoder
                            .decode_from_to(&[], &mut dst[wrote..])
                            .map_err(|e| error("zstd", e))?;
                        wrote += n;
                        if n > 0 {
                            continue;
                        }
                    }
                    if self.decoder.can_collect() > 0 || wrote == dst.len() && !dst.is_empty() {
                        break;
                    }
                    if self.last {
                        // Every byte of the frame is out: the next frame, if any.
                        self.pos.step = Step::Header;
                        self.pos.need = ZSTD_HEADER_MAX;
                        if rest.is_empty() {
                            break;
                        }
                        continue;
                    }
                    if rest.len() < 3 {
                        self.pos.need = 3;
                        break;
                    }
                    let word =
                        u32::from(rest[0]) | u32::from(rest[1]) << 8 | u32::from(rest[2]) << 16;
                    let size = (word >> 3) as usize;
                    let body = match (word >> 1) & 3 {
                        0 | 2 => size,
                        1 => 1,
                        _ => return Err(error("zstd", "a block of the reserved type")),
                    };
                    if size > 128 * 1024 {
                        return Err(error(
                            "zstd",
                            format!("a block of {size} bytes, past zstd's 128 KiB"),
                        ));
                    }
                    if rest.len() < 3 + body {
                        self.pos.need = 3 + body;
                        break;
                    }
                    let (n, out) = self
                        .decoder
                        .decode_from_to(&rest[..3 + body], &mut dst[wrote..])
                        .map_err(|e| error("zstd", e))?;
                    if n != 3 + body {
                        return Err(error("zstd", "a block that does not decode whole"));
                    }
                    consumed += n;
                    wrote += out;
                    self.last = word & 1 != 0;
                    self.pos.need = 3;
                }
            }
        }
        Ok(DecompressResult { consumed, wrote })
    }

    fn reset(&mut self) -> mcap::McapResult<()> {
        *self = Self::new();
        Ok(())
    }
}

/// An lz4 frame decoder that decodes one block a call, linked blocks included (each
/// block may refer to the 64 KiB before it).
pub struct Lz4 {
    pos: Cursor,
    /// The frame's flags: independent blocks, block checksums, content checksum.
    independent: bool,
    block_checksum: bool,
    content_checksum: bool,
    block_max: usize,
    /// The current block's decoded bytes and how many are handed out.
    out: Vec<u8>,
    at: usize,
    /// The last 64 KiB of output, which a linked block may copy from.
    history: Vec<u8>,
}

const LZ4_MAGIC: u32 = 0x184D_2204;
const LZ4_HISTORY: usize = 64 * 1024;

impl Lz4 {
    /// A decoder at the start of a chunk.
    pub fn new() -> Self {
        Self {
            pos: Cursor::new(7),
            independent: true,
            block_checksum: false,
            content_checksum: false,
            block_max: 0,
            out: Vec::new(),
            at: 0,
            history: Vec::new(),
        }
    }
}

impl Decompressor for Lz4 {
    fn name(&self) -> &'static str {
        "lz4"
    }

    fn next_read_size(&self) -> usize {
        self.pos.need
    }

    fn decompress(&mut self, src: &[u8], dst: &mut [u8]) -> mcap::McapResult<DecompressResult> {
        let (mut consumed, mut wrote) = (0, 0);
        loop {
            if self.at < self.out.len() {
                let n = (self.out.len() - self.at).min(dst.len() - wrote);
                dst[wrote..wrote + n].copy_from_slice(&self.out[self.at..self.at + n]);
                self.at += n;
                wrote += n;
                if self.at < self.out.len() {
                    break;
                }
            }
            let rest = &src[consumed..];
            match self.pos.step {
                Step::Header => {
                    match self.pos.start("lz4", LZ4_MAGIC, rest, &mut consumed)? {
                        Start::More => break,
                        Start::Skipped => continue,
                        Start::Frame => {}
                    }
                    let (flg, bd) = (rest[4], rest[5]);
                    if flg >> 6 != 1 {
                        return Err(error(
                            "lz4",
                            format!("a frame of version {}, not 1", flg >> 6),
                        ));
                    }
                    let len = 7
                        + if flg & 0x08 != 0 { 8 } else { 0 }
                        + if flg & 0x01 != 0 { 4 } else { 0 };
                    if rest.len() < len {
                        self.pos.need = len;
                        break;
                    }
                    self.block_max = match (bd >> 4) & 7 {
                        4 => 64 * 1024,
                        5 => 256 * 1024,
                        6 => 1024 * 1024,
                        7 => 4 * 1024 * 1024,
                        b => return Err(error("lz4", format!("a block size code of {b}"))),
                    };
                    self.independent = flg & 0x20 != 0;
                    self.block_checksum = flg & 0x10 != 0;
                    self.content_checksum = flg & 0x04 != 0;
                    self.history.clear();
                    self.pos.step = Step::Blocks;
                    self.pos.need = 4;
                    consumed += len;
                }
                Step::Skip(left) => {
                    if self.pos.skip(left, rest, &mut consumed) {
                        break;
                    }
                }
                Step::Blocks => {
                    if wrote == dst.len() && !dst.is_empty() {
                        break;
                    }
                    if rest.len() < 4 {
                        self.pos.need = 4;
                        break;
                    }
                    let word = u32::from_le_bytes([rest[0], rest[1], rest[2], rest[3]]);
                    if word == 0 {
                        // The end mark, then the content checksum where the frame has one
                        // (the chunk's CRC is what is checked).
                        let len = 4 + if self.content_checksum { 4 } else { 0 };
                        if rest.len() < len {
                            self.pos.need = len;
                            break;
                        }
                        consumed += len;
                        self.pos.step = Step::Header;
                        self.pos.need = 7;
                        continue;
                    }
                    let size = (word & 0x7FFF_FFFF) as usize;
                    if size > self.block_max {
                        return Err(error(
                            "lz4",
                            format!(
                                "a block of {size} bytes, past the frame's {} bytes",
                                self.block_max
                            ),
                        ));
                    }
                    let len = 4 + size + if self.block_checksum { 4 } else { 0 };
                    if rest.len() < len {
                        self.pos.need = len;
                        break;
                    }
                    let body = &rest[4..4 + size];
                    self.out.clear();
                    self.at = 0;
                    if word & 0x8000_0000 != 0 {
                        self.out.extend_from_slice(body);
                    } else {
                        self.out.resize(self.block_max, 0);
                        let dict: &[u8] = if self.independent { &[] } else { &self.history };
                        let n =
                            lz4_flex::block::decompress_into_with_dict(body, &mut self.out, dict)
                                .map_err(|e| error("lz4", e))?;
                        self.out.truncate(n);
                    }
                    if !self.independent {
                        let keep = LZ4_HISTORY
                            .saturating_sub(self.out.len())
                            .min(self.history.len());
                        self.history.drain(..self.history.len() - keep);
                        let from = self.out.len().saturating_sub(LZ4_HISTORY);
                        self.history.extend_from_slice(&self.out[from..]);
                    }
                    consumed += len;
                    self.pos.need = 4;
                }
            }
        }
        Ok(DecompressResult { consumed, wrote })
    }

    fn reset(&mut self) -> mcap::McapResult<()> {
        *self = Self::new();
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Drives `d` over `src` as the mcap reader does: input as `next_read_size` asks (more
    /// when a call makes no progress), output in pieces of `piece` bytes.
    fn inflate(d: &mut dyn Decompressor, src: &[u8], piece: usize) -> Result<Vec<u8>, String> {
        let (mut at, mut out, mut extra) = (0, Vec::new(), 0);
        let mut dst = vec![0u8; piece];
        loop {
            let left = src.len() - at;
            if left == 0 && extra > 0 {
                return Ok(out);
            }
            let give = d.next_read_size().max(1).saturating_add(extra).min(left);
            let r = d
                .decompress(&src[at..at + give], &mut dst)
                .map_err(|e| e.to_string())?;
            if r.consumed == 0 && r.wrote == 0 {
                if give == left {
                    return Ok(out);
                }
                extra = extra.max(1) * 2;
                continue;
            }
            extra = 0;
            at += r.consumed;
            out.extend_from_slice(&dst[..r.wrote]);
        }
    }

    /// 3 MB that compress, but not to nothing.
    fn data() -> Vec<u8> {
        let mut x = 12345u32;
        (0..3_000_000)
            .map(|i| {
                x = x.wrapping_mul(1_103_515_245).wrapping_add(12_345);
                if i % 7 < 4 {
                    (i / 1000) as u8
                } else {
                    (x >> 24) as u8
                }
            })
            .collect()
    }

    #[test]
    fn zstd_frames_inflate_in_pieces_to_the_same_bytes() {
        use ruzstd::encoding::{CompressionLevel, compress_to_vec};
        let data = data();
        let one = compress_to_vec(&data[..], CompressionLevel::Fastest);
        // Two frames back to back, as a writer that flushes may leave them.
        let two = [
            one.clone(),
            compress_to_vec(&data[..1000], CompressionLevel::Fastest),
        ]
        .concat();
        for piece in [9, 4096, 1 << 20] {
            assert_eq!(
                inflate(&mut Zstd::new(), &one, piece).unwrap(),
                data,
                "{piece}"
            );
            let both = inflate(&mut Zstd::new(), &two, piece).unwrap();
            assert_eq!(both.len(), data.len() + 1000);
        }
    }

    #[test]
    fn lz4_frames_inflate_in_pieces_linked_or_not() {
        use lz4_flex::frame::{BlockMode, BlockSize, FrameEncoder, FrameInfo};
        use std::io::Write;
        let data = data();
        for mode in [BlockMode::Linked, BlockMode::Independent] {
            let info = FrameInfo::new()
                .block_mode(mode)
                .block_size(BlockSize::Max64KB)
                .block_checksums(true)
                .content_checksum(true);
            let mut e = FrameEncoder::with_frame_info(info, Vec::new());
            e.write_all(&data).unwrap();
            let z = e.finish().unwrap();
            for piece in [9, 70_000] {
                assert_eq!(
                    inflate(&mut Lz4::new(), &z, piece).unwrap(),
                    data,
                    "{mode:?} {piece}"
                );
            }
        }
    }

    #[test]
    fn a_zstd_window_past_the_budget_is_refused() {
        // Magic, descriptor (window byte, no size), window 2^26 = 64 MiB, a raw block.
        let frame = [0x28, 0xB5, 0x2F, 0xFD, 0x00, 0x80, 0x09, 0x00, 0x00, 0x2A];
        let e = inflate(&mut Zstd::new(), &frame, 16).unwrap_err();
        assert!(
            e.contains("zstd chunk") && e.to_lowercase().contains("window"),
            "{e}"
        );
        // The same frame with a 128 KiB window inflates.
        let ok = [0x28, 0xB5, 0x2F, 0xFD, 0x00, 0x38, 0x09, 0x00, 0x00, 0x2A];
        assert_eq!(inflate(&mut Zstd::new(), &ok, 16).unwrap(), [0x2A]);
    }

    #[test]
    fn a_skippable_frame_is_skipped_in_pieces() {
        // Magic 0x184D2A50, 300 bytes of user data, then a zstd frame of one raw byte.
        let mut z = vec![0x50, 0x2A, 0x4D, 0x18];
        z.extend(300u32.to_le_bytes());
        z.extend([7u8; 300]);
        z.extend([0x28, 0xB5, 0x2F, 0xFD, 0x00, 0x38, 0x09, 0x00, 0x00, 0x2A]);
        assert_eq!(inflate(&mut Zstd::new(), &z, 16).unwrap(), [0x2A]);
        // The same skippable frame before an lz4 frame.
        use lz4_flex::frame::FrameEncoder;
        use std::io::Write;
        let mut e = FrameEncoder::new(Vec::new());
        e.write_all(b"hello").unwrap();
        let lz4 = [&z[..308], &e.finish().unwrap()[..]].concat();
        assert_eq!(inflate(&mut Lz4::new(), &lz4, 2).unwrap(), b"hello");
    }

    #[test]
    fn bad_frames_are_errors_not_panics() {
        for bad in [
            &b"\x28\xB5\x2F\xFD\x00\x38\xff\xff\xff"[..],
            b"\x04\x22\x4D\x18\x60\x70\x73\xff\xff\xff\x7f",
            b"nonsense!",
        ] {
            assert!(
                inflate(&mut Zstd::new(), bad, 64).is_err()
                    || inflate(&mut Lz4::new(), bad, 64).is_err()
            );
        }
    }
}
