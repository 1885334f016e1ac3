//! Every dataset's columns, defined once: name, unit, meaning and how the value is read from
//! the record it describes. The writers build their columns from these tables, the statistics
//! read columns by these names, and `docs/datasets.md` is generated from them and the campaign and
//! corridor tables that use these types (`crate::datasets`, `aerocap datasets`; a test keeps
//! the committed file equal to the output).

mod column;
mod summary;
mod trajectory;

pub use summary::{NullRule, DIAGNOSTIC_COLUMNS, NULL_RULES, ORBIT_COLUMNS, SUMMARY};
pub use trajectory::TRAJECTORY;

pub use column::Column;

/// How a column's value is read from a record of type `T`, and so its Arrow type.
pub enum Get<T> {
    /// Float64, nullable (None: not defined for this record).
    F64(fn(&T) -> Option<f64>),
    /// UInt64.
    U64(fn(&T) -> u64),
    Bool(fn(&T) -> bool),
    /// Utf8.
    Str(fn(&T) -> String),
}

/// One column of a dataset.
pub struct Field<T> {
    pub name: &'static str,
    pub unit: &'static str,
    pub meaning: &'static str,
    pub get: Get<T>,
}

impl<T> Field<T> {
    pub const fn f64(
        name: &'static str,
        unit: &'static str,
        meaning: &'static str,
        get: fn(&T) -> Option<f64>,
    ) -> Self {
        Field {
            name,
            unit,
            meaning,
            get: Get::F64(get),
        }
    }
    pub const fn u64(
        name: &'static str,
        unit: &'static str,
        meaning: &'static str,
        get: fn(&T) -> u64,
    ) -> Self {
        Field {
            name,
            unit,
            meaning,
            get: Get::U64(get),
        }
    }
    pub const fn boolean(name: &'static str, meaning: &'static str, get: fn(&T) -> bool) -> Self {
        Field {
            name,
            unit: "-",
            meaning,
            get: Get::Bool(get),
        }
    }
    pub const fn string(name: &'static str, meaning: &'static str, get: fn(&T) -> String) -> Self {
        Field {
            name,
            unit: "-",
            meaning,
            get: Get::Str(get),
        }
    }

    pub fn arrow_type(&self) -> &'static str {
        match self.get {
            Get::F64(_) => "float64",
            Get::U64(_) => "uint64",
            Get::Bool(_) => "bool",
            Get::Str(_) => "string",
        }
    }

    /// This column for `records`.
    pub fn column<'a>(&self, records: impl Iterator<Item = &'a T>) -> Column
    where
        T: 'a,
    {
        match self.get {
            Get::F64(f) => Column::F64(self.name, records.map(f).collect()),
            Get::U64(f) => Column::U64(self.name, records.map(f).collect()),
            Get::Bool(f) => Column::Bool(self.name, records.map(f).collect()),
            Get::Str(f) => Column::Str(self.name, records.map(f).collect()),
        }
    }
}

/// All the columns of `fields` for `records`, in the defined order.
pub fn columns<T>(fields: &[Field<T>], records: &[T]) -> Vec<Column> {
    fields.iter().map(|f| f.column(records.iter())).collect()
}

/// As `columns`, for records held by reference.
pub fn columns_of_refs<T>(fields: &[Field<T>], records: &[&T]) -> Vec<Column> {
    fields
        .iter()
        .map(|f| f.column(records.iter().copied()))
        .collect()
}

/// The name of a defined column (a typo is a compile-time lookup failure in tests, and a
/// run-time error naming the dataset here rather than a silently missing column).
pub fn name<T>(fields: &[Field<T>], wanted: &str) -> &'static str {
    fields
        .iter()
        .find(|f| f.name == wanted)
        .map(|f| f.name)
        .unwrap_or("undefined-column")
}

/// The summary columns of `s` (`SUMMARY`): every per-case dataset's columns after its inputs.
pub fn summary_columns(s: &[&crate::engine::Summary]) -> Vec<Column> {
    columns_of_refs(SUMMARY, s)
}

/// `case_id`: the first column of every per-case dataset.
pub const CASE_ID: &str = "case_id";
