//! A large output file appended past the page cache.
//!
//! A 1000 × 1000 `map.csv` is 120–230 MB. Written through the page cache, every page of it is
//! first copied into a page the kernel has to find: on this project's virtual machine, whose
//! host backs a guest page only when it is first touched, that copy cost up to 2.7 s of system
//! time for 256 MB (`dd`, a buffered write after memory was freed; 0.1 s when warm), and it was
//! a fifth of the samples of the Approach 1 map (`perf`, `copy_folio_from_iter_atomic`). With
//! `O_DIRECT` (Linux) the bytes go from one reused, block-aligned buffer to the disk: 0.3 s for
//! 256 MB, every time.
//!
//! [`BlockWriter`] gathers the bytes in that buffer and writes whole blocks only (the
//! alignment `O_DIRECT` asks for); the tail that does not fill a block is written through the
//! page cache at [`BlockWriter::finish`], after `O_DIRECT` is cleared. Where the file system
//! refuses `O_DIRECT` (when setting it or at a write) the writer goes on through the page cache
//! from where it was: the bytes in the file are the same either way.

use std::fs::File;
use std::io::Write;

/// The alignment of buffer, length and offset for `O_DIRECT`: 4096 bytes covers disks of
/// 512- and 4096-byte logical blocks.
const BLOCK: usize = 4096;

/// One block of the buffer, aligned as `O_DIRECT` asks.
#[derive(Clone, Copy)]
#[repr(C, align(4096))]
struct Block([u8; BLOCK]);

/// Bytes appended to a file in whole blocks (module docs). Writes start at the file's current
/// position, which must be a multiple of the block size (a new, empty file).
pub struct BlockWriter {
    blocks: Vec<Block>,
    /// Bytes of `blocks` filled.
    len: usize,
    /// Whether `O_DIRECT` is set on the file.
    direct: bool,
}

impl BlockWriter {
    /// Blocks in the buffer: 4 MiB per write.
    const BLOCKS: usize = 1024;

    /// A writer for `file`, with `O_DIRECT` set where the platform and file system take it.
    pub fn new(file: &File) -> Self {
        Self {
            blocks: vec![Block([0; BLOCK]); Self::BLOCKS],
            len: 0,
            direct: set_direct(file, true),
        }
    }

    /// Whether the bytes bypass the page cache (so far).
    pub fn is_direct(&self) -> bool {
        self.direct
    }

    fn buffer(&mut self) -> &mut [u8] {
        // SAFETY: `Block` is `repr(C)` around a byte array whose size equals its alignment, so
        // the blocks are contiguous bytes with no padding; the slice covers exactly the vector's
        // initialised elements and borrows it mutably.
        unsafe {
            std::slice::from_raw_parts_mut(
                self.blocks.as_mut_ptr().cast::<u8>(),
                self.blocks.len() * BLOCK,
            )
        }
    }

    /// Appends `bytes`, writing every buffer-full to `file`.
    pub fn write(&mut self, file: &mut File, mut bytes: &[u8]) -> std::io::Result<()> {
        while !bytes.is_empty() {
            let len = self.len;
            let buf = self.buffer();
            let n = bytes.len().min(buf.len() - len);
            buf[len..len + n].copy_from_slice(&bytes[..n]);
            self.len += n;
            bytes = &bytes[n..];
            if self.len == self.blocks.len() * BLOCK {
                self.drain(file, self.len)?;
            }
        }
        Ok(())
    }

    /// Writes the first `end` bytes of the buffer (a multiple of the block while direct) and
    /// moves what is left to its front.
    fn drain(&mut self, file: &mut File, end: usize) -> std::io::Result<()> {
        let mut at = 0;
        while at < end {
            let direct = self.direct;
            let result = file.write(&self.buffer()[at..end]);
            match result {
                Ok(0) => return Err(std::io::ErrorKind::WriteZero.into()),
                // A short direct write that is not whole blocks would misalign the next one.
                Ok(n) if direct && !n.is_multiple_of(BLOCK) => {
                    at += n;
                    set_direct(file, false);
                    self.direct = false;
                }
                Ok(n) => at += n,
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                // The file system took the flag but not the write: on through the page cache.
                Err(e) if direct && e.kind() == std::io::ErrorKind::InvalidInput => {
                    set_direct(file, false);
                    self.direct = false;
                }
                Err(e) => return Err(e),
            }
        }
        let len = self.len;
        self.buffer().copy_within(end..len, 0);
        self.len = len - end;
        Ok(())
    }

