//! The lane width of this build: `AEROCAP_LANES=4` (default, `wide::f64x4`) or `8`
//! (`wide::f64x8`). Measured on a 2-core Xeon with AVX-512 (README "Performance"): f64x8 on
//! AVX-512 (`target-cpu=native`) is no faster than f64x4 on the same target (2,150-2,250 vs
//! 2,210-2,280 Monte Carlo cases/s), so 4 is the default everywhere; on an AVX2-only CPU an
//! f64x8 is two f64x4 registers. Lanes never mix: a case's bits are the same at either width
//! and either target (checked on 3,000 Monte Carlo cases).

fn main() {
    println!("cargo::rustc-check-cfg=cfg(aerocap_lanes8)");
    println!("cargo:rerun-if-env-changed=AEROCAP_LANES");
    let eight = match std::env::var("AEROCAP_LANES").as_deref() {
        Ok("8") => true,
        Ok("4") | Err(_) => false,
        Ok(other) => panic!("AEROCAP_LANES = {other}: allowed 4 or 8"),
    };
    if eight {
        println!("cargo:rustc-cfg=aerocap_lanes8");
    }
}
