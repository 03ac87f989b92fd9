//! (cases being written)

use crate::validate::suite::CaseDef;

pub fn cases() -> Vec<CaseDef> {
    Vec::new()
}