    /// Writes what is left (the tail shorter than a block goes through the page cache) and
    /// clears `O_DIRECT`. The caller syncs the file.
    pub fn finish(mut self, file: &mut File) -> std::io::Result<()> {
        if self.direct {
            self.drain(file, self.len - self.len % BLOCK)?;
            set_direct(file, false);
            self.direct = false;
        }
        let len = self.len;
        self.drain(file, len)
    }
}

/// Sets (`on`) or clears `O_DIRECT` on `file`; whether it is set afterwards.
#[cfg(target_os = "linux")]
fn set_direct(file: &File, on: bool) -> bool {
    use rustix::fs::{OFlags, fcntl_getfl, fcntl_setfl};
    let Ok(flags) = fcntl_getfl(file) else {
        return false;
    };
    let flags = if on {
        flags | OFlags::DIRECT
    } else {
        flags - OFlags::DIRECT
    };
    fcntl_setfl(file, flags).is_ok() && on
}

/// No `O_DIRECT` here: the page cache throughout.
#[cfg(not(target_os = "linux"))]
fn set_direct(_file: &File, _on: bool) -> bool {
    false
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::{Seek, SeekFrom};

    /// Bytes of every length class (empty, under a block, across blocks, across buffers) come
    /// back identical, whatever the writes' sizes, past the page cache and through it.
    #[test]
    fn the_file_holds_exactly_the_bytes_written() {
        let dir = tempfile::tempdir_in(env!("CARGO_MANIFEST_DIR")).unwrap();
        let buffer = BlockWriter::BLOCKS * BLOCK;
        for direct in [true, false] {
            for total in [
                0,
                1,
                BLOCK - 1,
                BLOCK,
                BLOCK + 7,
                buffer - 1,
                buffer,
                2 * buffer + 4095,
            ] {
                let bytes: Vec<u8> = (0..total).map(|i| (i * 7 + i / 251) as u8).collect();
                let path = dir.path().join(format!("f{total}_{direct}"));
                let mut file = File::create(&path).unwrap();
                let mut w = BlockWriter::new(&file);
                if !direct {
                    set_direct(&file, false);
                    w.direct = false;
                }
                let mut sizes = [1usize, 4095, 10_000, 3 << 20].into_iter().cycle();
                let mut at = 0;
                while at < total {
                    let n = sizes.next().unwrap().min(total - at);
                    w.write(&mut file, &bytes[at..at + n]).unwrap();
                    at += n;
                }
                w.finish(&mut file).unwrap();
                assert_eq!(file.seek(SeekFrom::End(0)).unwrap(), total as u64);
                assert_eq!(
                    std::fs::read(&path).unwrap(),
                    bytes,
                    "{total} bytes, {direct}"
                );
            }
        }
    }

    /// On Linux the project's file system (ext4 here) takes `O_DIRECT`; the flag is
    /// cleared again at the end.
    #[cfg(target_os = "linux")]
    #[test]
    fn direct_io_is_used_and_cleared() {
        let dir = tempfile::tempdir_in(env!("CARGO_MANIFEST_DIR")).unwrap();
        let mut file = File::create(dir.path().join("f")).unwrap();
        let mut w = BlockWriter::new(&file);
        if !w.is_direct() {
            eprintln!("this file system refuses O_DIRECT; the page-cache path was tested above");
            return;
        }
        w.write(&mut file, &[1; 3 * BLOCK + 5]).unwrap();
        w.finish(&mut file).unwrap();
        let flags = rustix::fs::fcntl_getfl(&file).unwrap();
        assert!(!flags.contains(rustix::fs::OFlags::DIRECT));
        assert_eq!(
            std::fs::read(dir.path().join("f")).unwrap(),
            vec![1; 3 * BLOCK + 5]
        );
    }
}
