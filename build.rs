//! Build script: `RMURES_BUILD_ID`, a hash of the sources that decide a
//! run's numbers (src/, graphs/, Cargo.toml, Cargo.lock).
//!
//! A resumable run directory records it, so cells computed by another build
//! of rmures (whose numbers may differ) are never mixed with this build's.
//! It depends only on file contents, so the same checkout built on another
//! machine (a cluster node) has the same id.

use std::path::{Path, PathBuf};

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            files(&p, out);
        } else {
            out.push(p);
        }
    }
}

fn main() {
    let root = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets it"));
    let mut list = Vec::new();
    for d in ["src", "graphs"] {
        files(&root.join(d), &mut list);
        println!("cargo:rerun-if-changed={d}");
    }
    for f in ["Cargo.toml", "Cargo.lock"] {
        list.push(root.join(f));
        println!("cargo:rerun-if-changed={f}");
    }
    list.sort();
    // FNV-1a over (relative path, length, contents) of every file
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |bytes: &[u8]| {
        for &b in bytes {
            h ^= b as u64;
            h = h.wrapping_mul(0x0000_0100_0000_01B3);
        }
    };
    for p in &list {
        let rel = p.strip_prefix(&root).unwrap_or(p);
        let bytes = std::fs::read(p).unwrap_or_default();
        eat(rel.to_string_lossy().replace('\\', "/").as_bytes());
        eat(&(bytes.len() as u64).to_le_bytes());
        eat(&bytes);
    }
    println!("cargo:rustc-env=RMURES_BUILD_ID={h:016x}");
}
