//! The arrays of `magbed oracle stage` and `magbed conformance` as NumPy `.npy` files
//! (through the `npyz` crate): little-endian `float64`, C order, checked on reading for
//! their presence, dtype, shape and finiteness, each refusal naming the file and the array.

use std::path::{Path, PathBuf};

/// Why an array could not be read or written.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ArrayError {
    /// The file is not there.
    #[error("{path}: missing: the stage needs the array `{array}` (shape {expected})")]
    Missing {
        /// The file looked for.
        path: PathBuf,
        /// The array's name.
        array: String,
        /// The shape it should have.
        expected: String,
    },
    /// Not a readable `.npy` file.
    #[error("{path}: array `{array}` does not read as a .npy file: {reason}")]
    Format {
        /// The file.
        path: PathBuf,
        /// The array's name.
        array: String,
        /// What the reader said.
        reason: String,
    },
    /// Another dtype than little-endian float64.
    #[error("{path}: array `{array}` has dtype {dtype}; expected float64 ('<f8')")]
    Dtype {
        /// The file.
        path: PathBuf,
        /// The array's name.
        array: String,
        /// The dtype found.
        dtype: String,
    },
    /// Fortran order.
    #[error(
        "{path}: array `{array}` is in Fortran order; expected C order (numpy.ascontiguousarray)"
    )]
    Order {
        /// The file.
        path: PathBuf,
        /// The array's name.
        array: String,
    },
    /// Another shape than the stage's.
    #[error("{path}: array `{array}` has shape {found:?}; expected {expected}")]
    Shape {
        /// The file.
        path: PathBuf,
        /// The array's name.
        array: String,
        /// The shape found.
        found: Vec<u64>,
        /// The shape expected.
        expected: String,
    },
    /// A NaN or an infinity.
    #[error("{path}: array `{array}` holds {value} at index {index:?}; every value must be finite")]
    NotFinite {
        /// The file.
        path: PathBuf,
        /// The array's name.
        array: String,
        /// The multi-index of the first one.
        index: Vec<u64>,
        /// The value (as printed).
        value: String,
    },
    /// The file could not be written.
    #[error("{path}: array `{array}` could not be written: {reason}")]
    Write {
        /// The file.
        path: PathBuf,
        /// The array's name.
        array: String,
        /// Why.
        reason: String,
    },
}

/// A float64 array with its shape (C order: the last index fastest).
#[derive(Debug, Clone, PartialEq)]
pub struct Array {
    /// The shape.
    pub shape: Vec<u64>,
    /// The values, C order.
    pub data: Vec<f64>,
}

impl Array {
    /// An array of `shape` holding `data` (whose length is the shape's product).
    pub fn new(shape: &[usize], data: Vec<f64>) -> Array {
        debug_assert_eq!(shape.iter().product::<usize>(), data.len());
        Array {
            shape: shape.iter().map(|&n| n as u64).collect(),
            data,
        }
    }
}

/// How a stage's array may be shaped: exactly, or with a free leading length (the beads).
#[derive(Debug, Clone, PartialEq)]
pub enum Expect {
    /// Exactly this shape.
    Exactly(Vec<u64>),
    /// `(n, rest...)` with any `n`; the caller checks `n` against the others.
    Rows(Vec<u64>),
}

impl Expect {
    fn describe(&self) -> String {
        let dims = |v: &[u64]| v.iter().map(|n| n.to_string()).collect::<Vec<_>>();
        match self {
            Expect::Exactly(s) => format!("({})", dims(s).join(", ")),
            Expect::Rows(rest) => {
                let mut d = vec!["N".to_string()];
                d.extend(dims(rest));
                if d.len() == 1 {
                    "(N,)".into()
                } else {
                    format!("({})", d.join(", "))
                }
            }
        }
    }

    fn matches(&self, shape: &[u64]) -> bool {
        match self {
            Expect::Exactly(s) => s.as_slice() == shape,
            Expect::Rows(rest) => shape.len() == rest.len() + 1 && &shape[1..] == rest.as_slice(),
        }
    }
}

