//! Adhesion at touching contacts: an attraction outside the Coulomb limit, as a
//! capillary bridge or a suction stress pulls grains together.
//!
//! Each particle i carries an adhesion Aᵢ (N, ≥ 0). A touching contact (overlap
//! δ > 0) pulls its two bodies together along its normal by
//!
//! ```text
//! pair i–j:   F_a = (Aᵢ L_ic + Aⱼ L_jc) / (L_ic + L_jc)
//! wall:       F_a = Aᵢ
//! ```
//!
//! with L_ic, L_jc the distances from the centres to the contact point
//! (`contact_sphere_sphere.rs`). The pull is added to the contact force after the
//! contact law, so it does not enter the Coulomb limit μ·max(F_n, 0) or the rolling
//! limit: those see the elastic normal force, which grows by the pull once the
//! contact has closed on it. A contact that opens (δ ≤ 0) stops pulling; bonded pairs
//! apart in tension do not pull either.
//!
//! **An isotropic intergranular tension.** Love–Weber's mean stress of a packing of
//! volume V is p = (1/3V) Σ_c F_c·l_c over its contacts, l_c = L_ic + L_jc (a wall
//! contact's lever is L_ic). With
//!
//! ```text
//! Aᵢ = σᵢ · 3 Vᵢ / Σ_c L_ic          (Σ over all of i's contacts, walls included)
//! ```
//!
//! the pulls carry, summed over the packing, exactly Σ_c F_a l_c = 3 Σᵢ σᵢ Vᵢ: a
//! packing at uniform σ has its contacts pre-compressed by the mean stress σ, whatever
//! its fabric (for equal spheres every contact pulls with σ·3V/Σ L_ic). The caller
//! that knows σ (a suction stress, a cementation) and the packing's volumes Vᵢ sets Aᵢ;
//! dem-core knows only the forces.

/// The pull of a touching pair, N: the lever-weighted mean of the two particles'
/// adhesions `a_i`, `a_j` (N) with branch lengths `lic`, `ljc` (m).
#[inline(always)]
pub(crate) fn pair_adhesion_n(a_i: f64, a_j: f64, lic: f64, ljc: f64) -> f64 {
    let l = lic + ljc;
    if l > 0.0 {
        (a_i * lic + a_j * ljc) / l
    } else {
        0.5 * (a_i + a_j)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pull_of_a_pair_is_the_lever_weighted_mean() {
        assert_eq!(pair_adhesion_n(2.0, 2.0, 0.1, 0.3), 2.0);
        assert!((pair_adhesion_n(1.0, 3.0, 0.1, 0.3) - 2.5).abs() < 1e-15);
        assert_eq!(pair_adhesion_n(1.0, 3.0, 0.0, 0.0), 2.0);
    }

    /// The pulls' virial: Σ_c F_a l_c = Σᵢ Aᵢ Σ_c L_ic, contact by contact.
    #[test]
    fn the_pulls_carry_the_virial_of_each_particle_share() {
        let (a_i, a_j, lic, ljc) = (0.7, 1.9, 0.04, 0.11);
        let f = pair_adhesion_n(a_i, a_j, lic, ljc);
        assert!((f * (lic + ljc) - (a_i * lic + a_j * ljc)).abs() < 1e-15);
    }
}
