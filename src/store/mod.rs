//! Campaign directories that never lose or mix data: one writer at a time (`lock`), an
//! identity written before any result (`manifest`), part files each with a sidecar naming
//! its case range and content hash (`parts`), and the clean-up of aerocap's own stale
//! temporary files. aerocap deletes only files it created.

mod error;
mod hash;
mod lock;
mod manifest;
mod parts;
mod temp;

pub use error::StoreError;
pub use hash::{scenario_sha256, sha256_file, sha256_hex};
pub use lock::DirLock;
pub use manifest::{Identity, InputFile, Manifest, MANIFEST_FILE};
pub use parts::{
    histories_path, part_path, sidecar_path, verify_part, write_sidecar, PartCheck, PartSidecar,
};
pub use temp::{is_own_temporary, remove_stale_temporaries};
