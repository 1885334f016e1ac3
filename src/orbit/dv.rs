//! Post-capture manoeuvres (thesis sections 4.5-4.6): a burn at apoapsis raises periapsis to
//! the target periapsis, a burn at that new periapsis moves apoapsis to the target apoapsis,
//! and a plane change 2 V sin(eps/2) (eq. 4.6) at the speed of the final orbit's apoapsis
//! (the circular speed for a circular target, as in the thesis eq. 4.9).

/// Vis-viva speed, km/s.
pub fn vis_viva_km_s(mu: f64, r_km: f64, a_km: f64) -> f64 {
    (mu * (2.0 / r_km - 1.0 / a_km)).sqrt()
}

/// Plane change 2 V sin(eps/2), km/s.
pub fn plane_change_dv_km_s(speed_km_s: f64, wedge_rad: f64) -> f64 {
    2.0 * speed_km_s * (0.5 * wedge_rad).sin()
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PostCaptureDv {
    /// Speed at apoapsis before and after the periapsis-raise burn.
    pub v_apoapsis_before_km_s: f64,
    pub v_apoapsis_after_km_s: f64,
    pub periapsis_raise_km_s: f64,
    /// Speed at the new periapsis before and after the apoapsis correction.
    pub v_periapsis_before_km_s: f64,
    pub v_periapsis_after_km_s: f64,
    pub apoapsis_correction_km_s: f64,
    pub plane_change_km_s: f64,
    pub total_km_s: f64,
}

/// Budget from the capture orbit (rp, ra) to the target (rp_t, ra_t), with wedge angle `eps`.
pub fn post_capture_dv(
    mu: f64,
    rp_km: f64,
    ra_km: f64,
    rp_target_km: f64,
    ra_target_km: f64,
    wedge_rad: f64,
) -> PostCaptureDv {
    let a1 = 0.5 * (ra_km + rp_km);
    let a2 = 0.5 * (ra_km + rp_target_km);
    let va1 = vis_viva_km_s(mu, ra_km, a1);
    let va2 = vis_viva_km_s(mu, ra_km, a2);
    let a3 = 0.5 * (rp_target_km + ra_target_km);
    let vp1 = vis_viva_km_s(mu, rp_target_km, a2);
    let vp2 = vis_viva_km_s(mu, rp_target_km, a3);
    let v_final_apo = vis_viva_km_s(mu, ra_target_km, a3);
    let raise = (va2 - va1).abs();
    let corr = (vp2 - vp1).abs();
    let plane = plane_change_dv_km_s(v_final_apo, wedge_rad);
    PostCaptureDv {
        v_apoapsis_before_km_s: va1,
        v_apoapsis_after_km_s: va2,
        periapsis_raise_km_s: raise,
        v_periapsis_before_km_s: vp1,
        v_periapsis_after_km_s: vp2,
        apoapsis_correction_km_s: corr,
        plane_change_km_s: plane,
        total_km_s: raise + corr + plane,
    }
}