/// The multi-index of the `flat`-th element of an array of `shape` in C order.
pub(crate) fn unravel(mut flat: u64, shape: &[u64]) -> Vec<u64> {
    let mut index = vec![0; shape.len()];
    for (slot, &n) in index.iter_mut().zip(shape).rev() {
        *slot = flat % n.max(1);
        flat /= n.max(1);
    }
    index
}

/// Reads the array `name` from `dir/<name>.npy`, checked against `expect`.
pub fn read(dir: &Path, name: &str, expect: &Expect) -> Result<Array, ArrayError> {
    read_with(dir, name, Some(expect), true)
}

/// Reads the array `name` of any shape (dtype, order and finiteness checked).
pub fn read_any(dir: &Path, name: &str) -> Result<Array, ArrayError> {
    read_with(dir, name, None, true)
}

/// Reads the array `name` of `shape` keeping NaN and infinities (a candidate's output, which
/// is compared, not refused, for them).
pub fn read_unchecked(dir: &Path, name: &str, shape: &[u64]) -> Result<Array, ArrayError> {
    read_with(dir, name, Some(&Expect::Exactly(shape.to_vec())), false)
}

fn read_with(
    dir: &Path,
    name: &str,
    expect: Option<&Expect>,
    finite: bool,
) -> Result<Array, ArrayError> {
    let describe = || expect.map_or("(any)".to_string(), Expect::describe);
    let path = dir.join(format!("{name}.npy"));
    let array = name.to_string();
    let bytes = match std::fs::read(&path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err(ArrayError::Missing {
                path,
                array,
                expected: describe(),
            });
        }
        Err(e) => {
            return Err(ArrayError::Format {
                path,
                array,
                reason: e.to_string(),
            });
        }
    };
    let format = |reason: String| ArrayError::Format {
        path: path.clone(),
        array: array.clone(),
        reason,
    };
    let file = npyz::NpyFile::new(&bytes[..]).map_err(|e| format(e.to_string()))?;
    let dtype = file.dtype();
    let f8 = npyz::DType::Plain("<f8".parse::<npyz::TypeStr>().expect("a valid type string"));
    if dtype != f8 {
        return Err(ArrayError::Dtype {
            path,
            array,
            dtype: dtype.descr(),
        });
    }
    if file.order() != npyz::Order::C {
        return Err(ArrayError::Order { path, array });
    }
    let shape = file.shape().to_vec();
    if expect.is_some_and(|e| !e.matches(&shape)) {
        return Err(ArrayError::Shape {
            path,
            array,
            found: shape,
            expected: describe(),
        });
    }
    let data: Vec<f64> = file.into_vec().map_err(|e| format(e.to_string()))?;
    if let Some((flat, v)) = data
        .iter()
        .enumerate()
        .find(|(_, v)| finite && !v.is_finite())
    {
        return Err(ArrayError::NotFinite {
            path,
            array,
            index: unravel(flat as u64, &shape),
            value: v.to_string(),
        });
    }
    Ok(Array { shape, data })
}

/// The `.npy` bytes of `a` (format 1.0, `<f8`, C order): the same array gives the same bytes.
pub fn to_bytes(a: &Array) -> std::io::Result<Vec<u8>> {
    use npyz::WriterBuilder;
    let mut out = Vec::new();
    let mut w = npyz::WriteOptions::new()
        .default_dtype()
        .shape(&a.shape)
        .writer(&mut out)
        .begin_nd()?;
    w.extend(a.data.iter().copied())?;
    w.finish()?;
    Ok(out)
}

/// Writes `a` as `dir/<name>.npy`.
pub fn write(dir: &Path, name: &str, a: &Array) -> Result<(), ArrayError> {
    let path = dir.join(format!("{name}.npy"));
    let fail = |reason: String| ArrayError::Write {
        path: path.clone(),
        array: name.to_string(),
        reason,
    };
    let bytes = to_bytes(a).map_err(|e| fail(e.to_string()))?;
    std::fs::write(&path, bytes).map_err(|e| fail(e.to_string()))
}
