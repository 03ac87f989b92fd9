//! A minimal reader and writer of NumPy's `.npy` format (format versions 1.0, 2.0 and 3.0),
//! for the 2-D float32 arrays `snell intersect` reads and the float32/uint8 arrays it writes.
//!
//! The format is: the magic `\x93NUMPY`, a major and minor version byte, the header length
//! (u16 little-endian for version 1, u32 for versions 2 and 3), then an ASCII (UTF-8 for 3.0)
//! Python dict literal `{'descr': '<f4', 'fortran_order': False, 'shape': (N, 8), }` padded
//! with spaces and a newline so that the data starts on a multiple of 64 bytes (16 in old
//! files), then the raw data.
//!
//! Written here rather than taken from a crate: the subset needed is about 200 lines, and the
//! candidates bring more than they give (`ndarray-npy` needs `ndarray`; `npyz` brings
//! big-integer and complex-number support with their dependencies), while our own parser can
//! name exactly what is wrong with a file.

use std::fmt::Write as _;

const MAGIC: &[u8] = b"\x93NUMPY";

/// A 2-D float32 array, row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct Array2 {
    pub(crate) rows: usize,
    pub(crate) cols: usize,
    pub(crate) data: Vec<f32>,
}

/// A parsed header dict.
#[derive(Debug, Clone, PartialEq)]
struct Header {
    descr: String,
    fortran_order: bool,
    shape: Vec<usize>,
}

/// Parse a `.npy` file holding a 2-D little-endian float32 array with `cols` columns.
/// Errors are plain descriptions of the problem (the caller names the file).
pub fn read_f32_2d(bytes: &[u8], cols: usize) -> Result<Array2, String> {
    let (header, data) = split(bytes)?;
    let h = parse_header(header)?;
    if h.descr != "<f4" && !(h.descr == "=f4" && cfg!(target_endian = "little")) {
        return Err(format!(
            "dtype is '{}', expected little-endian float32 ('<f4')",
            h.descr
        ));
    }
    if h.shape.len() != 2 || h.shape[1] != cols {
        let dims: Vec<String> = h.shape.iter().map(usize::to_string).collect();
        return Err(format!(
            "shape is ({}), expected (N, {cols})",
            dims.join(", ")
        ));
    }
    let rows = h.shape[0];
    let want = rows
        .checked_mul(cols)
        .and_then(|n| n.checked_mul(4))
        .ok_or("shape is too large")?;
    if data.len() != want {
        return Err(format!(
            "data is {} bytes, the header's shape ({rows}, {cols}) needs {want}",
            data.len()
        ));
    }
    let raw: Vec<f32> = data
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        .collect();
    let data = if h.fortran_order {
        // Column-major: element (i, j) is at j·rows + i.
        let mut out = vec![0.0; raw.len()];
        for i in 0..rows {
            for j in 0..cols {
                out[i * cols + j] = raw[j * rows + i];
            }
        }
        out
    } else {
        raw
    };
    Ok(Array2 { rows, cols, data })
}

/// Split a file into its header text and its data.
fn split(bytes: &[u8]) -> Result<(&str, &[u8]), String> {
    if bytes.len() < 10 || &bytes[..6] != MAGIC {
        return Err("not a .npy file (no \\x93NUMPY magic)".into());
    }
    let (len, start): (usize, usize) = match bytes[6] {
        1 => (u16::from_le_bytes([bytes[8], bytes[9]]) as usize, 10),
        2 | 3 => {
            if bytes.len() < 12 {
                return Err("truncated header".into());
            }
            let l = u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]);
            (l as usize, 12)
        }
        v => return Err(format!("unsupported .npy format version {v}.{}", bytes[7])),
    };
    let end = start
        .checked_add(len)
        .filter(|&e| e <= bytes.len())
        .ok_or("truncated header")?;
    let text = std::str::from_utf8(&bytes[start..end]).map_err(|_| "header is not text")?;
    Ok((text, &bytes[end..]))
}

/// A token of the Python literal subset used by headers.
#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Punct(char),
    Str(String),
    Int(usize),
    Bool(bool),
}

fn tokenize(s: &str) -> Result<Vec<Tok>, String> {
    let mut out = Vec::new();
    let mut it = s.chars().peekable();
    while let Some(&c) = it.peek() {
        match c {
            c if c.is_whitespace() => {
                it.next();
            }
            '{' | '}' | '(' | ')' | ':' | ',' => {
                out.push(Tok::Punct(c));
                it.next();
            }
            '\'' | '"' => {
                it.next();
                let mut v = String::new();
                loop {
                    match it.next() {
                        Some(q) if q == c => break,
                        Some(ch) => v.push(ch),
                        None => return Err("unterminated string in header".into()),
                    }
                }
                out.push(Tok::Str(v));
            }
            '0'..='9' => {
                let mut v = String::new();
                while let Some(&d) = it.peek().filter(|d| d.is_ascii_digit()) {
                    v.push(d);
                    it.next();
                }
                // Python 2 era files may write `8L`.
                if it.peek() == Some(&'L') {
                    it.next();
                }
                out.push(Tok::Int(v.parse().map_err(|_| "shape entry too large")?));
            }
            'A'..='Z' | 'a'..='z' => {
                let mut v = String::new();
                while let Some(&d) = it.peek().filter(|d| d.is_ascii_alphabetic()) {
                    v.push(d);
                    it.next();
                }
                match v.as_str() {
                    "True" => out.push(Tok::Bool(true)),
                    "False" => out.push(Tok::Bool(false)),
                    _ => return Err(format!("unexpected '{v}' in header")),
                }
            }
            _ => return Err(format!("unexpected character '{c}' in header")),
        }
    }
    Ok(out)
}

