//! A universal ("fat") Mach-O from one-processor dylibs, as `lipo -create`
//! writes it: a big-endian `fat_header`, one `fat_arch` per image, each
//! image at an offset aligned to 2^14 bytes (the arm64 page size; x86_64
//! needs 2^12). Written here so that an export needs no Apple tools, and
//! because cargo-zigbuild's `universal2-apple-darwin`, given several
//! packages at once, joined one package's x86_64 image with another's
//! arm64 image: each image's install name (LC_ID_DYLIB) must name the same
//! library file.

const MH_MAGIC_64: u32 = 0xfeed_facf;
const FAT_MAGIC: u32 = 0xcafe_babe;
const LC_ID_DYLIB: u32 = 0xd;
const ALIGN_LOG2: u32 = 14;

/// What the export needs to know of a thin 64-bit little-endian Mach-O.
struct Thin {
    cputype: u32,
    cpusubtype: u32,
    /// The file name of the install name, `libmgfmu_plant_fmu.dylib`.
    library: String,
}

fn u32_at(data: &[u8], at: usize) -> Option<u32> {
    data.get(at..at + 4).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
}

fn read_thin(data: &[u8]) -> Result<Thin, String> {
    if u32_at(data, 0) != Some(MH_MAGIC_64) {
        return Err("not a 64-bit little-endian Mach-O file".into());
    }
    let field = |at: usize| u32_at(data, at).ok_or_else(|| "truncated Mach-O header".to_string());
    let (cputype, cpusubtype, ncmds) = (field(4)?, field(8)?, field(16)?);
    // Load commands follow the 32-byte mach_header_64.
    let mut at = 32usize;
    for _ in 0..ncmds {
        let (cmd, size) = (field(at)?, field(at + 4)? as usize);
        if size < 8 {
            return Err(format!("load command at byte {at} has size {size}"));
        }
        if cmd == LC_ID_DYLIB {
            let name_at = at + field(at + 8)? as usize;
            let name = data.get(name_at..at + size).ok_or("LC_ID_DYLIB name out of bounds")?;
            let name = name.split(|&b| b == 0).next().unwrap_or_default();
            let name = String::from_utf8_lossy(name);
            let library = name.rsplit('/').next().unwrap_or_default().to_string();
            return Ok(Thin { cputype, cpusubtype, library });
        }
        at += size;
    }
    Err("no LC_ID_DYLIB: not a dylib".into())
}

/// Join thin dylibs of different processors into one universal file.
pub(crate) fn universal(images: &[Vec<u8>]) -> Result<Vec<u8>, String> {
    let thins: Vec<Thin> = images
        .iter()
        .enumerate()
        .map(|(k, data)| read_thin(data).map_err(|e| format!("image {}: {e}", k + 1)))
        .collect::<Result<_, _>>()?;
    let first = thins.first().ok_or("no images")?;
    for thin in &thins[1..] {
        if thin.library != first.library {
            return Err(format!("the images are different libraries: {} and {}", first.library, thin.library));
        }
    }
    for (k, thin) in thins.iter().enumerate() {
        if thins[..k].iter().any(|t| t.cputype == thin.cputype) {
            return Err(format!("two images for CPU type {:#x}", thin.cputype));
        }
    }
    let align = 1usize << ALIGN_LOG2;
    let header_len = 8 + 20 * thins.len();
    let mut offsets = Vec::new();
    let mut end = header_len;
    for data in images {
        let offset = end.div_ceil(align) * align;
        offsets.push(offset);
        end = offset + data.len();
    }
    let field = |v: usize| u32::try_from(v).map_err(|_| "a universal Mach-O holds at most 4 GiB".to_string());
    let mut out = Vec::with_capacity(end);
    out.extend_from_slice(&FAT_MAGIC.to_be_bytes());
    out.extend_from_slice(&field(thins.len())?.to_be_bytes());
    for ((thin, data), &offset) in thins.iter().zip(images).zip(&offsets) {
        for v in [thin.cputype, thin.cpusubtype, field(offset)?, field(data.len())?, ALIGN_LOG2] {
            out.extend_from_slice(&v.to_be_bytes());
        }
    }
    for (data, &offset) in images.iter().zip(&offsets) {
        out.resize(offset, 0);
        out.extend_from_slice(data);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A thin Mach-O dylib header with one LC_ID_DYLIB load command.
    fn thin(cputype: u32, install_name: &str) -> Vec<u8> {
        let mut name = install_name.as_bytes().to_vec();
        name.push(0);
        name.resize(name.len().div_ceil(8) * 8, 0);
        let cmdsize = 24 + name.len() as u32;
        let mut d = Vec::new();
        for v in [MH_MAGIC_64, cputype, 3, 6, 1, cmdsize, 0, 0] {
            d.extend_from_slice(&v.to_le_bytes());
        }
        for v in [LC_ID_DYLIB, cmdsize, 24, 0, 0, 0] {
            d.extend_from_slice(&v.to_le_bytes());
        }
        d.extend_from_slice(&name);
        d
    }

    fn be(data: &[u8], at: usize) -> u32 {
        u32::from_be_bytes([data[at], data[at + 1], data[at + 2], data[at + 3]])
    }

    #[test]
    fn two_images_become_one_universal_file_at_aligned_offsets() {
        let x86 = thin(0x0100_0007, "/t/x86_64-apple-darwin/release/deps/libmgfmu_plant_fmu.dylib");
        let arm = thin(0x0100_000c, "/t/aarch64-apple-darwin/release/deps/libmgfmu_plant_fmu.dylib");
        let fat = universal(&[x86.clone(), arm.clone()]).unwrap();
        assert_eq!((be(&fat, 0), be(&fat, 4)), (FAT_MAGIC, 2));
        let (off1, len1, off2, len2) =
            (be(&fat, 16) as usize, be(&fat, 20) as usize, be(&fat, 36) as usize, be(&fat, 40) as usize);
        assert_eq!((be(&fat, 8), be(&fat, 28)), (0x0100_0007, 0x0100_000c));
        assert_eq!((off1, off2), (16384, 32768));
        assert_eq!((&fat[off1..off1 + len1], &fat[off2..off2 + len2]), (&x86[..], &arm[..]));
        assert_eq!(fat.len(), off2 + len2);
    }

    #[test]
    fn images_of_different_libraries_or_the_same_processor_are_refused() {
        let x86 = thin(0x0100_0007, "/a/libmgfmu_plant_fmu.dylib");
        let arm = thin(0x0100_000c, "/b/libmgfmu_attack_fmu.dylib");
        let e = universal(&[x86.clone(), arm]).unwrap_err();
        assert!(e.contains("libmgfmu_plant_fmu.dylib and libmgfmu_attack_fmu.dylib"), "{e}");
        assert!(universal(&[x86.clone(), x86]).unwrap_err().contains("two images"));
        assert!(universal(&[b"\x7fELF not mach-o".to_vec()]).unwrap_err().contains("not a 64-bit"));
    }
}
