//! The lane width of this build: `AEROCAP_LANES=8` (default, `wide::f64x8`) or `4`
//! (`wide::f64x4`). At the default target (x86-64-v3, `.cargo/config.toml`) an f64x8 is two
//! AVX2 registers: the out-of-order core overlaps the two halves' square roots, divisions
//! and exponentials, which bound the equations of motion. Measured on a 2-core Xeon
//! (docs/performance.md, "Lane width"): 8 lanes give 5-10 % more Monte Carlo cases per CPU-second than 4 at
//! x86-64-v3; on AVX-512 (`target-cpu=native`), where an f64x8 is one register, they were
//! no faster than 4. Lanes never mix: a case's bits are the same at either width and either
//! target (checked on 3,000 Monte Carlo cases).

fn main() {
    println!("cargo::rustc-check-cfg=cfg(aerocap_lanes8)");
    println!("cargo:rerun-if-env-changed=AEROCAP_LANES");
    let eight = match std::env::var("AEROCAP_LANES").as_deref() {
        Ok("8") | Err(_) => true,
        Ok("4") => false,
        Ok(other) => panic!("AEROCAP_LANES = {other}: allowed 4 or 8"),
    };
    if eight {
        println!("cargo:rustc-cfg=aerocap_lanes8");
    }
}
