//! `guidance.mode`: one of the two open-loop programs, or the name of a closed-loop law
//! (one of `crate::guidance::registry`'s, checked by `super::validate`).

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// `guidance.mode` for the two open-loop programs.
pub const MODE_CONSTANT_BANK: &str = "constant-bank";
pub const MODE_BANK_SCHEDULE: &str = "bank-schedule";

/// What flies the bank.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum GuidanceMode {
    /// `guidance.constant_bank_deg`, open loop.
    ConstantBank,
    /// `guidance.bank_schedule_*`, open loop.
    BankSchedule,
    /// A closed-loop law by its name (its table is `[guidance.<name>]`).
    Law(String),
}

impl GuidanceMode {
    /// The mode as written in a scenario.
    pub fn as_str(&self) -> &str {
        match self {
            GuidanceMode::ConstantBank => MODE_CONSTANT_BANK,
            GuidanceMode::BankSchedule => MODE_BANK_SCHEDULE,
            GuidanceMode::Law(name) => name,
        }
    }

    /// The closed-loop law's name (None: an open-loop program).
    pub fn law(&self) -> Option<&str> {
        match self {
            GuidanceMode::Law(name) => Some(name),
            _ => None,
        }
    }
}

impl From<&str> for GuidanceMode {
    fn from(text: &str) -> Self {
        match text {
            MODE_CONSTANT_BANK => GuidanceMode::ConstantBank,
            MODE_BANK_SCHEDULE => GuidanceMode::BankSchedule,
            law => GuidanceMode::Law(law.to_string()),
        }
    }
}

impl std::fmt::Display for GuidanceMode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl PartialEq<str> for GuidanceMode {
    fn eq(&self, other: &str) -> bool {
        self.as_str() == other
    }
}

impl PartialEq<&str> for GuidanceMode {
    fn eq(&self, other: &&str) -> bool {
        self.as_str() == *other
    }
}

impl Serialize for GuidanceMode {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.as_str())
    }
}

impl<'de> Deserialize<'de> for GuidanceMode {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Ok(GuidanceMode::from(String::deserialize(d)?.as_str()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regression_mode_round_trips_as_its_text() {
        for text in [MODE_CONSTANT_BANK, MODE_BANK_SCHEDULE, "predguid", "fnpag"] {
            let m = GuidanceMode::from(text);
            assert_eq!(m.as_str(), text);
            assert_eq!(
                m.law().is_some(),
                text != MODE_CONSTANT_BANK && text != MODE_BANK_SCHEDULE
            );
        }
    }
}