fn parse_header(text: &str) -> Result<Header, String> {
    let toks = tokenize(text)?;
    let bad = || "header is not a dict with 'descr', 'fortran_order' and 'shape'".to_string();
    let mut i = 0;
    let expect = |i: &mut usize, t: Tok| -> Result<(), String> {
        if toks.get(*i) == Some(&t) {
            *i += 1;
            Ok(())
        } else {
            Err(bad())
        }
    };
    expect(&mut i, Tok::Punct('{'))?;
    let (mut descr, mut fortran, mut shape) = (None, None, None);
    loop {
        match toks.get(i) {
            Some(Tok::Punct('}')) => break,
            Some(Tok::Str(key)) => {
                let key = key.clone();
                i += 1;
                expect(&mut i, Tok::Punct(':'))?;
                match (key.as_str(), toks.get(i)) {
                    ("descr", Some(Tok::Str(d))) => {
                        descr = Some(d.clone());
                        i += 1;
                    }
                    ("descr", _) => return Err("dtype is structured, expected float32".into()),
                    ("fortran_order", Some(Tok::Bool(b))) => {
                        fortran = Some(*b);
                        i += 1;
                    }
                    ("shape", Some(Tok::Punct('('))) => {
                        i += 1;
                        let mut dims = Vec::new();
                        loop {
                            match toks.get(i) {
                                Some(Tok::Int(n)) => {
                                    dims.push(*n);
                                    i += 1;
                                }
                                Some(Tok::Punct(',')) => i += 1,
                                Some(Tok::Punct(')')) => {
                                    i += 1;
                                    break;
                                }
                                _ => return Err(bad()),
                            }
                        }
                        shape = Some(dims);
                    }
                    _ => return Err(bad()),
                }
                if toks.get(i) == Some(&Tok::Punct(',')) {
                    i += 1;
                }
            }
            _ => return Err(bad()),
        }
    }
    match (descr, fortran, shape) {
        (Some(descr), Some(fortran_order), Some(shape)) => Ok(Header {
            descr,
            fortran_order,
            shape,
        }),
        _ => Err(bad()),
    }
}

/// Encode a C-order array of `descr` elements with `shape` as a version 1.0 `.npy` file,
/// header padded so the data starts on a 64-byte boundary (as NumPy writes it).
fn encode(descr: &str, shape: &[usize], data: &[u8]) -> Vec<u8> {
    let mut dims = String::new();
    for d in shape {
        let _ = write!(dims, "{d}, ");
    }
    let dims = if shape.len() == 1 {
        dims.trim_end().to_string()
    } else {
        dims.trim_end_matches(", ").to_string()
    };
    let mut header = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': ({dims}), }}");
    let unpadded = MAGIC.len() + 4 + header.len() + 1;
    header.push_str(&" ".repeat(unpadded.next_multiple_of(64) - unpadded));
    header.push('\n');
    let mut out = Vec::with_capacity(MAGIC.len() + 4 + header.len() + data.len());
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&[1, 0]);
    out.extend_from_slice(&(header.len() as u16).to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    out.extend_from_slice(data);
    out
}

/// A `.npy` file of a float32 array `(rows, cols)`, row-major `data`.
pub fn encode_f32_2d(rows: usize, cols: usize, data: &[f32]) -> Vec<u8> {
    assert_eq!(rows * cols, data.len());
    let bytes: Vec<u8> = data.iter().flat_map(|v| v.to_le_bytes()).collect();
    encode("<f4", &[rows, cols], &bytes)
}

/// A `.npy` file of a uint8 vector `(n,)`.
pub fn encode_u8_1d(data: &[u8]) -> Vec<u8> {
    encode("|u1", &[data.len()], data)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_header_alignment() {
        let data: Vec<f32> = (0..24).map(|i| i as f32 * 0.5).collect();
        let file = encode_f32_2d(3, 8, &data);
        assert_eq!((file.len() - 24 * 4) % 64, 0);
        let a = read_f32_2d(&file, 8).unwrap();
        assert_eq!((a.rows, a.cols), (3, 8));
        assert_eq!(a.data, data);
        let v = encode_u8_1d(&[1, 0, 1]);
        let text = std::str::from_utf8(&v[10..v.len() - 3]).unwrap();
        assert!(text.contains("'shape': (3,)") && text.ends_with('\n'));
    }

    #[test]
    fn reads_numpy_headers_version_2_and_fortran_order() {
        let h = "{'descr': '<f4', 'fortran_order': True, 'shape': (2, 3), }";
        let mut f = MAGIC.to_vec();
        f.extend_from_slice(&[2, 0]);
        f.extend_from_slice(&(h.len() as u32).to_le_bytes());
        f.extend_from_slice(h.as_bytes());
        for v in [1.0f32, 4.0, 2.0, 5.0, 3.0, 6.0] {
            f.extend_from_slice(&v.to_le_bytes());
        }
        let a = read_f32_2d(&f, 3).unwrap();
        assert_eq!(a.data, [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
    }

    #[test]
    fn rejects_what_it_cannot_read() {
        let good = encode_f32_2d(1, 8, &[0.0; 8]);
        assert!(read_f32_2d(b"hello", 8).unwrap_err().contains("magic"));
        assert!(
            read_f32_2d(&good[..good.len() - 1], 8)
                .unwrap_err()
                .contains("bytes")
        );
        assert!(read_f32_2d(&good, 7).unwrap_err().contains("shape"));
        let f8 = encode("<f8", &[1, 8], &[0; 64]);
        assert!(read_f32_2d(&f8, 8).unwrap_err().contains("'<f8'"));
    }
}
