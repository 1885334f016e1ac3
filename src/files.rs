//! Reading a user's text file with a size limit: a scenario, a table, a case table. A file
//! past its limit (or `/dev/zero`) is an error naming the limit, not an unbounded read.

use std::io::Read;
use std::path::Path;

/// The whole text of `path`, if it holds at most `max_bytes`.
pub fn read_text_capped(path: &Path, max_bytes: u64) -> std::io::Result<String> {
    let f = std::fs::File::open(path)?;
    let mut text = String::new();
    f.take(max_bytes + 1).read_to_string(&mut text)?;
    if text.len() as u64 > max_bytes {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "larger than the {} MiB this file kind may hold",
                max_bytes >> 20
            ),
        ));
    }
    Ok(text)
}
