//! Guidance: open-loop bank programs live in `engine::BankProgram`; the closed-loop
//! numerical predictor-corrector PredGuid (thesis section 3.3) lives in [`predguid`].

pub mod predguid;
