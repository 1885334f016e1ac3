//! The dataset column type: a name and its values (the writers turn it into Arrow).

use arrow::array::{ArrayRef, BooleanArray, Float64Array, StringArray, UInt64Array};
use arrow::datatypes::{DataType, Field};
use std::sync::Arc;

/// One named column. `Option` values become nulls.
pub enum Column {
    F64(&'static str, Vec<Option<f64>>),
    U64(&'static str, Vec<u64>),
    Bool(&'static str, Vec<bool>),
    Str(&'static str, Vec<String>),
}

impl Column {
    /// The same column with `other`'s values appended (same name and type).
    pub fn append(self, other: Column) -> Column {
        match (self, other) {
            (Column::F64(n, mut a), Column::F64(_, b)) => {
                a.extend(b);
                Column::F64(n, a)
            }
            (Column::U64(n, mut a), Column::U64(_, b)) => {
                a.extend(b);
                Column::U64(n, a)
            }
            (Column::Bool(n, mut a), Column::Bool(_, b)) => {
                a.extend(b);
                Column::Bool(n, a)
            }
            (Column::Str(n, mut a), Column::Str(_, b)) => {
                a.extend(b);
                Column::Str(n, a)
            }
            (a, _) => a,
        }
    }

    pub(crate) fn field(&self) -> Field {
        match self {
            Column::F64(n, _) => Field::new(*n, DataType::Float64, true),
            Column::U64(n, _) => Field::new(*n, DataType::UInt64, false),
            Column::Bool(n, _) => Field::new(*n, DataType::Boolean, false),
            Column::Str(n, _) => Field::new(*n, DataType::Utf8, false),
        }
    }
    pub(crate) fn array(self) -> ArrayRef {
        match self {
            Column::F64(_, v) => Arc::new(Float64Array::from(v)),
            Column::U64(_, v) => Arc::new(UInt64Array::from(v)),
            Column::Bool(_, v) => Arc::new(BooleanArray::from(v)),
            Column::Str(_, v) => Arc::new(StringArray::from(v)),
        }
    }
}
